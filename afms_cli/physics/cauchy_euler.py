"""Massless, linearly tapered flagellum in closed form: Appendix A (Eq A.1-A.6).

Dimensionless as in Eq 3.23. With H = 0, a linear taper h = 1 - lambda X (Eq 3.53, Lambda = 1),
J = J(0) h^4 (Eq A.2) and the normal drag replaced by its length average Z (Appendix A), the steady
beat xi = Im[xi_hat e^{i 2 pi t~}] obeys the Cauchy-Euler equation (Eq A.3)

    (1 + i gamma) J(0) lambda^4 (h^4 xi_hh)_hh + i 2 pi Z xi = 0,

(gamma = 0 in the thesis; the Kelvin-Voigt term only rescales J and is kept). Trying xi = h^r gives
the characteristic polynomial of Eq A.5 (in our e^{+i 2 pi t~} convention)

    r (r - 1)(r + 1)(r + 2) = r^4 + 2 r^3 - r^2 - 2 r = -c,   c = i 2 pi Z / ((1 + i gamma) J(0) lambda^4),

whose roots are symmetric about -1/2: r = -1/2 +- sqrt(5/4 +- sqrt(1 - c)). The four coefficients follow
from the boundary conditions of Eq A.3/A.6: xi(h=1) = xi0a, xi_h(h=1) = -theta_hat / lambda,
xi_hh = xi_hhh = 0 at the tip h = 1 - lambda.
"""

from __future__ import annotations

import numpy as np


def characteristic_roots(c):
    """Roots of r^4 + 2 r^3 - r^2 - 2 r + c = 0 (Eq A.5).

    Parameters
    ----------
    c : complex ndarray, shape (...)

    Returns
    -------
    complex ndarray, shape (..., 4)
    """
    inner = np.sqrt(1.0 - np.asarray(c, complex))
    s_squared = np.stack([1.25 + inner, 1.25 - inner], axis=-1)
    s = np.sqrt(s_squared)
    return np.concatenate([-0.5 + s, -0.5 - s], axis=-1)


def solution(normal_drag_mean, root_stiffness, loss_factor, taper, xi0a, theta_hat):
    """Roots and coefficients of xi_hat(h) = sum_m G_m (h / h_ref_m)^r_m (Eq A.4, A.6).

    Parameters
    ----------
    normal_drag_mean : ndarray, shape (...)
        Z = (f / E) int c_perp dX (dimensionless, Appendix A).
    root_stiffness : float
        J(0) = I(0) / L^4 (Eq A.2).
    loss_factor : ndarray, shape (...)
        gamma (0 in Appendix A).
    taper : float
        lambda, 0 < lambda < 1.
    xi0a : ndarray, shape (...)
    theta_hat : complex ndarray, shape (...)

    Returns
    -------
    roots, coefficients, h_ref : complex ndarray, shape (..., 4)
        h_ref is the tip h = 1 - lambda for decaying powers and 1 otherwise, so that every basis
        function is at most 1 in modulus on the flagellum.
    """
    if not 0.0 < taper < 1.0:
        raise ValueError("the Cauchy-Euler solution needs 0 < lambda < 1")
    shape = np.broadcast(np.asarray(normal_drag_mean), np.asarray(loss_factor), np.asarray(xi0a),
                         np.asarray(theta_hat)).shape
    c = 2j * np.pi * np.broadcast_to(normal_drag_mean, shape) / (
        (1.0 + 1j * np.broadcast_to(loss_factor, shape)) * root_stiffness * taper**4
    )
    r = characteristic_roots(c)  # (..., 4)
    h_tip = 1.0 - taper
    h_ref = np.where(r.real < 0.0, h_tip, 1.0)
    at_root = (1.0 / h_ref) ** r  # value at h = 1
    at_tip = (h_tip / h_ref) ** r
    system = np.stack(
        [
            at_root,
            r * at_root,  # h d/dh at h = 1
            r * (r - 1.0) * at_tip,  # h^2 d2/dh2 at the tip (row scaled by h_tip^2)
            r * (r - 1.0) * (r - 2.0) * at_tip,  # h^3 d3/dh3 at the tip
        ],
        axis=-2,
    )
    xi0a = np.broadcast_to(np.asarray(xi0a, complex), shape)
    theta_hat = np.broadcast_to(np.asarray(theta_hat, complex), shape)
    rhs = np.stack([xi0a, -theta_hat / taper, np.zeros(shape, complex), np.zeros(shape, complex)], axis=-1)
    coefficients = np.linalg.solve(system, rhs[..., None])[..., 0]
    return r, coefficients, h_ref


def profile(normal_drag_mean, root_stiffness, loss_factor, taper, xi0a, theta_hat, X):
    """Steady profile of a massless linearly tapered flagellum (Appendix A).

    Parameters
    ----------
    normal_drag_mean, root_stiffness, loss_factor, taper, xi0a, theta_hat
        As for `solution`.
    X : ndarray, shape (n_x,)

    Returns
    -------
    xi_hat, dxi_hat : complex ndarray, shape (..., n_x)
        Profile and its X-derivative.
    """
    r, coefficients, h_ref = solution(normal_drag_mean, root_stiffness, loss_factor, taper, xi0a, theta_hat)
    h = 1.0 - taper * np.asarray(X, float)
    basis = (h[None, :] / h_ref[..., None]) ** r[..., None]  # (..., 4, n_x)
    xi_hat = np.einsum("...j,...jx->...x", coefficients, basis)
    dxi_dh = np.einsum("...j,...jx->...x", coefficients * r, basis) / h
    return xi_hat, -taper * dxi_dh
