# Fig 3-20 (Sec 3.7): V_cs against S_p at the resonances omega_ns = r_n^2 for n = 4, 8, 12
# (120.90, 555.17, 1305.3), gamma = 0, xi0a = theta0a = 1e-4, phi_h = 180 deg.
# Thesis: each curve has a peak; its S_p grows with the order of resonance; the peak value first grows
# then falls with the order; for S_p > 10 all three almost vanish.
title: "Fig 3-20: V_cs against S_p at resonance (gamma = 0)"
command: beam1d
base:
  groups: {Sp: 1, omega_ns: 120.9019, gamma: 0, xi0a: 1e-4, theta0a: 1e-4, phi_h: 180 deg}
axes:
  - {parameter: omega_ns, values: [120.9019, 555.1652, 1305.2552]}
  - {parameter: Sp, values: {start: 0.01, stop: 20, num: 1999}}
report:
  - {kind: lines, x: Sp, lines: omega_ns, value: V_cs_1e6, log_y: true}
  - {kind: maximum, x: omega_ns, value: V_cs_1e6}
