title: "Sec 4.2 / Fig 4-2 with 3D nonlocal slender-body hydrodynamics: uniform headless flagellum, W_z = 40 um (thesis 2D FSI: F_a = 2.7 uN, V = 383.4 um/s at y0a = 20 um)"
# Sec 4.2: L = 200 um, W_y = 12 um, W_z = 40 um, E = 10 MPa, eta = 10 Pa s, mu = 0.1 Pa s, f = 1 kHz, no head;
# the force acts at the driven (root) end. The 3D model has the swimmer's real depth: bending E W_z W_y^3 / 12
# (in-plane, no plane strain), the fluid unbounded, the section's equivalent radii from its inner problems
# (physics.sections: a_t 14.85, a_n 19.03, a_z 12.25 um).
fluid: {viscosity: 0.1 Pa*s}
head: {shape: none}
flagellum: {length: 200 um, section: rectangular, width: 12 um, depth: 40 um}
material: {youngs_modulus: 10 MPa, viscosity: 10 Pa*s}
drag: {model: sbt3d}
actuation:
  frequency: 1000 Hz
  force_y: {amplitude: 2.7 uN, phase: 0 deg}
  target_y0a: 20 um
numerics: {bars: 40, periods: 25, velocity_periods: 5}
