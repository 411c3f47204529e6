title: "Figs 4-20/4-21 with CRFT standing in for the 3D model: the sphere-headed sperm-like swimmer, K = 1.076 matched to 3D"
# fig4-20.yaml with CRFT in place of the 3D model (sec4-2-sperm-crft.yaml: the same sphere head, the K that
# matches the 3D V_ave at y0a = 20 um). The original: configs/fig4-20.yaml (the Fig 4-18 swimmer, CRFT K = 5.2) with the sperm-like swimmer of Sec 4.2 in 3D
# nonlocal hydrodynamics (sec4-2-sperm.yaml: a sphere head R_H = 20 um, W_z = 20 um). The same schedule: a 4 uN
# head force along the wave vector, which turns from 90 to 60 deg in 10 periods, holds 60 deg for 100
# periods, then turns to 150 deg in 10 periods; the fluid oscillates along it with A_acou = 12 um.
swimmer: sec4-2-sperm-crft.yaml
initial: {angle: 180 deg}  # head on the right, swimming along +x, as in the thesis's figures
periods: 220
schedule:
  - {actuator: acoustic_force, periods: [0, 220], value: 4 uN}
  - {actuator: acoustic_angle, periods: [0, 10], ramp: [90 deg, 60 deg]}
  - {actuator: acoustic_angle, periods: [10, 110], value: 60 deg}
  - {actuator: acoustic_angle, periods: [110, 120], ramp: [60 deg, 150 deg]}
  - {actuator: acoustic_angle, periods: [120, 220], value: 150 deg}
acoustic_fluid: {amplitude: 12 um}
numerics: {rtol: 1e-5}
