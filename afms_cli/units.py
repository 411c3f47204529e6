"""Physical quantities in case files: '250 um', '1.94 MHz', '0.02 Pa*s', parsed with pint.

Why pint: it is the maintained standard for units in scientific Python, parses compound units
('um/(Pa*s)', 'W/cm^2', 'kg/m^3') and knows their dimensions, so a case that gives a length in MHz is
refused with the dimension named. Its unit registry costs ~0.3 s to build; it is built on first use
(never on import) and kept for the process.
"""

from __future__ import annotations

import functools
import math

#: Significant digits kept when a quantity is normalised: '0.25 mm' and '250 um' must hash alike.
NORMALISED_DIGITS = 12


@functools.lru_cache(maxsize=1)
def unit_registry():
    """The process's pint registry (built on first call)."""
    import pint

    try:
        registry = pint.UnitRegistry(cache_folder=":auto:")
    except Exception:  # an unwritable cache folder must not stop a run
        registry = pint.UnitRegistry()
    return registry


def round_significant(value: float, digits: int = NORMALISED_DIGITS) -> float:
    """value rounded to `digits` significant digits (0 and non-finite values unchanged)."""
    if value == 0.0 or not math.isfinite(value):
        return value
    return float(f"{value:.{digits}g}")


def to_unit(text: str, unit: str, kind: str) -> float:
    """Magnitude of the quantity `text` in `unit`.

    Parameters
    ----------
    text : str
        A number and a unit, e.g. '250 um'.
    unit : str
        Target unit, e.g. 'm'.
    kind : str
        Name of the dimension for messages, e.g. 'length'.

    Raises
    ------
    ValueError
        With a message naming what was expected and what was found.
    """
    import pint

    registry = unit_registry()
    try:
        quantity = registry.Quantity(text)
    except (pint.errors.UndefinedUnitError, pint.errors.DefinitionSyntaxError) as error:
        raise ValueError(f"cannot read {text!r} as a quantity ({error}); write e.g. '{_example(unit)}'") from None
    except Exception:
        raise ValueError(f"cannot read {text!r} as a quantity; write e.g. '{_example(unit)}'") from None
    target = registry.Quantity(1.0, unit)
    if not isinstance(quantity, registry.Quantity):  # a bare number written as a string
        quantity = registry.Quantity(float(quantity), "dimensionless")
    if quantity.dimensionality != target.dimensionality:
        found = _describe_dimension(registry, quantity)
        raise ValueError(f"expected a {kind} (e.g. '{_example(unit)}'), got {text!r}, which is {found}")
    return float(quantity.to(unit).magnitude)


def _example(unit: str) -> str:
    return f"1 {unit}"


def _describe_dimension(registry, quantity) -> str:
    names = {
        "[length]": "a length",
        "1 / [time]": "a frequency",
        "[time]": "a time",
        "[mass] / [length] / [time] ** 2": "a pressure or modulus",
        "[mass] / [length] ** 3": "a density",
        "[mass] / [length] / [time]": "a viscosity",
        "[mass] / [time] ** 3": "an intensity",
        "[length] / [time]": "a speed",
        "dimensionless": "dimensionless",
    }
    key = str(quantity.dimensionality)
    return names.get(key, f"of dimension {key}")
