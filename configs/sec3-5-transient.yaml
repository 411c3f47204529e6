# Sec 3.5: the modal equations (Eq 3.40) integrated in time from rest (the thesis used ode15s)
# must settle onto the steady state of Eq 3.41-3.42. Swimmer of Fig 3-31.
title: "Sec 3.5: transient of the Fig 3-31 swimmer settling onto its steady state"
fluid: {viscosity: 1 Pa*s}
head: {radius: 25 um}
flagellum: {length: 180 um, diameter: 25 um, taper: 0.9, taper_power: 1}
material: {youngs_modulus: 10 MPa, density: 1200 kg/m^3, loss_factor: 5}
actuation:
  frequency: 4600 Hz
  head_motion: {y0a: 12 um, theta0a: 0 rad, phi_h: 180 deg}
numerics:
  modes: 24
  transient: {periods: 8, samples_per_period: 64}
