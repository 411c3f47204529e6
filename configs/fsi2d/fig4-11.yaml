title: "Fig 4-11 with afms's own 2D FSI: K(alpha) at L = 400 um, R_H = W_z = 20 um"
# Table 4-1 row 7 (published: K = 39.27 alpha + 3.854), alpha = W_y / L = 0.05-0.1, the 2D FSI at h = 4 um (+0.67 %
# in V for the Sec 4.2 strip, issue #16; W_y >= 20 um here, and a 400 um outline at h = 2 um costs 4 times more).
base: k-studies/base.yaml
fsi:
  table: k-studies/fig4-11.csv
  columns: {head: head.shape, RH_um: head.radius, L_um: flagellum.length, Wy0_um: flagellum.width,
            Wz_um: flagellum.depth, lambda: flagellum.taper, f_Hz: actuation.frequency,
            E_MPa: material.youngs_modulus, mu_Pa_s: fluid.viscosity}
  model:                # afms's 2D FSI (REPRODUCTION.md, issue #16): h = 2 um with Richardson, no-slip box
    from: stokes2d
    drag: {spacing: 4 um, domain: [2000 um, 500 um], walls: no_slip, wall_spacing: 5 um, resolution_check: false}
    set: {numerics.rtol: 1.0e-5}
fit: {mode: per_case, K_start: 3.0, v_rtol: 1.0e-3}   # the FSI's own accuracy is 0.35 % (h) and 0.09 % (rtol)
regression:
  - name: fig4-11-L400-RH20-Wz20
    x: alpha
    form: linear
    rows: [L400-a0.050, L400-a0.065, L400-a0.085, L400-a0.100]
    published: {from: ../k-formulas/table4-1.yaml, name: fig4-11-L400-RH20-Wz20}
