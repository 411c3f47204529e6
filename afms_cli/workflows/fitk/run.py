"""Running a fit file end to end: `afms fitk` (Sec 4.6-4.7, Table 4-1), the pipeline's two steps.

Owns load_input (workflows.fitk.load: the fit file, its FSI rows, formula and K points) and compute: the
rows are fitted in parallel (engine.parallel.resumable_map over workflows.fitk.rows.fit_row, loky
processes; each row's answer is kept in runs/fitk/.partial-<key>/ as it arrives, so an interrupted fit
resumes), then the shared K (mode shared), the regressions and the warnings. The run folder (written
atomically by the pipeline, like every run) holds fits.parquet, evaluations.parquet, bars.parquet
(per_bar), trajectories.parquet, regression.parquet, regression_points.parquet, regression_curves.parquet
(workflows.fitk.tables), regression.yaml (a K-formula file a bar2d case can use as
`K: {from: .../regression.yaml, name: ...}`), summary.json and the plots.
"""

from __future__ import annotations

import time
from dataclasses import asdict
from pathlib import Path
from typing import Any, Callable

from afms_cli.errors import SolverError
from afms_cli.engine.parallel import resumable_map
from afms_cli.engine.pipeline import Outcome
from afms_cli.engine.tables import merge_warnings
from afms_cli.workflows.fitk import rows
from afms_cli.workflows.fitk.load import LoadedFit, load_fit
from afms_cli.workflows.fitk.tables import fit_entry, run_tables

#: The K-formula file a fit writes into its run folder.
REGRESSION_FILE = "regression.yaml"


def load_input(source: str | Path | dict, context=None) -> LoadedFit:
    """The pipeline's load step (engine.registry: fitk.load_input): `load_fit`.

    Parameters
    ----------
    source : path or dict
        The fit file, or its mapping.
    context : RunContext, optional
        Unused (nothing is run while loading a fit file).

    Returns
    -------
    LoadedFit

    Raises
    ------
    CaseError
        One line per problem: the fit file's field, or the CSV file, row and column.
    """
    return load_fit(source)


def compute(loaded: LoadedFit, context) -> Outcome:
    """The pipeline's compute step: every row fitted (resumable, in `jobs` workers), the shared K, the regressions.

    Parameters
    ----------
    loaded : LoadedFit
    context : RunContext
        Its `jobs` option, progress and partial folder are used.

    Returns
    -------
    Outcome
        The result (with its timing), the tables, the warnings, and regression.yaml when there are regressions.

    Raises
    ------
    CaseError
        Bad FSI data found while fitting.
    SolverError
        A K that cannot be found, or a bar2d solve that fails (nothing is written).
    """
    import yaml

    from afms_cli.engine.parallel import Execution

    options = context.options
    jobs = options["jobs"]
    started = time.perf_counter()
    texts = {}
    if any(row.reference is not None for row in loaded.rows):  # fsi.model: the FSI rows solved by afms first
        execution = Execution(jobs=jobs, backend=options.get("backend", "loky"), scheduler=options.get("scheduler"))
        loaded, row_seconds = solved_rows(loaded, context.store.root, execution, context.progress)
        texts.update(fsi_files(loaded))
    else:
        row_seconds = []
    solved_s = time.perf_counter() - started
    outcome = compute_fit(loaded, jobs, context.progress, context.partial())  # each fitted row, kept until committed
    outcome["result"]["timing"] = {"jobs": jobs, "fsi_s": solved_s, "fit_s": time.perf_counter() - started - solved_s}
    if row_seconds:  # each reference's wall time (a solve, or a read from the store): how the FSI part scales
        outcome["result"]["timing"]["fsi_rows_s"] = row_seconds
    if outcome["formulas"]:
        texts[REGRESSION_FILE] = yaml.safe_dump({"afms": "k-formulas", "formulas": outcome["formulas"]}, sort_keys=False)
    return Outcome(result=outcome["result"], tables=outcome["tables"], warnings=outcome["warnings"], texts=texts)


