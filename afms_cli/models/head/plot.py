"""Plots of `afms head` runs: head amplitudes against frequency (Fig 3-8) or a scanned parameter (Fig 3-7)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from afms_cli.plotting import display_unit, figure, legend_if_labelled, save, set_title
from afms_cli.engine.store import read_table


def plot_run(folder: Path, summary: dict) -> list[str]:
    """Draw the head-amplitude plot of a run folder.

    Against the scanned parameter when each (series, scan value) has one frequency (Fig 3-7, whose two
    series differ in frequency); against frequency otherwise (a band, Fig 3-8), one curve per series and
    scan value.

    Parameters
    ----------
    folder : Path
        The run folder; its amplitudes.parquet is read and amplitudes.png written there.
    summary : dict
        The run's summary.json ('result' gives scan_parameter and scan_unit).

    Returns
    -------
    list of str
        The PNG file names written.
    """
    folder = Path(folder)
    amplitudes = read_table(folder / "amplitudes.parquet")
    result = summary["result"]
    fig, ax = figure()
    keys = [column for column in ("series", "scan_value") if column in amplitudes.columns]
    scanned = "scan_value" in amplitudes.columns and not amplitudes.duplicated(subset=keys).any()
    if scanned:
        unit, factor = display_unit(result.get("scan_unit"), np.asarray(amplitudes["scan_value"], float))
        xlabel = f"{result['scan_parameter']}" + (f" ({unit})" if unit else "")
        by = [column for column in ("series",) if column in amplitudes.columns]
    else:
        factor, xlabel = 1e-6, "frequency f (MHz)"
        by = keys
    groups = [(None, amplitudes)]
    if by:
        groups = [(_curve_label(key, by, result), part) for key, part in amplitudes.groupby(by, sort=False)]
    for label, part in groups:
        xs = (np.asarray(part["scan_value"], float) if scanned else np.asarray(part["f_Hz"])) * factor
        suffix = f" ({label})" if label else ""
        ax.plot(xs, part["y0a_m"] * 1e9, lw=1.2, label="head heave y0a (Eq 3.2)" + suffix)
        ax.plot(xs, part["A_acou_m"] * 1e9, lw=1.0, ls="--", label="fluid particle A_acou (Eq 3.3)" + suffix)
    ax.set_xlabel(xlabel)
    ax.set_ylabel("amplitude (nm)")
    legend_if_labelled(ax, fontsize=8)
    against = result["scan_parameter"] if scanned else "frequency"
    set_title(ax, f"Head heave and fluid particle amplitudes against {against} (Sec 3.2)")
    return [save(fig, folder, "amplitudes.png")]


def _curve_label(key, by: list[str], result: dict) -> str:
    """'series' and/or 'parameter = value unit' of one curve."""
    parts = []
    for column, value in zip(by, key if isinstance(key, tuple) else (key,)):
        if column == "scan_value":
            unit, factor = display_unit(result.get("scan_unit"), [float(value)])
            parts.append(f"{result.get('scan_parameter')} = {float(value) * factor:.4g}" + (f" {unit}" if unit else ""))
        else:
            parts.append(str(value))
    return ", ".join(parts)
