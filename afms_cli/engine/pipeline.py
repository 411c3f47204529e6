"""Running a case file end to end: validate, look up the run store, solve, write, plot.

This is the layer the CLI and the importable functions of afms_cli.api call. Each point of a case
(its scan values x series) is solved by the command's solver; tables of all points are concatenated
with `series` and `scan_value` columns; the run folder holds case.yaml, the tables as Parquet (with
the case in their metadata), summary.json and the plots.
"""

from __future__ import annotations

import datetime as _dt
import json
import math
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable

from afms_cli import MODEL_VERSION, __version__
from afms_cli.errors import AfmsError, NotBuiltError, SolverError
from afms_cli.engine.provenance import code_digest
from afms_cli.engine.registry import SOLVERS, case_models
from afms_cli.engine.store import (
    SCHEMA_VERSION,
    SUMMARY_FILE,
    RunStore,
    atomic_write_text,
    case_key,
    read_table,
    run_metadata,
    write_table,
)

#: Summary keys tried in turn to rank the points of a scan (the best point's figures head the summary).
RANKING_KEYS = ("v_max_um_s", "v_um_s", "V_cs", "y0a_m")


@dataclass(frozen=True)
class RunResult:
    """A finished run, computed now or answered from the run store.

    Attributes
    ----------
    command : str
    run_dir : Path
    cached : bool
        True when the run store already held this case.
    case_hash : str
    summary : dict
        Contents of summary.json.
    """

    command: str
    run_dir: Path
    cached: bool
    case_hash: str
    summary: dict

    @property
    def result(self) -> dict:
        """The headline figures (summary.json's 'result')."""
        return self.summary["result"]

    @property
    def warnings(self) -> list[dict]:
        return self.summary.get("warnings", [])

    def payload(self) -> dict:
        """The JSON object `--json` prints."""
        return {"command": self.command, "run_dir": str(self.run_dir), "cached": self.cached,
                "case_hash": self.case_hash, "warnings": self.warnings, **self.result}

    def table(self, name: str):
        """One of the run's tables as a pandas DataFrame."""
        return read_table(self.run_dir / f"{name}.parquet")


def quiet(message: str) -> None:
    """A progress callback that says nothing."""
    return None


def run(command: str, case: str | Path | dict, *, runs_root: str | Path = "runs", force: bool = False,
        progress: Callable[[str], None] | None = None, detail: Callable[[str], None] | None = None) -> RunResult:
    """Run `command` on a case file (or mapping), or answer it from the run store.

    Parameters
    ----------
    command : str
        A subcommand of afms ('head', 'beam1d', ...).
    case : path or dict
    runs_root : path
        Root of the run store.
    force : bool
        Recompute even if the run store has this case.
    progress : callable, optional
        Receives progress messages (the CLI prints them on stderr).
    detail : callable, optional
        Receives a single point's step-by-step solver messages (the modes tried, each F_a iterate); the CLI
        passes them on with --verbose only.

    Raises
    ------
    CaseError
        The case cannot be run (nothing is written).
    SolverError
        A solver failed (nothing is written).
    """
    progress = progress or quiet
    entry = SOLVERS.get(command)
    if entry is None:
        raise NotBuiltError(f"unknown command {command!r}")
    if not entry.built:
        raise NotBuiltError(f"afms {command} is not built yet (issue #{entry.issue})")
    if entry.runner is not None:  # a command that runs itself (sweep)
        return entry.load("runner")(case, runs_root=runs_root, force=force, progress=progress)
    from afms_cli.inputs.expand import load_case

    loaded = load_case(case, entry.load("case_model"), entry.ignored_sections, others=case_models)
    normalised = loaded.normalised()
    key = case_key(command, loaded.identity())
    store = RunStore(runs_root)
    if (stored := stored_run(store, command, key, force)) is not None:
        return stored
    store.require_writable(command)

    solve_point = entry.load("solve_point")
    results = []
    many = len(loaded.points) > 1
    point_progress = quiet if many or detail is None else detail  # one bar for many points, not a line per point
    for point in _progress_bar(loaded.points, command, enabled=many and progress is not quiet):
        label = _point_label(point, loaded.scan_parameter)
        try:
            results.append(solve_point(point.case, point_progress))
        except SolverError as error:
            raise SolverError(f"{error} at {label}" if label else str(error)) from error
        except AfmsError:
            raise
        except Exception as error:  # numerical failure inside a solver: name the case
            raise SolverError(f"afms {command} failed for {label or 'the case'}: {type(error).__name__}: {error}") from error
    result = _assemble_result(loaded, results)
    tables = _assemble_tables(loaded, results, entry.best_point_tables, result.get("best_point"))
    summary = {
        **summary_header(command, key, case),
        "warnings": _warnings(results),
        "tables": sorted(tables),
        "result": result,
    }
    return write_run(store, command, key, normalised, tables, summary, progress, force)


