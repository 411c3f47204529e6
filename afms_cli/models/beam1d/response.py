"""The steady beat of a beam1d problem and what it gives at each frequency (Eq 3.30-3.35).

Owns the three routes to the complex profile xi_hat (`beat`: modal Galerkin, exact uniform closed form,
Cauchy-Euler taper), the period-averaged results in chunks of frequencies (`response`), the quantity a
case is judged by (`judged_quantity`) and how much it changed (`relative_change`), and the headline
figures of summary.json at one frequency (`headline_figures`).
"""

from __future__ import annotations

import numpy as np

from afms_cli.models.beam1d.problem import BeamProblem, ModalBasis
from afms_cli.physics import cantilever, cauchy_euler, galerkin, propulsion, uniform

#: Frequencies evaluated at once (bounds memory: chunk x quadrature points complex arrays).
FREQUENCY_CHUNK = 2048


def beat(problem: BeamProblem, method: str, basis: ModalBasis | None, frequency: np.ndarray,
         X_eval: np.ndarray | None = None):
    """Complex profile xi_hat and slope amplitude at X_eval (default: quadrature nodes).

    Parameters
    ----------
    problem : BeamProblem
    method : {'modal', 'exact', 'cauchy_euler'}
    basis : ModalBasis or None (needed for 'modal')
    frequency : ndarray, shape (m,), Hz
    X_eval : ndarray, shape (n_eval,), optional
        Where to evaluate, in X = x / L.

    Returns
    -------
    xi_hat, dxi_hat : complex ndarray, shape (m, n_eval)
    """
    frequency = np.asarray(frequency, float)
    ratio = frequency / problem.f_ref
    gamma = problem.gamma(frequency)
    xi0a, theta_hat = problem.drive.amplitudes(frequency, problem.length)
    X = problem.X if X_eval is None else X_eval
    if method == "cauchy_euler":
        return cauchy_euler.profile(problem.Z_ref[0] * ratio, problem.J_root, gamma, problem.taper, xi0a, theta_hat, X)
    sperm4 = 2 * np.pi * problem.Z_root * ratio / problem.J_root  # S_p^4, Eq 3.47 (root section)
    resonance2 = 4 * np.pi**2 * problem.H_root * ratio**2 / problem.J_root  # omega_ns^2, Eq 3.48
    if method == "exact":
        return uniform.exact_profile(sperm4, resonance2, gamma, xi0a, theta_hat, X)
    if problem.uniform:
        a = uniform.modal_coefficients(sperm4, resonance2, gamma, xi0a, theta_hat, basis.r, basis.S1, basis.S2)
    else:
        a = galerkin.harmonic_coefficients(basis.integrals, ratio, gamma, xi0a, theta_hat)
    if X_eval is None:
        Phi, dPhi = basis.Phi, basis.dPhi
    else:
        Phi, dPhi = cantilever.mode_shapes(basis.r, X_eval, max_derivative=1)
    return uniform.modal_profile(a, xi0a, theta_hat, X, Phi, dPhi)


def response(problem: BeamProblem, method: str, basis: ModalBasis | None, frequency: np.ndarray) -> dict:
    """Period-averaged results at each frequency (Eq 3.30-3.35), computed in chunks.

    Parameters
    ----------
    problem : BeamProblem
    method : {'modal', 'exact', 'cauchy_euler'}
    basis : ModalBasis or None (needed for 'modal')
    frequency : array_like, shape (m,), Hz

    Returns
    -------
    dict of ndarray, shape (m,)
        'V_cs', 'max_slope', and for a dimensional case 'velocity' (m/s) and 'efficiency'.
    """
    frequency = np.atleast_1d(np.asarray(frequency, float))
    parts: dict[str, list[np.ndarray]] = {}
    for start in range(0, frequency.size, FREQUENCY_CHUNK):
        f = frequency[start : start + FREQUENCY_CHUNK]
        xi_hat, dxi_hat = beat(problem, method, basis, f)
        P, Q = 2j * np.pi * xi_hat, dxi_hat  # amplitudes of d xi/d t~ and d xi/d X
        kernel = propulsion.mean_thrust_kernel(P, Q)
        out = {"V_cs": propulsion.motility(kernel, problem.weights), "max_slope": np.abs(Q).max(axis=-1)}
        if problem.dimensional:
            thrust = propulsion.mean_thrust(kernel, problem.c_par, problem.c_perp, problem.weights, problem.length, f)
            power = propulsion.transverse_power(P, Q, problem.c_par, problem.c_perp, problem.weights,
                                                problem.length, f)
            out["velocity"] = thrust / problem.axial_drag  # Eq 3.29/3.30
            out["efficiency"] = propulsion.actuation_efficiency(thrust, problem.axial_drag, power)  # Eq 3.34
        for key, value in out.items():
            parts.setdefault(key, []).append(value)
    return {key: np.concatenate(value) for key, value in parts.items()}


