"""Running a fit file end to end: `afms fitk` (Sec 4.6-4.7, Table 4-1).

Loading reads the fit file (cases.fitk), its base bar2d case, the FSI table and time series (afms_cli.workflows.fitk.fsi),
the direct-K formula and the K-points table, and builds one validated bar2d case per FSI row. The run
key covers what changes a result: every row's case (after the columns are applied), its FSI velocity
and the content of its time series, the fit options, the formula and the K points; file names and the
title do not. The rows are fitted in parallel (joblib, loky processes; each row's answer is kept in
runs/fitk/.partial-<key>/ as it arrives, so an interrupted fit resumes), then a shared K and the
regressions; the run folder (written atomically, like every run) holds fits.parquet, evaluations.parquet,
bars.parquet (per_bar), trajectories.parquet, regression.parquet, regression_points.parquet,
regression_curves.parquet, regression.yaml (a K-formula file a bar2d case
can use as `K: {from: .../regression.yaml, name: ...}`), summary.json and the plots.
"""

from __future__ import annotations

import copy
import hashlib
import math
import time
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any, Callable

from afms_cli.errors import CaseError, SolverError
from afms_cli.engine.parallel import resumable_map
from afms_cli.engine.pipeline import Outcome
from afms_cli.engine.tables import table_column

#: The K-formula file a fit writes into its run folder.
REGRESSION_FILE = "regression.yaml"
#: Points of each fitted formula's curve in regression_curves.parquet.
CURVE_POINTS = 200


@dataclass(frozen=True)
class FitRow:
    """One FSI case, ready to fit."""

    label: str
    case_json: dict  # the normalised bar2d case of this row
    V_fsi: float  # m/s
    window: tuple[float, float]  # periods
    trajectory: Any = None  # afms_cli.workflows.fitk.fsi.Trajectory or None


@dataclass(frozen=True)
class LoadedFit:
    """A validated fit file with everything it refers to read in."""

    spec: Any  # cases.fitk.FitFile
    rows: list[FitRow]
    K_start: float
    formula: dict | None
    k_points: dict | None  # {'columns': {name: list}, 'sets': list}
    key_identity: dict
    case_file: str = "fit.yaml"

    def identity(self) -> dict:
        """What keys the run: the fit file with its base case, FSI rows, formula and K points by content."""
        return self.key_identity

    def normalised(self) -> dict:
        """What the run folder keeps as fit.yaml: the identity with the title."""
        return {"title": self.spec.title, **self.key_identity}


def load_fit(source: str | Path | dict) -> LoadedFit:
    """Validate a fit file (or mapping) and read its base case, FSI files, formula and K points.

    Raises
    ------
    CaseError
        One line per problem: the fit file's field, or the CSV file, row and column.
    """
    from afms_cli.inputs.files import read_yaml

    origin = None if isinstance(source, dict) else str(source)
    raw = copy.deepcopy(source) if isinstance(source, dict) else read_yaml(source)
    folder = Path(source).parent if origin is not None else Path.cwd()
    try:
        return _load_fit(raw, folder)
    except CaseError as error:
        if error.source is not None:  # a CSV's own problem names its file
            raise
        raise CaseError(error.problems, source=origin) from None


