title: "Fig 4-8 / Sec 4.6: K of the uniform headless flagellum against the FSI's 383.4 um/s"
# Sec 4.6: N = 20, y0a = 20 um; the thesis sweeps K from 0.1 to 100 and finds the error's sharp minimum
# (< 1 %) at K = 3.2. afms brackets the root of V_CRFT(K) - V_FSI and narrows it with brentq, and draws
# V_CRFT over the same K range (scan) for the figure. The base is the Fig 4-3 case; the FSI row sets the
# headless uniform swimmer (W_y = 12 um, W_z = 40 um). Second moment: the thesis's convention
# (out_of_plane, note H); configs/fsi/sec4-2-in-plane.yaml refits under in_plane.
base: ../fig4-3.yaml
fsi:
  table: sec4-2.csv
  rows: [uniform-headless]
  columns: {head: head.shape, RH_um: head.radius, L_um: flagellum.length, Wy0_um: flagellum.width,
            Wz_um: flagellum.depth, lambda: flagellum.taper, f_Hz: actuation.frequency,
            E_MPa: material.youngs_modulus, mu_Pa_s: fluid.viscosity, y0a_um: actuation.target_y0a}
  ignore_columns: [Fa_uN]
fit: {mode: per_case, K_start: 3.0, v_rtol: 1e-4}
scan: {K: [0.1, 100], points: 13, spacing: log}
