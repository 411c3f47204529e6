"""Running a sweep file: points in chunks, in parallel, stored as they finish, resumed after a stop.

A sweep (afms_cli.workflows.sweep.case) is a base case of a built command and either axes (grid or zip) or an
optimisation. Its run folder is `runs/sweep/<key>/` with the key of the normalised sweep (as for every
run). While it runs, finished chunks are written one Parquet file each, atomically, to
`runs/sweep/.partial-<key>/`; a sweep stopped at any moment (Ctrl-C, a killed process) starts again
from the chunks there, and the finished table is the same as an uninterrupted run's. A file lock
(`.locks/<key>`, flock, released by the system when a process dies) lets one process run a given sweep
at a time; a second one waits and then answers from the run store.

Points are solved by the base command's solver: all of a chunk at once through the registry's
`solve_block` when the solver has one and accepts the sweep (beam1d's uniform closed form), else one
case at a time through its `solve_point`. Chunks go to joblib (loky processes, `jobs` workers) or to
a Dask cluster through joblib's dask backend. A point that fails is kept in the table with its error
message and null results; it never stops the sweep.

An optimisation runs scipy's differential_evolution (seeded, updating='deferred'): each generation's
population is one chunk, evaluated in parallel like sweep points; a resumed optimisation replays the
same seeded sequence and takes the stored evaluations instead of recomputing them.
"""

from __future__ import annotations

import copy
import json
import math
import sys
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from afms_cli.errors import AfmsError, CaseError, shorten
from afms_cli.engine.registry import COMMANDS, ModelCommand, case_models, model_commands
from afms_cli.engine.parallel import quietly_closed
from afms_cli.engine.pipeline import Outcome as PipelineOutcome
from afms_cli.engine.pipeline import RunResult
from afms_cli.engine.progress import quiet
from afms_cli.engine.store import RunStore, atomic_write_text, case_key, run_metadata, write_arrow_table

#: Name of the sweep's table in its run folder.
TABLE_FILE = "sweep.parquet"
#: Points per chunk when the solver takes blocks, and the most per chunk one case at a time.
BLOCK_CHUNK = 8192
POINT_CHUNK_MAX = 64
#: Chunks a point-by-point sweep is cut into at least (so a stop loses little and the bar moves).
POINT_CHUNKS_MIN = 256
#: Probe points the block planner sees (seeded sample; plus the corners of the axes).
PROBE_POINTS = 2048
PROBE_SEED = 20261214
#: Failed points named in the summary (all are in the table).
FAILED_SHOWN = 20
#: Headline results ranked to name the best point, in turn.
RANKING_KEYS = ("v_max_um_s", "v_um_s", "V_cs")
BACKENDS = ("loky", "dask")


@dataclass(frozen=True)
class Execution:
    """How chunks are executed (none of this changes a result, so none of it is in the key).

    Attributes
    ----------
    jobs : int
        Workers (processes for loky; ignored by dask, whose cluster decides).
    backend : {'loky', 'dask'}
    scheduler : str or None
        Address of the Dask scheduler ('tcp://host:8786'), for backend 'dask'.
    """

    jobs: int = 2
    backend: str = "loky"
    scheduler: str | None = None


@dataclass(frozen=True)
class LoadedSweep:
    """A validated sweep file (workflows.sweep.case.Sweep) and how its chunks are executed."""

    sweep: Any
    execution: Execution
    case_file: str = "case.yaml"

    def identity(self) -> dict:
        """The run folder's identity: the points and the reports (the points alone key the chunks)."""
        return self.sweep.identity(with_reports=True)

    def normalised(self) -> dict:
        """The normalised sweep file (itself a valid sweep file)."""
        return self.sweep.normalised()


def load_input(source: str | Path | dict, context) -> LoadedSweep:
    """The pipeline's load step: the sweep file validated, the execution options checked.

    Raises
    ------
    CaseError
        Bad sweep file or options (nothing is written).
    """
    from afms_cli.workflows.sweep.case import load_sweep

    execution = Execution(**context.options)
    if execution.backend not in BACKENDS:
        raise CaseError(f"backend (--backend): must be one of {', '.join(BACKENDS)}, got {execution.backend!r}")
    if execution.backend == "dask" and not execution.scheduler:
        raise CaseError("--backend dask needs --scheduler ADDRESS (the Dask scheduler, e.g. tcp://host:8786)")
    return LoadedSweep(load_sweep(source, _case_model, _ignored_sections, _result_keys, others=case_models), execution)