def _load_fit(raw: dict, folder: Path) -> LoadedFit:
    from pydantic import ValidationError

    from afms_cli.models.bar2d.case import Bar2DCase
    from afms_cli.workflows.fitk.case import FitFile
    from afms_cli.schema.k_formula import KFormula
    from afms_cli.inputs.references import pick_formula
    from afms_cli.inputs.validation import format_validation_error
    from afms_cli.inputs.files import referenced_path
    from afms_cli.workflows.fitk.fsi import read_k_points

    try:
        spec = FitFile.model_validate(raw)
    except ValidationError as error:
        raise CaseError(format_validation_error(error, model_cls=FitFile)) from None
    formula = None
    if spec.fit.K_formula is not None:
        reference = {"from": spec.fit.K_formula.source, "name": spec.fit.K_formula.name}
        chosen = pick_formula({k: v for k, v in reference.items() if v is not None}, folder, "fit.K_formula")
        try:
            formula = KFormula.model_validate(chosen).model_dump(mode="json")
        except ValidationError as error:
            raise CaseError(format_validation_error(error, prefix="fit.K_formula", model_cls=KFormula)) from None
    rows, K_start = [], 1.0
    if spec.fsi is not None:
        base_normal, K_start = _base(spec, folder)
        if spec.fit.K_start is not None:
            K_start = spec.fit.K_start
        base_normal["drag"]["K"] = K_start  # the base's own K is only a start: the key holds K_start once
        rows = _rows(spec, folder, base_normal, Bar2DCase)
        if formula is not None:
            _check_formula(formula, rows)
    _check_regressions(spec, rows)
    k_points = None
    if spec.k_points is not None:
        path = referenced_path(spec.k_points, folder)
        header, columns, sets = read_k_points(path)
        k_points = {"columns": {name: values.tolist() for name, values in columns.items()}, "sets": sets}
        for i, item in enumerate(spec.regression):
            if item.points != "k_points":
                continue
            if item.x not in columns:
                raise CaseError(f"regression[{i}] ({item.name}): the K-points table {path} has no column "
                                f"'{item.x}' (it has: {', '.join(header)})")
            if item.set is not None and item.set not in sets:
                raise CaseError(f"regression[{i}] ({item.name}).set: no rows with set {item.set!r} in {path}")
            keep = [item.set is None or value == item.set for value in sets]
            _check_points(i, item, [x for x, kept in zip(columns[item.x], keep) if kept])
    identity = {
        "fit": spec.fit.model_dump(mode="json", exclude={"K_formula"}) | {"K_start": K_start},
        "scan": spec.scan.model_dump(mode="json") if spec.scan else None,
        "rows": [{"case": row.label, "point": row.case_json, "V_fsi": row.V_fsi, "window": list(row.window),
                  "trajectory": _digest(row.trajectory)} for row in rows],
        "K_formula": formula,
        "k_points": k_points,
        "regression": [item.model_dump(mode="json") for item in spec.regression],
    }
    return LoadedFit(spec, rows, K_start, formula, k_points, identity)


def _check_formula(formula: dict, rows: list[FitRow]) -> None:
    """The direct-K formula must be K(alpha) and hold for the cases' second-moment convention."""
    if formula["x"] != "alpha":
        raise CaseError(f"fit.K_formula: the direct-K method gives each bar the K of its slenderness; the formula "
                        f"{formula['name']} is K({formula['x']}), one K for all bars: use a K(alpha) formula")
    for row in rows:
        flagellum = row.case_json["flagellum"]
        convention = flagellum.get("second_moment") if flagellum["section"] == "rectangular" else None
        if formula.get("second_moment") and convention and convention != formula["second_moment"]:
            raise CaseError(f"fit.K_formula: {formula['name']} holds for second_moment {formula['second_moment']}, "
                            f"but case {row.label!r} uses {convention} (K depends on the convention, NOTES.md)")


def _check_regressions(spec, rows: list[FitRow]) -> None:
    """Regressions on this fit's Ks: enough cases, distinct regressor values, one convention (before fitting)."""
    from afms_cli.models.bar2d.case import Bar2DCase
    from afms_cli.workflows.fitk.fit import regressor

    cases = [Bar2DCase.model_validate(row.case_json) for row in rows]
    for i, item in enumerate(spec.regression):
        if item.points != "fits":
            continue
        values = [regressor(case, item.x, 1.0) for case in cases]
        missing = [row.label for row, value in zip(rows, values) if value is None]
        if missing:
            raise CaseError(f"regression[{i}] ({item.name}): x = beta is mu f / E, and case {missing[0]!r} gives "
                            "flagellum.bending_stiffness instead of material.youngs_modulus")
        _check_points(i, item, values)
        conventions = {case.flagellum.second_moment if case.flagellum.section == "rectangular" else None
                       for case in cases}
        if len(conventions) > 1:
            raise CaseError(f"regression[{i}] ({item.name}): the cases mix second-moment conventions; their Ks do not "
                            "belong to one formula")


