"""`afms bar2d`: the 2D bar-joint swimmer with corrected RFT (Chapter 4.3-4.5, Appendices B and C).

Scaling (Appendix C). The solver works with the half-length of a bar l = L / (2N), the actuation frequency
f and the fluid viscosity mu as units: lengths x / l, time t~ = f t (t~ counts actuation periods),
forces F / (l^2 f mu), torques tau / (l^3 f mu), drag per length c / mu, head drag c_H / (l mu) and
c_HR / (l^3 mu), joint springs and dampers k / (l^3 f mu) and d / (l^3 mu), flow u / (l f). In these
units omega = 2 pi. The state is the reduced coordinates q = (x_0, y_0, theta_1..theta_N) of
physics.bar_joint (or, with head_motion prescribed, its free part (x_0, theta_2..theta_N)); it starts
straight at rest and is integrated by ODEPACK's LSODA (scipy.integrate.odeint; the default) or
solve_ivp's BDF or Radau, with the analytic Jacobian A^-1 dr/dq of physics.bar_joint.residual_jacobian.
A piece LSODA fails on is redone with BDF (counted in `integrator_fallbacks`). numerics.formulation: full solves the (3N+3) system
of Eq 4.38 (physics.bar_joint_full) at every step instead, with a finite-difference Jacobian: a
slower, independent route for checking.

Measured (Sec 4.5): the head's displacement over each period times f; V_ave is the displacement over
the last `velocity_periods` periods times f / n, its direction `heading_deg`. The head amplitude y0a is
the semi-major axis of the first-harmonic ellipse of the head's motion over the last period, after
removing the period's drift (a line through its two ends): the amplitude along the line the head
oscillates on, whatever the swimming direction. With `target_y0a`, the harmonic head
force is scaled (scipy.optimize.root_scalar, secant) until y0a matches; F_a is then the amplitude of
that force. With head_motion prescribed, F_a is the first-harmonic amplitude of the y-force the head
needs. V_x, V_y are the signed components of the window's mean velocity (V_ave is their magnitude).

Tethered (head_motion.tethered): the root's x is held too (x_0 = R_H (cos theta_1(0) - cos theta_1)), so
the free coordinates are theta_2..theta_N. thrust_N is the period-mean of the x-force the fluid exerts on
the swimmer over the last period (physics.bar_joint.fluid_force, the trapezoid rule over the period's
samples), signed along the initial body axis from tip to head, -(cos a, sin a) with a = initial.angle: a
swimmer that would swim head-first has thrust_N > 0. It is reported for tethered runs only: a free
swimmer is overdamped, so its fluid force is minus the applied force at every instant (thrust_N would
only repeat -force_x); its stall force is found from V_x against a constant force_x. A tethered run is
settled when the per-period thrusts of the window agree within settle_rtol (its V_ave is ~0).

Sp = L (omega c_perp / (E I))^(1/4) at the root (Eq 3.47 with bar 1's c_perp and E I, as beam1d's); the
bar-joint model is massless, so omega_ns (Eq 3.48) is 0. Stiffness: E I_i, or with flagellum.bending_stiffness
B, B I_i / I_1 (the section's I_i give the taper's profile, I_1 = I(0)); the Kelvin-Voigt joints keep
eta I_i. beta = mu f / E is reported only when E is given.
"""

from __future__ import annotations

import contextlib
import math
import os
import sys
import tempfile
import threading
import warnings
from dataclasses import dataclass, field
from typing import Callable

import numpy as np
from scipy.integrate import solve_ivp
from scipy.linalg.lapack import dposv

from afms_cli.models.bar2d.case import Bar2DCase, is_harmonic, is_schedule
from afms_cli.schema.k_formula import KFormula
from afms_cli.errors import SolverError
from afms_cli.physics import bar_joint, bar_joint_full, crft, k_formulas, uniform
from afms_cli.physics.drag import rft_drag_coefficients
from afms_cli.models.base import PointResult, ValidityWarning, naming_the_case, plausibility_warnings

#: Absolute tolerance relative to rtol (state in units of l and rad).
ATOL_FACTOR = 1e-2
#: Validity bounds (see the README).
SLENDERNESS_BOUND = 0.1  # width / L for slender-body drag (Sec 3.4, 4.6)
REYNOLDS_BOUND = 0.1  # rho_0 V L / mu
HEAD_REYNOLDS_BOUND = 0.1  # Re of Eq 4.28 (Lamb's cylinder formula needs Re << 1)
JOINT_ANGLE_BOUND = 0.3  # rad between neighbouring bars: more bars needed to resolve the bending
#: Most LSODA steps between two trajectory samples.
MAX_STEPS_PER_SAMPLE = 50_000
#: Most secant iterations of a target_y0a solve (each one integration, after the first two).
MAX_AMPLITUDE_SOLVES = 12


@dataclass(frozen=True)
class Scales:
    """Units of Appendix C: l (m), f (Hz), mu (Pa s)."""

    length: float
    frequency: float
    viscosity: float

    @property
    def force(self) -> float:
        return self.length**2 * self.frequency * self.viscosity

    @property
    def torque(self) -> float:
        return self.length**3 * self.frequency * self.viscosity

    @property
    def speed(self) -> float:
        return self.length * self.frequency


@dataclass(frozen=True)
class Component:
    """One actuation component in solver units: constant + cos/sin parts + schedule segments.

    value(t~) = constant + cos_part cos(2 pi t~) + sin_part sin(2 pi t~) + schedule(t~) [x carrier].
    """

    constant: float = 0.0
    cos_part: float = 0.0
    sin_part: float = 0.0
    segments: tuple = ()  # (start, stop, value_at_start, value_at_stop)
    carrier_phase: float | None = None  # None: no carrier

    def value(self, t: float, harmonic_scale: float = 1.0) -> float:
        out = self.constant + harmonic_scale * (self.cos_part * math.cos(2 * math.pi * t)
                                                + self.sin_part * math.sin(2 * math.pi * t))
        for start, stop, first, last in self.segments:
            if start <= t < stop:
                level = first + (last - first) * (t - start) / (stop - start)
                if self.carrier_phase is not None:
                    level *= math.cos(2 * math.pi * t + self.carrier_phase)
                out += level
                break
        return out

    @property
    def harmonic_amplitude(self) -> float:
        return math.hypot(self.cos_part, self.sin_part)