def compute(loaded: LoadedSweep, context) -> PipelineOutcome:
    """The pipeline's compute step: every point in chunks (resumed from the partial folder), or the optimisation.

    One process at a time computes a given sweep (a file lock, held until the pipeline has written the run);
    a second one waits and is answered by the first's run folder.

    Raises
    ------
    CaseError
        An unreachable Dask scheduler (nothing is written).
    """
    sweep, execution, store, key, progress = loaded.sweep, loaded.execution, context.store, context.key, context.progress
    points_key = case_key("sweep", sweep.identity())  # the points: chunks, lock, the table
    folder = store.root / "sweep"
    executor = context.resources.enter_context(_executor(execution))  # connects to Dask first: a failure writes nothing
    (folder / ".locks").mkdir(parents=True, exist_ok=True)
    context.resources.enter_context(_exclusive(folder / ".locks" / points_key, progress))
    partial = context.partial(points_key, keep_on_failure=True)
    existing = store.find("sweep", key)
    if existing is not None and not context.force:  # another process finished it while we waited
        return PipelineOutcome(result={}, answered_by=existing)
    _remove_stale_staging(folder, key)
    metadata = run_metadata("sweep", key, sweep.normalised())
    started = time.perf_counter()
    reused = None if context.force else _finished_points(store, points_key)
    if reused is not None:  # the same points with other reports: re-report the stored table
        progress(f"the points are stored in {reused}; drawing the reports again")
        outcome = _reuse(reused)
    else:
        partial.mkdir(exist_ok=True)
        if sweep.optimisation is not None:
            from afms_cli.workflows.sweep.optimise import optimise

            outcome = optimise(sweep, partial, metadata, executor, progress)
        else:
            outcome = _run_points(sweep, partial, metadata, executor, progress)
    outcome.extra.setdefault("result", {})["timing"] = {
        "jobs": execution.jobs if execution.backend == "loky" else None, "backend": execution.backend,
        "points_s": time.perf_counter() - started}
    context.after_commit.append(lambda final: atomic_write_text(_points_index(store, points_key), final.name))
    return _finished(sweep, outcome, progress)


def present(result: RunResult, reported: dict | None) -> RunResult:
    """The answer as `afms sweep` gives it: how many points were computed now and stored before, the table's path.

    These describe this call, not the run, so they are not in summary.json (`reported` is None for a cached
    answer: nothing was computed now).
    """
    computed = (reported or {}).get("points_computed", 0)
    answer = dict(result.result)
    answer["points_computed"] = computed
    answer["points_cached"] = answer["points"] - computed
    answer["table"] = str(result.run_dir / TABLE_FILE)
    return RunResult(result.command, result.run_dir, result.cached, result.case_hash, {**result.summary, "result": answer})


def _points_index(store: RunStore, points_key: str) -> Path:
    """The file naming the last finished run folder of these points (whatever its reports)."""
    index = store.root / "sweep" / ".points"
    index.mkdir(parents=True, exist_ok=True)
    return index / points_key


def _finished_points(store: RunStore, points_key: str) -> Path | None:
    """A finished run folder holding these points, if any."""
    index = store.root / "sweep" / ".points" / points_key
    if not index.is_file():
        return None
    folder = store.find("sweep", index.read_text().strip())
    return folder if folder is not None and (folder / TABLE_FILE).is_file() else None


