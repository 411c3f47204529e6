# A small default job: the frequency response of the Table 3-3 initial swimmer on 2001 frequencies.
title: Quick start (Table 3-3 initial swimmer, 1-3 MHz)
fluid: {viscosity: 0.02 Pa*s}
head: {radius: 25 um}
flagellum: {length: 250 um, diameter_ratio: 0.1}
material: {youngs_modulus: 200 MPa, density: 1200 kg/m^3, loss_factor: 0}
actuation:
  band: {start: 1 MHz, stop: 3 MHz, points: 2001}
  pressure: 60 kPa
  head_motion: droplet-phi90
