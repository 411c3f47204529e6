title: "The CRFT K that matches afms's 3D slender-body model for the Sec 4.2 swimmers across Table 4-1 parameters, second moment out_of_plane (the convention the thesis's K values hold for, note H)"
# configs/fsi2d/k-ours-in_plane.yaml with the 3D model's velocities (k-study.csv) instead of the 2D FSI's: one K
# per row, the CRFT bar-joint swimmer (N = 20, the thesis's) with the row's head (a sphere, Eq 4.40, or none)
# and the out-of-plane bending W_y W_z^3 / 12 of the thesis's K values. REPRODUCTION.md, issue #17, note N.
base: ../fig4-3.yaml
fsi:
  table: k-study.csv
  columns: {head: head.shape, RH_um: head.radius, L_um: flagellum.length, Wy0_um: flagellum.width,
            Wz_um: flagellum.depth, lambda: flagellum.taper, f_Hz: actuation.frequency,
            E_MPa: material.youngs_modulus, mu_Pa_s: fluid.viscosity, y0a_um: actuation.target_y0a}
  ignore_columns: [Fa_uN]
fit: {mode: per_case, K_start: 3.0, v_rtol: 1e-4, second_moment: out_of_plane}
