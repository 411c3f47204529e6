"""Galerkin reduction of the 1D flagellum equation on cantilever modes, Eq 3.36-3.42.

Dimensionless model (Eq 3.23-3.24): X = x/L, t~ = f t, xi_cr = xi_c - xi0a sin 2 pi t~ - X theta0a
sin(2 pi t~ + phi_h) (Eq 3.22, 3.25), H(X) = rho_s A_s f^2 / E, Z(X) = c_perp f / E, J(X) = I / L^4.

Projection on the modes Phi_j (Eq 3.40) gives

    S_H q'' + (S_Z + gamma / (2 pi) S_J) q' + S_J q = Im[b e^{i 2 pi t~}],

    S_Hjn = int H Phi_j Phi_n,  S_Zjn = int Z Phi_j Phi_n,  S_Jjn = int J Phi_j'' Phi_n''

(S_J is Eq 3.40's int Phi_j (J Phi_n'')'' integrated by parts twice; the boundary terms vanish for
cantilever modes, and the form is symmetric), and the forcing of the rigid head motion

    b_j = 4 pi^2 (xi0a S_Hj + theta_hat S_xHj) - i 2 pi (xi0a S_Zj + theta_hat S_xZj),

theta_hat = theta0a e^{i phi_h}; its real and imaginary parts are the sin and cos forcing of Eq 3.40.
The steady solution q = Im[a e^{i 2 pi t~}] solves

    [(1 + i gamma) S_J - 4 pi^2 S_H + i 2 pi S_Z] a = b,

which is Eq 3.41-3.42 in complex form. H scales with f^2 and Z with f, so the integrals are taken once
at a reference frequency f_ref and scaled by (f / f_ref)^2 and f / f_ref.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.linalg import eigh


@dataclass(frozen=True)
class GalerkinIntegrals:
    """Integral constants of Eq 3.40 at a reference frequency (all dimensionless).

    Attributes
    ----------
    S_H, S_Z, S_J : ndarray, shape (n_modes, n_modes)
    S_Hj, S_xHj, S_Zj, S_xZj : ndarray, shape (n_modes,)
    """

    S_H: np.ndarray
    S_Z: np.ndarray
    S_J: np.ndarray
    S_Hj: np.ndarray
    S_xHj: np.ndarray
    S_Zj: np.ndarray
    S_xZj: np.ndarray


def galerkin_integrals(Phi, d2Phi, X, weights, H, Z, J) -> GalerkinIntegrals:
    """Integral constants of Eq 3.40 by quadrature.

    Parameters
    ----------
    Phi, d2Phi : ndarray, shape (n_modes, n_x)
        Modes and their second derivatives on the quadrature nodes.
    X, weights : ndarray, shape (n_x,)
        Quadrature nodes and weights on [0, 1].
    H, Z, J : ndarray, shape (n_x,)
        Dimensionless mass, normal drag and bending stiffness profiles at the reference frequency.

    Returns
    -------
    GalerkinIntegrals
    """
    wH, wZ, wJ = weights * H, weights * Z, weights * J
    return GalerkinIntegrals(
        S_H=(Phi * wH) @ Phi.T,
        S_Z=(Phi * wZ) @ Phi.T,
        S_J=(d2Phi * wJ) @ d2Phi.T,
        S_Hj=Phi @ wH,
        S_xHj=Phi @ (wH * X),
        S_Zj=Phi @ wZ,
        S_xZj=Phi @ (wZ * X),
    )


def harmonic_coefficients(S: GalerkinIntegrals, frequency_ratio, loss_factor, xi0a, theta_hat):
    """Steady modal amplitudes a of Eq 3.41-3.42 (complex form), batched over frequencies.

    Parameters
    ----------
    S : GalerkinIntegrals
        At the reference frequency.
    frequency_ratio : ndarray, shape (m,)
        f / f_ref.
    loss_factor, xi0a : ndarray, shape (m,) or scalars
    theta_hat : complex ndarray, shape (m,) or scalar

    Returns
    -------
    a : complex ndarray, shape (m, n_modes)
    """
    ratio = np.atleast_1d(np.asarray(frequency_ratio, float))
    m = ratio.size
    gamma = np.broadcast_to(loss_factor, (m,))[:, None, None]
    xi0a = np.broadcast_to(xi0a, (m,))[:, None]
    theta_hat = np.broadcast_to(theta_hat, (m,))[:, None]
    r1 = ratio[:, None, None]
    system = (1.0 + 1j * gamma) * S.S_J - 4.0 * np.pi**2 * r1**2 * S.S_H + 2j * np.pi * r1 * S.S_Z
    rhs = forcing_vector(S, xi0a, theta_hat, ratio[:, None])
    return np.linalg.solve(system, rhs[..., None])[..., 0]


def natural_frequency_ratios(S: GalerkinIntegrals) -> np.ndarray:
    """Undamped natural frequencies over f_ref: S_J phi = 4 pi^2 (f_n / f_ref)^2 S_H phi (Eq 3.49).

    Returns
    -------
    ndarray, shape (n_modes,), ascending; empty for a massless flagellum (S_H = 0).
    """
    if not np.any(S.S_H):
        return np.zeros(0)
    eigenvalues = eigh(S.S_J, 4.0 * np.pi**2 * S.S_H, eigvals_only=True)
    return np.sqrt(np.clip(eigenvalues, 0.0, None))


def transient_matrices(S: GalerkinIntegrals, loss_factor):
    """Mass, damping and stiffness matrices of Eq 3.40 in dimensionless time t~ = f_ref t.

    Returns
    -------
    M, C, K : ndarray, shape (n_modes, n_modes)
        M q'' + C q' + K q = Im[b e^{i 2 pi t~}].
    """
    return S.S_H, S.S_Z + loss_factor / (2.0 * np.pi) * S.S_J, S.S_J


def forcing_vector(S: GalerkinIntegrals, xi0a, theta_hat, frequency_ratio=1.0):
    """Complex forcing b of Eq 3.40 (rigid head motion), broadcast over leading axes.

    Parameters
    ----------
    S : GalerkinIntegrals
    xi0a, theta_hat, frequency_ratio : scalars or ndarray, shape (..., 1)

    Returns
    -------
    complex ndarray, shape (..., n_modes)
    """
    ratio = frequency_ratio
    return 4.0 * np.pi**2 * ratio**2 * (xi0a * S.S_Hj + theta_hat * S.S_xHj) - 2j * np.pi * ratio * (
        xi0a * S.S_Zj + theta_hat * S.S_xZj
    )
