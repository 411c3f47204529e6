"""Design optimisation of a sweep: scipy's differential_evolution over bounded case fields.

The optimiser sees the parameters in their scale (log10 of the value for a `log` parameter); each
trial vector is turned into a case (values rounded to the 12 significant digits every case value has)
and solved by the base command's solve_point like a sweep point. differential_evolution is seeded and
runs with updating='deferred', so a whole population is evaluated at once, in parallel, and stored as
one chunk (`gen-<call>.parquet`). A resumed optimisation replays the same seeded sequence: a trial
already stored is taken from the store, not recomputed, so it ends where an uninterrupted run ends.
A failed trial is recorded with its error and given an infinite cost. Polishing (a local gradient
search after the evolution) is off: resonance peaks make the objective too narrow for it.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from afms_cli.engine.progress import progress_bar, quiet
from afms_cli.units import round_significant
from afms_cli.workflows.sweep import chunks


def optimise(sweep, partial: Path, metadata: dict, executor, progress):
    """Run (or resume) the sweep's optimisation; returns its SweepPoints (the table of every evaluation)."""
    import pyarrow.parquet as pq
    from scipy.optimize import differential_evolution

    from afms_cli.engine.store import write_arrow_table

    settings = sweep.optimisation
    parameters = sweep.parameters
    objective = settings.objective
    bounds = [(math.log10(p.low), math.log10(p.high)) if p.scale == "log" else (p.low, p.high) for p in parameters]

    def actual(x) -> tuple:
        return tuple(round_significant(10.0 ** v if p.scale == "log" else float(v)) for p, v in zip(parameters, x))

    stored: dict[tuple, dict] = {}
    for path in sorted(partial.glob("gen-*.parquet")):
        for row in pq.read_table(path).to_pylist():
            stored[tuple(row[p.parameter] for p in parameters)] = row
    state = {"call": 0, "evaluated": 0, "reused": 0, "start": 0}
    history: list[dict] = []
    bar = progress_bar(what="afms sweep", unit="generation", total=settings.generations + 1, enabled=progress is not quiet)

    def energy(row: dict) -> float:
        value = row.get(objective)
        if row.get("error") is not None or value is None or not math.isfinite(value):
            return math.inf
        return -settings.sense * float(value)

    def evaluate_population(func, population):  # differential_evolution's `workers`: one call per generation
        trials = [actual(x) for x in population]
        name = f"gen-{state['call']:05d}.parquet"
        start = state["start"]
        state["call"] += 1
        state["start"] += len(trials)
        if not (partial / name).is_file():
            missing = sorted({trial for trial in trials if trial not in stored})
            rows_by_trial = _solve(sweep, missing, executor)
            state["evaluated"] += len(missing)
            rows = [rows_by_trial.get(trial) or stored[trial] for trial in trials]
            columns = {p.parameter: np.array([trial[i] for trial in trials]) for i, p in enumerate(parameters)}
            clean = [{k: v for k, v in row.items() if k not in ("point", "evaluation_call", *columns)} for row in rows]
            table = chunks.chunk_table(sweep, start, start + len(trials), columns, clean)
            import pyarrow as pa

            table = table.append_column("evaluation_call", pa.array(np.full(len(trials), state["call"] - 1)))
            write_arrow_table(partial / name, table, metadata)
            for trial, row in zip(trials, table.to_pylist()):
                stored.setdefault(trial, row)
        else:
            state["reused"] += len(trials)
        bar.update(1)
        energies = [energy(stored[trial]) for trial in trials]
        if state["call"] == 1:
            _check_first_population([stored[trial] for trial in trials], objective)
        return energies

    def record(intermediate_result):
        energies = np.asarray(intermediate_result.population_energies, float)
        finite = energies[np.isfinite(energies)]
        history.append({
            "generation": int(intermediate_result.nit),
            "best": float(-settings.sense * intermediate_result.fun) if math.isfinite(intermediate_result.fun) else None,
            "mean": float(-settings.sense * finite.mean()) if finite.size else None,
            "evaluations": int(intermediate_result.nfev),
            "failed": int(np.sum(~np.isfinite(energies))),
        })

    try:
        result = differential_evolution(
            lambda x: math.inf, bounds, seed=settings.seed, maxiter=settings.generations, popsize=settings.population,
            tol=settings.tol, mutation=tuple(settings.mutation), recombination=settings.recombination, polish=False,
            updating="deferred", workers=evaluate_population, callback=record, init="latinhypercube",
        )
    finally:
        bar.close()
    tables = [pq.read_table(path) for path in sorted(partial.glob("gen-*.parquet"))]
    table = chunks.concat_chunks(tables)
    best = stored[actual(result.x)]
    if best.get("error") is not None or best.get(objective) is None:
        from afms_cli.errors import SolverError

        raise SolverError(f"the optimisation found no point where '{objective}' could be computed "
                          f"(first error: {best.get('error')})")
    optimum = {
        "objective": objective,
        "sense": "maximise" if settings.sense > 0 else "minimise",
        "value": float(best[objective]),
        "parameters": {p.parameter: value for p, value in zip(parameters, actual(result.x))},
        "units": {p.parameter: p.unit for p in parameters},
        "evaluations": int(result.nfev),
        "distinct_cases": len(stored),
        "generations": int(result.nit),
        "message": str(result.message),
        "converged": bool(result.success),
        "point": {k: v for k, v in best.items() if v is not None and k not in ("warnings",)},
    }
    history_columns = {key: [row[key] for row in history] for key in
                       ("generation", "best", "mean", "evaluations", "failed")} if history else {}
    files = {"optimum.yaml": _optimum_case(sweep, optimum)}
    route = {"route": f"{sweep.command} solve_point, one case at a time (differential_evolution, seed {settings.seed})"}
    if state["reused"]:
        progress(f"resumed: {state['reused']} stored evaluations replayed")
    return chunks.SweepPoints(table, state["evaluated"], table.num_rows - state["evaluated"], route,
                              chunks.warning_messages(partial), optimum=optimum,
                              history=history_columns if history else None, texts=files)


