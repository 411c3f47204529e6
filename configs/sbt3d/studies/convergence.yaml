# The Sec 4.2 uniform headless swimmer (../sec4-2-uniform.yaml) in 3D: convergence in the bars N, in the
# Gauss points per blob, and in the integrator's rtol (REPRODUCTION.md, issue #17).
title: 'Sec 4.2 uniform headless with 3D slender-body hydrodynamics: convergence in N, quadrature and rtol'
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
  - {label: "N = 40", set: {}}
  - {label: "N = 20", set: {numerics.bars: 20}}
  - {label: "N = 80", set: {numerics.bars: 80}}
  - {label: "N = 10", set: {numerics.bars: 10}}
  - {label: "N = 10, 8 points per blob", set: {numerics.bars: 10, drag.points_per_blob: 8.0}}
  - {label: "rtol 1e-7", set: {numerics.rtol: 1.0e-7}}
  - {label: "local (RFT, equivalent radii)", set: {drag.interaction: local}}
  - {label: "wall 50 um below", set: {drag.wall_distance: 50 um}}
  - {label: "wall 100 um below", set: {drag.wall_distance: 100 um}}
