"""Running many independent solves: in this process or in joblib's loky worker processes, resumable.

`resumable_map` is what fitk's rows and compare-exp's model solves go through: each answer is kept in
the run's partial folder as it arrives, so a run stopped at any moment (Ctrl-C, a killed process)
starts again where it stopped. Sweeps run their chunks through `workflows.sweep`'s executor, which adds
a Dask back end and chunked Parquet; both close joblib's generators through `quietly_closed`.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any, Callable

from afms_cli.engine.progress import Progress


def resumable_map(function: Callable, arguments: list[tuple], jobs: int, partial: Path | None,
                  progress: Progress, what: str) -> list:
    """function(*arguments[i]) for every i, in order (joblib loky when jobs > 1), each answer kept in `partial`.

    Parameters
    ----------
    function : callable
        Importable at module level (the workers import it by name).
    arguments : list of tuple
    jobs : int
        Worker processes; 1 runs everything in this process.
    partial : Path or None
        Where answers are kept (pickled, atomically), named by the run key (the code digest is in it);
        answers already there are not computed again. The pipeline removes it once the run is committed,
        or when the run fails for good (RunContext.partial).
    progress : callable
    what : str
        Names the items in the resume message.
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
