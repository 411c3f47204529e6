"""`afms bar2d`: the 2D bar-joint swimmer with corrected RFT (Chapter 4.3-4.5, Appendices B and C).

This module owns `solve_point` (the registry's afms_cli.models.bar2d.solve:solve_point: a validated case ->
PointResult), the tables and the summary a run writes, and `case_label` (a case's parameters in one line,
for messages). The steps it calls live beside it:

- model.build_model: the case in the units of Appendix C (drag, head drag, stiffness per bar);
- integrate.integrate: from rest over numerics.periods (LSODA, or BDF / Radau), of dynamics.Dynamics;
- measure.measure: V_ave, heading, y0a, settling, tethered thrust (Sec 4.5); measure.body_angle;
- amplitude.solve_amplitude (target_y0a) and amplitude.force_amplitude (F_a);
- validity.validity: the warnings.

Reported beside the measurements: Sp = L (omega c_perp / (E I))^(1/4) at the root (Eq 3.47 with bar 1's
c_perp and E I, as beam1d's); the bar-joint model is massless, so omega_ns (Eq 3.48) is 0. beta = mu f / E
is reported only when E is given (not with a bending_stiffness). thrust_N only for a tethered run; nlu for
BDF and Radau, integrator_fallbacks for LSODA; head_reynolds for a cylinder head.
"""

from __future__ import annotations

import math
from typing import Callable

import numpy as np

from afms_cli.errors import SolverError
from afms_cli.models.bar2d.amplitude import force_amplitude, solve_amplitude
from afms_cli.models.bar2d.case import Bar2DCase
from afms_cli.models.bar2d.flowfields import (
    flow_fields,
    hydrodynamics_summary,
    resolution_check,
    wall_gaps,
)
from afms_cli.models.bar2d.hydrodynamics import Stokes2D, one_blas_thread
from afms_cli.models.bar2d.integrate import Integration, integrate
from afms_cli.models.bar2d.measure import body_angle, measure
from afms_cli.models.bar2d.model import Model, build_model, sperm_number
from afms_cli.models.bar2d.slender import sbt3d_summary
from afms_cli.models.bar2d.validity import validity
from afms_cli.models.base import PointResult, naming_the_case
from afms_cli.physics import bar_joint
from afms_cli.schema.k_formula import KFormula
from afms_cli.schema.k_source import KFromModel


def case_label(case: Bar2DCase) -> str:
    """A one-line description of a case's parameters, for error messages ('N=20, L=... m, ..., drag crft K=5.2')."""
    fl, m, d = case.flagellum, case.material, case.drag
    K = f"{d.K.form} K({d.K.x}) {d.K.name or ''}".rstrip() if isinstance(d.K, KFormula) else d.K
    K = f"from {d.K.source}" if isinstance(d.K, KFromModel) else K
    drag = f"crft K={K}" if d.model == "crft" else d.model
    stiffness = f"E={m.youngs_modulus:g} Pa" if fl.bending_stiffness is None else f"EI={fl.bending_stiffness:g} N m^2"
    return (f"N={case.numerics.bars}, L={fl.length:g} m, W_y0={fl.width:g} m, lambda={fl.taper:g}, "
            f"head={case.head.shape} R_H={case.head.radius:g} m, {stiffness}, eta={m.viscosity:g} Pa s, "
            f"mu={case.fluid.viscosity:g} Pa s, f={case.actuation.frequency:g} Hz, drag {drag}")


def solve_point(case: Bar2DCase, progress: Callable[[str], None] = lambda message: None) -> PointResult:
    """Solve one validated bar2d case.

    Parameters
    ----------
    case : Bar2DCase
    progress : callable (str) -> None
        Told each amplitude solve's step (target_y0a).

    Returns
    -------
    PointResult
        summary: V_ave_um_s, y0a_um, F_a_N, heading_deg, periods, nfev, ... (see the README);
        tables: 'trajectory', 'periods', 'centreline', 'bars'.

    Raises
    ------
    SolverError
        If the integration fails or blows up (naming the time, the period and the case).
    """
    with naming_the_case("bar2d", case_label(case), case), _blas_threads(case):
        return _solve_point(case, progress)


def _blas_threads(case: Bar2DCase):
    """One BLAS thread for the whole of a stokes2d or sbt3d solve (their fields and checks too): one_blas_thread."""
    return one_blas_thread(case.drag if case.drag.model in ("stokes2d", "sbt3d") else None)


