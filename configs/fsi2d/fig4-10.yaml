title: "Fig 4-10 with afms's own 2D FSI: K(alpha) of the uniform flagellum with a disc head, R_H = 10 and 20 um, W_z = 20 and 40 um"
# Table 4-1 rows 3-6 (published: 7 alpha - 0.72, read as 70 alpha - 0.72 in REPRODUCTION.md note J; 90 alpha + 3.32;
# 72 alpha - 0.5; 86 alpha + 3.84).
base: k-studies/base.yaml
fsi:
  table: k-studies/fig4-10.csv
  columns: {head: head.shape, RH_um: head.radius, L_um: flagellum.length, Wy0_um: flagellum.width,
            Wz_um: flagellum.depth, lambda: flagellum.taper, f_Hz: actuation.frequency,
            E_MPa: material.youngs_modulus, mu_Pa_s: fluid.viscosity}
  model:                # afms's 2D FSI (REPRODUCTION.md, issue #16): h = 2 um with Richardson, no-slip box
    from: stokes2d
    drag: {spacing: 2 um, domain: [2000 um, 500 um], walls: no_slip, wall_spacing: 5 um, resolution_check: false}
    set: {numerics.rtol: 1.0e-5}
fit: {mode: per_case, K_start: 3.0, v_rtol: 1.0e-3}   # the FSI's own accuracy is 0.35 % (h) and 0.09 % (rtol)
regression:
  - name: fig4-10-RH10-Wz20
    x: alpha
    form: linear
    rows: [RH10-Wz20-a0.050, RH10-Wz20-a0.055, RH10-Wz20-a0.060, RH10-Wz20-a0.065, RH10-Wz20-a0.070]
    published: {from: ../k-formulas/table4-1.yaml, name: fig4-10-RH10-Wz20-read-70alpha}
  - name: fig4-10-RH10-Wz40
    x: alpha
    form: linear
    rows: [RH10-Wz40-a0.050, RH10-Wz40-a0.055, RH10-Wz40-a0.060, RH10-Wz40-a0.065, RH10-Wz40-a0.070]
    published: {from: ../k-formulas/table4-1.yaml, name: fig4-10-RH10-Wz40}
  - name: fig4-10-RH20-Wz20
    x: alpha
    form: linear
    rows: [RH20-Wz20-a0.050, RH20-Wz20-a0.055, RH20-Wz20-a0.060, RH20-Wz20-a0.065, RH20-Wz20-a0.070]
    published: {from: ../k-formulas/table4-1.yaml, name: fig4-10-RH20-Wz20}
  - name: fig4-10-RH20-Wz40
    x: alpha
    form: linear
    rows: [RH20-Wz40-a0.050, RH20-Wz40-a0.055, RH20-Wz40-a0.060, RH20-Wz40-a0.065, RH20-Wz40-a0.070]
    published: {from: ../k-formulas/table4-1.yaml, name: fig4-10-RH20-Wz40}
