title: "Sec 4.7 with afms's own 2D FSI: CRFT against the FSI trajectories of the three verification swimmers over 40 periods"
# Figs 4-14 to 4-19: the head's position error |r_CRFT - r_FSI| / L over periods 20-25 and over 40 periods, with
# the K fitted to V_ave over periods 20-25 (the thesis: K = 3.2, 6.3, 5.2 within 5 % in V; errors below 4 % of L).
base: k-studies/base.yaml
fsi:
  table: k-studies/sec4-7.csv
  columns: {head: head.shape, RH_um: head.radius, L_um: flagellum.length, Wy0_um: flagellum.width,
            Wz_um: flagellum.depth, lambda: flagellum.taper, f_Hz: actuation.frequency,
            E_MPa: material.youngs_modulus, mu_Pa_s: fluid.viscosity,
            periods: numerics.periods}
  model:                # afms's 2D FSI (REPRODUCTION.md, issue #16): h = 2 um with Richardson, no-slip box
    from: stokes2d
    drag: {spacing: 2 um, domain: [2000 um, 500 um], walls: no_slip, wall_spacing: 5 um, resolution_check: false}
    set: {numerics.rtol: 1.0e-5}
  velocity_periods: [20, 25]
fit: {mode: per_case, K_start: 3.0, v_rtol: 1.0e-3}
