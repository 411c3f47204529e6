"""Pydantic model of an `afms bar2d` case: the 2D bar-joint swimmer of Chapter 4 (Sec 4.3-4.5, App. B, C).

Sections: fluid, head, flagellum, material, drag, actuation, flow, initial, numerics, outputs. Each refuses
unknown keys; quantities carry units (schema.quantities). The checks that need several sections at once
(a taper that makes a bar's width non-positive, one K per bar, an actuation that is consistent) are
Bar2DCase's validators, one per check, so a bad case is refused before anything runs. A validated case is
frozen and never changed: a master-curve material's E and eta are derived while the case is built.

Bar2DCase is the swimmer (what afms steer and afms fitk build on, their forcing coming from a schedule or
an FSI row); Bar2DCommandCase, the case of `afms bar2d` itself, also refuses a case with no forcing at all.
"""

from __future__ import annotations

import math
from typing import Annotated, Any, Literal, Union

from pydantic import Discriminator, Field, Tag, ValidationInfo, model_serializer, model_validator

from afms_cli.schema.k_formula import KFormula
from afms_cli.schema.k_source import KFromModel, is_model_reference, reference_case_data
from afms_cli.schema.master_curve import MasterSource, RederivesMaterial, validated_with_master_values
from afms_cli.schema.common import PrescribedHeadMotion
from afms_cli.schema.section import Section
from afms_cli.schema.section import Title
from afms_cli.schema.quantities import (
    Density,
    Frequency,
    Length,
    LengthOrZero,
    Modulus,
    Phase,
    Speed,
    Viscosity,
    ViscosityOrZero,
    number,
    quantity,
)

#: Euler's constant of Eq 4.28.
EULER_GAMMA = 0.5772156649015329
#: Most bars a case may ask for.
MAX_BARS = 400

Velocity = quantity("speed", "m/s")
#: Bending stiffness E I, N m^2.
BendingStiffness = quantity("bending stiffness", "N*m^2", gt=0.0)
#: Drag per unit length, N s / m^2 = Pa s.
DragPerLength = quantity("drag coefficient per unit length", "Pa*s", gt=0.0)


class Bar2DFluid(Section):
    """The fluid (Sec 4.2): viscosity mu; density rho_0 for Reynolds numbers (Eq 4.28)."""

    viscosity: Viscosity = Field(title="dynamic viscosity mu")
    density: Density = Field(1000.0, title="density rho_0 (default 1000 kg/m^3)")


class Bar2DHead(Section):
    """The head fixed to bar 1 (Eq 4.27, 4.33): none, a sphere (Eq 4.40) or a 2D cylinder (Eq 4.28/4.29)."""

    shape: Literal["none", "sphere", "cylinder"] = Field("none", title="none (headless), sphere or cylinder")
    radius: LengthOrZero = Field(0.0, title="head radius R_H")
    rotational_drag: Literal["auto", "none"] = Field(
        "auto", title="c_HR: auto (Eq 4.29 for a cylinder, 8 pi mu R_H^3 for a sphere) or none (Sec 4.5's c_HR = 0)")
    depth: Length | None = Field(None, title="cylinder depth W_z (default: the flagellum's depth)")
    reynolds_speed: Speed = Field(1e-3, title="speed U of the head Reynolds number of Eq 4.28 (thesis: 1 mm/s)")

    @model_validator(mode="after")
    def _consistent(self):
        if self.shape == "none" and self.radius != 0.0:
            raise ValueError("shape none (headless) needs radius 0; give shape sphere or cylinder for a head")
        if self.shape != "none" and self.radius == 0.0:
            raise ValueError(f"a {self.shape} head needs radius > 0 (use shape none for a headless flagellum)")
        if self.shape != "cylinder" and self.depth is not None:
            raise ValueError("depth is the cylinder's W_z; remove it for a sphere or no head")
        return self


class Bar2DFlagellum(Section):
    """The flagellum: length, section, root width, taper (Eq 4.39)."""

    length: Length = Field(title="length L")
    section: Literal["circular", "rectangular"] = Field(title="circular (diameter) or rectangular (W_y x W_z)")
    width: Length = Field(title="root width W_y0: the diameter, or the in-plane width of a rectangle")
    depth: Length | None = Field(None, title="out-of-plane depth W_z (rectangular only)")
    taper: number(ge=0.0) = Field(0.0, title="tapering index lambda of Eq 4.39")
    taper_power: number(gt=0.0) = Field(1.0, title="power Lambda (Eq 3.53; 1 = Eq 4.39)")
    second_moment: Literal["in_plane", "out_of_plane"] = Field(
        "in_plane", title="rectangular I: in_plane W_z W_y^3/12 (default) or out_of_plane W_y W_z^3/12 (NOTES.md)")
    bending_stiffness: BendingStiffness | None = Field(
        None, title="E I at the root, instead of material.youngs_modulus; along a taper B(s) = B I(s) / I(0)")

    @property
    def largest_side(self) -> float:
        """The section's largest dimension, m: the diameter, or max(W_y, W_z) (sbt3d's slenderness)."""
        return max(self.width, self.depth or 0.0)

    @model_validator(mode="after")
    def _section(self):
        if self.section == "rectangular" and self.depth is None:
            raise ValueError("a rectangular section needs depth (W_z)")
        if self.section == "circular" and self.depth is not None:
            raise ValueError("a circular section has no depth; remove it (width is the diameter)")
        if self.section == "circular" and self.second_moment != "in_plane":
            raise ValueError("second_moment applies to rectangular sections only")
        return self


