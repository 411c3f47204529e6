"""Running many independent calls: the one executor every command uses, resumable maps, the run lock.

`ParallelExecutor` runs function(*arguments) for each item of a list: in this process (one worker), in
joblib's loky worker processes, or on a Dask cluster through joblib's dask backend; `parallel_executor`
opens one (connecting to the Dask scheduler first, for backend 'dask') and closes it. A sweep's chunks
and an optimisation's populations go through it, and so do fitk's rows and compare-exp's model solves,
through `resumable_map`: each answer is kept in the run's partial folder as it arrives, so a run
stopped at any moment (Ctrl-C, a killed process) starts again where it stopped. `exclusive_lock` is the
flock that lets one process at a time run a given sweep. joblib's generators are closed through
`quietly_closed`, without joblib's "tasks have been cancelled" warning.
"""

from __future__ import annotations

from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable, Iterator

from afms_cli.engine.progress import Progress
from afms_cli.errors import CaseError, shorten

#: The back ends an executor runs on.
BACKENDS = ("loky", "dask")


@dataclass(frozen=True)
class Execution:
    """How calls are executed (none of this changes a result, so none of it is in a run's key).

    Attributes
    ----------
    jobs : int
        Workers (processes for loky; 1 runs in this process; ignored by dask, whose cluster decides).
    backend : {'loky', 'dask'}
    scheduler : str or None
        Address of the Dask scheduler ('tcp://host:8786'), for backend 'dask'.
    """

    jobs: int = 2
    backend: str = "loky"
    scheduler: str | None = None


class ParallelExecutor:
    """Runs function(*arguments[i]) for every i: in this process, in loky worker processes, or on Dask.

    Open one with `parallel_executor` (which connects the Dask client a 'dask' executor needs).

    Attributes
    ----------
    execution : Execution
    client : dask.distributed.Client or None
        The connected client of backend 'dask'.
    """

    def __init__(self, execution: Execution, client: Any = None):
        self.execution = execution
        self.client = client

    def as_completed(self, function: Callable, arguments: list[tuple],
                     ordered: bool = False) -> Iterator[tuple[int, Any]]:
        """(i, function(*arguments[i])) for every i, as the calls finish (in order of i with `ordered`).

        Parameters
        ----------
        function : callable
            Importable at module level (the workers import it by name).
        arguments : list of tuple
        ordered : bool
            Yield in the order of `arguments` rather than as the calls finish.

        Yields
        ------
        (int, object)
            The index of the arguments and the call's answer. A call that raises ends the iteration with its
            exception; closing the iterator early cancels the calls not yet started.

        Notes
        -----
        loky runs min(jobs, len(arguments)) worker processes; with one, every call is made in this process, in
        order. dask sends each call to the cluster. Each call is its own batch (batch_size=1).
        """
        if not arguments:
            return
        if self.execution.backend == "dask":
            from joblib import parallel_config

            with parallel_config(backend="dask"):
                yield from self._joblib(function, arguments, -1, None, ordered)
            return
        jobs = min(self.execution.jobs, len(arguments))
        if jobs <= 1:
            for i, item in enumerate(arguments):
                yield i, function(*item)
            return
        yield from self._joblib(function, arguments, jobs, "loky", ordered)

    def map(self, function: Callable, arguments: list[tuple]) -> list:
        """[function(*item) for item in arguments], the calls made in parallel (`as_completed`).

        Parameters
        ----------
        function : callable
            Importable at module level.
        arguments : list of tuple

        Returns
        -------
        list
            The answers, in the order of `arguments`.
        """
        answers: list = [None] * len(arguments)
        for i, answer in self.as_completed(function, arguments):
            answers[i] = answer
        return answers

    @staticmethod
    def _joblib(function: Callable, arguments: list[tuple], jobs: int, backend: str | None, ordered: bool):
        from joblib import Parallel, delayed

        options = {} if backend is None else {"backend": backend}
        calls = (delayed(_indexed)(function, i, item) for i, item in enumerate(arguments))
        yield from quietly_closed(Parallel(n_jobs=jobs, return_as="generator" if ordered else "generator_unordered",
                                           batch_size=1, **options)(calls))


@contextmanager
def parallel_executor(execution: Execution) -> Iterator[ParallelExecutor]:
    """A ParallelExecutor for `execution`, with its Dask client connected (backend 'dask') and closed after.

    Parameters
    ----------
    execution : Execution

    Raises
    ------
    CaseError
        Backend 'dask' without the dask extra installed, or no Dask scheduler at `execution.scheduler`.
    """
    client = _dask_client(execution.scheduler) if execution.backend == "dask" else None
    try:
        yield ParallelExecutor(execution, client)
    finally:
        if client is not None:
            client.close()


def _dask_client(scheduler: str | None):
    try:
        from dask.distributed import Client
    except ImportError:
        raise CaseError("--backend dask needs the optional dask extra: pip install 'afms-cli[dask]'") from None
    try:
        return Client(scheduler, timeout="10s")
    except Exception as error:  # noqa: BLE001 - connection failures come in many types
        raise CaseError(f"--scheduler {scheduler}: cannot connect to a Dask scheduler there "
                        f"({shorten(str(error) or type(error).__name__)}); start one (dask scheduler) or "
                        "check the address") from None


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

    Returns
    -------
    list
        The answers, in the order of `arguments`.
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
    executor = ParallelExecutor(Execution(jobs=jobs, backend="loky"))
    for j, answer in executor.as_completed(function, [arguments[i] for i in todo], ordered=True):
        answers[todo[j]] = answer
        if partial is not None:
            atomic_write_bytes(partial / f"row-{todo[j]:05d}.pkl", pickle.dumps(answer))
    return [answers[i] for i in range(len(arguments))]


@contextmanager
def exclusive_lock(path: Path, progress: Progress, waiting: str) -> Iterator[None]:
    """An exclusive flock on `path` (created if missing) while the block runs; the system releases it if the
    process dies.

    Parameters
    ----------
    path : Path
        The lock file (its folder must exist).
    progress : callable
        Told `waiting` when another process holds the lock (then this one waits for it).
    waiting : str
        The message saying so.
    """
    import fcntl

    with open(path, "a") as handle:
        try:
            fcntl.flock(handle, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            progress(waiting)
            fcntl.flock(handle, fcntl.LOCK_EX)
        try:
            yield
        finally:
            fcntl.flock(handle, fcntl.LOCK_UN)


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