def _check_points(i: int, item, x: list[float]) -> None:
    from afms_cli.schema.k_formula import FORM_COEFFICIENTS

    needed = len(FORM_COEFFICIENTS[item.form])
    if len(x) < needed:
        raise CaseError(f"regression[{i}] ({item.name}): a {item.form} formula needs at least {needed} K values, "
                        f"there are {len(x)}")
    if len(set(x)) < 2:
        raise CaseError(f"regression[{i}] ({item.name}): every K value has the same {item.x}; nothing to regress on")


def _base(spec, folder: Path) -> tuple[dict, float]:
    """The base bar2d case, normalised, and the K it starts from."""
    from afms_cli.models.bar2d.case import Bar2DCase
    from afms_cli.inputs.validation import validate, under
    from afms_cli.inputs.references import read_one_case
    from afms_cli.engine.registry import case_models

    base_raw = read_one_case(spec.base, folder, "base", "a fit's base is one bar2d case; the FSI rows are its variations")
    try:
        base = validate(base_raw, Bar2DCase, "", case_models)
    except CaseError as error:
        raise CaseError([under("base", problem) for problem in error.problems]) from None
    if base.drag.model != "crft":
        raise CaseError(f"base.drag.model: fitk fits the CRFT factor K; the base case uses {base.drag.model}")
    if base.actuation.head_motion is not None and base.actuation.head_motion.tethered:
        raise CaseError("base.actuation.head_motion.tethered: a held root does not swim; fitk fits K to "
                        "free-swimming velocities (remove tethered)")
    K = base.drag.K
    K_start = float(K) if isinstance(K, float) else (float(sum(K) / len(K)) if isinstance(K, list) else 1.0)
    normal = base.model_dump(mode="json", exclude_none=True)
    if spec.fit.second_moment is not None:
        if base.flagellum.section != "rectangular":
            raise CaseError("fit.second_moment: the base flagellum is circular; the convention applies to "
                            "rectangular sections only")
        normal["flagellum"]["second_moment"] = spec.fit.second_moment
    return normal, K_start


def _rows(spec, folder: Path, base_normal: dict, model_cls) -> list[FitRow]:
    from afms_cli.inputs.paths import check_path, set_path
    from afms_cli.inputs.files import referenced_path
    from afms_cli.workflows.fitk.fsi import read_table, read_trajectory
    from afms_cli.physics.k_formulas import window_velocity

    fsi = spec.fsi
    for column, path in fsi.columns.items():
        check_path(model_cls, path, f"fsi.columns.{column}")
        if path.split(".")[0] == "drag":
            raise CaseError(f"fsi.columns.{column}: '{path}' is what fitk fits; FSI rows give the swimmer and "
                            "its actuation")
    table_path = referenced_path(fsi.table, folder)
    table = read_table(table_path, fsi.columns, fsi.ignore_columns)
    chosen = table.rows
    if fsi.rows is not None:
        labels = [row.case for row in table.rows]
        missing = [label for label in fsi.rows if label not in labels]
        if missing:
            raise CaseError(f"fsi.rows: no case {missing[0]!r} in {table_path} (it has: {', '.join(labels)})")
        chosen = [row for row in table.rows if row.case in fsi.rows]
    rows = []
    for fsi_row in chosen:
        raw = copy.deepcopy(base_normal)
        for column, path in fsi.columns.items():
            set_path(raw, path, fsi_row.parameters[column])
        case = _row_case(raw, model_cls, table_path, fsi_row, fsi.columns)
        periods, last = case.numerics.periods, case.numerics.velocity_periods
        window = (float(periods - last), float(periods))
        trajectory = None
        V_fsi = fsi_row.V_ave
        if fsi_row.trajectory is not None:
            if fsi.velocity_periods is not None:
                window = tuple(float(p) for p in fsi.velocity_periods)
                if window[1] > periods:
                    raise CaseError(f"fsi.velocity_periods: the window ends at period {window[1]:g}, after the "
                                    f"case's numerics.periods ({periods}) for row {fsi_row.case!r}")
            trajectory = read_trajectory(fsi_row.trajectory)
            f = case.actuation.frequency
            if trajectory.t[-1] < window[1] / f * (1 - 1e-9):
                raise CaseError(f"the series ends at t = {trajectory.t[-1]:.6g} s; V_ave over periods "
                                f"{window[0]:g}-{window[1]:g} needs t up to {window[1] / f:.6g} s (f = {f:g} Hz)",
                                source=str(fsi_row.trajectory))
            V_fsi, _ = window_velocity(trajectory.t, trajectory.r[:, 0], trajectory.r[:, 1], window[0] / f, window[1] / f)
            if not V_fsi > 0:
                raise CaseError("the head does not move over the compared periods (V_ave = 0)",
                                source=str(fsi_row.trajectory))
        rows.append(FitRow(fsi_row.case, case.model_dump(mode="json", exclude_none=True), float(V_fsi), window,
                           trajectory))
    return rows


