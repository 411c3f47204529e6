title: "Fig 4-9 with afms's own 2D FSI: K(alpha) of the uniform headless flagellum, W_z = 20 and 40 um"
# Table 4-1 rows 1-2 (published: K = -104 alpha + 6.08 and -204 alpha + 15.32). Ten FSI runs, then CRFT's K
# for each (second moment out_of_plane, the thesis's convention), regressed on alpha beside the published form.
base: k-studies/base.yaml
fsi:
  table: k-studies/fig4-9.csv
  columns: {head: head.shape, RH_um: head.radius, L_um: flagellum.length, Wy0_um: flagellum.width,
            Wz_um: flagellum.depth, lambda: flagellum.taper, f_Hz: actuation.frequency,
            E_MPa: material.youngs_modulus, mu_Pa_s: fluid.viscosity}
  model:                # afms's 2D FSI (REPRODUCTION.md, issue #16): h = 2 um with Richardson, no-slip box
    from: stokes2d
    drag: {spacing: 2 um, domain: [2000 um, 500 um], walls: no_slip, wall_spacing: 5 um, resolution_check: false}
    set: {numerics.rtol: 1.0e-5}
fit: {mode: per_case, K_start: 3.0, v_rtol: 1.0e-3}   # the FSI's own accuracy is 0.35 % (h) and 0.09 % (rtol)
regression:
  - name: fig4-9-headless-Wz20
    x: alpha
    form: linear
    rows: [Wz20-a0.050, Wz20-a0.055, Wz20-a0.060, Wz20-a0.065, Wz20-a0.070]
    published: {from: ../k-formulas/table4-1.yaml, name: fig4-9-headless-Wz20}
  - name: fig4-9-headless-Wz40
    x: alpha
    form: linear
    rows: [Wz40-a0.050, Wz40-a0.055, Wz40-a0.060, Wz40-a0.065, Wz40-a0.070]
    published: {from: ../k-formulas/table4-1.yaml, name: fig4-9-headless-Wz40}
