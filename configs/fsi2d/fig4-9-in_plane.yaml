title: "Fig 4-9 with afms's own 2D FSI, CRFT under the in-plane bending I = W_z W_y^3 / 12: K(alpha), W_z = 20 and 40 um"
# The FSI runs of fig4-9.yaml (the same reference cases, solved once), CRFT refitted under the physical in-plane
# bending (the 2D FSI's own), to show what the convention does to K(alpha). Table 4-1 holds for out_of_plane,
# so no published formula is compared here.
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
fit: {mode: per_case, K_start: 0.0, v_rtol: 1.0e-3, second_moment: in_plane}   # the FSI's own accuracy is 0.35 % (h) and 0.09 % (rtol)
regression:
  - name: fig4-9-headless-Wz20-in_plane
    x: alpha
    form: linear
    rows: [Wz20-a0.050, Wz20-a0.055, Wz20-a0.060, Wz20-a0.065, Wz20-a0.070]
  - name: fig4-9-headless-Wz40-in_plane
    x: alpha
    form: linear
    rows: [Wz40-a0.050, Wz40-a0.055, Wz40-a0.060, Wz40-a0.065, Wz40-a0.070]
