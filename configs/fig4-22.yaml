title: "Figs 4-22/4-23 / Sec 4.8: magneto-acoustic turn (torque 2e-11 N m from period 30 to 60, forces ramped 60-70)"
# Sec 4.8: the Fig 4-18 swimmer; the acoustic head force is along y (4 uN, Sec 4.2) until period 60, then
# F_y falls and F_x rises linearly between periods 60 and 70; a magnetic torque of 2e-11 N m (5 particles
# at 10 mT) acts from period 30 to 60, given directly. 100 periods (Fig 4-23).
swimmer: fig4-3.yaml
initial: {angle: 180 deg}  # head on the right, swimming along +x, as in the thesis's figures
periods: 100
schedule:
  - {actuator: force_y, periods: [0, 60], value: 4 uN}
  - {actuator: force_y, periods: [60, 70], ramp: [4 uN, 0 uN]}
  - {actuator: force_y, periods: [70, 100], value: 0 uN}
  - {actuator: force_x, periods: [60, 70], ramp: [0 uN, 4 uN]}
  - {actuator: force_x, periods: [70, 100], value: 4 uN}
  - {actuator: torque, periods: [30, 60], value: 2e-11 N*m}
  - {actuator: torque, periods: [60, 100], value: 0 N*m}
