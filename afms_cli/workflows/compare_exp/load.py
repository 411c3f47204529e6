"""Loading a compare-exp file (Sec 3.9, Chapter 5): every CSV read, every model's case at every row built.

Owns ModelBase (a model's case read and validated once), Task (one model solve), LoadedCompare (what the
pipeline's load step returns), load_compare, calibration_group and row_amplitude. Loading reads the file
(workflows.compare_exp.case), its DMA table and experiment tables (workflows.compare_exp.experiments) and
each model's case (a case of its point model: K formulas and master-curve materials resolved as in that
command). A model's K given as `{fit: fitk file}` is the fit's answer (run by afms fitk through the
pipeline, or answered from the run store). The amplitude-voltage calibrations are fitted here
(workflows.compare_exp.calibration), and each row's case is its model's case with the row's frequency and
head amplitude (the measured one, else the calibration's at the row's voltage), validated before anything
is solved; so are the points of the model curves.

The run key covers the normalised file without its title, the parsed content of every CSV (not the file
names), each model's normalised case and resolved K.
"""

from __future__ import annotations

import copy
import hashlib
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any, Callable

from afms_cli.errors import CaseError
from afms_cli.engine.progress import quiet
from afms_cli.workflows.compare_exp.predict import case_model, validated_case


@dataclass(frozen=True)
class ModelBase:
    """A model with its case read, K resolved and validated once.

    Attributes
    ----------
    name : str
        Its label in tables and plots.
    command : str
        The point model ('beam1d', 'bar2d').
    raw : dict
        The case mapping (references resolved), before a row's frequency and amplitude are set.
    case : pydantic model
        The validated base case.
    K : float or dict or None
        bar2d's CRFT K as given, fitted or read from a K formula.
    K_source : str or None
        Where K comes from ('given', a fitk file, a K-formula file).
    swimmers : list of str or None
        The swimmers it predicts (None: all).
    """

    name: str
    command: str
    raw: dict
    case: Any
    K: float | dict | None
    K_source: str | None
    swimmers: list[str] | None


@dataclass(frozen=True)
class Task:
    """One model solve: a prediction for a row, or a point of a model curve.

    Attributes
    ----------
    kind : {'row', 'curve'}
    model : int
        Index of its model in LoadedCompare.models.
    label : str
        The row's label, or the curve's group.
    case_json : dict
        The model's normalised case at this frequency and amplitude.
    amplitude : float, m
        The head amplitude y0a.
    frequency : float, Hz
    voltage : float or None, V
        The drive voltage (the row's, or the calibration's at a curve point).
    measured_speed : float or None, m/s
        The row's measured velocity (its swimming Reynolds number).
    """

    kind: str
    model: int
    label: str
    case_json: dict
    amplitude: float
    frequency: float
    voltage: float | None = None
    measured_speed: float | None = None


@dataclass
class LoadedCompare:
    """A validated compare-exp file with everything it refers to read in (what compare-exp's load step returns).

    Attributes
    ----------
    spec : workflows.compare_exp.case.CompareExpFile
    folder : Path
        Where its relative paths start.
    origin : str or None
        The file, for messages.
    dma : workflows.compare_exp.experiments.DmaData or None
    rows, calibration_rows : list of workflows.compare_exp.experiments.ExperimentRow
    models : list of ModelBase
    calibrations : dict
        Calibration group -> workflows.compare_exp.calibration.Calibration.
    tasks : list of Task
    key_identity : dict
        What keys the run (`identity`).
    material : dict or None
        The WLF fit of `dma` (workflows.compare_exp.materials.fit_materials; done while loading, so that a
        bad table fails before any fit runs).
    case_file : str
        The name the normalised file is written under in the run folder.
    """

    spec: Any
    folder: Path
    origin: str | None = None
    dma: Any = None
    rows: list = field(default_factory=list)
    calibration_rows: list = field(default_factory=list)
    models: list[ModelBase] = field(default_factory=list)
    calibrations: dict = field(default_factory=dict)
    tasks: list[Task] = field(default_factory=list)
    key_identity: dict = field(default_factory=dict)
    material: dict | None = None
    case_file: str = "compare.yaml"

    def identity(self) -> dict:
        """What keys the run: the file, with its CSVs, models' cases and fitted K by content."""
        return self.key_identity

    def normalised(self) -> dict:
        """What the run folder keeps as compare.yaml: the identity with the title."""
        return {"title": self.spec.title, **self.key_identity}


