"""Materials from DMA master curves in case files: `material: {from: master.yaml, at: actuation}` (Sec 5.2, 5.4).

A master-curve file (what `afms compare-exp` writes as master.yaml after a materials fit) is

    afms: master-curve
    name: phrozen
    reference_temperature_C: 25
    C1: 40.0
    C2: 290.0
    C1_std: ..., C2_std: ...
    log10_f_Hz: [...]       # reduced frequency at the reference temperature, strictly increasing
    E_Pa: [...]             # storage modulus on the master curve (after the IET anchor, if any)
    loss_factor: [...]      # gamma = tan delta (Eq 5.1)
    iet: {modulus_Pa: 1e8, frequency_Hz: ..., factor: ...}
    source: ...

Loading a beam1d or bar2d case replaces the reference with the curve itself (`resolve_material`), so
the run key covers the curve's content, not the file's name. The case's E and damping are then taken
from the curve at `at`: the case's own actuation frequency (`actuation`, the default) or a given
frequency. beam1d gets E and the loss factor gamma; bar2d gets E and the Kelvin-Voigt viscosity
eta = gamma E / (2 pi f) (Eq 5.1). The curve is interpolated (monotone cubic in log-log) inside the
shifted data's range and continued as a straight line in log-log beyond it; a run outside raises a
`material_extrapolated` warning (`master_warnings`). The normalised case keeps the curve and `at`, not
the values derived from it, so a sweep over frequency re-derives them at every point.
"""

from __future__ import annotations

import math
import re
from typing import Any, Literal

from pydantic import Field, model_serializer, model_validator

from afms_cli.schema.section import Section
from afms_cli.schema.quantities import Frequency, number

#: The first key of a master-curve file.
MASTER_FILE_TAG = "master-curve"
#: Keys a `material: {from: ...}` reference may carry beside `from` (the rest comes from the curve).
REFERENCE_KEYS = ("from", "at", "density")
#: Keys the curve provides, so a reference must not give them.
DERIVED_KEYS = ("youngs_modulus", "loss_factor", "viscosity")
#: Relative difference allowed between a derived value written in a case and the curve's (normalised
#: values are rounded to 12 significant digits).
DERIVED_RTOL = 1e-9
#: A temperature: a number with C, degC, °C or K (a bare number is in degrees Celsius).
_TEMPERATURE = re.compile(r"^\s*([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)\s*(°C|degC|C|K)?\s*$")
#: 0 degC in kelvin.
KELVIN_OFFSET = 273.15


def temperature_C(value: Any, where: str = "temperature") -> float:
    """A temperature in degrees Celsius from '25 C', '25 degC', '298.15 K' or a bare number (Celsius).

    Raises
    ------
    ValueError
        Naming `where` and what was expected.
    """
    if isinstance(value, bool):
        raise ValueError(f"{where}: expected a temperature such as '25 C', got {value!r}")
    if isinstance(value, (int, float)):
        celsius = float(value)
    else:
        match = _TEMPERATURE.match(str(value))
        if not match:
            raise ValueError(f"{where}: cannot read {value!r} as a temperature (write e.g. '25 C' or '298.15 K')")
        celsius = float(match.group(1)) - (KELVIN_OFFSET if match.group(2) == "K" else 0.0)
    if not math.isfinite(celsius) or celsius < -KELVIN_OFFSET:
        raise ValueError(f"{where}: {value!r} is below absolute zero or not finite")
    return celsius


class IetAnchor(Section):
    """The impulse-excitation modulus that anchored the master curve's E (Sec 5.4)."""

    modulus_Pa: number(gt=0.0) = Field(title="IET modulus")
    frequency_Hz: number(gt=0.0) = Field(title="the reduced frequency it was matched at")
    factor: number(gt=0.0) = Field(title="the factor applied to the DMA storage modulus")


