"""The fit of one FSI row for `afms fitk`: the task a worker runs (plain arguments in, plain values out).

Owns fit_row: the K search of one row (workflows.fitk.fit: V_CRFT(K) against the FSI velocity), its best
solve's amplitude and head force, the position error against an FSI time series, the direct-K and RFT
velocities of mode per_bar, the points of a K scan, and every bar2d solve it made (for the tables).
"""

from __future__ import annotations

import math
from dataclasses import asdict
from typing import Any

from afms_cli.errors import SolverError


def fit_row(label: str, case_json: dict, V_fsi: float, window, fit: dict, K_start: float, formula: dict | None,
            scan: dict | None, trajectory, published: dict | None = None) -> dict:
    """Fit one FSI row (a joblib task: plain arguments in, plain values out).

    Parameters
    ----------
    label : str
        The row's case label (named by an error).
    case_json : dict
        The row's normalised bar2d case.
    V_fsi : float, m/s
        The FSI velocity K is fitted to.
    window : (float, float)
        The periods V_ave is taken over.
    fit : dict
        The fit file's `fit` section as JSON (without K_formula): mode, v_rtol, max_solves, bracket.
    K_start : float
        Where the K search starts.
    formula : dict or None
        The direct-K formula (mode per_bar), as JSON.
    scan : dict or None
        The fit file's `scan` section as JSON: K values solved for the V(K) figure.
    trajectory : (ndarray, ndarray) or None
        The FSI head series t (s, shape (n,)) and r (m, shape (n, 2)).
    published : dict, optional
        Regression name -> a published K formula (JSON): its K for this case and V_CRFT with it.

    Returns
    -------
    dict
        K, V_fsi_um_s, V_model_um_s, rel_error, solves, converged, message, bracket, scale, second_moment,
        regressors, window, length_m, warnings, y0a_um, F_a_N; with a series, trajectory (columns of the
        trajectories table) and max_position_error(_all); with per_bar, direct; then evaluations (every
        solve, as dicts), solves_total and integrations.

    Raises
    ------
    SolverError
        Naming the row and the case's parameters.
    """
    from afms_cli.models.bar2d.case import Bar2DCase
    from afms_cli.models.bar2d.solve import case_label

    case = Bar2DCase.model_validate(case_json)
    try:
        return _fit_row(case, V_fsi, window, fit, K_start, formula, scan, trajectory, published or {})
    except SolverError as error:
        raise SolverError(f"fitk, FSI case {label!r}: {error}" + ("" if "[N=" in str(error) else f" [{case_label(case)}]")) from None


