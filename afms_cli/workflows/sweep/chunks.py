"""A chunk of a sweep: its points' values, the worker tasks that solve it, and its table.

A chunk is points start..stop-1 of a sweep (or one population of an optimisation). `axis_columns` gives
their swept values and `point_overrides` the case values that set them; a worker solves the chunk with
`block_task` (the whole chunk through the solver's block route, a `BlockFailure` if it raises) or
`point_task` (one case at a time; a failed point becomes a row with its error). `chunk_table` turns the
answers into a pyarrow Table (point, the swept values, the results, error, warnings; the warnings'
messages in its metadata), `concat_chunks` joins the stored chunks in point order and
`warning_messages` collects the messages from their files. `SweepPoints` holds a sweep's finished points
until they are written as its run folder.
"""

from __future__ import annotations

import copy
import json
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from afms_cli.engine.parallel import Execution
from afms_cli.engine.progress import quiet
from afms_cli.engine.registry import COMMANDS
from afms_cli.errors import AfmsError


@dataclass
class SweepPoints:
    """A sweep's finished points (or an optimisation's evaluations), before they are written as its run folder.

    Attributes
    ----------
    table : pyarrow.Table
        One row per point, sorted by point.
    computed : int
        Points solved by this call.
    cached : int
        Points taken from the partial folder or from a stored run.
    route : dict
        How the points were solved (summary.json's 'route').
    messages : dict
        Warning bound -> its message.
    optimum : dict or None
        An optimisation's optimum (summary.json's 'optimum').
    history : dict or None
        An optimisation's generations as columns (the 'history' table), when there was one.
    texts : dict of file name -> text
        Further files of the run folder (an optimisation's optimum.yaml).
    timing : dict or None
        Workers, back end and seconds spent (summary.json's 'timing').
    """

    table: Any
    computed: int
    cached: int
    route: dict
    messages: dict
    optimum: dict | None = None
    history: dict | None = None
    texts: dict = field(default_factory=dict)
    timing: dict | None = None


# ------------------------------------------------------------------------------------------- the points


def point_indices(sweep, flat) -> list:
    """Per axis, the index of each point's value (C order: the last axis varies fastest).

    Parameters
    ----------
    sweep : Sweep
    flat : ndarray of int, shape (m,)
        Point numbers.

    Returns
    -------
    list of ndarray of int, shape (m,)
        One per axis of the sweep.
    """
    import numpy as np

    if sweep.combine == "zip":
        return [flat for _ in sweep.axes]
    return list(np.unravel_index(flat, sweep.shape))


def axis_columns(sweep, start: int, stop: int) -> dict[str, Any]:
    """The swept values of points start..stop-1.

    Parameters
    ----------
    sweep : Sweep
    start, stop : int
        The chunk's first point and the point after its last.

    Returns
    -------
    dict
        Axis field path -> its values at the points: an int64 or float array, or a list of names.
    """
    import numpy as np

    columns = {}
    for axis, index in zip(sweep.axes, point_indices(sweep, np.arange(start, stop))):
        if all(isinstance(value, int) and not isinstance(value, bool) for value in axis.values):
            columns[axis.parameter] = np.asarray(axis.values, dtype=np.int64)[index]
        elif all(isinstance(value, (int, float)) for value in axis.values):
            columns[axis.parameter] = np.asarray(axis.values, dtype=float)[index]
        else:
            columns[axis.parameter] = [axis.values[i] for i in index]
    return columns


def point_overrides(sweep, columns: dict, m: int) -> list[dict]:
    """The raw case values that set each of `m` points' swept values (quantity strings where they have units).

    Parameters
    ----------
    sweep : Sweep
    columns : dict
        `axis_columns` of the chunk.
    m : int
        Points in the chunk.

    Returns
    -------
    list of dict
        Per point, field path -> raw case value.
    """
    axes = {axis.parameter: axis for axis in sweep.axes}
    return [{path: axes[path].override(_python_scalar(values[i])) for path, values in columns.items()}
            for i in range(m)]


