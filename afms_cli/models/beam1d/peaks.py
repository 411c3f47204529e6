"""Locating the peaks of a frequency response precisely, independently of the user's grid.

Resonance peaks of a flagellum at MHz are a few kHz wide (FWHM 0.011 MHz at 2.93 MHz for the
thesis's optimised swimmer, narrower without damping); a grid can step over them. Candidates come
from two places: the grid's local maxima, and every natural frequency in the band, around which the
response is sampled on offsets spaced geometrically from 1e-8 f_n to the distance to the neighbouring
natural frequencies. Each candidate is refined with scipy's bounded Brent search and each half-maximum
crossing with scipy's brentq.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np
from scipy.optimize import brentq, minimize_scalar

#: Smallest relative offset from a natural frequency that is sampled.
SMALLEST_OFFSET = 1e-8
#: Geometric offsets sampled on each side of a natural frequency.
OFFSETS_PER_SIDE = 48
#: Relative tolerance of the peak frequency.
PEAK_XTOL = 1e-10
#: Relative tolerance of the half-maximum frequencies.
HALF_XTOL = 1e-10
#: Peaks closer than this (relative) are the same peak.
SAME_PEAK = 1e-7
#: Grid maxima below this fraction of the largest response, and not at a resonance, are not reported.
MINOR_PEAK_FRACTION = 1e-2


@dataclass(frozen=True)
class Peak:
    """A located peak of a response v(f).

    Attributes
    ----------
    frequency : float, Hz
    value : float
        Response at the peak (same unit as the evaluated response).
    fwhm : float or None, Hz
        Full width at half maximum; None when a neighbouring peak or the band edge comes first.
    mode : int or None
        1-based index of the nearest natural frequency, if the peak lies within half the gap to it.
    """

    frequency: float
    value: float
    fwhm: float | None
    mode: int | None


def locate_peaks(evaluate: Callable[[np.ndarray], np.ndarray], grid: np.ndarray, values: np.ndarray,
                 natural: np.ndarray) -> list[Peak]:
    """All peaks of v(f) on [grid[0], grid[-1]], located to PEAK_XTOL.

    Parameters
    ----------
    evaluate : callable
        v(f) for an array of frequencies (Hz), vectorised.
    grid : ndarray, shape (m,)
        Increasing frequencies of the band, Hz.
    values : ndarray, shape (m,)
        v on the grid.
    natural : ndarray, shape (k,)
        Natural frequencies, Hz (may extend beyond the band).

    Returns
    -------
    list of Peak, increasing frequency.
    """
    low, high = float(grid[0]), float(grid[-1])
    natural = np.sort(np.asarray(natural, float))
    brackets: list[tuple[float, float, float]] = []  # (left, best, right)
    interior = np.flatnonzero((values[1:-1] > values[:-2]) & (values[1:-1] >= values[2:])) + 1
    for i in interior:
        brackets.append((grid[i - 1], grid[i], grid[i + 1]))
    for n, f_n in enumerate(natural):
        if not low < f_n < high:
            continue
        gap_left = f_n - natural[n - 1] if n > 0 else f_n - low
        gap_right = natural[n + 1] - f_n if n + 1 < natural.size else high - f_n
        reach = 0.5 * min(gap_left, gap_right) / f_n
        offsets = np.geomspace(SMALLEST_OFFSET, max(reach, 10 * SMALLEST_OFFSET), OFFSETS_PER_SIDE)
        samples = np.concatenate([f_n * (1 - offsets[::-1]), [f_n], f_n * (1 + offsets)])
        samples = samples[(samples > low) & (samples < high)]
        if samples.size < 3:
            continue
        response = evaluate(samples)
        k = int(np.argmax(response))
        if 0 < k < samples.size - 1:
            brackets.append((samples[k - 1], samples[k], samples[k + 1]))

    located: list[tuple[float, float]] = []
    for left, best, right in brackets:
        result = minimize_scalar(lambda f: -float(evaluate(np.array([f]))[0]), bounds=(left, right),
                                 method="bounded", options={"xatol": PEAK_XTOL * best})
        f_peak, v_peak = float(result.x), -float(result.fun)
        best_value = float(evaluate(np.array([best]))[0])
        if best_value > v_peak:  # Brent never does worse than its best sample
            f_peak, v_peak = float(best), best_value
        located.append((f_peak, v_peak))
    located.sort()
    merged: list[tuple[float, float]] = []
    for f_peak, v_peak in located:
        if merged and abs(f_peak - merged[-1][0]) <= SAME_PEAK * f_peak:
            if v_peak > merged[-1][1]:
                merged[-1] = (f_peak, v_peak)
            continue
        merged.append((f_peak, v_peak))

    v_max = max([v for _, v in merged] + [float(np.max(values))])
    peaks = []
    for f_peak, v_peak in merged:
        if v_peak <= 0:
            continue
        mode = _nearest_mode(f_peak, natural)
        if mode is None and v_peak < MINOR_PEAK_FRACTION * v_max:
            continue
        peaks.append(Peak(f_peak, v_peak, _fwhm(evaluate, f_peak, v_peak, low, high), mode))
    return peaks


def _nearest_mode(frequency: float, natural: np.ndarray) -> int | None:
    if natural.size == 0:
        return None
    n = int(np.argmin(np.abs(natural - frequency)))
    gaps = np.diff(natural)
    half_gap = 0.5 * min(gaps[n - 1] if n > 0 else np.inf, gaps[n] if n < gaps.size else np.inf)
    if not np.isfinite(half_gap):
        half_gap = 0.5 * natural[0]
    return n + 1 if abs(frequency - natural[n]) <= half_gap else None


def _half_crossing(evaluate, f_peak: float, v_peak: float, edge: float, direction: int) -> float | None:
    """Frequency on one side where v falls to v_peak / 2, or None if a higher value or the edge comes first."""
    half = 0.5 * v_peak
    span = abs(edge - f_peak)
    if span <= 0:
        return None
    offsets = np.geomspace(SMALLEST_OFFSET * f_peak, span, 4 * OFFSETS_PER_SIDE)
    samples = f_peak + direction * offsets
    response = evaluate(samples)
    above = np.flatnonzero(response > v_peak * (1 + 1e-9))
    below = np.flatnonzero(response < half)
    if below.size == 0 or (above.size and above[0] < below[0]):
        return None
    k = below[0]
    inner = f_peak if k == 0 else samples[k - 1]
    return brentq(lambda f: float(evaluate(np.array([f]))[0]) - half, min(inner, samples[k]), max(inner, samples[k]),
                  xtol=HALF_XTOL * f_peak)


def _fwhm(evaluate, f_peak: float, v_peak: float, low: float, high: float) -> float | None:
    left = _half_crossing(evaluate, f_peak, v_peak, low, -1)
    right = _half_crossing(evaluate, f_peak, v_peak, high, +1)
    if left is None or right is None:
        return None
    return right - left
