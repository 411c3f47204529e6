title: "K of the Sec 4.2 swimmers and one row of each Table 4-1 study against afms's 3D slender-body model"
# The rows of k-domain-*.yaml with their heads as spheres (sbt3d's heads are spheres; CRFT takes the same sphere,
# 6 pi mu R_H), in unbounded fluid. CRFT out_of_plane as the studies; the 3D flagellum bends in its plane.
base: k-studies/base.yaml
fsi:
  table: k-studies/reference-rows-sphere.csv
  columns: {head: head.shape, RH_um: head.radius, L_um: flagellum.length, Wy0_um: flagellum.width,
            Wz_um: flagellum.depth, lambda: flagellum.taper, f_Hz: actuation.frequency,
            E_MPa: material.youngs_modulus, mu_Pa_s: fluid.viscosity}
  model:
    from: sbt3d
    set: {numerics.rtol: 1.0e-5}
fit: {mode: per_case, K_start: 3.0, v_rtol: 1.0e-3}
