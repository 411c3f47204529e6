"""`afms beam1d`: the 1D flagellum of Chapter 3 (Sec 3.3-3.9, Appendix A), one case point at a time.

Scaling. The solver works in the dimensionless model of Eq 3.23-3.24: X = x / L, t~ = f t, xi = y / L,
H(X) = rho_s A_s f^2 / E, Z(X) = c_perp f / E, J(X) = I / L^4 and gamma = eta omega / E. The profiles H
and Z are built once at a reference frequency f_ref and scaled by (f / f_ref)^2 and f / f_ref for other
frequencies. A steady beat is xi = Im[xi_hat(X) e^{i 2 pi t~}]; its period averages are exact
(physics.propulsion). Dimensional results come back through Eq 3.30: v = L^2 f / (L int c_par dX +
6 pi mu R_H) int (c_par - c_perp) <xi_t xi_X / (1 + xi_X^2)> dX. A case given by its groups (S_p,
omega_ns, gamma, xi0a, theta0a, phi_h) is the uniform problem with J = 1, Z = S_p^4 / (2 pi),
H = omega_ns^2 / (4 pi^2) at f_ref = 1: it has a motility V_cs but no dimensional speed.

Three routes give xi_hat: `modal` (Galerkin on cantilever modes, Eq 3.40-3.46; the thesis's method),
`exact` (uniform closed form) and `cauchy_euler` (Appendix A, massless linear taper). The modal route
reports how converged it is in modes and quadrature and, for a uniform flagellum, its difference from
the exact route.

This module owns `solve_point` (the registry's entry: one case to a PointResult), the tables it writes
(response, peaks, natural_frequencies, profile; transient from afms_cli.models.beam1d.transient) and
`case_label` (the case's parameters, for error messages). The problem, the beat, the resolution and the
validity bounds live in problem.py, response.py, resolution.py and validity.py beside it.
"""

from __future__ import annotations

from typing import Callable

import numpy as np

from afms_cli.errors import SolverError
from afms_cli.models.base import PointResult, naming_the_case, plausibility_warnings
from afms_cli.models.beam1d.case import Beam1DCase
from afms_cli.models.beam1d.peaks import locate_peaks
from afms_cli.models.beam1d.problem import BeamProblem, ModalBasis, natural_frequencies, reference_frequency
from afms_cli.models.beam1d.resolution import choose_resolution, convergence_report, convergence_warnings
from afms_cli.models.beam1d.response import beat, headline_figures, judged_quantity, response
from afms_cli.models.beam1d.validity import material_warnings, validity_warnings
from afms_cli.physics import uniform


def case_label(case: Beam1DCase) -> str:
    """A one-line description of a case's parameters, for error messages.

    Parameters
    ----------
    case : Beam1DCase

    Returns
    -------
    str
        The groups, or L, d0, lambda, E, rho_s and the frequency (or band).
    """
    if case.groups is not None:
        g = case.groups
        return f"S_p={g.Sp:g}, omega_ns={g.omega_ns:g}, gamma={g.gamma:g}, xi0a={g.xi0a:g}, theta0a={g.theta0a:g}"
    f, m = case.flagellum, case.material
    drive = case.actuation.frequency if case.actuation.frequency is not None else (
        f"{case.actuation.band.start:g}-{case.actuation.band.stop:g} Hz")
    return (f"L={f.length:g} m, d0={f.root_diameter:g} m, lambda={f.taper:g}, E={m.youngs_modulus:g} Pa, "
            f"rho_s={m.density:g} kg/m^3, f={drive}")


def solve_point(case: Beam1DCase, progress: Callable[[str], None] = lambda message: None) -> PointResult:
    """Solve one validated beam1d case (single frequency or band, optional transient).

    Parameters
    ----------
    case : Beam1DCase
        Validated.
    progress : callable of str, optional
        Told each solver step (shown with --verbose).

    Returns
    -------
    PointResult
        summary: headline figures (see the README, "afms beam1d"); tables: 'profile' and, for a band,
        'response', 'peaks', 'natural_frequencies'; for a transient, 'transient'.

    Raises
    ------
    SolverError
        Naming the case's parameters, if a solve fails or gives non-finite values.
    """
    with naming_the_case("beam1d", case_label(case), case):
        result = _solve_point(case, progress)
    result.warnings.extend(plausibility_warnings(case))
    return result


