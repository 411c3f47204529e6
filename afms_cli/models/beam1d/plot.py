"""Plots of `afms beam1d` runs: frequency response (Figs 3-11, 3-15, 3-16), efficiency (Fig 3-17),
one-parameter scans (Figs 3-12 to 3-14, 3-28, 3-29, 3-32, 3-33), tail profile (Fig 3-31), transient.

Owns `plot_run` (the registry's plot); it reads the run folder's tables and never solves.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from afms_cli.plotting import display_unit, figure, legend_if_labelled, save, set_title
from afms_cli.engine.store import read_table

#: Most curves drawn in one response plot (a scan of a band draws one curve per scan value).
MAX_CURVES = 12


def _groups(table, by=("series",)):
    """(label, rows) for each combination of the `by` columns present in the table."""
    columns = [column for column in by if column in table.columns]
    if not columns:
        return [(None, table)]
    groups = []
    for key, part in table.groupby(columns, sort=False):
        key = key if isinstance(key, tuple) else (key,)
        groups.append((", ".join(str(k) for k in key), part))
    return groups


def _tables(folder: Path) -> dict:
    """Every table of a run folder, by name (file stem)."""
    return {path.stem: read_table(path) for path in Path(folder).glob("*.parquet")}


def plot_run(folder: Path, summary: dict) -> list[str]:
    """Draw every plot a beam1d run supports.

    Parameters
    ----------
    folder : Path
        The run folder; its *.parquet tables are read and the PNGs written there.
    summary : dict
        The run's summary.json ('result' gives the scan parameter, the best point and f_Hz).

    Returns
    -------
    list of str
        The PNG file names written: response.png and efficiency.png for a band, scan.png for a scan,
        profile.png, and transient.png for a transient.
    """
    tables = _tables(folder)
    result = summary["result"]
    drawn = []
    if "response" in tables:
        drawn.append(_response(folder, tables, "v_um_s", "terminal velocity v (um/s)",
                               "Terminal velocity against frequency (Eq 3.30)", "response.png"))
        drawn.append(_response(folder, tables, "efficiency", "actuation efficiency F v / P_tran (Eq 3.34)",
                               "Actuation efficiency against frequency (Eq 3.34)", "efficiency.png"))
    if "points" in tables and result.get("scan_parameter"):
        drawn.append(_scan(folder, tables["points"], result))
    if "profile" in tables:
        drawn.append(_profile(folder, tables["profile"], result))
    if "transient" in tables:
        drawn.append(_transient(folder, tables["transient"], result))
    return drawn


def _response(folder, tables, column: str, ylabel: str, title: str, name: str) -> str:
    """`column` of the response table against frequency, one curve per series / scan value (up to MAX_CURVES)."""
    response = tables["response"]
    fig, ax = figure()
    groups = _groups(response, by=("series", "scan_value"))
    for curve, part in groups[:MAX_CURVES]:
        ax.plot(part["f_Hz"] * 1e-6, part[column], lw=1.0, label=curve)
    low, high = response["f_Hz"].min(), response["f_Hz"].max()
    natural = tables.get("natural_frequencies")
    notes = [f"first {MAX_CURVES} of {len(groups)} curves" if len(groups) > MAX_CURVES else None]
    if natural is not None:
        natural_groups = _groups(natural, by=("series", "scan_value"))
        _, shown = natural_groups[0]  # the first point's natural frequencies
        for f_n in shown["f_Hz"]:
            if low <= f_n <= high:  # Eq 3.49: every formant lies on a natural frequency
                ax.axvline(f_n * 1e-6, color="0.6", ls=":", lw=0.8)
        which = f" of {natural_groups[0][0]}" if len(natural_groups) > 1 and natural_groups[0][0] else ""
        notes.append(f"dotted: natural frequencies{which}, Eq 3.49")
    peaks = tables.get("peaks")
    if peaks is not None and column == "v_um_s" and len(peaks):
        ax.plot(peaks["f_Hz"] * 1e-6, peaks["v_um_s"], "v", ms=4, color="k", label="located peaks")
    ax.set_xlabel("actuation frequency f (MHz)")
    ax.set_ylabel(ylabel)
    ax.set_xlim(low * 1e-6, high * 1e-6)
    legend_if_labelled(ax, fontsize=8)
    set_title(ax, title, notes)
    return save(fig, folder, name)


def _scan(folder, points, result) -> str:
    """v (or V_cs) of each point against the scanned parameter, one curve per series."""
    column = "v_um_s" if "v_um_s" in points.columns else "V_cs"
    ylabel = "terminal velocity v (um/s)" if column == "v_um_s" else "motility V_cs (1e-6)"
    scale = 1.0 if column == "v_um_s" else 1e6
    values = np.asarray(points["scan_value"], float)
    unit, factor = display_unit(result.get("scan_unit"), values)
    fig, ax = figure()
    for series, part in _groups(points):
        ax.plot(np.asarray(part["scan_value"], float) * factor, part[column] * scale, marker=".", ms=3, lw=1.0,
                label=series)
    positive = values[values > 0]
    if positive.size and positive.max() / positive.min() > 100 and positive.size == values.size:
        ax.set_xscale("log")
    ax.set_xlabel(f"{result['scan_parameter']}" + (f" ({unit})" if unit else ""))
    ax.set_ylabel(ylabel)
    legend_if_labelled(ax, fontsize=8)
    quantity = "Terminal velocity (Eq 3.30)" if column == "v_um_s" else "Motility V_cs (Eq 3.32)"
    notes = ["at each point's largest velocity in the band"] if "v_max_um_s" in points.columns else []
    set_title(ax, f"{quantity} against {result['scan_parameter']}", notes)
    return save(fig, folder, "scan.png")


def _point_text(best: dict, result: dict) -> str:
    """Which point of several a best-point table is for ('' for a single point)."""
    parts = []
    if best.get("series") is not None:
        parts.append(str(best["series"]))
    if best.get("scan_value") is not None:
        unit, factor = display_unit(result.get("scan_unit"), [float(best["scan_value"])])
        value = float(best["scan_value"]) * factor
        parts.append(f"{result.get('scan_parameter')} = {value:.4g}" + (f" {unit}" if unit else ""))
    if not parts:
        return ""
    ranked = f" by {best['ranked_by']}" if best.get("ranked_by") else ""
    return f"best point{ranked}: " + ", ".join(parts)


def _profile(folder, profile, result) -> str:
    """The tail profile over one period of the best point."""
    best = result.get("best_point") or {}
    if "series" in profile.columns and best.get("series") is not None:
        profile = profile[profile["series"] == best["series"]]
    if "scan_value" in profile.columns and best.get("scan_value") is not None:
        profile = profile[profile["scan_value"] == best["scan_value"]]
    fig, ax = figure()
    x, y = ("x_um", "y_um") if "x_um" in profile.columns else ("X", "xi")
    for _, part in profile.groupby("instant"):
        ax.plot(part[x], part[y], lw=1.0, label=f"t/T = {part['t_over_T'].iloc[0]:.2f}")
    ax.set_xlabel("x (um)" if x == "x_um" else "X = x / L")
    ax.set_ylabel("y_c (um)" if y == "y_um" else "xi_c = y_c / L")
    legend_if_labelled(ax, fontsize=7, ncol=2)
    frequency = result.get("f_Hz")
    at = ""
    if frequency:
        unit, factor = display_unit("Hz", [frequency])
        at = f" at f = {frequency * factor:.6g} {unit}"
    set_title(ax, "Tail profile over one period" + at, [_point_text(best, result)])
    return save(fig, folder, "profile.png")


def _transient(folder, transient, result) -> str:
    """The per-period mean from rest against the steady state."""
    column = "v_um_s" if "v_um_s" in transient.columns else "V_cs"
    fig, ax = figure()
    ax.plot(transient["period"], transient[column], ".-", lw=1.0, label="transient, mean over each period")
    steady = result.get(column)
    if steady is not None:
        ax.axhline(steady, color="k", ls="--", lw=0.8, label="steady state (Eq 3.41-3.42)")
    ax.set_xlabel("period from rest")
    ax.set_ylabel("terminal velocity v (um/s)" if column == "v_um_s" else "motility V_cs")
    legend_if_labelled(ax, fontsize=8)
    set_title(ax, "Transient from rest (Eq 3.40, Sec 3.5) settling onto the steady state")
    return save(fig, folder, "transient.png")