def stored_run(store: RunStore, command: str, key: str, force: bool) -> RunResult | None:
    """The run the store already holds for this key (None if none, or with `force`)."""
    existing = store.find(command, key)
    if existing is None or force:
        return None
    return RunResult(command, existing, True, key, store.read_summary(existing))


def write_run(store: RunStore, command: str, key: str, normalised: dict, tables: dict, summary: dict,
              progress: Callable[[str], None], force: bool, case_file: str = "case.yaml",
              texts: dict[str, str] | None = None) -> RunResult:
    """Write a finished run as one folder, atomically: the normalised input, the tables, extra text files,
    the plots and summary.json (checked finite first). Every command that stores a run uses this.

    Parameters
    ----------
    normalised : dict
        The normalised input (written as `case_file`, and embedded in every table's metadata).
    tables : dict of name -> columns
    summary : dict
        summary.json without 'plots' (added here).
    texts : dict of file name -> text, optional
        Further files of the run (fitk's regression.yaml).
    """
    import yaml

    check_finite(summary["result"], command)
    metadata = run_metadata(command, key, normalised)
    with store.staging(command, key) as staged:
        atomic_write_text(staged / case_file, yaml.safe_dump(normalised, sort_keys=False, allow_unicode=True))
        for name, columns in tables.items():
            write_table(staged / f"{name}.parquet", columns, metadata)
        for name, text in (texts or {}).items():
            atomic_write_text(staged / name, text)
        summary["plots"] = draw_plots(SOLVERS[command], staged, summary, progress)
        atomic_write_text(staged / SUMMARY_FILE, json.dumps(summary, indent=1, allow_nan=False))
        final = store.commit(staged, command, key, replace=force)
    return RunResult(command, final, False, key, store.read_summary(final))


def summary_header(command: str, key: str, source) -> dict:
    """What every summary.json starts with: the command, the key, the versions, when, from which file."""
    return {
        "command": command,
        "case_hash": key,
        "afms_version": __version__,
        "model_version": MODEL_VERSION,
        "code_digest": code_digest(),
        "schema_version": SCHEMA_VERSION,
        "created_utc": _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds"),
        "source": None if isinstance(source, dict) else str(source),
    }


def _progress_bar(points, command: str, enabled: bool):
    """The points, with a tqdm bar on stderr (points done, rate, time left) when stderr is a terminal."""
    if not enabled:
        return points
    from tqdm import tqdm

    return tqdm(points, desc=f"afms {command}", unit="point", file=sys.stderr, disable=None, leave=False)


def _point_label(point, scan_parameter: str | None) -> str:
    parts = []
    if point.series is not None:
        parts.append(f"series '{point.series}'")
    if scan_parameter is not None:
        parts.append(f"{scan_parameter} = {point.scan_value}")
    return ", ".join(parts)


def _assemble_tables(loaded, results, best_point_tables=(), best=None) -> dict[str, dict[str, Any]]:
    """Concatenate each named table over points, with series / scan_value columns when they vary.

    Tables named in `best_point_tables` are kept for one scan value per series: the best point's.
    """
    has_series = any(point.series is not None for point in loaded.points)
    has_scan = loaded.scan_parameter is not None
    names = []
    for result in results:
        names.extend(name for name in result.tables if name not in names)
    tables: dict[str, dict[str, Any]] = {}
    for name in names:
        columns: dict[str, list] = {}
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
                columns.setdefault(column, []).extend(list(values))
        tables[name] = {column: table_column(values) for column, values in columns.items()}
    if len(loaded.points) > 1:
        rows = [_scalar_items(result.summary) for result in results]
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


