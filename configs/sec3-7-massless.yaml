# Sec 3.7, Fig 3-21: V_cs against S_p far from resonance and for the massless flagellum (omega_ns = 0),
# xi0a = theta0a = 1e-4, phi_h = 180 deg, gamma = 0. Thesis: the massless motility saturates at 0.014
# (units of 1e-6); omega_ns = 1 (small mass) agrees with it; omega_ns = (r_3^2 + r_4^2)/2 = 91.3 (the thesis writes ~100) is
# far below the resonant peaks.
title: "Sec 3.7: massless and non-resonant motility against S_p"
groups: {Sp: 1, omega_ns: 0, gamma: 0, xi0a: 1e-4, theta0a: 1e-4, phi_h: 180 deg}
numerics: {modes: 40}
scan:
  parameter: groups.Sp
  values: {start: 0.05, stop: 20, num: 400}
series:
  - {label: "omega_ns = 0 (massless)", set: {groups.omega_ns: 0}}
  - {label: "omega_ns = 1", set: {groups.omega_ns: 1}}
  - {label: "omega_ns = (r_3^2 + r_4^2)/2 = 91.3", set: {groups.omega_ns: 91.3}}
