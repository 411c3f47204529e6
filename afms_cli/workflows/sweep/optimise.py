"""Design optimisation of a sweep: scipy's differential_evolution over bounded case fields.

The optimiser sees the parameters in their scale (log10 of the value for a `log` parameter); each
trial vector is turned into a case (values rounded to the 12 significant digits every case value has)
and solved by the base command's solve_point like a sweep point. differential_evolution is seeded and
runs with updating='deferred', so a whole population is evaluated at once, in parallel, and stored as
one chunk (`gen-<call>.parquet`). A resumed optimisation replays the same seeded sequence: a trial
already stored is taken from the store, not recomputed, so it ends where an uninterrupted run ends.
A failed trial is recorded with its error and given an infinite cost. Polishing (a local gradient
search after the evolution) is off: resonance peaks make the objective too narrow for it.

`Evolution` holds one run's state (the stored evaluations, the counters, the history) and is what
differential_evolution calls back; `optimise` runs it and reports the optimum.
"""

from __future__ import annotations

import copy
import math
from pathlib import Path

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq

from afms_cli.engine.parallel import ParallelExecutor
from afms_cli.engine.progress import Progress, progress_bar, quiet
from afms_cli.engine.store import write_arrow_table
from afms_cli.errors import SolverError
from afms_cli.units import round_significant
from afms_cli.workflows.sweep import chunks

#: Columns of the history table (one row per generation).
HISTORY_COLUMNS = ("generation", "best", "mean", "evaluations", "failed")