def load_compare(source: str | Path | dict, runs_root: str | Path = "runs",
                 progress: Callable[[str], None] = quiet, run_fits: bool = True, jobs: int = 2) -> LoadedCompare:
    """Validate a compare-exp file and everything it refers to, and build every model case.

    Everything is validated first with the fits' K_start standing in for their K, so that a bad row or
    model fails before any fitk file is run.

    Parameters
    ----------
    source : path or dict
        The compare-exp file, or its mapping (relative paths then from the working directory).
    runs_root : path
        The run store the fitk files run in.
    progress : callable
        Receives the fits' progress messages.
    run_fits : bool
        Run (or look up) the fitk files that give a model's K. False validates them only and keeps their
        K_start (to check a file without solving anything; the loaded cases are then not the run's).
    jobs : int
        Worker processes of those fits.

    Returns
    -------
    LoadedCompare
        Without its materials fit (run.load_input adds it).

    Raises
    ------
    CaseError
        One line per problem: the file's field, or the CSV's file, row and column.
    """
    from afms_cli.workflows.compare_exp.case import KFit
    from afms_cli.inputs.files import read_yaml

    origin = None if isinstance(source, dict) else str(source)
    raw = copy.deepcopy(source) if isinstance(source, dict) else read_yaml(source, "compare-exp file")
    folder = Path(source).parent if origin is not None else Path.cwd()
    try:
        draft = _load(raw, folder, runs_root, progress, False, jobs, origin)
        needs_fits = any(isinstance(model.K, KFit) for model in draft.spec.models)
        return _load(raw, folder, runs_root, progress, True, jobs, origin) if run_fits and needs_fits else draft
    except CaseError as error:
        if error.source is not None:  # a CSV's own problem names its file
            raise
        raise CaseError(error.problems, source=origin) from None


def _load(raw: dict, folder: Path, runs_root, progress, run_fits: bool, jobs: int, origin: str | None) -> LoadedCompare:
    """load_compare on the file's mapping (CaseErrors not yet naming the file)."""
    from pydantic import ValidationError

    from afms_cli.workflows.compare_exp.case import CompareExpFile
    from afms_cli.inputs.validation import format_validation_error
    from afms_cli.inputs.files import referenced_file
    from afms_cli.workflows.compare_exp.experiments import read_dma, read_experiments

    try:
        spec = CompareExpFile.model_validate(raw)
    except ValidationError as error:
        raise CaseError(format_validation_error(error, model_cls=CompareExpFile)) from None
    loaded = LoadedCompare(spec, folder, origin)
    if spec.dma is not None:
        loaded.dma = read_dma(referenced_file(spec.dma.table, folder, "dma.table"))
    if spec.experiments is not None:
        loaded.rows = read_experiments(referenced_file(spec.experiments.table, folder, "experiments.table"))
        calibration = spec.experiments.calibration
        if calibration is not None and calibration.table is not None:
            loaded.calibration_rows = read_experiments(
                referenced_file(calibration.table, folder, "experiments.calibration.table"))
        loaded.calibrations = _calibrations(spec, loaded)
        loaded.models = [_model(i, model, folder, runs_root, progress, run_fits, jobs) for i, model in enumerate(spec.models)]
        loaded.tasks = _tasks(spec, loaded)
    loaded.key_identity = {
        # the CSVs enter by their content below, not by their names
        "file": spec.model_dump(mode="json", exclude_none=True, exclude={
            "title": True, "models": True, "dma": {"table"}, "experiments": {"table": True, "calibration": {"table"}}}),
        "dma": _digest(loaded.dma),
        "rows": [asdict(row) for row in loaded.rows],
        "calibration_rows": [asdict(row) for row in loaded.calibration_rows],
        "models": [{"name": m.name, "command": m.command, "case": m.case.model_dump(mode="json", exclude_none=True),
                    "swimmers": m.swimmers} for m in loaded.models],
    }
    return loaded