def _component(spec, scale: float) -> Component:
    if is_harmonic(spec):
        a = spec.amplitude / scale
        return Component(cos_part=a * math.cos(math.radians(spec.phase)), sin_part=-a * math.sin(math.radians(spec.phase)))
    if is_schedule(spec):
        segments = []
        for segment in spec.schedule:
            start, stop = segment.periods
            first, last = (segment.value, segment.value) if segment.value is not None else segment.ramp
            segments.append((start, stop, first / scale, last / scale))
        phase = math.radians(spec.phase) if spec.carrier == "harmonic" else None
        return Component(segments=tuple(sorted(segments)), carrier_phase=phase)
    return Component(constant=float(spec) / scale)


@dataclass(frozen=True)
class RootDrive:
    """A prescribed root motion in solver units (Eq 3.18): heave xi sin 2 pi t~, pitch theta_a sin(2 pi t~ + phase).

    tethered: the root also stays at its starting x.
    """

    heave: float
    pitch: float
    phase: float
    tethered: bool = False


@dataclass(frozen=True)
class FlowField:
    """Background flow in solver units: uniform + acoustic plane wave (Sec 4.8, Eq B.21/B.22).

    A_acou = A d cos(2 pi t~ - k d.x + phase), u = dA/dt~ = -2 pi A d sin(2 pi t~ - k d.x + phase).
    """

    uniform: np.ndarray
    amplitude: float = 0.0
    direction: np.ndarray = field(default_factory=lambda: np.array([1.0, 0.0]))
    wavenumber: float = 0.0
    phase: float = 0.0

    def sample(self, points: np.ndarray, t: float):
        """u (P, 2) and its gradient du_a/dx_b (P, 2, 2) at points (P, 2)."""
        u = np.broadcast_to(self.uniform, points.shape).copy()
        gradient = np.zeros(points.shape + (2,))
        if self.amplitude:
            argument = 2 * np.pi * t - self.wavenumber * (points @ self.direction) + self.phase
            u -= 2 * np.pi * self.amplitude * np.sin(argument)[:, None] * self.direction
            outer = np.outer(self.direction, self.direction)
            gradient += (2 * np.pi * self.amplitude * self.wavenumber * np.cos(argument))[:, None, None] * outer
        return u, gradient

    def at(self, q: np.ndarray, lever: np.ndarray, t: float) -> bar_joint.Flow:
        mids = bar_joint.midpoints(q, lever)
        u, gradient = self.sample(np.vstack([mids, q[None, :2]]), t)
        return bar_joint.Flow(u[:-1], gradient[:-1], u[-1], gradient[-1])


@dataclass(frozen=True)
class Model:
    """A bar2d case in solver units, and what makes its results dimensional."""

    chain: bar_joint.BarChain
    scales: Scales
    force_x: Component
    force_y: Component
    torque: Component
    flow: FlowField | None
    prescribed: RootDrive | None
    initial_angle: float
    widths: np.ndarray  # m
    second_moments: np.ndarray  # m^4
    modulus: float  # E / (f mu) (with a bending_stiffness B: B / I_1, the E the root's section would need)
    material_viscosity: float  # eta / mu
    c_par: np.ndarray  # Pa s
    c_perp: np.ndarray
    K: np.ndarray | None
    head_reynolds: float | None
    breakpoints: tuple

    @property
    def bars(self) -> int:
        return self.chain.bars

    @property
    def bar_moments(self) -> np.ndarray:
        """I_i / l^4, the second moments in solver units."""
        return self.second_moments / self.scales.length**4

    def force(self, t: float, harmonic_scale: float = 1.0) -> np.ndarray:
        return np.array([self.force_x.value(t, harmonic_scale), self.force_y.value(t, harmonic_scale),
                         self.torque.value(t, harmonic_scale)])


def drag_coefficients(case: Bar2DCase, widths: np.ndarray):
    """c_par, c_perp per bar (Pa s) and the K per bar (None unless CRFT)."""
    drag, fluid, flagellum = case.drag, case.fluid, case.flagellum
    bars = widths.size
    if drag.model == "crft":
        if isinstance(drag.K, KFormula):
            K = np.broadcast_to(formula_K(case, drag.K, widths), (bars,)).copy()
        else:
            K = np.broadcast_to(np.asarray(drag.K, float), (bars,)).copy()
        c_par, c_perp = crft.crft_drag_coefficients(fluid.viscosity, flagellum.length, widths, K)  # Eq 4.12/4.20
        return np.asarray(c_par, float), np.asarray(c_perp, float), K
    if drag.model == "rft":
        c_par, c_perp = rft_drag_coefficients(fluid.viscosity, flagellum.length, widths)  # Eq 3.20/3.21
        return np.asarray(c_par, float), np.asarray(c_perp, float), None
    c_par = np.broadcast_to(np.asarray(drag.c_par, float), (bars,)).copy()
    c_perp = np.broadcast_to(np.asarray(drag.c_perp, float), (bars,)).copy()
    return c_par, c_perp, None


def formula_regressor(case: Bar2DCase, formula: KFormula, widths: np.ndarray) -> np.ndarray:
    """The regressor of a K formula for this case, in the formula's unit (x / scale).

    alpha: each bar's W_y / L (Sec 4.6, direct-K); lambda: the taper; beta: mu f / E.
    """
    if formula.x == "alpha":
        x = k_formulas.bar_slenderness(widths, case.flagellum.length)
    elif formula.x == "lambda":
        x = np.asarray(case.flagellum.taper, float)
    else:
        x = np.asarray(case.fluid.viscosity * case.actuation.frequency / case.material.youngs_modulus)
    return x / formula.scale


def formula_K(case: Bar2DCase, formula: KFormula, widths: np.ndarray) -> np.ndarray:
    """K of each bar from a Table 4-1 formula (one value unless the regressor is alpha)."""
    return k_formulas.evaluate_form(formula.form, formula_regressor(case, formula, widths), *formula.ordered())


