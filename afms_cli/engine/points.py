"""A point model's run: a case file's points (scan values x series), each solved by the model, assembled.

These are the `load_input`, `compute` and `describe` of every ModelCommand (head, beam1d, bar2d): the
case is validated and expanded into points (inputs.expand), each point is solved by the entry's
`solve_point`, and tables of all points are concatenated with `series` and `scan_value` columns; a scan's
best point (by the entry's `ranking_keys`) heads the summary.
"""

from __future__ import annotations

import math
from typing import Any

from afms_cli.engine.pipeline import Outcome, RunContext
from afms_cli.engine.progress import progress_bar, quiet
from afms_cli.engine.registry import ModelCommand, case_models
from afms_cli.engine.tables import merge_warnings, scalar_items, table_column
from afms_cli.errors import AfmsError, SolverError


def load_points(source, context: RunContext):
    """The validated case and its points (inputs.expand.LoadedCase); CaseError naming each bad field."""
    from afms_cli.inputs.expand import load_case

    entry = context.command
    return load_case(source, entry.resolve("case_model"), entry.ignored_sections, others=case_models)


def solve_points(loaded, context: RunContext) -> Outcome:
    """Every point solved by the model's solve_point; SolverError naming the point that failed."""
    entry: ModelCommand = context.command
    solve_point = entry.resolve("solve_point")
    cases = prepared_cases(entry, [point.case for point in loaded.points], context)
    results = []
    many = len(loaded.points) > 1
    point_progress = quiet if many or context.detail is None else context.detail  # one bar, not a line per point
    for point in progress_bar(loaded.points, what=f"afms {entry.name}", unit="point",
                              enabled=many and context.progress is not quiet):
        label = point_label(point, loaded.scan_parameter)
        try:
            results.append(solve_point(cases[len(results)], point_progress))
        except SolverError as error:
            raise SolverError(f"{error} at {label}" if label else str(error)) from error
        except AfmsError:
            raise
        except Exception as error:  # numerical failure inside a solver: name the case
            raise SolverError(f"afms {entry.name} failed for {label or 'the case'}: {type(error).__name__}: {error}") \
                from error
    result = assemble_result(loaded, results, entry.ranking_keys)
    tables = assemble_tables(loaded, results, entry.best_point_tables, result.get("best_point"))
    warnings = merge_warnings(warning.as_dict() for point in results for warning in point.warnings)
    return Outcome(result=result, tables=tables, warnings=warnings)


def prepared_cases(entry: ModelCommand, cases: list, context: RunContext) -> list:
    """The cases after the model's `prepare` hook (what must be computed first, e.g. a calibrated K), or as given.

    Parameters
    ----------
    entry : ModelCommand
    cases : list of validated cases
    context : RunContext
        Its store's root, its options (jobs, backend, scheduler: one worker when the command has none) and
        progress.
    """
    if entry.prepare is None:
        return list(cases)
    from afms_cli.engine.parallel import Execution

    options = context.options
    execution = Execution(jobs=options.get("jobs", 1), backend=options.get("backend", "loky"),
                          scheduler=options.get("scheduler"))
    return entry.resolve("prepare")(cases, context.store.root, execution, context.progress)


def describe_points(result: dict, entry: ModelCommand) -> list[str]:
    """The headline line the CLI prints: the entry's shown keys that the result has."""
    from afms_cli.models.base import headline

    return headline(result, entry.shown_keys)


def point_label(point, scan_parameter: str | None) -> str:
    """'series 'x', parameter = value' naming one point in messages."""
    parts = []
    if point.series is not None:
        parts.append(f"series '{point.series}'")
    if scan_parameter is not None:
        parts.append(f"{scan_parameter} = {point.scan_value}")
    return ", ".join(parts)


def assemble_tables(loaded, results, best_point_tables=(), best=None) -> dict[str, dict[str, Any]]:
    """Concatenate each named table over points, with series / scan_value columns when they vary.

    Tables named in `best_point_tables` are kept for one scan value per series: the best point's. A
    column that only some points' tables have (a bar2d series that changes N: its trajectory has more
    bar angles) is null in the others' rows.
    """
    has_series = any(point.series is not None for point in loaded.points)
    has_scan = loaded.scan_parameter is not None
    names = []
    for result in results:
        names.extend(name for name in result.tables if name not in names)
    tables: dict[str, dict[str, Any]] = {}
    for name in names:
        columns: dict[str, list] = {}
        rows_so_far = 0
        for point, result in zip(loaded.points, results):
            table = result.tables.get(name)
            if table is None:
                continue
            if best is not None and has_scan and name in best_point_tables and point.scan_value != best["scan_value"]:
                continue
            length = len(next(iter(table.values())))
            if has_series:
                columns.setdefault("series", []).extend([point.series] * length)
            if has_scan:
                columns.setdefault("scan_value", []).extend([point.scan_value] * length)
            for column, values in table.items():
                columns.setdefault(column, [None] * rows_so_far).extend(list(values))
            rows_so_far += length
            for column, values in columns.items():
                if len(values) < rows_so_far:  # this point's table lacks the column
                    values.extend([None] * (rows_so_far - len(values)))
        tables[name] = {column: table_column(values) for column, values in columns.items()}
    if len(loaded.points) > 1:
        rows = [scalar_items(result.summary) for result in results]
        keys = []
        for row in rows:
            keys.extend(key for key in row if key not in keys)
        points: dict[str, list] = {}
        if has_series:
            points["series"] = [point.series for point in loaded.points]
        if has_scan:
            points["scan_value"] = [point.scan_value for point in loaded.points]
        for key in keys:
            points[key] = [row.get(key) for row in rows]
        tables["points"] = {column: table_column(values) for column, values in points.items()}
    return tables


def assemble_result(loaded, results, ranking_keys: tuple[str, ...]) -> dict:
    """One point's summary as it is; for many points, the best one's, with a 'points' list of all."""
    if len(results) == 1:
        return results[0].summary
    points = []
    for point, result in zip(loaded.points, results):
        row = {"series": point.series, "scan_value": point.scan_value}
        row.update(scalar_items(result.summary))
        points.append(row)
    rank_key = next((key for key in ranking_keys if key in results[0].summary), None)
    best_index = 0
    if rank_key is not None:
        best_index = max(range(len(results)), key=lambda i: results[i].summary.get(rank_key) or -math.inf)
    best = dict(results[best_index].summary)
    best["best_point"] = {"series": loaded.points[best_index].series, "scan_value": loaded.points[best_index].scan_value,
                          "ranked_by": rank_key}
    best["scan_parameter"] = loaded.scan_parameter
    best["scan_unit"] = loaded.scan_unit
    best["points"] = points
    return best
