"""Viscoelastic material of the flagellum, Sec 5.2 (Eq 5.1-5.3): Kelvin-Voigt and time-temperature superposition.

Units: SI throughout (Pa, Hz, Pa s, kg/m^3, m/s, m), temperatures in degrees Celsius (only their
differences enter), frequencies on a log scale as log10 of Hz. The loss factor gamma = tan delta is
dimensionless. A property G (storage modulus E or loss factor gamma) measured at temperature T and
frequency f equals that at the reference temperature T0 and the reduced frequency a_T f (Eq 5.2), with
the shift factor a_T of the WLF equation (Eq 5.3). The master curves G(a_T f, T0) are tabulated on log10
of the reduced frequency and interpolated in log-log (``master_curve_at``).
"""

from __future__ import annotations

import numpy as np
from scipy.interpolate import PchipInterpolator

#: Fewest nodes of a master-curve table (two define the end segments' slopes).
MIN_TABLE_POINTS = 2


def wlf_log_shift(temperature_C, reference_C, C1, C2):
    """Log10 of the WLF shift factor, Eq 5.3: lg a_T = -C1 (T - T0) / (C2 + (T - T0)).

    Parameters
    ----------
    temperature_C : float or ndarray, degC
        Temperature T of the measurement.
    reference_C : float or ndarray, degC
        Reference temperature T0 of the master curve.
    C1 : float or ndarray, dimensionless (decades)
        First WLF constant, > 0 for a physical material.
    C2 : float or ndarray, K
        Second WLF constant, > 0 for a physical material.

    Returns
    -------
    lg_aT : float or ndarray
        log10 a_T, broadcast shape of the inputs; positive below T0 (cold behaves like fast).

    Raises
    ------
    ValueError
        If C2 + (T - T0) <= 0 anywhere (the WLF singularity, T at or below the Vogel temperature).
    """
    dT = np.asarray(temperature_C, float) - np.asarray(reference_C, float)
    denominator = np.asarray(C2, float) + dT
    if np.any(denominator <= 0.0):
        raise ValueError(f"WLF singularity: C2 + (T - T0) <= 0 (smallest value {np.min(denominator):g} K)")
    return -np.asarray(C1, float) * dT / denominator  # Eq 5.3


def reduced_log_frequency(frequency_Hz, temperature_C, reference_C, C1, C2):
    """Log10 of the reduced frequency a_T f at which a measurement at (f, T) lies on the master curve, Eq 5.2.

    Parameters
    ----------
    frequency_Hz : float or ndarray, Hz
        Measurement frequency f, > 0.
    temperature_C : float or ndarray, degC
    reference_C : float, degC
    C1 : float
    C2 : float, K

    Returns
    -------
    log10_reduced : float or ndarray
        log10(a_T f) in log10 Hz, broadcast shape of frequency and temperature.

    Raises
    ------
    ValueError
        If a frequency is not > 0, or at the WLF singularity (see ``wlf_log_shift``).
    """
    frequency_Hz = np.asarray(frequency_Hz, float)
    if np.any(~(frequency_Hz > 0.0)):
        raise ValueError("frequency must be > 0 Hz")
    return np.log10(frequency_Hz) + wlf_log_shift(temperature_C, reference_C, C1, C2)  # Eq 5.2


def kelvin_voigt_viscosity(modulus_Pa, loss_factor, frequency_Hz):
    """Material viscosity of the Kelvin-Voigt model, Eq 5.1: eta = gamma E / (2 pi f).

    Eq 5.1 reads sigma = E eps + gamma E / (2 pi f) d(eps)/dt, so the coefficient of the strain rate is
    the viscosity eta.

    Parameters
    ----------
    modulus_Pa : float or ndarray, Pa
        Storage modulus E.
    loss_factor : float or ndarray, dimensionless
        Loss factor gamma = tan delta.
    frequency_Hz : float or ndarray, Hz
        Excitation frequency f, > 0.

    Returns
    -------
    eta : float or ndarray, Pa s
        Broadcast shape of the inputs.
    """
    return np.asarray(loss_factor) * np.asarray(modulus_Pa) / (2.0 * np.pi * np.asarray(frequency_Hz))  # Eq 5.1