def _solve_point(case: Beam1DCase, progress: Callable[[str], None]) -> PointResult:
    band = None if case.groups is not None else case.actuation.band
    if band is not None:
        spacing = np.geomspace if band.spacing == "log" else np.linspace
        frequencies = spacing(band.start, band.stop, band.points)
    else:
        frequencies = np.array([reference_frequency(case)])
    method = case.numerics.method
    resolution, problem, basis = choose_resolution(case, frequencies, progress)
    values = response(problem, method, basis, frequencies)
    _check_finite(values)
    quantity = judged_quantity(problem, values)
    i_best = int(np.argmax(quantity)) if band is not None else 0
    tables: dict = {}
    summary: dict = {"method": method}

    natural = natural_frequencies(problem, basis)
    if band is not None:
        def evaluate(f):
            return judged_quantity(problem, response(problem, method, basis, f))

        peaks = locate_peaks(evaluate, frequencies, quantity, natural)
        best = max([(p.value, p.frequency) for p in peaks] + [(float(quantity[i_best]), float(frequencies[i_best]))])
        f_best = best[1]
        best_values = response(problem, method, basis, np.array([f_best]))
        summary.update(headline_figures(problem, method, basis, f_best, best_values, 0))
        summary["peaks"] = [
            {"f_Hz": p.frequency, "v_um_s": p.value * 1e6, "fwhm_Hz": p.fwhm, "mode": p.mode} for p in peaks
        ]
        summary["v_max_um_s"] = best[0] * 1e6
        summary["f_at_max_Hz"] = f_best
        tables["response"] = _response_table(problem, frequencies, values)
        tables["peaks"] = {
            "f_Hz": np.array([p.frequency for p in peaks]),
            "v_um_s": np.array([p.value * 1e6 for p in peaks]),
            "fwhm_Hz": [p.fwhm for p in peaks],  # None (null) where a neighbour or the band edge comes first
            "mode": [p.mode for p in peaks],
        }
    else:
        f_best = float(frequencies[0])
        summary.update(headline_figures(problem, method, basis, f_best, values, 0))
    if natural.size:
        tables["natural_frequencies"] = {"mode": np.arange(1, natural.size + 1), "f_Hz": natural}
        summary["natural_frequencies_Hz"] = [float(f) for f in natural if band is None or f <= band.stop * 1.5]

    summary["convergence"] = convergence_report(case, resolution, problem, basis, f_best)
    tables["profile"] = _profile_table(problem, method, basis, f_best, case)
    if case.numerics.transient is not None:
        from afms_cli.models.beam1d.transient import integrate

        transient_summary, transient_table = integrate(problem, basis, case.numerics.transient, summary, progress)
        summary["transient"] = transient_summary
        tables["transient"] = transient_table
    warnings = (validity_warnings(case, problem, frequencies, values)
                + convergence_warnings(case, summary["convergence"]) + material_warnings(case))
    return PointResult(summary=summary, tables=tables, warnings=warnings)


def _check_finite(values: dict) -> None:
    for key, array in values.items():
        if not np.all(np.isfinite(array)):
            raise SolverError(f"beam1d produced non-finite '{key}'")


def _response_table(problem: BeamProblem, frequencies: np.ndarray, values: dict) -> dict:
    """The frequency response of a band (Figs 3-11, 3-15 to 3-17): one row per frequency."""
    y0a, theta0a = problem.drive.dimensional(frequencies)
    ratio = frequencies / problem.f_ref
    return {
        "f_Hz": frequencies,
        "v_um_s": values["velocity"] * 1e6,
        "V_cs": values["V_cs"],
        "efficiency": values["efficiency"],
        "max_slope_rad": values["max_slope"],
        "y0a_m": y0a,
        "theta0a_rad": theta0a,
        "Sp": uniform.sperm_number(problem.Z_root * ratio, problem.J_root),
        "omega_ns": uniform.resonance_index(problem.H_root * ratio**2, problem.J_root),
        "gamma": problem.gamma(frequencies),
    }


def _profile_table(problem: BeamProblem, method: str, basis: ModalBasis | None, frequency: float,
                   case: Beam1DCase) -> dict:
    """Tail profile at instants of one period (Fig 3-31): rows (instant, x)."""
    X_out = np.linspace(0.0, 1.0, case.outputs.profile_points)
    xi_hat, _ = beat(problem, method, basis, np.array([frequency]), X_out)
    instants = np.arange(case.outputs.profile_instants) / case.outputs.profile_instants
    xi = np.imag(xi_hat[0][None, :] * np.exp(2j * np.pi * instants)[:, None])  # (instants, x)
    scale = problem.length if problem.dimensional else 1.0
    table = {
        "instant": np.repeat(np.arange(instants.size), X_out.size),
        "t_over_T": np.repeat(instants, X_out.size),
        "X": np.tile(X_out, instants.size),
    }
    if problem.dimensional:
        table["x_um"] = table["X"] * scale * 1e6
        table["y_um"] = xi.ravel() * scale * 1e6
    else:
        table["xi"] = xi.ravel()
    return table
