# Fig 3-23 (Sec 3.8): V_cs over gamma = 1e-4 to 0.1 (log) and omega_ns = 0-1400 at S_p = 2,
# xi0a = theta0a = 1e-4, phi_h = 180 deg; 301 x 1401 points.
# Thesis: without damping V_cs < 1 at S_p = 2 (Fig 3-18); with gamma = 0.001-0.01, V_cs > 1 in the
# resonance zones; for gamma > 0.05, V_cs < 1.
title: "Fig 3-23: V_cs over gamma and omega_ns at S_p = 2"
command: beam1d
base:
  groups: {Sp: 2, omega_ns: 0, gamma: 0.01, xi0a: 1e-4, theta0a: 1e-4, phi_h: 180 deg}
axes:
  - {parameter: gamma, values: {start: 1e-4, stop: 0.1, num: 301, spacing: log}}
  - {parameter: omega_ns, values: {start: 0, stop: 1400, step: 1}}
report:
  - {kind: contour, x: omega_ns, y: gamma, value: V_cs_1e6, colour: log, colour_range: [0.001, 10], log_y: true}
  - {kind: maximum, x: gamma, value: V_cs_1e6, log_x: true}
