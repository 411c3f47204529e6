"""Plots of `afms sweep` runs, one PNG per `report` entry of the sweep file, and the optimiser's convergence.

* contour (``report-<i>-contour.png``): a colour map of a result over two swept parameters (Fig 3-18,
  3-19, 3-23); with ``colour: log`` a logarithmic colour scale over positive values, the zero and
  failed points left white (the thesis's white zero zones).
* lines (``report-<i>-lines.png``): a result against one parameter, one line per value of `lines`.
* maximum (``report-<i>-maximum.png``): the largest value over the other axes against x, one line per
  value of `lines`; with ``fit: power_law`` log-log axes and the fitted power law dashed, its slope in
  the legend (Fig 3-26: max V_cs against gamma, slope -1).
* band (``report-<i>-band.png``): a result against x per line, the threshold as a horizontal line and
  the widest band where the value reaches it shaded (Sec 3.7's satisfactory frequency band); with more
  than MAX_CURVES lines, the band's edges along x against the line value instead.
* optimisation (``optimisation-history.png``): best and mean objective per generation, when the run
  folder holds ``history.parquet``.

Without a `report` list, a sweep of one axis gets a line plot of each headline result
(``sweep-lines-<column>.png``) and a sweep of two axes a contour of the first
(``sweep-contour-<column>.png``). Failed points (`error` not null) are left out everywhere. The plots
read the run folder only (``sweep.parquet``, ``case.yaml``, ``history.parquet``) and never solve.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from afms_cli.plotting import column_label, display_unit, figure, legend_if_labelled, save, set_title
from afms_cli.engine.store import read_table, read_table_metadata

#: The sweep table of a run folder.
TABLE_FILE = "sweep.parquet"
#: The optimiser's per-generation history.
HISTORY_FILE = "history.parquet"
#: Result columns plotted by default when the sweep file has no report, in order of preference.
DEFAULT_COLUMNS = ("v_max_um_s", "v_um_s", "V_cs_1e6")
#: Most lines drawn in one plot (evenly chosen among the distinct values of `lines`).
MAX_CURVES = 12
#: Decades a log colour scale spans below its largest value (unless the report gives colour_range).
LOG_DECADES = 6
#: Defaults of a report entry (the normalised case.yaml leaves them out).
REPORT_DEFAULTS = {"y": None, "lines": None, "value": "V_cs_1e6", "colour": "linear", "log_x": False,
                   "log_y": False, "fit": "none", "threshold": None, "title": None}


# ------------------------------------------------------------------------------------------ entry point


def plot_run(folder: Path, summary: dict) -> list[str]:
    """Draw every plot a sweep run asks for or supports.

    Parameters
    ----------
    folder : Path
        The run folder, holding ``sweep.parquet`` and ``case.yaml`` (and ``history.parquet`` for an
        optimisation). The PNGs are written into it.
    summary : dict
        The run's summary (as in ``summary.json``); ``summary["result"]`` gives the axes and the
        reductions of the `maximum` and `band` reports.

    Returns
    -------
    list of str
        The PNG file names written, relative to `folder`. A report whose columns are not in the table
        (or hold no usable value) draws nothing.
    """
    folder = Path(folder)
    result = summary.get("result", {})
    case = _case(folder)
    drawn: list[str] = []
    table_path = folder / TABLE_FILE
    if table_path.is_file():
        table = _successful(read_table(table_path))
        units = _units(table_path, result)
        specs = case.get("report") or []
        if specs:
            reductions = {entry.get("report"): entry for entry in result.get("reports", []) or []}
            for index, spec in enumerate(specs):
                name = _report(folder, index, {**REPORT_DEFAULTS, **spec}, table, units, reductions.get(index))
                if name is not None:
                    drawn.append(name)
        else:
            drawn.extend(_defaults(folder, table, units, result))
    if (folder / HISTORY_FILE).is_file():
        name = _history(folder, read_table(folder / HISTORY_FILE), case, result)
        if name is not None:
            drawn.append(name)
    return drawn


def _case(folder: Path) -> dict:
    """The normalised sweep file of the run (``case.yaml``), or an empty dict."""
    path = folder / "case.yaml"
    if not path.is_file():
        return {}
    import yaml

    case = yaml.safe_load(path.read_text())
    return case if isinstance(case, dict) else {}


def _successful(table):
    """The rows of points that succeeded (`error` null)."""
    if "error" in table.columns:
        table = table[table["error"].isna()]
    return table.reset_index(drop=True)


def _units(table_path: Path, result: dict) -> dict:
    """{column path: canonical unit or None} from the table metadata, completed by the summary's axes."""
    units = {axis["parameter"]: axis.get("unit") for axis in result.get("axes", []) or [] if "parameter" in axis}
    raw = read_table_metadata(table_path).get("afms.units")
    if raw:
        try:
            units.update(json.loads(raw))
        except (TypeError, ValueError):
            pass
    return units