def resumable_map(function: Callable, arguments: list[tuple], jobs: int, partial: Path | None,
                  progress: Callable[[str], None], what: str) -> list:
    """function(*arguments[i]) for every i, in order (joblib loky when jobs > 1), each answer kept in `partial`
    (pickled, atomically) as it arrives; answers already there are not computed again, so an interrupted
    run resumes. The caller names `partial` by the run key (the code digest is in it) and removes it
    once the run is committed, or when the run fails for good. `what` names the items in the message.
    """
    import pickle

    from afms_cli.engine.store import atomic_write_bytes

    answers: dict[int, Any] = {}
    if partial is not None:
        partial.mkdir(parents=True, exist_ok=True)
        for i in range(len(arguments)):
            stored = partial / f"row-{i:05d}.pkl"
            if stored.is_file():
                answers[i] = pickle.loads(stored.read_bytes())  # written by this code version (the key)
        if answers:
            progress(f"{what}: {len(answers)} of {len(arguments)} done before; resuming")
    todo = [i for i in range(len(arguments)) if i not in answers]

    def keep(i: int, answer) -> None:
        answers[i] = answer
        if partial is not None:
            atomic_write_bytes(partial / f"row-{i:05d}.pkl", pickle.dumps(answer))

    if jobs > 1 and len(todo) > 1:
        from joblib import Parallel, delayed

        results = Parallel(n_jobs=min(jobs, len(todo)), backend="loky", return_as="generator")(
            delayed(_indexed)(function, i, arguments[i]) for i in todo)
        for i, answer in quietly_closed(results):
            keep(i, answer)
    else:
        for i in todo:
            keep(i, function(*arguments[i]))
    return [answers[i] for i in range(len(arguments))]


def quietly_closed(results):
    """The items of a joblib result generator; if the loop stops early (Ctrl-C, a failed item), the generator
    is closed here, without joblib's "N tasks ... have been cancelled" warning on stderr."""
    import warnings

    try:
        for item in results:  # not `yield from`, which would pass close() on to joblib before the filter is set
            yield item
    finally:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", UserWarning)
            results.close()


def _indexed(function: Callable, i: int, arguments: tuple) -> tuple[int, Any]:
    return i, function(*arguments)


def table_column(values: list):
    """A list as a numpy array when it is purely numeric and complete, else as a list (None -> null)."""
    import numpy as np

    if all(isinstance(v, (int, float, np.integer, np.floating)) and not isinstance(v, bool) for v in values):
        array = np.asarray(values, dtype=float if any(isinstance(v, (float, np.floating)) for v in values) else int)
        if array.dtype.kind == "f" and not np.all(np.isfinite(array)):
            raise SolverError("a result column holds NaN or infinity; nothing was written")
        return array
    return values


def _scalar_items(summary: dict) -> dict:
    return {key: value for key, value in summary.items() if isinstance(value, (int, float, str, bool)) or value is None}


def _assemble_result(loaded, results) -> dict:
    if len(results) == 1:
        return results[0].summary
    points = []
    for point, result in zip(loaded.points, results):
        row = {"series": point.series, "scan_value": point.scan_value}
        row.update(_scalar_items(result.summary))
        points.append(row)
    rank_key = next((key for key in RANKING_KEYS if key in results[0].summary), None)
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


def _warnings(results) -> list[dict]:
    """Validity warnings, each once, with how many points raised it."""
    seen: dict[str, dict] = {}
    for result in results:
        for warning in result.warnings:
            item = seen.setdefault(warning.bound, {**warning.as_dict(), "points": 0})
            item["points"] += 1
    return list(seen.values())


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


def draw_plots(entry, folder: Path, summary: dict, progress) -> list[str]:
    """Draw the run's plots from its files; a plotting failure is reported, never loses the results."""
    if entry.plot is None:
        return []
    try:
        return entry.load("plot")(folder, summary)
    except Exception as error:  # noqa: BLE001 - plots are secondary to results
        progress(f"warning: plots could not be drawn ({type(error).__name__}: {error})")
        return []
