"""Calibrating CRFT's K against a reference velocity: V_CRFT(K) of one case, and the K search (Sec 4.6).

Owns VelocityOfK (V_CRFT(K) of one case, every solve kept as an Evaluation), window_speed, and fit_K
(-> FitOutcome). afms fitk fits its FSI rows with these (workflows.fitk), and a case's
`K: {from: stokes2d}` is calibrated with them.

Each evaluation of V_CRFT(K) is one bar2d solve (in Appendix C's units; with `target_y0a` the head force
is re-solved for the amplitude at every K, warm-started from the force of the nearest Ks). The K of one
case is the root of g(K) = V_CRFT(K) / V_ref - 1: a bracket is found by stepping out from K_start towards
decreasing |g| (doubling the step) unless one is given, then scipy's brentq narrows it, stopping as soon
as |g| < v_rtol. V is measured over the same window of periods as the reference value.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from afms_cli.errors import SolverError
from afms_cli.models.bar2d.amplitude import force_amplitude, solve_amplitude
from afms_cli.models.bar2d.case import Bar2DCase
from afms_cli.models.bar2d.integrate import Integration, integrate
from afms_cli.models.bar2d.measure import measure
from afms_cli.models.bar2d.model import Model, build_model
from afms_cli.models.bar2d.solve import case_label
from afms_cli.models.bar2d.validity import validity
from afms_cli.models.base import naming_the_case
from afms_cli.physics import k_formulas
from afms_cli.schema.k_source import K_LIMITS

#: The head amplitude is solved to v_rtol / AMPLITUDE_MARGIN (V ~ y0a^2 doubles its error).
AMPLITUDE_MARGIN = 4.0
#: First step of a bracket search: max(MIN_STEP, STEP_FRACTION |K_start|).
MIN_STEP, STEP_FRACTION = 0.5, 0.25


def _quiet(message: str) -> None:
    return None


@dataclass(frozen=True)
class Evaluation:
    """One bar2d solve at one K.

    Attributes
    ----------
    K : float
        NaN for a per-bar K (direct-K).
    V : float, m/s
        The head's average speed over the compared window.
    y0a : float, m
        The head amplitude.
    F_a : float, N
        The head force amplitude.
    integrations : int
        Time integrations the solve took (more than one when the force is solved for the amplitude).
    stage : {'search', 'shared', 'scan', 'direct', 'rft'}
        What the solve was for.
    """

    K: float
    V: float
    y0a: float
    F_a: float
    integrations: int
    stage: str


@dataclass
class VelocityOfK:
    """V_CRFT(K) of one case over a window of periods, with every solve kept.

    Parameters
    ----------
    case : Bar2DCase
        drag.model must be crft.
    window : (float, float)
        [start, stop] in actuation periods (inside [0, numerics.periods]).
    """

    case: Bar2DCase
    window: tuple[float, float]
    v_rtol: float | None = None
    evaluations: list[Evaluation] = field(default_factory=list)
    runs: dict = field(default_factory=dict)
    scale: float = 1.0
    scales: dict = field(default_factory=dict)

    def _predicted_scale(self, K: float) -> float:
        """The head-force scale for K, interpolated in log(scale) from the two nearest Ks solved (else the last)."""
        if len(self.scales) < 2:
            return self.scale
        (K1, s1), (K2, s2) = sorted(self.scales.items(), key=lambda item: abs(item[0] - K))[:2]
        log_scale = math.log(s1) + (math.log(s2) - math.log(s1)) * (K - K1) / (K2 - K1)
        return math.exp(float(np.clip(log_scale, math.log(s1) - 1.0, math.log(s1) + 1.0)))  # never a wild guess

    def case_with(self, K) -> Bar2DCase:
        """The case with drag K replaced (a number, or one per bar).

        With v_rtol, the head amplitude is solved to v_rtol / 4 at most: V ~ y0a^2 (Sec 3.9), so an
        amplitude error e moves V by 2e.
        """
        drag = self.case.drag.model_copy(update={"K": K})
        update = {"drag": drag}
        if self.v_rtol is not None and self.case.numerics.target_rtol > self.v_rtol / AMPLITUDE_MARGIN:
            update["numerics"] = self.case.numerics.model_copy(update={"target_rtol": self.v_rtol / AMPLITUDE_MARGIN})
        return self.case.model_copy(update=update)

    def __call__(self, K, stage: str = "search") -> float:
        """V in m/s at K (a float, or a per-bar array for direct-K)."""
        key = float(K) if np.ndim(K) == 0 else tuple(float(k) for k in K)
        if key in self.runs:
            return self.runs[key][1]
        case = self.case_with(key if isinstance(key, float) else list(key))
        with naming_the_case("fitk", case_label(case), case):
            model = build_model(case)
            if case.actuation.target_y0a is not None:
                run, motion, integrations = self._amplitude(model, case, key)
                self.scale = run.harmonic_scale
                if isinstance(key, float):
                    self.scales[key] = run.harmonic_scale
            else:
                run = integrate(model, case)
                motion, integrations = measure(model, case, run), 1
            V = window_speed(model, run, self.window)
            F_a = force_amplitude(model, case, run)
        if not (math.isfinite(V) and V >= 0):
            raise SolverError(f"fitk: V_CRFT is not finite at K = {key} [{case_label(case)}]")
        self.runs[key] = (run, V, model, motion, case)
        self.evaluations.append(Evaluation(key if isinstance(key, float) else math.nan, V, motion.y0a, F_a,
                                           integrations, stage))
        return V

    def _amplitude(self, model, case: Bar2DCase, key):
        """bar2d's amplitude solve, from the scale interpolated in K, then (if that fails) from the last
        scale and from the case's own force: a far first guess can miss a response that jumps."""
        guesses = [self._predicted_scale(key) if isinstance(key, float) else self.scale, self.scale, 1.0]
        tried, integrations = [], 0
        for guess in guesses:
            if any(abs(guess / other - 1.0) < 1e-9 for other in tried):
                continue
            tried.append(guess)
            try:
                run, motion, used = solve_amplitude(model, case, _quiet, initial_scale=guess)
                return run, motion, integrations + used
            except SolverError as error:
                integrations += getattr(error, "integrations", 0)
                failure = error
        raise failure

    @property
    def integrations(self) -> int:
        """Time integrations of every solve so far."""
        return sum(e.integrations for e in self.evaluations)

    def head_path(self, K: float) -> tuple[np.ndarray, np.ndarray]:
        """(t in s, head position in m, shape (S, 2)) of the solve at K."""
        run, _, model, _, _ = self.runs[float(K)]
        return run.t / model.scales.frequency, run.q[:, :2] * model.scales.length

    def warnings(self, K: float) -> list:
        """bar2d's validity warnings of the solve at K (ValidityWarning list)."""
        run, _, model, motion, case = self.runs[float(K)]
        return validity(case, model, run, motion)


