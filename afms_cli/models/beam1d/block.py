"""Many uniform beam1d points at once: the closed form of Eq 3.43-3.48 over a block of groups.

Scaling as in afms_cli.models.beam1d.solve (Eq 3.23-3.24): a case given by its groups (S_p,
omega_ns, gamma, xi0a, theta0a, phi_h) is the dimensionless uniform problem, and every point of a
block shares the modes and the quadrature, so the modal amplitudes of Eq 3.44-3.46 of all points are
one broadcast and the profiles one matrix product (points x modes) @ (modes x nodes). The sweep calls
`plan_block` once (it chooses the modes for the whole sweep on a probe of its points, to numerics.rtol,
with the mode-count rules of afms_cli.models.beam1d.resolution, and reports the modal, quadrature and
exact-route errors) and `solve_block` on each chunk.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from afms_cli.models.beam1d.resolution import (
    CLOSED_FORM_QUADRATURE,
    MAX_AUTO_MODES,
    comparison_modes,
    first_modes,
    more_modes,
)
from afms_cli.models.beam1d.response import relative_change
from afms_cli.models.beam1d.validity import SLOPE_BOUND
from afms_cli.physics import cantilever, propulsion, uniform

#: The group fields a block may vary.
GROUP_FIELDS = ("Sp", "omega_ns", "gamma", "xi0a", "theta0a", "phi_h")
#: Points evaluated at once inside solve_block (bounds memory: points x nodes complex arrays).
INNER_CHUNK = 4096


@dataclass(frozen=True)
class BlockPlan:
    """What every chunk of a block sweep shares.

    Attributes
    ----------
    base : dict
        Group values of the base case (phi_h in degrees).
    method : {'modal', 'exact'}
    modes : int or None
    quadrature : int
    report : dict
        Convergence on the probe points: modal_rel_change, quadrature_rel_change, exact_rel_diff.
    """

    base: dict
    method: str
    modes: int | None
    quadrature: int
    report: dict

    def route_report(self) -> dict:
        """The route, modes, quadrature and convergence report, for the sweep's summary."""
        return {"route": f"block ({self.method}, uniform closed form)", "modes": self.modes,
                "quadrature_points": self.quadrature, **self.report}


def plan_block(base_case, probe: dict[str, np.ndarray], rtol: float | None = None) -> BlockPlan | None:
    """A plan for evaluating points of `base_case` with the given fields varied, or None if it cannot.

    Parameters
    ----------
    base_case : Beam1DCase
    probe : dict of dotted path -> ndarray, shape (m,)
        Representative points (the sweep's corners and a seeded sample); their paths are the varied fields.
    rtol : float, optional
        Target relative change in modes (default: the base case's numerics.rtol).

    Returns
    -------
    BlockPlan or None
        None unless the base is given by its groups, has no transient, uses the modal or exact route
        and only groups.* fields vary.
    """
    if base_case.groups is None or base_case.numerics.transient is not None:
        return None
    if base_case.numerics.method not in ("modal", "exact"):
        return None
    if not all(path.startswith("groups.") and path.split(".", 1)[1] in GROUP_FIELDS for path in probe):
        return None
    numerics = base_case.numerics
    rtol = numerics.rtol if rtol is None else rtol
    base = {name: float(getattr(base_case.groups, name)) for name in GROUP_FIELDS}
    groups = _groups(base, probe)
    if numerics.method == "exact":
        n_quad = CLOSED_FORM_QUADRATURE if numerics.quadrature == "auto" else numerics.quadrature
        here = _motility(groups, "exact", None, n_quad)
        finer = _motility(groups, "exact", None, int(1.5 * n_quad))
        return BlockPlan(base, "exact", None, n_quad, {"quadrature_rel_change": relative_change(finer, here)})

    def quadrature_for(n: int) -> int:
        return cantilever.quadrature_points_for(n) if numerics.quadrature == "auto" else numerics.quadrature

    # Convergence is judged on the probe points inside the linear beam's validity (slope <= SLOPE_BOUND):
    # beyond it (undamped exact resonance at small S_p) the slope reaches 1e3 rad, the integrand of
    # Eq 3.32 has spikes at the nodes of the slope, and no resolution makes those points meaningful.
    n = first_modes(_resonances_below(float(np.max(groups["omega_ns"]))))
    if numerics.modes != "auto":
        n = numerics.modes
    current, slope = _motility(groups, "modal", n, quadrature_for(n), with_slope=True)
    valid = slope <= SLOPE_BOUND
    if not np.any(valid):
        valid = np.ones_like(valid)
    if numerics.modes == "auto":
        while True:
            n_next = more_modes(n)
            following = _motility(groups, "modal", n_next, quadrature_for(n_next))
            change = relative_change(following[valid], current[valid])
            n, current = n_next, following
            if change <= rtol or n >= MAX_AUTO_MODES:
                break
    else:
        other = comparison_modes(n)
        change = relative_change(_motility(groups, "modal", other, quadrature_for(other))[valid], current[valid])
    n_quad = quadrature_for(n)
    finer = _motility(groups, "modal", n, int(1.5 * n_quad))
    exact = _motility(groups, "exact", None, CLOSED_FORM_QUADRATURE)
    report = {"modal_rel_change": change, "modes_converged": bool(change <= rtol),
              "quadrature_rel_change": relative_change(finer[valid], current[valid]),
              "exact_rel_diff": relative_change(current[valid], exact[valid]),
              "probe_points": int(groups["Sp"].size), "probe_points_judged": int(np.sum(valid)),
              "judged_on": f"probe points with slope amplitude <= {SLOPE_BOUND} rad (linear beam)"}
    return BlockPlan(base, "modal", n, n_quad, report)


