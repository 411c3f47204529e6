"""Running a sweep file through the pipeline: `load_input`, `compute` and `present` (registry entry 'sweep').

A sweep (workflows.sweep.case) is a base case of a built command and either axes (grid or zip) or an
optimisation. Its run folder is `runs/sweep/<key>/` with the key of the normalised sweep (as for every
run). This module owns what a sweep run does around its points: the execution options, the file lock
(`.locks/<points key>`, flock, released by the system when a process dies) that lets one process run a
given sweep at a time (a second one waits and is then answered by the first's run folder), the partial
folder `runs/sweep/.partial-<points key>/` where the points are kept as they finish (kept when the run
fails, so it resumes), and the points index (`.points/<points key>`) through which a sweep that differs
from a finished one only in its reports re-reports the stored table instead of solving again.

The points themselves: workflows.sweep.partial (axes, in chunks through the block or point route, see
workflows.sweep.chunks and .block_plan) or workflows.sweep.optimise (differential evolution); the run
folder's contents from them: workflows.sweep.summary. Chunks go to the one executor of
afms_cli.engine.parallel (loky processes, `jobs` workers, or a Dask cluster).
"""

from __future__ import annotations

import shutil
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from afms_cli.engine.parallel import BACKENDS, Execution, exclusive_lock, parallel_executor
from afms_cli.engine.pipeline import Outcome, RunContext, RunResult
from afms_cli.engine.registry import COMMANDS, ModelCommand, case_models, model_commands
from afms_cli.engine.store import RunStore, atomic_write_text, case_key, read_table, run_metadata
from afms_cli.errors import CaseError
from afms_cli.workflows.sweep.chunks import SweepPoints
from afms_cli.workflows.sweep.load import load_sweep
from afms_cli.workflows.sweep.partial import compute_points
from afms_cli.workflows.sweep.summary import TABLE_FILE, run_outcome


@dataclass(frozen=True)
class LoadedSweep:
    """A validated sweep file and how its chunks are executed.

    Attributes
    ----------
    sweep : Sweep
        The normalised sweep (workflows.sweep.case.Sweep).
    execution : Execution
        Workers and back end (not in the key: they change no result).
    case_file : str
        The name the normalised sweep is written under in the run folder.
    """

    sweep: Any
    execution: Execution
    case_file: str = "case.yaml"

    def identity(self) -> dict:
        """The run folder's identity: the points and the reports (the points alone key the chunks)."""
        return self.sweep.identity(with_reports=True)

    def normalised(self) -> dict:
        """The normalised sweep file (itself a valid sweep file)."""
        return self.sweep.normalised()


def load_input(source: str | Path | dict, context: RunContext) -> LoadedSweep:
    """The pipeline's load step: the sweep file validated, the execution options checked.

    Parameters
    ----------
    source : path or dict
        The sweep file, or its mapping.
    context : RunContext
        Its options are the execution's (jobs, backend, scheduler).

    Returns
    -------
    LoadedSweep

    Raises
    ------
    CaseError
        Bad sweep file or options (nothing is written).
    """
    execution = Execution(**context.options)
    if execution.backend not in BACKENDS:
        raise CaseError(f"backend (--backend): must be one of {', '.join(BACKENDS)}, got {execution.backend!r}")
    if execution.backend == "dask" and not execution.scheduler:
        raise CaseError("--backend dask needs --scheduler ADDRESS (the Dask scheduler, e.g. tcp://host:8786)")
    return LoadedSweep(load_sweep(source, _case_model, _ignored_sections, _result_keys, others=case_models), execution)