def _row_case(raw: dict, model_cls, table_path: Path, fsi_row, columns: dict):
    """Validate one row's case; a problem names the file, the row and the column it came from."""
    from pydantic import ValidationError

    from afms_cli.inputs.validation import format_validation_error

    try:
        return model_cls.model_validate(raw)
    except ValidationError as error:
        lines = format_validation_error(error, model_cls=model_cls)
    problems = []
    for line in lines:
        location, _, message = line.partition(": ")
        column = next((c for c, path in columns.items() if location == path), None)
        if column is not None:
            problems.append(f"row {fsi_row.row}, column {column} ({columns[column]}): {message}")
        else:
            problems.append(f"row {fsi_row.row} (case {fsi_row.case!r}): {line}")
    raise CaseError(problems, source=str(table_path))


def _digest(trajectory) -> str | None:
    if trajectory is None:
        return None
    digest = hashlib.sha256()
    digest.update(trajectory.t.tobytes())
    digest.update(trajectory.r.tobytes())
    return digest.hexdigest()


# ------------------------------------------------------------------------------------------- running


def load_input(source: str | Path | dict, context=None) -> LoadedFit:
    """The pipeline's load step (engine.registry: fitk.load_input)."""
    return load_fit(source)


def compute(loaded: LoadedFit, context) -> Outcome:
    """The pipeline's compute step: every row fitted (resumable, in `jobs` workers), the shared K, the regressions.

    Raises
    ------
    CaseError
        Bad FSI data found while fitting.
    SolverError
        A K that cannot be found, or a bar2d solve that fails (nothing is written).
    """
    import yaml

    jobs = context.options["jobs"]
    started = time.perf_counter()
    outcome = compute_fit(loaded, jobs, context.progress, context.partial())  # each fitted row, kept until committed
    outcome["result"]["timing"] = {"jobs": jobs, "fit_s": time.perf_counter() - started}
    texts = {}
    if outcome["formulas"]:
        texts[REGRESSION_FILE] = yaml.safe_dump({"afms": "k-formulas", "formulas": outcome["formulas"]}, sort_keys=False)
    return Outcome(result=outcome["result"], tables=outcome["tables"], warnings=outcome["warnings"], texts=texts)


def compute_fit(loaded: LoadedFit, jobs: int, progress: Callable[[str], None], partial: Path | None = None) -> dict:
    """Fit every row, then the shared K and the regressions; the result, tables and formulas of a run.

    With `partial`, each row's answer is written there (atomically) as soon as it is fitted, and rows
    already there are not fitted again: an interrupted fit resumes.
    """
    spec = loaded.spec
    arguments = [(row.label, row.case_json, row.V_fsi, row.window, spec.fit.model_dump(mode="json", exclude={"K_formula"}),
                  loaded.K_start, loaded.formula, spec.scan.model_dump(mode="json") if spec.scan else None,
                  None if row.trajectory is None else (row.trajectory.t, row.trajectory.r)) for row in loaded.rows]
    if arguments:
        progress(f"fitk: fitting K for {len(arguments)} FSI case(s) on {min(jobs, len(arguments))} worker(s)")
    answers = resumable_map(fit_row, arguments, jobs, partial, progress, "fitk: FSI cases")
    for row, answer in zip(loaded.rows, answers):
        answer["case"] = row.label
        progress(f"fitk: {row.label}: K = {answer['K']:.6g} ({answer['solves']} solves), V = "
                 f"{answer['V_model_um_s']:.6g} um/s against {answer['V_fsi_um_s']:.6g}")
    result: dict[str, Any] = {"mode": spec.fit.mode, "drag": "crft", "v_rtol": spec.fit.v_rtol}
    shared = None
    if spec.fit.mode == "shared" and answers:
        shared = _shared(loaded, answers)
    fits = [_fit_entry(answer) for answer in answers]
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
    tables = _tables(answers, points_table, regressions)
    warnings = _warnings(answers)
    return {"result": result, "tables": tables, "formulas": formulas, "warnings": warnings}