class Bar2DMaterial(MasterSource):
    """Kelvin-Voigt material of the joints (Eq 4.35): modulus E and viscosity eta.

    With `master` (a DMA master curve, schema.master_curve), E and eta = gamma E / (2 pi f) (Eq 5.1) come
    from the curve at `at`: the case is built with them (Bar2DCase's wrap validator). E may be left out when
    the flagellum gives its bending_stiffness (checked by the case's validators, which see both sections).
    """

    youngs_modulus: Modulus | None = Field(None, title="storage modulus E (or give flagellum.bending_stiffness)")
    viscosity: ViscosityOrZero | None = Field(None, title="material viscosity eta (Kelvin-Voigt, acting on I(s))")

    @model_validator(mode="after")
    def _given_or_from_master(self):
        if self.master is None:
            if self.at is not None:
                raise ValueError("'at' places the case on a master curve: give material.from (a master-curve file)")
            if self.viscosity is None:  # E may come from flagellum.bending_stiffness: the case's validator checks it
                raise ValueError("viscosity: missing (required), or give material.from (a master-curve file)")
        return self


#: The thesis's FSI domain, 2000 x 500 um (Sec 4.1, Fig 4-1).
THESIS_DOMAIN = (2000e-6, 500e-6)
#: Defaults of the 2D Stokes drag (README, "The 2D Stokes model"): outline spacing, blob / spacing,
#: wall spacing, Poisson's ratio of the plane-strain flagellum.
STOKES2D_DEFAULTS = {"spacing": 2e-6, "blob": 0.5, "domain": THESIS_DOMAIN, "walls": "no_slip",
                     "wall_spacing": 5e-6, "poisson_ratio": 0.4, "richardson": True,
                     "resolution_check": True}
STOKES2D_KEYS = tuple(STOKES2D_DEFAULTS)
#: Defaults of the 3D slender-body drag (README, "The 3D slender-body model"): nonlocal, Gauss points
#: per bar from 2 per blob, unbounded fluid (wall_distance none).
SBT3D_DEFAULTS = {"interaction": "nonlocal", "points_per_blob": 2.0}
SBT3D_KEYS = (*SBT3D_DEFAULTS, "wall_distance")
#: sbt3d refuses a section whose largest dimension exceeds this fraction of L (the line of Stokeslets
#: needs ln(L / a) well above 1), and warns above SBT3D_ACCURATE with the estimated error
#: SBT3D_ERROR_FACTOR (W / L)^2 (prolate spheroids, tests/physics/test_sbt3d.py: 1-2 % at W / L = 0.1).
SBT3D_SLENDERNESS_LIMIT = 0.3
SBT3D_ACCURATE = 0.1
SBT3D_ERROR_FACTOR = 2.0
#: Most Gauss points per bar the sbt3d line may need (models.bar2d.slender.line_resolution), and on the
#: whole line: its dense matrices take about 100 bytes (580 with a wall) per pair of points, so 4000
#: (1500) points are 1.6 GB (1.3 GB).
SBT3D_MAX_QUADRATURE = 48
SBT3D_MAX_LINE_POINTS = 4000
SBT3D_MAX_LINE_POINTS_WALL = 1500


def _k_kind(value: Any) -> str:
    """Which kind of drag.K a value is: a number, one per bar, a formula, or a reference model."""
    if isinstance(value, KFromModel) or is_model_reference(value):
        return "K_from_model"
    if isinstance(value, (dict, KFormula)):
        return "K_formula"
    return "K_per_bar" if isinstance(value, list) else "K_number"


#: drag.K: one value, one per bar, a Table 4-1 formula, or {from: stokes2d | sbt3d} (calibrated on demand).
KValue = Annotated[
    Union[Annotated[number(), Tag("K_number")], Annotated[list[number()], Tag("K_per_bar")],
          Annotated[KFormula, Tag("K_formula")], Annotated[KFromModel, Tag("K_from_model")]],
    Discriminator(_k_kind),
]


