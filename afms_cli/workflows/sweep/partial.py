"""Computing a sweep's axes in chunks, each kept in the partial folder as it finishes, resumed after a stop.

The points are cut into chunks of `chunk_size` points (BLOCK_CHUNK through the block route, else enough
chunks that a stop loses little and the bar moves); the cut is written to the partial folder as
`plan.json` and stored chunks (`chunk-<index>.parquet`, one Parquet file each, written atomically) are
used only under the cut they were written with. The missing chunks go to the executor; a chunk whose
block evaluation fails is solved again one case at a time, so a failing point is isolated and kept in the
table with its error. The finished table is the same as an uninterrupted run's.
"""

from __future__ import annotations

import json
from pathlib import Path

from afms_cli.engine.parallel import ParallelExecutor
from afms_cli.engine.progress import Progress, progress_bar, quiet
from afms_cli.engine.registry import COMMANDS
from afms_cli.engine.store import atomic_write_text, write_arrow_table
from afms_cli.workflows.sweep import chunks
from afms_cli.workflows.sweep.block_plan import block_plan

#: Points per chunk when the solver takes blocks, and the most per chunk one case at a time.
BLOCK_CHUNK = 8192
POINT_CHUNK_MAX = 64
#: Chunks a point-by-point sweep is cut into at least (so a stop loses little and the bar moves).
POINT_CHUNKS_MIN = 256


def compute_points(sweep, partial: Path, metadata: dict, executor: ParallelExecutor,
                   progress: Progress, runs_root: str | None = None) -> chunks.SweepPoints:
    """Every point of a sweep with axes, the chunks already in `partial` taken as they are.

    Parameters
    ----------
    sweep : Sweep
        A sweep with axes.
    partial : Path
        The sweep's partial folder (it exists).
    metadata : dict
        The run's table metadata (engine.store.run_metadata), written into every chunk file.
    executor : ParallelExecutor
    progress : callable
    runs_root : str, optional
        The run store, for the model's prepare hook (chunks.point_task).

    Returns
    -------
    SweepPoints
        The table of every point, how many were computed now and stored before, the route, the warnings'
        messages.
    """
    import pyarrow.parquet as pq

    n = sweep.n_points
    plan = block_plan(COMMANDS[sweep.command], sweep, progress)
    size = chunk_size(sweep, plan is not None)
    cuts = [(index, start, min(n, start + size)) for index, start in enumerate(range(0, n, size))]
    _check_manifest(partial, {"points": n, "chunk_points": size, "route": "block" if plan is not None else "point"},
                    progress)
    done = {index for index, _, _ in cuts if (partial / chunk_name(index)).is_file()}
    cached = sum(stop - start for index, start, stop in cuts if index in done)
    todo = [cut for cut in cuts if cut[0] not in done]
    if cached:
        progress(f"resuming: {cached} of {n} points are stored, {n - cached} to go")
    values = [chunks.axis_columns(sweep, start, stop) for _, start, stop in todo]
    if plan is not None:
        task, arguments = chunks.block_task, [(sweep.command, plan, columns) for columns in values]
    else:
        task = chunks.point_task
        arguments = [(sweep.command, sweep.base_raw, chunks.point_overrides(sweep, columns, stop - start), runs_root)
                     for (_, start, stop), columns in zip(todo, values)]
    bar = progress_bar(what="afms sweep", unit="point", total=n, initial=cached, enabled=progress is not quiet)
    try:
        for i, rows in executor.as_completed(task, arguments):
            (index, start, stop), columns = todo[i], values[i]
            if isinstance(rows, chunks.BlockFailure):  # isolate the failing points: this chunk one case at a time
                progress(f"block route failed on points {start}-{stop - 1} ({rows.message}); solving them one at a time")
                rows = chunks.point_task(sweep.command, sweep.base_raw, chunks.point_overrides(sweep, columns, stop - start),
                                         runs_root)
            table = chunks.chunk_table(sweep, start, stop, columns, rows)
            write_arrow_table(partial / chunk_name(index), table, metadata)
            bar.update(stop - start)
    finally:
        bar.close()
    table = chunks.concat_chunks([pq.read_table(partial / chunk_name(index)) for index, _, _ in cuts])
    route = plan.route_report() if plan is not None else {"route": f"{sweep.command} solve_point, one case at a time"}
    return chunks.SweepPoints(table, n - cached, cached, route, chunks.warning_messages(partial))


def chunk_size(sweep, block: bool) -> int:
    """Points per chunk: the sweep's `chunk_points`, or BLOCK_CHUNK through the block route, or a share of the points.

    Parameters
    ----------
    sweep : Sweep
    block : bool
        The chunks go through the solver's block route.

    Returns
    -------
    int
    """
    if sweep.chunk_points != "auto":
        return int(sweep.chunk_points)
    if block:
        return BLOCK_CHUNK
    return max(1, min(POINT_CHUNK_MAX, sweep.n_points // POINT_CHUNKS_MIN))


def chunk_name(index: int) -> str:
    """The file name of chunk `index` in the partial folder."""
    return f"chunk-{index:07d}.parquet"


def _check_manifest(partial: Path, plan: dict, progress: Progress) -> None:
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
