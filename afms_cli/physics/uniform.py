"""Steady beat of a uniform flagellum: the modal closed form (Eq 3.43-3.48) and the exact solution.

Dimensionless model (Eq 3.23, 3.24): with X = x/L, t~ = f t, xi = y/L, H = rho_s A f^2 / E,
Z = c_perp f / E and J = I / L^4, a uniform flagellum is governed by two groups,

    S_p^4 = 2 pi Z / J        (sperm number, Eq 3.47)
    omega_ns^2 = 4 pi^2 H / J (resonance index, Eq 3.48),

the loss factor gamma = eta omega / E, and the head motion xi0a = y0a / L, theta0a and phi_h.
We write the head pitch as the complex amplitude theta_hat = theta0a exp(i phi_h), so that the clamped
end moves as xi(0) = Im[xi0a e^{i 2 pi t~}], xi_X(0) = Im[theta_hat e^{i 2 pi t~}] (Eq 3.18, 3.25).

Two independent routes give the complex profile xi_hat(X):

* modal (Eq 3.36, 3.43-3.46): xi = xi0a + X theta_hat + sum_n a_n Phi_n(X) with
  a_n = (omega_ns^2 - i S_p^4)(xi0a S_n1 + theta_hat S_n2) / (r_n^4 - omega_ns^2 + i (S_p^4 + gamma r_n^4)),
  which is Eq 3.44-3.46 in complex form (the phase is the four-quadrant angle, NOTES.md);
* exact: the steady equation (1 + i gamma) xi'''' = k^4 xi with k^4 = (omega_ns^2 - i S_p^4)/(1 + i gamma)
  and the boundary conditions of Eq 3.18, solved in closed form. With omega_ns = 0 and gamma = 0
  this is the massless hyper-diffusion solution (Wiggins & Goldstein 1998; thesis Sec 3.7, App. A).

All functions broadcast over leading axes (frequencies, sweep points).
"""

from __future__ import annotations

import math

import numpy as np

#: Below this |k| the exact route uses the power series of the Krylov functions (no cancellation);
#: above it, exponentials anchored at the end where each decays (no overflow).
KRYLOV_SERIES_LIMIT = 2.0
#: Terms of the Krylov power series; |k| <= 2 gives terms below 1e-30 after 12.
KRYLOV_SERIES_TERMS = 14


def sperm_number(Z, J):
    """S_p = (2 pi Z / J)^(1/4), Eq 3.47 (dimensionless)."""
    return (2.0 * np.pi * np.asarray(Z) / J) ** 0.25


def resonance_index(H, J):
    """omega_ns = 2 pi sqrt(H / J), Eq 3.48; the n-th resonance is at omega_ns = r_n^2 (Eq 3.49)."""
    return 2.0 * np.pi * np.sqrt(np.asarray(H) / J)


def modal_coefficients(sperm4, resonance2, loss_factor, xi0a, theta_hat, r, S1, S2):
    """Complex modal amplitudes a_n of xi_cr for a uniform flagellum (Eq 3.43-3.46).

    Parameters
    ----------
    sperm4, resonance2, loss_factor, xi0a : ndarray, shape (...)
        S_p^4, omega_ns^2, gamma and xi0a (broadcast together).
    theta_hat : complex ndarray, shape (...)
        theta0a exp(i phi_h).
    r, S1, S2 : ndarray, shape (n_modes,)
        Roots of Eq 3.38 and the integrals S_n1 = int Phi_n, S_n2 = int X Phi_n.

    Returns
    -------
    a : complex ndarray, shape (..., n_modes)
        q_n(t~) = Im[a_n e^{i 2 pi t~}].
    """
    sperm4 = np.asarray(sperm4, float)[..., None]
    resonance2 = np.asarray(resonance2, float)[..., None]
    loss_factor = np.asarray(loss_factor, float)[..., None]
    forcing = (resonance2 - 1j * sperm4) * (np.asarray(xi0a)[..., None] * S1 + np.asarray(theta_hat)[..., None] * S2)
    r4 = r**4
    return forcing / (r4 - resonance2 + 1j * (sperm4 + loss_factor * r4))


def modal_profile(a, xi0a, theta_hat, X, Phi, dPhi):
    """Profile xi_hat and slope amplitude from modal amplitudes (Eq 3.25, 3.36).

    Parameters
    ----------
    a : complex ndarray, shape (..., n_modes)
    xi0a : ndarray, shape (...)
    theta_hat : complex ndarray, shape (...)
    X : ndarray, shape (n_x,)
    Phi, dPhi : ndarray, shape (n_modes, n_x)

    Returns
    -------
    xi_hat, dxi_hat : complex ndarray, shape (..., n_x)
    """
    xi0a = np.asarray(xi0a)[..., None]
    theta_hat = np.asarray(theta_hat)[..., None]
    return xi0a + X * theta_hat + a @ Phi, theta_hat + a @ dPhi


