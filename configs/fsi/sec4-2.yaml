title: "Sec 4.2 / 4.6-4.7: one K per FSI case of Sec 4.2 (thesis: 3.2 and 5.2), second moment out_of_plane"
# Both FSI velocities of Sec 4.2 with their parameters (sec4-2.csv); one K per case (mode per_case).
# The thesis takes K = 3.2 (uniform headless, Fig 4-14) and 5.2 (sperm-like, Fig 4-18).
base: ../fig4-3.yaml
fsi:
  table: sec4-2.csv
  columns: {head: head.shape, RH_um: head.radius, L_um: flagellum.length, Wy0_um: flagellum.width,
            Wz_um: flagellum.depth, lambda: flagellum.taper, f_Hz: actuation.frequency,
            E_MPa: material.youngs_modulus, mu_Pa_s: fluid.viscosity, y0a_um: actuation.target_y0a}
  ignore_columns: [Fa_uN]
fit: {mode: per_case, K_start: 3.0, v_rtol: 1e-4}