def solve_block(plan: BlockPlan, columns: dict[str, np.ndarray]):
    """Evaluate a chunk of points.

    Parameters
    ----------
    plan : BlockPlan
    columns : dict of dotted path -> ndarray, shape (m,)
        Values of the varied group fields at each point.

    Returns
    -------
    results : dict of str -> ndarray, shape (m,)
        V_cs, V_cs_1e6, Sp, omega_ns, gamma, max_slope_rad.
    errors : list of (str or None), length m
        A message where a point failed (non-finite result), else None.
    warnings : dict with 'rows' (list of str or None, length m) and 'messages' (bound -> message)
    """
    groups = _groups(plan.base, columns)
    with np.errstate(all="ignore"):  # a non-finite point is reported below, not raised
        V_cs, max_slope = _motility(groups, plan.method, plan.modes, plan.quadrature, with_slope=True)
    finite = np.isfinite(V_cs) & np.isfinite(max_slope)
    errors = [None if ok else "beam1d block produced a non-finite V_cs [" + ", ".join(
        f"{name}={groups[name][i]:g}" for name in GROUP_FIELDS) + "]" for i, ok in enumerate(finite)]
    results = {"V_cs": V_cs, "V_cs_1e6": V_cs * 1e6, "Sp": groups["Sp"], "omega_ns": groups["omega_ns"],
               "gamma": groups["gamma"], "max_slope_rad": max_slope}
    steep = finite & (max_slope > SLOPE_BOUND)
    rows = ["linear_beam" if flag else None for flag in steep]
    messages = {}
    if np.any(steep):
        messages["linear_beam"] = (f"slope amplitude up to {float(np.max(max_slope[steep])):.3g} rad exceeds "
                                   f"{SLOPE_BOUND} rad: the small-rotation beam (Eq 3.6) and the linear velocity "
                                   "of Eq 3.29 are outside their validity")
    return results, errors, {"rows": rows, "messages": messages}


def _groups(base: dict, columns: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    m = len(next(iter(columns.values()))) if columns else 1
    out = {name: np.full(m, base[name], dtype=float) for name in GROUP_FIELDS}
    for path, values in columns.items():
        out[path.split(".", 1)[1]] = np.asarray(values, dtype=float)
    return out


def _evaluate(groups: dict[str, np.ndarray], method: str, n_modes: int | None, n_quad: int):
    """V_cs (Eq 3.32) and the largest slope amplitude at each point; shapes (m,)."""
    X, weights = cantilever.gauss_legendre_unit(n_quad)
    sperm4 = groups["Sp"] ** 4  # Eq 3.47
    resonance2 = groups["omega_ns"] ** 2  # Eq 3.48
    theta_hat = groups["theta0a"] * np.exp(1j * np.deg2rad(groups["phi_h"]))
    if method == "exact":
        xi_hat, dxi_hat = uniform.exact_profile(sperm4, resonance2, groups["gamma"], groups["xi0a"], theta_hat, X)
    else:
        r = cantilever.clamped_free_roots(n_modes)
        Phi, dPhi = cantilever.mode_shapes(r, X, max_derivative=1)
        S1, S2 = Phi @ weights, Phi @ (weights * X)
        a = uniform.modal_coefficients(sperm4, resonance2, groups["gamma"], groups["xi0a"], theta_hat, r, S1, S2)
        xi_hat, dxi_hat = uniform.modal_profile(a, groups["xi0a"], theta_hat, X, Phi, dPhi)
    kernel = propulsion.mean_thrust_kernel(2j * np.pi * xi_hat, dxi_hat)
    return propulsion.motility(kernel, weights), np.abs(dxi_hat).max(axis=-1)


def _motility(groups, method, n_modes, n_quad, with_slope: bool = False):
    """V_cs at each point (and the slope amplitude, if asked), in inner chunks."""
    out, slope = np.empty(groups["Sp"].size), np.empty(groups["Sp"].size)
    for start in range(0, out.size, INNER_CHUNK):
        part = {name: value[start : start + INNER_CHUNK] for name, value in groups.items()}
        out[start : start + INNER_CHUNK], slope[start : start + INNER_CHUNK] = _evaluate(part, method, n_modes, n_quad)
    return (out, slope) if with_slope else out


def _resonances_below(omega_ns: float) -> int:
    """How many resonances omega_ns = r_n^2 (Eq 3.49) lie below omega_ns."""
    return int(np.searchsorted(cantilever.clamped_free_roots(MAX_AUTO_MODES) ** 2, omega_ns))
