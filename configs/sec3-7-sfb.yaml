# Sec 3.7, Fig 3-19: V_cs against omega_ns across the resonance near omega_ns = r_6^2 = 298.6, at
# S_p = 5 and 6, xi0a = theta0a = 1e-4, phi_h = 180 deg, gamma = 0 (uniform flagellum, by its groups).
# Thesis (V_cs in units of 1e-6): V_cs >= 2 for omega_ns 297.5-299.5 at S_p = 5; the satisfactory band
# V_cs >= 1 is widest at S_p = 6, from omega_ns = 296 to 301 (1.7 %).
title: "Sec 3.7: satisfactory frequency band near omega_ns = 298"
groups: {Sp: 5, omega_ns: 298, gamma: 0, xi0a: 1e-4, theta0a: 1e-4, phi_h: 180 deg}
numerics: {modes: 40}
scan:
  parameter: groups.omega_ns
  values: {start: 280, stop: 320, num: 2001}
series:
  - {label: "S_p = 5", set: {groups.Sp: 5}}
  - {label: "S_p = 6", set: {groups.Sp: 6}}