def _krylov_series(k4, X, n_terms=KRYLOV_SERIES_TERMS):
    """Krylov functions K_j(X) = sum_m k4^m X^(4m+j-1) / (4m+j-1)!, j = 1..4.

    K1(0) = 1, K2'(0) = 1, K3''(0) = 1, K4'''(0) = 1; all other values and derivatives at 0 vanish.

    Parameters
    ----------
    k4 : complex ndarray, shape (m,)
    X : ndarray, shape (n_x,)

    Returns
    -------
    complex ndarray, shape (m, 4, n_x)
    """
    k4 = np.asarray(k4)[:, None]
    X = np.asarray(X, float)
    out = np.zeros((k4.shape[0], 4, X.size), dtype=complex)
    power = np.ones_like(k4)
    for m in range(n_terms):
        for j in range(4):
            order = 4 * m + j
            out[:, j, :] += power * (X**order / math.factorial(order))
        power = power * k4
    return out


def exact_profile(sperm4, resonance2, loss_factor, xi0a, theta_hat, X):
    """Exact steady profile of a uniform flagellum (constant-coefficient ODE of Eq 3.24).

    Solves (1 + i gamma) xi'''' = (omega_ns^2 - i S_p^4) xi on [0, 1] with xi(0) = xi0a,
    xi'(0) = theta_hat, xi''(1) = xi'''(1) = 0 (Eq 3.18 in complex form).

    Parameters
    ----------
    sperm4, resonance2, loss_factor, xi0a : ndarray, shape (...)
    theta_hat : complex ndarray, shape (...)
    X : ndarray, shape (n_x,)

    Returns
    -------
    xi_hat, dxi_hat : complex ndarray, shape (..., n_x)
    """
    shape = np.broadcast(np.asarray(sperm4), np.asarray(resonance2), np.asarray(loss_factor),
                         np.asarray(xi0a), np.asarray(theta_hat)).shape
    k4 = (np.broadcast_to(resonance2, shape) - 1j * np.broadcast_to(sperm4, shape)) / (
        1.0 + 1j * np.broadcast_to(loss_factor, shape)
    )
    xi0a = np.broadcast_to(np.asarray(xi0a, complex), shape)
    theta_hat = np.broadcast_to(np.asarray(theta_hat, complex), shape)
    X = np.asarray(X, float)
    xi_hat = np.empty(shape + (X.size,), dtype=complex)
    dxi_hat = np.empty_like(xi_hat)
    small = np.abs(k4) ** 0.25 <= KRYLOV_SERIES_LIMIT
    if np.any(small):
        xi_hat[small], dxi_hat[small] = _exact_series(k4[small], xi0a[small], theta_hat[small], X)
    if np.any(~small):
        xi_hat[~small], dxi_hat[~small] = _exact_exponential(k4[~small], xi0a[~small], theta_hat[~small], X)
    return xi_hat, dxi_hat


def _exact_series(k4, xi0a, theta_hat, X):
    """Krylov-function form of the exact solution, for |k| <= KRYLOV_SERIES_LIMIT."""
    K_X = _krylov_series(k4, X)  # (m, 4, n_x)
    K_1 = _krylov_series(k4, np.array([1.0]))[..., 0]  # (m, 4)
    K1, K2, K3, K4 = (K_1[:, j] for j in range(4))
    # xi = xi0a K1 + theta K2 + c3 K3 + c4 K4; K1' = k4 K4, K2' = K1, K3' = K2, K4' = K3.
    # xi''(1)  = xi0a k4 K3 + theta k4 K4 + c3 K1 + c4 K2 = 0
    # xi'''(1) = xi0a k4 K2 + theta k4 K3 + c3 k4 K4 + c4 K1 = 0
    a11, a12, b1 = K1, K2, -(xi0a * k4 * K3 + theta_hat * k4 * K4)
    a21, a22, b2 = k4 * K4, K1, -(xi0a * k4 * K2 + theta_hat * k4 * K3)
    det = a11 * a22 - a12 * a21
    c3 = (b1 * a22 - a12 * b2) / det
    c4 = (a11 * b2 - a21 * b1) / det
    coeff = np.stack([xi0a, theta_hat, c3, c4], axis=-1)  # (m, 4)
    xi = np.einsum("mj,mjx->mx", coeff, K_X)
    # derivative: xi' = xi0a k4 K4 + theta K1 + c3 K2 + c4 K3
    dcoeff = np.stack([theta_hat, c3, c4, xi0a * k4], axis=-1)
    dxi = np.einsum("mj,mjx->mx", dcoeff, K_X)
    return xi, dxi


def _exact_exponential(k4, xi0a, theta_hat, X):
    """Exponential form of the exact solution, each exponential anchored where it is at most 1."""
    k0 = k4 ** 0.25
    roots = k0[:, None] * np.array([1.0, 1j, -1.0, -1j])[None, :]  # (m, 4)
    anchor = np.where(roots.real > 0, 1.0, 0.0)  # e^{k (X - anchor)} <= 1 on [0, 1]
    at0 = np.exp(-roots * anchor)
    at1 = np.exp(roots * (1.0 - anchor))
    system = np.stack([at0, roots * at0, roots**2 * at1, roots**3 * at1], axis=-2)  # (m, 4 eq, 4 basis)
    rhs = np.stack([xi0a, theta_hat, np.zeros_like(xi0a), np.zeros_like(xi0a)], axis=-1)
    coeff = np.linalg.solve(system, rhs[..., None])[..., 0]  # (m, 4)
    basis = np.exp(roots[..., None] * (X[None, None, :] - anchor[..., None]))  # (m, 4, n_x)
    xi = np.einsum("mj,mjx->mx", coeff, basis)
    dxi = np.einsum("mj,mjx->mx", coeff * roots, basis)
    return xi, dxi
