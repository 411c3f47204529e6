# Fig 3-15: frequency response of the optimized swimmer (gamma = 0) for the three rows of Table 3-1.
title: "Fig 3-15: optimized swimmer, 1-3 MHz, three phi_h"
fluid: {viscosity: 0.02 Pa*s}
head: {radius: 25 um}
flagellum: {length: 399 um, diameter_ratio: 0.093}
material: {youngs_modulus: 57.9 MPa, density: 1865 kg/m^3, loss_factor: 0}
actuation:
  band: {start: 1 MHz, stop: 3 MHz, points: 20001}
  pressure: 60 kPa
  head_motion: droplet-phi90
series:
  - {label: "phi_h = 180 deg", set: {actuation.head_motion: droplet-phi90}}
  - {label: "phi_h = 179.973 deg", set: {actuation.head_motion: droplet-phi89.983}}
  - {label: "phi_h = 180.011 deg", set: {actuation.head_motion: droplet-phi90.017}}