def head_drag(case: Bar2DCase) -> tuple[float, float, float | None]:
    """c_H (N s/m), c_HR (N m s) and the head Reynolds number of Eq 4.28 (cylinder only)."""
    head, mu = case.head, case.fluid.viscosity
    if head.shape == "none":
        return 0.0, 0.0, None
    if head.shape == "sphere":
        c_H = crft.sphere_head_drag(mu, head.radius)  # Eq 4.40
        c_HR = crft.sphere_head_rotational_drag(mu, head.radius)
        reynolds = None
    else:
        depth = head.depth if head.depth is not None else case.flagellum.depth
        c_H, reynolds = crft.cylinder_head_drag(mu, head.radius, depth, case.fluid.density, head.reynolds_speed)  # Eq 4.28
        c_HR = crft.cylinder_head_rotational_drag(mu, head.radius, depth)  # Eq 4.29
    if head.rotational_drag == "none":
        c_HR = 0.0
    return float(c_H), float(c_HR), reynolds


def build_model(case: Bar2DCase) -> Model:
    """The case in the units of Appendix C."""
    flagellum, material, bars = case.flagellum, case.material, case.numerics.bars
    l = flagellum.length / (2 * bars)
    scales = Scales(l, case.actuation.frequency, case.fluid.viscosity)
    mu, f = scales.viscosity, scales.frequency
    widths, I = bar_sections(case)
    joint_I = 0.5 * (I[:-1] + I[1:])  # Eq 4.35, the mean of neighbouring bars
    modulus = bending_modulus(case, I)
    c_par, c_perp, K = drag_coefficients(case, widths)
    c_H, c_HR, reynolds = head_drag(case)
    chain = bar_joint.BarChain(
        half_length=1.0, head_radius=case.head.radius / l,
        c_par=c_par / mu, c_perp=c_perp / mu,
        head_drag=c_H / (l * mu), head_rotational_drag=c_HR / (l**3 * mu),
        stiffness=modulus * joint_I / (2 * l) / scales.torque,  # Eq 4.35, E I / (2l) (B I / I_1 / (2l))
        damping=material.viscosity * joint_I / (2 * l) / (l**3 * mu),  # Eq 4.35, eta I / (2l)
    )
    actuation = case.actuation
    flow = None
    if case.flow is not None:
        spec = case.flow
        acoustic = spec.acoustic
        flow = FlowField(
            uniform=np.array([spec.velocity_x, spec.velocity_y]) / scales.speed,
            amplitude=(acoustic.amplitude / l) if acoustic else 0.0,
            direction=np.array([math.cos(math.radians(acoustic.angle)), math.sin(math.radians(acoustic.angle))]) if acoustic
            else np.array([1.0, 0.0]),
            wavenumber=(2 * math.pi * l / acoustic.wavelength) if acoustic and acoustic.wavelength else 0.0,
            phase=math.radians(acoustic.phase) if acoustic else 0.0,
        )
    prescribed = None
    if actuation.head_motion is not None:
        motion = actuation.head_motion
        prescribed = RootDrive(motion.y0a / l, motion.theta0a, math.radians(motion.phi_h), motion.tethered)
    components = (actuation.force_x, actuation.force_y, actuation.torque)
    breakpoints = sorted({t for c in components if is_schedule(c) for s in c.schedule for t in s.periods})
    return Model(
        chain=chain, scales=scales,
        force_x=_component(actuation.force_x, scales.force), force_y=_component(actuation.force_y, scales.force),
        torque=_component(actuation.torque, scales.torque), flow=flow, prescribed=prescribed,
        initial_angle=math.radians(case.initial.angle), widths=widths, second_moments=I,
        modulus=modulus / (f * mu), material_viscosity=material.viscosity / mu,
        c_par=c_par, c_perp=c_perp, K=K,
        head_reynolds=reynolds, breakpoints=tuple(t for t in breakpoints if 0 < t < case.numerics.periods),
    )


def bar_sections(case: Bar2DCase) -> tuple[np.ndarray, np.ndarray]:
    """Each bar's width W_y,i (m, Eq 4.39) and second moment I_i (m^4, the case's convention), shapes (N,)."""
    flagellum = case.flagellum
    widths = crft.bar_widths(flagellum.width, flagellum.taper, flagellum.taper_power, case.numerics.bars)
    return widths, crft.second_moment(flagellum.section, widths, flagellum.depth, flagellum.second_moment)


def bending_modulus(case: Bar2DCase, second_moments: np.ndarray) -> float:
    """The E (Pa) the joints use: material.youngs_modulus, or bending_stiffness / I_1 (so that E I_1 = B).

    second_moments : ndarray, shape (N,), m^4, the bars' I_i from the section (I_1 at the root).
    """
    if case.flagellum.bending_stiffness is None:
        return case.material.youngs_modulus
    return case.flagellum.bending_stiffness / float(second_moments[0])


def sperm_number(model: Model) -> float:
    """S_p = L (omega c_perp / (E I))^(1/4) at the root (Eq 3.47 with bar 1's c_perp and E I_1)."""
    f, length = model.scales.frequency, model.scales.length * 2 * model.bars
    modulus = model.modulus * f * model.scales.viscosity  # Pa
    Z = model.c_perp[0] * f / modulus  # Eq 3.23 at the root, c_perp f / E
    return float(uniform.sperm_number(Z, model.second_moments[0] / length**4))  # J = I / L^4


def _solve_spd(matrix: np.ndarray, rhs: np.ndarray) -> np.ndarray:
    """Solve with A symmetric positive definite (LAPACK dposv, Cholesky); LinAlgError if it is not."""
    _, solution, info = dposv(matrix, rhs)
    if info != 0:
        raise np.linalg.LinAlgError(f"the resistance matrix is not positive definite (dposv info {info})")
    return solution


