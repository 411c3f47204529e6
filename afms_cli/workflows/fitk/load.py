"""Loading a fit file for `afms fitk` (Sec 4.6-4.7): everything it refers to read, one bar2d case per FSI row.

Owns FitRow (one FSI case, ready to fit), LoadedFit (what the pipeline's load step returns) and load_fit.
Loading reads the fit file (workflows.fitk.case), its base bar2d case, the FSI table and time series
(workflows.fitk.fsi), the direct-K formula and the K-points table, and builds one validated bar2d case
per FSI row; the checks a fit needs before anything is solved (a direct-K formula of alpha in the cases'
second-moment convention, regressions with enough distinct regressor values) are made here. The run key
covers what changes a result: every row's case (after the columns are applied), its FSI velocity and the
content of its time series, the fit options, the formula and the K points; file names and the title do not.
"""

from __future__ import annotations

import copy
import hashlib
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from afms_cli.errors import CaseError


@dataclass(frozen=True)
class FitRow:
    """One FSI case, ready to fit.

    Attributes
    ----------
    label : str
        The row's case label.
    case_json : dict
        The normalised bar2d case of this row (the base with the row's columns).
    V_fsi : float, m/s
        The FSI velocity K is fitted to (the table's, or the series' over `window`).
    window : (float, float)
        The periods V_ave is taken over.
    trajectory : afms_cli.workflows.fitk.fsi.Trajectory or None
        The FSI head series, when the row names one (or once its reference is solved).
    reference : dict or None
        With fsi.model: the row's reference case (normalised), solved by afms (V_fsi is None until then).
    fsi_source : dict or None
        Where the FSI values came from: {'from': 'csv', 'table': name}, or the solved reference's report.
    """

    label: str
    case_json: dict
    V_fsi: float | None
    window: tuple[float, float]
    trajectory: Any = None
    reference: dict | None = None
    fsi_source: dict | None = None
    cells: dict | None = None


@dataclass(frozen=True)
class LoadedFit:
    """A validated fit file with everything it refers to read in (what fitk's load step returns).

    Attributes
    ----------
    spec : workflows.fitk.case.FitFile
    rows : list of FitRow
    K_start : float
        Where every row's K search starts (fit.K_start, else the base case's K).
    formula : dict or None
        The direct-K formula (fit.K_formula), validated, as JSON.
    k_points : dict or None
        The K-points table: {'columns': {name: list}, 'sets': list}.
    key_identity : dict
        What keys the run (`identity`).
    published : dict
        Regression name -> the published formula it is compared with (KFormula JSON).
    case_file : str
        The name the normalised fit file is written under in the run folder.
    """

    spec: Any
    rows: list[FitRow]
    K_start: float
    formula: dict | None
    k_points: dict | None
    key_identity: dict
    published: dict = field(default_factory=dict)
    case_file: str = "fit.yaml"

    def identity(self) -> dict:
        """What keys the run: the fit file with its base case, FSI rows, formula and K points by content."""
        return self.key_identity

    def normalised(self) -> dict:
        """What the run folder keeps as fit.yaml: the identity with the title."""
        return {"title": self.spec.title, **self.key_identity}


def load_fit(source: str | Path | dict) -> LoadedFit:
    """Validate a fit file (or mapping) and read its base case, FSI files, formula and K points.

    Parameters
    ----------
    source : path or dict
        The fit file, or its mapping (relative paths then from the working directory).

    Returns
    -------
    LoadedFit
        The fit file, one FitRow per chosen FSI row, K_start, the direct-K formula and the K points.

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
    """load_fit on the file's mapping, relative paths from `folder` (CaseErrors not yet naming the file)."""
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
    published = {}
    for i, item in enumerate(spec.regression):
        if item.published is None:
            continue
        reference = {"from": item.published.source, "name": item.published.name}
        chosen = pick_formula({k: v for k, v in reference.items() if v is not None}, folder, f"regression[{i}].published")
        try:
            published[item.name] = KFormula.model_validate(chosen).model_dump(mode="json")
        except ValidationError as error:
            raise CaseError(format_validation_error(error, prefix=f"regression[{i}].published", model_cls=KFormula)) from None
        if published[item.name]["x"] == "beta":
            stiff = [row.label for row in rows if "bending_stiffness" in row.case_json["flagellum"]
                     and (item.rows is None or row.label in item.rows)]
            if stiff:
                raise CaseError(f"regression[{i}].published: {published[item.name]['name']} is in beta = mu f / E, and "
                                f"case {stiff[0]!r} gives flagellum.bending_stiffness instead of material.youngs_modulus")
        convention = published[item.name].get("second_moment")
        for row in rows:
            flagellum = row.case_json["flagellum"]
            own = flagellum.get("second_moment") if flagellum["section"] == "rectangular" else None
            if convention and own and own != convention and (item.rows is None or row.label in item.rows):
                raise CaseError(f"regression[{i}].published: {published[item.name]['name']} holds for second_moment "
                                f"{convention}, but case {row.label!r} uses {own} (K depends on the convention, NOTES.md)")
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
        "rows": [{"case": row.label, "point": row.case_json, "window": list(row.window),
                  **({"reference": row.reference} if row.reference is not None else
                     {"V_fsi": row.V_fsi, "trajectory": _digest(row.trajectory)})} for row in rows],
        "K_formula": formula,
        "k_points": k_points,
        "regression": [item.model_dump(mode="json", exclude={"published"}) for item in spec.regression],
        "published": published,
    }
    return LoadedFit(spec, rows, K_start, formula, k_points, identity, published)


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
    labels = [row.label for row in rows]
    for i, item in enumerate(spec.regression):
        if item.points != "fits":
            continue
        missing = [label for label in item.rows or () if label not in labels]
        if missing:
            raise CaseError(f"regression[{i}] ({item.name}).rows: no FSI row {missing[0]!r} (rows: {', '.join(labels)})")
        picked = [(row, case) for row, case in zip(rows, cases) if item.rows is None or row.label in item.rows]
        values = [regressor(case, item.x, 1.0) for _, case in picked]
        missing = [row.label for (row, _), value in zip(picked, values) if value is None]
        if missing:
            raise CaseError(f"regression[{i}] ({item.name}): x = beta is mu f / E, and case {missing[0]!r} gives "
                            "flagellum.bending_stiffness instead of material.youngs_modulus")
        _check_points(i, item, values)
        conventions = {case.flagellum.second_moment if case.flagellum.section == "rectangular" else None
                       for _, case in picked}
        if len(conventions) > 1:
            raise CaseError(f"regression[{i}] ({item.name}): the cases mix second-moment conventions; their Ks do not "
                            "belong to one formula")


