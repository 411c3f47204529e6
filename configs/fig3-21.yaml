# Fig 3-21 (Sec 3.7): V_cs against S_p away from resonance: omega_ns = 0 (massless, the hyper-diffusion
# limit), omega_ns = 1 (small mass) and omega_ns = (r_3^2 + r_4^2)/2 = 91.30 (the thesis writes ~100),
# gamma = 0, xi0a = theta0a = 1e-4, phi_h = 180 deg.
# Thesis: the massless motility rises with S_p and saturates at 0.014 (units of 1e-6); omega_ns = 1 agrees
# with it; the non-resonant peak is thousands of times below the resonant ones (Fig 3-20).
title: "Fig 3-21: V_cs against S_p off resonance and massless"
command: beam1d
base:
  groups: {Sp: 1, omega_ns: 0, gamma: 0, xi0a: 1e-4, theta0a: 1e-4, phi_h: 180 deg}
axes:
  - {parameter: omega_ns, values: [0, 1, 91.2996]}
  - {parameter: Sp, values: {start: 0.01, stop: 20, num: 1999}}
report:
  - {kind: lines, x: Sp, lines: omega_ns, value: V_cs_1e6}
  - {kind: maximum, x: omega_ns, value: V_cs_1e6}