def window_speed(model: Model, run: Integration, window: tuple[float, float]) -> float:
    """The head's average speed (m/s) between two times in periods (Sec 4.5's V_ave).

    Parameters
    ----------
    model : afms_cli.models.bar2d.model.Model
        The case's model (its scales).
    run : afms_cli.models.bar2d.integrate.Integration
        An integration in the model's units.
    window : (float, float)
        First and last period of the average.

    Returns
    -------
    float, m/s
    """
    l, f = model.scales.length, model.scales.frequency
    speed, _ = k_formulas.window_velocity(run.t, run.q[:, 0] * l, run.q[:, 1] * l, *window)
    return speed * f


@dataclass(frozen=True)
class FitOutcome:
    """A fitted K and how it was found.

    Attributes
    ----------
    K : float
    V : float, m/s
        The model's velocity at K (the first row's, for a shared K).
    rel_error : float
        V / V_FSI - 1 (the rms over the rows, for a shared K).
    solves : int
        bar2d solves the search took.
    bracket : (float, float) or None
        The last bracket of K.
    converged : bool
    message : str
        How the search ended.
    """

    K: float
    V: float
    rel_error: float
    solves: int
    bracket: tuple[float, float] | None
    converged: bool
    message: str


class _Reached(Exception):
    """Raised inside brentq when |g| is within tolerance (stops it early)."""

    def __init__(self, K: float):
        self.K = K