class Dynamics:
    """Right-hand side and Jacobian of the integration, with the last assembly reused by the Jacobian."""

    def __init__(self, model: Model, formulation: str = "reduced", harmonic_scale: float = 1.0):
        self.model, self.chain = model, model.chain
        self.harmonic_scale = harmonic_scale
        self.formulation = formulation
        self.prepared = bar_joint.prepare(self.chain)
        self.lever = self.prepared.lever
        n = self.chain.bars + 2
        if model.prescribed is None:
            self.free = np.arange(n)
            self.fixed = np.array([], int)
        elif model.prescribed.tethered:  # the root held at its x as well: x_0, y_0, theta_1 prescribed
            self.free = np.arange(3, n)
            self.fixed = np.array([0, 1, 2])
        else:
            self.free = np.concatenate([[0], np.arange(3, n)])
            self.fixed = np.array([1, 2])
        self._last = None
        self.latest_time: float | None = None  # the latest time the integrator evaluated (for failures)

    # prescribed head motion (Eq 3.18 at the root): y_root = xi sin 2 pi t, theta_1 = theta_0 + theta_a sin(2 pi t + phi);
    # tethered: x_root = R cos theta_1(0) too, the root's starting x (the head centre starts at the origin)
    def prescribed_state(self, t: float):
        """Values and rates of the fixed coordinates ((y_0, theta_1), or (x_0, y_0, theta_1) tethered) at t."""
        drive = self.model.prescribed
        w = 2 * math.pi
        theta = self.model.initial_angle + drive.pitch * math.sin(w * t + drive.phase)
        theta_dot = drive.pitch * w * math.cos(w * t + drive.phase)
        R = self.chain.head_radius
        y0 = drive.heave * math.sin(w * t) - R * math.sin(theta)
        y0_dot = drive.heave * w * math.cos(w * t) - R * math.cos(theta) * theta_dot
        if not drive.tethered:
            return np.array([y0, theta]), np.array([y0_dot, theta_dot])
        x0 = R * (math.cos(self.model.initial_angle + drive.pitch * math.sin(drive.phase)) - math.cos(theta))
        x0_dot = R * math.sin(theta) * theta_dot
        return np.array([x0, y0, theta]), np.array([x0_dot, y0_dot, theta_dot])

    def full_state(self, t: float, y: np.ndarray) -> np.ndarray:
        if self.model.prescribed is None:
            return y
        q = np.empty(self.chain.bars + 2)
        q[self.free] = y
        q[self.fixed] = self.prescribed_state(t)[0]
        return q

    def initial(self) -> np.ndarray:
        q = bar_joint.straight_state(self.chain.bars, self.model.initial_angle)
        if self.model.prescribed is not None:
            fixed, _ = self.prescribed_state(0.0)
            q[self.fixed] = fixed
            q[3:] = fixed[-1]  # straight, along the root's starting angle
        return q[self.free]

    def _assemble(self, t: float, q: np.ndarray):
        force = self.model.force(t, self.harmonic_scale)
        flow = self.model.flow.at(q, self.lever, t) if self.model.flow is not None else None
        return bar_joint.assemble(self.prepared, q, force, flow), flow

    def solve_rates(self, t: float, q: np.ndarray):
        """Full q_dot at (t, q) and the assembly it came from."""
        system, flow = self._assemble(t, q)
        if self.model.prescribed is None:
            q_dot = _solve_spd(system.matrix, system.rhs)
        else:
            _, fixed_rates = self.prescribed_state(t)
            A, f, p = system.matrix, self.free, self.fixed
            q_dot = np.empty_like(q)
            q_dot[p] = fixed_rates
            q_dot[f] = _solve_spd(A[np.ix_(f, f)], system.rhs[f] - A[np.ix_(f, p)] @ fixed_rates)
        return q_dot, system, flow

    def rhs(self, t: float, y: np.ndarray) -> np.ndarray:
        self.latest_time = t if self.latest_time is None else max(self.latest_time, t)
        q = self.full_state(t, y)
        if self.formulation == "full":
            return self._full_rates(t, q)[self.free]
        q_dot, system, flow = self.solve_rates(t, q)
        self._last = (t, y.copy(), q, q_dot, system, flow)
        return q_dot[self.free]

    def jacobian(self, t: float, y: np.ndarray) -> np.ndarray:
        last = self._last
        if last is not None and last[0] == t and np.array_equal(last[1], y):
            _, _, q, q_dot, system, flow = last
        else:
            q = self.full_state(t, y)
            q_dot, system, flow = self.solve_rates(t, q)
        dr = bar_joint.residual_jacobian(self.prepared, q, q_dot, flow)
        if self.model.prescribed is None:
            return _solve_spd(system.matrix, dr)
        f = self.free
        return _solve_spd(system.matrix[np.ix_(f, f)], dr[np.ix_(f, f)])

    def _full_rates(self, t: float, q: np.ndarray) -> np.ndarray:
        """q_dot from the (3N+3) system of Eq 4.38 (the checking route)."""
        chain, model = self.chain, self.model
        mids = bar_joint.midpoints(q, self.lever)
        force = model.force(t, self.harmonic_scale)
        flow = model.flow.at(q, self.lever, t) if model.flow is not None else None
        matrix, rhs = bar_joint_full.full_system(
            mids[:, 0], mids[:, 1], q[2:], q[0], q[1], chain.half_length, chain.head_radius,
            chain.c_par, chain.c_perp, chain.head_drag, chain.head_rotational_drag,
            model.modulus, model.material_viscosity, model.bar_moments, force[0], force[1], force[2],
            bar_flow=None if flow is None else flow.bars, head_flow=None if flow is None else flow.head)
        X_dot = np.linalg.solve(matrix, rhs)  # a prescribed head is refused with this route (cases.bar2d)
        return np.concatenate([X_dot[:2], X_dot[2::3][1:]])


@dataclass
class Integration:
    """A finished integration: samples of the full state, and the integrator's work."""

    t: np.ndarray  # periods, shape (S,)
    q: np.ndarray  # shape (S, N+2), solver units
    nfev: int
    njev: int
    nlu: int
    harmonic_scale: float
    fallbacks: int = 0  # LSODA pieces redone with BDF


