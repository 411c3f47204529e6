"""The sections of case files that several models share: fluid, head, actuation, frequency bands.

Every section refuses unknown keys (extra='forbid'). Quantities carry units (see quantities.py).
A validated case is immutable; `model_dump(mode='json')` is its normalised form, written to
`case.yaml` and hashed for the run store.
"""

from __future__ import annotations

from typing import Annotated, Any, Literal, Union

from pydantic import Discriminator, Field, Tag, field_validator, model_validator

from afms_cli.schema.presets import HEAD_RESPONSE_PRESETS
from afms_cli.schema.quantities import (
    AngleAmplitude,
    Density,
    Frequency,
    HeaveCoefficient,
    Intensity,
    LengthOrZero,
    PitchCoefficient,
    Phase,
    Pressure,
    Speed,
    Viscosity,
)
from afms_cli.schema.section import Section

#: Most frequencies in a band.
MAX_BAND_POINTS = 2_000_001


class Fluid(Section):
    """The surrounding fluid (Sec 3.2, 3.6)."""

    viscosity: Viscosity = Field(title="dynamic viscosity mu")
    density: Density = Field(1000.0, title="density rho_0 (default 1000 kg/m^3, Sec 3.2)")
    sound_speed: Speed = Field(1500.0, title="speed of sound c_0 (default 1500 m/s, Sec 3.2)")


class Head(Section):
    """The head, a sphere of radius R_H for its drag (Eq 3.27); radius 0 is a headless flagellum."""

    radius: LengthOrZero = Field(title="head radius R_H (the larger radius r1 of a droplet head)")


class Band(Section):
    """A frequency band for a frequency response."""

    start: Frequency
    stop: Frequency
    points: int = Field(2001, ge=2, le=MAX_BAND_POINTS)
    spacing: Literal["linear", "log"] = "linear"

    @model_validator(mode="after")
    def _ordered(self):
        if not self.stop > self.start:
            raise ValueError(f"stop ({self.stop:g} Hz) must be above start ({self.start:g} Hz)")
        return self


class HeadCoefficients(Section):
    """Head motion from the acoustic pressure, Eq 3.2: y0a = K_u p / f, theta0a = K_theta p / f."""

    K_u: HeaveCoefficient = Field(title="heave coefficient K_u")
    K_theta: PitchCoefficient = Field(title="pitch coefficient K_theta")
    phi_h: Phase = Field(title="phase of pitch against heave phi_h")
    preset: str | None = Field(None, title="the Table 3-1 row these values come from")


class PrescribedHeadMotion(Section):
    """Head amplitudes given directly (Eq 3.18): y0 = y0a sin wt, theta0 = theta0a sin(wt + phi_h)."""

    y0a: LengthOrZero = Field(title="heave amplitude y0a")
    theta0a: AngleAmplitude = Field(0.0, title="pitch amplitude theta0a")
    phi_h: Phase = Field(180.0, title="phase of pitch against heave phi_h")


def _head_motion_kind(value: Any) -> str:
    """Which form a head_motion is in (a preset name has already been expanded to coefficients)."""
    if isinstance(value, dict):
        return "prescribed" if ("y0a" in value or "theta0a" in value) else "coefficients"
    if isinstance(value, PrescribedHeadMotion):
        return "prescribed"
    return "coefficients"


def _expand_preset(value: Any) -> Any:
    if isinstance(value, str):
        if value not in HEAD_RESPONSE_PRESETS:
            names = ", ".join(HEAD_RESPONSE_PRESETS)
            raise ValueError(f"unknown head-response preset {value!r}; known: {names}")
        K_u, K_theta, phi_h, _ = HEAD_RESPONSE_PRESETS[value]
        return HeadCoefficients(K_u=K_u, K_theta=K_theta, phi_h=f"{phi_h} deg", preset=value)
    return value


HeadMotion = Annotated[
    Union[
        Annotated[HeadCoefficients, Tag("coefficients")],
        Annotated[PrescribedHeadMotion, Tag("prescribed")],
    ],
    Discriminator(_head_motion_kind),
]


class Actuation(Section):
    """The drive: one frequency or a band; the head's motion from pressure, or prescribed."""

    frequency: Frequency | None = Field(None, title="actuation frequency f")
    band: Band | None = Field(None, title="frequency band for a frequency response")
    pressure: Pressure | None = Field(None, title="acoustic pressure amplitude p")
    intensity: Intensity | None = Field(None, title="acoustic intensity I (Eq 3.1 gives p)")
    head_motion: HeadMotion = Field(title="Table 3-1 preset name, {K_u, K_theta, phi_h} or {y0a, theta0a, phi_h}")

    @field_validator("head_motion", mode="before")
    @classmethod
    def _preset(cls, value):
        return _expand_preset(value)

    @model_validator(mode="after")
    def _consistent(self):
        if (self.frequency is None) == (self.band is None):
            raise ValueError("give exactly one of 'frequency' and 'band'")
        driven = isinstance(self.head_motion, HeadCoefficients)
        if driven and (self.pressure is None) == (self.intensity is None):
            raise ValueError("head_motion from K_u, K_theta needs exactly one of 'pressure' and 'intensity'")
        if not driven and (self.pressure is not None or self.intensity is not None):
            raise ValueError("head_motion prescribes y0a; 'pressure'/'intensity' would be unused: remove them")
        return self


