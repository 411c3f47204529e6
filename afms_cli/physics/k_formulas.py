"""Formulas for the CRFT factor K (Sec 4.6, Table 4-1) and the kernels of a K calibration (Sec 4.6-4.7).

Table 4-1 gives K in two forms of one regressor x (the slenderness alpha = W_y / L, the tapering index
lambda, or beta = mu f / E, the last in units of 1e-6 in the thesis):

    linear    K = a x + b
    rational  K = (a x^2 + b x + c) / (x + d)

A formula file stores the form, its coefficients, the scale x is measured in (K takes x / scale), and
the range of x it was fitted over. The functions here are pure and take plain arrays; the least-squares
fit itself is scipy's curve_fit (solvers.fitk).
"""

from __future__ import annotations

import numpy as np

#: Number of coefficients of each form (their names, a b c d, are in cases.k_formula).
FORM_SIZES = {"linear": 2, "rational": 4}


def evaluate_form(form: str, x, *coefficients):
    """K of a Table 4-1 form at x (already divided by its scale).

    Parameters
    ----------
    form : {'linear', 'rational'}
    x : float or ndarray
    coefficients : floats
        (a, b) for linear, (a, b, c, d) for rational.

    Returns
    -------
    K : ndarray, same shape as x
    """
    x = np.asarray(x, float)
    if form == "linear":
        a, b = coefficients
        return a * x + b
    if form == "rational":
        a, b, c, d = coefficients
        return (a * x**2 + b * x + c) / (x + d)
    raise ValueError(f"unknown K form {form!r} (one of {', '.join(FORM_SIZES)})")


def initial_coefficients(form: str, x, K) -> np.ndarray:
    """A starting point for the nonlinear fit, from a linear least-squares problem.

    For the rational form, K (x + d) = a x^2 + b x + c is linear in (a, b, c, d):
    K x = a x^2 + b x + c - d K.

    Parameters
    ----------
    form : {'linear', 'rational'}
    x, K : ndarray, shape (n,)

    Returns
    -------
    ndarray, shape (2,) or (4,)
    """
    x, K = np.asarray(x, float), np.asarray(K, float)
    if form == "linear":
        design = np.column_stack([x, np.ones_like(x)])
        return np.linalg.lstsq(design, K, rcond=None)[0]
    if form == "rational":
        design = np.column_stack([x**2, x, np.ones_like(x), -K])
        return np.linalg.lstsq(design, K * x, rcond=None)[0]
    raise ValueError(f"unknown K form {form!r} (one of {', '.join(FORM_SIZES)})")


def r_squared(observed, predicted) -> float:
    """Coefficient of determination 1 - SS_res / SS_tot (1 when the data are constant and matched)."""
    observed, predicted = np.asarray(observed, float), np.asarray(predicted, float)
    residual = float(np.sum((observed - predicted) ** 2))
    total = float(np.sum((observed - observed.mean()) ** 2))
    if total == 0.0:
        return 1.0 if residual == 0.0 else 0.0
    return 1.0 - residual / total


def bar_slenderness(widths, length) -> np.ndarray:
    """alpha_i = W_yi / L of each bar (Sec 4.6's direct-K method), shape of widths."""
    return np.asarray(widths, float) / float(length)


def window_velocity(t, x, y, t_start: float, t_stop: float) -> tuple[float, float]:
    """Average speed and direction of a sampled path between two times (Sec 4.5's V_ave).

    Parameters
    ----------
    t : ndarray, shape (n,), increasing
    x, y : ndarray, shape (n,)
        Positions, any length unit.
    t_start, t_stop : float
        Inside [t[0], t[-1]]; positions there are interpolated linearly.

    Returns
    -------
    speed : float
        |r(t_stop) - r(t_start)| / (t_stop - t_start), in the units of x per unit of t.
    heading : float, rad
    """
    t = np.asarray(t, float)
    dx = np.interp(t_stop, t, x) - np.interp(t_start, t, x)
    dy = np.interp(t_stop, t, y) - np.interp(t_start, t, y)
    return float(np.hypot(dx, dy) / (t_stop - t_start)), float(np.arctan2(dy, dx))


def position_error(t_model, r_model, t_reference, r_reference, length) -> np.ndarray:
    """|r_model - r_reference| / L at the reference's times (Figs 4-15, 4-17, 4-19).

    Both paths are taken relative to their own position at t = 0 (the model starts with its head at the
    origin; an FSI export may not).

    Parameters
    ----------
    t_model : ndarray, shape (m,), increasing, starting at 0
    r_model : ndarray, shape (m, 2)
    t_reference : ndarray, shape (n,), inside [0, t_model[-1]]
    r_reference : ndarray, shape (n, 2)
        The reference path, starting at t = 0 (its first sample is its origin).
    length : float
        Flagellum length L, in the unit of the positions.

    Returns
    -------
    ndarray, shape (n,)
    """
    t_model, r_model = np.asarray(t_model, float), np.asarray(r_model, float)
    t_reference, r_reference = np.asarray(t_reference, float), np.asarray(r_reference, float)
    model = np.column_stack([np.interp(t_reference, t_model, r_model[:, k]) for k in range(2)]) - r_model[0]
    reference = r_reference - r_reference[0]
    return np.hypot(*(model - reference).T) / float(length)
