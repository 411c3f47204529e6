title: "Fig 4-2 / Sec 4.2 and 4.6: uniform headless flagellum, CRFT K = 3.2 (FSI: 383.4 um/s at y0a = 20 um)"
# Sec 4.2: L = 200 um, W_y = 12 um, W_z = 40 um, E = 10 MPa, eta = 10 Pa s, mu = 0.1 Pa s, f = 1000 Hz,
# no head; the FSI applies 2.7 uN at the right end to hold y0a = 20 um. Sec 4.6: N = 20 and K = 3.2 reproduce
# the FSI's 383.4 um/s within 1 %. afms solves F_a for y0a = 20 um (target_y0a) and integrates 25 periods
# (Sec 4.7 compares periods 20-25). The thesis's K holds with the second moment I = W_y W_z^3 / 12
# (out_of_plane, see REPRODUCTION.md); the series adds the in-plane bending I = W_z W_y^3 / 12.
fluid: {viscosity: 0.1 Pa*s}
head: {shape: none}
flagellum: {length: 200 um, section: rectangular, width: 12 um, depth: 40 um, second_moment: out_of_plane}
material: {youngs_modulus: 10 MPa, viscosity: 10 Pa*s}
drag: {model: crft, K: 3.2}
actuation:
  frequency: 1000 Hz
  force_y: {amplitude: 2.7 uN, phase: 0 deg}
  target_y0a: 20 um
numerics: {bars: 20, periods: 25, velocity_periods: 5}
series:
  - {label: "I = W_y W_z^3/12 (thesis K)", set: {flagellum.second_moment: out_of_plane}}
  - {label: "I = W_z W_y^3/12 (in-plane bending)", set: {flagellum.second_moment: in_plane}}