def _warnings(answers: list[dict]) -> list[dict]:
    """Each warning once, naming the FSI cases that raised it ('points': how many)."""
    seen: dict[tuple, list] = {}
    for answer in answers:
        raised = list(answer["warnings"])
        if not answer["converged"]:
            raised.append({"bound": "fit_not_converged", "message": answer["message"]})
        for warning in raised:
            seen.setdefault((warning["bound"], warning["message"]), []).append(answer["case"])
    return [{"bound": bound, "message": f"{', '.join(cases)}: {message}", "points": len(cases)}
            for (bound, message), cases in seen.items()]


def fit_row(label: str, case_json: dict, V_fsi: float, window, fit: dict, K_start: float, formula: dict | None,
            scan: dict | None, trajectory) -> dict:
    """Fit one FSI row (a joblib task: plain arguments in, plain values out).

    Raises
    ------
    SolverError
        Naming the row and the case's parameters.
    """
    from afms_cli.models.bar2d.case import Bar2DCase
    from afms_cli.models.bar2d.solve import describe

    case = Bar2DCase.model_validate(case_json)
    try:
        return _fit_row(case, V_fsi, window, fit, K_start, formula, scan, trajectory)
    except SolverError as error:
        raise SolverError(f"fitk, FSI case {label!r}: {error}" + ("" if "[N=" in str(error) else f" [{describe(case)}]")) from None


def _fit_row(case, V_fsi: float, window, fit: dict, K_start: float, formula: dict | None, scan: dict | None,
             trajectory) -> dict:
    import numpy as np

    from afms_cli.schema.k_formula import KFormula
    from afms_cli.physics.k_formulas import position_error
    from afms_cli.workflows.fitk import fit as fitk
    from afms_cli.units import round_significant

    curve = fitk.VelocityOfK(case, tuple(window), fit["v_rtol"])
    bracket = tuple(fit["bracket"]) if fit.get("bracket") else None
    outcome = fitk.fit_K(curve, V_fsi, K_start, fit["v_rtol"], fit["max_solves"], bracket)
    answer: dict[str, Any] = {
        "K": outcome.K, "V_fsi_um_s": round_significant(V_fsi * 1e6), "V_model_um_s": outcome.V * 1e6, "rel_error": outcome.rel_error,
        "solves": outcome.solves, "converged": outcome.converged, "message": outcome.message,
        "bracket": list(outcome.bracket) if outcome.bracket else None, "scale": curve.scale,
        "second_moment": case.flagellum.second_moment if case.flagellum.section == "rectangular" else None,
        "regressors": {x: fitk.regressor(case, x, 1.0) for x in ("alpha", "lambda", "beta")},
        "window": list(window), "length_m": case.flagellum.length,
    }
    answer["warnings"] = [warning.as_dict() for warning in curve.warnings(outcome.K)]
    best = curve.evaluations[[e.K for e in curve.evaluations].index(outcome.K)]
    answer["y0a_um"], answer["F_a_N"] = best.y0a * 1e6, best.F_a
    if trajectory is not None:
        t_fsi, r_fsi = (np.asarray(a, float) for a in trajectory)
        t_model, r_model = curve.head_path(outcome.K)
        inside = t_fsi <= t_model[-1] * (1 + 1e-12)
        error = position_error(t_model, r_model, t_fsi[inside], r_fsi[inside], case.flagellum.length)
        f = case.actuation.frequency
        compared = (t_fsi[inside] >= window[0] / f * (1 - 1e-12)) & (t_fsi[inside] <= window[1] / f * (1 + 1e-12))
        model_at = np.column_stack([np.interp(t_fsi[inside], t_model, r_model[:, k]) for k in range(2)]) - r_model[0]
        answer["trajectory"] = {"t_s": t_fsi[inside], "period": t_fsi[inside] * f,
                                "x_fsi_um": (r_fsi[inside, 0] - r_fsi[0, 0]) * 1e6,
                                "y_fsi_um": (r_fsi[inside, 1] - r_fsi[0, 1]) * 1e6,
                                "x_model_um": model_at[:, 0] * 1e6, "y_model_um": model_at[:, 1] * 1e6,
                                "error_over_L": error}
        answer["max_position_error"] = float(error[compared].max()) if compared.any() else None
        answer["max_position_error_all"] = float(error.max())
        if not inside.all():
            answer["warnings"].append({"bound": "trajectory_beyond_run", "message": (
                f"the FSI series runs to t = {t_fsi[-1]:.4g} s, the model to {t_model[-1]:.4g} s "
                f"(numerics.periods): positions are compared up to {t_model[-1]:.4g} s only")})
    if fit["mode"] == "per_bar":
        K_bars = fitk.direct_K(case, KFormula.model_validate(formula))
        V_direct = curve(K_bars, "direct")
        V_rft = curve(0.0, "rft")
        answer["direct"] = {"K_bars": K_bars.tolist(), "V_um_s": V_direct * 1e6, "rel_error": V_direct / V_fsi - 1.0,
                            "V_rft_um_s": V_rft * 1e6, "rft_rel_error": V_rft / V_fsi - 1.0}
        low, high = formula["x_range"] or (-math.inf, math.inf)
        alphas = fitk.bar_alphas(case) / formula["scale"]
        if alphas.min() < low or alphas.max() > high:
            answer["warnings"].append({"bound": "k_formula_range", "message": (
                f"direct-K: bar slenderness {alphas.min():.4g}-{alphas.max():.4g} lies outside the formula's "
                f"alpha range {low:.4g}-{high:.4g} (extrapolated)")})
    if scan is not None:
        first, last = scan["K"]
        Ks = np.geomspace(first, last, scan["points"]) if scan["spacing"] == "log" else np.linspace(first, last, scan["points"])
        for K in Ks:
            try:
                curve(float(K), "scan")
            except SolverError as error:  # a scan point is for the figure: say so, keep the fit
                answer["warnings"].append({"bound": "scan_point_failed", "message": f"scan K = {K:.4g}: {error}"})
    answer["evaluations"] = [asdict(e) for e in curve.evaluations]
    answer["solves_total"] = len(curve.evaluations)
    answer["integrations"] = curve.integrations
    return answer


