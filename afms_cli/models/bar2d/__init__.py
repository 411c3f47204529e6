"""afms bar2d: the 2D bar-joint swimmer with corrected RFT (Chapter 4.3-4.5, Appendices B and C), in
2D Stokes flow (drag model stokes2d, afms's own version of the Sec 4.2 FSI), or with 3D nonlocal
slender-body hydrodynamics (drag model sbt3d).

The folder, in the order a solve goes through it:

- case.py: the case file's schema (Bar2DCase, the swimmer steer and fitk build on; Bar2DCommandCase, the
  case of `afms bar2d` itself) and its cross-section checks; a master curve's E and eta are derived here.
- model.py: the case in the solver's units of Appendix C (build_model -> Model: scales, actuation
  components, flow, root drive, drag and stiffness per bar; drag_coefficients, head_drag, bar_sections,
  bending_modulus, formula_regressor, sperm_number).
- hydrodynamics.py: drag model stokes2d, the whole outline in 2D Stokes flow (Stokes2DSpec,
  stokes2d_spec, factorised_walls, Stokes2D: the resistance matrix of the outline, its wall kernel,
  the flow fields; one_blas_thread; body_map, shared with sbt3d).
- slender.py: drag model sbt3d, the 3D slender-body line and sphere head (SBT3DSpec, sbt3d_spec,
  line_resolution, sbt3d_summary, SBT3D: the bodies' resistance from the inverse mobility).
- dynamics.py: the equations of motion (Dynamics: right-hand side, analytic Jacobian, prescribed root
  motion, the extra_head_torque hook; solve_spd).
- integrate.py: the time integration from rest (integrate -> Integration; LSODA with a BDF retry, or
  BDF / Radau; ATOL_FACTOR).
- measure.py: what a trajectory measures (measure -> Motion: V_ave, heading, y0a, settling, tethered
  thrust; period_thrusts, head_force_needed, body_angle).
- amplitude.py: the head force for a target y0a (solve_amplitude) and F_a (force_amplitude).
- validity.py: the validity warnings (validity).
- flowfields.py: what a stokes2d run adds (flow_fields, wall_gaps, resolution_check,
  hydrodynamics_summary).
- solve.py: solve_point -> PointResult, its tables and summary; case_label (a case in one line, for
  messages).
- plot.py: the run folder's plots (plot_run; reads tables only). describe.py: the lines the CLI prints
  (describe).

Public face: the registry names case:Bar2DCommandCase, solve:solve_point, plot:plot_run and
describe:describe; the workflows (steer, fitk, compare-exp) use Bar2DCase, build_model, Model, FlowField,
Dynamics, solve_spd, integrate, Integration, measure, solve_amplitude, force_amplitude, validity,
case_label, bar_sections and bending_modulus from their modules. The kernels are in afms_cli.physics
(bar_joint, bar_joint_full, crft, signals, stokes2d, outline2d, sbt3d, sections). Nothing is imported here: a cached answer imports case.py only.
"""
