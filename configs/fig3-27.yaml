# Fig 3-27 (Sec 3.8): V_cs against S_p far from resonance, omega_ns = (r_9^2 + r_10^2)/2 = 801.91, for
# gamma = 0, 0.001, 0.01, 0.05 and 0.1, xi0a = theta0a = 1e-4, phi_h = 180 deg. S_p runs to 40 to show
# the extremum, which lies at a large S_p off resonance.
# Thesis: V_cs rises markedly for all S_p at gamma = 0.1; for the other gamma it hardly changes.
title: "Fig 3-27: V_cs against S_p off resonance for several gamma"
command: beam1d
base:
  groups: {Sp: 1, omega_ns: 801.9054, gamma: 0, xi0a: 1e-4, theta0a: 1e-4, phi_h: 180 deg}
axes:
  - {parameter: gamma, values: [0, 0.001, 0.01, 0.05, 0.1]}
  - {parameter: Sp, values: {start: 0, stop: 40, step: 0.02}}
report:
  - {kind: lines, x: Sp, lines: gamma, value: V_cs_1e6}
  - {kind: maximum, x: gamma, value: V_cs_1e6}