def judged_quantity(problem: BeamProblem, values: dict) -> np.ndarray:
    """The quantity a case is judged by: the velocity, or V_cs for a case given by groups.

    Parameters
    ----------
    problem : BeamProblem
    values : dict of ndarray, shape (m,)
        What `response` returned.

    Returns
    -------
    ndarray, shape (m,)
        m/s, or dimensionless V_cs.
    """
    return values["velocity"] if problem.dimensional else values["V_cs"]


def relative_change(new: np.ndarray, old: np.ndarray) -> float:
    """max |new - old| / max |new|: how much a judged quantity changed (0 if new is all zero).

    Parameters
    ----------
    new, old : ndarray, shape (m,)

    Returns
    -------
    float
    """
    scale = float(np.max(np.abs(new)))
    return float(np.max(np.abs(new - old)) / scale) if scale > 0 else 0.0


def _groups_at(problem: BeamProblem, frequency: float) -> dict:
    """S_p, omega_ns (Eq 3.47-3.48, root section) and gamma at one frequency."""
    ratio = frequency / problem.f_ref
    return {
        "Sp": float(uniform.sperm_number(problem.Z_root * ratio, problem.J_root)),
        "omega_ns": float(uniform.resonance_index(problem.H_root * ratio**2, problem.J_root)),
        "gamma": float(problem.gamma(np.array([frequency]))[0]),
    }


def headline_figures(problem: BeamProblem, method: str, basis: ModalBasis | None, frequency: float,
                     values: dict, i: int) -> dict:
    """Headline figures at one frequency (index i of `values`): the summary keys of a beam1d point.

    Parameters
    ----------
    problem : BeamProblem
    method : {'modal', 'exact', 'cauchy_euler'}
    basis : ModalBasis or None
    frequency : float, Hz
    values : dict of ndarray
        What `response` returned; entry i is at `frequency`.
    i : int

    Returns
    -------
    dict
        V_cs, V_cs_1e6, Sp, omega_ns, gamma, max_slope_rad; for a dimensional case also f_Hz, v_um_s, c_bar,
        efficiency, y0a_m, theta0a_rad and tip_amplitude_m.
    """
    out: dict = {"V_cs": float(values["V_cs"][i]), "V_cs_1e6": float(values["V_cs"][i] * 1e6)}
    out.update(_groups_at(problem, frequency))
    out["max_slope_rad"] = float(values["max_slope"][i])
    if problem.dimensional:
        velocity = float(values["velocity"][i])
        y0a, theta0a = problem.drive.dimensional(np.array([frequency]))
        xi_tip, _ = beat(problem, method, basis, np.array([frequency]), np.array([1.0]))
        out.update({
            "f_Hz": frequency,
            "v_um_s": velocity * 1e6,
            "c_bar": float(values["V_cs"][i] * problem.length * frequency / velocity) if velocity != 0 else None,
            "efficiency": float(values["efficiency"][i]),
            "y0a_m": float(y0a[0]),
            "theta0a_rad": float(theta0a[0]),
            "tip_amplitude_m": float(np.abs(xi_tip[0, 0]) * problem.length),
        })
    return out
