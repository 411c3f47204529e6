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


def merge_warnings(warnings: Iterable[dict]) -> list[dict]:
    """Validity warnings, each bound once, with how many points raised it.

    Parameters
    ----------
    warnings : iterable of dict
        Each has 'bound' and 'message' (ValidityWarning.as_dict()), and 'points' (default 1) when it stands for
        several points already. The first message of a bound is kept; the counts add up.

    Returns
    -------
    list of dict
        In order of first appearance: the first dict's fields, with 'points' the total.
    """
    merged: dict[str, dict] = {}
    for warning in warnings:
        count = warning.get("points", 1)
        item = merged.setdefault(warning["bound"], {**warning, "points": 0})
        item["points"] += count
    return list(merged.values())
