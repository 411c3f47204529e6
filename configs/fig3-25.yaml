# Fig 3-25 (Sec 3.8): V_cs against S_p at the resonances omega_ns = r_n^2, n = 4, 8, 12, with material
# damping gamma = 0.01 (compare Fig 3-20), xi0a = theta0a = 1e-4, phi_h = 180 deg.
# Thesis: the peaks of Fig 3-20 vanish; V_cs falls monotonically from its largest value at the smallest
# S_p; the maxima are about 1/3-1/4 (gamma = 0.001) or 1/30-1/40 (gamma = 0.01) of Fig 3-20's peaks.
title: "Fig 3-25: V_cs against S_p at resonance (gamma = 0.01)"
command: beam1d
base:
  groups: {Sp: 1, omega_ns: 120.9019, gamma: 0.01, xi0a: 1e-4, theta0a: 1e-4, phi_h: 180 deg}
axes:
  - {parameter: omega_ns, values: [120.9019, 555.1652, 1305.2552]}
  - {parameter: Sp, values: {start: 0, stop: 20, num: 2001}}
report:
  - {kind: lines, x: Sp, lines: omega_ns, value: V_cs_1e6, log_y: true}
  - {kind: maximum, x: omega_ns, value: V_cs_1e6}