def _shared(loaded: LoadedFit, answers: list[dict]) -> dict:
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


def _fit_entry(answer: dict) -> dict:
    keys = ("case", "K", "V_fsi_um_s", "V_model_um_s", "rel_error", "solves", "converged", "bracket", "second_moment",
            "y0a_um", "F_a_N", "max_position_error", "max_position_error_all")
    entry = {key: answer[key] for key in keys if key in answer}
    entry["drag"] = "crft"
    entry.update({name: value for name, value in answer["regressors"].items()})
    if "direct" in answer:
        direct = answer["direct"]
        entry["direct_K"] = {"V_model_um_s": direct["V_um_s"], "rel_error": direct["rel_error"],
                             "K_root": direct["K_bars"][0], "K_tip": direct["K_bars"][-1]}
        entry["rft"] = {"V_model_um_s": direct["V_rft_um_s"], "rel_error": direct["rft_rel_error"]}
    return entry


def _regressions(loaded: LoadedFit, answers: list[dict]):
    import numpy as np

    from afms_cli.workflows.fitk import fit as fitk

    results, formulas = [], []
    points: dict[str, list] = {"name": [], "x": [], "K": []}
    for item in loaded.spec.regression:
        if item.points == "fits":
            x = np.array([answer["regressors"][item.x] / item.scale for answer in answers])
            K = np.array([answer["K"] for answer in answers])
            conventions = {answer["second_moment"] for answer in answers}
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
        results.append(entry)
        formulas.append({**entry, "source": f"afms fitk ({item.points})"})
        points["name"].extend([item.name] * x.size)
        points["x"].extend(x.tolist())
        points["K"].extend(K.tolist())
    return results, formulas, points


