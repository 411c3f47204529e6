# Table 3-3, "Optimized parameters" (Sec 3.6): thesis 740.9 um/s at 2.93 MHz, the 14th resonance,
# FWHM 0.011 MHz of the highest peak (Fig 3-15, red line).
title: Table 3-3 optimized parameters, frequency response 1-3 MHz
fluid: {viscosity: 0.02 Pa*s}
head: {radius: 25 um}
flagellum: {length: 399 um, diameter_ratio: 0.093}
material: {youngs_modulus: 57.9 MPa, density: 1865 kg/m^3, loss_factor: 0}
actuation:
  band: {start: 1 MHz, stop: 3 MHz, points: 20001}
  pressure: 60 kPa
  head_motion: droplet-phi90
