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


#: Numerical failures inside a solver that become a SolverError naming the case.
NUMERICAL_FAILURES = (np.linalg.LinAlgError, FloatingPointError, ValueError, ZeroDivisionError)


@contextlib.contextmanager
def naming_the_case(command: str, description: str):
    """Re-raise a solver's failures as one SolverError that ends with the case's parameters.

    Parameters
    ----------
    command : str
        'beam1d', 'bar2d', ...
    description : str
        One line of the case's parameters (each solver's `describe`).
    """
    try:
        yield
    except SolverError as error:
        raise SolverError(f"{error} [{description}]") from error
    except NUMERICAL_FAILURES as error:
        raise SolverError(f"{command} failed ({type(error).__name__}: {error}) [{description}]") from error
