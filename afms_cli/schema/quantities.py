"""Field types for case files: physical quantities with units, and bounded dimensionless numbers.

A quantity is written as a number and a unit ('250 um', '1.94 MHz', '0.02 Pa*s'). A bare number is
read in the field's canonical unit, which is SI (m, s, Pa, kg/m^3, Pa*s, W/m^2, ...), except for
angles: a bare number other than 0 is refused for an angle, because '180' and '3.14' are both common. The value
is stored as a float in the canonical unit, rounded to 12 significant digits so that '0.25 mm' and
'250 um' normalise (and hash) alike; serialised to JSON/YAML it is written back with its unit.
"""

from __future__ import annotations

import typing
from dataclasses import dataclass
from typing import Annotated, Any

from pydantic import BaseModel, BeforeValidator, PlainSerializer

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


#: Plausible magnitudes (canonical unit) of each kind of quantity: wide enough for any micro-swimmer afms
#: models, and for its table-top analogues, so that a value outside is a typo of a unit or an exponent.
#: A value outside runs, with an `implausible_value` warning (README, "Validity warnings").
PLAUSIBLE_RANGES = {
    "length": (1e-9, 1.0),  # m: 1 nm .. 1 m
    "frequency": (1e-3, 1e10),  # Hz
    "pressure": (1e-3, 1e9),  # Pa
    "modulus": (1.0, 1e12),  # Pa: a soft gel .. diamond
    "intensity": (1e-6, 1e10),  # W/m^2
    "density": (0.1, 3e4),  # kg/m^3: a gas .. osmium
    "viscosity": (1e-6, 1e9),  # Pa s: a gas .. a polymer's Kelvin-Voigt viscosity at low frequency
    "speed": (1e-12, 1e5),  # m/s
    "force": (1e-18, 1.0),  # N
    "torque": (1e-27, 1e-3),  # N m
    "bending stiffness": (1e-30, 1e4),  # N m^2
    "drag coefficient per unit length": (1e-8, 1e10),  # Pa s
    "phase angle": (0.0, 3600.0),  # deg: ten turns
    "angle": (0.0, 6.283185307179586),  # rad: an amplitude
}


@dataclass(frozen=True)
class QuantityInfo:
    """What a quantity field holds (found in its Annotated metadata by `implausible_values`)."""

    kind: str
    unit: str | None
    plausible: tuple[float, float] | None


def quantity(kind: str, unit: str | None, *, gt=None, ge=None, lt=None, le=None, bare_allowed: bool = True,
             plausible: tuple[float, float] | None = None, bounds_reason: str | None = None):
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
    plausible : (low, high), optional
        Plausible magnitudes (default: PLAUSIBLE_RANGES[kind], if any); outside them a case runs with a
        warning (`implausible_values`).
    bounds_reason : str, optional
        Why the bounds are what they are, added to the message of a value outside them.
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
            raise ValueError(f"{message} ({bounds_reason})" if bounds_reason else message)
        return round_significant(magnitude)

    info = QuantityInfo(kind, unit, plausible if plausible is not None else PLAUSIBLE_RANGES.get(kind))
    if unit is None:
        return Annotated[float, BeforeValidator(parse), info]
    return Annotated[
        float,
        BeforeValidator(parse),
        PlainSerializer(lambda v: f"{v!r} {unit}", return_type=str, when_used="json"),
        info,
    ]


def number(*, gt=None, ge=None, lt=None, le=None, plausible: tuple[float, float] | None = None):
    """An Annotated float type for a dimensionless number with bounds and clear messages."""
    return quantity("number", None, gt=gt, ge=ge, lt=lt, le=le, plausible=plausible)


def _quantity_info(field) -> QuantityInfo | None:
    """The QuantityInfo of a pydantic field (its metadata, or inside Optional, Union and Annotated), if any."""
    for meta in field.metadata:
        if isinstance(meta, QuantityInfo):
            return meta
    pending = [field.annotation]
    while pending:
        item = pending.pop()
        for meta in getattr(item, "__metadata__", ()):
            if isinstance(meta, QuantityInfo):
                return meta
        pending.extend(typing.get_args(item))
    return None


def implausible_values(model: BaseModel, path: str = "") -> list[tuple[str, float, QuantityInfo]]:
    """The quantities of a validated case whose magnitude lies outside their plausible range.

    Returns
    -------
    list of (field path, value in the canonical unit, QuantityInfo)
        Zero is never implausible (it means "none" wherever a field allows it).
    """
    found = []
    for name, field in type(model).model_fields.items():
        value = getattr(model, name, None)
        where = f"{path}.{name}" if path else name
        if isinstance(value, BaseModel):
            found += implausible_values(value, where)
        elif isinstance(value, (list, tuple)):
            info = _quantity_info(field)
            for i, item in enumerate(value):
                if isinstance(item, BaseModel):
                    found += implausible_values(item, f"{where}[{i}]")
                elif info is not None and _outside(item, info):
                    found.append((f"{where}[{i}]", float(item), info))
        elif isinstance(value, float):
            info = _quantity_info(field)
            if info is not None and _outside(value, info):
                found.append((where, value, info))
    return found


def _outside(value, info: QuantityInfo) -> bool:
    if info.plausible is None or not isinstance(value, (int, float)) or isinstance(value, bool) or value == 0:
        return False
    low, high = info.plausible
    return not low <= abs(value) <= high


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
#: Largest |angle| (deg): beyond it a double cannot place a direction to 1e-6 deg (its spacing there is 2e-7 deg).
MAX_ANGLE_DEG = 1e9
Phase = quantity("phase angle", "deg", bare_allowed=False, ge=-MAX_ANGLE_DEG, le=MAX_ANGLE_DEG,
                 bounds_reason="beyond it a double cannot place the direction")
