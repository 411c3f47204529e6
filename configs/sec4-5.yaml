title: "Sec 4.5: the Fig 3-30 swimmer as a bar-joint model (N = 20), F_a solved for y0a = 20 um"
# Sec 4.5: circular tapered flagellum (W_y0 = 25 um, lambda = 0.9), L = 180 um, spherical head R_H = 25 um
# (c_H = 6 pi mu R_H, Eq 4.40; c_HR = 0), K = 0, u = 0, F_x = 0, F_y = F_a cos wt, tau = 0, f = 4600 Hz,
# E = 10 MPa, eta = 1730 Pa s, mu = 1 Pa s; the thesis gives F_a = 344 uN for y0a = 20 um. V_ave is the
# head's displacement in the fifth period times f.
fluid: {viscosity: 1 Pa*s}
head: {shape: sphere, radius: 25 um, rotational_drag: none}
flagellum: {length: 180 um, section: circular, width: 25 um, taper: 0.9}
material: {youngs_modulus: 10 MPa, viscosity: 1730 Pa*s}
drag: {model: crft, K: 0}
actuation:
  frequency: 4600 Hz
  force_y: {amplitude: 344 uN, phase: 0 deg}
  target_y0a: 20 um
numerics: {bars: 20, periods: 5, velocity_periods: 1}
