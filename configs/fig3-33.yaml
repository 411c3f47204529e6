# Fig 3-33: terminal velocity against lambda for several taper powers Lambda, gamma = 5, y0a = 40 um.
# Thesis: v decreases with Lambda and increases with lambda (square-root taper recommended).
title: "Fig 3-33: velocity vs lambda for several Lambda, gamma = 5, y0a = 40 um"
fluid: {viscosity: 1 Pa*s}
head: {radius: 25 um}
flagellum: {length: 180 um, diameter: 25 um, taper: 0.9, taper_power: 1}
material: {youngs_modulus: 10 MPa, density: 1200 kg/m^3, loss_factor: 5}
actuation:
  frequency: 4600 Hz
  head_motion: {y0a: 40 um, theta0a: 0 rad, phi_h: 180 deg}
scan:
  parameter: flagellum.taper
  values: {start: 0, stop: 0.95, num: 39}
series:
  - {label: "Lambda = 0.5", set: {flagellum.taper_power: 0.5}}
  - {label: "Lambda = 1", set: {flagellum.taper_power: 1}}
  - {label: "Lambda = 2", set: {flagellum.taper_power: 2}}
  - {label: "Lambda = 3", set: {flagellum.taper_power: 3}}
