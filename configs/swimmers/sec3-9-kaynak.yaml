# The Sec 3.9 swimmer (Kaynak et al.'s [7], as afms's beam1d model): d_s(0) = 25 um, L = 180 um, E = 10 MPa,
# rho_s = 1200 kg/m^3, Lambda = 1, f = 4600 Hz, R_H = 25 um, mu = 1 Pa s, theta0a = 0, gamma = 5 (Fig 3-30).
# One case (no scan): afms compare-exp sets each row's amplitude and frequency.
title: "Sec 3.9 swimmer, lambda = 0.9, gamma = 5"
fluid: {viscosity: 1 Pa*s}
head: {radius: 25 um}
flagellum: {length: 180 um, diameter: 25 um, taper: 0.9, taper_power: 1}
material: {youngs_modulus: 10 MPa, density: 1200 kg/m^3, loss_factor: 5}
actuation:
  frequency: 4600 Hz
  head_motion: {y0a: 12 um, theta0a: 0 rad, phi_h: 180 deg}