def integrate(model: Model, case: Bar2DCase, harmonic_scale: float = 1.0, dynamics: "Dynamics | None" = None,
              on_edge: Callable[[float, np.ndarray], None] | None = None) -> Integration:
    """Integrate from rest over numerics.periods, splitting at the schedule's corners.

    `dynamics` replaces the default Dynamics(model) (afms steer adds a state-dependent magnetic torque);
    `on_edge(t, q)` is called at the start of every piece with the full state (a feedback controller
    changes the actuation there).

    LSODA is ODEPACK's (scipy.integrate.odeint: Fortran steps, Python only for the right-hand side and
    the Jacobian); BDF and Radau are scipy.integrate.solve_ivp's.

    Raises
    ------
    SolverError
        If the integrator fails or the state stops being finite, with the time and period.
    """
    numerics = case.numerics
    dynamics = dynamics or Dynamics(model, numerics.formulation, harmonic_scale)
    samples = numerics.samples_per_period
    t_all = np.arange(numerics.periods * samples + 1) / samples
    edges = [0.0, *model.breakpoints, float(numerics.periods)]
    jacobian = dynamics.jacobian if numerics.formulation == "reduced" else None
    y = dynamics.initial()
    times, states = [np.array([0.0])], [y[None, :]]
    nfev = njev = nlu = fallbacks = 0
    for start, stop in zip(edges[:-1], edges[1:]):
        if on_edge is not None:
            on_edge(start, dynamics.full_state(start, y))
        inside = t_all[(t_all > start) & (t_all < stop)]
        t_out = np.concatenate([[start], inside, [stop]])
        piece, work, redone = _integrate_piece(dynamics, jacobian, numerics, t_out, y)
        nfev, njev, nlu = nfev + work[0], njev + work[1], nlu + work[2]
        fallbacks += int(redone)
        y = piece[-1]
        keep = np.isin(t_out[1:], t_all)
        times.append(t_out[1:][keep])
        states.append(piece[1:][keep])
    t = np.concatenate(times)
    free = np.concatenate(states)
    q = np.array([dynamics.full_state(ti, yi) for ti, yi in zip(t, free)]) if model.prescribed is not None else free
    return Integration(t, q, nfev, njev, nlu, harmonic_scale, fallbacks)


def _integrate_piece(dynamics: Dynamics, jacobian, numerics, t_out: np.ndarray, y0: np.ndarray):
    """States at t_out (first row y0), (nfev, njev, nlu) and whether BDF redid it, for one smooth piece.

    A piece that LSODA fails on (a very stiff swimmer just after a step of a schedule, for one) is
    redone by solve_ivp's BDF before anything is reported as failed.
    """
    if numerics.method == "LSODA":
        try:
            states, work = _lsoda_piece(dynamics, jacobian, numerics, t_out, y0)
            return states, work, False
        except SolverError:
            states, work = _solve_ivp_piece(dynamics, jacobian, numerics, t_out, y0, "BDF")
            return states, work, True
    states, work = _solve_ivp_piece(dynamics, jacobian, numerics, t_out, y0, numerics.method)
    return states, work, False


def _failure_time(dynamics: Dynamics, numerics, t_out: np.ndarray, states: np.ndarray | None) -> str:
    """'t = ... s (period k of P)' of a failure: the first non-finite sample, or the last time reached."""
    if states is not None and states.size and not np.all(np.isfinite(states)):
        reached = float(t_out[int(np.argmax(~np.all(np.isfinite(states), axis=1)))])
    else:
        latest = dynamics.latest_time if dynamics.latest_time is not None else float(t_out[0])
        reached = min(max(latest, float(t_out[0])), float(t_out[-1]))
    period = min(int(reached) + 1, numerics.periods)
    return f"t = {reached / dynamics.model.scales.frequency:.4g} s (period {period} of {numerics.periods})"


def _lsoda_piece(dynamics: Dynamics, jacobian, numerics, t_out: np.ndarray, y0: np.ndarray):
    from scipy.integrate import odeint

    rtol, atol = numerics.rtol, numerics.rtol * ATOL_FACTOR
    dynamics.latest_time = None
    with _fortran_output() as messages, warnings.catch_warnings():
        warnings.simplefilter("ignore")  # ODEintWarning: the failure is raised below with the case named
        states, info = odeint(dynamics.rhs, y0, t_out, Dfun=jacobian, tfirst=True, rtol=rtol, atol=atol,
                              full_output=True, mxstep=MAX_STEPS_PER_SAMPLE, printmessg=False,
                              tcrit=[t_out[-1]])  # never step past the piece's end (a schedule's corner)
    finite = bool(np.all(np.isfinite(states)))
    if info["message"] != "Integration successful." or not finite:
        detail = " ".join(messages().split())[:300]
        reason = info["message"] if finite else "the state became non-finite"
        raise SolverError(f"bar2d integration (LSODA) failed at {_failure_time(dynamics, numerics, t_out, states)}: "
                          f"{reason}" + (f" ({detail})" if detail else ""))
    used = int(info["nfe"][-1]), int(info["nje"][-1])
    return states, (used[0], used[1], used[1])


def _solve_ivp_piece(dynamics: Dynamics, jacobian, numerics, t_out: np.ndarray, y0: np.ndarray, method: str):
    rtol, atol = numerics.rtol, numerics.rtol * ATOL_FACTOR
    dynamics.latest_time = None
    solution = solve_ivp(dynamics.rhs, (t_out[0], t_out[-1]), y0, method=method, t_eval=t_out,
                         rtol=rtol, atol=atol, jac=jacobian)
    finite = bool(np.all(np.isfinite(solution.y)))
    if solution.status != 0 or not finite:
        states = solution.y.T if solution.y.size else None
        reason = solution.message if finite else "the state became non-finite"
        raise SolverError(f"bar2d integration ({method}) failed at "
                          f"{_failure_time(dynamics, numerics, t_out[: len(solution.t)] if finite else t_out, states)}: "
                          f"{reason}")
    return solution.y.T, (solution.nfev, solution.njev, solution.nlu)


@contextlib.contextmanager
def _fortran_output():
    """Capture what ODEPACK writes on file descriptor 1, so that it never reaches --json's stdout.

    Yields a callable returning the captured text (read after the block). File descriptor 1 belongs to
    the whole process, so the capture is made only in the main thread (a threaded worker leaves it alone).
    """
    if threading.current_thread() is not threading.main_thread():
        yield lambda: ""
        return
    sys.stdout.flush()
    saved = os.dup(1)
    with tempfile.TemporaryFile(mode="w+b") as sink:
        os.dup2(sink.fileno(), 1)
        captured: list[str] = []
        try:
            yield lambda: captured[0] if captured else ""
        finally:
            os.dup2(saved, 1)
            os.close(saved)
            sink.seek(0)
            captured.append(sink.read().decode(errors="replace"))


def first_harmonic(signal: np.ndarray, t: np.ndarray) -> float:
    """Amplitude of the first harmonic of one period of uniform samples (both ends included).

    The period's drift is removed first: the line through its two ends.
    """
    return float(math.hypot(*_harmonic_parts(signal, t)))


