"""The bar2d case in the solver's units (Appendix C): scales, actuation, flow, drag and stiffness per bar.

Scaling (Appendix C). The solver works with the half-length of a bar l = L / (2N), the actuation frequency
f and the fluid viscosity mu as units: lengths x / l, time t~ = f t (t~ counts actuation periods),
forces F / (l^2 f mu), torques tau / (l^3 f mu), drag per length c / mu, head drag c_H / (l mu) and
c_HR / (l^3 mu), joint springs and dampers k / (l^3 f mu) and d / (l^3 mu), flow u / (l f). In these
units omega = 2 pi.

Drag (Sec 4.3-4.6): CRFT (Eq 4.12/4.20, K given, per bar or from a Table 4-1 formula), classical RFT
(Eq 3.20/3.21) or given coefficients; the head's c_H and c_HR of a sphere (Eq 4.40) or a 2D cylinder
(Eq 4.28/4.29). Stiffness: E I_i, or with flagellum.bending_stiffness B, B I_i / I_1 (the section's I_i
give the taper's profile, I_1 = I(0)); the Kelvin-Voigt joints keep eta I_i (Eq 4.35). Sp = L (omega
c_perp / (E I))^(1/4) at the root (Eq 3.47 with bar 1's c_perp and E I, as beam1d's).

This module owns `build_model` (a validated Bar2DCase -> Model) and the pieces it is made of; the
integration (dynamics, integrate) and the measurements (measure) read a Model only.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from afms_cli.models.bar2d.case import Bar2DCase, is_harmonic, is_schedule
from afms_cli.models.bar2d.hydrodynamics import (
    Stokes2DSpec,
    factorised_walls,
    one_blas_thread,
    stokes2d_spec,
)
from afms_cli.models.bar2d.slender import SBT3DSpec, sbt3d_spec
from afms_cli.physics import bar_joint, crft, k_formulas, uniform
from afms_cli.physics.drag import rft_drag_coefficients
from afms_cli.errors import SolverError
from afms_cli.schema.k_formula import KFormula
from afms_cli.schema.k_source import KFromModel


@dataclass(frozen=True)
class Scales:
    """Units of Appendix C: l (m), f (Hz), mu (Pa s)."""

    length: float
    frequency: float
    viscosity: float

    @property
    def force(self) -> float:
        """The unit of force, l^2 f mu (N)."""
        return self.length**2 * self.frequency * self.viscosity

    @property
    def torque(self) -> float:
        """The unit of torque, l^3 f mu (N m)."""
        return self.length**3 * self.frequency * self.viscosity

    @property
    def speed(self) -> float:
        """The unit of speed, l f (m/s)."""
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
        """The component at time t (periods), its harmonic part multiplied by `harmonic_scale` (solver units)."""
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
        """Amplitude of the harmonic part, sqrt(cos_part^2 + sin_part^2) (solver units)."""
        return math.hypot(self.cos_part, self.sin_part)


def _component(spec, scale: float) -> Component:
    """One actuation component of the case (constant, harmonic or schedule, SI) in units of `scale`."""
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
        """The flow and its gradient at the bars' midpoints and at the root, for state q (N+2,) at time t."""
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
    breakpoints: tuple  # periods: the schedules' corners inside the run (the integration stops at each)
    hydrodynamics: Stokes2DSpec | SBT3DSpec | None = None  # drag models stokes2d (hydrodynamics), sbt3d (slender)
    walls: object | None = None  # stokes2d: physics.stokes2d.Walls, factorised once per solve

    @property
    def bars(self) -> int:
        """The number of bars N."""
        return self.chain.bars

    @property
    def bar_moments(self) -> np.ndarray:
        """I_i / l^4, the second moments in solver units."""
        return self.second_moments / self.scales.length**4

    def force(self, t: float, harmonic_scale: float = 1.0) -> np.ndarray:
        """The actuation (F_x, F_y, tau) on the head at time t (periods), shape (3,), solver units."""
        return np.array([self.force_x.value(t, harmonic_scale), self.force_y.value(t, harmonic_scale),
                         self.torque.value(t, harmonic_scale)])