class Evolution:
    """One differential-evolution run over a sweep's parameters: the evaluations stored so far and the counters.

    Parameters
    ----------
    sweep : Sweep
        A sweep with `optimise`.
    partial : Path
        Its partial folder: one `gen-<call>.parquet` per population evaluated (those already there are
        replayed, not recomputed).
    metadata : dict
        The run's table metadata, written into every population file.
    executor : ParallelExecutor
    bar : tqdm bar
        Advanced once per population.

    Attributes
    ----------
    stored : dict
        Trial (the parameters' actual values, a tuple) -> its row (the point's results, or its error).
    populations : int
        Populations evaluated so far (the next one is stored as gen-<populations>.parquet).
    next_point : int
        The point number of the next population's first trial.
    evaluated : int
        Trials solved by this call.
    replayed : int
        Trials of populations stored by an earlier, interrupted call.
    history : list of dict
        Per generation: its number, the best and mean objective, evaluations so far, failed trials.
    """

    def __init__(self, sweep, partial: Path, metadata: dict, executor: ParallelExecutor, bar,
                 runs_root: str | None = None):
        self.sweep, self.partial, self.metadata, self.executor, self.bar = sweep, partial, metadata, executor, bar
        self.runs_root = runs_root
        self.settings = sweep.optimisation
        self.stored: dict[tuple, dict] = {}
        for path in sorted(partial.glob("gen-*.parquet")):
            for row in pq.read_table(path).to_pylist():
                self.stored[tuple(row[p.parameter] for p in sweep.parameters)] = row
        self.populations = 0
        self.next_point = 0
        self.evaluated = 0
        self.replayed = 0
        self.history: list[dict] = []

    @property
    def bounds(self) -> list[tuple[float, float]]:
        """The parameters' bounds as the optimiser sees them (log10 of the values for a log parameter)."""
        return [(math.log10(p.low), math.log10(p.high)) if p.scale == "log" else (p.low, p.high)
                for p in self.sweep.parameters]

    def trial(self, x) -> tuple:
        """The parameters' actual values of an optimiser vector, rounded to 12 significant digits."""
        return tuple(round_significant(10.0 ** v if p.scale == "log" else float(v))
                     for p, v in zip(self.sweep.parameters, x))

    def energy(self, row: dict) -> float:
        """The cost differential_evolution minimises: -sense * objective, infinite for a failed trial."""
        value = row.get(self.settings.objective)
        if row.get("error") is not None or value is None or not math.isfinite(value):
            return math.inf
        return -self.settings.sense * float(value)

    def evaluate_population(self, func, population) -> list[float]:
        """differential_evolution's `workers`: the costs of one population (`func`, the dummy objective, unused).

        The population's trials not stored yet are solved in parallel and the population is stored as
        `gen-<call>.parquet`; a population stored by an interrupted run is taken from its file.

        Raises
        ------
        SolverError
            No trial of the first population gives the objective (none ever will).
        """
        trials = [self.trial(x) for x in population]
        call, start = self.populations, self.next_point
        self.populations += 1
        self.next_point += len(trials)
        name = f"gen-{call:05d}.parquet"
        if (self.partial / name).is_file():
            self.replayed += len(trials)
        else:
            self._solve_and_store(trials, call, start, name)
        self.bar.update(1)
        rows = [self.stored[trial] for trial in trials]
        if call == 0:
            _check_first_population(rows, self.settings.objective)
        return [self.energy(row) for row in rows]

    def _solve_and_store(self, trials: list[tuple], call: int, start: int, name: str) -> None:
        parameters = self.sweep.parameters
        missing = sorted({trial for trial in trials if trial not in self.stored})
        solved = _solve(self.sweep, missing, self.executor, self.runs_root)
        self.evaluated += len(missing)
        rows = [solved.get(trial) or self.stored[trial] for trial in trials]
        columns = {p.parameter: np.array([trial[i] for trial in trials]) for i, p in enumerate(parameters)}
        clean = [{k: v for k, v in row.items() if k not in ("point", "evaluation_call", *columns)} for row in rows]
        table = chunks.chunk_table(self.sweep, start, start + len(trials), columns, clean)
        table = table.append_column("evaluation_call", pa.array(np.full(len(trials), call)))
        write_arrow_table(self.partial / name, table, self.metadata)
        for trial, row in zip(trials, table.to_pylist()):
            self.stored.setdefault(trial, row)

    def record(self, intermediate_result) -> None:
        """differential_evolution's `callback`, after each generation: a row of the history.

        scipy passes an OptimizeResult because the argument is named `intermediate_result`.
        """
        sense = self.settings.sense
        energies = np.asarray(intermediate_result.population_energies, float)
        finite = energies[np.isfinite(energies)]
        self.history.append({
            "generation": int(intermediate_result.nit),
            "best": float(-sense * intermediate_result.fun) if math.isfinite(intermediate_result.fun) else None,
            "mean": float(-sense * finite.mean()) if finite.size else None,
            "evaluations": int(intermediate_result.nfev),
            "failed": int(np.sum(~np.isfinite(energies))),
        })