# ------------------------------------------------------------------------------------------ helpers


def _numeric(table, column: str) -> bool:
    """Whether the column exists, is numeric and holds at least one finite value."""
    if column is None or column not in table.columns:
        return False
    values = table[column]
    if values.dtype.kind not in "biuf":
        return False
    return bool(np.isfinite(values.to_numpy(float)).any())


def _label(path: str, shown_unit: str) -> str:
    """An axis label: the parameter path, and the unit in brackets if it has one."""
    return f"{path} ({shown_unit})" if shown_unit else path


def _factor(unit: str | None, values) -> tuple[float, str]:
    """(factor, display unit) for a column of values in a canonical unit."""
    values = np.asarray(values, float)
    shown, factor = display_unit(unit, values[np.isfinite(values)])
    return factor, shown


def _chosen(values: list) -> list:
    """At most MAX_CURVES of the sorted distinct values, evenly spread and including both ends."""
    if len(values) <= MAX_CURVES:
        return values
    picks = np.unique(np.round(np.linspace(0, len(values) - 1, MAX_CURVES)).astype(int))
    return [values[i] for i in picks]


def _line_label(path: str, value, units: dict) -> str:
    """Legend label of one line: `path = value unit` in display units."""
    if isinstance(value, (int, float, np.integer, np.floating)):
        shown, factor = display_unit(units.get(path), [float(value)])
        return f"{path} = {float(value) * factor:.4g}" + (f" {shown}" if shown else "")
    return f"{path} = {value}"


def _curves(table, x: str, value: str, lines: str | None) -> tuple[list, int, bool]:
    """([(line value or None, x array, value array)], number of distinct lines, reduced).

    Where several points share an x (and a line), the largest value is taken (the maximum over the
    other axes); `reduced` says whether that happened.
    """
    keys = [x] if lines is None else [lines, x]
    frame = table[keys + [value]].dropna(subset=keys)
    reduced = bool(frame.duplicated(subset=keys).any())
    if reduced:
        frame = frame.groupby(keys, sort=True)[value].max().reset_index()
    groups = [(None, frame)] if lines is None else [(key, part) for key, part in frame.groupby(lines, sort=True)]
    count = len(groups)
    if lines is not None:
        keep = set(_chosen([key for key, _ in groups]))
        groups = [(key, part) for key, part in groups if key in keep]
    curves = []
    for key, part in groups:
        part = part.sort_values(x)
        curves.append((key, part[x].to_numpy(), part[value].to_numpy(float)))
    return curves, count, reduced


def _notes(count: int, reduced: bool) -> list[str]:
    """Notes for the title when lines were dropped or points were reduced to their maximum."""
    notes = []
    if count > MAX_CURVES:
        notes.append(f"{MAX_CURVES} of {count} lines")
    if reduced:
        notes.append("max over the other axes")
    return notes


def _title(ax, spec: dict, default: str, notes=()) -> None:
    """The report's title (or the default), its notes on a line below (plots.common.set_title)."""
    set_title(ax, spec.get("title") or default, notes)