def _harmonic_parts(signal: np.ndarray, t: np.ndarray) -> tuple[float, float]:
    """Cosine and sine coefficients of the drift-free first harmonic (see first_harmonic)."""
    detrended = signal - (signal[0] + (signal[-1] - signal[0]) * (t - t[0]) / (t[-1] - t[0]))
    values, times = detrended[:-1], t[:-1]
    return 2.0 * np.mean(values * np.cos(2 * np.pi * times)), 2.0 * np.mean(values * np.sin(2 * np.pi * times))


def oscillation_amplitude(points: np.ndarray, t: np.ndarray) -> float:
    """Semi-major axis of the first-harmonic ellipse of a 2D motion over one period (drift removed).

    points: (S+1, 2). The harmonic part is a cos(wt) + b sin(wt) with a, b in R^2; its largest excursion
    is the square root of the largest eigenvalue of a a^T + b b^T. For a motion along one line this is
    that line's first-harmonic amplitude, whatever the line's direction.
    """
    (ax, bx), (ay, by) = _harmonic_parts(points[:, 0], t), _harmonic_parts(points[:, 1], t)
    a, b = np.array([ax, ay]), np.array([bx, by])
    return float(math.sqrt(max(np.linalg.eigvalsh(np.outer(a, a) + np.outer(b, b))[-1], 0.0)))


@dataclass(frozen=True)
class Motion:
    """What a trajectory measures (Sec 4.5)."""

    V_ave: float  # m/s
    heading: float  # rad, direction of the displacement over the window
    y0a: float  # m
    per_period: dict
    settled: bool
    spread: float
    velocity: tuple = (0.0, 0.0)  # (V_x, V_y), m/s: the window's mean velocity, signed
    thrust: float | None = None  # N, tethered runs: the last period's mean fluid force along tip -> head


def period_thrusts(model: Model, run: Integration, samples: int) -> np.ndarray:
    """Mean fluid force (N) along the initial tip -> head axis over each period, shape (periods,).

    The fluid force (physics.bar_joint.fluid_force) at every sample, averaged over each period by the
    trapezoid rule (exact for a settled periodic force's harmonics below samples / 2).
    """
    dynamics = Dynamics(model)
    backwards = -np.array([math.cos(model.initial_angle), math.sin(model.initial_angle)])  # tip -> head
    along = np.empty(len(run.t))
    for i, (t, q) in enumerate(zip(run.t, run.q)):
        q_dot, _, flow = dynamics.solve_rates(t, q)
        along[i] = bar_joint.fluid_force(dynamics.prepared, q, q_dot, flow) @ backwards
    per_period = along[:-1].reshape(-1, samples)
    means = (per_period[:, 1:].sum(axis=1) + 0.5 * (per_period[:, 0] + along[samples::samples])) / samples
    return means * model.scales.force


def _spread(values: np.ndarray) -> float:
    """(max - min) / |mean| of the settling window's values (inf if it cannot be judged; 0 at rest)."""
    if values.size > 1 and not np.any(values):
        return 0.0  # an unforced point of a scan: at rest, and settled
    mean = abs(values.mean()) if values.size else 0.0
    return float((values.max() - values.min()) / mean) if values.size > 1 and mean > 0 else math.inf


def measure(model: Model, case: Bar2DCase, run: Integration) -> Motion:
    """V_ave, V_x, V_y, heading, y0a, the per-period speeds and, tethered, the thrust (module docstring)."""
    samples, periods, window = case.numerics.samples_per_period, case.numerics.periods, case.numerics.velocity_periods
    l, f = model.scales.length, model.scales.frequency
    head = run.q[:, :2] * l
    at_periods = head[::samples]
    steps = np.diff(at_periods, axis=0)
    speeds = np.hypot(steps[:, 0], steps[:, 1]) * f
    displacement = at_periods[-1] - at_periods[-1 - window]
    velocity = (float(displacement[0] * f / window), float(displacement[1] * f / window))
    V_ave = float(np.hypot(*displacement) * f / window)
    heading = float(math.atan2(displacement[1], displacement[0]))
    last = slice(len(run.t) - samples - 1, len(run.t))
    y0a = oscillation_amplitude(head[last], run.t[last])
    tethered = model.prescribed is not None and model.prescribed.tethered
    thrusts = period_thrusts(model, run, samples) if tethered else None
    # settled: the window's periods (at least the last two) agree, in speed (or, tethered, in thrust)
    spread = _spread((thrusts if tethered else speeds)[-max(window, 2):])
    settled = spread <= case.numerics.settle_rtol
    per_period = {
        "period": np.arange(1, periods + 1),
        "V_um_s": speeds * 1e6,
        "dx_um": steps[:, 0] * 1e6,
        "dy_um": steps[:, 1] * 1e6,
        "heading_deg": np.degrees(np.arctan2(steps[:, 1], steps[:, 0])),
    }
    if tethered:
        per_period["thrust_N"] = thrusts
    return Motion(V_ave, heading, float(y0a), per_period, bool(settled), spread, velocity,
                  float(thrusts[-1]) if tethered else None)


def head_force_needed(model: Model, case: Bar2DCase, run: Integration) -> float:
    """First-harmonic amplitude (N) of the y-force a prescribed head motion needs, over the last period."""
    dynamics = Dynamics(model)
    samples = case.numerics.samples_per_period
    rows = range(len(run.t) - samples - 1, len(run.t))
    force = []
    for i in rows:
        t, q = run.t[i], run.q[i]
        q_dot, system, _ = dynamics.solve_rates(t, q)
        residual = system.rhs - system.matrix @ q_dot  # the generalised force the prescribed coordinates lack
        force.append(-residual[1])
    amplitude = first_harmonic(np.asarray(force), run.t[list(rows)])
    return amplitude * model.scales.force