def optimise(sweep, partial: Path, metadata: dict, executor: ParallelExecutor,
             progress: Progress, runs_root: str | None = None) -> chunks.SweepPoints:
    """Run (or resume) the sweep's optimisation.

    Parameters
    ----------
    sweep : Sweep
        A sweep with `optimise`.
    partial : Path
        Its partial folder (it exists).
    metadata : dict
        The run's table metadata.
    executor : ParallelExecutor
    progress : callable

    Returns
    -------
    SweepPoints
        The table of every evaluation, the optimum, the history and optimum.yaml (the base case at the optimum).

    Raises
    ------
    SolverError
        No trial gives the objective.
    """
    from scipy.optimize import differential_evolution

    settings = sweep.optimisation
    bar = progress_bar(what="afms sweep", unit="generation", total=settings.generations + 1,
                       enabled=progress is not quiet)
    evolution = Evolution(sweep, partial, metadata, executor, bar, runs_root)
    try:
        # `workers` is scipy's hook for a map-like callable that evaluates a population: here it is the population
        # evaluator itself (it solves the trials in parallel and stores them), so the objective given is a dummy
        # never called. updating='deferred' hands it whole populations.
        result = differential_evolution(
            lambda x: math.inf, evolution.bounds, seed=settings.seed, maxiter=settings.generations,
            popsize=settings.population, tol=settings.tol, mutation=tuple(settings.mutation),
            recombination=settings.recombination, polish=False, updating="deferred",
            workers=evolution.evaluate_population, callback=evolution.record, init="latinhypercube",
        )
    finally:
        bar.close()
    table = chunks.concat_chunks([pq.read_table(path) for path in sorted(partial.glob("gen-*.parquet"))])
    at_optimum = evolution.trial(result.x)
    best = evolution.stored[at_optimum]
    objective = settings.objective
    if best.get("error") is not None or best.get(objective) is None:
        raise SolverError(f"the optimisation found no point where '{objective}' could be computed "
                          f"(first error: {best.get('error')})")
    optimum = {
        "objective": objective,
        "sense": "maximise" if settings.sense > 0 else "minimise",
        "value": float(best[objective]),
        "parameters": {p.parameter: value for p, value in zip(sweep.parameters, at_optimum)},
        "units": {p.parameter: p.unit for p in sweep.parameters},
        "evaluations": int(result.nfev),
        "distinct_cases": len(evolution.stored),
        "generations": int(result.nit),
        "message": str(result.message),
        "converged": bool(result.success),
        "point": {k: v for k, v in best.items() if v is not None and k not in ("warnings",)},
    }
    history = evolution.history
    route = {"route": f"{sweep.command} solve_point, one case at a time (differential_evolution, seed {settings.seed})"}
    if evolution.replayed:
        progress(f"resumed: {evolution.replayed} stored evaluations replayed")
    return chunks.SweepPoints(
        table, evolution.evaluated, table.num_rows - evolution.evaluated, route, chunks.warning_messages(partial),
        optimum=optimum, history={key: [row[key] for row in history] for key in HISTORY_COLUMNS} if history else None,
        texts={"optimum.yaml": _optimum_case(sweep, optimum)})


def _check_first_population(rows: list[dict], objective: str) -> None:
    """Stop at once when no trial of the first population gives the objective (it never will)."""
    if any(row.get("error") is None and isinstance(row.get(objective), (int, float)) for row in rows):
        return
    errors = [row["error"] for row in rows if row.get("error")]
    if errors:
        raise SolverError(f"every trial of the first population failed ({len(errors)}); the first: {errors[0]}")
    raise SolverError(f"the base case gives no '{objective}' (e.g. v_max_um_s needs an actuation band); "
                      "optimise one of its results")


def _solve(sweep, trials: list[tuple], executor: ParallelExecutor, runs_root: str | None = None) -> dict[tuple, dict]:
    """Solve distinct trials in parallel (about four pieces per worker); returns trial -> row."""
    if not trials:
        return {}
    overrides = [{p.parameter: p.override(value) for p, value in zip(sweep.parameters, trial)} for trial in trials]
    jobs = max(1, executor.execution.jobs)
    size = max(1, math.ceil(len(trials) / (4 * jobs)))
    pieces = [list(range(i, min(len(trials), i + size))) for i in range(0, len(trials), size)]
    results = executor.map(chunks.point_task, [(sweep.command, sweep.base_raw, [overrides[i] for i in piece], runs_root)
                                               for piece in pieces])
    out = {}
    for piece, rows in zip(pieces, results):
        for i, row in zip(piece, rows):
            out[trials[i]] = row
    return out


def _optimum_case(sweep, optimum: dict) -> str:
    """The base case with the optimum's values: a case file of the base command."""
    import yaml

    from afms_cli.inputs.paths import set_path

    case = copy.deepcopy(sweep.base_raw)
    for p in sweep.parameters:
        set_path(case, p.parameter, p.override(optimum["parameters"][p.parameter]))
    header = (f"# Optimum of the sweep (afms sweep): {optimum['objective']} = {optimum['value']:.6g} "
              f"after {optimum['evaluations']} evaluations. Run it with: afms {sweep.command} optimum.yaml\n")
    return header + yaml.safe_dump(case, sort_keys=False)
