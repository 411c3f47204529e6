title: "Figs 4-20/4-21 / Sec 4.8: steering by acoustics alone, wave vector 90 -> 60 -> 150 deg"
# Sec 4.8: the Fig 4-18 swimmer (configs/fig4-3.yaml, K = 5.2); the head force follows the acoustic
# wave vector, which turns from 90 to 60 deg in 10 periods, holds 60 deg for 100 periods, then turns to
# 150 deg in 10 periods (held to period 220). The head force amplitude is the FSI's 4 uN of Sec 4.2; the
# fluid oscillates along the wave vector with A_acou = 20 um / 1.67 = 12 um (Sec 4.8: the head's
# amplitude is about 1.67 A_acou), in phase with the force (the thesis does not give the phase).
swimmer: fig4-3.yaml
initial: {angle: 180 deg}  # head on the right, swimming along +x, as in the thesis's figures
periods: 220
schedule:
  - {actuator: acoustic_force, periods: [0, 220], value: 4 uN}
  - {actuator: acoustic_angle, periods: [0, 10], ramp: [90 deg, 60 deg]}
  - {actuator: acoustic_angle, periods: [10, 110], value: 60 deg}
  - {actuator: acoustic_angle, periods: [110, 120], ramp: [60 deg, 150 deg]}
  - {actuator: acoustic_angle, periods: [120, 220], value: 150 deg}
acoustic_fluid: {amplitude: 12 um}
numerics: {rtol: 1e-5}  # the angles to 0.01 deg of rtol 1e-6 at periods 10 and 110, 0.25 deg at 220 (BENCHMARKS.md)
