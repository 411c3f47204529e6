"""Shared plotting helpers: a headless figure (matplotlib's Figure, no pyplot), display units, axis labels of
result columns, titles with notes, atomic saving.

Every figure is a matplotlib Figure made here (or, for a mosaic, the same way): no pyplot, so nothing is
kept in pyplot's figure registry, no display is needed and the user's backend is left alone; savefig
renders PNGs through the Agg canvas.
"""

from __future__ import annotations

from pathlib import Path

from afms_cli.engine.store import atomic_path

#: (canonical unit, threshold, display unit, factor): values above threshold are shown in display units.
DISPLAY_UNITS = (
    ("m", 0.0, "um", 1e6),
    ("Hz", 1e5, "MHz", 1e-6),
    ("Pa", 1e5, "MPa", 1e-6),
)


#: Unit suffixes of result column names ('v_um_s', 'F_a_N', 'V_cs_1e6'), longest first, and the unit shown.
#: '1e6' marks a value multiplied by 1e6, i.e. given in units of 1e-6.
COLUMN_UNITS = (
    ("m_per_Pa_s", "m/(Pa s)"),
    ("um_s", "um/s"),
    ("m_s", "m/s"),
    ("1e6", "1e-6"),
    ("MHz", "MHz"),
    ("Hz", "Hz"),
    ("MPa", "MPa"),
    ("Pa", "Pa"),
    ("uN", "uN"),
    ("N", "N"),
    ("um", "um"),
    ("nm", "nm"),
    ("m", "m"),
    ("rad", "rad"),
    ("deg", "deg"),
    ("s", "s"),
)


def figure(width: float = 6.4, height: float = 4.2, **subplots):
    """A new figure and its axes, outside pyplot: no display needed, and the user's backend is left alone.

    Parameters
    ----------
    width, height : float
        Figure size, inches.
    **subplots
        Passed to Figure.subplots (nrows, ncols, squeeze, ...); none: one axes.
    """
    from matplotlib.figure import Figure

    fig = Figure(figsize=(width, height), layout="constrained")
    return fig, fig.subplots(**subplots)


def column_label(name: str) -> str:
    """An axis label for a result column: its symbol and, from the name's suffix, its unit in brackets.

    'v_um_s' -> 'v (um/s)', 'V_cs_1e6' -> 'V_cs (1e-6)', 'F_a_N' -> 'F_a (N)', 'gamma' -> 'gamma'.
    """
    for suffix, unit in COLUMN_UNITS:
        if name.endswith(f"_{suffix}") and len(name) > len(suffix) + 1:
            return f"{name[: -len(suffix) - 1]} ({unit})"
    return name


def set_title(ax, text: str, notes=(), **kwargs) -> None:
    """The axes title (left-aligned, small), with any notes ('12 of 30 lines') on a line of their own.

    A note set as a second, right-aligned title would overlap a long title; one text cannot.
    """
    notes = [note for note in notes if note]
    kwargs.setdefault("fontsize", 9)
    kwargs.setdefault("loc", "left")
    ax.set_title(text + ("\n(" + "; ".join(notes) + ")" if notes else ""), **kwargs)


def display_unit(unit: str | None, values) -> tuple[str, float]:
    """(unit label, factor) for showing values given in a canonical unit."""
    import numpy as np

    if not unit:
        return "", 1.0
    largest = float(np.nanmax(np.abs(values))) if len(values) else 0.0
    for canonical, threshold, shown, factor in DISPLAY_UNITS:
        if unit == canonical and largest >= threshold:
            return shown, factor
    return unit, 1.0


def legend_if_labelled(ax, **kwargs) -> None:
    """Draw a legend only when some artist carries a label."""
    if ax.get_legend_handles_labels()[1]:
        ax.legend(**kwargs)


def save(fig, folder: Path, name: str) -> str:
    """Save a figure as PNG in folder (atomically, engine.store.atomic_path); returns the file name."""
    with atomic_path(Path(folder) / name) as temporary:
        fig.savefig(temporary, dpi=130, format="png")
    return name