def _reuse(folder: Path) -> "Outcome":
    """The Outcome of a finished run folder (its table, route, warnings, optimum), to report it again."""
    import pyarrow.parquet as pq

    from afms_cli.engine.store import read_table

    summary = RunStore.read_summary(folder)
    result = summary["result"]
    table = pq.read_table(folder / TABLE_FILE).replace_schema_metadata(None)
    extra: dict = {"result": {}, "tables": {}, "files": {}}
    if "optimum" in result:
        extra["result"]["optimum"] = result["optimum"]
        if (folder / "history.parquet").is_file():
            extra["tables"]["history"] = {k: v.tolist() for k, v in read_table(folder / "history.parquet").items()}
        for name in ("optimum.yaml",):
            if (folder / name).is_file():
                extra["files"][name] = (folder / name).read_text()
    messages = {w["bound"]: w["message"] for w in summary.get("warnings", [])}
    return Outcome(table, 0, table.num_rows, result["route"], messages, extra)


def _remove_partial(partial: Path) -> None:
    import shutil

    if partial.exists():
        shutil.rmtree(partial, ignore_errors=True)


# ---------------------------------------------------------------------------------------------- points


@dataclass
class Outcome:
    """A sweep's finished points, before they are written as its run folder."""

    table: Any  # pyarrow.Table, sorted by point
    computed: int
    cached: int
    route: dict
    messages: dict
    extra: dict


def _run_points(sweep, partial: Path, metadata: dict, executor, progress) -> Outcome:
    import pyarrow.parquet as pq

    n = sweep.n_points
    entry = COMMANDS[sweep.command]
    plan = _block_plan(entry, sweep, progress)
    size = _chunk_size(sweep, plan is not None)
    chunks = [(index, start, min(n, start + size)) for index, start in enumerate(range(0, n, size))]
    _check_manifest(partial, {"points": n, "chunk_points": size, "route": "block" if plan is not None else "point"},
                    progress)
    done = {index for index, _, _ in chunks if (partial / _chunk_name(index)).is_file()}
    cached = sum(stop - start for index, start, stop in chunks if index in done)
    todo = [chunk for chunk in chunks if chunk[0] not in done]
    if cached:
        progress(f"resuming: {cached} of {n} points are stored, {n - cached} to go")
    tasks = []
    for index, start, stop in todo:
        columns = _axis_columns(sweep, start, stop)
        if plan is not None:
            tasks.append((index, start, stop, columns, (_block_task, (sweep.command, plan, columns))))
        else:
            overrides = _overrides(sweep, columns, stop - start)
            tasks.append((index, start, stop, columns, (_point_task, (sweep.command, sweep.base_raw, overrides))))
    bar = _bar(n, cached, progress)
    try:
        for (index, start, stop, columns), rows in executor.map(tasks):
            if isinstance(rows, BlockFailure):  # isolate the failing points: this chunk one case at a time
                progress(f"block route failed on points {start}-{stop - 1} ({rows.message}); solving them one at a time")
                rows = _point_task(sweep.command, sweep.base_raw, _overrides(sweep, columns, stop - start))
            table = _chunk_table(sweep, start, stop, columns, rows)
            write_arrow_table(partial / _chunk_name(index), table, metadata)
            bar.update(stop - start)
    finally:
        bar.close()
    tables = []
    for index, _, _ in chunks:
        tables.append(pq.read_table(partial / _chunk_name(index)))
    table = _concat(tables)
    messages = _messages_from(partial)
    route = plan.describe() if plan is not None else {"route": f"{sweep.command} solve_point, one case at a time"}
    return Outcome(table, n - cached, cached, route, messages, {})


def _check_manifest(partial: Path, plan: dict, progress) -> None:
    """Stored chunks are used only under the chunk plan they were written with (else they are dropped)."""
    manifest = partial / "plan.json"
    if manifest.is_file():
        stored = json.loads(manifest.read_text())
        if stored == plan:
            return
        progress(f"the stored chunks were cut differently ({stored} against {plan}); computing them again")
        for chunk in partial.glob("chunk-*.parquet"):
            chunk.unlink()
    atomic_write_text(manifest, json.dumps(plan, sort_keys=True))


def _chunk_name(index: int) -> str:
    return f"chunk-{index:07d}.parquet"


