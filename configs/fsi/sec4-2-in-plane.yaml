title: "Sec 4.2: the same fits with the in-plane bending second moment I = W_z W_y^3 / 12"
# sec4-2.yaml rerun under the other second-moment convention: one option, fit.second_moment.
# The thesis takes K = 3.2 (uniform headless, Fig 4-14) and 5.2 (sperm-like, Fig 4-18).
base: ../fig4-3.yaml
fsi:
  table: sec4-2.csv
  columns: {head: head.shape, RH_um: head.radius, L_um: flagellum.length, Wy0_um: flagellum.width,
            Wz_um: flagellum.depth, lambda: flagellum.taper, f_Hz: actuation.frequency,
            E_MPa: material.youngs_modulus, mu_Pa_s: fluid.viscosity, y0a_um: actuation.target_y0a}
  ignore_columns: [Fa_uN]
fit: {mode: per_case, K_start: 0.0, v_rtol: 1e-4, second_moment: in_plane}
