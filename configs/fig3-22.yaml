# Fig 3-22 (Sec 3.8): Fig 3-18 with material damping gamma = 0.01 (Kelvin-Voigt, gamma = eta omega / E):
# V_cs over S_p = 0-20 and omega_ns = 0-1400, xi0a = theta0a = 1e-4, phi_h = 180 deg; 401 x 1401 points.
# Thesis: the zones with V_cs > 2 move to lower S_p, the more so for higher resonances, so the
# satisfactory band at small S_p (e.g. S_p = 2) widens.
title: "Fig 3-22: V_cs over S_p and omega_ns (gamma = 0.01)"
command: beam1d
base:
  groups: {Sp: 1, omega_ns: 0, gamma: 0.01, xi0a: 1e-4, theta0a: 1e-4, phi_h: 180 deg}
axes:
  - {parameter: Sp, values: {start: 0, stop: 20, step: 0.05}}
  - {parameter: omega_ns, values: {start: 0, stop: 1400, step: 1}}
report:
  - {kind: contour, x: omega_ns, y: Sp, value: V_cs_1e6, colour: log, colour_range: [0.001, 10]}