def _chunk_size(sweep, block: bool) -> int:
    if sweep.chunk_points != "auto":
        return int(sweep.chunk_points)
    if block:
        return BLOCK_CHUNK
    return max(1, min(POINT_CHUNK_MAX, sweep.n_points // POINT_CHUNKS_MIN))


def _axis_columns(sweep, start: int, stop: int) -> dict[str, Any]:
    """The swept values of points start..stop-1, one array (or list of names) per axis."""
    import numpy as np

    columns = {}
    for axis, index in zip(sweep.axes, _indices_of(sweep, np.arange(start, stop))):
        if all(isinstance(value, int) and not isinstance(value, bool) for value in axis.values):
            columns[axis.parameter] = np.asarray(axis.values, dtype=np.int64)[index]
        elif all(isinstance(value, (int, float)) for value in axis.values):
            columns[axis.parameter] = np.asarray(axis.values, dtype=float)[index]
        else:
            columns[axis.parameter] = [axis.values[i] for i in index]
    return columns


def _overrides(sweep, columns: dict, m: int) -> list[dict]:
    axes = {axis.parameter: axis for axis in sweep.axes}
    out = []
    for i in range(m):
        out.append({path: axes[path].override(_plain(values[i])) for path, values in columns.items()})
    return out


def _plain(value):
    if hasattr(value, "item"):
        return value.item()
    return value


def _block_plan(entry, sweep, progress):
    """The solver's block plan for this sweep, or None (then points go one at a time)."""
    if not getattr(entry, "solve_block", None) or sweep.route == "point":
        return None
    import numpy as np

    n = sweep.n_points
    rng = np.random.default_rng(PROBE_SEED)
    sample = np.sort(rng.choice(n, size=min(n, PROBE_POINTS), replace=False))
    if sweep.combine == "zip":
        corners = np.array(sorted({0, n - 1}))
    else:
        import itertools

        ends = [sorted({0, size - 1}) for size in sweep.shape]
        corners = np.array([np.ravel_multi_index(index, sweep.shape) for index in itertools.product(*ends)])
    probe_index = np.union1d(sample, corners)
    probe = {}
    for axis, index in zip(sweep.axes, _indices_of(sweep, probe_index)):
        if not all(isinstance(value, (int, float)) for value in axis.values):
            return None
        probe[axis.parameter] = np.asarray(axis.values, dtype=float)[index]
    try:
        plan = entry.resolve("plan_block")(sweep.base, probe)
    except Exception as error:  # noqa: BLE001 - the point route still works; say why the block route does not
        progress(f"block route unavailable ({type(error).__name__}: {error}); solving one case at a time")
        return None
    if plan is not None:
        progress("block route: " + ", ".join(f"{k} = {v:.3g}" if isinstance(v, float) else f"{k} = {v}"
                                             for k, v in plan.describe().items()))
    return plan


def _indices_of(sweep, flat):
    """Per axis, the index of each point's value (C order: the last axis varies fastest)."""
    import numpy as np

    if sweep.combine == "zip":
        return [flat for _ in sweep.axes]
    return list(np.unravel_index(flat, sweep.shape))


def _chunk_table(sweep, start: int, stop: int, columns: dict, rows):
    """A chunk as a pyarrow Table: point, the swept values, the results, error, warnings."""
    import numpy as np
    import pyarrow as pa

    m = stop - start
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
    table = pa.table(arrays)
    assert table.num_rows == m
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


def _concat(tables):
    import pyarrow as pa

    table = pa.concat_tables([t.replace_schema_metadata(None) for t in tables], promote_options="permissive")
    return table.sort_by("point")


def _messages_from(partial: Path) -> dict:
    import pyarrow.parquet as pq

    messages: dict[str, str] = {}
    for path in sorted(partial.glob("*.parquet")):
        raw = (pq.read_schema(path).metadata or {}).get(b"afms.warning_messages")
        if raw:
            for bound, message in json.loads(raw).items():
                messages.setdefault(bound, message)
    return messages


# ------------------------------------------------------------------------------------ worker tasks


@dataclass(frozen=True)
class BlockFailure:
    """A block evaluation that raised (the parent then solves the chunk one case at a time)."""

    message: str


def _block_task(command: str, plan, columns: dict):
    """Worker: a chunk through the solver's block route (a BlockFailure if it raises)."""
    entry = COMMANDS[command]
    try:
        return entry.resolve("solve_block")(plan, columns)
    except Exception as error:  # noqa: BLE001 - reported, and the chunk is redone point by point
        return BlockFailure(f"{type(error).__name__}: {error}")


def _point_task(command: str, base_raw: dict, overrides: list[dict]) -> list[dict]:
    """Worker: each point of a chunk through the solver's solve_point; failures become error rows."""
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


# ------------------------------------------------------------------------------------------ executors


class _Executor:
    """Maps tasks over joblib (loky or dask); yields (task head, result) as chunks finish."""

    def __init__(self, execution: Execution):
        self.execution = execution
        self.client = None

    def map(self, tasks):
        from joblib import Parallel, delayed

        if not tasks:
            return
        heads = [task[:4] for task in tasks]
        calls = [delayed(_call_indexed)(i, fn, args) for i, (*_, (fn, args)) in enumerate(tasks)]
        if self.execution.backend == "dask":
            from joblib import parallel_config

            with parallel_config(backend="dask"):
                for i, result in quietly_closed(Parallel(n_jobs=-1, return_as="generator_unordered", batch_size=1)(calls)):
                    yield heads[i], result
            return
        jobs = min(self.execution.jobs, len(tasks))
        if jobs == 1:
            for i, (*_, (fn, args)) in enumerate(tasks):
                yield heads[i], fn(*args)
            return
        for i, result in quietly_closed(Parallel(n_jobs=jobs, backend="loky", return_as="generator_unordered",
                                                 batch_size=1)(calls)):
            yield heads[i], result

    def map_list(self, fn, argument_lists: list) -> list:
        """Run fn(*args) for each args, in parallel; results in order."""
        tasks = [(i, 0, 0, None, (fn, args)) for i, args in enumerate(argument_lists)]
        out = [None] * len(tasks)
        for head, result in self.map(tasks):
            out[head[0]] = result
        return out


def _call_indexed(i: int, fn, args):
    return i, fn(*args)


class _executor:
    """Context manager: an _Executor, with a Dask client connected for backend 'dask'."""

    def __init__(self, execution: Execution):
        self.executor = _Executor(execution)

    def __enter__(self) -> _Executor:
        execution = self.executor.execution
        if execution.backend == "dask":
            try:
                from dask.distributed import Client
            except ImportError:
                raise CaseError("--backend dask needs the optional dask extra: pip install 'afms-cli[dask]'") from None
            try:
                self.executor.client = Client(execution.scheduler, timeout="10s")
            except Exception as error:  # noqa: BLE001 - connection failures come in many types
                raise CaseError(f"--scheduler {execution.scheduler}: cannot connect to a Dask scheduler there "
                                f"({shorten(str(error) or type(error).__name__)}); start one (dask scheduler) or "
                                "check the address") from None
        return self.executor

    def __exit__(self, *exc) -> None:
        if self.executor.client is not None:
            self.executor.client.close()


# ------------------------------------------------------------------------------------------ finishing


def _finished(sweep, outcome: Outcome, progress) -> PipelineOutcome:
    """The run folder's contents from the finished points: the table (with the axes' units), reports, warnings."""
    from afms_cli.workflows.sweep.report import reductions

    table = outcome.table
    result = _result(sweep, table, outcome)
    try:
        result["reports"] = reductions(sweep, table.to_pandas())
    except Exception as error:  # noqa: BLE001 - a reduction that cannot be made is reported, the table is kept
        result["reports"] = [{"problem": f"{type(error).__name__}: {error}"}]
        progress(f"warning: the reports could not be reduced ({type(error).__name__}: {error})")
    units = {axis.parameter: axis.unit for axis in sweep.axes} | {p.parameter: p.unit for p in sweep.parameters}
    with_units = {"afms.units": json.dumps(units)}
    tables = {TABLE_FILE.removesuffix(".parquet"): table.replace_schema_metadata(with_units)}
    for name, columns in outcome.extra.get("tables", {}).items():
        tables[name] = _arrow(columns).replace_schema_metadata(with_units)
    return PipelineOutcome(result=result, tables=tables,
                           warnings=_warnings(table, outcome.messages) + _empty_reports(sweep, table),
                           texts=dict(outcome.extra.get("files", {})), reported={"points_computed": outcome.computed})


def _arrow(columns: dict):
    """A table given as columns (name -> list or array) as a pyarrow.Table."""
    import pyarrow as pa

    return pa.table({name: pa.array(list(values) if isinstance(values, (list, tuple)) else values)
                     for name, values in columns.items()})


def _result(sweep, table, outcome: Outcome) -> dict:
    import pyarrow.compute as pc

    n = table.num_rows
    errors = table.column("error")
    failed_mask = pc.is_valid(errors)
    n_failed = int(pc.sum(failed_mask).as_py() or 0)
    result: dict[str, Any] = {
        "points": n,
        "points_failed": n_failed,
        "route": outcome.route,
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
        import pyarrow.compute as pc

        column = table.column(rank)
        index = pc.index(column, pc.max(column)).as_py()
        best = table.slice(index, 1).to_pylist()[0]
        result["best"] = {"ranked_by": rank, **{k: v for k, v in best.items() if v is not None}}
    result.update(outcome.extra.get("result", {}))
    return result


def _warnings(table, messages: dict) -> list[dict]:
    """Validity warnings, once each, with the number of points that raised them."""
    counts: dict[str, int] = {}
    for item in table.column("warnings").to_pylist():
        for bound in (item or "").split(","):
            if bound:
                counts[bound] = counts.get(bound, 0) + 1
    return [{"bound": bound, "message": messages.get(bound, bound), "points": count} for bound, count in counts.items()]


def _empty_reports(sweep, table) -> list[dict]:
    """A warning for each report whose value no point has (e.g. thrust_N of untethered runs): nothing to draw."""
    empty = [f"report[{i}] ({report.value})" for i, report in enumerate(sweep.reports)
             if report.value not in table.column_names or table.column(report.value).null_count == table.num_rows]
    if not empty:
        return []
    return [{"bound": "empty_report", "message": f"{', '.join(empty)}: no point of the sweep has this value "
             "(a result only some cases report), so nothing is drawn", "points": table.num_rows}]


# --------------------------------------------------------------------------------------------- helpers


def _case_model(command: str):
    entry = COMMANDS.get(command)
    if entry is None:
        known = ", ".join(model_commands())
        raise CaseError(f"command: '{command}' is not a solver a sweep can run (built: {known})")
    if not isinstance(entry, ModelCommand):
        raise CaseError(f"command: afms {command} runs its own file, not a case a sweep can vary")
    return entry.resolve("case_model")


def _result_keys(command: str) -> tuple[str, ...]:
    return COMMANDS[command].result_keys


def _ignored_sections(command: str) -> tuple[str, ...]:
    return COMMANDS[command].ignored_sections




class _NoBar:
    def update(self, n: int) -> None:
        return None

    def close(self) -> None:
        return None


def _bar(total: int, initial: int, progress):
    """A tqdm bar on stderr (points done, rate, time left), or nothing when progress is quiet."""
    if progress is quiet:
        return _NoBar()
    from tqdm import tqdm

    return tqdm(total=total, initial=initial, desc="afms sweep", unit="point", file=sys.stderr, disable=None,
                leave=False, smoothing=0.1)


def _remove_stale_staging(folder: Path, key: str) -> None:
    """Staging folders of this key left by a killed process (only the lock holder stages this key)."""
    import shutil

    for stale in folder.glob(f".staging-{key}-*"):
        shutil.rmtree(stale, ignore_errors=True)


class _exclusive:
    """An exclusive flock on `path` for the block's duration (waits for another holder, saying so)."""

    def __init__(self, path: Path, progress):
        self.path, self.progress, self.handle = path, progress, None

    def __enter__(self):
        import fcntl

        self.handle = open(self.path, "a")  # noqa: SIM115 - held for the block
        try:
            fcntl.flock(self.handle, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            self.progress("another afms process is running this sweep; waiting for it to finish")
            fcntl.flock(self.handle, fcntl.LOCK_EX)
        return self

    def __exit__(self, *exc) -> None:
        import fcntl

        fcntl.flock(self.handle, fcntl.LOCK_UN)
        self.handle.close()
