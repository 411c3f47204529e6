# Fig 3-30: terminal velocity against head amplitude for the Sec 3.9 swimmer, gamma = 5, tapered
# (lambda = 0.9) and uniform (lambda = 0), against the experiments of Kaynak et al. (Table 5-1, right
# column: 220, 380, 620, 930, 1200 um/s at 12, 19, 26, 33, 40 um). The scan hits those amplitudes.
title: "Fig 3-30: velocity vs head amplitude, gamma = 5"
fluid: {viscosity: 1 Pa*s}
head: {radius: 25 um}
flagellum: {length: 180 um, diameter: 25 um, taper: 0.9, taper_power: 1}
material: {youngs_modulus: 10 MPa, density: 1200 kg/m^3, loss_factor: 5}
actuation:
  frequency: 4600 Hz
  head_motion: {y0a: 12 um, theta0a: 0 rad, phi_h: 180 deg}
scan:
  parameter: actuation.head_motion.y0a
  values: {start: 10 um, stop: 40 um, num: 31}
series:
  - {label: "lambda = 0.9", set: {flagellum.taper: 0.9}}
  - {label: "lambda = 0 (uniform)", set: {flagellum.taper: 0}}