def _positive(values: np.ndarray) -> np.ndarray:
    """The values with non-positive ones replaced by NaN (for a logarithmic axis)."""
    values = np.asarray(values, float).copy()
    values[~(values > 0)] = np.nan
    return values


def _set_scales(ax, log_x: bool, log_y: bool) -> None:
    if log_x:
        ax.set_xscale("log")
    if log_y:
        ax.set_yscale("log")


# ------------------------------------------------------------------------------------------ reports


def _report(folder: Path, index: int, spec: dict, table, units: dict, reduction: dict | None) -> str | None:
    """Draw report `index`; returns its file name, or None if the table cannot give it."""
    kind = spec.get("kind")
    name = f"report-{index}-{kind}.png"
    if kind == "contour":
        return _contour(folder, name, table, units, spec["x"], spec["y"], spec["value"], spec["colour"], spec)
    if kind == "lines":
        return _lines(folder, name, table, units, spec)
    if kind == "maximum":
        return _maximum(folder, name, table, units, spec, reduction)
    if kind == "band":
        return _band(folder, name, table, units, spec, reduction)
    return None


def _axis_coordinates(series, unit: str | None):
    """(sorted distinct display coordinates, mapping from table value to coordinate, label unit, ticks).

    Numeric columns are shown in display units; other columns (preset names) as evenly spaced
    categories, `ticks` then giving their names.
    """
    distinct = sorted(series.dropna().unique().tolist(), key=lambda v: (isinstance(v, str), v))
    if series.dtype.kind in "biuf":
        factor, shown = _factor(unit, distinct)
        coordinates = np.asarray(distinct, float) * factor
        return coordinates, {v: c for v, c in zip(distinct, coordinates)}, shown, None
    coordinates = np.arange(len(distinct), dtype=float)
    return coordinates, {v: c for v, c in zip(distinct, coordinates)}, "", [str(v) for v in distinct]


def _contour(folder: Path, name: str, table, units: dict, x: str, y: str, value: str, colour: str,
             spec: dict) -> str | None:
    """A colour map of `value` over (x, y): the table pivoted onto the grid of distinct x and y."""
    from matplotlib import colormaps
    from matplotlib.colors import LogNorm, Normalize

    if x not in table.columns or y not in table.columns or not _numeric(table, value):
        return None
    frame = table[[x, y, value]].dropna(subset=[x, y])
    if frame.empty:
        return None
    reduced = bool(frame.duplicated(subset=[x, y]).any())
    grid = frame.groupby([y, x], sort=True)[value].max().unstack(x)
    xs, x_map, x_unit, x_ticks = _axis_coordinates(frame[x], units.get(x))
    ys, y_map, y_unit, y_ticks = _axis_coordinates(frame[y], units.get(y))
    grid = grid.reindex(index=list(y_map), columns=list(x_map))
    values = grid.to_numpy(float)
    log = colour == "log"
    if log:
        values = _positive(values)
    masked = np.ma.masked_invalid(values)
    cmap = colormaps["turbo"].with_extremes(bad="white", under="white")
    fig, ax = figure()
    low, high = spec.get("colour_range") or (None, None)
    if masked.count() == 0:
        norm = None
    elif log:  # at most LOG_DECADES below the largest value unless a range is given; below it: white
        top = float(masked.max()) if high is None else float(high)
        norm = LogNorm(vmin=max(float(masked.min()), top * 10.0**-LOG_DECADES) if low is None else float(low), vmax=top)
    else:
        norm = Normalize(vmin=float(masked.min()) if low is None else float(low),
                         vmax=float(masked.max()) if high is None else float(high))
    if len(xs) >= 2 and len(ys) >= 2:
        mesh = ax.pcolormesh(xs, ys, masked, cmap=cmap, norm=norm, shading="nearest", rasterized=True)
    else:  # a single row or column of points: a scatter keeps them visible
        px = frame[x].map(x_map).to_numpy(float)
        py = frame[y].map(y_map).to_numpy(float)
        pv = frame[value].to_numpy(float)
        if log:
            pv = _positive(pv)
        mesh = ax.scatter(px, py, c=np.ma.masked_invalid(pv), cmap=cmap, norm=norm, s=25)
    fig.colorbar(mesh, ax=ax, label=column_label(value), extend="min" if log else "neither")
    if x_ticks is not None:
        ax.set_xticks(xs, x_ticks)
    if y_ticks is not None:
        ax.set_yticks(ys, y_ticks)
    _set_scales(ax, bool(spec.get("log_x")) and x_ticks is None and (xs > 0).all(),
                bool(spec.get("log_y")) and y_ticks is None and (ys > 0).all())
    ax.set_xlabel(_label(x, x_unit))
    ax.set_ylabel(_label(y, y_unit))
    shown = f"; white: below {norm.vmin:.3g}, zero or no value" if log and norm is not None else ""
    _title(ax, spec, f"{value} over {x} and {y}{shown}", _notes(0, reduced))
    return save(fig, folder, name)