def solve_amplitude(model: Model, case: Bar2DCase, progress: Callable[[str], None], initial_scale: float = 1.0):
    """Scale the harmonic head force until y0a = target_y0a (secant on log(scale), scipy's root_scalar).

    `initial_scale` is the first scale tried (a calibration that changes K little passes the last one).

    Returns
    -------
    run : Integration, motion : Motion, solves : int
    """
    from scipy.optimize import root_scalar

    target = case.actuation.target_y0a
    cache: dict[float, tuple] = {}

    def evaluate(scale: float):
        if scale not in cache:
            run = integrate(model, case, scale)
            cache[scale] = (run, measure(model, case, run))
            progress(f"bar2d: F_a x {scale:.6g}: y0a = {cache[scale][1].y0a * 1e6:.6g} um")
        return cache[scale]

    def mismatch(log_scale: float) -> float:  # in log(scale): the force is never scaled through zero
        return evaluate(math.exp(log_scale))[1].y0a / target - 1.0

    first = evaluate(initial_scale)[1].y0a
    if not first > 0:
        raise SolverError("bar2d: the harmonic head force moves the head by 0; cannot solve for target_y0a")
    if abs(first / target - 1.0) <= case.numerics.target_rtol:
        run, motion = cache[initial_scale]
        return run, motion, 1
    x0 = math.log(initial_scale)
    try:
        result = root_scalar(mismatch, method="secant", x0=x0, x1=x0 + math.log(target / first),
                             xtol=case.numerics.target_rtol / 10, maxiter=MAX_AMPLITUDE_SOLVES)
        flag = result.flag
    except (OverflowError, ValueError) as error:
        flag = f"{type(error).__name__}: {error}"
    best = min(cache, key=lambda scale: abs(cache[scale][1].y0a / target - 1.0))
    error = abs(cache[best][1].y0a / target - 1.0)
    if error > case.numerics.target_rtol:
        failure = SolverError(f"bar2d: y0a = {case.actuation.target_y0a * 1e6:g} um not reached: best "
                              f"{cache[best][1].y0a * 1e6:.6g} um after {len(cache)} solves ({flag})")
        failure.integrations = len(cache)
        raise failure
    run, motion = cache[best]
    return run, motion, len(cache)


def force_amplitude(model: Model, case: Bar2DCase, run: Integration) -> float:
    """F_a in N: |(F_x, F_y)| of the harmonic head force, or what a prescribed head motion needs."""
    if model.prescribed is not None:
        return head_force_needed(model, case, run)
    amplitude = math.hypot(model.force_x.harmonic_amplitude, model.force_y.harmonic_amplitude)
    return amplitude * abs(run.harmonic_scale) * model.scales.force


def describe(case: Bar2DCase) -> str:
    """A one-line description of a case's parameters, for error messages."""
    fl, m, d = case.flagellum, case.material, case.drag
    K = f"{d.K.form} K({d.K.x}) {d.K.name or ''}".rstrip() if isinstance(d.K, KFormula) else d.K
    drag = f"crft K={K}" if d.model == "crft" else d.model
    stiffness = f"E={m.youngs_modulus:g} Pa" if fl.bending_stiffness is None else f"EI={fl.bending_stiffness:g} N m^2"
    return (f"N={case.numerics.bars}, L={fl.length:g} m, W_y0={fl.width:g} m, lambda={fl.taper:g}, "
            f"head={case.head.shape} R_H={case.head.radius:g} m, {stiffness}, eta={m.viscosity:g} Pa s, "
            f"mu={case.fluid.viscosity:g} Pa s, f={case.actuation.frequency:g} Hz, drag {drag}")


def solve_point(case: Bar2DCase, progress: Callable[[str], None] = lambda message: None) -> PointResult:
    """Solve one validated bar2d case.

    Returns
    -------
    PointResult
        summary: V_ave_um_s, y0a_um, F_a_N, heading_deg, periods, nfev, ... (see the README);
        tables: 'trajectory', 'periods', 'centreline', 'bars'.

    Raises
    ------
    SolverError
        If the integration fails or blows up (naming the time, the period and the case).
    """
    with naming_the_case("bar2d", describe(case), case):
        return _solve_point(case, progress)


def _solve_point(case: Bar2DCase, progress: Callable[[str], None]) -> PointResult:
    model = build_model(case)
    solves = 1
    if case.actuation.target_y0a is not None:
        run, motion, solves = solve_amplitude(model, case, progress)
    else:
        run = integrate(model, case)
        motion = measure(model, case, run)
    f = model.scales.frequency
    F_a = force_amplitude(model, case, run)
    samples, bars = case.numerics.samples_per_period, model.bars
    tables = {
        "trajectory": _trajectory_table(model, run),
        "periods": motion.per_period,
        "centreline": _centreline_table(model, case, run),
        "bars": _bars_table(model),
    }
    last = run.q[-samples - 1:]
    tip = np.array([bar_joint.nodes(q, 1.0, model.chain.head_radius)[-1] for q in last])
    body = tip.mean(axis=0) - last[:, :2].mean(axis=0)
    summary = {
        "V_ave_um_s": motion.V_ave * 1e6,
        "V_x_um_s": motion.velocity[0] * 1e6,
        "V_y_um_s": motion.velocity[1] * 1e6,
        "heading_deg": math.degrees(motion.heading),
        "body_angle_deg": math.degrees(math.atan2(-body[1], -body[0])),  # tip -> head
        "y0a_um": motion.y0a * 1e6,
        "F_a_N": F_a,
        "periods": case.numerics.periods,
        "velocity_periods": case.numerics.velocity_periods,
        "settled": motion.settled,
        "period_spread": motion.spread if math.isfinite(motion.spread) else None,
        "bars": bars,
        "head_radius_um": case.head.radius * 1e6,
        "length_um": case.flagellum.length * 1e6,
        "nfev": run.nfev,
        "njev": run.njev,
        "amplitude_solves": solves,
    }
    if case.material.youngs_modulus is not None:  # not with a bending_stiffness: E is not given
        summary["beta"] = case.fluid.viscosity * f / case.material.youngs_modulus  # Sec 4.6, mu f / E
    summary["drag"] = _drag_summary(case, model)
    summary["Sp"] = sperm_number(model)  # Eq 3.47 at the root
    summary["omega_ns"] = 0.0  # Eq 3.48 with no inertia: the bar-joint model is massless
    if motion.thrust is not None:
        summary["thrust_N"] = motion.thrust
    if case.numerics.method != "LSODA":
        summary["nlu"] = run.nlu
    else:
        summary["integrator_fallbacks"] = run.fallbacks
    if model.head_reynolds is not None:
        summary["head_reynolds"] = model.head_reynolds
    for key, value in summary.items():
        if isinstance(value, float) and not math.isfinite(value):
            raise SolverError(f"bar2d produced a non-finite {key}")
    return PointResult(summary=summary, tables=tables, warnings=validity(case, model, run, motion))


