# Fig 3-13: E vs terminal velocity at 1.94 MHz, other parameters as Fig 3-11 (Table 3-3 initial).
title: "Fig 3-13: E vs terminal velocity at 1.94 MHz"
fluid: {viscosity: 0.02 Pa*s}
head: {radius: 25 um}
flagellum: {length: 250 um, diameter_ratio: 0.1}
material: {youngs_modulus: 200 MPa, density: 1200 kg/m^3, loss_factor: 0}
actuation:
  frequency: 1.94 MHz
  pressure: 60 kPa
  head_motion: droplet-phi90
scan:
  parameter: material.youngs_modulus
  values: {start: 10 MPa, stop: 1000 MPa, num: 401, spacing: log}
