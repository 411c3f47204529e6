title: "Sec 4.6 with afms's own 2D FSI: does y0a or eta move K? (the Sec 4.2 uniform headless strip)"
# The thesis (Sec 4.6): "y0a and eta hardly affect the determination of K". Five FSI runs, CRFT out_of_plane.
base: k-studies/base.yaml
fsi:
  table: k-studies/claims.csv
  columns: {head: head.shape, RH_um: head.radius, L_um: flagellum.length, Wy0_um: flagellum.width,
            Wz_um: flagellum.depth, lambda: flagellum.taper, f_Hz: actuation.frequency,
            E_MPa: material.youngs_modulus, mu_Pa_s: fluid.viscosity,
            y0a_um: actuation.target_y0a, eta_Pa_s: material.viscosity}
  model:                # afms's 2D FSI (REPRODUCTION.md, issue #16): h = 2 um with Richardson, no-slip box
    from: stokes2d
    drag: {spacing: 2 um, domain: [2000 um, 500 um], walls: no_slip, wall_spacing: 5 um, resolution_check: false}
    set: {numerics.rtol: 1.0e-5}
fit: {mode: per_case, K_start: 3.0, v_rtol: 1.0e-3}