def _drag_summary(case: Bar2DCase, model: Model) -> dict:
    out = {"model": case.drag.model, "c_par_root_Pa_s": float(model.c_par[0]), "c_perp_root_Pa_s": float(model.c_perp[0]),
           "c_H_N_s_per_m": model.chain.head_drag * model.scales.length * model.scales.viscosity}
    if model.K is not None:
        varies = isinstance(case.drag.K, list) or (isinstance(case.drag.K, KFormula) and np.ptp(model.K) > 0)
        out["K"] = [float(k) for k in model.K] if varies else float(model.K[0])
    if isinstance(case.drag.K, KFormula):
        formula = case.drag.K
        out["K_formula"] = {"name": formula.name, "x": formula.x, "form": formula.form, "source": formula.source,
                            "second_moment": formula.second_moment}
    if case.flagellum.section == "rectangular":
        out["second_moment"] = case.flagellum.second_moment
    return out


def _trajectory_table(model: Model, run: Integration) -> dict:
    l, f = model.scales.length, model.scales.frequency
    table = {"t_s": run.t / f, "period": run.t, "x_um": run.q[:, 0] * l * 1e6, "y_um": run.q[:, 1] * l * 1e6}
    width = len(str(model.bars))
    for i in range(model.bars):
        table[f"theta_{i + 1:0{width}d}_rad"] = run.q[:, 2 + i]
    return table


def _centreline_table(model: Model, case: Bar2DCase, run: Integration) -> dict:
    """Joints of the centreline at equally spaced instants of the last period (the insets of Figs 4-14 to 4-19)."""
    samples, count = case.numerics.samples_per_period, case.outputs.centreline_instants
    l, f = model.scales.length, model.scales.frequency
    start = len(run.t) - samples - 1
    rows = start + np.round(np.arange(count) * samples / count).astype(int)
    columns: dict[str, list] = {"instant": [], "t_s": [], "node": [], "x_um": [], "y_um": []}
    for k, row in enumerate(rows):
        points = bar_joint.nodes(run.q[row], 1.0, model.chain.head_radius) * l * 1e6
        n = points.shape[0]
        columns["instant"].extend([k] * n)
        columns["t_s"].extend([run.t[row] / f] * n)
        columns["node"].extend(range(n))
        columns["x_um"].extend(points[:, 0])
        columns["y_um"].extend(points[:, 1])
    return {key: np.asarray(value) for key, value in columns.items()}


def _bars_table(model: Model) -> dict:
    table = {"bar": np.arange(1, model.bars + 1), "width_um": model.widths * 1e6,
             "second_moment_m4": model.second_moments, "c_par_Pa_s": model.c_par, "c_perp_Pa_s": model.c_perp}
    if model.K is not None:
        table["K"] = model.K
    return table


def validity(case: Bar2DCase, model: Model, run: Integration, motion: Motion) -> list[ValidityWarning]:
    warnings = []
    fl, fluid = case.flagellum, case.fluid
    slenderness = fl.width / fl.length
    if slenderness > SLENDERNESS_BOUND * (1 + 1e-9):
        warnings.append(ValidityWarning("rft_slenderness", f"W_y0/L = {slenderness:.3g} exceeds {SLENDERNESS_BOUND}: "
                                        "slender-body drag (Eq 3.20/3.21, 4.12/4.20) assumes a slender flagellum"))
    from afms_cli.physics.drag import reynolds_number

    reynolds = float(reynolds_number(fluid.density, motion.V_ave, fl.length, fluid.viscosity))
    if reynolds > REYNOLDS_BOUND:
        warnings.append(ValidityWarning("reynolds", f"swimming Reynolds number rho0 V L / mu = {reynolds:.3g} exceeds "
                                        f"{REYNOLDS_BOUND}: RFT assumes Stokes flow"))
    if model.head_reynolds is not None and model.head_reynolds > HEAD_REYNOLDS_BOUND:
        warnings.append(ValidityWarning("head_reynolds", f"head Reynolds number {model.head_reynolds:.3g} of Eq 4.28 "
                                        f"exceeds {HEAD_REYNOLDS_BOUND}: Lamb's cylinder drag needs Re << 1"))
    joint_angles = np.abs(np.diff(run.q[:, 2:], axis=1))
    largest = float(joint_angles.max()) if joint_angles.size else 0.0
    if largest > JOINT_ANGLE_BOUND:
        warnings.append(ValidityWarning("bar_resolution", f"neighbouring bars turn by up to {largest:.3g} rad "
                                        f"(> {JOINT_ANGLE_BOUND}): use more bars to resolve the bending"))
    formula = case.drag.K if isinstance(case.drag.K, KFormula) else None
    if formula is not None and formula.x_range is not None:
        x = np.atleast_1d(formula_regressor(case, formula, model.widths))
        low, high = formula.x_range
        if x.min() < low * (1 - 1e-9) or x.max() > high * (1 + 1e-9):
            warnings.append(ValidityWarning("k_formula_range", f"drag.K: {formula.x} / {formula.scale:g} spans "
                                            f"{x.min():.4g}-{x.max():.4g} here, outside the range the formula "
                                            f"{formula.name or ''} was fitted over ({low:.4g}-{high:.4g})"))
    if not motion.settled:
        spread = f"varies by {motion.spread:.3g}" if math.isfinite(motion.spread) else "cannot be judged from one period"
        quantity = "thrust" if motion.thrust is not None else "speed"
        warnings.append(ValidityWarning("unsettled", f"the per-period {quantity} {spread} (settle_rtol "
                                        f"{case.numerics.settle_rtol:g}) over the last "
                                        f"{max(case.numerics.velocity_periods, 2)} periods: integrate more periods"))
    from afms_cli.schema.master_curve import master_warnings

    warnings += [ValidityWarning(bound, message) for bound, message in
                 master_warnings(case.material, case.actuation.frequency)]  # a master curve outside its data (Sec 5.2)
    return warnings + plausibility_warnings(case)
