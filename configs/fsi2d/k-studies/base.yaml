title: "CRFT base of the Chapter 4 K studies with afms's own FSI (Figs 4-9 to 4-13, Sec 4.7)"
# Every row of configs/fsi2d/k-studies/*.csv sets head, R_H, L, W_y0, W_z, lambda, f, E and mu; the rest is
# Table 4-1's: eta = 10 Pa s, y0a = 20 um (the force is solved for it), N = 20, 25 periods, V_ave over
# periods 20-25. A disc head is Eq 4.28/4.29 with W_z in CRFT (Reynolds number with rho_0 = 1000 kg/m^3 and
# U = 1 mm/s, as configs/fig4-3.yaml). The thesis's K holds for the second moment I = W_y W_z^3 / 12
# (out_of_plane, REPRODUCTION.md note H), so CRFT is fitted under that convention; the 2D FSI it is fitted
# to bends in its plane (plane strain, nu = 0.4), as a 2D solid does. One base for all studies lets a row
# that two studies share (the Sec 4.2 strip is a Fig 4-9 row) be solved once: its FSI run is the same case.
fluid: {viscosity: 0.1 Pa*s, density: 1000 kg/m^3}
head: {shape: cylinder, radius: 20 um, reynolds_speed: 1 mm/s}
flagellum: {length: 200 um, section: rectangular, width: 12 um, depth: 20 um, second_moment: out_of_plane}
material: {youngs_modulus: 10 MPa, viscosity: 10 Pa*s}
drag: {model: crft, K: 3.0}
actuation:
  frequency: 1000 Hz
  force_y: {amplitude: 3 uN, phase: 0 deg}
  target_y0a: 20 um
numerics: {bars: 20, periods: 25, velocity_periods: 5}
