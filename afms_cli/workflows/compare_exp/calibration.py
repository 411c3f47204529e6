"""The pure regressions and figures of a comparison with experiments: calibration, deviations, Reynolds numbers
(Sec 3.9, 5.5). Nothing here reads a file or solves a model (workflows.compare_exp.predict does).

Owns Calibration and fit_calibration (the head amplitude of a row without one comes from a straight line
through measured (voltage, amplitude) points, Fig 5-13), relative_deviation (a model's deviation is
V_model / V_measured - 1), deviation_statistics, and swimmer_reynolds: the swimming Reynolds number is
rho V L / mu with the measured speed (the model's without one) and the flagellum length L, as beam1d and
bar2d compute theirs (Sec 5.5), and the head's oscillation Reynolds number is rho (2 pi f y0a) (2 R_H) / mu
(physics.drag.reynolds_number). All in SI.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from afms_cli.physics.drag import reynolds_number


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
    """V_model / V_measured - 1, or None without a measurement.

    Parameters
    ----------
    model : float
        The model's velocity.
    measured : float or None
        The measured velocity, in the same unit.

    Returns
    -------
    float or None
    """
    if measured is None:
        return None
    return model / measured - 1.0


def deviation_statistics(deviations) -> dict:
    """The largest and median |deviation| over the given deviations.

    Parameters
    ----------
    deviations : iterable of float or None
        None entries (rows without a measurement) are skipped.

    Returns
    -------
    dict
        {'max_rel_deviation': max |d|, 'median_rel_deviation': median |d|, 'rows': n}; None values (and
        rows 0) without any deviation.
    """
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

    Returns
    -------
    swimming, oscillation : float
        The swimming and head oscillation Reynolds numbers.
    """
    fluid, length = case.fluid, case.flagellum.length
    radius = getattr(case.head, "radius", None) or 0.0
    swimming = float(reynolds_number(fluid.density, abs(speed), length, fluid.viscosity))
    # a headless flagellum's driven end: its root width (diameter) stands in for the head
    size = 2.0 * radius if radius > 0 else (getattr(case.flagellum, "width", None) or case.flagellum.root_diameter)
    oscillation = float(reynolds_number(fluid.density, 2.0 * math.pi * frequency * amplitude, size, fluid.viscosity))
    return swimming, oscillation