def drag_coefficients(case: Bar2DCase, widths: np.ndarray):
    """The bars' drag per unit length from the case's drag model.

    Parameters
    ----------
    case : Bar2DCase
    widths : ndarray, shape (N,)
        The bars' widths W_y,i (m, Eq 4.39).

    Returns
    -------
    c_par, c_perp : ndarray, shape (N,), Pa s
    K : ndarray, shape (N,), or None unless the model is CRFT
    """
    drag, fluid, flagellum = case.drag, case.fluid, case.flagellum
    bars = widths.size
    if drag.model == "crft":
        if isinstance(drag.K, KFromModel):  # calibrated by the command before any solve (workflows.fitk.reference)
            raise SolverError(f"drag.K {{from: {drag.K.source}}} is calibrated by afms bar2d, sweep and steer before "
                              "the case is solved; this solve was given the case uncalibrated")
        if isinstance(drag.K, KFormula):
            K = np.broadcast_to(formula_K(case, drag.K, widths), (bars,)).copy()
        else:
            K = np.broadcast_to(np.asarray(drag.K, float), (bars,)).copy()
        c_par, c_perp = crft.crft_drag_coefficients(fluid.viscosity, flagellum.length, widths, K)  # Eq 4.12/4.20
        return np.asarray(c_par, float), np.asarray(c_perp, float), K
    if drag.model in ("rft", "stokes2d", "sbt3d"):  # stokes2d, sbt3d: RFT's, for S_p only (the drag is theirs)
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
    """The head's translational and rotational drag.

    Returns
    -------
    c_H : float, N s/m
    c_HR : float, N m s (0 with head.rotational_drag none)
    reynolds : float or None
        The head Reynolds number of Eq 4.28 (a cylinder only).
    """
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
    """The case in the units of Appendix C (the module docstring): what the integration and measures read."""
    flagellum, material, bars = case.flagellum, case.material, case.numerics.bars
    l = flagellum.length / (2 * bars)
    scales = Scales(l, case.actuation.frequency, case.fluid.viscosity)
    mu, f = scales.viscosity, scales.frequency
    widths, I = bar_sections(case)
    joint_I = 0.5 * (I[:-1] + I[1:])  # Eq 4.35, the mean of neighbouring bars
    modulus = bending_modulus(case, I)
    c_par, c_perp, K = drag_coefficients(case, widths)
    c_H, c_HR, reynolds = head_drag(case)
    hydrodynamics = None
    material_viscosity = material.viscosity
    if case.drag.model == "stokes2d":  # plane strain: E / (1 - nu^2), eta / (1 - nu^2); the outline's drag
        hydrodynamics = stokes2d_spec(case, l)
        plane_strain = 1.0 / (1.0 - case.drag.poisson_ratio**2)
        modulus, material_viscosity = modulus * plane_strain, material_viscosity * plane_strain
        c_H, c_HR, reynolds = 0.0, 0.0, None
    if case.drag.model == "sbt3d":  # the 3D line's and sphere's resistance (models.bar2d.slender)
        hydrodynamics = sbt3d_spec(case, l)
        c_H, c_HR, reynolds = 0.0, 0.0, None
    chain = bar_joint.BarChain(
        half_length=1.0, head_radius=case.head.radius / l,
        c_par=c_par / mu, c_perp=c_perp / mu,
        head_drag=c_H / (l * mu), head_rotational_drag=c_HR / (l**3 * mu),
        stiffness=modulus * joint_I / (2 * l) / scales.torque,  # Eq 4.35, E I / (2l) (B I / I_1 / (2l))
        damping=material_viscosity * joint_I / (2 * l) / (l**3 * mu),  # Eq 4.35, eta I / (2l)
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
        modulus=modulus / (f * mu), material_viscosity=material_viscosity / mu,
        c_par=c_par, c_perp=c_perp, K=K,
        head_reynolds=reynolds, breakpoints=tuple(t for t in breakpoints if 0 < t < case.numerics.periods),
        hydrodynamics=hydrodynamics, walls=_walls(hydrodynamics),
    )


def _walls(hydrodynamics: Stokes2DSpec | SBT3DSpec | None):
    """stokes2d: the box's walls factorised once for the whole solve (one BLAS thread); None otherwise."""
    if not isinstance(hydrodynamics, Stokes2DSpec):
        return None
    with one_blas_thread(hydrodynamics):
        return factorised_walls(hydrodynamics)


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