def _digest(dma) -> str | None:
    """A content hash of a DMA table (its values, not its file name or comments)."""
    if dma is None:
        return None
    import numpy as np

    digest = hashlib.sha256()
    for values in (dma.temperature_C, dma.frequency_Hz, dma.storage_modulus_Pa, dma.tan_delta):
        digest.update(np.ascontiguousarray(values, dtype=float).tobytes())
    return digest.hexdigest()


def calibration_group(spec, swimmer: str, frequency: float) -> str:
    """The calibration group of a swimmer at a frequency: 'A at 4600 Hz', or '4600 Hz' (calibration.by: frequency).

    Parameters
    ----------
    spec : workflows.compare_exp.case.CompareExpFile
    swimmer : str
    frequency : float, Hz

    Returns
    -------
    str
        The group's name in the result, the tables and the plots.
    """
    by = spec.experiments.calibration.by if spec.experiments.calibration else "frequency"
    return f"{swimmer} at {frequency:g} Hz" if by == "swimmer_and_frequency" else f"{frequency:g} Hz"


def _calibrations(spec, loaded: LoadedCompare) -> dict:
    """One amplitude-voltage line per group (Fig 5-13), from the calibration table and the measured rows."""
    from afms_cli.workflows.compare_exp.calibration import fit_calibration

    calibration = spec.experiments.calibration
    if calibration is None:
        return {}
    points = list(loaded.calibration_rows) + (list(loaded.rows) if calibration.use_rows else [])
    groups: dict[str, list] = {}
    for row in points:
        if row.voltage is not None and row.y0a is not None:
            groups.setdefault(calibration_group(spec, row.swimmer, row.frequency), []).append(row)
    if not groups:
        raise CaseError("experiments.calibration: no (Vpp, y0a) points: give a calibration table or rows with both")
    lines = {}
    for name, members in groups.items():
        try:
            lines[name] = fit_calibration([r.voltage for r in members], [r.y0a for r in members],
                                          calibration.through_origin)
        except ValueError as error:
            raise CaseError(f"experiments.calibration ({name}): {error}") from None
    return lines


def _prescribed_head_motion(where: str, actuation: dict, motion) -> None:
    """A beam1d model: the rows' head amplitudes set its prescribed head motion, which must be there."""
    if not (isinstance(motion, dict) and "y0a" in motion):
        raise CaseError(f"{where}.case.actuation.head_motion: a model is driven by the rows' head amplitudes: give "
                        "a prescribed head_motion {y0a, theta0a, phi_h}")


def _free_and_driven(where: str, actuation: dict, motion) -> None:
    """A bar2d model: a free swimmer, driven by a prescribed head motion or a head force scaled to each row's
    amplitude (actuation.target_y0a)."""
    if isinstance(motion, dict) and motion.get("tethered"):
        raise CaseError(f"{where}.case.actuation.head_motion.tethered: a held root does not swim; the experiments' "
                        "velocities need a free swimmer (remove tethered)")
    if motion is None and not any(key in actuation for key in ("force_x", "force_y")):
        raise CaseError(f"{where}.case.actuation: a bar2d model needs a head force to scale to each row's "
                        "amplitude (force_y), or a prescribed head_motion")


