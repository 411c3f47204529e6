"""Plots of `afms compare-exp` runs (they read the run folder and never solve).

* master_curves.png (Figs 5-8 to 5-11): storage modulus and loss factor of every DMA point against its
  reduced frequency (one colour per temperature) with the fitted master curve (after the IET anchor, the
  DMA points scaled by the same factor), and the shift factors lg a_T: free per temperature and WLF.
* velocity.png (Figs 3-30, 5-17 to 5-20): terminal velocity against head amplitude (or drive voltage when
  every row has one), one panel per (swimmer, frequency): the measurements with their error bars, the FSI
  column, each model's curve and its predictions at the rows.
* deviation.png: each model's V_model / V_exp - 1 at every measured row, with the thesis's 30 % and 50 %
  bands (Sec 5.5).
* calibration.png (Fig 5-13): head amplitude against voltage, the points and the fitted lines.

The figures are matplotlib Figures made by afms_cli.plotting.figure and written by afms_cli.plotting.save
(no pyplot: nothing stays open in its figure registry, and savefig renders through the Agg canvas).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from afms_cli.plotting import figure, legend_if_labelled, save, set_title
from afms_cli.engine.store import read_table

#: Most (swimmer, frequency) panels of velocity.png.
MAX_PANELS = 6
#: The deviation bands of Sec 5.5 (above and below 160 Vpp).
DEVIATION_BANDS = (0.3, 0.5)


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
    if (folder / "dma_points.parquet").is_file():
        drawn.append(_master_curves(folder, summary["result"]))
    if (folder / "predictions.parquet").is_file():
        drawn.append(_velocity(folder))
        predictions = read_table(folder / "predictions.parquet")
        if predictions["rel_deviation"].notna().any():
            drawn.append(_deviation(predictions, folder))
    if (folder / "calibration_points.parquet").is_file():
        drawn.append(_calibration(folder))
    return drawn


def _master_curves(folder: Path, result: dict) -> str:
    from matplotlib import colormaps

    points = read_table(folder / "dma_points.parquet")
    curve = read_table(folder / "master_curve.parquet")
    shifts = read_table(folder / "shift_factors.parquet")
    factor = result.get("iet_factor", 1.0)
    fig, axes = figure(13.5, 4.2, ncols=3)
    temperatures = sorted(points["T_C"].unique())
    colours = colormaps["viridis"](np.linspace(0, 1, len(temperatures)))
    for T, colour in zip(temperatures, colours):
        group = points[points["T_C"] == T]
        axes[0].loglog(group["reduced_f_Hz"], group["E_storage_Pa"] * factor, "o", ms=3, color=colour, label=f"{T:g} C")
        axes[1].loglog(group["reduced_f_Hz"], group["tan_delta"], "o", ms=3, color=colour)
    axes[0].loglog(curve["f_Hz"], curve["E_Pa"], "k-", lw=1.5, label="master curve")
    axes[1].loglog(curve["f_Hz"], curve["loss_factor"], "k-", lw=1.5)
    T0 = result.get("reference_temperature_C", 25.0)
    axes[0].set(xlabel=f"reduced frequency a_T f at T0 = {T0:g} C (Hz)", ylabel="storage modulus E (Pa)",
                title="E" + (f" (DMA x {factor:.3g}, IET anchor)" if factor != 1.0 else ""))
    axes[1].set(xlabel="reduced frequency a_T f (Hz)", ylabel="loss factor gamma = tan delta",
                title="loss factor (colours: temperatures as in E)")
    axes[0].legend(fontsize=7, ncol=2)
    axes[2].plot(shifts["T_C"], shifts["lg_aT_free"], "o", label="free shift per temperature")
    grid = np.linspace(shifts["T_C"].min(), shifts["T_C"].max(), 200)
    C1, C2 = result["C1"], result["C2"]
    axes[2].plot(grid, -C1 * (grid - T0) / (C2 + grid - T0), "k-", label=f"WLF C1 = {C1:.3g}, C2 = {C2:.3g}")  # Eq 5.3
    axes[2].set(xlabel="temperature T (C)", ylabel="lg a_T", title="shift factors (Eq 5.3)")
    axes[2].legend(fontsize=8)
    fig.suptitle("DMA master curves and WLF shift factors (Sec 5.2, Figs 5-8 to 5-11)", fontsize=10)
    return save(fig, folder, "master_curves.png")


def _x_axis(predictions) -> tuple[str, str]:
    if predictions["Vpp_V"].notna().all():
        return "Vpp_V", "drive voltage Vpp (V)"
    return "y0a_um", "head amplitude y0a (um)"


def _velocity(folder: Path) -> str:
    predictions = read_table(folder / "predictions.parquet")
    curves = read_table(folder / "curves.parquet") if (folder / "curves.parquet").is_file() else None
    x, label = _x_axis(predictions)
    groups = list(dict.fromkeys(zip(predictions["swimmer"], predictions["f_Hz"])))[:MAX_PANELS]
    fig, axes = figure(5.6 * len(groups), 4.4, ncols=len(groups), squeeze=False)
    models = list(dict.fromkeys(predictions["model"]))
    for ax, (swimmer, frequency) in zip(axes[0], groups):
        here = predictions[(predictions["swimmer"] == swimmer) & (predictions["f_Hz"] == frequency)]
        first = here[here["model"] == models[0]] if (here["model"] == models[0]).any() else here.drop_duplicates("case")
        measured = first[first["V_exp_um_s"].notna()]
        if len(measured):
            xerr = measured["y0a_err_um"] if x == "y0a_um" and measured["y0a_err_um"].notna().any() else None
            # astype(float) first: a column of only nulls is object-typed (pandas deprecates fillna's downcast)
            ax.errorbar(measured[x], measured["V_exp_um_s"],
                        yerr=measured["V_exp_err_um_s"].astype(float).fillna(0.0).to_numpy(),
                        xerr=None if xerr is None else xerr.astype(float).fillna(0.0).to_numpy(), fmt="o", color="C0", ms=6,
                        capsize=3, label="experiment", zorder=5)
        fsi = first[first["V_fsi_um_s"].notna()]
        if len(fsi):
            ax.plot(fsi[x], fsi["V_fsi_um_s"], "s", color="k", mfc="none", ms=7, label="FSI")
        for i, model in enumerate(models, start=1):
            mine = here[here["model"] == model].sort_values(x)
            drawn = False
            if curves is not None:
                line = curves[(curves["model"] == model) & (curves["f_Hz"] == frequency)
                              & (curves["group"] == f"{swimmer} at {frequency:g} Hz")].sort_values("y0a_um")
                if x in line and len(line) and line[x].notna().all():
                    ax.plot(line[x], line["V_model_um_s"], "-", color=f"C{i}", lw=1.4)
                    drawn = True
            # without a curve, the predictions themselves are joined
            ax.plot(mine[x], mine["V_model_um_s"], "^" if drawn else "^-", color=f"C{i}", ms=5, label=model)
        ax.set(xlabel=label, ylabel="terminal velocity V (um/s)")
        set_title(ax, f"swimmer {swimmer} at {frequency:g} Hz", loc="center")
        legend_if_labelled(ax, fontsize=8)
    fig.suptitle("Terminal velocity: experiments against the models (Sec 3.9, Chapter 5)", fontsize=10)
    return save(fig, folder, "velocity.png")


def _deviation(predictions, folder: Path) -> str:
    x, label = _x_axis(predictions)
    fig, ax = figure(6.8, 4.2)
    for i, model in enumerate(dict.fromkeys(predictions["model"]), start=1):
        mine = predictions[(predictions["model"] == model) & predictions["rel_deviation"].notna()]
        ax.plot(mine[x], 100 * mine["rel_deviation"], "o-", color=f"C{i}", label=model)
    fsi = predictions.drop_duplicates("case")
    fsi = fsi[fsi["fsi_rel_deviation"].notna()]
    if len(fsi):
        ax.plot(fsi[x], 100 * fsi["fsi_rel_deviation"], "s--", color="k", mfc="none", label="FSI")
    for band, style, shade in sorted(zip(DEVIATION_BANDS, (":", "--"), ("0.88", "0.96")), reverse=True):
        ax.axhspan(-100 * band, 100 * band, color=shade, zorder=0)  # the wider band first, under the narrower
        ax.axhline(100 * band, color="0.5", ls=style, lw=0.8)
        ax.axhline(-100 * band, color="0.5", ls=style, lw=0.8)
    ax.axhline(0, color="k", lw=0.6)
    ax.set(xlabel=label, ylabel="V_model / V_exp - 1 (%)", title="deviation from the experiments (bands: 30 %, 50 %)")
    legend_if_labelled(ax, fontsize=8)
    return save(fig, folder, "deviation.png")


def _calibration(folder: Path) -> str:
    points = read_table(folder / "calibration_points.parquet")
    lines = read_table(folder / "calibration.parquet")
    fig, ax = figure(6.0, 4.2)
    top = float(points["Vpp_V"].max()) * 1.25
    grid = np.linspace(0.0, top, 50)
    for i, line in enumerate(lines.itertuples()):
        mine = points[points["group"] == line.group]
        ax.plot(mine["Vpp_V"], mine["y0a_um"], "o", color=f"C{i}", label=f"{line.group}: measured")
        ax.plot(grid, line.intercept_um + line.slope_um_per_V * grid, "-", color=f"C{i}",
                label=f"y0a = {line.intercept_um:.3g} um + {line.slope_um_per_V:.3g} um/V Vpp")
    ax.set(xlabel="drive voltage Vpp (V)", ylabel="head amplitude y0a (um)", title="amplitude calibration (Fig 5-13)",
           xlim=(0, top))
    legend_if_labelled(ax, fontsize=8)
    return save(fig, folder, "calibration.png")
