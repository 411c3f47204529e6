# Fig 3-31: profiles of the Sec 3.9 swimmer over one period at y0a = 12 um (lambda = 0.9, gamma = 5).
# Sec 3.9 parameters: d_s(0) = 25 um, L = 180 um, E = 10 MPa, rho_s = 1200 kg/m^3, Lambda = 1,
# f = 4600 Hz, R_H = 25 um, mu = 1 Pa s, theta0a = 0.
title: "Fig 3-31: tail profiles at y0a = 12 um, lambda = 0.9, gamma = 5"
fluid: {viscosity: 1 Pa*s}
head: {radius: 25 um}
flagellum: {length: 180 um, diameter: 25 um, taper: 0.9, taper_power: 1}
material: {youngs_modulus: 10 MPa, density: 1200 kg/m^3, loss_factor: 5}
actuation:
  frequency: 4600 Hz
  head_motion: {y0a: 12 um, theta0a: 0 rad, phi_h: 180 deg}
