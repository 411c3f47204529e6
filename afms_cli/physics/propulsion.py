"""Propulsion of a flagellum beating harmonically: Eq 3.29-3.35, averaged over a period in closed form.

Dimensionless variables of Eq 3.23: X = x / L, t~ = f t, xi = y / L. A steady beat is
xi(X, t~) = Im[xi_hat(X) exp(i 2 pi t~)], so d xi / d t~ has the amplitude P = i 2 pi xi_hat and
d xi / d X the amplitude Q = d xi_hat / d X.

The period average in Eq 3.29/3.30/3.32 is exact, not sampled: writing xi_X = |Q| cos u,

    < xi_t xi_X / (1 + xi_X^2) > = Re(P conj(Q)) / (s (1 + s)),   s = sqrt(1 + |Q|^2),

which tends to Re(P conj(Q)) / 2 for small slopes (the bilinear average). The brackets of Eq 3.29/3.30
are ordinary brackets (NOTES.md): an absolute value would remove the sign of the thrust.
Positive velocity is headwards (the swimmer moves against a wave travelling to the tip).
"""

from __future__ import annotations

import numpy as np


def mean_thrust_kernel(P, Q):
    """Exact period average <xi_t xi_X / (1 + xi_X^2)> for harmonic xi_t, xi_X.

    Parameters
    ----------
    P : complex ndarray, shape (..., n_x)
        Amplitude of d xi / d t~.
    Q : complex ndarray, shape (..., n_x)
        Amplitude of d xi / d X (the slope).

    Returns
    -------
    ndarray, shape (..., n_x), dimensionless
    """
    s = np.sqrt(1.0 + (Q.real**2 + Q.imag**2))
    return (P.real * Q.real + P.imag * Q.imag) / (s * (1.0 + s))


def mean_square(P):
    """Period average of (Im[P e^{i 2 pi t~}])^2 = |P|^2 / 2; shape like P."""
    return 0.5 * (P.real**2 + P.imag**2)


def mean_square_product(P, Q):
    """Period average of xi_t^2 xi_X^2 for harmonic amplitudes P, Q.

    <xi_t^2 xi_X^2> = |P|^2 |Q|^2 / 8 + Re(P conj Q)^2 / 4 (exact for two harmonics).
    """
    cross = P.real * Q.real + P.imag * Q.imag
    return (P.real**2 + P.imag**2) * (Q.real**2 + Q.imag**2) / 8.0 + cross**2 / 4.0


def motility(kernel, weights):
    """Motility V_cs, Eq 3.32: V_cs = integral over X of -<xi_t xi_X / (1 + xi_X^2)>.

    Parameters
    ----------
    kernel : ndarray, shape (..., n_x)
        mean_thrust_kernel on the quadrature nodes.
    weights : ndarray, shape (n_x,)
        Quadrature weights on [0, 1].

    Returns
    -------
    ndarray, shape (...); thesis figures plot V_cs in units of 1e-6 (NOTES.md).
    """
    return -(kernel @ weights)


def mean_thrust(kernel, c_par, c_perp, weights, length, frequency):
    """Period-mean propulsive force, numerator of Eq 3.29/3.30 (positive headwards).

    F = L^2 f integral (c_par - c_perp) <xi_t xi_X / (1 + xi_X^2)> dX.

    Parameters
    ----------
    kernel : ndarray, shape (..., n_x)
    c_par, c_perp : ndarray, shape (n_x,), Pa s
    weights : ndarray, shape (n_x,)
    length : float, m
    frequency : ndarray, shape (...), Hz

    Returns
    -------
    ndarray, shape (...), N
    """
    return length**2 * np.asarray(frequency) * (kernel @ ((c_par - c_perp) * weights))


def axial_drag_coefficient(c_par, weights, length, head_drag):
    """Denominator of Eq 3.29/3.30: L integral c_par dX + 6 pi mu R_H, in N s / m."""
    return length * float(c_par @ weights) + head_drag


def transverse_power(P, Q, c_par, c_perp, weights, length, frequency):
    """Period-mean power of the transverse drag, denominator of Eq 3.34/3.35.

    P_tran = L (L f)^2 integral [(c_par - c_perp) <xi_X^2 xi_t^2> + c_perp <xi_t^2>] dX.

    Returns
    -------
    ndarray, shape (...), W
    """
    integrand = (c_par - c_perp) * mean_square_product(P, Q) + c_perp * mean_square(P)
    return length * (length * np.asarray(frequency)) ** 2 * (integrand @ weights)


def actuation_efficiency(thrust, drag_coefficient, power_transverse):
    """Actuation efficiency, Eq 3.34/3.35, as a ratio of period-mean powers.

    E = F v / P_tran with v = F / (L int c_par + 6 pi mu R_H): the useful power is the mean thrust
    times the mean swimming speed (Lighthill's convention). Eq 3.35 as printed averages the
    instantaneous ratio instead; the thesis gives this quantity only as a figure (Fig 3-17).

    Returns
    -------
    ndarray, dimensionless (0 where the flagellum does not move)
    """
    useful = np.asarray(thrust) ** 2 / drag_coefficient
    power_transverse = np.asarray(power_transverse)
    return np.divide(useful, power_transverse, out=np.zeros_like(useful), where=power_transverse > 0)
