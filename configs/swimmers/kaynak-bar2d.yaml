# The PEG swimmer of Kaynak et al. [7] as afms's bar-joint model, in the thesis's Table 5-1 FSI setting (fluid
# 20 Pa s, the viscosity the thesis chose, Sec 5.5). The thesis states only the amplitudes and velocities of
# Table 5-1; the rest is afms's assumption (REPRODUCTION.md, note J): the Sec 3.9 / 4.5 swimmer, L = 180 um,
# W_y0 = 25 um, lambda = 0.9, E = 10 MPa, loss factor 5 at 4.6 kHz (eta = 1730 Pa s, as Sec 4.5), a cylinder
# head R_H = 25 um, depth W_z = 25 um (the FSI is 2D), f = 4600 Hz. Used by configs/fsi/table5-1.yaml (the
# K fit) and configs/table5-1.yaml (afms compare-exp).
title: "Kaynak et al.'s PEG swimmer, bar-joint model, fluid 20 Pa s"
fluid: {viscosity: 20 Pa*s, density: 1000 kg/m^3}
head: {shape: cylinder, radius: 25 um, reynolds_speed: 1 mm/s}
flagellum: {length: 180 um, section: rectangular, width: 25 um, depth: 25 um, taper: 0.9, second_moment: out_of_plane}
material: {youngs_modulus: 10 MPa, viscosity: 1730 Pa*s}
drag: {model: crft, K: 3}
actuation:
  frequency: 4600 Hz
  force_y: {amplitude: 4 mN, phase: 0 deg}
  target_y0a: 12 um
numerics: {bars: 20, periods: 25, velocity_periods: 5}
