"""Pydantic model of an `afms steer` file: open-loop manoeuvres and closed-loop navigation (Sec 4.8).

    title: ...
    swimmer: ../fig4-3.yaml          # a bar2d case: geometry, material, drag, frequency, numerics, flow
    periods: 220                     # acoustic periods to run (replaces numerics.periods)
    numerics: {rtol: 1e-5}           # optional overrides of the swimmer's numerics
    flow: {velocity_y: 50 um/s}      # optional disturbance (bar2d's flow section: uniform, acoustic)
    schedule:                        # per actuator, segments from period 0 on, without gaps or overlaps;
      - {actuator: acoustic_force, periods: [0, 220], value: 4 uN}      # the last value holds afterwards
      - {actuator: acoustic_angle, periods: [0, 10], ramp: [90 deg, 60 deg]}
      - {actuator: torque, periods: [30, 60], value: 2e-11 N*m}         # a pulse: 0 before 30 and after 60
    magnet: {moment: 1e-9 A*m^2, axis: 0 deg}   # m x b with the easy axis fixed to the head (bar 1)
    acoustic_fluid: {amplitude: 12 um}          # the fluid oscillates along the wave vector, u = dA/dt
    navigation:                      # closed loop instead of the angle schedules
      waypoints: [[-400 um, 0 um], [-800 um, 300 um]]
      actuators: acoustic+magnetic   # or acoustic
      ...

Actuators: acoustic_force (the head force's amplitude along the wave vector, N), acoustic_angle (the
wave vector's direction, anticlockwise from x), force_x and force_y (harmonic amplitudes added to the
acoustic force, N: the head force is (F_ac d + (F_x, F_y)) cos(omega t), Sec 4.8), torque (a direct
head torque, N m), field_angle and field_strength (the magnetic field b, with `magnet`). An actuator
without segments is 0 (acoustic_angle: 90 deg). force_x, force_y, torque and field_strength are 0 outside
their segments (pulses); acoustic_force and the angles need a segment from period 0 and hold their last
value after their last segment. The swimmer case's own head
force, torque, target_y0a and head_motion are replaced by the steering.
"""

from __future__ import annotations

from typing import Any, ClassVar, Literal

from pydantic import Field, TypeAdapter, ValidationError, model_validator

from afms_cli.schema.section import Section
from afms_cli.schema.section import Title
from afms_cli.schema.quantities import LengthOrZero, Phase, number, quantity

#: The unit and the bounds of each actuator's values.
ACTUATORS = {
    "acoustic_force": quantity("force", "N", ge=0.0),
    "acoustic_angle": Phase,
    "force_x": quantity("force", "N"),
    "force_y": quantity("force", "N"),
    "torque": quantity("torque", "N*m"),
    "field_angle": Phase,
    "field_strength": quantity("magnetic field", "T", ge=0.0),
}
#: Actuators whose non-zero value moves the swimmer (a schedule needs one): head forces, a torque, a field.
DRIVING = ("acoustic_force", "force_x", "force_y", "torque", "field_strength")
#: Actuators that are 0 before their first segment (the others need one from period 0).
ZERO_BEFORE = ("force_x", "force_y", "torque", "field_strength")
Position = quantity("position", "m", bare_allowed=False)
MagneticMoment = quantity("magnetic moment", "A*m^2", gt=0.0)
TurnRate = quantity("turn rate (angle per period)", "deg", gt=0.0, bare_allowed=False)


class Segment(Section):
    """One piece of an actuator's schedule: a constant or a linear ramp over [start, stop] periods.

    `value` and `ramp` are read in the actuator's unit (ACTUATORS): a validated segment holds them in
    canonical units (N, N m, T; angles in degrees).
    """

    actuator: Literal["acoustic_force", "acoustic_angle", "force_x", "force_y", "torque", "field_angle",
                      "field_strength"] = Field(title="which actuator")
    periods: tuple[number(ge=0.0), number(ge=0.0)] = Field(title="[start, stop] in acoustic periods")
    value: Any = Field(None, title="constant value")
    ramp: tuple[Any, Any] | None = Field(None, title="[value at start, value at stop]")

    @model_validator(mode="wrap")
    @classmethod
    def _in_the_actuators_unit(cls, data: Any, handler):
        """The segment validated as given, checked, then built again with its values in the actuator's unit."""
        segment = handler(data)
        start, stop = segment.periods
        if not stop > start:
            raise ValueError(f"periods [{start:g}, {stop:g}]: stop must be after start")
        if (segment.value is None) == (segment.ramp is None):
            raise ValueError("give exactly one of 'value' and 'ramp'")
        adapter = TypeAdapter(ACTUATORS[segment.actuator])
        try:
            if segment.value is not None:
                parsed = {"value": adapter.validate_python(segment.value)}
            else:
                parsed = {"ramp": tuple(adapter.validate_python(v) for v in segment.ramp)}
        except ValidationError as error:
            raise ValueError(f"{segment.actuator}: {error.errors()[0]['msg'].removeprefix('Value error, ')}") from None
        return handler({name: getattr(segment, name) for name in segment.model_fields_set} | parsed)

    def ends(self) -> tuple[float, float]:
        """Values at start and stop (canonical units)."""
        return (self.value, self.value) if self.ramp is None else self.ramp


class Magnet(Section):
    """Magnetic particles in the head: a moment m along an easy axis fixed to bar 1 (Sec 4.8)."""

    moment: MagneticMoment = Field(title="|m|, A m^2 (Sec 4.8: 5 particles of ~4e-12 N m at 10 mT)")
    axis: Phase = Field(0.0, title="easy axis relative to bar 1's direction (head to tip)")


