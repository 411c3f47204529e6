# Fig 3-18 (Sec 3.7): the contour map of V_cs over S_p = 0-20 and omega_ns = 0-1400 for a uniform
# flagellum without damping, at xi0a = theta0a = 1e-4 (xi0a / theta0a = 1, L = 115 um for the
# droplet head of Table 3-1) and phi_h = 180 deg. 401 x 1401 points (S_p step 0.05, omega_ns step 1).
# Thesis: V_cs (units of 1e-6) peaks in resonance bands at omega_ns = r_n^2 (red), vanishes between
# them (white) and exceeds 2 only in narrow bands (Fig 3-19).
title: "Fig 3-18: V_cs over S_p and omega_ns (gamma = 0)"
command: beam1d
base:
  groups: {Sp: 1, omega_ns: 0, gamma: 0, xi0a: 1e-4, theta0a: 1e-4, phi_h: 180 deg}
axes:
  - {parameter: Sp, values: {start: 0, stop: 20, step: 0.05}}
  - {parameter: omega_ns, values: {start: 0, stop: 1400, step: 1}}
report:
  - {kind: contour, x: omega_ns, y: Sp, value: V_cs_1e6, colour: log, colour_range: [0.001, 10]}
