# The Sec 3.9 swimmer (Kaynak et al.'s [7], configs/swimmers/sec3-9-kaynak.yaml) as a bar-joint swimmer with
# 3D nonlocal slender-body hydrodynamics: Chapter 3's setting (a root heaved by y0a, theta0a = 0, mu = 1 Pa s)
# with the same swimmer: d_s(0) = 25 um, lambda = 0.9, L = 180 um, E = 10 MPa, gamma = 5 at 4600 Hz
# (eta = gamma E / omega = 1730 Pa s), a sphere head R_H = 25 um. The bar-joint model is massless (the 1D
# beam's rho_s = 1200 kg/m^3 gives omega_ns << 1 here). afms compare-exp sets each row's amplitude.
title: "Sec 3.9 swimmer, lambda = 0.9, gamma = 5, heaved, 3D slender-body hydrodynamics"
fluid: {viscosity: 1 Pa*s}
head: {shape: sphere, radius: 25 um}
flagellum: {length: 180 um, section: circular, width: 25 um, taper: 0.9}
material: {youngs_modulus: 10 MPa, viscosity: 1730 Pa*s}
drag: {model: sbt3d}
actuation:
  frequency: 4600 Hz
  head_motion: {y0a: 12 um, theta0a: 0 rad, phi_h: 180 deg}
numerics: {bars: 20, periods: 25, velocity_periods: 5}
