"""First-harmonic analysis of one period of a sampled signal (Sec 4.5's head amplitude y0a and force F_a).

Pure functions on arrays, in whatever units the samples carry. Times are in periods (t~ = f t), so the
first harmonic is cos(2 pi t~) and sin(2 pi t~). A period's samples are uniform and include both ends;
before the harmonic is taken, the period's drift (the straight line through its two ends) is removed, so
a swimmer that moves on while it oscillates is measured by its oscillation alone.
"""

from __future__ import annotations

import math

import numpy as np


def first_harmonic(signal: np.ndarray, t: np.ndarray) -> float:
    """Amplitude of the first harmonic of one period of uniform samples, after removing the period's drift.

    Parameters
    ----------
    signal : ndarray, shape (S+1,)
        The samples over one period, both ends included (any unit).
    t : ndarray, shape (S+1,)
        Their times in periods, uniform, spanning one period.

    Returns
    -------
    float
        sqrt(a^2 + b^2) of the drift-free signal's a cos(2 pi t) + b sin(2 pi t), in the signal's unit.
    """
    return float(math.hypot(*_harmonic_parts(signal, t)))


def _harmonic_parts(signal: np.ndarray, t: np.ndarray) -> tuple[float, float]:
    """Cosine and sine coefficients of the drift-free first harmonic (see first_harmonic)."""
    detrended = signal - (signal[0] + (signal[-1] - signal[0]) * (t - t[0]) / (t[-1] - t[0]))
    values, times = detrended[:-1], t[:-1]
    return 2.0 * np.mean(values * np.cos(2 * np.pi * times)), 2.0 * np.mean(values * np.sin(2 * np.pi * times))


def oscillation_amplitude(points: np.ndarray, t: np.ndarray) -> float:
    """Semi-major axis of the first-harmonic ellipse of a 2D motion over one period (drift removed).

    The harmonic part is a cos(2 pi t) + b sin(2 pi t) with a, b in R^2; its largest excursion is the
    square root of the largest eigenvalue of a a^T + b b^T. For a motion along one line this is that
    line's first-harmonic amplitude (first_harmonic), whatever the line's direction.

    Parameters
    ----------
    points : ndarray, shape (S+1, 2)
        Positions over one period, both ends included (any length unit).
    t : ndarray, shape (S+1,)
        Their times in periods, uniform, spanning one period.

    Returns
    -------
    float
        The semi-major axis, in the unit of `points`.
    """
    (ax, bx), (ay, by) = _harmonic_parts(points[:, 0], t), _harmonic_parts(points[:, 1], t)
    a, b = np.array([ax, ay]), np.array([bx, by])
    return float(math.sqrt(max(np.linalg.eigvalsh(np.outer(a, a) + np.outer(b, b))[-1], 0.0)))
