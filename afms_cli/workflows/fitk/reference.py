"""FSI from afms itself (issue #18): reference solves for `afms fitk` rows, and `K: {from: stokes2d}` on demand.

Owns
- `solve_reference`: one reference case (a bar2d case with drag stokes2d or sbt3d) through `afms bar2d`,
  so it is cached in the run store like any bar2d run (`runs/bar2d/<key>/`): a K study that is stopped
  resumes from the references already solved, and a K study and a single case with the same swimmer share
  them. It returns the head's path, V_ave, F_a, y0a and the reference's `hydrodynamics` settings.
- `solve_references`: many of them, distinct cases once, on an engine.parallel executor (loky or Dask).
- `calibrate_cases`: the registry's bar2d `prepare` hook. Every case whose drag.K is `{from: stokes2d}`
  (or sbt3d) gets the K that makes CRFT reproduce its reference (models.bar2d.calibrate.fit_K, V over the
  case's last `velocity_periods`), with `drag.K_source` saying against what. Each calibration is kept in
  `runs/k/<key>/k.json` (written atomically), keyed by the CRFT case without K, the reference run's key
  and the search settings, so a case solved again, or a sweep of the same swimmer, costs CRFT time only.
- `reference_velocity`: V_ave of a head path over a window of periods (Sec 4.5), as fitk measures FSI series.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any, Callable

from afms_cli.errors import AfmsError, SolverError

#: The pseudo-command folder of the run store that keeps calibrated Ks.
K_FOLDER = "k"
#: The file of one calibration.
K_FILE = "k.json"


def solve_reference(case_json: dict, runs_root: str) -> dict:
    """One reference case through `afms bar2d` (answered by the run store when it is there); a worker task.

    Parameters
    ----------
    case_json : dict
        A normalised bar2d case with drag stokes2d or sbt3d.
    runs_root : str
        The run store's root.

    Returns
    -------
    dict
        key, run (folder relative to runs_root), cached, V_ave_um_s, F_a_N, y0a_um, periods,
        hydrodynamics (the reference's settings, from its summary), t_s (n,), x_m (n,), y_m (n,), and
        solve_s (this call's wall time, s: the solve, or reading it from the store).

    Raises
    ------
    SolverError
        The reference solve failed (its own message, naming the case).
    """
    import time

    import numpy as np

    from afms_cli.engine.pipeline import execute
    from afms_cli.engine.store import read_table

    started = time.perf_counter()
    run = execute("bar2d", case_json, runs_root=runs_root)
    solve_s = time.perf_counter() - started
    result = run.summary["result"]
    path = read_table(Path(run.run_dir) / "trajectory.parquet")
    return {"key": run.case_hash, "run": f"bar2d/{run.case_hash}", "cached": run.cached, "V_ave_um_s": result["V_ave_um_s"],
            "F_a_N": result["F_a_N"], "y0a_um": result["y0a_um"], "periods": result["periods"],
            "drag": case_json["drag"]["model"], "hydrodynamics": result.get("hydrodynamics"),
            "t_s": np.asarray(path["t_s"], float), "x_m": np.asarray(path["x_um"], float) * 1e-6,
            "y_m": np.asarray(path["y_um"], float) * 1e-6, "solve_s": solve_s}


def solve_references(cases: list[dict], runs_root: str | Path, execution, progress: Callable[[str], None],
                     what: str) -> list[dict]:
    """solve_reference for every case (distinct cases once), on an executor of `execution`.

    Parameters
    ----------
    cases : list of dict
        Normalised reference cases.
    runs_root : path
    execution : afms_cli.engine.parallel.Execution
        jobs, backend (loky or dask) and scheduler.
    progress : callable
    what : str
        Names the cases in progress messages ('fitk: FSI rows').

    Returns
    -------
    list of dict
        One answer per case, in order.
    """
    from afms_cli.engine.parallel import parallel_executor
    from afms_cli.engine.store import canonical_json

    distinct: dict[str, int] = {}
    for case in cases:
        distinct.setdefault(canonical_json(case), len(distinct))
    unique = [None] * len(distinct)
    for text, i in distinct.items():
        unique[i] = json.loads(text)
    workers = execution.jobs if execution.backend == "loky" else "the cluster's"
    progress(f"{what}: {len(unique)} reference solve(s) ({cases[0]['drag']['model'] if cases else ''}) on "
             f"{workers} worker(s); solved ones come from the run store")
    answers: list = [None] * len(unique)
    done = 0
    with parallel_executor(execution) as executor:
        for i, answer in executor.as_completed(solve_reference, [(case, str(runs_root)) for case in unique]):
            answers[i] = answer
            done += 1
            progress(f"{what}: {done}/{len(unique)} V_ave = {answer['V_ave_um_s']:.6g} um/s"
                     f"{' (stored)' if answer['cached'] else ''} [{answer['run']}]")
    return [answers[distinct[canonical_json(case)]] for case in cases]


def reference_velocity(answer: dict, window: tuple[float, float], frequency: float) -> float:
    """V_ave (m/s) of a reference's head path between two times in periods (Sec 4.5's V_ave)."""
    from afms_cli.physics.k_formulas import window_velocity

    if answer["t_s"][-1] < window[1] / frequency * (1 - 1e-9):
        raise SolverError(f"the reference {answer['run']} ends at t = {answer['t_s'][-1]:.6g} s, before period "
                          f"{window[1]:g} of the compared window")
    speed, _ = window_velocity(answer["t_s"], answer["x_m"], answer["y_m"], window[0] / frequency, window[1] / frequency)
    return speed


def reference_report(answer: dict, settings: dict) -> dict:
    """What names a reference in a result: the model, its settings and hydrodynamics, its run, its V and F_a."""
    return {"from": answer["drag"], "settings": settings, "hydrodynamics": answer["hydrodynamics"],
            "run": answer["run"], "V_ave_um_s": answer["V_ave_um_s"], "F_a_N": answer["F_a_N"],
            "y0a_um": answer["y0a_um"]}


def calibrate_cases(cases: list, runs_root: str | Path, execution, progress: Callable[[str], None]) -> list:
    """Every case with drag.K {from: stokes2d | sbt3d} with its K calibrated (the registry's bar2d `prepare`).

    Parameters
    ----------
    cases : list of Bar2DCase
    runs_root : path
        The run store (references are bar2d runs there; calibrations are kept in runs/k/).
    execution : afms_cli.engine.parallel.Execution
    progress : callable

    Returns
    -------
    list of Bar2DCase
        The same cases; those with a reference K now have drag.K a number and drag.K_source.

    Raises
    ------
    SolverError
        A reference solve that fails, or no K that reproduces it (naming the case).
    """
    from afms_cli.models.bar2d.case import reference_case_of
    from afms_cli.schema.k_source import KFromModel

    chosen = [i for i, case in enumerate(cases) if isinstance(case.drag.K, KFromModel)]
    if not chosen:
        return list(cases)
    references = [reference_case_of(cases[i], cases[i].drag.K) for i in chosen]
    try:
        answers = solve_references(references, runs_root, execution, progress, "K from a reference model")
    except SolverError as error:
        raise SolverError(f"drag.K: the reference solve failed: {error}") from None
    calibrated = list(cases)
    for i, answer in zip(chosen, answers):
        calibrated[i] = calibrated_case(cases[i], answer, runs_root, progress)
    return calibrated


def calibrated_case(case, answer: dict, runs_root: str | Path, progress: Callable[[str], None]):
    """One case with drag.K calibrated against its solved reference (the calibration cached in runs/k/)."""
    from afms_cli.engine.store import RunStore, atomic_write_text, case_key
    from afms_cli.models.bar2d.solve import case_label

    reference = case.drag.K
    periods, last = case.numerics.periods, case.numerics.velocity_periods
    window = (float(periods - last), float(periods))
    crft = case.model_dump(mode="json", exclude_none=True)
    crft["drag"].pop("K")
    search = {"v_rtol": reference.v_rtol, "max_solves": reference.max_solves, "K_start": reference.K_start}
    key = case_key(K_FOLDER, {"crft": crft, "reference": answer["key"], "window": list(window), "search": search})
    store = RunStore(runs_root)
    stored = store.folder(K_FOLDER, key) / K_FILE
    was_stored = stored.is_file()
    if was_stored:
        fitted = json.loads(stored.read_text())
    else:
        V_reference = reference_velocity(answer, window, case.actuation.frequency)
        if not V_reference > 0:
            raise SolverError(f"drag.K (from {reference.source}): the reference does not move over periods "
                              f"{window[0]:g}-{window[1]:g} ({answer['run']}); K is matched to a speed [{case_label(case)}]")
        try:
            fitted = _fit(case, V_reference, window, search)
        except AfmsError as error:
            raise SolverError(f"drag.K (from {reference.source}): {error} [{case_label(case)}]") from None
        stored.parent.mkdir(parents=True, exist_ok=True)
        atomic_write_text(stored, json.dumps(fitted, indent=1))
    progress(f"K from {reference.source}: K = {fitted['K']:.6g} (V_CRFT {fitted['V_model_um_s']:.6g} um/s against "
             f"{fitted['V_reference_um_s']:.6g}, {fitted['solves']} CRFT solves{', stored' if was_stored else ''})")
    source = {**reference_report(answer, reference.settings()), **{k: fitted[k] for k in (
        "V_reference_um_s", "V_model_um_s", "rel_error", "solves", "converged")},
        "window_periods": list(window), "calibration": f"{K_FOLDER}/{key}",
        "second_moment": case.flagellum.second_moment if case.flagellum.section == "rectangular" else None}
    from afms_cli.models.bar2d.calibrate import AMPLITUDE_MARGIN

    drag = case.drag.model_copy(update={"K": float(fitted["K"]), "K_source": source})
    update = {"drag": drag}
    tight = reference.v_rtol / AMPLITUDE_MARGIN  # the amplitude as the calibration solved it (V ~ y0a^2)
    if case.actuation.target_y0a is not None and case.numerics.target_rtol > tight:
        update["numerics"] = case.numerics.model_copy(update={"target_rtol": tight})
        source["target_rtol"] = tight
    return case.model_copy(update=update)


def _fit(case, V_reference: float, window: tuple[float, float], search: dict) -> dict[str, Any]:
    """The K with |V_CRFT / V_reference - 1| < v_rtol for one case (models.bar2d.calibrate)."""
    from afms_cli.models.bar2d.calibrate import VelocityOfK, fit_K

    start = case.model_copy(update={"drag": case.drag.model_copy(update={"K": float(search["K_start"])})})
    curve = VelocityOfK(start, window, search["v_rtol"])
    outcome = fit_K(curve, V_reference, float(search["K_start"]), search["v_rtol"], search["max_solves"])
    return {"K": outcome.K, "V_reference_um_s": V_reference * 1e6, "V_model_um_s": outcome.V * 1e6,
            "rel_error": outcome.rel_error, "solves": outcome.solves, "converged": outcome.converged,
            "message": outcome.message}
