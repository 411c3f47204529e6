title: "Fig 4-12 with afms's own 2D FSI: effective K and the direct-K error of the tapered flagellum, lambda = 0.1-0.9"
# Table 4-1 row 8 (published: effective K = -1.29 lambda + 6.43; direct-K V error about 12 % for lambda > 0.2, RFT
# over 90 %). The direct-K method gives each bar Table 4-1's K = 72 alpha - 0.5 (L = 200 um, R_H = W_z = 20 um) at
# its own slenderness, as configs/fsi/fig4-12.yaml; mode per_bar also fits the effective K of each row.
base: k-studies/base.yaml
fsi:
  table: k-studies/fig4-12.csv
  columns: {head: head.shape, RH_um: head.radius, L_um: flagellum.length, Wy0_um: flagellum.width,
            Wz_um: flagellum.depth, lambda: flagellum.taper, f_Hz: actuation.frequency,
            E_MPa: material.youngs_modulus, mu_Pa_s: fluid.viscosity}
  model:                # afms's 2D FSI (REPRODUCTION.md, issue #16): h = 2 um with Richardson, no-slip box
    from: stokes2d
    drag: {spacing: 2 um, domain: [2000 um, 500 um], walls: no_slip, wall_spacing: 5 um, resolution_check: false}
    set: {numerics.rtol: 1.0e-5}
fit:
  mode: per_bar
  K_formula: {from: ../k-formulas/table4-1.yaml, name: fig4-10-RH20-Wz20}
  K_start: 3.0
  v_rtol: 1.0e-3
regression:
  - name: fig4-12-taper
    x: lambda
    form: linear
    rows: [lambda0.1, lambda0.2, lambda0.3, lambda0.4, lambda0.5, lambda0.6, lambda0.7, lambda0.8, lambda0.9]
    published: {from: ../k-formulas/table4-1.yaml, name: fig4-12-taper}