class MasterCurve(Section):
    """A material's master curves at its reference temperature (Sec 5.2, Eq 5.2-5.3)."""

    name: str | None = Field(None, title="the material")
    reference_temperature_C: float = Field(title="T0 of Eq 5.3, degrees Celsius")
    C1: number(gt=0.0) = Field(title="WLF constant C1 (Eq 5.3)")
    C2: number(gt=0.0) = Field(title="WLF constant C2 (Eq 5.3), K")
    C1_std: number(ge=0.0) | None = Field(None, title="standard error of C1")
    C2_std: number(ge=0.0) | None = Field(None, title="standard error of C2")
    log10_f_Hz: list[number()] = Field(min_length=2, title="log10 of the reduced frequency, increasing")
    E_Pa: list[number(gt=0.0)] = Field(min_length=2, title="storage modulus E on the master curve")
    loss_factor: list[number(gt=0.0)] = Field(min_length=2, title="loss factor gamma = tan delta")
    iet: IetAnchor | None = Field(None, title="the IET anchor of E, if any")
    residual_rms: dict[str, number(ge=0.0)] | None = Field(None, title="collapse residual, decades of log10")
    fit_on: list[Literal["storage", "loss"]] | None = Field(None, title="the curves C1 and C2 were fitted on")
    source: str | None = Field(None, title="where the curve came from")

    @model_validator(mode="after")
    def _table(self):
        n = len(self.log10_f_Hz)
        if len(self.E_Pa) != n or len(self.loss_factor) != n:
            raise ValueError(f"log10_f_Hz, E_Pa and loss_factor need equal lengths (got {n}, {len(self.E_Pa)}, "
                             f"{len(self.loss_factor)})")
        if any(b <= a for a, b in zip(self.log10_f_Hz, self.log10_f_Hz[1:])):
            raise ValueError("log10_f_Hz must increase strictly")
        return self

    @property
    def frequency_range_Hz(self) -> tuple[float, float]:
        """The reduced frequencies the curve covers (its data), Hz."""
        return 10.0 ** self.log10_f_Hz[0], 10.0 ** self.log10_f_Hz[-1]

    def at(self, frequency_Hz: float) -> tuple[float, float, bool]:
        """(E in Pa, loss factor gamma, extrapolated) at one frequency (physics.viscoelastic.master_curve_at)."""
        import numpy as np

        from afms_cli.physics.viscoelastic import master_curve_at

        E, gamma, outside = master_curve_at(np.asarray(self.log10_f_Hz), np.asarray(self.E_Pa),
                                            np.asarray(self.loss_factor), float(frequency_Hz))
        return float(E), float(gamma), bool(outside)


MaterialFrequency = Literal["actuation"] | Frequency


class MasterSource(Section):
    """Fields a material section carries when its E and damping come from a master curve."""

    master: MasterCurve | None = Field(None, title="master curve (written by afms from material.from)")
    at: MaterialFrequency | None = Field(None, title="where on the curve: 'actuation' (the case's frequency) or a frequency")

    @model_serializer(mode="wrap")
    def _without_derived(self, handler):
        """The normalised form keeps the curve and `at`, not what is derived from them."""
        data = handler(self)
        if self.master is not None and isinstance(data, dict):
            for key in DERIVED_KEYS:
                data.pop(key, None)
        return data


class RederivesMaterial:
    """Mixin of the case models whose material may come from a master curve (Beam1DCase, Bar2DCase).

    The case is built with E and the damping derived at its frequency (`validated_with_master_values`, in
    the case's wrap validator); a `model_copy(update=...)` would keep them though the update may change
    the frequency, so a copy of a master-curve case is validated again from its normalised form (which
    re-derives them).
    """

    def model_copy(self, *, update=None, deep: bool = False):
        """pydantic's model_copy; a master-curve case with an update is validated again (class docstring)."""
        copied = super().model_copy(update=update, deep=deep)
        if update and getattr(self.material, "master", None) is not None:
            return type(self).model_validate(copied.model_dump(mode="json", exclude_none=True))
        return copied