def _python_scalar(value):
    """A numpy scalar as the Python number it holds; anything else as it is."""
    if hasattr(value, "item"):
        return value.item()
    return value


# ------------------------------------------------------------------------------------------ worker tasks


@dataclass(frozen=True)
class BlockFailure:
    """A block evaluation that raised (the parent then solves the chunk one case at a time).

    Attributes
    ----------
    message : str
        The exception's type and text.
    """

    message: str


def block_task(command: str, plan, columns: dict):
    """Worker: a chunk through the solver's block route.

    Parameters
    ----------
    command : str
        The base command (registry name).
    plan : object
        The solver's block plan for the sweep (its `plan_block`).
    columns : dict
        `axis_columns` of the chunk.

    Returns
    -------
    tuple or BlockFailure
        The solver's (results, errors, warnings) of the chunk, or a BlockFailure if it raised.
    """
    entry = COMMANDS[command]
    try:
        return entry.resolve("solve_block")(plan, columns)
    except Exception as error:  # noqa: BLE001 - reported, and the chunk is redone point by point
        return BlockFailure(f"{type(error).__name__}: {error}")


def point_task(command: str, base_raw: dict, overrides: list[dict], runs_root: str | None = None) -> list[dict]:
    """Worker: each point of a chunk through the solver's solve_point; failures become error rows.

    Parameters
    ----------
    command : str
        The base command (registry name).
    base_raw : dict
        The normalised base case.
    overrides : list of dict
        Per point, field path -> raw case value (`point_overrides`).
    runs_root : str, optional
        The run store, for the model's `prepare` hook (bar2d: a K calibrated against a reference model, each
        point's reference and calibration cached there). Without it such a point is an error row.

    Returns
    -------
    list of dict
        Per point, its summary's scalars ('outer.inner' for nested ones), 'warnings' (the bounds, comma-separated,
        or None) and 'warning_messages' (bound -> message); or {'error': message} for a point that failed.
    """
    from pydantic import ValidationError

    from afms_cli.inputs.paths import set_path
    from afms_cli.inputs.validation import format_validation_error

    entry = COMMANDS[command]
    model_cls = entry.resolve("case_model")
    solve_point = entry.resolve("solve_point")
    rows = []
    for point in overrides:
        raw = copy.deepcopy(base_raw)
        for path, value in point.items():
            set_path(raw, path, value)
        try:
            case = model_cls.model_validate(raw)
        except ValidationError as error:
            rows.append({"error": "invalid case: " + "; ".join(format_validation_error(error, model_cls=model_cls))})
            continue
        try:
            if entry.prepare is not None and runs_root is not None:  # one worker: the sweep's workers are the parallelism
                case = entry.resolve("prepare")([case], runs_root, Execution(jobs=1), quiet)[0]
            result = solve_point(case)
        except AfmsError as error:
            rows.append({"error": str(error)})
            continue
        except Exception as error:  # noqa: BLE001 - a failed point is recorded, the sweep goes on
            rows.append({"error": f"{command} failed: {type(error).__name__}: {error}"})
            continue
        row = _flatten(result.summary)
        bad = [name for name, value in row.items() if isinstance(value, float) and not math.isfinite(value)]
        if bad:
            rows.append({"error": f"{command} produced non-finite {', '.join(bad)}"})
            continue
        row["warnings"] = ",".join(w.bound for w in result.warnings) or None
        row["warning_messages"] = {w.bound: w.message for w in result.warnings}
        rows.append(row)
    return rows


def _flatten(summary: dict) -> dict:
    """Scalar items of a point's summary, nested dicts of scalars as 'outer.inner'."""
    out = {}
    for key, value in summary.items():
        if isinstance(value, dict):
            for inner, item in value.items():
                if isinstance(item, (int, float, str, bool)) or item is None:
                    out[f"{key}.{inner}"] = item
        elif isinstance(value, (int, float, str, bool)) or value is None:
            out[key] = value
    return out