class Bar2DDrag(Section):
    """Drag of the swimmer: CRFT (Eq 4.12/4.20), classical RFT (Eq 3.20/3.21), given, or 2D Stokes flow.

    stokes2d replaces the local drag by the resistance of the whole outline in 2D Stokes flow
    (physics.stokes2d: regularized Stokeslets, a no-slip box by default), per unit depth times W_z.
    """

    model: Literal["crft", "rft", "coefficients", "stokes2d", "sbt3d"] = Field(
        "crft", title="crft, rft, coefficients, stokes2d or sbt3d")
    K: KValue | None = Field(
        None, title="CRFT factor K: one value, one per bar, a formula {from: formulas.yaml, name: ...} (Table 4-1), "
                    "or {from: stokes2d | sbt3d} (the K that reproduces that model for this case, computed once)")
    K_source: dict[str, Any] | None = Field(
        None, title="written by afms when it calibrates K: {from: stokes2d} (the reference and the velocity matched)")
    c_par: DragPerLength | list[DragPerLength] | None = Field(None, title="tangent drag per length (coefficients)")
    c_perp: DragPerLength | list[DragPerLength] | None = Field(None, title="normal drag per length (coefficients)")
    spacing: Length | None = Field(None, title="stokes2d: spacing h of the outline's points (default 2 um)")
    blob: number(gt=0.0, le=2.0) | None = Field(None, title="stokes2d: blob size / spacing (default 0.5)")
    domain: tuple[Length, Length] | None = Field(
        None, title="stokes2d: [width, height] of the box centred on the swimmer's start (default 2000 x 500 um, Sec 4.1)")
    walls: Literal["no_slip", "none"] | None = Field(
        None, title="stokes2d: no_slip box walls (default), or none (free space, flow zero at the domain's half-diagonal)")
    wall_spacing: Length | None = Field(None, title="stokes2d: spacing of the wall points (default 5 um; their blob is 1.5 x it)")
    poisson_ratio: number(ge=0.0, lt=0.5) | None = Field(
        None, title="stokes2d: Poisson's ratio nu of the plane-strain flagellum, E / (1 - nu^2) (default 0.4)")
    richardson: bool | None = Field(
        None, title="stokes2d: extrapolate the resistance from the spacing and twice it, R = 2 R(h) - R(2h) (default true)")
    resolution_check: bool | None = Field(
        None, title="stokes2d: run again with the spacing doubled and report V_ave's change (default true)")
    interaction: Literal["nonlocal", "local"] | None = Field(
        None, title="sbt3d: nonlocal 3D hydrodynamics (default), or local (RFT with the equivalent radii, no interaction)")
    points_per_blob: number(gt=0.0, le=16.0) | None = Field(
        None, title="sbt3d: Gauss points per blob length along the centreline (default 2; at least 2 per bar)")
    wall_distance: Length | None = Field(
        None, title="sbt3d: height of the swimming plane above a no-slip wall (default: none, unbounded fluid)")

    @model_validator(mode="after")
    def _consistent(self):
        if self.model == "crft" and self.K is None:
            raise ValueError("model crft needs K (0 gives the RFT series; Sec 4.6 fits K)")
        if self.model != "crft" and isinstance(self.K, KFromModel):
            raise ValueError(f"K: {{from: {self.K.source}}} calibrates CRFT's K against {self.K.source}; this case's "
                             f"drag is {self.model} itself, which has no K: use model crft, or remove K")
        if self.model != "crft" and self.K is not None:
            raise ValueError(f"K belongs to model crft, not {self.model}")
        if self.K_source is not None and not isinstance(self.K, float):
            raise ValueError("K_source describes a K afms calibrated (one value); remove it")
        given = self.c_par is not None, self.c_perp is not None
        if self.model == "coefficients" and not all(given):
            raise ValueError("model coefficients needs both c_par and c_perp")
        if self.model != "coefficients" and any(given):
            raise ValueError("c_par and c_perp belong to model coefficients")
        stray = [key for key in STOKES2D_KEYS if getattr(self, key) is not None]
        if self.model != "stokes2d" and stray:  # (outputs.field_* are checked by the case)
            raise ValueError(f"{', '.join(stray)} belong{'s' if len(stray) == 1 else ''} to model stokes2d, not {self.model}")
        stray = [key for key in SBT3D_KEYS if getattr(self, key) is not None]
        if self.model != "sbt3d" and stray:
            raise ValueError(f"{', '.join(stray)} belong{'s' if len(stray) == 1 else ''} to model sbt3d, not {self.model}")
        if self.model == "sbt3d":
            for key, value in SBT3D_DEFAULTS.items():
                if getattr(self, key) is None:
                    object.__setattr__(self, key, value)
        if self.model == "stokes2d":
            for key, value in STOKES2D_DEFAULTS.items():
                if getattr(self, key) is None:
                    object.__setattr__(self, key, value)
            if self.wall_spacing < self.spacing:
                raise ValueError(f"wall_spacing ({self.wall_spacing:g} m) must be at least spacing ({self.spacing:g} m)")
        return self

    @model_serializer(mode="wrap")
    def _other_models_as_before(self, handler):
        """A drag of another model normalises (and hashes) as it did before stokes2d and sbt3d existed."""
        data = handler(self)
        if isinstance(data, dict):
            for key in STOKES2D_KEYS if self.model != "stokes2d" else ():
                data.pop(key, None)
            for key in SBT3D_KEYS if self.model != "sbt3d" else ():
                data.pop(key, None)
            if data.get("K_source", 0) is None:  # only a calibrated K carries one
                data.pop("K_source")
        return data