def validated_with_master_values(case, handler, fields: tuple[str, ...]):
    """A case built with its master-curve material's `fields` derived at its frequency, for a wrap validator.

    Used as `@model_validator(mode="wrap")` of a case model whose material may come from a master curve:
    the validated case carries E and the damping (what the solver reads), and no validated case is ever
    changed afterwards (the case models are frozen).

    Parameters
    ----------
    case : pydantic model
        The case validated as given (the wrap validator's `handler(data)`), with `material` and `actuation`.
    handler : callable
        The wrap validator's handler: builds the case again from its fields, the material replaced.
    fields : tuple of str
        Of youngs_modulus, loss_factor, viscosity: what the model takes from the curve (with_master_values).

    Returns
    -------
    The case itself when its material has no master curve; else the case built again from the fields it
    was given (the same objects), its material with the derived values.

    Raises
    ------
    ValueError
        From with_master_values: a value given that is not the curve's, or no frequency to evaluate at.
    """
    material = getattr(case, "material", None)
    if material is None or material.master is None:
        return case
    derived = with_master_values(material, case.actuation.frequency, fields)
    return handler({name: getattr(case, name) for name in case.model_fields_set} | {"material": derived})


def evaluation_frequency(material, actuation_frequency: float | None, where: str = "material.at") -> float:
    """The frequency (Hz) a master-curve material is evaluated at; ValueError if there is none."""
    at = material.at if material.at is not None else "actuation"
    if at != "actuation":
        return float(at)
    if actuation_frequency is None:
        raise ValueError(f"{where}: 'actuation' needs a single actuation.frequency (a band has none); "
                         "give the frequency, e.g. at: 4600 Hz")
    return float(actuation_frequency)


def derived_properties(material, actuation_frequency: float | None) -> dict[str, float]:
    """E (Pa), the loss factor gamma, the Kelvin-Voigt viscosity eta (Pa s, Eq 5.1) and the frequency (Hz)
    of a master-curve material, with `extrapolated` (1.0 / 0.0)."""
    from afms_cli.physics.viscoelastic import kelvin_voigt_viscosity

    frequency = evaluation_frequency(material, actuation_frequency)
    E, gamma, outside = material.master.at(frequency)
    eta = float(kelvin_voigt_viscosity(E, gamma, frequency))  # Eq 5.1
    return {"youngs_modulus": E, "loss_factor": gamma, "viscosity": eta, "frequency": frequency,
            "extrapolated": float(outside)}


def with_master_values(material, actuation_frequency: float | None, fields: tuple[str, ...]):
    """The material with `fields` (of youngs_modulus, loss_factor, viscosity) taken from its master curve.

    A value already present must equal the curve's (a normalised case read back); another raises ValueError.
    """
    from afms_cli.units import round_significant

    values = derived_properties(material, actuation_frequency)
    update = {}
    for name in fields:
        value = round_significant(values[name])
        given = getattr(material, name)
        if given is not None and not math.isclose(given, value, rel_tol=DERIVED_RTOL):
            raise ValueError(f"material.{name}: {given:g} is given, but the master curve gives {value:g} at "
                             f"{values['frequency']:g} Hz; remove it (the curve provides it)")
        update[name] = value
    return material.model_copy(update=update)


def master_warnings(material, actuation_frequency: float | None) -> list[tuple[str, str]]:
    """(bound, message) pairs for a master-curve material evaluated outside its data."""
    if getattr(material, "master", None) is None:
        return []
    frequency = evaluation_frequency(material, actuation_frequency)
    _, _, outside = material.master.at(frequency)
    if not outside:
        return []
    low, high = material.master.frequency_range_Hz
    name = material.master.name or "the material"
    return [("material_extrapolated", f"material: {name}'s master curve covers {low:.3g}-{high:.3g} Hz; E and the loss "
             f"factor at {frequency:g} Hz are extrapolated (a straight line in log-log)")]


