"""Transient solution of the modal equations of Eq 3.40 with scipy's stiff integrators.

Scaling as in afms_cli.models.beam1d.solve (Eq 3.23-3.24): dimensionless time t~ = f t, modal
coordinates q_n of xi_cr. The flagellum starts straight and at rest relative to the head (q = q' = 0)
and the head starts moving at t~ = 0. The system M q'' + C q' + K q = Im[b e^{i 2 pi t~}] is linear
with constant matrices, so its Jacobian is exact and constant: [[0, I], [-M^-1 K, -M^-1 C]] (or
-C^-1 K for a massless flagellum).
The period-mean velocity of each period (Eq 3.30, sampled in time) must settle onto the steady state.
"""

from __future__ import annotations

from typing import Callable

import numpy as np
from scipy.integrate import solve_ivp

from afms_cli.errors import SolverError
from afms_cli.models.beam1d.case import Transient
from afms_cli.models.beam1d.problem import BeamProblem, ModalBasis
from afms_cli.physics import galerkin

#: A transient has settled when its last period's mean is within this of the steady state.
SETTLED_RTOL = 1e-3


def _system(problem: BeamProblem, basis: ModalBasis):
    """The modal matrices M, C, K and the forcing b of Eq 3.40 at f_ref, with the modes and the drive."""
    if basis.integrals is None:  # a uniform flagellum's basis carries only the diagonal closed form
        basis = ModalBasis.build(problem, basis.r.size, full_system=True)
    Phi, dPhi, S = basis.Phi, basis.dPhi, basis.integrals
    gamma = float(problem.gamma(np.array([problem.f_ref]))[0])
    M, C, K = galerkin.transient_matrices(S, gamma)
    xi0a, theta_hat = problem.drive.amplitudes(np.array([problem.f_ref]), problem.length)
    b = galerkin.forcing_vector(S, xi0a[0], theta_hat[0])
    return Phi, dPhi, M, C, K, b, float(xi0a[0]), complex(theta_hat[0])


def integrate(problem: BeamProblem, basis: ModalBasis, settings: Transient, steady: dict,
              progress: Callable[[str], None]):
    """Integrate Eq 3.40 from rest for `settings.periods` periods.

    Parameters
    ----------
    problem : afms_cli.models.beam1d.problem.BeamProblem
    basis : afms_cli.models.beam1d.problem.ModalBasis
    settings : Transient
    steady : dict
        The steady-state summary (for 'v_um_s' or 'V_cs').

    Returns
    -------
    summary : dict
        periods, last-period mean, its relative difference from the steady state, settled, nfev, njev.
    table : dict of ndarray
        Per period: 'period', and 'v_um_s' (or 'V_cs').
    """
    Phi, dPhi, M, C, K, b, xi0a, theta_hat = _system(problem, basis)
    n = M.shape[0]
    massless = not np.any(M)
    if massless:
        C_inv = np.linalg.inv(C)
        jacobian = -C_inv @ K

        def rhs(t, y):
            force = b.real * np.sin(2 * np.pi * t) + b.imag * np.cos(2 * np.pi * t)
            return C_inv @ (force - K @ y)

        y0 = np.zeros(n)
    else:
        M_inv = np.linalg.inv(M)
        jacobian = np.block([[np.zeros((n, n)), np.eye(n)], [-M_inv @ K, -M_inv @ C]])

        def rhs(t, y):
            force = b.real * np.sin(2 * np.pi * t) + b.imag * np.cos(2 * np.pi * t)
            return np.concatenate([y[n:], M_inv @ (force - C @ y[n:] - K @ y[:n])])

        y0 = np.zeros(2 * n)
    spp = settings.samples_per_period
    times = np.arange(settings.periods * spp + 1) / spp
    scale = max(abs(xi0a), abs(theta_hat), 1e-300)
    # BDF and Radau take a constant Jacobian as an array (never re-evaluated); LSODA needs a callable.
    jac = (lambda t, y: jacobian) if settings.method == "LSODA" else jacobian
    solution = solve_ivp(rhs, (0.0, float(settings.periods)), y0, method=settings.method, t_eval=times,
                         jac=jac, rtol=settings.rtol, atol=settings.rtol * scale * 1e-3)
    if not solution.success or not np.all(np.isfinite(solution.y)):
        raise SolverError(f"transient integration failed at t~ = {solution.t[-1] if solution.t.size else 0:.4g} "
                          f"periods: {solution.message}")
    q = solution.y[:n]
    tau = solution.t
    if massless:  # q' from the first-order equation itself, exactly
        force = np.outer(b.real, np.sin(2 * np.pi * tau)) + np.outer(b.imag, np.cos(2 * np.pi * tau))
        q_dot = C_inv @ (force - K @ q)
    else:
        q_dot = solution.y[n:]
    # Eq 3.25: xi_c = xi_cr + rigid head motion; time derivative in t~.
    xi_t = 2 * np.pi * (xi0a * np.cos(2 * np.pi * tau)[:, None]
                        + problem.X[None, :] * np.abs(theta_hat) * np.cos(2 * np.pi * tau + np.angle(theta_hat))[:, None])
    xi_t = xi_t + (Phi.T @ q_dot).T
    xi_X = np.abs(theta_hat) * np.sin(2 * np.pi * tau + np.angle(theta_hat))[:, None] + (dPhi.T @ q).T
    integrand = xi_t * xi_X / (1.0 + xi_X**2)  # Eq 3.30
    if problem.dimensional:
        thrust = problem.length**2 * problem.f_ref * (integrand @ ((problem.c_par - problem.c_perp) * problem.weights))
        instantaneous = thrust / problem.axial_drag * 1e6
        key, reference = "v_um_s", steady["v_um_s"]
    else:
        instantaneous = -(integrand @ problem.weights)
        key, reference = "V_cs", steady["V_cs"]
    per_period = instantaneous[:-1].reshape(settings.periods, spp).mean(axis=1)  # periodic trapezoid
    last = float(per_period[-1])
    rel = abs(last - reference) / abs(reference) if reference != 0 else abs(last)
    progress(f"transient: {settings.periods} periods, last-period mean {last:.6g}, {rel:.2e} from steady")
    summary = {
        "periods": settings.periods,
        f"last_period_{key}": last,
        "rel_diff_to_steady": rel,
        "settled": rel <= SETTLED_RTOL,
        "nfev": int(solution.nfev),
        "njev": int(solution.njev),
        "nlu": int(solution.nlu),
    }
    return summary, {"period": np.arange(1, settings.periods + 1), key: per_period}