def _component_type(kind: str, unit: str, name: str):
    """The type of one actuation component: a constant, a harmonic {amplitude, phase} or a {schedule}.

    Built once per quantity (force, torque) so that every value is parsed with its unit.
    """
    value_type = quantity(kind, unit)
    amplitude_type = quantity(kind, unit, ge=0.0)

    class Harmonic(Section):
        """F_a cos(omega t + phase) (Sec 4.1)."""

        amplitude: amplitude_type = Field(title="amplitude")
        phase: Phase = Field(0.0, title="phase")

    class Segment(Section):
        """One piece of a schedule between two times in actuation periods: a constant or a linear ramp."""

        periods: tuple[number(ge=0.0), number(ge=0.0)] = Field(title="[start, stop] in actuation periods")
        value: value_type | None = Field(None, title="constant value over the segment")
        ramp: tuple[value_type, value_type] | None = Field(None, title="[value at start, value at stop]")

        @model_validator(mode="after")
        def _one(self):
            if not self.periods[1] > self.periods[0]:
                raise ValueError(f"periods [{self.periods[0]:g}, {self.periods[1]:g}]: stop must be after start")
            if (self.value is None) == (self.ramp is None):
                raise ValueError("give exactly one of 'value' and 'ramp'")
            return self

    class Schedule(Section):
        """A piecewise schedule (0 outside its segments), optionally carried by cos(omega t + phase)."""

        schedule: list[Segment] = Field(min_length=1)
        carrier: Literal["none", "harmonic"] = Field("none", title="none: the value; harmonic: value cos(wt + phase)")
        phase: Phase = Field(0.0, title="carrier phase")

        @model_validator(mode="after")
        def _no_overlap(self):
            ordered = sorted(self.schedule, key=lambda segment: segment.periods[0])
            for before, after in zip(ordered, ordered[1:]):
                if after.periods[0] < before.periods[1]:
                    raise ValueError(f"segments [{before.periods[0]:g}, {before.periods[1]:g}] and "
                                     f"[{after.periods[0]:g}, {after.periods[1]:g}] overlap")
            return self

    for cls in (Harmonic, Segment, Schedule):
        cls.__name__ = cls.__qualname__ = f"{name}{cls.__name__}"

    def kind_of(value: Any) -> str:
        if isinstance(value, dict):
            return "scheduled" if "schedule" in value else "harmonic"
        if isinstance(value, Schedule):
            return "scheduled"
        return "harmonic" if isinstance(value, Harmonic) else "constant"

    return Annotated[
        Union[Annotated[value_type, Tag("constant")], Annotated[Harmonic, Tag("harmonic")],
              Annotated[Schedule, Tag("scheduled")]],
        Discriminator(kind_of),
    ]


ForceComponent = _component_type("force", "N", "Force")
TorqueComponent = _component_type("torque", "N*m", "Torque")


class Bar2DHeadMotion(PrescribedHeadMotion):
    """The root's heave and pitch (Eq 3.18), optionally tethered: the root then also stays at its x.

    The point held is the root (the flagellum's driven end, on the head's surface): the point whose heave
    Eq 3.18 prescribes, so a tethered root is clamped and driven like the base of a tethered-filament code;
    with a head and a pitch the head centre then moves on x_0 = R_H (cos theta_1(0) - cos theta_1).
    """

    tethered: bool = Field(False, title="hold the root at its x as well (thrust_N: the period-mean fluid x-force)")

    @model_serializer(mode="wrap")
    def _untethered_as_before(self, handler):
        """An untethered head motion normalises (and hashes) as it did before the key existed."""
        data = handler(self)
        if not self.tethered and isinstance(data, dict):
            data.pop("tethered", None)
        return data


def is_harmonic(component) -> bool:
    """Whether an actuation component is a harmonic {amplitude, phase}."""
    return hasattr(component, "amplitude")


def is_schedule(component) -> bool:
    """Whether an actuation component is a {schedule}."""
    return hasattr(component, "schedule")


class Bar2DActuation(Section):
    """Head force F_ext(t) = (force_x, force_y) and torque tau_ext(t) (Eq 4.31), or a prescribed head motion."""

    frequency: Frequency = Field(title="actuation frequency f")
    force_x: ForceComponent = Field(0.0, title="x part of the head force: constant, {amplitude, phase} or {schedule}")
    force_y: ForceComponent = Field(0.0, title="y part of the head force")
    torque: TorqueComponent = Field(0.0, title="head torque (e.g. magnetic, m x b)")
    target_y0a: Length | None = Field(
        None, title="solve the harmonic force amplitude F_a for this head amplitude (scales the harmonic parts)")
    head_motion: Bar2DHeadMotion | None = Field(
        None, title="prescribe the root's heave y0a sin wt and pitch theta0a sin(wt + phi_h) (Eq 3.18) instead, "
        "optionally tethered")

    @model_validator(mode="after")
    def _consistent(self):
        harmonic_force = any(is_harmonic(c) and c.amplitude > 0 for c in (self.force_x, self.force_y))
        if self.target_y0a is not None and not harmonic_force:
            raise ValueError("target_y0a scales the harmonic head force: give force_x or force_y as {amplitude, phase} "
                             "(its amplitude is the first guess)")
        if self.head_motion is not None:
            moving = [name for name in ("force_y", "torque") if _nonzero(getattr(self, name))]
            if moving:
                raise ValueError(f"head_motion prescribes the head's heave and pitch; {', '.join(moving)} would be "
                                 "unused: remove them (the head force needed is reported as F_a_N)")
            if self.head_motion.tethered and _nonzero(self.force_x):
                raise ValueError("head_motion.tethered holds the root's x; force_x would be unused: remove it "
                                 "(the fluid's period-mean force on the held swimmer, minus the force that holds "
                                 "it, is reported as thrust_N)")
            if self.target_y0a is not None:
                raise ValueError("head_motion prescribes y0a; remove target_y0a")
        return self


