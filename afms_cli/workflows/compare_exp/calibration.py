"""Experiments against the models: calibration, predictions, deviations, Reynolds numbers (Sec 3.9, 5.5).

Nothing here is scaled: the models are beam1d and bar2d, each dimensionless inside its own solver
(afms_cli.models.beam1d.solve, afms_cli.models.bar2d.solve); this module hands them SI cases and compares SI
velocities. The head amplitude of a row without one comes from a straight line through measured
(voltage, amplitude) points (Fig 5-13); the deviation of a model is V_model / V_measured - 1; the
swimming Reynolds number is rho V L / mu with the measured speed (the model's without one) and the
flagellum length L, as beam1d and bar2d compute theirs (Sec 5.5), and the head's oscillation Reynolds
number is rho (2 pi f y0a) (2 R_H) / mu (physics.drag.reynolds_number).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from afms_cli.errors import SolverError
from afms_cli.physics.drag import reynolds_number

#: The summary key of each model's velocity (um/s).
VELOCITY_KEY = {"beam1d": "v_um_s", "bar2d": "V_ave_um_s"}


@dataclass(frozen=True)
class Calibration:
    """y0a = intercept + slope Vpp (Fig 5-13), SI (m, V).

    Attributes
    ----------
    slope : float, m/V
    intercept : float, m (0 through the origin)
    slope_std, intercept_std : float or None
        Standard errors (None when the points determine the line exactly).
    points : int
    r_squared : float or None
    through_origin : bool
    """

    slope: float
    intercept: float
    slope_std: float | None
    intercept_std: float | None
    points: int
    r_squared: float | None
    through_origin: bool

    def amplitude(self, voltage):
        """Head amplitude (m) at a drive voltage (V)."""
        return self.intercept + self.slope * np.asarray(voltage, float)

    def voltage(self, amplitude):
        """Drive voltage (V) that gives a head amplitude (m)."""
        return (np.asarray(amplitude, float) - self.intercept) / self.slope


def fit_calibration(voltage, amplitude, through_origin: bool = False) -> Calibration:
    """Least-squares line of head amplitude against voltage (scipy.stats.linregress; Fig 5-13).

    Parameters
    ----------
    voltage : ndarray, shape (n,), V
    amplitude : ndarray, shape (n,), m
    through_origin : bool
        Fit y0a = b Vpp (n >= 1) instead of y0a = a + b Vpp (n >= 2, distinct voltages).

    Raises
    ------
    ValueError
        Too few points, equal voltages, or a line whose slope is not > 0.
    """
    from scipy import stats

    V, y = np.asarray(voltage, float), np.asarray(amplitude, float)
    n = V.size
    if through_origin:
        if n < 1:
            raise ValueError("a calibration through the origin needs at least one (Vpp, y0a) point")
        slope = float(V @ y / (V @ V))
        dof = n - 1
        std = math.sqrt(float(np.sum((y - slope * V) ** 2)) / dof / float(V @ V)) if dof > 0 else None
        calibration = Calibration(slope, 0.0, std, None, n, None, True)
    else:
        if n < 2 or np.unique(V).size < 2:
            raise ValueError("a linear calibration needs points at two or more voltages (or through_origin: true)")
        fit = stats.linregress(V, y)
        exact = n == 2
        calibration = Calibration(float(fit.slope), float(fit.intercept), None if exact else float(fit.stderr),
                                  None if exact else float(fit.intercept_stderr), n,
                                  None if exact else float(fit.rvalue**2), False)
    if not calibration.slope > 0:
        raise ValueError(f"the calibration's slope is {calibration.slope:.3g} m/V: the amplitude must grow with the voltage")
    return calibration


def relative_deviation(model: float, measured: float | None) -> float | None:
    """V_model / V_measured - 1, or None without a measurement."""
    if measured is None:
        return None
    return model / measured - 1.0


def deviation_statistics(deviations) -> dict:
    """{'max_rel_deviation': max |d|, 'median_rel_deviation': median |d|, 'rows': n} over the given deviations
    (None entries skipped; None values without any)."""
    values = np.abs([d for d in deviations if d is not None])
    if values.size == 0:
        return {"max_rel_deviation": None, "median_rel_deviation": None, "rows": 0}
    return {"max_rel_deviation": float(values.max()), "median_rel_deviation": float(np.median(values)),
            "rows": int(values.size)}


def swimmer_reynolds(case, speed: float, amplitude: float, frequency: float) -> tuple[float, float]:
    """(swimming Re, head oscillation Re) of a beam1d or bar2d case (Sec 5.5).

    Parameters
    ----------
    case : Beam1DCase or Bar2DCase
    speed : float, m/s
        Swimming speed (measured, or the model's).
    amplitude : float, m
        Head amplitude y0a.
    frequency : float, Hz
    """
    fluid, length = case.fluid, case.flagellum.length
    radius = getattr(case.head, "radius", None) or 0.0
    swimming = float(reynolds_number(fluid.density, abs(speed), length, fluid.viscosity))
    # a headless flagellum's driven end: its root width (diameter) stands in for the head
    size = 2.0 * radius if radius > 0 else (getattr(case.flagellum, "width", None) or case.flagellum.root_diameter)
    oscillation = float(reynolds_number(fluid.density, 2.0 * math.pi * frequency * amplitude, size, fluid.viscosity))
    return swimming, oscillation


def model_case_class(command: str):
    """The case model of a model command."""
    if command == "beam1d":
        from afms_cli.models.beam1d.case import Beam1DCase

        return Beam1DCase
    from afms_cli.models.bar2d.case import Bar2DCase

    return Bar2DCase


def predict(command: str, case_json: dict, measured_speed: float | None = None) -> dict:
    """Solve one model case (validated here; run in a worker) -> velocity, amplitude, material, warnings.

    Parameters
    ----------
    command : {'beam1d', 'bar2d'}
    case_json : dict
        The normalised case.
    measured_speed : float, optional, m/s
        The measured velocity the swimming Reynolds number takes (else the model's).

    Returns
    -------
    dict
        V_um_s, y0a_um (the model's head amplitude), E_Pa and loss_factor (its material at the run's
        frequency), Re_swimming and Re_oscillation (`swimmer_reynolds`), warnings [(bound, message)].

    Raises
    ------
    SolverError
        Naming the command and the solver's message.
    """
    from afms_cli.inputs.validation import validate

    case = validate(case_json, model_case_class(command), "")
    if command == "beam1d":
        from afms_cli.models.beam1d.solve import solve_point
    else:
        from afms_cli.models.bar2d.solve import solve_point
    result = solve_point(case)
    summary = result.summary
    velocity = summary[VELOCITY_KEY[command]]
    y0a_um = summary["y0a_um"] if command == "bar2d" else summary["y0a_m"] * 1e6
    if not (math.isfinite(velocity) and math.isfinite(y0a_um)):
        raise SolverError(f"afms {command} gave a non-finite velocity")
    material = case.material
    gamma = material.loss_factor if command == "beam1d" else None
    modulus = material.youngs_modulus
    if command == "bar2d" and modulus is None:  # given as E I: the E the joints use (E I_1 = B at the root)
        from afms_cli.models.bar2d.model import bar_sections, bending_modulus

        modulus = bending_modulus(case, bar_sections(case)[1])
    if gamma is None:  # a viscosity: gamma = 2 pi f eta / E at the run's frequency (Eq 5.1)
        gamma = material.viscosity * 2.0 * math.pi * case.actuation.frequency / modulus
    warnings = [(w.bound, w.message) for w in result.warnings]  # including a master curve's extrapolation
    speed = measured_speed if measured_speed is not None else velocity * 1e-6
    swimming, oscillation = swimmer_reynolds(case, speed, y0a_um * 1e-6, case.actuation.frequency)
    return {"V_um_s": float(velocity), "y0a_um": float(y0a_um), "E_Pa": modulus,
            "loss_factor": gamma, "Re_swimming": swimming, "Re_oscillation": oscillation, "warnings": warnings}
