# The Sec 4.2 uniform headless swimmer in 3D across some Table 4-1 parameters: alpha = W_y / L, W_z, a head,
# L = 400 um, a taper, f (beta = mu f / E). Their V_ave at y0a = 20 um feed k-study.csv and k-study-fit.yaml:
# the CRFT K that matches the 3D model (REPRODUCTION.md, issue #17).
title: 'Sec 4.2 swimmers in 3D across Table 4-1 parameters (for the CRFT K that matches the 3D model)'
fluid: {viscosity: 0.1 Pa*s}
head: {shape: none}
flagellum: {length: 200 um, section: rectangular, width: 12 um, depth: 40 um}
material: {youngs_modulus: 10 MPa, viscosity: 10 Pa*s}
drag: {model: sbt3d}
actuation:
  frequency: 1000 Hz
  force_y: {amplitude: 4.8 uN, phase: 0 deg}
  target_y0a: 20 um
numerics: {bars: 40, periods: 25, velocity_periods: 5}
series:
  - {label: "uniform, alpha 0.06, W_z 40", set: {}}
  - {label: "alpha 0.05", set: {flagellum.width: 10 um}}
  - {label: "alpha 0.07", set: {flagellum.width: 14 um}}
  - {label: "W_z 20", set: {flagellum.depth: 20 um}}
  - {label: "sphere head R_H 20", set: {head.shape: sphere, head.radius: 20 um}}
  - {label: "L 400, alpha 0.06", set: {flagellum.length: 400 um, flagellum.width: 24 um, flagellum.depth: 40 um}}
  - {label: "taper 0.5", set: {flagellum.taper: 0.5}}
  - {label: "f 2000 Hz", set: {actuation.frequency: 2000 Hz}}