def _nonzero(component) -> bool:
    return not (isinstance(component, float) and component == 0.0)


def _acts(component) -> bool:
    """Whether an actuation component is ever non-zero (a constant, a harmonic amplitude, a schedule value)."""
    if is_harmonic(component):
        return component.amplitude > 0.0
    if is_schedule(component):
        return any((segment.value or 0.0) != 0.0 or any(v != 0.0 for v in segment.ramp or ())
                   for segment in component.schedule)
    return component != 0.0


class AcousticFlow(Section):
    """The fluid oscillation of an acoustic plane wave, u = dA_acou/dt (Sec 4.8, Eq B.21/B.22).

    A_acou(x, t) = A d cos(omega t - k d.x + phase), d = (cos angle, sin angle), k = 2 pi / wavelength.
    """

    amplitude: LengthOrZero = Field(title="fluid displacement amplitude A_acou")
    angle: Phase = Field(0.0, title="direction of the wave vector, anticlockwise from x")
    phase: Phase = Field(0.0, title="phase")
    wavelength: Length | None = Field(None, title="sound wavelength (default: infinite, a uniform oscillation)")


class Bar2DFlow(Section):
    """Background flow u(x, t): uniform, plus an optional acoustic oscillation (Appendix B)."""

    velocity_x: Velocity = Field(0.0, title="uniform flow, x")
    velocity_y: Velocity = Field(0.0, title="uniform flow, y")
    acoustic: AcousticFlow | None = None


class Bar2DInitial(Section):
    """The starting state: a straight swimmer with its head centre at the origin (Fig 4-5)."""

    angle: Phase = Field(0.0, title="direction from head to tip, anticlockwise from x")


class Bar2DNumerics(Section):
    """Discretisation and time integration (scipy solve_ivp, analytic Jacobian)."""

    bars: int = Field(20, ge=2, le=MAX_BARS, title="number of bars N (Sec 4.5 takes 20)")
    periods: int = Field(25, ge=1, le=100_000, title="actuation periods integrated from rest")
    velocity_periods: int = Field(5, ge=1, title="V_ave is the head's displacement over the last this many periods x f / n")
    samples_per_period: int = Field(32, ge=8, le=4096, title="trajectory samples per period")
    method: Literal["LSODA", "BDF", "Radau"] = Field(
        "LSODA", title="LSODA (ODEPACK through scipy.integrate.odeint), or solve_ivp's BDF or Radau")
    rtol: float = Field(1e-6, ge=1e-12, le=1e-2, title="relative tolerance (absolute: 1e-2 x rtol in units of l and rad)")
    formulation: Literal["reduced", "full"] = Field(
        "reduced", title="reduced coordinates (N+2, analytic Jacobian) or the full (3N+3) Eq 4.38 (for checking)")
    settle_rtol: float = Field(0.01, gt=0.0, lt=1.0, title="settled: per-period speeds of the window within this")
    target_rtol: float = Field(1e-4, ge=1e-8, le=1e-1, title="relative tolerance on y0a when F_a is solved")

    @model_validator(mode="after")
    def _window(self):
        if self.velocity_periods > self.periods:
            raise ValueError(f"velocity_periods ({self.velocity_periods}) must be <= periods ({self.periods})")
        return self


class Bar2DOutputs(Section):
    """What is written beside the headline figures."""

    centreline_instants: int = Field(4, ge=1, le=64, title="instants of the last period in the centreline table")
    field_periods: list[number(ge=0.0)] | None = Field(
        None, title="stokes2d: times (in periods) of the flow and pressure fields (default [5], Figs 4-2/4-3)")
    field_grid: tuple[int, int] | None = Field(None, title="stokes2d: field grid points [along x, along y] (default [121, 61])")

    @model_validator(mode="after")
    def _grid(self):
        if self.field_grid is not None and not (3 <= min(self.field_grid) and max(self.field_grid) <= 1001):
            raise ValueError(f"field_grid {list(self.field_grid)}: give 3 to 1001 points along each axis")
        return self

    @model_serializer(mode="wrap")
    def _without_fields_as_before(self, handler):
        """Outputs without field options normalise (and hash) as they did before stokes2d existed."""
        data = handler(self)
        if isinstance(data, dict):
            for key in ("field_periods", "field_grid"):
                if data.get(key) is None:
                    data.pop(key, None)
        return data


