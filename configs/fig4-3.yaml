title: "Fig 4-3 / Sec 4.2: sperm-like swimmer with a cylindrical head, tapered flagellum (FSI: 5537 um/s at y0a = 20 um)"
# Sec 4.2: W_z = 20 um, cylindrical head R_H = 20 um (2D: Eq 4.28/4.29 with W_z), tapered flagellum
# L = 200 um, W_y = W_y0 (1 - lambda X), W_y0 = 20 um, lambda = 0.9; E = 10 MPa, eta = 10 Pa s,
# mu = 0.1 Pa s, f = 1000 Hz; the FSI applies 4 uN at the head for y0a = 20 um and reaches 5537 um/s.
# Sec 4.7 takes K = 5.2 for this swimmer (Fig 4-18); the head Reynolds number of Eq 4.28 uses
# rho_0 = 1000 kg/m^3 and U = 1 mm/s as the thesis does. Second moment: the thesis's convention
# (out_of_plane, see REPRODUCTION.md and configs/fig4-2.yaml).
fluid: {viscosity: 0.1 Pa*s, density: 1000 kg/m^3}
head: {shape: cylinder, radius: 20 um, reynolds_speed: 1 mm/s}
flagellum: {length: 200 um, section: rectangular, width: 20 um, depth: 20 um, taper: 0.9, second_moment: out_of_plane}
material: {youngs_modulus: 10 MPa, viscosity: 10 Pa*s}
drag: {model: crft, K: 5.2}
actuation:
  frequency: 1000 Hz
  force_y: {amplitude: 4 uN, phase: 0 deg}
  target_y0a: 20 um
numerics: {bars: 20, periods: 25, velocity_periods: 5}
