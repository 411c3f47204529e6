# Fig 3-17: actuation efficiency (efficiency.png) of the Table 3-3 optimized swimmer; same case as
# table3-3-optimized.yaml, so the run store answers it at once.
title: Actuation efficiency of the optimized swimmer, 1-3 MHz (Fig 3-17)
fluid: {viscosity: 0.02 Pa*s}
head: {radius: 25 um}
flagellum: {length: 399 um, diameter_ratio: 0.093}
material: {youngs_modulus: 57.9 MPa, density: 1865 kg/m^3, loss_factor: 0}
actuation:
  band: {start: 1 MHz, stop: 3 MHz, points: 20001}
  pressure: 60 kPa
  head_motion: droplet-phi90