def _fit_row(case, V_fsi: float, window, fit: dict, K_start: float, formula: dict | None, scan: dict | None,
             trajectory, published: dict) -> dict:
    """fit_row's answer for a validated case (its SolverError not yet naming the row)."""
    import numpy as np

    from afms_cli.schema.k_formula import KFormula
    from afms_cli.physics.k_formulas import position_error
    from afms_cli.workflows.fitk import fit as fitk
    from afms_cli.units import round_significant

    curve = fitk.VelocityOfK(case, tuple(window), fit["v_rtol"])
    bracket = tuple(fit["bracket"]) if fit.get("bracket") else None
    outcome = fitk.fit_K(curve, V_fsi, K_start, fit["v_rtol"], fit["max_solves"], bracket)
    answer: dict[str, Any] = {
        "K": outcome.K, "V_fsi_um_s": round_significant(V_fsi * 1e6), "V_model_um_s": outcome.V * 1e6, "rel_error": outcome.rel_error,
        "solves": outcome.solves, "converged": outcome.converged, "message": outcome.message,
        "bracket": list(outcome.bracket) if outcome.bracket else None, "scale": curve.scale,
        "second_moment": case.flagellum.second_moment if case.flagellum.section == "rectangular" else None,
        "regressors": {x: fitk.regressor(case, x, 1.0) for x in ("alpha", "lambda", "beta")},
        "window": list(window), "length_m": case.flagellum.length,
    }
    answer["warnings"] = [warning.as_dict() for warning in curve.warnings(outcome.K)]
    best = curve.evaluations[[e.K for e in curve.evaluations].index(outcome.K)]
    answer["y0a_um"], answer["F_a_N"] = best.y0a * 1e6, best.F_a
    if trajectory is not None:
        t_fsi, r_fsi = (np.asarray(a, float) for a in trajectory)
        t_model, r_model = curve.head_path(outcome.K)
        inside = t_fsi <= t_model[-1] * (1 + 1e-12)
        error = position_error(t_model, r_model, t_fsi[inside], r_fsi[inside], case.flagellum.length)
        f = case.actuation.frequency
        compared = (t_fsi[inside] >= window[0] / f * (1 - 1e-12)) & (t_fsi[inside] <= window[1] / f * (1 + 1e-12))
        model_at = np.column_stack([np.interp(t_fsi[inside], t_model, r_model[:, k]) for k in range(2)]) - r_model[0]
        answer["trajectory"] = {"t_s": t_fsi[inside], "period": t_fsi[inside] * f,
                                "x_fsi_um": (r_fsi[inside, 0] - r_fsi[0, 0]) * 1e6,
                                "y_fsi_um": (r_fsi[inside, 1] - r_fsi[0, 1]) * 1e6,
                                "x_model_um": model_at[:, 0] * 1e6, "y_model_um": model_at[:, 1] * 1e6,
                                "error_over_L": error}
        answer["max_position_error"] = float(error[compared].max()) if compared.any() else None
        answer["max_position_error_all"] = float(error.max())
        if not inside.all():
            answer["warnings"].append({"bound": "trajectory_beyond_run", "message": (
                f"the FSI series runs to t = {t_fsi[-1]:.4g} s, the model to {t_model[-1]:.4g} s "
                f"(numerics.periods): positions are compared up to {t_model[-1]:.4g} s only")})
    if fit["mode"] == "per_bar":
        K_bars = fitk.direct_K(case, KFormula.model_validate(formula))
        V_direct = curve(K_bars, "direct")
        V_rft = curve(0.0, "rft")
        answer["direct"] = {"K_bars": K_bars.tolist(), "V_um_s": V_direct * 1e6, "rel_error": V_direct / V_fsi - 1.0,
                            "V_rft_um_s": V_rft * 1e6, "rft_rel_error": V_rft / V_fsi - 1.0}
        low, high = formula["x_range"] or (-math.inf, math.inf)
        alphas = fitk.bar_alphas(case) / formula["scale"]
        if alphas.min() < low or alphas.max() > high:
            answer["warnings"].append({"bound": "k_formula_range", "message": (
                f"direct-K: bar slenderness {alphas.min():.4g}-{alphas.max():.4g} lies outside the formula's "
                f"alpha range {low:.4g}-{high:.4g} (extrapolated)")})
    answer["published"] = {}
    for name, item in published.items():  # the consequence of a published K: CRFT's V error against this FSI
        K_bars = fitk.direct_K(case, KFormula.model_validate(item))
        K_value = float(K_bars[0]) if np.ptp(K_bars) == 0 else K_bars
        try:
            V = curve(K_value, "published")
        except SolverError as error:  # a comparison: say so, keep the fit
            answer["published"][name] = {"K": float(np.mean(K_bars)), "V_model_um_s": None, "rel_error": None}
            answer["warnings"].append({"bound": "published_K_failed", "message": f"{name} (K = {np.mean(K_bars):.4g}): {error}"})
            continue
        answer["published"][name] = {"K": float(np.mean(K_bars)), "V_model_um_s": V * 1e6, "rel_error": V / V_fsi - 1.0}
    if scan is not None:
        first, last = scan["K"]
        Ks = np.geomspace(first, last, scan["points"]) if scan["spacing"] == "log" else np.linspace(first, last, scan["points"])
        for K in Ks:
            try:
                curve(float(K), "scan")
            except SolverError as error:  # a scan point is for the figure: say so, keep the fit
                answer["warnings"].append({"bound": "scan_point_failed", "message": f"scan K = {K:.4g}: {error}"})
    answer["evaluations"] = [asdict(e) for e in curve.evaluations]
    answer["solves_total"] = len(curve.evaluations)
    answer["integrations"] = curve.integrations
    return answer