def _solve_point(case: Bar2DCase, progress: Callable[[str], None]) -> PointResult:
    """solve_point without the case named in its errors: build, integrate (or solve the amplitude), measure,
    then the tables, the summary (SolverError on a non-finite value) and the validity warnings."""
    model = build_model(case)
    solves = 1
    if case.actuation.target_y0a is not None:
        run, motion, solves = solve_amplitude(model, case, progress)
    else:
        run = integrate(model, case)
        motion = measure(model, case, run)
    f = model.scales.frequency
    F_a = force_amplitude(model, case, run)
    tables = {
        "trajectory": _trajectory_table(model, run),
        "periods": motion.per_period,
        "centreline": _centreline_table(model, case, run),
        "bars": _bars_table(model),
    }
    summary = {
        "V_ave_um_s": motion.V_ave * 1e6,
        "V_x_um_s": motion.velocity[0] * 1e6,
        "V_y_um_s": motion.velocity[1] * 1e6,
        "heading_deg": math.degrees(motion.heading),
        "body_angle_deg": math.degrees(body_angle(model, case, run)),  # tip -> head
        "y0a_um": motion.y0a * 1e6,
        "F_a_N": F_a,
        "periods": case.numerics.periods,
        "velocity_periods": case.numerics.velocity_periods,
        "settled": motion.settled,
        "period_spread": motion.spread if math.isfinite(motion.spread) else None,
        "bars": model.bars,
        "head_radius_um": case.head.radius * 1e6,
        "length_um": case.flagellum.length * 1e6,
        "nfev": run.nfev,
        "njev": run.njev,
        "amplitude_solves": solves,
    }
    if case.material.youngs_modulus is not None:  # not with a bending_stiffness: E is not given
        summary["beta"] = case.fluid.viscosity * f / case.material.youngs_modulus  # Sec 4.6, mu f / E
    summary["drag"] = _drag_summary(case, model)
    summary["Sp"] = sperm_number(model)  # Eq 3.47 at the root
    summary["omega_ns"] = 0.0  # Eq 3.48 with no inertia: the bar-joint model is massless
    if motion.thrust is not None:
        summary["thrust_N"] = motion.thrust
    if case.numerics.method != "LSODA":
        summary["nlu"] = run.nlu
    else:
        summary["integrator_fallbacks"] = run.fallbacks
    if model.head_reynolds is not None:
        summary["head_reynolds"] = model.head_reynolds
    if case.drag.model == "stokes2d":
        _add_stokes2d(model, case, run, motion, summary, tables)
    elif case.drag.model == "sbt3d":
        summary["hydrodynamics"] = sbt3d_summary(case, model.hydrodynamics)
    for key, value in summary.items():
        if isinstance(value, float) and not math.isfinite(value):
            raise SolverError(f"bar2d produced a non-finite {key}")
    return PointResult(summary=summary, tables=tables, warnings=validity(case, model, run, motion))


def _add_stokes2d(model: Model, case: Bar2DCase, run: Integration, motion, summary: dict, tables: dict) -> None:
    """drag model stokes2d: hydrodynamics, min_wall_gap_um, resolution_check and the 'fields' table."""
    hydrodynamics = Stokes2D(model.hydrodynamics, model.bars, model.walls)
    summary["hydrodynamics"] = hydrodynamics_summary(case, run, hydrodynamics)
    gaps = wall_gaps(model, run, hydrodynamics)
    summary["min_wall_gap_um"] = float(gaps.min() * 1e6) if np.isfinite(gaps).all() else None
    if case.drag.resolution_check:
        summary["resolution_check"] = resolution_check(model, case, run, motion.V_ave, motion.y0a)
    tables["fields"], tables["outline"] = flow_fields(model, case, run)


def _drag_summary(case: Bar2DCase, model: Model) -> dict:
    """The summary's 'drag': the model, the root's c_par and c_perp, c_H, K (and its formula), the I convention."""
    out = {"model": case.drag.model, "c_par_root_Pa_s": float(model.c_par[0]), "c_perp_root_Pa_s": float(model.c_perp[0]),
           "c_H_N_s_per_m": model.chain.head_drag * model.scales.length * model.scales.viscosity}
    if model.K is not None:
        varies = isinstance(case.drag.K, list) or (isinstance(case.drag.K, KFormula) and np.ptp(model.K) > 0)
        out["K"] = [float(k) for k in model.K] if varies else float(model.K[0])
    if isinstance(case.drag.K, KFormula):
        formula = case.drag.K
        out["K_formula"] = {"name": formula.name, "x": formula.x, "form": formula.form, "source": formula.source,
                            "second_moment": formula.second_moment}
    if case.drag.K_source is not None:  # K calibrated against a reference model (K: {from: stokes2d})
        out["K_source"] = case.drag.K_source
    if case.flagellum.section == "rectangular":
        out["second_moment"] = case.flagellum.second_moment
    return out


def _trajectory_table(model: Model, run: Integration) -> dict:
    """The 'trajectory' table: every sample's time, head centre and bar angles."""
    l, f = model.scales.length, model.scales.frequency
    table = {"t_s": run.t / f, "period": run.t, "x_um": run.q[:, 0] * l * 1e6, "y_um": run.q[:, 1] * l * 1e6}
    width = len(str(model.bars))
    for i in range(model.bars):
        table[f"theta_{i + 1:0{width}d}_rad"] = run.q[:, 2 + i]
    return table


def _centreline_table(model: Model, case: Bar2DCase, run: Integration) -> dict:
    """Joints of the centreline at equally spaced instants of the last period (the insets of Figs 4-14 to 4-19)."""
    samples, count = case.numerics.samples_per_period, case.outputs.centreline_instants
    l, f = model.scales.length, model.scales.frequency
    start = len(run.t) - samples - 1
    rows = start + np.round(np.arange(count) * samples / count).astype(int)
    columns: dict[str, list] = {"instant": [], "t_s": [], "node": [], "x_um": [], "y_um": []}
    for k, row in enumerate(rows):
        points = bar_joint.nodes(run.q[row], 1.0, model.chain.head_radius) * l * 1e6
        n = points.shape[0]
        columns["instant"].extend([k] * n)
        columns["t_s"].extend([run.t[row] / f] * n)
        columns["node"].extend(range(n))
        columns["x_um"].extend(points[:, 0])
        columns["y_um"].extend(points[:, 1])
    return {key: np.asarray(value) for key, value in columns.items()}


def _bars_table(model: Model) -> dict:
    """The 'bars' table: each bar's width, second moment, drag coefficients (and K)."""
    table = {"bar": np.arange(1, model.bars + 1), "width_um": model.widths * 1e6,
             "second_moment_m4": model.second_moments, "c_par_Pa_s": model.c_par, "c_perp_Pa_s": model.c_perp}
    if model.K is not None:
        table["K"] = model.K
    return table