# ------------------------------------------------------------------------------------------ chunk tables


def chunk_table(sweep, start: int, stop: int, columns: dict, rows):
    """A chunk as a pyarrow Table: point, the swept values, the results, error, warnings.

    Parameters
    ----------
    sweep : Sweep
    start, stop : int
        The chunk's first point and the point after its last.
    columns : dict
        The swept values (`axis_columns`, or an optimisation's trial values).
    rows : tuple or list of dict
        A block task's (results, errors, warnings), or a point task's rows.

    Returns
    -------
    pyarrow.Table
        stop - start rows; the warnings' messages (bound -> message) as JSON in its metadata
        'afms.warning_messages'. A non-finite result is null.
    """
    import numpy as np
    import pyarrow as pa

    arrays: dict[str, Any] = {"point": pa.array(np.arange(start, stop, dtype=np.int64))}
    for path, values in columns.items():
        arrays[path] = pa.array(values)
    if isinstance(rows, tuple):  # block: (results, errors, warnings)
        results, errors, warnings = rows
        failed = np.array([error is not None for error in errors])
        for name, values in results.items():
            if name in arrays:
                continue
            values = np.asarray(values)
            mask = failed | (~np.isfinite(values) if values.dtype.kind == "f" else False)
            arrays[name] = pa.array(values, mask=mask if np.any(mask) else None)
        arrays["error"] = pa.array(errors, type=pa.string())
        arrays["warnings"] = pa.array(warnings["rows"], type=pa.string())
        messages = warnings["messages"]
    else:  # one row dict per point
        names: list[str] = []
        for row in rows:
            names.extend(name for name in row if name not in names and name not in ("error", "warnings", "warning_messages"))
        for name in names:
            if name in arrays:
                continue
            arrays[name] = _arrow_column([row.get(name) for row in rows])
        arrays["error"] = pa.array([row.get("error") for row in rows], type=pa.string())
        arrays["warnings"] = pa.array([row.get("warnings") for row in rows], type=pa.string())
        messages = {}
        for row in rows:
            for bound, message in (row.get("warning_messages") or {}).items():
                messages.setdefault(bound, message)
    table = pa.table(arrays)  # every column has the point column's length, or pyarrow refuses
    return table.replace_schema_metadata({"afms.warning_messages": json.dumps(messages)})


def _arrow_column(values: list):
    """A column of scalars (None -> null; NaN or infinity -> null)."""
    import pyarrow as pa

    cleaned = [None if isinstance(v, float) and not math.isfinite(v) else v for v in values]
    kinds = {type(v) for v in cleaned if v is not None}
    if kinds <= {int, float} and float in kinds:
        cleaned = [None if v is None else float(v) for v in cleaned]
    if len(kinds) > 1 and not kinds <= {int, float}:
        cleaned = [None if v is None else str(v) for v in cleaned]
    return pa.array(cleaned)


def concat_chunks(tables: list):
    """Chunk tables as one table sorted by point (their metadata dropped, columns missing in some made null).

    Parameters
    ----------
    tables : list of pyarrow.Table

    Returns
    -------
    pyarrow.Table
    """
    import pyarrow as pa

    table = pa.concat_tables([t.replace_schema_metadata(None) for t in tables], promote_options="permissive")
    return table.sort_by("point")


def warning_messages(folder: Path) -> dict[str, str]:
    """The warnings' messages of the chunk files in `folder` (bound -> the first message met, files in name order).

    Parameters
    ----------
    folder : Path
        A sweep's partial folder.

    Returns
    -------
    dict
    """
    import pyarrow.parquet as pq

    messages: dict[str, str] = {}
    for path in sorted(folder.glob("*.parquet")):
        raw = (pq.read_schema(path).metadata or {}).get(b"afms.warning_messages")
        if raw:
            for bound, message in json.loads(raw).items():
                messages.setdefault(bound, message)
    return messages
