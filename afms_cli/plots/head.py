"""Plots of `afms head` runs: head amplitudes against frequency (Fig 3-8) or a scanned parameter (Fig 3-7)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from afms_cli.plots.common import display_unit, figure, legend_if_labelled, save
from afms_cli.store import read_table


def plot_run(folder: Path, summary: dict) -> list[str]:
    """Draw the head-amplitude plot; returns the PNG file names."""
    folder = Path(folder)
    amplitudes = read_table(folder / "amplitudes.parquet")
    result = summary["result"]
    fig, ax = figure()
    scanned = "scan_value" in amplitudes.columns and amplitudes["f_Hz"].nunique() == 1
    if scanned:
        unit, factor = display_unit(result.get("scan_unit"), np.asarray(amplitudes["scan_value"], float))
        xlabel = f"{result['scan_parameter']}" + (f" ({unit})" if unit else "")
    else:
        factor, xlabel = 1e-6, "frequency f (MHz)"
    groups = [(None, amplitudes)]
    if "series" in amplitudes.columns:
        groups = [(s, amplitudes[amplitudes["series"] == s]) for s in dict.fromkeys(amplitudes["series"])]
    for label, part in groups:
        xs = (np.asarray(part["scan_value"], float) if scanned else np.asarray(part["f_Hz"])) * factor
        suffix = f" ({label})" if label else ""
        ax.plot(xs, part["y0a_m"] * 1e9, lw=1.2, label="head heave y0a (Eq 3.2)" + suffix)
        ax.plot(xs, part["A_acou_m"] * 1e9, lw=1.0, ls="--", label="fluid particle A_acou (Eq 3.3)" + suffix)
    ax.set_xlabel(xlabel)
    ax.set_ylabel("amplitude (nm)")
    legend_if_labelled(ax, fontsize=8)
    return [save(fig, folder, "amplitudes.png")]