def _check_table(log10_f_table, E_table, loss_table):
    """Validated float copies of a master-curve table (ValueError naming the problem)."""
    x = np.asarray(log10_f_table, float)
    E = np.asarray(E_table, float)
    loss = np.asarray(loss_table, float)
    if x.ndim != 1 or E.shape != x.shape or loss.shape != x.shape:
        raise ValueError(f"master-curve table: log10_f, E and loss factor must be 1-D of one length "
                         f"(got shapes {x.shape}, {E.shape}, {loss.shape})")
    if x.size < MIN_TABLE_POINTS:
        raise ValueError(f"master-curve table: needs at least {MIN_TABLE_POINTS} points (got {x.size})")
    if not (np.all(np.isfinite(x)) and np.all(np.isfinite(E)) and np.all(np.isfinite(loss))):
        raise ValueError("master-curve table: values must be finite")
    if np.any(np.diff(x) <= 0.0):
        raise ValueError("master-curve table: log10_f must be strictly increasing")
    if np.any(E <= 0.0) or np.any(loss <= 0.0):
        raise ValueError("master-curve table: E and loss factor must be > 0")
    return x, E, loss


def _log_log(x_table, log_y_table, x):
    """log10 y at x: monotone cubic (PCHIP) inside the table, the end segments' straight lines outside."""
    inside = PchipInterpolator(x_table, log_y_table, extrapolate=False)
    low_slope = (log_y_table[1] - log_y_table[0]) / (x_table[1] - x_table[0])
    high_slope = (log_y_table[-1] - log_y_table[-2]) / (x_table[-1] - x_table[-2])
    below, above = x < x_table[0], x > x_table[-1]
    result = np.empty_like(x)
    middle = ~(below | above)
    result[middle] = inside(x[middle])
    result[below] = log_y_table[0] + low_slope * (x[below] - x_table[0])
    result[above] = log_y_table[-1] + high_slope * (x[above] - x_table[-1])
    return result


def master_curve_at(log10_f_table, E_table, loss_table, frequency_Hz):
    """Storage modulus and loss factor of a tabulated master curve at given (reduced) frequencies.

    Inside [log10_f_table[0], log10_f_table[-1]] both are monotone cubics (scipy's PchipInterpolator) in
    (log10 f, log10 E) and (log10 f, log10 gamma); outside, straight lines in log-log that continue the
    slope of the end segment (the two table points at that end). Tabulated nodes are reproduced exactly.

    Parameters
    ----------
    log10_f_table : ndarray, shape (m,), log10 Hz
        Reduced frequencies of the table, strictly increasing, m >= 2.
    E_table : ndarray, shape (m,), Pa
        Storage modulus at the nodes, > 0.
    loss_table : ndarray, shape (m,), dimensionless
        Loss factor at the nodes, > 0.
    frequency_Hz : float or ndarray, shape (...), Hz
        Where to evaluate, > 0.

    Returns
    -------
    E : float or ndarray, shape (...), Pa
    loss_factor : float or ndarray, shape (...)
    extrapolated : bool or ndarray of bool, shape (...)
        True where the frequency lies outside the table. A scalar frequency gives floats and a bool.

    Raises
    ------
    ValueError
        For a table that is not as described, or a frequency that is not finite and > 0.
    """
    x_table, E, loss = _check_table(log10_f_table, E_table, loss_table)
    frequency = np.asarray(frequency_Hz, float)
    if np.any(~np.isfinite(frequency)) or np.any(~(frequency > 0.0)):
        raise ValueError("frequency must be finite and > 0 Hz")
    x = np.log10(frequency).reshape(-1)
    log_E = _log_log(x_table, np.log10(E), x)
    log_loss = _log_log(x_table, np.log10(loss), x)
    extrapolated = (x < x_table[0]) | (x > x_table[-1])
    shape = frequency.shape
    E_out, loss_out = (10.0 ** log_E).reshape(shape), (10.0 ** log_loss).reshape(shape)
    flag = extrapolated.reshape(shape)
    if frequency.ndim == 0:
        return float(E_out), float(loss_out), bool(flag)
    return E_out, loss_out, flag
