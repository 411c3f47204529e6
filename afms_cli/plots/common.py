"""Shared plotting helpers: a headless figure (matplotlib's Figure, no pyplot), display units, atomic saving."""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

#: (canonical unit, threshold, display unit, factor): values above threshold are shown in display units.
DISPLAY_UNITS = (
    ("m", 0.0, "um", 1e6),
    ("Hz", 1e5, "MHz", 1e-6),
    ("Pa", 1e5, "MPa", 1e-6),
)


def figure(width: float = 6.4, height: float = 4.2):
    """A new figure and axes, outside pyplot: no display needed, and the user's backend is left alone."""
    from matplotlib.figure import Figure

    fig = Figure(figsize=(width, height), layout="constrained")
    return fig, fig.subplots()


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
    """Save a figure as PNG in folder (atomically); returns the file name."""
    path = Path(folder) / name
    handle, temporary = tempfile.mkstemp(prefix=f".{name}.", suffix=".png", dir=folder)
    os.close(handle)
    try:
        fig.savefig(temporary, dpi=130)
        os.chmod(temporary, 0o644)
        os.replace(temporary, path)
    finally:
        Path(temporary).unlink(missing_ok=True)
    return name
