# configs/swimmers/kaynak-sbt3d.yaml in the thesis's Table 5-1 FSI setting: fluid 20 Pa s and a head force
# solved for each row's y0a (Sec 5.5), instead of Chapter 3's heaved root at 1 Pa s. The same 3D swimmer:
# circular, d_s(0) = 25 um, lambda = 0.9, L = 180 um, E = 10 MPa, eta = 1730 Pa s, a sphere head R_H = 25 um.
title: "Sec 3.9 swimmer, lambda = 0.9, 3D slender-body hydrodynamics, fluid 20 Pa s, head force"
fluid: {viscosity: 20 Pa*s}
head: {shape: sphere, radius: 25 um}
flagellum: {length: 180 um, section: circular, width: 25 um, taper: 0.9}
material: {youngs_modulus: 10 MPa, viscosity: 1730 Pa*s}
drag: {model: sbt3d}
actuation:
  frequency: 4600 Hz
  force_y: {amplitude: 4 mN, phase: 0 deg}
  target_y0a: 12 um
numerics: {bars: 20, periods: 25, velocity_periods: 5}
