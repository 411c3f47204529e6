# Fig 3-28: terminal velocity against head amplitude at lambda = 0.9, gamma = 0, with inertia
# (rho_s = 1200), with a small mass (rho_s = 1) and massless in closed form (Appendix A, which takes
# the length-averaged normal drag). Thesis: small-mass and analytical results differ by less than 5 %.
# The extra series "rho_s = 1, averaged drag" is the Galerkin route under Appendix A's own assumption.
title: "Fig 3-28: velocity vs head amplitude, lambda = 0.9, with and without inertia"
fluid: {viscosity: 1 Pa*s}
head: {radius: 25 um}
flagellum: {length: 180 um, diameter: 25 um, taper: 0.9, taper_power: 1}
material: {youngs_modulus: 10 MPa, density: 1200 kg/m^3, loss_factor: 0}
actuation:
  frequency: 4600 Hz
  head_motion: {y0a: 40 um, theta0a: 0 rad, phi_h: 180 deg}
scan:
  parameter: actuation.head_motion.y0a
  values: {start: 10 um, stop: 40 um, num: 31}
series:
  - {label: "rho_s = 1200 kg/m^3", set: {material.density: 1200 kg/m^3}}
  - {label: "rho_s = 1 kg/m^3", set: {material.density: 1 kg/m^3}}
  - {label: "rho_s = 1 kg/m^3, averaged drag", set: {material.density: 1 kg/m^3, drag.profile: averaged}}
  - {label: "massless, Appendix A", set: {material.density: 0 kg/m^3, drag.profile: averaged, numerics.method: cauchy_euler}}