def solved_rows(loaded: LoadedFit, runs_root, execution, progress: Callable[[str], None]) -> tuple[LoadedFit, list]:
    """The fit with its fsi.model rows solved (workflows.fitk.reference): each row's V_fsi and head series,
    and each distinct reference's wall time (s).

    Each reference is a bar2d run in the run store, so a fit that is stopped resumes from the rows solved,
    and rows shared with other fits or cases are solved once.

    Raises
    ------
    SolverError
        A reference solve that fails, or a reference that does not move (naming the row).
    """
    from dataclasses import replace

    import numpy as np

    from afms_cli.models.bar2d.case import Bar2DCase
    from afms_cli.workflows.fitk.fsi import Trajectory
    from afms_cli.workflows.fitk.reference import reference_report, reference_velocity, solve_references

    chosen = [row for row in loaded.rows if row.reference is not None]
    try:
        answers = solve_references([row.reference for row in chosen], runs_root, execution, progress, "fitk: FSI rows")
    except SolverError as error:
        raise SolverError(f"fitk: an FSI row's reference solve failed: {error}") from None
    settings = loaded.spec.fsi.model.settings()
    solved = {}
    for row, answer in zip(chosen, answers):
        frequency = Bar2DCase.model_validate(row.case_json).actuation.frequency
        V = reference_velocity(answer, row.window, frequency)
        if not V > 0:
            raise SolverError(f"fitk: FSI row {row.label!r}: the {answer['drag']} reference does not move over periods "
                              f"{row.window[0]:g}-{row.window[1]:g} ({answer['run']})")
        trajectory = Trajectory(Path(answer["run"]), answer["t_s"], np.column_stack([answer["x_m"], answer["y_m"]]))
        solved[row.label] = replace(row, V_fsi=V, trajectory=trajectory,
                                    fsi_source=reference_report(answer, settings) | {"V_window_um_s": V * 1e6})
    seconds = list({answer["key"]: answer["solve_s"] for answer in answers}.values())
    return replace(loaded, rows=[solved.get(row.label, row) for row in loaded.rows]), seconds


def fsi_files(loaded: LoadedFit) -> dict[str, str]:
    """The solved FSI rows as files in the documented FSI schema (workflows.fitk.fsi), to share and refit.

    fsi.csv has the rows' case labels, their parameter columns as given, the reference's F_a and a
    `trajectory` column naming fsi-<n>.csv (t_s, x_um, y_um of the head); fsi-refit.yaml is a fit file that
    fits them again from these files alone (with the same base case and fit settings).
    """
    import csv
    import io

    import yaml

    spec = loaded.spec
    table_columns = list(spec.fsi.columns)
    texts: dict[str, str] = {}
    out = io.StringIO()
    out.write(f"# afms fitk: FSI rows solved by {spec.fsi.model.source} "
              f"({', '.join(f'{k}={v}' for k, v in spec.fsi.model.drag.items()) or 'its defaults'}); "
              "refit with fsi-refit.yaml\n")
    writer = csv.writer(out, lineterminator="\n")
    writer.writerow(["case", *table_columns, "Fa_uN", "trajectory"])
    for n, row in enumerate(loaded.rows, start=1):
        series = f"fsi-{n:03d}.csv"
        writer.writerow([row.label, *[row.cells[c] for c in table_columns],
                         f"{row.fsi_source['F_a_N'] * 1e6:.7g}", series])
        lines = ["t_s,x_um,y_um"] + [f"{t:.9g},{x * 1e6:.9g},{y * 1e6:.9g}"
                                     for t, (x, y) in zip(row.trajectory.t, row.trajectory.r)]
        texts[series] = "\n".join(lines) + "\n"
    texts["fsi.csv"] = out.getvalue()
    base = {key: value for key, value in loaded.rows[0].case_json.items()} if loaded.rows else None
    refit = {"title": f"Refit of the FSI rows afms solved with {spec.fsi.model.source}",
             "base": base,
             "fsi": {"table": "fsi.csv", "columns": dict(spec.fsi.columns), "ignore_columns": ["Fa_uN"],
                     **({"velocity_periods": list(spec.fsi.velocity_periods)} if spec.fsi.velocity_periods else {})},
             "fit": spec.fit.model_dump(mode="json", exclude_none=True, exclude={"K_formula"}),
             "regression": [item.model_dump(mode="json", exclude_none=True, exclude={"published"})
                            | ({"published": {"from": "fsi-published.yaml", "name": item.name}}
                               if item.name in loaded.published else {})
                            for item in spec.regression if item.points == "fits"]}
    if loaded.published:  # the published formulas, copied beside the refit file (their own file's path is not)
        texts["fsi-published.yaml"] = yaml.safe_dump({"afms": "k-formulas", "formulas": [
            {**formula, "name": name} for name, formula in loaded.published.items()]}, sort_keys=False)
    if spec.fit.K_formula is not None:
        refit["fit"]["mode"] = "per_case"
    texts["fsi-refit.yaml"] = yaml.safe_dump(refit, sort_keys=False)
    return texts


