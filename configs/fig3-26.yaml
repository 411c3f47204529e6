# Fig 3-26 (Sec 3.8): the largest V_cs at each resonance omega_ns = r_n^2, n = 2-12 (all but the first
# order, within the omega_ns range of Fig 3-18), over S_p = 0-20, against gamma = 0.001-0.01 (log),
# xi0a = theta0a = 1e-4, phi_h = 180 deg. The maximum report fits log V_cs = a + slope log gamma.
# Thesis: the maxima of the different orders lie within about 10 % of each other at each gamma and on a
# line of slope -1 on log axes (maximum V_cs inversely proportional to gamma).
title: "Fig 3-26: maximum V_cs at resonance against gamma"
command: beam1d
base:
  groups: {Sp: 1, omega_ns: 22.0345, gamma: 0.001, xi0a: 1e-4, theta0a: 1e-4, phi_h: 180 deg}
axes:
  - {parameter: gamma, values: {start: 0.001, stop: 0.01, num: 11, spacing: log}}
  - {parameter: omega_ns, values: [22.0345, 61.6972, 120.9019, 199.8595, 298.5555, 416.9908, 555.1652, 713.0789,
                                  890.7318, 1088.1239, 1305.2552]}
  - {parameter: Sp, values: {start: 0, stop: 20, step: 0.05}}
report:
  - {kind: maximum, x: gamma, lines: omega_ns, value: V_cs_1e6, fit: power_law}
