"""Plots of `afms beam1d` runs: frequency response (Figs 3-11, 3-15, 3-16), efficiency (Fig 3-17),
one-parameter scans (Figs 3-12 to 3-14, 3-28, 3-29, 3-32, 3-33), tail profile (Fig 3-31), transient."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from afms_cli.plots.common import display_unit, figure, legend_if_labelled, save
from afms_cli.store import read_table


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
    return {path.stem: read_table(path) for path in Path(folder).glob("*.parquet")}


def plot_run(folder: Path, summary: dict) -> list[str]:
    """Draw every plot a beam1d run supports; returns the PNG file names."""
    tables = _tables(folder)
    result = summary["result"]
    drawn = []
    if "response" in tables:
        drawn.append(_response(folder, tables, "v_um_s", "terminal velocity (um/s)", "response.png"))
        drawn.append(_response(folder, tables, "efficiency", "actuation efficiency", "efficiency.png"))
    if "points" in tables and result.get("scan_parameter"):
        drawn.append(_scan(folder, tables["points"], result))
    if "profile" in tables:
        drawn.append(_profile(folder, tables["profile"], result))
    if "transient" in tables:
        drawn.append(_transient(folder, tables["transient"], result))
    return drawn


def _response(folder, tables, column, label, name) -> str:
    response = tables["response"]
    fig, ax = figure()
    groups = _groups(response, by=("series", "scan_value"))
    for label, part in groups[:MAX_CURVES]:
        ax.plot(part["f_Hz"] * 1e-6, part[column], lw=1.0, label=label)
    if len(groups) > MAX_CURVES:
        ax.set_title(f"first {MAX_CURVES} of {len(groups)} curves", fontsize=8, loc="right")
    low, high = response["f_Hz"].min(), response["f_Hz"].max()
    natural = tables.get("natural_frequencies")
    if natural is not None:
        _, shown = _groups(natural, by=("series", "scan_value"))[0]  # the first point's natural frequencies
        for f_n in shown["f_Hz"]:
            if low <= f_n <= high:  # Eq 3.49: every formant lies on a natural frequency
                ax.axvline(f_n * 1e-6, color="0.6", ls=":", lw=0.8)
    peaks = tables.get("peaks")
    if peaks is not None and column == "v_um_s" and len(peaks):
        ax.plot(peaks["f_Hz"] * 1e-6, peaks["v_um_s"], "v", ms=4, color="k", label="located peaks")
    ax.set_xlabel("actuation frequency f (MHz)")
    ax.set_ylabel(label)
    ax.set_xlim(low * 1e-6, high * 1e-6)
    legend_if_labelled(ax, fontsize=8)
    ax.set_title("Frequency response; dotted: natural frequencies (Eq 3.49)", fontsize=9)
    return save(fig, folder, name)


def _scan(folder, points, result) -> str:
    column = "v_um_s" if "v_um_s" in points.columns else "V_cs"
    label = "terminal velocity (um/s)" if column == "v_um_s" else "motility V_cs x 1e6"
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
    ax.set_ylabel(label)
    legend_if_labelled(ax, fontsize=8)
    return save(fig, folder, "scan.png")


def _profile(folder, profile, result) -> str:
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
    ax.set_title("Tail profile over one period" + (f" at f = {frequency:.6g} Hz" if frequency else ""), fontsize=9)
    return save(fig, folder, "profile.png")


def _transient(folder, transient, result) -> str:
    column = "v_um_s" if "v_um_s" in transient.columns else "V_cs"
    fig, ax = figure()
    ax.plot(transient["period"], transient[column], ".-", lw=1.0, label="transient, mean over each period")
    steady = result.get(column)
    if steady is not None:
        ax.axhline(steady, color="k", ls="--", lw=0.8, label="steady state")
    ax.set_xlabel("period")
    ax.set_ylabel("terminal velocity (um/s)" if column == "v_um_s" else "V_cs")
    legend_if_labelled(ax, fontsize=8)
    return save(fig, folder, "transient.png")
