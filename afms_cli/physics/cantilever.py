"""Clamped-free (cantilever) beam modes, Eq 3.37-3.39, in a form that stays exact to high order.

Everything here is dimensionless: the abscissa is X = x / L on [0, 1] (Eq 3.23).

Eq 3.37 as printed,

    Phi_n = cosh(r X) - cos(r X) - sigma (sinh(r X) - sin(r X)),
    sigma = (sinh r - sin r) / (cosh r + cos r),

loses every significant digit once r_n > ~37 (n >= 13): cosh and sinh reach 1e16 and cancel
(NOTES.md, "A numerical hazard"). We use the algebraically identical form

    Phi_n = 1/2 [(1 - sigma) e^{r X} + (1 + sigma) e^{-r X}] - cos(r X) + sigma sin(r X),

with (1 - sigma) e^{r X} = 2 (e^{-r} + cos r + sin r) e^{r (X - 1)} / (1 + 2 e^{-r} cos r + e^{-2r}),
in which no term exceeds a few units for any r, so the modes are accurate to round-off for any n.
With this form, integral Phi_n^2 dX = 1 holds with G_n = 1 (Eq 3.39).
"""

from __future__ import annotations

import functools

import numpy as np
from scipy.optimize import brentq
from scipy.special import roots_legendre

#: Tolerance of the root finder on r_n (absolute, dimensionless).
ROOT_XTOL = 1e-14


@functools.lru_cache(maxsize=64)
def clamped_free_roots(n_modes: int) -> np.ndarray:
    """Roots r_n of cosh(r) cos(r) = -1 (Eq 3.38), n = 1 .. n_modes.

    Solved as cos(r) + 1 / cosh(r) = 0, which has exactly one root in each interval
    ((n - 1) pi, n pi) and no overflow. Memoised (a pure function of n_modes); the array is read-only.

    Parameters
    ----------
    n_modes : int
        Number of roots.

    Returns
    -------
    r : ndarray, shape (n_modes,)
        1.8751, 4.6941, 7.8548, ... ; r_n -> (n - 1/2) pi.
    """
    if n_modes < 1:
        raise ValueError("n_modes must be at least 1")

    def characteristic(r: float) -> float:
        return np.cos(r) + 1.0 / np.cosh(r)

    roots = np.array(
        [
            brentq(characteristic, (n - 1) * np.pi + 1e-12, n * np.pi, xtol=ROOT_XTOL, rtol=4 * np.finfo(float).eps)
            for n in range(1, n_modes + 1)
        ]
    )
    roots.setflags(write=False)
    return roots


def _sigma_terms(r: np.ndarray, X: np.ndarray):
    """Stable pieces of Eq 3.37: (1 - sigma) e^{rX}, (1 + sigma) e^{-rX} and sigma."""
    r = r[:, None]
    X = X[None, :]
    e_r = np.exp(-r)
    denominator = 1.0 + 2.0 * e_r * np.cos(r) + e_r**2  # = 2 e^{-r} (cosh r + cos r)
    numerator = e_r + np.cos(r) + np.sin(r)  # = (1 - sigma)(cosh r + cos r)
    one_minus_sigma_grow = 2.0 * numerator * np.exp(r * (X - 1.0)) / denominator
    sigma = 1.0 - 2.0 * numerator * e_r / denominator
    one_plus_sigma_decay = (1.0 + sigma) * np.exp(-r * X)
    return r, X, sigma, one_minus_sigma_grow, one_plus_sigma_decay


def mode_shapes(r: np.ndarray, X: np.ndarray, max_derivative: int = 2) -> list[np.ndarray]:
    """Cantilever mode functions Phi_n(X) and their X-derivatives (Eq 3.37, G_n = 1).

    Parameters
    ----------
    r : ndarray, shape (n_modes,)
        Roots of Eq 3.38.
    X : ndarray, shape (n_points,)
        Abscissae in [0, 1].
    max_derivative : int
        Highest derivative returned (0 to 3).

    Returns
    -------
    list of ndarray, each shape (n_modes, n_points)
        [Phi, Phi', Phi'', Phi'''][: max_derivative + 1].
    """
    r_col, X_row, sigma, grow, decay = _sigma_terms(np.asarray(r, float), np.asarray(X, float))
    c, s = np.cos(r_col * X_row), np.sin(r_col * X_row)
    even = 0.5 * (grow + decay)  # cosh-like part
    odd = 0.5 * (grow - decay)  # sinh-like part
    shapes = [
        even - c + sigma * s,
        r_col * (odd + s + sigma * c),
        r_col**2 * (even + c - sigma * s),
        r_col**3 * (odd - s - sigma * c),
    ]
    return shapes[: max_derivative + 1]


def mode_sigma(r: np.ndarray) -> np.ndarray:
    """sigma_n = (sinh r - sin r) / (cosh r + cos r), evaluated stably; shape like r."""
    _, _, sigma, _, _ = _sigma_terms(np.asarray(r, float), np.zeros(1))
    return sigma[:, 0]


@functools.lru_cache(maxsize=64)
def gauss_legendre_unit(n_points: int) -> tuple[np.ndarray, np.ndarray]:
    """Gauss-Legendre nodes and weights on [0, 1] (scipy.special.roots_legendre; memoised, read-only).

    Returns
    -------
    X, w : ndarray, shape (n_points,)
    """
    nodes, weights = roots_legendre(n_points)
    X, w = 0.5 * (nodes + 1.0), 0.5 * weights
    X.setflags(write=False)
    w.setflags(write=False)
    return X, w


def quadrature_points_for(n_modes: int) -> int:
    """Gauss-Legendre points that resolve products of the first n_modes modes.

    The product Phi_j Phi_n oscillates with wavenumber up to 2 r_max ~ 2 pi n_modes; Gauss-Legendre
    with N points integrates it to round-off once N exceeds ~ r_max plus a margin.
    """
    return 4 * n_modes + 40
