# Table 3-3, "Initial parameters", and the frequency response of Fig 3-11 (Sec 3.6).
# Thesis: resonances at three frequencies in 1-3 MHz, the largest speed 74.19 um/s at 1.94 MHz.
title: Table 3-3 initial parameters, frequency response 1-3 MHz (Fig 3-11)
fluid: {viscosity: 0.02 Pa*s}            # gastric fluid (Sec 3.6)
head: {radius: 25 um}                    # R_H = r1 of the droplet head (Sec 3.4)
flagellum: {length: 250 um, diameter_ratio: 0.1}
material: {youngs_modulus: 200 MPa, density: 1200 kg/m^3, loss_factor: 0}
actuation:
  band: {start: 1 MHz, stop: 3 MHz, points: 20001}
  pressure: 60 kPa
  head_motion: droplet-phi90             # Table 3-1: K_u = 0.419 um/(Pa s), K_theta = 0.00363 rad/(Pa s), 180 deg
