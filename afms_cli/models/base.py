"""What every solver returns for one case point, and the validity warnings it raises."""

from __future__ import annotations

import contextlib
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from afms_cli.errors import SolverError

from afms_cli.physics.acoustics import pressure_from_intensity


@dataclass(frozen=True)
class ValidityWarning:
    """A case that runs outside a model's stated validity.

    Attributes
    ----------
    bound : str
        Short name of the bound, e.g. 'rft_slenderness'.
    message : str
        One sentence naming the quantity, its value and the bound.
    """

    bound: str
    message: str

    def as_dict(self) -> dict[str, str]:
        return {"bound": self.bound, "message": self.message}


@dataclass
class PointResult:
    """Result of one case point.

    Attributes
    ----------
    summary : dict
        Headline figures, JSON-serialisable (lists allowed, e.g. peaks).
    tables : dict of str -> dict of str -> ndarray
        Named tables, each a mapping of column name to a 1D array (equal lengths).
    warnings : list of ValidityWarning
    """

    summary: dict[str, Any]
    tables: dict[str, dict[str, Any]] = field(default_factory=dict)
    warnings: list[ValidityWarning] = field(default_factory=list)


def acoustic_pressure(actuation, fluid) -> float:
    """Pressure amplitude in Pa of a case's drive: given, or from its intensity (Eq 3.1)."""
    if actuation.pressure is not None:
        return actuation.pressure
    return float(pressure_from_intensity(actuation.intensity, fluid.density, fluid.sound_speed))


def plausibility_warnings(case) -> list[ValidityWarning]:
    """One `implausible_value` warning naming every quantity of a case outside its plausible range.

    The ranges (cases.quantities.PLAUSIBLE_RANGES) are orders of magnitude wide: a value outside them is
    almost always a unit or an exponent written wrong, but it is not impossible, so the case runs.
    """
    from afms_cli.schema.quantities import implausible_values

    found = implausible_values(case)
    if not found:
        return []
    parts = []
    for path, value, info in found:
        unit = f" {info.unit}" if info.unit else ""
        low, high = info.plausible
        parts.append(f"{path} = {value:.4g}{unit} (plausible {info.kind}: {low:.3g}-{high:.3g}{unit})")
    return [ValidityWarning("implausible_value", "; ".join(parts) + ": check the value and its unit")]


#: Numerical failures inside a solver that become a SolverError naming the case.
NUMERICAL_FAILURES = (np.linalg.LinAlgError, FloatingPointError, OverflowError, ValueError, ZeroDivisionError)


@contextlib.contextmanager
def naming_the_case(command: str, description: str, case=None):
    """Re-raise a solver's failures as one SolverError that ends with the case's parameters.

    Inside it, numpy's overflow, invalid operation and division by zero raise FloatingPointError
    instead of warning (and of carrying inf or NaN into a result), so they fail the same way. With
    `case`, a failure also names the case's implausible values (`plausibility_warnings`), the usual cause.

    Parameters
    ----------
    command : str
        'beam1d', 'bar2d', ...
    description : str
        One line of the case's parameters (each solver's `describe`).
    case : validated case, optional
    """
    try:
        with np.errstate(over="raise", invalid="raise", divide="raise", under="ignore"):  # overflow is a failure
            yield
    except SolverError as error:
        raise SolverError(f"{error} [{description}]{_implausible(case)}") from error
    except NUMERICAL_FAILURES as error:
        raise SolverError(f"{command} failed ({type(error).__name__}: {error}) [{description}]{_implausible(case)}") from error


def _implausible(case) -> str:
    if case is None:
        return ""
    found = plausibility_warnings(case)
    return f"; implausible input: {found[0].message}" if found else ""


def headline(result: dict, keys: tuple[str, ...], hidden: tuple[str, ...] = ()) -> list[str]:
    """The line `afms <model>` prints under its first: `key = value` for each of `keys` the result has.

    Parameters
    ----------
    result : dict
        A run's summary 'result'.
    keys : tuple of str
        The registry entry's shown_keys, in order.
    hidden : tuple of str
        Keys not shown for this result (e.g. a tethered swimmer's velocity).
    """
    shown = [f"{key} = {result[key]:.6g}" for key in keys if isinstance(result.get(key), (int, float)) and key not in hidden]
    return ["  " + ", ".join(shown)] if shown else []