#: What drives each point model a compare-exp model can be, checked on its case mapping before the case is
#: validated: (where, actuation mapping, head_motion or None) -> None, or CaseError.
DRIVE_CHECKS = {"beam1d": _prescribed_head_motion, "bar2d": _free_and_driven}


def _model(index: int, model, folder: Path, runs_root, progress, run_fits: bool, jobs: int) -> ModelBase:
    """A model's case read, its `set` overrides and K applied, checked for what drives it, validated."""
    from afms_cli.workflows.compare_exp.case import KFit
    from afms_cli.inputs.paths import check_path, set_path
    from afms_cli.inputs.references import read_one_case, resolve_references
    from afms_cli.inputs.files import referenced_file

    where = f"models[{index}] ({model.name})"
    raw = read_one_case(model.case, folder, f"{where}.case", "a model is one case (each row sets its frequency "
                        "and amplitude)")
    for path, value in model.set.items():
        check_path(case_model(model.command), path, f"{where}.set")
        set_path(raw, path, copy.deepcopy(value))
    K_source = None
    if model.K is not None:
        drag = raw.setdefault("drag", {})
        if not isinstance(drag, dict):
            raise CaseError(f"{where}.case.drag: must be a section")
        if isinstance(model.K, KFit):
            path = referenced_file(model.K.fit, folder, f"{where}.K.fit", "fitk file")
            drag["K"] = _fitted_K(where, path, runs_root, progress, run_fits, jobs)
            K_source = model.K.fit
        elif isinstance(model.K, dict):
            drag["K"], K_source = dict(model.K), str(model.K.get("from"))
            raw = resolve_references(raw, folder)
        else:
            drag["K"], K_source = float(model.K), "given"
    actuation = raw.get("actuation")
    if not isinstance(actuation, dict):
        raise CaseError(f"{where}.case.actuation: missing (the frequency and head motion of the swimmer)")
    if "band" in actuation:
        raise CaseError(f"{where}.case.actuation.band: a model case has one frequency (each row sets its own): "
                        "give actuation.frequency")
    DRIVE_CHECKS[model.command](where, actuation, actuation.get("head_motion"))
    try:
        case = validated_case(model.command, raw)
    except CaseError as error:
        raise CaseError([f"{where}.case: {problem}" for problem in error.problems]) from None
    return ModelBase(model.name, model.command, raw, case, raw.get("drag", {}).get("K"), K_source, model.swimmers)


def _fitted_K(where: str, path: Path, runs_root, progress, run_fits: bool = True, jobs: int = 2) -> float:
    """The K of a fitk file: its shared K, or its one case's K (its K_start when `run_fits` is False)."""
    from afms_cli.engine.pipeline import command_entry, execute

    try:
        if not run_fits:  # the fit file validated by the fitk command's own load step
            return float(command_entry("fitk").resolve("load_input")(path).K_start)
        result = execute("fitk", path, runs_root=runs_root, progress=progress, jobs=jobs).result
    except CaseError as error:
        raise CaseError([f"{where}.K.fit: {line}" for line in error.lines()]) from None
    if result.get("shared"):
        return float(result["shared"]["K"])
    fits = result.get("fits") or []
    if len(fits) == 1:
        return float(fits[0]["K"])
    raise CaseError(f"{where}.K.fit: {path} fits {len(fits)} cases, one K each; use fit mode shared for one K")


def _amplitude_path(model: ModelBase) -> str:
    """Where a row's head amplitude goes in the model's case: its prescribed head motion, or the force's target."""
    motion = model.raw["actuation"].get("head_motion")
    return "actuation.head_motion.y0a" if isinstance(motion, dict) else "actuation.target_y0a"


