title: "Sec 4.2 / Fig 4-3 with 3D nonlocal slender-body hydrodynamics: sperm-like swimmer, sphere head and tapered flagellum, W_z = 20 um (thesis 2D FSI: F_a = 4 uN, V = 5537 um/s at y0a = 20 um)"
# Sec 4.2: R_H = 20 um, W_y = W_y0 (1 - lambda X), W_y0 = 20 um, lambda = 0.9, W_z = 20 um, L = 200 um,
# E = 10 MPa, eta = 10 Pa s, mu = 0.1 Pa s, f = 1 kHz; the force acts at the head's centre. The thesis's
# head is a cylinder in its 2D FSI; in 3D it is a sphere of the same radius (the nearest body the 3D model
# has: a disc of depth 20 um and radius 20 um would drag about 0.9 of it, Happel & Brenner's oblate forms).
fluid: {viscosity: 0.1 Pa*s}
head: {shape: sphere, radius: 20 um}
flagellum: {length: 200 um, section: rectangular, width: 20 um, depth: 20 um, taper: 0.9}
material: {youngs_modulus: 10 MPa, viscosity: 10 Pa*s}
drag: {model: sbt3d}
actuation:
  frequency: 1000 Hz
  force_y: {amplitude: 4 uN, phase: 0 deg}
  target_y0a: 20 um
numerics: {bars: 40, periods: 25, velocity_periods: 5}