def _lines(folder: Path, name: str, table, units: dict, spec: dict) -> str | None:
    """`value` against x, one line per distinct value of `lines` (or one line)."""
    x, value, lines = spec["x"], spec["value"], spec.get("lines")
    if x not in table.columns or not _numeric(table, value) or (lines is not None and lines not in table.columns):
        return None
    curves, count, reduced = _curves(table, x, value, lines)
    fig, ax = figure()
    x_unit = _draw_curves(ax, curves, x, lines, units, bool(spec.get("log_y")))
    default = f"{value} against {x}" + (f", one line per {lines}" if lines is not None else "")
    return _finish(fig, ax, folder, name, spec, x, x_unit, value, default, count, reduced)


def _finish(fig, ax, folder: Path, name: str, spec: dict, x: str, x_unit: str, value: str, default_title: str,
            count: int, reduced: bool) -> str:
    """Scales, labels, legend, title and note of a plot of `value` against x; saves it."""
    _set_scales(ax, bool(spec.get("log_x")), bool(spec.get("log_y")))
    ax.set_xlabel(_label(x, x_unit))
    ax.set_ylabel(column_label(value))
    legend_if_labelled(ax, fontsize=7)
    _title(ax, spec, default_title, _notes(count, reduced))
    return save(fig, folder, name)


def _draw_curves(ax, curves: list, x: str, lines: str | None, units: dict, log_y: bool) -> str:
    """Plot (line value, xs, values) curves; returns the x display unit."""
    numeric_x = all(np.asarray(xs).dtype.kind in "biuf" for _, xs, _ in curves)
    factor, shown = 1.0, ""
    if numeric_x and curves:
        factor, shown = _factor(units.get(x), np.concatenate([np.asarray(xs, float) for _, xs, _ in curves]))
    for key, xs, ys in curves:
        xs = np.asarray(xs, float) * factor if numeric_x else np.asarray(xs).astype(str)
        ys = _positive(ys) if log_y else ys
        label = None if lines is None else _line_label(lines, key, units)
        ax.plot(xs, ys, marker=".", ms=3, lw=1.0, label=label)
    return shown