def _check_points(i: int, item, x: list[float]) -> None:
    """A regression's x values: enough for its form's coefficients, and not all the same."""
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
    """One FitRow per chosen row of the FSI table: the base case with the row's columns, its window and V_fsi."""
    from afms_cli.inputs.paths import check_path, set_path
    from afms_cli.inputs.files import referenced_path
    from afms_cli.workflows.fitk.fsi import read_fsi_table, read_trajectory
    from afms_cli.physics.k_formulas import window_velocity

    fsi = spec.fsi
    for column, path in fsi.columns.items():
        check_path(model_cls, path, f"fsi.columns.{column}")
        if path.split(".")[0] == "drag":
            raise CaseError(f"fsi.columns.{column}: '{path}' is what fitk fits; FSI rows give the swimmer and "
                            "its actuation")
    table_path = referenced_path(fsi.table, folder)
    solved = fsi.model.source if fsi.model is not None else None
    if fsi.model is not None:
        overlap = sorted(set(fsi.model.set) & set(fsi.columns.values()))
        if overlap:
            raise CaseError(f"fsi.model.set.{overlap[0]}: a column of the FSI table sets it for each row; the "
                            "reference is the row's own swimmer")
    table = read_fsi_table(table_path, fsi.columns, fsi.ignore_columns, solved)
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
        if fsi.model is not None:
            if fsi.velocity_periods is not None:
                window = _window(fsi.velocity_periods, periods, fsi_row)
            reference = _reference_case(case, fsi.model, model_cls, table_path, fsi_row)
            rows.append(FitRow(fsi_row.case, case.model_dump(mode="json", exclude_none=True), None, window,
                               reference=reference, cells=dict(fsi_row.cells)))
            continue
        trajectory = None
        V_fsi = fsi_row.V_ave
        if fsi_row.trajectory is not None:
            if fsi.velocity_periods is not None:
                window = _window(fsi.velocity_periods, periods, fsi_row)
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
                           trajectory, fsi_source={"from": "csv", "table": table_path.name}))
    return rows


def _window(velocity_periods, periods: int, fsi_row) -> tuple[float, float]:
    """fsi.velocity_periods as a window, inside the case's run."""
    window = tuple(float(p) for p in velocity_periods)
    if window[1] > periods:
        raise CaseError(f"fsi.velocity_periods: the window ends at period {window[1]:g}, after the "
                        f"case's numerics.periods ({periods}) for row {fsi_row.case!r}")
    return window


def _reference_case(case, model, model_cls, table_path: Path, fsi_row) -> dict:
    """The row's case in the reference model (fsi.model), validated; a problem names the row and the model."""
    from pydantic import ValidationError

    from afms_cli.inputs.validation import format_validation_error
    from afms_cli.models.bar2d.case import reference_case_of

    try:
        data = reference_case_of(case, model)
        reference = model_cls.model_validate(data)
    except ValidationError as error:
        problem = format_validation_error(error, model_cls=model_cls)[0]
        raise CaseError(f"row {fsi_row.row} (case {fsi_row.case!r}): fsi.model ({model.source}) cannot represent "
                        f"this row: {problem}", source=str(table_path)) from None
    except ValueError as error:
        raise CaseError(f"fsi.model.{error}") from None
    return reference.model_dump(mode="json", exclude_none=True)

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
    """A content hash of a time series (its values, not its file name), for the run key."""
    if trajectory is None:
        return None
    digest = hashlib.sha256()
    digest.update(trajectory.t.tobytes())
    digest.update(trajectory.r.tobytes())
    return digest.hexdigest()
