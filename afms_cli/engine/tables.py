"""Result values on their way into a run folder: table columns, the finite check, the warning merger.

Every command builds its tables and warnings with these, so a NaN is refused the same way everywhere
and a warning raised by many points is reported once, with how many points raised it.
"""

from __future__ import annotations

import math
from typing import Any, Iterable

from afms_cli.errors import SolverError


def table_column(values: list):
    """A list as a numpy array when it is purely numeric and complete, else as a list (None -> null).

    Raises SolverError when a numeric column holds NaN or infinity (nothing is written then).
    """
    import numpy as np

    if all(isinstance(v, (int, float, np.integer, np.floating)) and not isinstance(v, bool) for v in values):
        array = np.asarray(values, dtype=float if any(isinstance(v, (float, np.floating)) for v in values) else int)
        if array.dtype.kind == "f" and not np.all(np.isfinite(array)):
            raise SolverError("a result column holds NaN or infinity; nothing was written")
        return array
    return values


def scalar_items(summary: dict) -> dict:
    """The entries of a point's summary that fit in one table cell (numbers, strings, booleans, None)."""
    return {key: value for key, value in summary.items() if isinstance(value, (int, float, str, bool)) or value is None}


def check_finite(value: Any, command: str) -> None:
    """SolverError if a summary holds NaN or infinity anywhere (nothing is written then)."""
    if isinstance(value, float) and not math.isfinite(value):
        raise SolverError(f"afms {command} produced a non-finite result; nothing was written")
    if isinstance(value, dict):
        for item in value.values():
            check_finite(item, command)
    if isinstance(value, list):
        for item in value:
            check_finite(item, command)


def merge_warnings(warnings: Iterable[dict], by: tuple[str, ...] = ("bound",)) -> list[dict]:
    """Validity warnings, each once, with how many points raised it (every command's warnings go through here).

    Parameters
    ----------
    warnings : iterable of dict
        Each has 'bound' and 'message' (ValidityWarning.as_dict()), 'points' (default 1) when it stands for
        several points already, and optionally 'where': a list naming the points that raised it.
    by : tuple of str
        The fields that make two warnings one: the bound (the first message is kept), or the bound and the
        message (fitk keeps each message, naming its cases).

    Returns
    -------
    list of dict
        In order of first appearance: the first dict's fields, 'points' the total, 'where' the names joined.
    """
    merged: dict[tuple, dict] = {}
    for warning in warnings:
        item = merged.setdefault(tuple(warning[name] for name in by), {**warning, "points": 0, "where": []})
        item["points"] += warning.get("points", 1)
        item["where"] += warning.get("where", [])
    for item in merged.values():
        if not item["where"]:
            del item["where"]
    return list(merged.values())
