"""Running a compare-exp file end to end: `afms compare-exp` (Sec 3.9, Chapter 5).

Loading reads the file (cases.compare_exp), its DMA table and experiment tables (afms_cli.workflows.compare_exp.experiments)
and each model's case (a beam1d or bar2d case; K formulas and master-curve materials resolved as in those
commands). A model's K given as `{fit: fitk file}` is the fit's answer (run by afms fitk, or answered from
the run store). Each row's case is its model's case with the row's frequency and head amplitude (the
measured one, else the calibration's at the row's voltage), validated before anything is solved.

The run key covers the normalised file without its title, the parsed content of every CSV (not the file
names), each model's normalised case and resolved K. The predictions and model curves are solved in
parallel (joblib, loky processes), each answer kept in runs/compare-exp/.partial-<key>/ as it arrives (an
interrupted run resumes). The run folder (written atomically) holds compare.yaml,
predictions.parquet, curves.parquet, calibration.parquet, calibration_points.parquet, and for a materials
fit master_curve.parquet, dma_points.parquet, shift_factors.parquet, material_at.parquet and master.yaml
(a master-curve file that beam1d and bar2d cases use as `material: {from: .../master.yaml}`), summary.json
and the plots.
"""

from __future__ import annotations

import copy
import hashlib
import math
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any, Callable

from afms_cli.errors import AfmsError, CaseError, SolverError
from afms_cli.engine.pipeline import Outcome
from afms_cli.engine.progress import quiet
from afms_cli.engine.tables import table_column

#: The master-curve file a materials fit writes into its run folder.
MASTER_FILE = "master.yaml"
#: A WLF fit whose relative standard error or C1-C2 correlation exceeds these cannot separate C1 from C2.
UNDETERMINED_REL_STD, UNDETERMINED_CORRELATION = 0.5, 0.9999


@dataclass(frozen=True)
class ModelBase:
    """A model with its case read, K resolved and validated once."""

    name: str
    command: str
    raw: dict  # the case mapping (references resolved), before the row's frequency and amplitude
    case: Any  # the validated base case
    K: float | dict | None
    K_source: str | None
    swimmers: list[str] | None


@dataclass(frozen=True)
class Task:
    """One model solve: a prediction for a row, or a point of a model curve."""

    kind: str  # 'row' or 'curve'
    model: int
    label: str  # the row's label, or the curve's group
    case_json: dict
    amplitude: float  # m
    frequency: float  # Hz
    voltage: float | None = None
    measured_speed: float | None = None  # m/s, the row's measured velocity (its swimming Reynolds number)


