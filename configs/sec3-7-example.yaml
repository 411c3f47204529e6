# Sec 3.7's example: d_s = 10 um, L = 115 um, f = 3 MHz, R_H = 25 um, mu = 0.02 Pa s; with V_cs = 1
# (1e-6) the thesis finds v ~ 54 um/s. c_bar (Eq 3.33) depends on these values only; E and rho_s here
# are Table 3-3's initial ones and do not enter c_bar.
title: "Sec 3.7: the 54 um/s example"
fluid: {viscosity: 0.02 Pa*s}
head: {radius: 25 um}
flagellum: {length: 115 um, diameter: 10 um}
material: {youngs_modulus: 200 MPa, density: 1200 kg/m^3, loss_factor: 0}
actuation:
  frequency: 3 MHz
  pressure: 60 kPa
  head_motion: droplet-phi90
