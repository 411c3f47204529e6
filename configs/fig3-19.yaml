# Fig 3-19 (Sec 3.7): the detail of Fig 3-18 at omega_ns = 280-320 (around r_6^2 = 298.56), S_p = 0-20,
# gamma = 0, xi0a = theta0a = 1e-4, phi_h = 180 deg; 401 x 2001 points (S_p step 0.05, omega_ns step 0.02).
# Thesis (V_cs in units of 1e-6): the widest band with V_cs >= 2 is omega_ns = 297.5-299.5, at S_p = 5;
# the satisfactory frequency band (V_cs >= 1) is widest at S_p = 6, omega_ns = 296-301 (1.7 %).
title: "Fig 3-19: V_cs near the sixth resonance (omega_ns = 280-320)"
command: beam1d
base:
  groups: {Sp: 1, omega_ns: 298, gamma: 0, xi0a: 1e-4, theta0a: 1e-4, phi_h: 180 deg}
axes:
  - {parameter: Sp, values: {start: 0, stop: 20, step: 0.05}}
  - {parameter: omega_ns, values: {start: 280, stop: 320, step: 0.02}}
report:
  - {kind: contour, x: omega_ns, y: Sp, value: V_cs_1e6, colour: log, colour_range: [0.001, 10]}
  - {kind: band, x: omega_ns, lines: Sp, value: V_cs_1e6, threshold: 2, title: "omega_ns band with V_cs >= 2"}
  - {kind: band, x: omega_ns, lines: Sp, value: V_cs_1e6, threshold: 1, title: "satisfactory band, V_cs >= 1"}
