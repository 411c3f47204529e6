title: "Does K double from L = 200 to 400 um? CRFT against afms's 3D slender-body model (Figs 4-10 and 4-11)"
# alpha = 0.05-0.07 at L = 200 and 400 um, R_H = W_z = 20 um, sphere heads in both models, unbounded fluid.
# CRFT out_of_plane as the studies; the 3D flagellum bends in its plane.
base: k-studies/base.yaml
fsi:
  table: k-studies/length-sphere.csv
  columns: {head: head.shape, RH_um: head.radius, L_um: flagellum.length, Wy0_um: flagellum.width,
            Wz_um: flagellum.depth, lambda: flagellum.taper, f_Hz: actuation.frequency,
            E_MPa: material.youngs_modulus, mu_Pa_s: fluid.viscosity}
  model:
    from: sbt3d
    set: {numerics.rtol: 1.0e-5}
fit: {mode: per_case, K_start: 3.0, v_rtol: 1.0e-3}
