# Fig 3-32: terminal velocity against the loss factor gamma for several lengths L, at y0a = 40 um
# (other parameters as Fig 3-30, lambda = 0.9). Thesis: v declines rapidly only when gamma > 0.1;
# little difference between lengths below 200 um.
title: "Fig 3-32: velocity vs gamma for several L, y0a = 40 um"
fluid: {viscosity: 1 Pa*s}
head: {radius: 25 um}
flagellum: {length: 180 um, diameter: 25 um, taper: 0.9, taper_power: 1}
material: {youngs_modulus: 10 MPa, density: 1200 kg/m^3, loss_factor: 5}
actuation:
  frequency: 4600 Hz
  head_motion: {y0a: 40 um, theta0a: 0 rad, phi_h: 180 deg}
scan:
  parameter: material.loss_factor
  values: {start: 0.001, stop: 10, num: 81, spacing: log}
series:
  - {label: "L = 100 um", set: {flagellum.length: 100 um}}
  - {label: "L = 150 um", set: {flagellum.length: 150 um}}
  - {label: "L = 200 um", set: {flagellum.length: 200 um}}
  - {label: "L = 250 um", set: {flagellum.length: 250 um}}
  - {label: "L = 300 um", set: {flagellum.length: 300 um}}