class Bar2DCase(RederivesMaterial, Section):
    """Case of `afms bar2d`: the 2D bar-joint swimmer with corrected RFT (Chapter 4)."""

    title: Title | None = None
    fluid: Bar2DFluid
    head: Bar2DHead = Bar2DHead()
    flagellum: Bar2DFlagellum
    material: Bar2DMaterial
    drag: Bar2DDrag
    actuation: Bar2DActuation
    flow: Bar2DFlow | None = None
    initial: Bar2DInitial = Bar2DInitial()
    numerics: Bar2DNumerics = Bar2DNumerics()
    outputs: Bar2DOutputs = Bar2DOutputs()

    # The checks that need several sections, in this order (the first that fails is reported). Pydantic runs a
    # model's validators in the order they are defined; _material_from_master (a wrap validator) builds the
    # case again with the material's derived values, so every check after it sees them.

    @model_validator(mode="after")
    def _one_source_of_stiffness(self):
        stiffness = self.flagellum.bending_stiffness
        if stiffness is not None and self.material.master is not None:
            raise ValueError("flagellum.bending_stiffness: the master-curve material (material.from) gives E; "
                             "give one of them, not both")
        if stiffness is not None and self.material.youngs_modulus is not None:
            raise ValueError("flagellum.bending_stiffness and material.youngs_modulus: give one (E I at the root, "
                             "or E with the section's second moment), not both")
        if stiffness is None and self.material.master is None and self.material.youngs_modulus is None:
            raise ValueError("material.youngs_modulus: missing (required), or give material.from (a master-curve "
                             "file) or flagellum.bending_stiffness (E I)")
        return self

    @model_validator(mode="wrap")
    @classmethod
    def _material_from_master(cls, data: Any, handler):
        """Sec 5.2: E and eta from the master curve at the frequency, in the case as it is built."""
        return validated_with_master_values(handler(data), handler, ("youngs_modulus", "viscosity"))

    @model_validator(mode="after")
    def _taper_keeps_widths_positive(self):
        bars, flagellum = self.numerics.bars, self.flagellum
        last_X = (bars - 1) / bars  # Eq 4.39 at the last bar's root
        tip_factor = 1.0 - flagellum.taper * last_X**flagellum.taper_power
        if tip_factor <= 0.0:
            raise ValueError(f"flagellum.taper {flagellum.taper:g} makes bar {bars}'s width non-positive "
                             f"(W_y0 x {tip_factor:.3g}, Eq 4.39 with {bars} bars): use taper < "
                             f"{1.0 / last_X**flagellum.taper_power:.4g}")
        return self

    @model_validator(mode="after")
    def _slender(self):
        flagellum = self.flagellum
        if flagellum.width >= flagellum.length:
            raise ValueError(f"flagellum.width ({flagellum.width:g} m) must be below its length ({flagellum.length:g} m): "
                             "slender-body drag (Eq 4.12/4.20) needs ln(2L/W) well above 0")
        return self

    @model_validator(mode="after")
    def _schedules_start_within_the_run(self):
        for name in ("force_x", "force_y", "torque"):
            component = getattr(self.actuation, name)
            for segment in getattr(component, "schedule", None) or []:
                if segment.periods[0] >= self.numerics.periods:
                    raise ValueError(f"actuation.{name}: the segment [{segment.periods[0]:g}, {segment.periods[1]:g}] "
                                     f"starts after the run ends (numerics.periods = {self.numerics.periods})")
        return self

    @model_validator(mode="after")
    def _centreline_instants_are_samples(self):
        if self.outputs.centreline_instants > self.numerics.samples_per_period:
            raise ValueError(f"outputs.centreline_instants ({self.outputs.centreline_instants}) must be <= "
                             f"numerics.samples_per_period ({self.numerics.samples_per_period})")
        return self

    @model_validator(mode="after")
    def _one_value_per_bar(self):
        bars = self.numerics.bars
        for name in ("K", "c_par", "c_perp"):
            value = getattr(self.drag, name)
            if isinstance(value, list) and len(value) != bars:
                raise ValueError(f"drag.{name} has {len(value)} values; give one per bar ({bars}) or a single value")
        return self

    @model_validator(mode="after")
    def _k_formula_fits_the_case(self):
        formula = self.drag.K if isinstance(self.drag.K, KFormula) else None
        flagellum = self.flagellum
        if formula is not None and formula.second_moment is not None and flagellum.section == "rectangular" \
                and formula.second_moment != flagellum.second_moment:
            raise ValueError(f"drag.K: the formula {formula.name or ''} holds for second_moment {formula.second_moment}, "
                             f"but flagellum.second_moment is {flagellum.second_moment} (K depends on the convention, "
                             "NOTES.md): refit K under this convention or change flagellum.second_moment")
        if formula is not None and formula.x == "beta" and flagellum.bending_stiffness is not None:
            named = f" {formula.name}" if formula.name else ""
            raise ValueError(f"drag.K: the formula{named} is in beta = mu f / E, which needs material.youngs_modulus "
                             "(flagellum.bending_stiffness gives E I, not E)")
        return self

    @model_validator(mode="after")
    def _k_reference_fits_the_case(self):
        """drag.K: {from: stokes2d | sbt3d}: the reference case (this swimmer in that model) must be valid."""
        if not isinstance(self.drag.K, KFromModel):
            return self
        reference = self.drag.K
        motion = self.actuation.head_motion
        if motion is not None and getattr(motion, "tethered", False):
            raise ValueError(f"drag.K (from {reference.source}): a held root does not swim, and K is matched to the "
                             "swimming velocity; remove tethered or give K")
        try:
            type(self).model_validate(reference_case_of(self, reference), context={"point": True})
        except ValueError as error:  # pydantic's ValidationError is a ValueError
            raise ValueError(f"drag.K (from {reference.source}): the reference case cannot be built: "
                             f"{_first_problem(error)}") from None
        return self

    @model_validator(mode="after")
    def _amplitudes_below_the_length(self):
        length = self.flagellum.length
        amplitudes = {"actuation.target_y0a": self.actuation.target_y0a,
                      "actuation.head_motion.y0a": getattr(self.actuation.head_motion, "y0a", None)}
        for name, amplitude in amplitudes.items():
            if amplitude is not None and amplitude >= length:
                raise ValueError(f"{name} ({amplitude:g} m) must be below flagellum.length ({length:g} m): "
                                 "an oscillation larger than the flagellum is outside the model")
        return self

    @model_validator(mode="after")
    def _cylinder_head_has_drag(self):
        if self.head.shape == "cylinder" and self.head.depth is None and self.flagellum.depth is None:
            raise ValueError("a cylinder head needs head.depth (W_z) when the flagellum is circular")
        if self.head.shape == "cylinder":
            reynolds = 2.0 * self.fluid.density * self.head.reynolds_speed * self.head.radius / self.fluid.viscosity
            if 0.5 - EULER_GAMMA - math.log(reynolds / 8.0) <= 0.0:
                raise ValueError(f"head: Eq 4.28 has no positive drag at head Reynolds number {reynolds:.3g} "
                                 "(it needs Re < 7.4, and Re << 1 to hold)")
        return self

    @model_validator(mode="after")
    def _head_motion_is_supported(self):
        if self.actuation.head_motion is not None:
            if self.numerics.formulation == "full":
                raise ValueError("numerics.formulation full takes a head force, not a prescribed head_motion")
            if self.initial.angle != 0.0:
                raise ValueError("a prescribed head_motion heaves along y: it needs initial.angle 0")
        return self


    @model_validator(mode="after")
    def _stokes2d_fits_the_case(self):
        if self.drag.model != "stokes2d":
            if self.outputs.field_periods is not None or self.outputs.field_grid is not None:
                raise ValueError("outputs.field_periods and field_grid belong to drag model stokes2d")
            return self
        drag, flagellum, head = self.drag, self.flagellum, self.head
        if flagellum.section != "rectangular":
            raise ValueError("drag model stokes2d is per unit depth: it needs a rectangular section (W_y x W_z)")
        if flagellum.bending_stiffness is not None:
            raise ValueError("drag model stokes2d takes its stiffness from material.youngs_modulus and "
                             "drag.poisson_ratio (plane strain): remove flagellum.bending_stiffness")
        if head.shape == "sphere":
            raise ValueError("drag model stokes2d: a 2D head is a disc; give head.shape cylinder")
        if head.depth is not None and head.depth != flagellum.depth:
            raise ValueError(f"drag model stokes2d has one depth W_z for the whole swimmer: head.depth "
                             f"({head.depth:g} m) differs from flagellum.depth ({flagellum.depth:g} m); remove it")
        if self.flow is not None:
            raise ValueError("drag model stokes2d: a background flow is not supported (in a walled box it would be "
                             "a boundary condition, not a uniform flow); remove flow")
        if self.numerics.formulation != "reduced":
            raise ValueError("drag model stokes2d runs with numerics.formulation reduced")
        late = [t for t in self.outputs.field_periods or () if t > self.numerics.periods]
        if late:
            raise ValueError(f"outputs.field_periods: {late[0]:g} is after the run's end (numerics.periods = "
                             f"{self.numerics.periods})")
        tip = flagellum.width * (1.0 - flagellum.taper)  # Eq 4.39 at s = L
        if drag.spacing > tip:
            raise ValueError(f"drag.spacing ({drag.spacing * 1e6:g} um) is too coarse for the strip: its narrowest "
                             f"width W_y(L) is {tip * 1e6:.3g} um; give spacing <= {tip * 1e6:.3g} um")
        bar = flagellum.length / self.numerics.bars
        if drag.spacing > bar:
            raise ValueError(f"drag.spacing ({drag.spacing * 1e6:g} um) is longer than a bar ({bar * 1e6:.3g} um, "
                             f"L / N): use a finer spacing or fewer bars")
        if drag.walls == "no_slip":
            width, height = drag.domain
            margin = 8.0 * drag.wall_spacing  # a run stops 6 wall spacings from a wall (models.bar2d.hydrodynamics)
            length = flagellum.length + 2.0 * head.radius
            beat = max(self.actuation.target_y0a or 0.0, getattr(self.actuation.head_motion, "y0a", 0.0) or 0.0)
            across = max(flagellum.width, 2.0 * head.radius) + 2.0 * beat
            if length + 2.0 * margin > width:
                raise ValueError(f"drag.domain: the swimmer ({length * 1e6:.4g} um long) does not fit in a box "
                                 f"{width * 1e6:g} um wide with {margin * 1e6:g} um to each wall")
            if across + 2.0 * margin > height:
                raise ValueError(f"drag.domain: the swimmer and its beat ({across * 1e6:.4g} um across) do not fit "
                                 f"in a box {height * 1e6:g} um high with {margin * 1e6:g} um to each wall")
        return self


    @model_validator(mode="after")
    def _sbt3d_fits_the_case(self):
        if self.drag.model != "sbt3d":
            return self
        drag, flagellum, head = self.drag, self.flagellum, self.head
        if head.shape == "cylinder":
            raise ValueError("drag model sbt3d: a 3D head is a sphere; give head.shape sphere (or none)")
        if self.numerics.formulation != "reduced":
            raise ValueError("drag model sbt3d runs with numerics.formulation reduced")
        largest = flagellum.largest_side
        if largest > SBT3D_SLENDERNESS_LIMIT * flagellum.length:
            raise ValueError(f"drag model sbt3d: the section's largest side ({largest * 1e6:.3g} um) is "
                             f"{largest / flagellum.length:.3g} of the length; the slender-body line needs at most "
                             f"{SBT3D_SLENDERNESS_LIMIT} (ln(L / a) well above 1)")
        if drag.interaction == "local" and drag.wall_distance is not None:
            raise ValueError("drag.interaction local has no wall (each bar's RFT drag alone): remove drag.wall_distance "
                             "or use interaction nonlocal")
        if head.rotational_drag == "none":
            raise ValueError("head.rotational_drag none: drag model sbt3d takes the sphere head's rotation from 3D "
                             "Stokes flow (8 pi mu R_H^3 and its coupling); remove it")
        if drag.wall_distance is not None and self.flow is not None:
            raise ValueError("drag model sbt3d: a uniform background flow above a no-slip wall is not a Stokes flow; "
                             "remove flow or drag.wall_distance")
        from afms_cli.models.bar2d.slender import line_resolution  # numpy and the section solves: sbt3d only

        resolution = line_resolution(self)
        if drag.wall_distance is not None:
            blob = float(resolution.blobs.max())
            bound = max(blob, 2.0 * head.radius)
            if drag.wall_distance < bound:
                head_part = (f" and twice the head radius ({2e6 * head.radius:.3g} um; nearer, the head's first-reflection "
                             "wall correction fails)") if head.radius > 0 else ""
                raise ValueError(
                    f"drag.wall_distance ({drag.wall_distance * 1e6:.3g} um) must be at least {bound * 1e6:.3g} um: the "
                    f"line's blob ({blob * 1e6:.3g} um; nearer, its smoothed force reaches through the wall){head_part}")
        bar = flagellum.length / self.numerics.bars
        if resolution.quadrature > SBT3D_MAX_QUADRATURE:
            raise ValueError(f"drag.points_per_blob: the smallest blob ({resolution.blobs.min() * 1e6:.3g} um) needs "
                             f"{resolution.quadrature} Gauss points per bar of {bar * 1e6:.3g} um (at most "
                             f"{SBT3D_MAX_QUADRATURE}): use more bars or fewer points per blob")
        points = resolution.quadrature * self.numerics.bars
        limit = SBT3D_MAX_LINE_POINTS_WALL if drag.wall_distance is not None else SBT3D_MAX_LINE_POINTS
        if points > limit:
            raise ValueError(f"numerics.bars: {self.numerics.bars} bars of {resolution.quadrature} Gauss points are "
                             f"{points} points on the line (at most {limit}{' with a wall' if drag.wall_distance else ''}: "
                             "the dense mobility's memory grows as their square); use fewer bars or points per blob")
        return self


