"""What `afms beam1d` prints under its first line: the headline figures and the peaks located."""

from __future__ import annotations

from afms_cli.models.base import headline


def describe(result: dict, entry) -> list[str]:
    """The printed lines of a beam1d run (entry: its registry entry, for the shown keys)."""
    lines = headline(result, entry.shown_keys)
    if result.get("peaks"):
        lines.append(f"  {len(result['peaks'])} peaks located (see peaks.parquet)")
    return lines
