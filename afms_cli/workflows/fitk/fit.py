"""`afms fitk`: the CRFT factor K that makes the bar-joint model reproduce an FSI result (Sec 4.6-4.7).

Owns fit_shared, direct_K and bar_alphas, regressor, and regress (-> RegressionResult). The K of one
FSI case is found by afms_cli.models.bar2d.calibrate (VelocityOfK, fit_K, re-exported here): the root of
V_CRFT(K) / V_FSI - 1, V over the same window of periods as the FSI value (the case's last
`velocity_periods`, or the fit file's `velocity_periods` for a time series).
A shared K minimises sum g_i^2 over the rows (scipy's bounded minimize_scalar between the rows' own Ks).
The direct-K method (Sec 4.6) gives each bar the K of a formula at its slenderness alpha_i = W_yi / L.
Regressions of K on alpha, lambda or beta (Table 4-1) are scipy's curve_fit, with standard errors from
its covariance and R^2. Everything here takes validated cases and arrays; files are read by
afms_cli.workflows.fitk.load, and a row's fit is run by afms_cli.workflows.fitk.rows.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from afms_cli.errors import SolverError
from afms_cli.models.bar2d.calibrate import (
    Evaluation,
    FitOutcome,
    VelocityOfK,
    fit_K,
    window_speed,
)
from afms_cli.models.bar2d.case import Bar2DCase
from afms_cli.models.bar2d.model import build_model
from afms_cli.physics import crft, k_formulas
from afms_cli.schema.k_formula import FORM_COEFFICIENTS, KFormula

__all__ = [
    "Evaluation",
    "FitOutcome",
    "RegressionResult",
    "VelocityOfK",
    "bar_alphas",
    "direct_K",
    "fit_K",
    "fit_shared",
    "regress",
    "regressor",
    "window_speed",
]


def fit_shared(curves: list[VelocityOfK], targets: list[float], own: list[float], v_rtol: float,
               max_solves: int) -> FitOutcome:
    """One K for several cases: least squares of V_i / V_FSI,i - 1 between the cases' own Ks.

    Parameters
    ----------
    curves, targets : one per case (targets in m/s)
    own : list of float
        Each case's own fitted K (the shared K lies between the smallest and the largest when every
        V_i(K) is monotone in the same sense).
    """
    from scipy.optimize import minimize_scalar

    low, high = min(own), max(own)
    solves = sum(len(c.evaluations) for c in curves)

    def cost(K: float) -> float:
        return float(sum((curve(K, "shared") / target - 1.0) ** 2 for curve, target in zip(curves, targets)))

    if high - low <= 1e-12 * max(1.0, abs(high)):
        K = low
        message = "the cases' own Ks coincide"
    else:
        result = minimize_scalar(cost, bounds=(low, high), method="bounded",
                                 options={"xatol": v_rtol * max(abs(low), abs(high), 1.0), "maxiter": max_solves})
        K, message = float(result.x), str(result.message)
    rms = math.sqrt(cost(K) / len(curves))
    solves = sum(len(c.evaluations) for c in curves) - solves
    V = curves[0](K, "shared")
    return FitOutcome(K, V, rms, solves, (low, high), True, f"shared K, rms relative V error {rms:.3g} ({message})")


def direct_K(case: Bar2DCase, formula: KFormula) -> np.ndarray:
    """Each bar's K from a formula at its own slenderness (Sec 4.6's direct-K method).

    Parameters
    ----------
    case : Bar2DCase
    formula : KFormula
        A K(alpha) formula.

    Returns
    -------
    ndarray, shape (N,)
        K of each bar, from the head.
    """
    raw = case.model_dump(mode="json", exclude_none=True)
    raw["drag"]["K"] = formula.model_dump(mode="json", exclude_none=True)
    model_case = Bar2DCase.model_validate(raw)  # re-validated: a formula of the other convention is refused
    return build_model(model_case).K


def bar_alphas(case: Bar2DCase) -> np.ndarray:
    """alpha_i = W_yi / L of each bar (Eq 4.39 widths).

    Parameters
    ----------
    case : Bar2DCase

    Returns
    -------
    ndarray, shape (N,)
    """
    fl = case.flagellum
    return k_formulas.bar_slenderness(crft.bar_widths(fl.width, fl.taper, fl.taper_power, case.numerics.bars),
                                      fl.length)


def regressor(case: Bar2DCase, x: str, scale: float) -> float | None:
    """alpha = W_y0 / L, lambda (taper) or beta = mu f / E of a case, divided by scale (Table 4-1).

    Parameters
    ----------
    case : Bar2DCase
    x : {'alpha', 'lambda', 'beta'}
    scale : float
        The regression's unit of x (beta in units of 1e-6: 1e-6).

    Returns
    -------
    float or None
        None for beta when the case gives its bending stiffness E I instead of E (beta has no E then).
    """
    if x == "alpha":
        value = case.flagellum.width / case.flagellum.length
    elif x == "lambda":
        value = case.flagellum.taper
    elif case.material.youngs_modulus is None:
        return None
    else:
        value = case.fluid.viscosity * case.actuation.frequency / case.material.youngs_modulus
    return value / scale


@dataclass(frozen=True)
class RegressionResult:
    """A fitted Table 4-1 formula.

    Attributes
    ----------
    coefficients : dict
        Coefficient name -> value (schema.k_formula.FORM_COEFFICIENTS' names).
    uncertainty : dict
        Coefficient name -> standard error, or None (as many points as coefficients).
    r_squared : float
    points : int
    x_range : (float, float)
        The regressor values' range.
    """

    coefficients: dict
    uncertainty: dict
    r_squared: float
    points: int
    x_range: tuple[float, float]


def regress(form: str, x, K) -> RegressionResult:
    """Fit K = form(x) by least squares (scipy.optimize.curve_fit).

    Parameters
    ----------
    form : {'linear', 'rational'}
    x, K : ndarray, shape (n,)
        n must be at least the number of coefficients; with exactly that many the formula interpolates
        and the uncertainties are None.

    Returns
    -------
    RegressionResult

    Raises
    ------
    SolverError
        Too few points, or a fit that does not converge.
    """
    import warnings

    from scipy.optimize import OptimizeWarning, curve_fit

    x, K = np.asarray(x, float), np.asarray(K, float)
    names = FORM_COEFFICIENTS[form]
    if x.size < len(names):
        raise SolverError(f"fitk: a {form} regression needs at least {len(names)} K values, got {x.size}")
    if np.ptp(x) == 0:
        raise SolverError(f"fitk: every K value has the same regressor ({x[0]:.6g}); nothing to regress on")
    start = k_formulas.initial_coefficients(form, x, K)

    def model(values, *coefficients):
        return k_formulas.evaluate_form(form, values, *coefficients)

    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", OptimizeWarning)
            popt, pcov = curve_fit(model, x, K, p0=start, maxfev=20000)
    except RuntimeError as error:
        raise SolverError(f"fitk: the {form} regression did not converge ({error})") from None
    errors = np.sqrt(np.diag(pcov)) if x.size > len(names) else np.full(len(names), np.inf)
    predicted = model(x, *popt)
    return RegressionResult(
        coefficients={name: float(value) for name, value in zip(names, popt)},
        uncertainty={name: (float(e) if np.isfinite(e) else None) for name, e in zip(names, errors)},
        r_squared=k_formulas.r_squared(K, predicted), points=int(x.size),
        x_range=(float(x.min()), float(x.max())))