@dataclass
class LoadedCompare:
    spec: Any  # cases.compare_exp.CompareExpFile
    folder: Path
    origin: str | None = None  # the file, for messages
    dma: Any = None  # experiments.DmaData
    rows: list = field(default_factory=list)
    calibration_rows: list = field(default_factory=list)
    models: list[ModelBase] = field(default_factory=list)
    calibrations: dict = field(default_factory=dict)  # group -> solvers.compare_exp.Calibration
    tasks: list[Task] = field(default_factory=list)
    key_identity: dict = field(default_factory=dict)
    material: dict | None = None  # the WLF fit of `dma` (done while loading: a bad table fails before any fit runs)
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
    run_fits : bool
        Run (or look up) the fitk files that give a model's K. False validates them only and keeps their
        K_start (to check a file without solving anything; the loaded cases are then not the run's).
    jobs : int
        Worker processes of those fits.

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


def _group(spec, swimmer: str, frequency: float) -> str:
    """The calibration group of a swimmer at a frequency (Hz)."""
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
            groups.setdefault(_group(spec, row.swimmer, row.frequency), []).append(row)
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


def _model(index: int, model, folder: Path, runs_root, progress, run_fits: bool, jobs: int) -> ModelBase:
    from afms_cli.workflows.compare_exp.case import KFit
    from afms_cli.inputs.paths import check_path, set_path
    from afms_cli.inputs.validation import validate
    from afms_cli.inputs.references import read_one_case, resolve_references
    from afms_cli.inputs.files import referenced_file
    from afms_cli.workflows.compare_exp.calibration import model_case_class

    where = f"models[{index}] ({model.name})"
    raw = read_one_case(model.case, folder, f"{where}.case", "a model is one case (each row sets its frequency "
                        "and amplitude)")
    for path, value in model.set.items():
        check_path(model_case_class(model.command), path, f"{where}.set")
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
    motion = actuation.get("head_motion")
    if model.command == "beam1d" and not (isinstance(motion, dict) and "y0a" in motion):
        raise CaseError(f"{where}.case.actuation.head_motion: a model is driven by the rows' head amplitudes: give "
                        "a prescribed head_motion {y0a, theta0a, phi_h}")
    if model.command == "bar2d" and isinstance(motion, dict) and motion.get("tethered"):
        raise CaseError(f"{where}.case.actuation.head_motion.tethered: a held root does not swim; the experiments' "
                        "velocities need a free swimmer (remove tethered)")
    if model.command == "bar2d" and motion is None and not any(key in actuation for key in ("force_x", "force_y")):
        raise CaseError(f"{where}.case.actuation: a bar2d model needs a head force to scale to each row's "
                        "amplitude (force_y), or a prescribed head_motion")
    try:
        case = validate(raw, model_case_class(model.command), "")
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
    motion = model.raw["actuation"].get("head_motion")
    return "actuation.head_motion.y0a" if isinstance(motion, dict) else "actuation.target_y0a"


def _case_at(model: ModelBase, frequency: float, amplitude: float, where: str) -> dict:
    """The model's case at one frequency (Hz) and head amplitude (m), validated, normalised."""
    from afms_cli.inputs.paths import set_path
    from afms_cli.inputs.validation import validate
    from afms_cli.workflows.compare_exp.calibration import model_case_class

    raw = copy.deepcopy(model.raw)
    set_path(raw, "actuation.frequency", f"{frequency!r} Hz")
    set_path(raw, _amplitude_path(model), f"{amplitude!r} m")
    try:
        case = validate(raw, model_case_class(model.command), "")
    except CaseError as error:
        raise CaseError([f"{where}: {problem}" for problem in error.problems]) from None
    return case.model_dump(mode="json", exclude_none=True)


def row_amplitude(spec, loaded: LoadedCompare, row) -> tuple[float, str]:
    """(y0a in m, 'measured' or 'calibration') of an experiment row."""
    if row.y0a is not None:
        return row.y0a, "measured"
    group = _group(spec, row.swimmer, row.frequency)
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
        calibration = loaded.calibrations.get(_group(spec, swimmer, frequency))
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


def load_input(source: str | Path | dict, context) -> LoadedCompare:
    """The pipeline's load step: the file validated, the WLF fit done, and the fitk files its models' K come from
    run (or answered from the run store) in the context's store.

    Raises
    ------
    CaseError
        Bad file or CSV (nothing is written).
    """
    from afms_cli.workflows.compare_exp.case import KFit

    jobs = context.options.get("jobs", 2)
    runs_root = context.store.root
    loaded = load_compare(source, runs_root, context.progress, run_fits=False)
    material = None
    if loaded.dma is not None:  # a few tens of ms: a bad DMA table fails before any fitk file is run
        try:
            material = _materials(loaded)
        except CaseError as error:
            raise CaseError(error.problems, source=error.source or loaded.origin) from None
    if any(isinstance(model.K, KFit) for model in loaded.spec.models):
        context.store.require_writable("fitk")  # the fit files run (or are answered) first
        loaded = load_compare(source, runs_root, context.progress, jobs=jobs)
    loaded.material = material
    return loaded


def compute(loaded: LoadedCompare, context) -> Outcome:
    """The pipeline's compute step: the materials fit's tables and every model solve of the experiments.

    Raises
    ------
    SolverError
        A failed fit or model solve, naming the row, the model and the solver's message (nothing is written).
    """
    result, tables, texts, warnings = {}, {}, {}, []
    material = loaded.material
    if material is not None:
        context.progress(material["message"])
        result.update(material["result"])
        tables.update(material["tables"])
        texts[MASTER_FILE] = material["master_text"]
        warnings += material["warnings"]
    if loaded.tasks:
        partial = context.partial()  # each model solve, kept until the run is committed
        comparison = _compare(loaded, context.options["jobs"], context.progress, partial)
        result.update(comparison["result"])
        tables.update(comparison["tables"])
        warnings += comparison["warnings"]
    return Outcome(result=result, tables=tables, warnings=warnings, texts=texts)


def _materials(loaded: LoadedCompare) -> dict:
    """The WLF fit, the IET anchor and the master curves (Sec 5.2, 5.4)."""
    import numpy as np
    import yaml

    from afms_cli.physics.viscoelastic import master_curve_at, reduced_log_frequency
    from afms_cli.workflows.compare_exp.wlf import fit_master_curves, iet_factor

    spec, dma = loaded.spec.dma, loaded.dma
    where = f"dma ({dma.path})"
    try:
        fit = fit_master_curves(dma.temperature_C, dma.frequency_Hz, dma.storage_modulus_Pa, dma.tan_delta,
                                reference_C=spec.reference_temperature, degree=spec.degree, fit_on=tuple(spec.fit_on),
                                C_start=spec.C_start)
    except ValueError as error:
        raise CaseError(f"{where}: {error}") from None
    except SolverError as error:
        raise SolverError(f"{where}: {error} (T0 = {spec.reference_temperature:g} C, degree {spec.degree})") from None
    message = (f"compare-exp: WLF C1 = {fit.C1:.4g} +- {fit.C1_std:.2g}, C2 = {fit.C2:.4g} +- {fit.C2_std:.2g} K "
               f"(collapse rms {fit.residual_rms['storage']:.3g} / {fit.residual_rms['loss']:.3g} decades)")
    sensitivity = _degree_sensitivity(dma, spec, fit)
    curve = fit.curve(spec.curve_points)
    E_dma = np.asarray(curve["E_Pa"], float)
    factor, anchor = 1.0, None
    if spec.iet is not None:
        try:
            # Sec 5.4: the IET modulus is a room-temperature value "equivalent to the lowest frequency": by
            # default the sweep's lowest frequency read at T0, a measured point (the curve's low end when T0
            # is the highest temperature measured, as for PEG)
            frequency = spec.iet.frequency if spec.iet.frequency is not None else float(dma.frequency_Hz.min())
            factor, anchor = iet_factor(curve, spec.iet.modulus, frequency)
        except ValueError as error:
            raise CaseError(f"dma.iet: {error}") from None
    E_master = E_dma * factor
    log_f = np.asarray(curve["log10_f_Hz"], float)
    gamma = np.asarray(curve["loss_factor"], float)
    master = {
        "afms": "master-curve", "name": spec.name, "reference_temperature_C": float(spec.reference_temperature),
        "C1": float(fit.C1), "C2": float(fit.C2), "C1_std": float(fit.C1_std), "C2_std": float(fit.C2_std),
        "log10_f_Hz": [float(v) for v in log_f], "E_Pa": [float(v) for v in E_master],
        "loss_factor": [float(v) for v in gamma],
        "iet": None if spec.iet is None else {"modulus_Pa": float(spec.iet.modulus), "frequency_Hz": float(anchor),
                                               "factor": float(factor)},
        "residual_rms": {k: float(v) for k, v in fit.residual_rms.items()}, "fit_on": list(spec.fit_on),
        "source": f"afms compare-exp WLF fit of {dma.path.name} (degree {spec.degree}, fit on {', '.join(spec.fit_on)})",
    }
    master = {k: v for k, v in master.items() if v is not None}
    x = reduced_log_frequency(dma.frequency_Hz, dma.temperature_C, spec.reference_temperature, fit.C1, fit.C2)
    E_fit, gamma_fit, _ = master_curve_at(log_f, E_dma, gamma, 10.0**x)
    at_E, at_gamma, at_out = (master_curve_at(log_f, E_master, gamma, np.asarray(spec.evaluate_at, float))
                              if spec.evaluate_at else ([], [], []))
    material_at = [{"f_Hz": float(f), "E_Pa": float(E), "loss_factor": float(g), "extrapolated": bool(o)}
                   for f, E, g, o in zip(spec.evaluate_at, np.atleast_1d(at_E), np.atleast_1d(at_gamma),
                                         np.atleast_1d(at_out))]
    warnings = [{"bound": "material_extrapolated", "points": sum(item["extrapolated"] for item in material_at),
                 "message": f"dma.evaluate_at: beyond the master curve's {10**log_f[0]:.3g}-{10**log_f[-1]:.3g} Hz, "
                 "E and the loss factor are extrapolated (a straight line in log-log)"}] \
        if any(item["extrapolated"] for item in material_at) else []
    relative = max(fit.C1_std / fit.C1, fit.C2_std / fit.C2)
    if relative > UNDETERMINED_REL_STD or abs(fit.correlation) > UNDETERMINED_CORRELATION:
        warnings.append({"bound": "wlf_undetermined", "points": 1, "message": (
            f"the DMA data do not fix C1 and C2 apart (standard error {100 * relative:.0f} % of the constant, correlation "
            f"{fit.correlation:.5f}); only C1/C2 = {fit.C1 / fit.C2:.4g} 1/K is determined: measure more temperatures "
            "further from T0, or give dma.C_start from the literature")})
    if "loss" not in spec.fit_on:
        warnings.append({"bound": "loss_not_collapsed", "points": 1, "message": (
            f"the loss-factor master curve follows shifts fitted on E only (its collapse rms is "
            f"{fit.residual_rms['loss']:.3g} decades against {fit.residual_rms['storage']:.3g} for E): gamma on it is "
            "as good as TTS holds for the loss factor (Sec 5.4: it does not for PEG)")})
    result = {
        "C1": float(fit.C1), "C2": float(fit.C2), "C1_std": float(fit.C1_std), "C2_std": float(fit.C2_std),
        "C1_C2_correlation": float(fit.correlation), "reference_temperature_C": float(spec.reference_temperature),
        "residual_rms": {k: float(v) for k, v in fit.residual_rms.items()}, "fit_on": list(spec.fit_on),
        "degree": spec.degree, "nfev": int(fit.nfev), "iet_factor": float(factor),
        "master_range_Hz": [float(10 ** log_f[0]), float(10 ** log_f[-1])],
        "material_at": material_at, "master_file": MASTER_FILE, "degree_sensitivity": sensitivity,
    }
    temperatures = np.asarray(fit.temperatures_C, float)
    tables = {
        "master_curve": {"log10_f_Hz": log_f, "f_Hz": 10.0**log_f, "E_Pa": E_master, "E_dma_Pa": E_dma,
                         "loss_factor": gamma},
        "dma_points": {"T_C": dma.temperature_C, "f_Hz": dma.frequency_Hz, "reduced_f_Hz": 10.0**x,
                       "E_storage_Pa": dma.storage_modulus_Pa, "tan_delta": dma.tan_delta,
                       "E_curve_Pa": np.asarray(E_fit, float), "tan_delta_curve": np.asarray(gamma_fit, float)},
        "shift_factors": {"T_C": temperatures, "lg_aT_free": np.asarray(fit.free_shifts, float),
                          "lg_aT_wlf": np.asarray(fit.wlf_shifts, float)},
    }
    if material_at:
        tables["material_at"] = {key: table_column([item[key] for item in material_at]) for key in material_at[0]}
    text = ("# A master-curve file written by afms compare-exp: use it in a beam1d or bar2d case as\n"
            "#   material: {from: master.yaml, at: actuation}\n" + yaml.safe_dump(master, sort_keys=False))
    return {"result": result, "tables": tables, "master_text": text, "warnings": warnings, "message": message}


def _degree_sensitivity(dma, spec, fit) -> dict:
    """How far C1 and C2 move at the neighbouring degrees: a model error the standard errors leave out
    (the master curve's shape, REPRODUCTION.md note L). {C1, C2: largest |change|, degrees: those tried}."""
    from afms_cli.workflows.compare_exp.wlf import MAX_DEGREE, MIN_DEGREE, fit_master_curves

    changes, degrees = {"C1": 0.0, "C2": 0.0}, []
    for degree in (spec.degree - 1, spec.degree + 1):
        if not MIN_DEGREE <= degree <= MAX_DEGREE:
            continue
        try:
            other = fit_master_curves(dma.temperature_C, dma.frequency_Hz, dma.storage_modulus_Pa, dma.tan_delta,
                                      reference_C=spec.reference_temperature, degree=degree,
                                      fit_on=tuple(spec.fit_on), C_start=(fit.C1, fit.C2))
        except (ValueError, SolverError):
            continue  # too few points for that degree, or a fit that fails there: no figure from it
        degrees.append(degree)
        changes = {"C1": max(changes["C1"], abs(other.C1 - fit.C1)), "C2": max(changes["C2"], abs(other.C2 - fit.C2))}
    return {**changes, "degrees": degrees}


def _solve_task(task: Task, command: str) -> dict:
    from afms_cli.workflows.compare_exp.calibration import predict

    return predict(command, task.case_json, task.measured_speed)


def _compare(loaded: LoadedCompare, jobs: int, progress, partial: Path | None = None) -> dict:
    """Every model at every row and along its curves; deviations, Reynolds numbers, warnings."""

    from afms_cli.workflows.compare_exp.calibration import deviation_statistics, relative_deviation

    spec, tasks, models = loaded.spec, loaded.tasks, loaded.models
    progress(f"compare-exp: {sum(t.kind == 'row' for t in tasks)} predictions and {sum(t.kind == 'curve' for t in tasks)} "
             f"curve points on {min(jobs, len(tasks))} worker(s)")
    answers = _run_tasks(tasks, models, jobs, partial, progress)
    rows_by_label = {row.label: row for row in loaded.rows}
    predictions, curves, seen_warnings = [], [], {}
    for task, answer in zip(tasks, answers):
        model = models[task.model]
        for bound, message in answer["warnings"]:
            item = seen_warnings.setdefault(bound, {"bound": bound, "message": message, "points": 0})
            item["points"] += 1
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
    warnings = list(seen_warnings.values())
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
                                                  "y0a_um": _micro(r.y0a), "group": _group(spec, r.swimmer, r.frequency)} for r in points])
    return {"result": result, "tables": tables, "warnings": warnings}


def _micro(value: float | None) -> float | None:
    """An SI value in micro-units, as the CSV wrote it (12 significant digits: 220 um/s, not 219.99999999999997)."""
    from afms_cli.units import round_significant

    return None if value is None else round_significant(value * 1e6)


def _columns(records: list[dict]) -> dict:
    return {key: table_column([record[key] for record in records]) for key in records[0]}


def _run_tasks(tasks: list[Task], models: list[ModelBase], jobs: int, partial: Path | None = None,
               progress: Callable[[str], None] = quiet) -> list[dict]:
    """predict() over the tasks (joblib loky when jobs > 1; each answer kept in `partial`, so an interrupted
    run resumes); a failure names the row or curve and the model."""
    from afms_cli.engine.parallel import resumable_map

    commands = [models[task.model].command for task in tasks]
    if all(command == "beam1d" for command in commands):
        jobs = 1  # a beam1d solve takes ~7 ms, less than starting workers (BENCHMARKS.md)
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