class AcousticFluid(Section):
    """The fluid's own oscillation in the acoustic wave, along the wave vector (Sec 4.8: u = dA/dt)."""

    amplitude: LengthOrZero = Field(title="fluid displacement amplitude A_acou")
    phase: Phase = Field(0.0, title="phase against the head force's cos(omega t)")


class Navigation(Section):
    """A heading controller that drives the swimmer through waypoints (closed loop, once per period)."""

    waypoints: list[tuple[Position, Position]] = Field(min_length=1, title="[[x, y], ...] the path's vertices after the start")
    actuators: Literal["acoustic", "acoustic+magnetic"] = Field(
        "acoustic+magnetic", title="acoustic: steer the wave vector; acoustic+magnetic: also the field's direction")
    acoustic_force: quantity("force", "N", gt=0.0) = Field(title="head force amplitude (propulsion)")
    field_strength: quantity("magnetic field", "T", gt=0.0) | None = Field(None, title="|b| (acoustic+magnetic)")
    arrival_radius: quantity("length", "m", gt=0.0) = Field(title="a waypoint is reached within this distance")
    max_turn_rate: TurnRate = Field(30.0, title="largest change of a commanded angle per period")
    gain: number(gt=0.0) = Field(1.0, title="acoustic only: turn of the wave vector against the heading error, per unit error")


class SteerOutputs(Section):
    """Optional outputs."""

    animation: bool = Field(False, title="write swimmer.gif (matplotlib's Pillow writer)")
    frames: int = Field(80, ge=2, le=1000, title="frames of the animation")


class SteerFile(Section):
    """An `afms steer` file."""

    case_expansions: ClassVar[bool] = False  # no scan/series at its top level (load.format_validation_error)

    title: Title | None = None
    swimmer: str | dict[str, Any] = Field(title="bar2d case (path relative to this file, or a mapping)")
    periods: int = Field(ge=1, le=100_000, title="acoustic periods to run")
    schedule: list[Segment] = Field(default_factory=list)
    magnet: Magnet | None = None
    acoustic_fluid: AcousticFluid | None = None
    navigation: Navigation | None = None
    numerics: dict[str, Any] = Field(default_factory=dict, title="overrides of the swimmer's numerics (bars, rtol, ...)")
    flow: dict[str, Any] | None = Field(None, title="a disturbance: the swimmer's flow section (uniform, acoustic) replaced")
    initial: dict[str, Any] | None = Field(None, title="the swimmer's initial section replaced ({angle: 180 deg}: head on the right)")
    outputs: SteerOutputs = SteerOutputs()

    @model_validator(mode="after")
    def _consistent(self):
        for key in ("periods", "velocity_periods"):
            if key in self.numerics:
                raise ValueError(f"numerics.{key}: the steering file's periods sets the run's length")
        by_actuator: dict[str, list[Segment]] = {}
        index = {id(segment): i for i, segment in enumerate(self.schedule)}
        for segment in self.schedule:
            by_actuator.setdefault(segment.actuator, []).append(segment)
        for actuator, segments in by_actuator.items():
            ordered = sorted(segments, key=lambda s: s.periods[0])
            first = f"schedule[{index[id(ordered[0])]}]"
            if ordered[0].periods[0] > 0 and actuator not in ZERO_BEFORE:
                raise ValueError(f"{first}: {actuator} starts at period {ordered[0].periods[0]:g}; it needs a value "
                                 "from period 0")
            for before, after in zip(ordered, ordered[1:]):
                pair = f"schedule[{index[id(before)]}] and schedule[{index[id(after)]}]"
                if after.periods[0] < before.periods[1]:
                    raise ValueError(f"{pair}: {actuator} segments [{before.periods[0]:g}, {before.periods[1]:g}] and "
                                     f"[{after.periods[0]:g}, {after.periods[1]:g}] overlap")
                if after.periods[0] > before.periods[1]:
                    raise ValueError(f"{pair}: {actuator} has a gap between periods {before.periods[1]:g} and "
                                     f"{after.periods[0]:g} (segments must follow each other)")
            if ordered[0].periods[0] >= self.periods:
                raise ValueError(f"{first}: {actuator} starts after the run ends (periods = {self.periods})")
        field = {"field_angle", "field_strength"} & set(by_actuator)
        if field and self.magnet is None:
            raise ValueError(f"schedule: {', '.join(sorted(field))} act on a magnet: give magnet: {{moment, axis}}")
        if self.navigation is not None:
            controlled = {"acoustic_angle", "acoustic_force", "field_angle", "field_strength"} & set(by_actuator)
            if controlled:
                raise ValueError(f"navigation commands {', '.join(sorted(controlled))}: remove them from the schedule")
            if self.navigation.actuators == "acoustic" and self.navigation.field_strength is not None:
                raise ValueError("navigation.field_strength steers a magnet: use actuators acoustic+magnetic or remove it")
            if self.navigation.actuators == "acoustic+magnetic":
                if self.magnet is None or self.navigation.field_strength is None:
                    raise ValueError("navigation with actuators acoustic+magnetic needs magnet and "
                                     "navigation.field_strength")
        elif not any(value != 0.0 for actuator in DRIVING for segment in by_actuator.get(actuator, [])
                     for value in segment.ends()):
            given = [f"schedule[{i}]" for i, segment in enumerate(self.schedule) if segment.actuator in DRIVING]
            raise ValueError("schedule: nothing drives the swimmer: " + (
                f"{', '.join(given)} {'is' if len(given) == 1 else 'are'} 0 throughout" if given else
                "no acoustic_force, force_x, force_y, torque or field_strength segment") +
                " (give a force, a torque or a field a non-zero value, or use navigation)")
        return self
