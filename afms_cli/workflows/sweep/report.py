"""Reductions of a finished sweep table named by its `report` entries (numbers for the summary).

* maximum: for each value of `x` (and of `lines`, if given), the largest `value` over the other axes;
  with `fit: power_law`, the least-squares line log10(max) = a + slope log10(x) over all lines, and the
  spread of the maxima across lines at each x, (max - min) / mean (Fig 3-26's "distributional error").
* band: along `x`, for each value of `lines`, the widest run of consecutive x values whose largest `value`
  over the other axes is >= threshold, its edges refined by linear interpolation to the threshold crossing
  (the satisfactory frequency band of Sec 3.7).

Contour and line reports are plots only (afms_cli.workflows.sweep.plot) and reduce to nothing here.
"""

from __future__ import annotations

import numpy as np


def reductions(sweep, frame) -> list[dict]:
    """One entry per `maximum` or `band` report of the sweep, computed from its table.

    Parameters
    ----------
    sweep : Sweep
    frame : pandas.DataFrame
        The sweep's table (failed points have null results).

    Returns
    -------
    list of dict
        Per report, its index ('report') and `maximum`'s or `widest_bands`' answer, or a 'problem' when the
        table has no column of its value.
    """
    out = []
    ok = frame  # failed points have null results: below any threshold, never a maximum
    for index, report in enumerate(sweep.reports):
        if report.kind not in ("maximum", "band"):
            continue
        if report.value not in ok.columns:
            out.append({"report": index, "kind": report.kind, "problem": f"no column '{report.value}' in the table"})
            continue
        if report.kind == "maximum":
            out.append({"report": index, **maximum(ok, report.x, report.value, report.lines, report.fit)})
        else:
            out.append({"report": index, **widest_bands(ok, report.x, report.value, report.threshold, report.lines)})
    return out


def maximum(frame, x: str, value: str, lines: str | None, fit: str) -> dict:
    """Largest `value` per (x, line); the power-law fit and the spread across lines if asked.

    Parameters
    ----------
    frame : pandas.DataFrame
    x, value : str
        Columns: the parameter along which, and the result whose maximum.
    lines : str or None
        A column giving one line per value.
    fit : {'none', 'power_law'}
        'power_law': the least-squares line log10(max) = intercept + slope log10(x) over the positive maxima.

    Returns
    -------
    dict
        'maxima' (one record per (line, x)); with `fit`, 'fit' (slope, intercept, points, slope_stderr) and,
        with `lines`, 'spread' ((max - min) / mean of the maxima across lines at each x).
    """
    keys = [x] if lines is None else [lines, x]
    grouped = frame.groupby(keys, sort=True)[value].max().reset_index()
    result: dict = {"kind": "maximum", "x": x, "value": value, "lines": lines,
                    "maxima": [{k: _plain(v) for k, v in row.items()} for row in grouped.to_dict("records")]}
    if fit == "power_law":
        usable = grouped[(grouped[x] > 0) & (grouped[value] > 0)]
        if len(usable) >= 2 and usable[x].nunique() >= 2:
            log_x, log_y = np.log10(usable[x].to_numpy()), np.log10(usable[value].to_numpy())
            if len(usable) > 2:
                coefficients, cov = np.polyfit(log_x, log_y, 1, cov=True)
            else:
                coefficients, cov = np.polyfit(log_x, log_y, 1), None
            slope, intercept = float(coefficients[0]), float(coefficients[1])
            result["fit"] = {"slope": slope, "intercept": intercept, "points": int(len(usable)),
                             "slope_stderr": float(np.sqrt(cov[0, 0])) if cov is not None else None}
        if lines is not None:
            spread = grouped.groupby(x)[value].agg(["min", "max", "mean"]).reset_index()
            result["spread"] = [{"x": float(row[x]), "spread": float((row["max"] - row["min"]) / row["mean"])}
                                for row in spread.to_dict("records") if row["mean"] > 0]
    return result


def widest_bands(frame, x: str, value: str, threshold: float, lines: str | None) -> dict:
    """Per line, the widest interval along x where value >= threshold (edges interpolated).

    At each x the value is the largest over the sweep's other axes (a sweep with only x and lines has one
    point there); a point whose value is null (failed) is below any threshold.

    Parameters
    ----------
    frame : pandas.DataFrame
    x, value : str
        Columns: the parameter along which, and the result compared with `threshold`.
    threshold : float
    lines : str or None
        A column giving one band per value.

    Returns
    -------
    dict
        'bands' (per line: low, high, width, relative_width, at_axis_edge; width 0 where none) and 'widest'.
    """
    groups = [(None, frame)] if lines is None else list(frame.groupby(lines, sort=True))
    bands = []
    for label, part in groups:
        along = part.groupby(x, sort=True)[value].max()  # over the other axes, as the band plot draws it
        xs, ys = along.index.to_numpy(float), along.to_numpy(float)
        band = _widest_run(xs, ys, threshold)
        entry = {"line": None if label is None else _plain(label)}
        if band is None:
            entry.update({"low": None, "high": None, "width": 0.0})
        else:
            low, high, clipped = band
            entry.update({"low": low, "high": high, "width": high - low, "relative_width": (high - low) / (0.5 * (high + low))
                          if high + low != 0 else None, "at_axis_edge": clipped})
        bands.append(entry)
    widest = max((b for b in bands if b["width"] > 0), key=lambda b: b["width"], default=None)
    return {"kind": "band", "x": x, "value": value, "threshold": threshold, "lines": lines, "bands": bands,
            "widest": widest}


def _plain(value):
    """A table value as JSON: a float for numbers, text as it is."""
    return value if isinstance(value, str) else float(value)


def _widest_run(xs: np.ndarray, ys: np.ndarray, threshold: float):
    """(low, high, touches the end of the axis) of the widest run of ys >= threshold, or None."""
    above = ys >= threshold
    if not np.any(above):
        return None
    best = None
    i, n = 0, xs.size
    while i < n:
        if not above[i]:
            i += 1
            continue
        j = i
        while j + 1 < n and above[j + 1]:
            j += 1
        low = xs[i] if i == 0 else _crossing(xs[i - 1], ys[i - 1], xs[i], ys[i], threshold)
        high = xs[j] if j == n - 1 else _crossing(xs[j], ys[j], xs[j + 1], ys[j + 1], threshold)
        if best is None or high - low > best[1] - best[0]:
            best = (float(low), float(high), bool(i == 0 or j == n - 1))
        i = j + 1
    return best


def _crossing(x0: float, y0: float, x1: float, y1: float, level: float) -> float:
    return x0 + (level - y0) * (x1 - x0) / (y1 - y0) if y1 != y0 else x0
