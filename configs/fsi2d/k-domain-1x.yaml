title: "K of the Sec 4.2 swimmers and one row of each Table 4-1 study against afms's 2D FSI in a 1x box"
# The thesis's 2000 x 500 um box times 1 (no-slip walls; wall spacing scaled with the box, as
# configs/fsi2d/studies/domain.yaml). A 2D K holds for its box: compare k-domain-1x/2x/4x.yaml and k-sbt3d.yaml.
base: k-studies/base.yaml
fsi:
  table: k-studies/reference-rows.csv
  columns: {head: head.shape, RH_um: head.radius, L_um: flagellum.length, Wy0_um: flagellum.width,
            Wz_um: flagellum.depth, lambda: flagellum.taper, f_Hz: actuation.frequency,
            E_MPa: material.youngs_modulus, mu_Pa_s: fluid.viscosity}
  model:                # afms's 2D FSI (REPRODUCTION.md, issue #16): h = 2 um with Richardson, no-slip box
    from: stokes2d
    drag: {spacing: 2 um, domain: [2000 um, 500 um], walls: no_slip, wall_spacing: 5 um, resolution_check: false}
    set: {numerics.rtol: 1.0e-5}
fit: {mode: per_case, K_start: 3.0, v_rtol: 1.0e-3}   # the FSI's own accuracy is 0.35 % (h) and 0.09 % (rtol)
