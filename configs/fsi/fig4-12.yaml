title: "Fig 4-12 / Sec 4.6: direct-K against effective-K for the tapered sperm-like swimmer (lambda = 0.9)"
# Sec 4.6: the direct-K method gives each bar the K of the uniform-flagellum formula at its own slenderness
# alpha_i = W_yi / L; the effective-K method fits one K for all bars. The thesis reports the direct-K error
# "around 12 %" for lambda > 0.2, over 90 % for the RFT (K = 0), and the effective K = -1.29 lambda + 6.43
# (5.27 at lambda = 0.9; Sec 4.7 uses 5.2). The only FSI velocity of a tapered swimmer in the text is
# Sec 4.2's 5537 um/s at lambda = 0.9, so this reproduces the lambda = 0.9 point of Fig 4-12. The formula:
# Table 4-1's K = 72 alpha - 0.5 (L = 200 um, R_H = W_z = 20 um, Fig 4-10/4-11); the bars' alpha reach
# beyond its fitted range 0.05-0.07 (a warning says so), as they must for lambda = 0.9.
base: ../fig4-3.yaml
fsi:
  table: sec4-2.csv
  rows: [sperm-like]
  columns: {head: head.shape, RH_um: head.radius, L_um: flagellum.length, Wy0_um: flagellum.width,
            Wz_um: flagellum.depth, lambda: flagellum.taper, f_Hz: actuation.frequency,
            E_MPa: material.youngs_modulus, mu_Pa_s: fluid.viscosity, y0a_um: actuation.target_y0a}
  ignore_columns: [Fa_uN]
fit:
  mode: per_bar
  K_formula: {from: ../k-formulas/table4-1.yaml, name: fig4-10-RH20-Wz20}
  K_start: 5.0
  v_rtol: 1e-4
