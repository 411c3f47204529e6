title: "Sec 4.2 uniform headless swimmer in CRFT, its K taken on demand from afms's own 2D FSI (K: {from: stokes2d})"
# The swimmer of configs/fsi2d/sec4-2-uniform.yaml (L = 200 um, W_y = 12 um, W_z = 40 um, E = 10 MPa,
# eta = 10 Pa s, mu = 0.1 Pa s, f = 1 kHz, y0a = 20 um), run with CRFT. drag.K: {from: stokes2d} first solves
# this swimmer and actuation in the 2D FSI (once: the reference is a bar2d run in the run store), then finds the
# K that makes CRFT's V_ave over the last 5 periods equal the FSI's (to v_rtol), keeps it in runs/k/, and runs
# CRFT with it. drag.K and drag.K_source in the summary say which K and against what (the box, the walls, the
# FSI's V_ave and its run). The series gives both second-moment conventions of CRFT; the reference bends in its
# plane in both (second_moment: in_plane, a 2D solid's), so it is solved once.
fluid: {viscosity: 0.1 Pa*s, density: 1000 kg/m^3}
head: {shape: none}
flagellum: {length: 200 um, section: rectangular, width: 12 um, depth: 40 um, second_moment: out_of_plane}
material: {youngs_modulus: 10 MPa, viscosity: 10 Pa*s}
drag:
  model: crft
  K:
    from: stokes2d
    drag: {spacing: 2 um, domain: [2000 um, 500 um], walls: no_slip, wall_spacing: 5 um, resolution_check: false}
    set: {numerics.rtol: 1.0e-5}
    v_rtol: 1.0e-4
actuation:
  frequency: 1000 Hz
  force_y: {amplitude: 2.7 uN, phase: 0 deg}
  target_y0a: 20 um
numerics: {bars: 20, periods: 25, velocity_periods: 5}
series:
  - {label: "I = W_y W_z^3/12 (the thesis's K convention)", set: {flagellum.second_moment: out_of_plane}}
  - {label: "I = W_z W_y^3/12 (in-plane bending)", set: {flagellum.second_moment: in_plane}}