def compute_fit(loaded: LoadedFit, jobs: int, progress: Callable[[str], None], partial: Path | None = None) -> dict:
    """Fit every row, then the shared K and the regressions; the result, tables and formulas of a run.

    With `partial`, each row's answer is written there (atomically) as soon as it is fitted, and rows
    already there are not fitted again: an interrupted fit resumes.

    Parameters
    ----------
    loaded : LoadedFit
    jobs : int
        Worker processes for the rows.
    progress : callable
        Receives progress messages.
    partial : Path, optional
        Where the rows' answers are kept across an interrupted run.

    Returns
    -------
    dict
        result (summary.json's), tables (workflows.fitk.tables.run_tables), formulas (regression.yaml's
        entries) and warnings (each once, naming the FSI cases that raised it).

    Raises
    ------
    SolverError
        A row whose K cannot be found, a shared K or a regression that cannot be fitted.
    """
    spec = loaded.spec
    arguments = [(row.label, row.case_json, row.V_fsi, row.window, spec.fit.model_dump(mode="json", exclude={"K_formula"}),
                  loaded.K_start, loaded.formula, spec.scan.model_dump(mode="json") if spec.scan else None,
                  None if row.trajectory is None else (row.trajectory.t, row.trajectory.r),
                  _published_for(loaded, row.label)) for row in loaded.rows]
    if arguments:
        progress(f"fitk: fitting K for {len(arguments)} FSI case(s) on {min(jobs, len(arguments))} worker(s)")
    answers = resumable_map(rows.fit_row, arguments, jobs, partial, progress, "fitk: FSI cases")
    for row, answer in zip(loaded.rows, answers):
        answer["case"] = row.label
        answer["fsi_source"] = row.fsi_source
        progress(f"fitk: {row.label}: K = {answer['K']:.6g} ({answer['solves']} solves), V = "
                 f"{answer['V_model_um_s']:.6g} um/s against {answer['V_fsi_um_s']:.6g}")
    result: dict[str, Any] = {"mode": spec.fit.mode, "drag": "crft", "v_rtol": spec.fit.v_rtol}
    shared = None
    if spec.fit.mode == "shared" and answers:
        shared = _shared(loaded, answers)
    fits = [fit_entry(answer) for answer in answers]
    result["fits"] = fits
    if shared is not None:
        result["shared"] = shared
    regressions, formulas, points_table = _regressions(loaded, answers)
    result["regression"] = regressions
    if formulas:
        result["regression_file"] = REGRESSION_FILE
    result["solves"] = sum(answer["solves_total"] for answer in answers) + (shared["solves"] if shared else 0)
    result["integrations"] = sum(answer["integrations"] for answer in answers) + (shared["integrations"] if shared else 0)
    conventions = sorted({fit["second_moment"] for fit in fits if fit.get("second_moment")})
    result["second_moment"] = conventions[0] if len(conventions) == 1 else (conventions or None)
    tables = run_tables(answers, points_table, regressions)
    warnings = _warnings(answers)
    return {"result": result, "tables": tables, "formulas": formulas, "warnings": warnings}


def _published_for(loaded: LoadedFit, label: str) -> dict:
    """The published formulas a row is compared with: those of the regressions that take it (name -> KFormula JSON)."""
    return {item.name: loaded.published[item.name] for item in loaded.spec.regression
            if item.name in loaded.published and (item.rows is None or label in item.rows)}


def _warnings(answers: list[dict]) -> list[dict]:
    """Each warning once, naming the FSI cases that raised it ('points': how many)."""
    raised = []
    for answer in answers:
        for warning in answer["warnings"]:
            raised.append({"bound": warning["bound"], "message": warning["message"], "where": [answer["case"]]})
        if not answer["converged"]:
            raised.append({"bound": "fit_not_converged", "message": answer["message"], "where": [answer["case"]]})
    return [{"bound": item["bound"], "message": f"{', '.join(item['where'])}: {item['message']}", "points": item["points"]}
            for item in merge_warnings(raised, by=("bound", "message"))]


