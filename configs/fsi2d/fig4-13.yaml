title: "Fig 4-13 with afms's own 2D FSI: K(beta), beta = mu f / E through f, E and mu"
# Table 4-1 rows 9-11 (published: three rational forms in beta x 1e6); the thesis: the three collapse onto one
# curve for beta = 5-20 (x 1e-6) and part above 20, f leaning upwards.
base: k-studies/base.yaml
fsi:
  table: k-studies/fig4-13.csv
  columns: {head: head.shape, RH_um: head.radius, L_um: flagellum.length, Wy0_um: flagellum.width,
            Wz_um: flagellum.depth, lambda: flagellum.taper, f_Hz: actuation.frequency,
            E_MPa: material.youngs_modulus, mu_Pa_s: fluid.viscosity}
  model:                # afms's 2D FSI (REPRODUCTION.md, issue #16): h = 2 um with Richardson, no-slip box
    from: stokes2d
    drag: {spacing: 2 um, domain: [2000 um, 500 um], walls: no_slip, wall_spacing: 5 um, resolution_check: false}
    set: {numerics.rtol: 1.0e-5}
fit: {mode: per_case, K_start: 3.0, v_rtol: 1.0e-3}   # the FSI's own accuracy is 0.35 % (h) and 0.09 % (rtol)
regression:
  - name: fig4-13-beta-f
    x: beta
    form: rational
    scale: 1.0e-6
    rows: [f500, f1000, f2000, f3500, f5000, f7000]
    published: {from: ../k-formulas/table4-1.yaml, name: fig4-13-beta-f}
  - name: fig4-13-beta-E
    x: beta
    form: rational
    scale: 1.0e-6
    rows: [E3, E5, E10, E20, E40, E70]
    published: {from: ../k-formulas/table4-1.yaml, name: fig4-13-beta-E}
  - name: fig4-13-beta-mu
    x: beta
    form: rational
    scale: 1.0e-6
    rows: [mu0.05, mu0.1, mu0.2, mu0.35, mu0.5, mu0.7]
    published: {from: ../k-formulas/table4-1.yaml, name: fig4-13-beta-mu}
