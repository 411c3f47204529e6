"""How finely a beam1d case is resolved, and how converged its result is (modes and quadrature).

Owns the automatic choice of modes for numerics.rtol (`choose_resolution`, and the mode-count rules
`first_modes`, `more_modes`, `comparison_modes` that the block route of afms_cli.models.beam1d.block
shares), the convergence report of summary.json at the headline frequency (`convergence_report`: modes,
1.5x quadrature, and the exact route for a uniform flagellum) and the warnings it gives
(`convergence_warnings`).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np

from afms_cli.models.base import ValidityWarning
from afms_cli.models.beam1d.case import MAX_MODES, Beam1DCase
from afms_cli.models.beam1d.problem import BeamProblem, ModalBasis, build_problem
from afms_cli.models.beam1d.response import judged_quantity, relative_change, response
from afms_cli.physics import cantilever

#: Largest number of modes the automatic choice goes to.
MAX_AUTO_MODES = 120
#: Smallest number of modes the automatic choice starts from.
AUTO_MODES_START = 8
#: Quadrature points of the exact and Cauchy-Euler routes (smooth integrands; checked against 1.5x).
CLOSED_FORM_QUADRATURE = 400


def first_modes(resonances_below: int) -> int:
    """Modes the automatic choice starts from: 4 above the resonances in the band, within its bounds.

    Parameters
    ----------
    resonances_below : int
        How many natural frequencies lie below the highest frequency (Eq 3.49).

    Returns
    -------
    int
        Between AUTO_MODES_START and MAX_AUTO_MODES.
    """
    return min(MAX_AUTO_MODES, max(AUTO_MODES_START, resonances_below + 4))


def more_modes(n_modes: int) -> int:
    """The next number of modes the automatic choice tries.

    Parameters
    ----------
    n_modes : int

    Returns
    -------
    int
        n + max(4, n // 4), at most MAX_AUTO_MODES.
    """
    return min(MAX_AUTO_MODES, n_modes + max(4, n_modes // 4))


def comparison_modes(n_modes: int) -> int:
    """The number of modes a given number of modes is compared with (modes given, not chosen).

    Parameters
    ----------
    n_modes : int

    Returns
    -------
    int
        n + max(4, n // 4), or n - max(4, n // 4) if that would exceed MAX_MODES.
    """
    step = max(4, n_modes // 4)
    return n_modes + step if n_modes + step <= MAX_MODES else n_modes - step


@dataclass(frozen=True)
class Resolution:
    """Modes and quadrature used, and how converged the judged quantity is in modes.

    Attributes
    ----------
    modes : int or None
        None for the closed-form routes.
    quadrature : int
    modal_change : float or None
        Relative change at the last step of the automatic choice (None if modes were given).
    converged : bool
    """

    modes: int | None
    quadrature: int
    modal_change: float | None
    converged: bool


def _resonances_below(problem: BeamProblem, frequencies: np.ndarray) -> int:
    """Uniform-beam estimate of how many natural frequencies lie below the highest frequency (Eq 3.49)."""
    ratio = float(np.max(frequencies)) / problem.f_ref
    omega_ns = 2 * np.pi * np.sqrt(problem.H_root * ratio**2 / problem.J_root)
    return int(np.searchsorted((np.arange(1, 400) - 0.5) ** 2 * np.pi**2, omega_ns))


def choose_resolution(case: Beam1DCase, frequencies: np.ndarray, progress: Callable[[str], None]):
    """Pick modes (for numerics.rtol) and quadrature.

    Parameters
    ----------
    case : Beam1DCase
    frequencies : ndarray, shape (m,), Hz
        Where the judged quantity must converge.
    progress : callable of str
        Told each step of the automatic choice.

    Returns
    -------
    resolution : Resolution
    problem : BeamProblem
        On the chosen quadrature.
    basis : ModalBasis or None
        None for the closed-form routes.
    """
    numerics = case.numerics
    method = numerics.method
    if method != "modal":
        n_quad = CLOSED_FORM_QUADRATURE if numerics.quadrature == "auto" else numerics.quadrature
        return Resolution(None, n_quad, None, True), build_problem(case, n_quad), None

    def setup(n_modes: int):
        n_quad = cantilever.quadrature_points_for(n_modes) if numerics.quadrature == "auto" else numerics.quadrature
        problem = build_problem(case, n_quad)
        return problem, ModalBasis.build(problem, n_modes)

    if numerics.modes != "auto":
        problem, basis = setup(numerics.modes)
        return Resolution(numerics.modes, problem.X.size, None, True), problem, basis

    probe = build_problem(case, 64)
    n_modes = first_modes(_resonances_below(probe, frequencies))
    problem, basis = setup(n_modes)
    current = judged_quantity(problem, response(problem, method, basis, frequencies))
    while True:
        n_next = more_modes(n_modes)
        problem_next, basis_next = setup(n_next)
        following = judged_quantity(problem_next, response(problem_next, method, basis_next, frequencies))
        change = relative_change(following, current)
        progress(f"modes {n_modes} -> {n_next}: relative change {change:.2e}")
        n_modes, problem, basis, current = n_next, problem_next, basis_next, following
        if change <= numerics.rtol or n_modes >= MAX_AUTO_MODES:
            return Resolution(n_modes, problem.X.size, change, change <= numerics.rtol), problem, basis


def convergence_report(case: Beam1DCase, resolution: Resolution, problem: BeamProblem, basis: ModalBasis | None,
                       frequency: float) -> dict:
    """Convergence report at the headline frequency: modes, quadrature, and exact route if uniform.

    Parameters
    ----------
    case : Beam1DCase
    resolution : Resolution
        What `choose_resolution` chose.
    problem : BeamProblem
    basis : ModalBasis or None
    frequency : float, Hz

    Returns
    -------
    dict
        modes, modes_converged, modal_rel_change, quadrature_points, quadrature_rel_change, and
        exact_rel_diff for the modal route of a uniform flagellum (summary.json's 'convergence').
    """
    f = np.array([frequency])
    method = case.numerics.method
    here = float(judged_quantity(problem, response(problem, method, basis, f))[0])
    finer_quad = build_problem(case, int(1.5 * resolution.quadrature))
    finer_basis = ModalBasis.build(finer_quad, basis.r.size) if basis is not None else None
    finer = float(judged_quantity(finer_quad, response(finer_quad, method, finer_basis, f))[0])
    modal_change, converged = resolution.modal_change, resolution.converged
    if method == "modal" and modal_change is None:  # modes given: measure the change with more modes here
        other = comparison_modes(basis.r.size)
        other_value = float(judged_quantity(problem, response(problem, method, ModalBasis.build(problem, other), f))[0])
        modal_change = abs(other_value - here) / abs(here) if here != 0 else 0.0
        converged = modal_change <= case.numerics.rtol
    report = {
        "modes": resolution.modes,
        "modes_converged": converged,
        "modal_rel_change": modal_change,
        "quadrature_points": resolution.quadrature,
        "quadrature_rel_change": abs(finer - here) / abs(finer) if finer != 0 else 0.0,
    }
    if method == "modal" and problem.uniform:
        exact = float(judged_quantity(problem, response(problem, "exact", None, f))[0])
        report["exact_rel_diff"] = abs(here - exact) / abs(exact) if exact != 0 else 0.0
    return report


def convergence_warnings(case: Beam1DCase, report: dict) -> list[ValidityWarning]:
    """Warnings when the modal solution is not converged to numerics.rtol (modes, or against the exact route).

    Parameters
    ----------
    case : Beam1DCase
    report : dict
        What `convergence_report` returned.

    Returns
    -------
    list of ValidityWarning
        'modal_convergence' and/or 'modal_vs_exact'.
    """
    rtol = case.numerics.rtol
    warnings = []
    if report["modes_converged"] is False:
        warnings.append(ValidityWarning(
            "modal_convergence", f"with {report['modes']} modes v still changes by {report['modal_rel_change']:.2e} "
            f"relative when modes are added, above numerics.rtol = {rtol:g}; give more modes"))
    if report.get("exact_rel_diff", 0.0) > 10 * rtol:
        warnings.append(ValidityWarning(
            "modal_vs_exact", f"the modal solution differs from the exact uniform solution by "
            f"{report['exact_rel_diff']:.2e} relative (above 10 x numerics.rtol); give more modes or method: exact"))
    return warnings