def _shared(loaded: LoadedFit, answers: list[dict]) -> dict:
    """Mode shared: the one K minimising the rms relative V error over the rows, each row's V at it."""
    from afms_cli.models.bar2d.case import Bar2DCase
    from afms_cli.workflows.fitk import fit as fitk

    curves = []
    for row, answer in zip(loaded.rows, answers):
        curve = fitk.VelocityOfK(Bar2DCase.model_validate(row.case_json), tuple(row.window), loaded.spec.fit.v_rtol,
                                 scale=answer["scale"])
        curves.append(curve)
    spec = loaded.spec.fit
    outcome = fitk.fit_shared(curves, [row.V_fsi for row in loaded.rows], [a["K"] for a in answers],
                              spec.v_rtol, spec.max_solves)
    per_case = []
    for row, curve in zip(loaded.rows, curves):
        V = curve(outcome.K, "shared")
        per_case.append({"case": row.label, "V_model_um_s": V * 1e6, "rel_error": V / row.V_fsi - 1.0})
    for answer, curve in zip(answers, curves):
        answer["evaluations"].extend(asdict(e) for e in curve.evaluations)
    conventions = sorted({str(answer["second_moment"]) for answer in answers})
    return {"K": outcome.K, "drag": "crft", "second_moment": conventions[0] if len(conventions) == 1 else conventions,
            "rms_rel_error": outcome.rel_error, "solves": outcome.solves,
            "integrations": sum(c.integrations for c in curves), "bracket": list(outcome.bracket),
            "message": outcome.message, "cases": per_case}


def _regressions(loaded: LoadedFit, answers: list[dict]):
    """Each regression of the fit file fitted on the rows' Ks or the K-points table: (entries, formulas, points)."""
    import numpy as np

    from afms_cli.workflows.fitk import fit as fitk

    results, formulas = [], []
    chosen: list = []
    points: dict[str, list] = {"name": [], "x": [], "K": []}
    for item in loaded.spec.regression:
        if item.points == "fits":
            chosen = [answer for answer in answers if item.rows is None or answer["case"] in item.rows]
            x = np.array([answer["regressors"][item.x] / item.scale for answer in chosen])
            K = np.array([answer["K"] for answer in chosen])
            conventions = {answer["second_moment"] for answer in chosen}
            if len(conventions) > 1:
                raise SolverError(f"fitk: regression {item.name}: the rows mix second-moment conventions "
                                  f"({', '.join(sorted(map(str, conventions)))}); their Ks do not belong to one formula")
            convention = conventions.pop()
        else:
            columns, sets = loaded.k_points["columns"], loaded.k_points["sets"]
            keep = np.array([item.set is None or s == item.set for s in sets])
            x = np.asarray(columns[item.x], float)[keep] / item.scale
            K = np.asarray(columns["K"], float)[keep]
            convention = item.second_moment
        try:
            fitted = fitk.regress(item.form, x, K)
        except SolverError as error:
            raise SolverError(f"{error} (regression {item.name})") from None
        entry = {"name": item.name, "x": item.x, "scale": item.scale, "form": item.form,
                 "coefficients": fitted.coefficients, "uncertainty": fitted.uncertainty,
                 "r_squared": fitted.r_squared, "x_range": list(fitted.x_range), "points": fitted.points,
                 "drag": "crft", "second_moment": convention}
        formulas.append({**entry, "source": f"afms fitk ({item.points})"})
        if item.name in loaded.published:
            entry = {**entry, "published": _published_entry(loaded.published[item.name], item.name, chosen)}
        results.append(entry)
        points["name"].extend([item.name] * x.size)
        points["x"].extend(x.tolist())
        points["K"].extend(K.tolist())
    return results, formulas, points


def _published_entry(formula: dict, name: str, answers: list[dict]) -> dict:
    """A published formula beside the fitted one: its coefficients, and per row its K and CRFT's V error with it."""
    rows = [{"case": answer["case"], **answer["published"][name]} for answer in answers if name in answer.get("published", {})]
    errors = [abs(row["rel_error"]) for row in rows if row["rel_error"] is not None]
    return {"name": formula.get("name"), "form": formula["form"], "coefficients": formula["coefficients"],
            "second_moment": formula.get("second_moment"), "source": formula.get("source"), "rows": rows,
            "max_abs_rel_error": max(errors) if errors else None}
