# Fig 3-16: the optimized swimmer with material damping gamma = 0.01 (held fixed over the band).
# Thesis: FWHM of the highest peak 0.036 MHz, peak 120 um/s, half-peak frequency deviation 1.2 %.
title: "Fig 3-16: optimized swimmer, gamma = 0.01, 1-3 MHz"
fluid: {viscosity: 0.02 Pa*s}
head: {radius: 25 um}
flagellum: {length: 399 um, diameter_ratio: 0.093}
material: {youngs_modulus: 57.9 MPa, density: 1865 kg/m^3, loss_factor: 0.01}
actuation:
  band: {start: 1 MHz, stop: 3 MHz, points: 20001}
  pressure: 60 kPa
  head_motion: droplet-phi90