def _case_at(model: ModelBase, frequency: float, amplitude: float, where: str) -> dict:
    """The model's case at one frequency (Hz) and head amplitude (m), validated, normalised."""
    from afms_cli.inputs.paths import set_path

    raw = copy.deepcopy(model.raw)
    set_path(raw, "actuation.frequency", f"{frequency!r} Hz")
    set_path(raw, _amplitude_path(model), f"{amplitude!r} m")
    try:
        case = validated_case(model.command, raw)
    except CaseError as error:
        raise CaseError([f"{where}: {problem}" for problem in error.problems]) from None
    return case.model_dump(mode="json", exclude_none=True)


def row_amplitude(spec, loaded: LoadedCompare, row) -> tuple[float, str]:
    """(y0a in m, 'measured' or 'calibration') of an experiment row.

    Parameters
    ----------
    spec : workflows.compare_exp.case.CompareExpFile
    loaded : LoadedCompare
        With its calibrations fitted.
    row : workflows.compare_exp.experiments.ExperimentRow

    Returns
    -------
    amplitude : float, m
        The measured y0a, else the row's group's calibration at its voltage.
    source : {'measured', 'calibration'}

    Raises
    ------
    CaseError
        A row with no y0a and no calibration at its voltage, or a calibration giving y0a <= 0.
    """
    if row.y0a is not None:
        return row.y0a, "measured"
    group = calibration_group(spec, row.swimmer, row.frequency)
    if row.voltage is None or group not in loaded.calibrations:
        have = ", ".join(loaded.calibrations) or "none"
        raise CaseError(f"experiments.table: row {row.row} ({row.label}) has no y0a and no calibration at its "
                        f"{'voltage' if row.voltage is not None else 'frequency (and no Vpp)'} "
                        f"(calibrated groups: {have})")
    amplitude = float(loaded.calibrations[group].amplitude(row.voltage))
    if not amplitude > 0:
        raise CaseError(f"experiments.table: row {row.row} ({row.label}): the calibration gives y0a = {amplitude:.3g} m "
                        f"at {row.voltage:g} V")
    return amplitude, "calibration"


def _tasks(spec, loaded: LoadedCompare) -> list[Task]:
    """Every model at every row it predicts, then the points of its curves; each case validated."""
    import numpy as np

    from afms_cli.workflows.compare_exp.case import MAX_PREDICTIONS

    tasks, groups = [], {}
    for index, model in enumerate(loaded.models):
        for row in loaded.rows:
            if model.swimmers is not None and row.swimmer not in model.swimmers:
                continue
            amplitude, _ = row_amplitude(spec, loaded, row)
            where = f"models[{index}] ({model.name}) at row {row.row} ({row.label})"
            tasks.append(Task("row", index, row.label, _case_at(model, row.frequency, amplitude, where),
                              amplitude, row.frequency, row.voltage, row.V_ave))
            groups.setdefault((index, row.swimmer, row.frequency), []).append(amplitude)
    unused = [m.name for i, m in enumerate(loaded.models) if not any(task.model == i for task in tasks)]
    if unused:
        raise CaseError(f"models: {', '.join(unused)} predict(s) no row (check 'swimmers')")
    points = spec.curves.points
    for (index, swimmer, frequency), amplitudes in groups.items() if points else ():
        low, high = spec.curves.range or (min(amplitudes) * (1 - spec.curves.margin),
                                          max(amplitudes) * (1 + spec.curves.margin))
        calibration = loaded.calibrations.get(calibration_group(spec, swimmer, frequency))
        for amplitude in np.linspace(low, high, points) if high > low else [low]:
            voltage = float(calibration.voltage(amplitude)) if calibration is not None else None
            where = f"models[{index}] curve at {amplitude:.3g} m"
            tasks.append(Task("curve", index, f"{swimmer} at {frequency:g} Hz",
                              _case_at(loaded.models[index], frequency, float(amplitude), where),
                              float(amplitude), frequency, voltage))
    if len(tasks) > MAX_PREDICTIONS:
        raise CaseError(f"{len(tasks)} model solves (rows x models + curves) exceed {MAX_PREDICTIONS}; "
                        "use fewer rows or curves.points")
    return tasks