def reference_case_of(case: "Bar2DCase", reference) -> dict:
    """The mapping of `case` solved by a reference model (schema.k_source.reference_case_data), its K dropped."""
    data = case.model_dump(mode="json", exclude_none=True)
    data["drag"].pop("K", None)
    data["drag"].pop("K_source", None)
    return reference_case_data(data, reference)


def _first_problem(error: ValueError) -> str:
    """One line of a validation error: the first problem, with its location."""
    errors = getattr(error, "errors", None)
    if callable(errors):
        first = errors()[0]
        location = ".".join(str(part) for part in first.get("loc", ()) if not str(part).startswith("function-"))
        message = str(first.get("msg", "")).removeprefix("Value error, ")
        return f"{location}: {message}" if location else message
    return str(error)


class Bar2DCommandCase(Bar2DCase):
    """Case of the `afms bar2d` command: a Bar2DCase that also carries its own forcing.

    A swimmer with no head force or torque, no head_motion and no flow never moves (the run would only
    report a settling warning), so it is refused. A point of a scan, series or sweep (validated with
    cases.section.POINT_CONTEXT) may be unforced, as on a V(F) curve through the origin: it is at rest.
    afms steer and afms fitk validate their swimmers as plain Bar2DCase: their forcing comes from the
    steering schedule or from each FSI row.
    """

    @model_validator(mode="after")
    def _forced(self, info: ValidationInfo):
        if (info.context or {}).get("point"):
            return self
        actuation, flow = self.actuation, self.flow
        motion = actuation.head_motion
        forced = (any(_acts(getattr(actuation, name)) for name in ("force_x", "force_y", "torque"))
                  or (motion is not None and (motion.y0a > 0.0 or motion.theta0a > 0.0))
                  or (flow is not None and (flow.velocity_x != 0.0 or flow.velocity_y != 0.0
                                            or (flow.acoustic is not None and flow.acoustic.amplitude > 0.0))))
        if not forced:
            raise ValueError("actuation: nothing drives the swimmer (no force_x, force_y, torque or head_motion, "
                             "and no flow): give one")
        return self
