"""Plots of `afms fitk` runs (they read the run folder and never solve).

* k_scan.png (Fig 4-8): V_CRFT against K for each FSI case, every bar2d solve of the fit marked, the FSI
  velocity as a horizontal line and the relative error |V_CRFT / V_FSI - 1| on a second axis; the
  fitted K as a vertical line. Drawn when the fit has a scan or at least three solves of one case.
* k_regression.png (Figs 4-9 to 4-13): the K values of each regression against their regressor, with the
  fitted formula over their range (one panel per regression, up to MAX_PANELS).
* k_per_bar.png (Fig 4-12, mode per_bar): the direct-K method's K of each bar beside the effective K.
* trajectory_comparison.png (Figs 4-14 to 4-19): for each case with a time series, the FSI and CRFT head
  paths, and the position error |r_CRFT - r_FSI| / L against the period.

Every figure is a matplotlib Figure made by afms_cli.plotting.figure (no pyplot) and written by
afms_cli.plotting.save.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from afms_cli.plotting import figure, legend_if_labelled, save
from afms_cli.engine.store import read_table

#: Most panels of k_regression.png and trajectory_comparison.png.
MAX_PANELS = 12
#: A V or K range wider than this ratio is drawn on a log axis.
LOG_RATIO = 20.0
#: Fewest solves of one case for a V(K) plot without a scan.
MIN_CURVE_SOLVES = 3
#: Axis labels of the regressors (all dimensionless, cases/fitk.py).
REGRESSORS = {"alpha": "alpha = W_y / L", "lambda": "taper lambda", "beta": "beta = mu f / E"}


def plot_run(folder: Path, summary: dict) -> list[str]:
    """Draw every plot the run's tables support (the registry's `plot`; also `afms plot`).

    Parameters
    ----------
    folder : Path
        The run folder (its tables are read; the PNGs are written into it).
    summary : dict
        The run's summary.json (its result names what the tables do not).

    Returns
    -------
    list of str
        The PNG file names written into `folder`.
    """
    folder = Path(folder)
    drawn = []
    result = summary["result"]
    if (folder / "evaluations.parquet").is_file():
        name = _k_scan(folder, result)
        drawn += [name] if name else []
    if (folder / "regression_points.parquet").is_file():
        drawn.append(_regression(folder, result))
    if (folder / "bars.parquet").is_file():
        drawn.append(_per_bar(folder))
    if (folder / "trajectories.parquet").is_file():
        drawn.append(_trajectories(folder))
    return drawn


def _k_scan(folder: Path, result: dict) -> str | None:
    evaluations = read_table(folder / "evaluations.parquet")
    evaluations = evaluations[evaluations["K"].notna()]
    cases = [case for case, group in evaluations.groupby("case", sort=False) if len(group) >= MIN_CURVE_SOLVES]
    if not cases:
        return None
    fig, ax = figure(6.8, 4.4)
    error_ax = ax.twinx()
    fitted = {fit["case"]: fit for fit in result.get("fits", [])}
    for i, case in enumerate(cases):
        group = evaluations[evaluations["case"] == case].sort_values("K")
        colour = f"C{i}"
        scan = group[group["stage"] == "scan"]
        search = group[group["stage"] != "scan"]
        if len(scan):
            ax.plot(scan["K"], scan["V_model_um_s"], "--", color=colour, label=f"{case}: V_CRFT(K)")
            error_ax.plot(scan["K"], np.abs(scan["rel_error"]) * 100, "-", color=colour, alpha=0.5,
                          label=f"{case}: |error|")
        ax.plot(search["K"], search["V_model_um_s"], "o", ms=4, color=colour, mfc="none",
                label=f"{case}: solves of the K search")
        ax.axhline(group["V_fsi_um_s"].iloc[0], color=colour, lw=0.8, ls=":", label=f"{case}: FSI")
        if case in fitted:
            ax.axvline(fitted[case]["K"], color=colour, lw=0.8, alpha=0.6)
    positive = evaluations["K"] > 0
    if positive.all() and evaluations["K"].max() / evaluations["K"].min() > LOG_RATIO:
        ax.set_xscale("log")
    speeds = evaluations["V_model_um_s"]
    if speeds.min() > 0 and speeds.max() / speeds.min() > LOG_RATIO:
        ax.set_yscale("log")
        error_ax.set_yscale("log")
    ax.set_xlabel("CRFT factor K")
    ax.set_ylabel("V_ave (um/s)")
    error_ax.set_ylabel("|V_CRFT / V_FSI - 1| (%)")
    ax.set_title(f"V_CRFT(K) against FSI (drag crft, second moment {result.get('second_moment') or '-'})")
    handles, labels = ax.get_legend_handles_labels()
    more, more_labels = error_ax.get_legend_handles_labels()
    if labels or more_labels:
        ax.legend(handles + more, labels + more_labels, fontsize=7, loc="best")
    return save(fig, folder, "k_scan.png")


def _regression(folder: Path, result: dict) -> str:
    points = read_table(folder / "regression_points.parquet")
    curves = read_table(folder / "regression_curves.parquet")
    entries = result.get("regression", [])[:MAX_PANELS]
    columns = min(3, len(entries))
    rows = math.ceil(len(entries) / columns)
    fig, axes = figure(4.0 * columns, 3.2 * rows, nrows=rows, ncols=columns)
    axes = np.atleast_1d(axes).ravel()
    for ax, entry in zip(axes, entries):
        mine = points[points["name"] == entry["name"]]
        ax.plot(mine["x"], mine["K"], "o", ms=4, label="K values")
        curve = curves[curves["name"] == entry["name"]]
        ax.plot(curve["x"], curve["K"], "-", label=f"{entry['form']} fit, R^2 = {entry['r_squared']:.4g}")
        scale = "" if entry["scale"] == 1 else f" ({entry['scale']:g})"  # beta in units of 1e-6 (Table 4-1)
        ax.set_xlabel(REGRESSORS.get(entry["x"], entry["x"]) + scale)
        ax.set_ylabel("CRFT factor K")
        ax.set_title(entry["name"], fontsize=9)
        legend_if_labelled(ax, fontsize=7)
    for ax in axes[len(entries):]:
        ax.set_visible(False)
    fig.suptitle("K regressions (Table 4-1, Figs 4-9 to 4-13)", fontsize=10)
    return save(fig, folder, "k_regression.png")


def _per_bar(folder: Path) -> str:
    bars = read_table(folder / "bars.parquet")
    fig, ax = figure()
    for i, (case, group) in enumerate(bars.groupby("case", sort=False)):
        ax.plot(group["bar"], group["K_direct"], "o-", ms=3, color=f"C{i}", label=f"{case}: direct-K (per bar)")
        ax.axhline(group["K_effective"].iloc[0], color=f"C{i}", ls="--", label=f"{case}: effective K (fitted)")
    ax.set_xlabel("bar (1 = at the head)")
    ax.set_ylabel("CRFT factor K")
    ax.set_title("Direct-K and effective-K (Sec 4.6, Fig 4-12)")
    legend_if_labelled(ax, fontsize=8)
    return save(fig, folder, "k_per_bar.png")


def _trajectories(folder: Path) -> str:
    table = read_table(folder / "trajectories.parquet")
    cases = list(dict.fromkeys(table["case"]))[:MAX_PANELS]
    fig, axes = figure(10.0, 3.4 * len(cases), nrows=len(cases), ncols=2)
    axes = np.atleast_2d(axes)
    for (path_ax, error_ax), case in zip(axes, cases):
        mine = table[table["case"] == case]
        path_ax.plot(mine["x_fsi_um"], mine["y_fsi_um"], "-", color="C3", lw=1, label="FSI")
        path_ax.plot(mine["x_model_um"], mine["y_model_um"], "-", color="C0", lw=1, label="CRFT bar-joint")
        path_ax.set_aspect("equal", adjustable="datalim")
        path_ax.set_xlabel("x (um)")
        path_ax.set_ylabel("y (um)")
        path_ax.set_title(f"{case}: head path", fontsize=9)
        legend_if_labelled(path_ax, fontsize=8)
        error_ax.plot(mine["period"], mine["error_over_L"] * 100, "-", color="C2", lw=1)
        error_ax.set_xlabel("t (periods)")
        error_ax.set_ylabel("|r_CRFT - r_FSI| / L (%)")
        error_ax.set_title(f"{case}: position error", fontsize=9)
    fig.suptitle("Head paths: FSI against the CRFT bar-joint model (Figs 4-14 to 4-19)", fontsize=10)
    return save(fig, folder, "trajectory_comparison.png")