def _maximum(folder: Path, name: str, table, units: dict, spec: dict, reduction: dict | None) -> str | None:
    """The maxima of the reduction against x, one line per `lines` value, and the power-law fit."""
    x, value, lines = spec["x"], spec["value"], spec.get("lines")
    if reduction is None or "maxima" not in reduction:  # the summary holds every maximum reduction
        return None
    x, value, lines = reduction.get("x", x), reduction.get("value", value), reduction.get("lines", lines)
    maxima = [row for row in reduction["maxima"] if row.get(x) is not None and row.get(value) is not None]
    if not maxima:
        return None
    power_law = spec.get("fit") == "power_law" or "fit" in reduction
    log_x, log_y = (True, True) if power_law else (bool(spec.get("log_x")), bool(spec.get("log_y")))
    all_x = np.asarray([row[x] for row in maxima], float)
    factor, x_unit = _factor(units.get(x), all_x)
    keys = [None] if lines is None else sorted({row.get(lines) for row in maxima}, key=lambda v: (v is None, v))
    shown_keys = _chosen(keys)
    fig, ax = figure()
    for key in shown_keys:
        rows = sorted((row for row in maxima if lines is None or row.get(lines) == key), key=lambda row: row[x])
        xs = np.asarray([row[x] for row in rows], float) * factor
        ys = np.asarray([row[value] for row in rows], float)
        if log_y:
            ys = _positive(ys)
        label = None if lines is None else _line_label(lines, key, units)
        ax.plot(xs, ys, marker="o", ms=3.5, lw=1.0, label=label)
    fit = reduction.get("fit")
    if fit and fit.get("slope") is not None and fit.get("intercept") is not None:
        positive = all_x[all_x > 0]
        if positive.size:
            grid = np.geomspace(positive.min(), positive.max(), 50)
            fitted = 10.0 ** (fit["intercept"] + fit["slope"] * np.log10(grid))
            stderr = fit.get("slope_stderr")
            label = f"fit: slope {fit['slope']:.2f}" + (f" ± {stderr:.2f}" if stderr is not None else "")
            ax.plot(grid * factor, fitted, "k--", lw=1.0, label=label)
    if log_x and (all_x * factor > 0).any():
        ax.set_xscale("log")
    if log_y:
        ax.set_yscale("log")
    ax.set_xlabel(_label(x, x_unit))
    ax.set_ylabel(f"max {column_label(value)}")
    legend_if_labelled(ax, fontsize=7)
    default = f"Largest {value} over the other axes against {x}"
    spread = [item["spread"] for item in reduction.get("spread", []) or [] if item.get("spread") is not None]
    if spread:
        default += f"\nspread across lines (max - min) / mean: up to {100 * max(spread):.3g} %"
    _title(ax, spec, default, _notes(len(keys), False))
    return save(fig, folder, name)


def _band(folder: Path, name: str, table, units: dict, spec: dict, reduction: dict | None) -> str | None:
    """`value` against x per line, the threshold line and the widest band where value >= threshold."""
    x, value, lines = spec["x"], spec["value"], spec.get("lines")
    if x not in table.columns or not _numeric(table, value) or (lines is not None and lines not in table.columns):
        return None
    if reduction is None or "bands" not in reduction:
        reduction = {}  # no reduction in the summary: the threshold is drawn, no band shaded
    threshold = reduction.get("threshold", spec.get("threshold"))
    if lines is not None and reduction.get("bands") and table[lines].nunique() > MAX_CURVES:
        return _band_edges(folder, name, units, spec, reduction)
    curves, count, reduced = _curves(table, x, value, lines)
    fig, ax = figure()
    x_unit = _draw_curves(ax, curves, x, lines, units, bool(spec.get("log_y")))
    factor, _ = _factor(units.get(x), table[x].to_numpy(float)) if table[x].dtype.kind in "biuf" else (1.0, "")
    if threshold is not None:
        ax.axhline(float(threshold), color="k", ls="--", lw=0.8, label=f"threshold {float(threshold):.4g}")
    widest = reduction.get("widest")
    if widest and widest.get("low") is not None and widest.get("high") is not None:
        low, high = float(widest["low"]) * factor, float(widest["high"]) * factor
        where = "" if widest.get("line") is None or lines is None else f" ({_line_label(lines, widest['line'], units)})"
        ax.axvspan(low, high, color="tab:green", alpha=0.15, lw=0,
                   label=f"widest band {low:.4g}-{high:.4g}" + (f" {x_unit}" if x_unit else "") + where)
    per_line = f", one line per {lines}" if lines is not None else ""
    return _finish(fig, ax, folder, name, spec, x, x_unit, value,
                   f"{value} against {x}{per_line}: band where it reaches the threshold", count, reduced)