def fit_K(curve: VelocityOfK, V_target: float, K_start: float, v_rtol: float, max_solves: int,
          bracket: tuple[float, float] | None = None) -> FitOutcome:
    """The K with |V_CRFT(K) / V_target - 1| < v_rtol (bracket, then brentq).

    Parameters
    ----------
    curve : VelocityOfK
    V_target : float, m/s
    K_start : float
    v_rtol : float
    max_solves : int
        Most V_CRFT evaluations (bar2d solves) for this K.
    bracket : (float, float), optional
        Given bracket; without one it is found by stepping out from K_start.

    Raises
    ------
    SolverError
        If no bracket is found within K_LIMITS and max_solves (naming the Ks tried and their V).
    """
    from scipy.optimize import brentq

    first = len(curve.evaluations)

    def used() -> int:
        return len(curve.evaluations) - first

    def g(K: float) -> float:
        if used() >= max_solves and float(K) not in curve.runs:
            raise SolverError(f"fitk: no K within {max_solves} solves ({_tried(curve, first, V_target)})")
        value = curve(K) / V_target - 1.0
        if abs(value) < v_rtol:
            raise _Reached(K)
        return value

    def outcome(K: float, found: tuple | None, converged: bool, message: str) -> FitOutcome:
        V = curve(K)
        return FitOutcome(float(K), V, V / V_target - 1.0, used(), found, converged, message)

    low = high = None
    try:
        if bracket is not None:
            low, high = bracket
            g_low, g_high = g(low), g(high)
            if g_low * g_high > 0:
                raise SolverError(f"fitk: V_CRFT - V_FSI has one sign over the bracket [{low:g}, {high:g}] "
                                  f"({_tried(curve, first, V_target)}); widen it or check the case")
        else:
            low, high, g_low, g_high = _find_bracket(g, K_start)
            if g_low * g_high > 0:
                raise SolverError(f"fitk: no K in [{K_LIMITS[0]:g}, {K_LIMITS[1]:g}] brings V_CRFT to "
                                  f"V_FSI = {V_target * 1e6:.6g} um/s ({_tried(curve, first, V_target)})")
        # K to v_rtol / 10 (V moves by about as much as K, in relative terms, near the root)
        K = brentq(g, low, high, xtol=v_rtol / 10, rtol=max(v_rtol / 10, 4 * np.finfo(float).eps), maxiter=max_solves)
        V = curve(K)
        return outcome(K, (low, high), False,
                       f"K converged (to {v_rtol / 10:g}) with |V_CRFT / V_FSI - 1| = {abs(V / V_target - 1):.2g} "
                       f"above v_rtol {v_rtol:g}: V_CRFT(K) is only as smooth as the integration "
                       "(numerics.rtol); loosen v_rtol or tighten numerics.rtol")
    except _Reached as reached:
        found = (low, high) if high is not None else None
        return outcome(reached.K, found, True, f"|V_CRFT / V_FSI - 1| < {v_rtol:g}")


def _find_bracket(g: Callable[[float], float], K_start: float):
    """Step out from K_start towards decreasing |g|, doubling the step, until g changes sign."""
    step = max(MIN_STEP, STEP_FRACTION * abs(K_start))
    K0, g0 = K_start, g(K_start)
    K1 = min(K_start + step, K_LIMITS[1])
    g1 = g(K1)
    if g0 * g1 <= 0:
        return min(K0, K1), max(K0, K1), (g0 if K0 < K1 else g1), (g1 if K0 < K1 else g0)
    direction = 1.0 if abs(g1) < abs(g0) else -1.0
    last_K, last_g = (K1, g1) if direction > 0 else (K0, g0)
    while True:
        step *= 2.0
        K = float(np.clip(last_K + direction * step, *K_LIMITS))
        if K == last_K:
            return last_K, last_K, last_g, last_g  # at a limit: no sign change
        value = g(K)
        if value * last_g <= 0:
            pair = sorted([(last_K, last_g), (K, value)])
            return pair[0][0], pair[1][0], pair[0][1], pair[1][1]
        last_K, last_g = K, value


def _tried(curve: VelocityOfK, first: int, V_target: float) -> str:
    tried = [e for e in curve.evaluations[first:] if math.isfinite(e.K)]
    shown = ", ".join(f"V({e.K:.4g}) = {e.V * 1e6:.4g}" for e in sorted(tried, key=lambda e: e.K)[:8])
    return f"V_FSI = {V_target * 1e6:.6g} um/s; tried {shown} um/s"
