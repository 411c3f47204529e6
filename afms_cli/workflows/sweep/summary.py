"""A sweep's run folder contents from its finished points: summary.json's result, the warnings, the tables.

The result has the number of points and of failed ones (the first FAILED_SHOWN named), the route, the
axes, the best point (ranked by the first of RANKING_KEYS the table has), an optimisation's optimum, the
timing and the reports' reductions (workflows.sweep.report). The tables are the sweep's (`sweep.parquet`)
and an optimisation's history, each with the swept parameters' units in its metadata.
"""

from __future__ import annotations

import json
from typing import Any

from afms_cli.engine.pipeline import Outcome
from afms_cli.engine.progress import Progress
from afms_cli.engine.tables import merge_warnings
from afms_cli.workflows.sweep.chunks import SweepPoints
from afms_cli.workflows.sweep.report import reductions

#: Name of the sweep's table in its run folder.
TABLE_FILE = "sweep.parquet"
#: Failed points named in the summary (all are in the table).
FAILED_SHOWN = 20
#: Headline results ranked to name the best point, in turn.
RANKING_KEYS = ("v_max_um_s", "v_um_s", "V_cs")


def run_outcome(sweep, points: SweepPoints, progress: Progress) -> Outcome:
    """The run folder's contents from the finished points: the table (with the axes' units), reports, warnings.

    Parameters
    ----------
    sweep : Sweep
    points : SweepPoints
    progress : callable
        Told when the reports cannot be reduced (the table is kept, the problem is in the result).

    Returns
    -------
    engine.pipeline.Outcome
        What the pipeline writes; its `reported` has 'points_computed' (this call's, never stored).
    """
    table = points.table
    result = _result(sweep, table, points)
    try:
        result["reports"] = reductions(sweep, table.to_pandas())
    except Exception as error:  # noqa: BLE001 - a reduction that cannot be made is reported, the table is kept
        result["reports"] = [{"problem": f"{type(error).__name__}: {error}"}]
        progress(f"warning: the reports could not be reduced ({type(error).__name__}: {error})")
    units = {axis.parameter: axis.unit for axis in sweep.axes} | {p.parameter: p.unit for p in sweep.parameters}
    with_units = {"afms.units": json.dumps(units)}
    tables = {TABLE_FILE.removesuffix(".parquet"): table.replace_schema_metadata(with_units)}
    if points.history is not None:
        tables["history"] = _arrow(points.history).replace_schema_metadata(with_units)
    return Outcome(result=result, tables=tables,
                   warnings=_warnings(table, points.messages) + _empty_reports(sweep, table),
                   texts=dict(points.texts), reported={"points_computed": points.computed})


def _arrow(columns: dict):
    """A table given as columns (name -> list or array) as a pyarrow.Table."""
    import pyarrow as pa

    return pa.table({name: pa.array(list(values) if isinstance(values, (list, tuple)) else values)
                     for name, values in columns.items()})


def _result(sweep, table, points: SweepPoints) -> dict:
    import pyarrow.compute as pc

    n = table.num_rows
    errors = table.column("error")
    failed_mask = pc.is_valid(errors)
    n_failed = int(pc.sum(failed_mask).as_py() or 0)
    result: dict[str, Any] = {
        "points": n,
        "points_failed": n_failed,
        "route": points.route,
        "axes": [{"parameter": axis.parameter, "unit": axis.unit, "values": len(axis.values),
                  "min": min(axis.values) if not isinstance(axis.values[0], str) else None,
                  "max": max(axis.values) if not isinstance(axis.values[0], str) else None} for axis in sweep.axes],
        "combine": sweep.combine if sweep.axes else None,
    }
    if n_failed:
        failed = table.filter(failed_mask).slice(0, FAILED_SHOWN).to_pylist()
        names = [axis.parameter for axis in sweep.axes] + [p.parameter for p in sweep.parameters]
        result["failed"] = [{"point": row["point"], **{name: row.get(name) for name in names}, "error": row["error"]}
                            for row in failed]
    rank = next((name for name in RANKING_KEYS if name in table.column_names), None)
    if rank is not None and n_failed < n:
        column = table.column(rank)
        index = pc.index(column, pc.max(column)).as_py()
        best = table.slice(index, 1).to_pylist()[0]
        result["best"] = {"ranked_by": rank, **{k: v for k, v in best.items() if v is not None}}
    if points.optimum is not None:
        result["optimum"] = points.optimum
    if points.timing is not None:
        result["timing"] = points.timing
    return result


def _warnings(table, messages: dict) -> list[dict]:
    """Validity warnings, once each, with the number of points that raised them."""
    return merge_warnings({"bound": bound, "message": messages.get(bound, bound)}
                          for item in table.column("warnings").to_pylist() for bound in (item or "").split(",") if bound)


def _empty_reports(sweep, table) -> list[dict]:
    """A warning for each report whose value no point has (e.g. thrust_N of untethered runs): nothing to draw."""
    empty = [f"report[{i}] ({report.value})" for i, report in enumerate(sweep.reports)
             if report.value not in table.column_names or table.column(report.value).null_count == table.num_rows]
    if not empty:
        return []
    return [{"bound": "empty_report", "message": f"{', '.join(empty)}: no point of the sweep has this value "
             "(a result only some cases report), so nothing is drawn", "points": table.num_rows}]