def _band_edges(folder: Path, name: str, units: dict, spec: dict, reduction: dict) -> str | None:
    """For many lines: the widest band's edges along x (vertical) against the line value (the SFB of Sec 3.7)."""
    x, lines, value = reduction["x"], reduction["lines"], reduction["value"]
    bands = sorted((b for b in reduction["bands"] if b.get("line") is not None), key=lambda b: b["line"])
    if not bands:
        return None
    line = np.asarray([b["line"] for b in bands], float)
    low = np.asarray([np.nan if b.get("low") is None else b["low"] for b in bands], float)
    high = np.asarray([np.nan if b.get("high") is None else b["high"] for b in bands], float)
    line_factor, line_unit = _factor(units.get(lines), line)
    edges = np.concatenate([low[np.isfinite(low)], high[np.isfinite(high)]])
    x_factor, x_unit = _factor(units.get(x), edges if edges.size else np.ones(1))
    fig, ax = figure()
    ax.fill_between(line * line_factor, low * x_factor, high * x_factor, color="tab:green", alpha=0.3, lw=0,
                    label=f"{value} >= {reduction['threshold']:.4g}")
    widest = reduction.get("widest")
    if widest and widest.get("line") is not None:
        ax.plot([widest["line"] * line_factor] * 2, [widest["low"] * x_factor, widest["high"] * x_factor], "k-", lw=1.5,
                label=f"widest: {widest['low'] * x_factor:.4g}-{widest['high'] * x_factor:.4g} at "
                      f"{_line_label(lines, widest['line'], units)}")
    ax.set_xlabel(_label(lines, line_unit))
    ax.set_ylabel(_label(x, x_unit))
    legend_if_labelled(ax, fontsize=7)
    _title(ax, spec, f"Widest interval of {x} where {value} >= {reduction['threshold']:.4g}")
    return save(fig, folder, name)


# ------------------------------------------------------------------------------------------ defaults


def _defaults(folder: Path, table, units: dict, result: dict) -> list[str]:
    """Plots of a sweep file without a report: lines for one axis, a contour for two."""
    axes = [axis["parameter"] for axis in result.get("axes", []) or [] if axis.get("parameter") in table.columns]
    columns = [column for column in DEFAULT_COLUMNS if _numeric(table, column)]
    if not columns or not axes:
        return []
    drawn = []
    if len(axes) == 1:
        for column in columns:
            spec = {**REPORT_DEFAULTS, "kind": "lines", "x": axes[0], "value": column}
            name = _lines(folder, f"sweep-lines-{column}.png", table, units, spec)
            if name is not None:
                drawn.append(name)
    elif len(axes) == 2:
        column = columns[0]
        spec = {**REPORT_DEFAULTS, "kind": "contour", "x": axes[0], "y": axes[1], "value": column}
        name = _contour(folder, f"sweep-contour-{column}.png", table, units, axes[0], axes[1], column, "linear", spec)
        if name is not None:
            drawn.append(name)
    return drawn


# ------------------------------------------------------------------------------------------ optimisation


def _history(folder: Path, history, case: dict, result: dict) -> str | None:
    """Best-so-far and population-mean objective against generation."""
    if "generation" not in history.columns or history.empty:
        return None
    optimise = case.get("optimise") or {}
    objective = optimise.get("maximise") or optimise.get("minimise") or "objective"
    history = history.sort_values("generation")
    fig, ax = figure()
    if "best" in history.columns:
        ax.plot(history["generation"], history["best"].astype(float), "o-", ms=3, lw=1.2, label="best so far")
    if "mean" in history.columns:
        ax.plot(history["generation"], history["mean"].astype(float), ".--", ms=3, lw=1.0, label="population mean")
    ax.set_xlabel("generation")
    ax.set_ylabel(column_label(objective))
    legend_if_labelled(ax, fontsize=8)
    sense = "maximise" if optimise.get("maximise") else ("minimise" if optimise.get("minimise") else "optimise")
    set_title(ax, f"Optimisation ({sense} {objective}): convergence")
    return save(fig, folder, "optimisation-history.png")
