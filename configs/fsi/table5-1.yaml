title: "Table 5-1: K for the PEG swimmer's FSI velocities at five head amplitudes (fluid 20 Pa s), one K per case and one shared"
# The FSI of Table 5-1 reproduces Kaynak et al.'s swimmer [7] in a 20 Pa s fluid; the thesis states only the
# amplitudes and velocities. afms assumes the swimmer of Sec 3.9 / 4.5 (Fig 3-30, the same experiments):
# L = 180 um, W_y0 = 25 um, lambda = 0.9, E = 10 MPa, loss factor 5 at 4.6 kHz (eta = 1730 Pa s, as Sec 4.5),
# with a cylindrical head R_H = 25 um and depth W_z = 25 um (the FSI is 2D), f = 4600 Hz. Every one of these
# is a decision recorded in REPRODUCTION.md, not a thesis number. mode shared also fits one K to all five.
base: ../swimmers/kaynak-bar2d.yaml
fsi:
  table: table5-1.csv
  columns: {y0a_um: actuation.target_y0a}
  ignore_columns: [V_exp_um_s]
fit: {mode: shared, v_rtol: 1e-3}
