"""Field types for case files: physical quantities with units, and bounded dimensionless numbers.

A quantity is written as a number and a unit ('250 um', '1.94 MHz', '0.02 Pa*s'). A bare number is
read in the field's canonical unit, which is SI (m, s, Pa, kg/m^3, Pa*s, W/m^2, ...), except for
angles: a bare number other than 0 is refused for an angle, because '180' and '3.14' are both common. The value
is stored as a float in the canonical unit, rounded to 12 significant digits so that '0.25 mm' and
'250 um' normalise (and hash) alike; serialised to JSON/YAML it is written back with its unit.
"""

from __future__ import annotations

from typing import Annotated, Any

from pydantic import BeforeValidator, PlainSerializer

from afms_cli.units import round_significant, to_unit


def _bounds_message(value: float, unit: str, gt, ge, lt, le) -> str | None:
    shown = f"{value:g} {unit}".strip()
    if gt is not None and not value > gt:
        return f"must be > {gt:g} {unit}".rstrip() + f", got {shown}"
    if ge is not None and not value >= ge:
        return f"must be >= {ge:g} {unit}".rstrip() + f", got {shown}"
    if lt is not None and not value < lt:
        return f"must be < {lt:g} {unit}".rstrip() + f", got {shown}"
    if le is not None and not value <= le:
        return f"must be <= {le:g} {unit}".rstrip() + f", got {shown}"
    return None


def quantity(kind: str, unit: str | None, *, gt=None, ge=None, lt=None, le=None, bare_allowed: bool = True):
    """An Annotated float type for a physical quantity (or, with unit None, a dimensionless number).

    Parameters
    ----------
    kind : str
        Name of the dimension for messages ('length').
    unit : str or None
        Canonical unit the value is stored in ('m'); None for a dimensionless number, which is
        serialised as a plain number.
    gt, ge, lt, le : float, optional
        Bounds in the canonical unit.
    bare_allowed : bool
        Whether a bare number (read in `unit`) is accepted.
    """
    shown_unit = unit or ""

    def parse(value: Any) -> float:
        example = f"'1 {unit}'" if unit else "a number"
        if isinstance(value, bool):
            raise ValueError(f"expected a {kind} such as {example}, got {value!r}")
        if isinstance(value, (int, float)):
            if not bare_allowed and value != 0:
                raise ValueError(f"give the unit of this {kind}, e.g. '{value} deg' or '{value} rad'")
            magnitude = float(value)
        elif isinstance(value, str):
            magnitude = to_unit(value, unit or "dimensionless", kind)
        else:
            raise ValueError(f"expected a {kind} such as {example}, got {value!r}")
        if magnitude != magnitude or magnitude in (float("inf"), float("-inf")):
            raise ValueError(f"must be a finite {kind}, got {value!r}")
        message = _bounds_message(magnitude, shown_unit, gt, ge, lt, le)
        if message:
            raise ValueError(message)
        return round_significant(magnitude)

    if unit is None:
        return Annotated[float, BeforeValidator(parse)]
    return Annotated[
        float,
        BeforeValidator(parse),
        PlainSerializer(lambda v: f"{v!r} {unit}", return_type=str, when_used="json"),
    ]


def number(*, gt=None, ge=None, lt=None, le=None):
    """An Annotated float type for a dimensionless number with bounds and clear messages."""
    return quantity("number", None, gt=gt, ge=ge, lt=lt, le=le)


Length = quantity("length", "m", gt=0.0)
LengthOrZero = quantity("length", "m", ge=0.0)
Frequency = quantity("frequency", "Hz", gt=0.0)
Pressure = quantity("pressure", "Pa", gt=0.0)
Modulus = quantity("modulus", "Pa", gt=0.0)
Intensity = quantity("intensity", "W/m^2", gt=0.0)
Density = quantity("density", "kg/m^3", gt=0.0)
DensityOrZero = quantity("density", "kg/m^3", ge=0.0)
Viscosity = quantity("viscosity", "Pa*s", gt=0.0)
ViscosityOrZero = quantity("viscosity", "Pa*s", ge=0.0)
Speed = quantity("speed", "m/s", gt=0.0)
HeaveCoefficient = quantity("heave coefficient K_u", "m/(Pa*s)", ge=0.0)
PitchCoefficient = quantity("pitch coefficient K_theta", "rad/(Pa*s)", ge=0.0)
AngleAmplitude = quantity("angle", "rad", ge=0.0, bare_allowed=False)
Phase = quantity("phase angle", "deg", bare_allowed=False)