def compute(loaded: LoadedSweep, context: RunContext) -> Outcome:
    """The pipeline's compute step: every point in chunks (resumed from the partial folder), or the optimisation.

    One process at a time computes a given sweep (a file lock, held with the executor in `context.resources`
    until the pipeline has written the run); a second one waits and is answered by the first's run folder.

    Parameters
    ----------
    loaded : LoadedSweep
    context : RunContext
        With the run's key.

    Returns
    -------
    engine.pipeline.Outcome
        The run folder's contents, or `answered_by` the run folder another process finished meanwhile.

    Raises
    ------
    CaseError
        An unreachable Dask scheduler (nothing is written).
    SolverError
        An optimisation none of whose trials gives its objective.
    """
    sweep, execution, store, key, progress = loaded.sweep, loaded.execution, context.store, context.key, context.progress
    points_key = case_key("sweep", sweep.identity())  # the points: chunks, lock, the table
    folder = store.root / "sweep"
    executor = context.resources.enter_context(parallel_executor(execution))  # connects to Dask first: a failure writes nothing
    (folder / ".locks").mkdir(parents=True, exist_ok=True)
    context.resources.enter_context(exclusive_lock(folder / ".locks" / points_key, progress,
                                                   "another afms process is running this sweep; waiting for it to finish"))
    partial = context.partial(points_key, keep_on_failure=True)
    existing = store.find("sweep", key)
    if existing is not None and not context.force:  # another process finished it while we waited
        return Outcome(result={}, answered_by=existing)
    _remove_stale_staging(folder, key)
    metadata = run_metadata("sweep", key, sweep.normalised())
    started = time.perf_counter()
    reused = None if context.force else _finished_points(store, points_key)
    if reused is not None:  # the same points with other reports: re-report the stored table
        progress(f"the points are stored in {reused}; drawing the reports again")
        points = _stored_points(reused)
    else:
        partial.mkdir(exist_ok=True)
        if sweep.optimisation is not None:
            from afms_cli.workflows.sweep.optimise import optimise  # imported here: a cached answer skips its pyarrow

            points = optimise(sweep, partial, metadata, executor, progress, str(store.root))
        else:
            points = compute_points(sweep, partial, metadata, executor, progress, str(store.root))
    points.timing = {"jobs": execution.jobs if execution.backend == "loky" else None, "backend": execution.backend,
                     "points_s": time.perf_counter() - started}
    context.after_commit.append(lambda final: atomic_write_text(_points_index(store, points_key), final.name))
    return run_outcome(sweep, points, progress)


def present(result: RunResult, reported: dict | None) -> RunResult:
    """The answer as `afms sweep` gives it: how many points were computed now and stored before, the table's path.

    These describe this call, not the run, so they are not in summary.json.

    Parameters
    ----------
    result : RunResult
    reported : dict or None
        The Outcome's `reported` ('points_computed'); None for a cached answer (nothing was computed now).

    Returns
    -------
    RunResult
        With 'points_computed', 'points_cached' and 'table' added to its result.
    """
    computed = (reported or {}).get("points_computed", 0)
    answer = dict(result.result)
    answer["points_computed"] = computed
    answer["points_cached"] = answer["points"] - computed
    answer["table"] = str(result.run_dir / TABLE_FILE)
    return RunResult(result.command, result.run_dir, result.cached, result.case_hash, {**result.summary, "result": answer})


# ------------------------------------------------------------------------------- points stored before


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


def _stored_points(folder: Path) -> SweepPoints:
    """The points of a finished run folder (its table, route, warnings, optimum), to report them again."""
    import pyarrow.parquet as pq

    summary = RunStore.read_summary(folder)
    result = summary["result"]
    table = pq.read_table(folder / TABLE_FILE).replace_schema_metadata(None)
    points = SweepPoints(table, 0, table.num_rows, result["route"],
                         {w["bound"]: w["message"] for w in summary.get("warnings", [])})
    if "optimum" in result:
        points.optimum = result["optimum"]
        if (folder / "history.parquet").is_file():
            points.history = {k: v.tolist() for k, v in read_table(folder / "history.parquet").items()}
        if (folder / "optimum.yaml").is_file():
            points.texts["optimum.yaml"] = (folder / "optimum.yaml").read_text()
    return points


def _remove_stale_staging(folder: Path, key: str) -> None:
    """Staging folders of this key left by a killed process (only the lock holder stages this key)."""
    for stale in folder.glob(f".staging-{key}-*"):
        shutil.rmtree(stale, ignore_errors=True)


# ------------------------------------------------------------------------------ the registry's answers


def _case_model(command: str):
    """The case model of a command a sweep can run; CaseError naming the ones it can."""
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
