"""The model solves of a compare-exp run and what they are compared with (Sec 3.9, 5.5).

Owns compare_with_experiments: every model at every row and along its curves, in workers; the
deviations, Reynolds numbers, per-model statistics, warnings and tables of the comparison. Each task is one
call of workflows.compare_exp.predict.predict in a worker (engine.parallel.resumable_map, joblib loky
processes; each answer kept in runs/compare-exp/.partial-<key>/ as it arrives, so an interrupted run
resumes); a failure names the row or curve and the model.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Callable

from afms_cli.errors import AfmsError, SolverError
from afms_cli.engine.progress import quiet
from afms_cli.engine.tables import merge_warnings, table_column
from afms_cli.workflows.compare_exp.load import LoadedCompare, ModelBase, Task, calibration_group
from afms_cli.workflows.compare_exp.predict import predict

#: Point models whose solves are run in this process whatever --jobs says: a beam1d solve takes ~7 ms,
#: less than starting workers (BENCHMARKS.md).
IN_PROCESS_COMMANDS = ("beam1d",)


def _solve_task(task: Task, command: str) -> dict:
    """One task's model solve (the worker's call)."""
    return predict(command, task.case_json, task.measured_speed)


def compare_with_experiments(loaded: LoadedCompare, jobs: int, progress: Callable[[str], None],
                             partial: Path | None = None) -> dict:
    """Every model at every row and along its curves; deviations, Reynolds numbers, warnings.

    Parameters
    ----------
    loaded : LoadedCompare
        With its tasks (one per row and model, and the curves' points).
    jobs : int
        Worker processes (1 when every model is in IN_PROCESS_COMMANDS).
    progress : callable
        Receives progress messages.
    partial : Path, optional
        Where each solve's answer is kept across an interrupted run.

    Returns
    -------
    dict
        result (rows, max and median relative deviation of the primary model, per-model statistics, the
        FSI column's, the calibrations, the largest Reynolds numbers), tables (predictions, curves,
        calibration, calibration_points) and warnings (each bound once, with how many solves raised it).

    Raises
    ------
    SolverError
        A failed solve, naming the row or curve, the model and the solver's message.
    """
    from afms_cli.workflows.compare_exp.calibration import deviation_statistics, relative_deviation

    spec, tasks, models = loaded.spec, loaded.tasks, loaded.models
    progress(f"compare-exp: {sum(t.kind == 'row' for t in tasks)} predictions and {sum(t.kind == 'curve' for t in tasks)} "
             f"curve points on {min(jobs, len(tasks))} worker(s)")
    answers = _run_tasks(tasks, models, jobs, partial, progress)
    rows_by_label = {row.label: row for row in loaded.rows}
    predictions, curves = [], []
    for task, answer in zip(tasks, answers):
        model = models[task.model]
        if task.kind == "curve":
            curves.append({"model": model.name, "group": task.label, "f_Hz": task.frequency,
                           "y0a_um": _micro(task.amplitude), "Vpp_V": task.voltage, "V_model_um_s": answer["V_um_s"]})
            continue
        row = rows_by_label[task.label]
        measured = _micro(row.V_ave)
        predictions.append({
            "case": row.label, "swimmer": row.swimmer, "f_Hz": row.frequency, "Vpp_V": row.voltage,
            "y0a_um": _micro(task.amplitude), "y0a_source": "measured" if row.y0a is not None else "calibration",
            "y0a_err_um": _micro(row.y0a_err), "V_exp_um_s": measured, "V_exp_err_um_s": _micro(row.V_ave_err),
            "V_fsi_um_s": _micro(row.V_fsi),
            "model": model.name, "command": model.command, "K": model.K if isinstance(model.K, (int, float)) else None,
            "V_model_um_s": answer["V_um_s"], "y0a_model_um": answer["y0a_um"],
            "rel_deviation": relative_deviation(answer["V_um_s"], measured),
            "fsi_rel_deviation": None if row.V_fsi is None or measured is None else row.V_fsi * 1e6 / measured - 1.0,
            "model_vs_fsi": None if row.V_fsi is None else answer["V_um_s"] / (row.V_fsi * 1e6) - 1.0,
            "Re_swimming": answer["Re_swimming"], "Re_oscillation": answer["Re_oscillation"],
            "E_Pa": answer["E_Pa"], "loss_factor": answer["loss_factor"],
        })
    warnings = merge_warnings({"bound": bound, "message": message} for answer in answers
                              for bound, message in answer["warnings"])
    for key, what in (("Re_swimming", "swimming"), ("Re_oscillation", "head oscillation")):
        worst = max(predictions, key=lambda p: p[key])
        over = sum(p[key] > spec.reynolds_limit for p in predictions)
        if over:
            warnings.append({"bound": f"reynolds_{'swimming' if key == 'Re_swimming' else 'oscillation'}", "points": over,
                             "message": f"the {what} Reynolds number reaches {worst[key]:.3g} (row {worst['case']}, "
                             f"{worst['model']}), above {spec.reynolds_limit:g}: the low-Reynolds-number models "
                             "(RFT, CRFT) may not hold (Sec 5.5)"})
    per_model = {m.name: {**deviation_statistics([p["rel_deviation"] for p in predictions if p["model"] == m.name]),
                          "command": m.command, "K": m.K if isinstance(m.K, (int, float)) else None,
                          "K_source": m.K_source}
                 for m in models}
    first = per_model[models[0].name]
    rows = []
    for row in loaded.rows:
        mine = [p for p in predictions if p["case"] == row.label]
        if not mine:
            continue
        rows.append({"case": row.label, "swimmer": row.swimmer, "f_Hz": row.frequency, "Vpp_V": row.voltage,
                     "y0a_um": mine[0]["y0a_um"], "y0a_source": mine[0]["y0a_source"],
                     "V_exp_um_s": mine[0]["V_exp_um_s"], "V_fsi_um_s": mine[0]["V_fsi_um_s"],
                     "V_model_um_s": {p["model"]: p["V_model_um_s"] for p in mine},
                     "rel_deviation": {p["model"]: p["rel_deviation"] for p in mine},
                     "Re_swimming": max(p["Re_swimming"] for p in mine)})
    fsi = deviation_statistics([p["fsi_rel_deviation"] for p in predictions if p["model"] == models[0].name])
    calibration = [{"group": name, "slope_um_per_V": c.slope * 1e6, "intercept_um": c.intercept * 1e6,
                    "slope_std_um_per_V": None if c.slope_std is None else c.slope_std * 1e6,
                    "intercept_std_um": None if c.intercept_std is None else c.intercept_std * 1e6,
                    "points": c.points, "r_squared": c.r_squared, "through_origin": c.through_origin}
                   for name, c in loaded.calibrations.items()]
    result = {"rows": rows, "max_rel_deviation": first["max_rel_deviation"],
              "median_rel_deviation": first["median_rel_deviation"], "primary_model": models[0].name,
              "models": per_model, "fsi": fsi if fsi["rows"] else None, "calibration": calibration,
              "max_Re_swimming": max(p["Re_swimming"] for p in predictions),
              "max_Re_oscillation": max(p["Re_oscillation"] for p in predictions)}
    tables = {"predictions": _columns(predictions)}
    if curves:
        tables["curves"] = _columns(curves)
    if calibration:
        tables["calibration"] = _columns(calibration)
        points = [r for r in list(loaded.calibration_rows) + (list(loaded.rows) if spec.experiments.calibration.use_rows
                                                               else []) if r.voltage is not None and r.y0a is not None]
        tables["calibration_points"] = _columns([{"swimmer": r.swimmer, "f_Hz": r.frequency, "Vpp_V": r.voltage,
                                                  "y0a_um": _micro(r.y0a), "group": calibration_group(spec, r.swimmer, r.frequency)} for r in points])
    return {"result": result, "tables": tables, "warnings": warnings}


def _micro(value: float | None) -> float | None:
    """An SI value in micro-units, as the CSV wrote it (12 significant digits: 220 um/s, not 219.99999999999997)."""
    from afms_cli.units import round_significant

    return None if value is None else round_significant(value * 1e6)


def _columns(records: list[dict]) -> dict:
    """Records (dicts with the same keys) as table columns."""
    return {key: table_column([record[key] for record in records]) for key in records[0]}


def _run_tasks(tasks: list[Task], models: list[ModelBase], jobs: int, partial: Path | None = None,
               progress: Callable[[str], None] = quiet) -> list[dict]:
    """predict() over the tasks (joblib loky when jobs > 1; each answer kept in `partial`, so an interrupted
    run resumes); a failure names the row or curve and the model."""
    from afms_cli.engine.parallel import resumable_map

    commands = [models[task.model].command for task in tasks]
    if all(command in IN_PROCESS_COMMANDS for command in commands):
        jobs = 1
    outcomes = resumable_map(_guarded, list(zip(tasks, commands)), jobs, partial, progress, "compare-exp: model solves")
    for task, outcome in zip(tasks, outcomes):
        if isinstance(outcome, str):
            model = models[task.model]
            what = f"row {task.label}" if task.kind == "row" else f"the curve of {task.label}"
            raise SolverError(f"afms compare-exp: {model.name} ({model.command}) failed at {what} (f = {task.frequency:g} Hz, "
                              f"y0a = {task.amplitude * 1e6:.4g} um): {outcome}")
    return outcomes


def _guarded(task: Task, command: str):
    """The task's answer, or its error message (errors cross process boundaries as text)."""
    try:
        answer = _solve_task(task, command)
    except AfmsError as error:
        return str(error)
    except Exception as error:  # noqa: BLE001 - a numerical failure inside a solver
        return f"{type(error).__name__}: {error}"
    if not all(math.isfinite(answer[key]) for key in ("V_um_s", "y0a_um")):
        return "a non-finite velocity"
    return answer