def _check_first_population(rows: list[dict], objective: str) -> None:
    """Stop at once when no trial of the first population gives the objective (it never will)."""
    from afms_cli.errors import SolverError

    if any(row.get("error") is None and isinstance(row.get(objective), (int, float)) for row in rows):
        return
    errors = [row["error"] for row in rows if row.get("error")]
    if errors:
        raise SolverError(f"every trial of the first population failed ({len(errors)}); the first: {errors[0]}")
    raise SolverError(f"the base case gives no '{objective}' (e.g. v_max_um_s needs an actuation band); "
                      "optimise one of its results")


def _solve(sweep, trials: list[tuple], executor) -> dict[tuple, dict]:
    """Solve distinct trials in parallel; returns trial -> row."""
    if not trials:
        return {}
    overrides = [{p.parameter: p.override(value) for p, value in zip(sweep.parameters, trial)} for trial in trials]
    jobs = max(1, executor.execution.jobs)
    size = max(1, math.ceil(len(trials) / (4 * jobs)))
    pieces = [list(range(i, min(len(trials), i + size))) for i in range(0, len(trials), size)]
    results = executor.map(chunks.point_task, [(sweep.command, sweep.base_raw, [overrides[i] for i in piece])
                                          for piece in pieces])
    out = {}
    for piece, rows in zip(pieces, results):
        for i, row in zip(piece, rows):
            out[trials[i]] = row
    return out


def _optimum_case(sweep, optimum: dict) -> str:
    """The base case with the optimum's values: a case file of the base command."""
    import copy

    import yaml

    from afms_cli.inputs.paths import set_path

    case = copy.deepcopy(sweep.base_raw)
    for p in sweep.parameters:
        set_path(case, p.parameter, p.override(optimum["parameters"][p.parameter]))
    header = (f"# Optimum of the sweep (afms sweep): {optimum['objective']} = {optimum['value']:.6g} "
              f"after {optimum['evaluations']} evaluations. Run it with: afms {sweep.command} optimum.yaml\n")
    return header + yaml.safe_dump(case, sort_keys=False)