def _tables(answers: list[dict], points: dict, regressions: list[dict]) -> dict:
    import numpy as np

    tables: dict[str, dict] = {}
    if answers:
        rows = []
        for answer in answers:
            entry = _fit_entry(answer)
            row = {key: value for key, value in entry.items() if not isinstance(value, (dict, list))}
            row["bracket_low"], row["bracket_high"] = (answer["bracket"] or [None, None])
            row["integrations"] = answer["integrations"]
            if "direct" in answer:
                row["V_direct_um_s"] = answer["direct"]["V_um_s"]
                row["rel_error_direct"] = answer["direct"]["rel_error"]
                row["V_rft_um_s"] = answer["direct"]["V_rft_um_s"]
                row["rel_error_rft"] = answer["direct"]["rft_rel_error"]
            rows.append(row)
        keys = list(dict.fromkeys(key for row in rows for key in row))
        tables["fits"] = {key: table_column([row.get(key) for row in rows]) for key in keys}
        evaluations: dict[str, list] = {"case": [], "K": [], "V_model_um_s": [], "V_fsi_um_s": [], "rel_error": [],
                                        "y0a_um": [], "F_a_N": [], "integrations": [], "stage": []}
        for answer in answers:
            for e in answer["evaluations"]:
                evaluations["case"].append(answer["case"])
                evaluations["K"].append(e["K"] if math.isfinite(e["K"]) else None)
                evaluations["V_model_um_s"].append(e["V"] * 1e6)
                evaluations["V_fsi_um_s"].append(answer["V_fsi_um_s"])
                evaluations["rel_error"].append(e["V"] * 1e6 / answer["V_fsi_um_s"] - 1.0)
                evaluations["y0a_um"].append(e["y0a"] * 1e6)
                evaluations["F_a_N"].append(e["F_a"])
                evaluations["integrations"].append(e["integrations"])
                evaluations["stage"].append(e["stage"])
        tables["evaluations"] = {key: table_column(values) for key, values in evaluations.items()}
        bars: dict[str, list] = {"case": [], "bar": [], "K_direct": [], "K_effective": []}
        for answer in answers:
            if "direct" in answer:
                for i, K in enumerate(answer["direct"]["K_bars"]):
                    bars["case"].append(answer["case"])
                    bars["bar"].append(i + 1)
                    bars["K_direct"].append(K)
                    bars["K_effective"].append(answer["K"])
        if bars["bar"]:
            tables["bars"] = {key: table_column(values) for key, values in bars.items()}
        trajectories = [answer for answer in answers if "trajectory" in answer]
        if trajectories:
            columns: dict[str, list] = {"case": []}
            for answer in trajectories:
                table = answer["trajectory"]
                columns["case"].extend([answer["case"]] * len(table["t_s"]))
                for key, values in table.items():
                    columns.setdefault(key, []).extend(np.asarray(values).tolist())
            tables["trajectories"] = {key: table_column(values) for key, values in columns.items()}
    if regressions:
        tables["regression_points"] = {key: table_column(values) for key, values in points.items()}
        coefficients: dict[str, list] = {"name": [], "x": [], "form": [], "scale": [], "coefficient": [], "value": [],
                                         "uncertainty": [], "r_squared": [], "points": []}
        for entry in regressions:
            for name, value in entry["coefficients"].items():
                row = {"name": entry["name"], "x": entry["x"], "form": entry["form"], "scale": entry["scale"],
                       "coefficient": name, "value": value, "uncertainty": entry["uncertainty"][name],
                       "r_squared": entry["r_squared"], "points": entry["points"]}
                for key, item in row.items():
                    coefficients[key].append(item)
        tables["regression"] = {key: table_column(values) for key, values in coefficients.items()}
        from afms_cli.physics.k_formulas import evaluate_form

        curves: dict[str, list] = {"name": [], "x": [], "K": []}
        for entry in regressions:  # the fitted formula over its range, for the plots (which never compute)
            x = np.linspace(*entry["x_range"], CURVE_POINTS)
            curves["name"].extend([entry["name"]] * x.size)
            curves["x"].extend(x.tolist())
            curves["K"].extend(evaluate_form(entry["form"], x, *entry["coefficients"].values()).tolist())
        tables["regression_curves"] = {key: table_column(values) for key, values in curves.items()}
    return tables
