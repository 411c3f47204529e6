"""Running a steering file end to end: `afms steer` (Sec 4.8).

Loading reads the steering file (cases.steer) and its swimmer (a bar2d case file, relative to the
steering file, or a mapping; K formulas are resolved as for bar2d). The swimmer's own head force,
torque, target_y0a and head_motion are dropped: the steering drives it. The run key covers the
normalised steering file with the swimmer's normalised case in place of its path. The run folder
(written atomically) holds steer.yaml, trajectory.parquet, periods.parquet, frames.parquet,
waypoints.parquet (navigation), summary.json and the plots.
"""

from __future__ import annotations

import copy
from dataclasses import dataclass
from pathlib import Path

from afms_cli.errors import AfmsError, CaseError, SolverError
from afms_cli.engine.pipeline import Outcome
from afms_cli.engine.tables import merge_warnings

#: Actuation keys of the swimmer case that the steering replaces.
REPLACED = ("force_x", "force_y", "torque", "target_y0a", "head_motion")


@dataclass(frozen=True)
class LoadedSteer:
    """A validated steering file and its swimmer (the swimmer's actuation replaced by the steering)."""

    spec: object  # workflows.steer.case.SteerFile
    swimmer: object  # models.bar2d.case.Bar2DCase
    key_identity: dict
    case_file: str = "steer.yaml"
    calibration: object = None  # the swimmer as written (its own actuation), when its K is {from: stokes2d}

    def identity(self) -> dict:
        """The normalised steering file with the swimmer's normalised case in place of its path."""
        return self.key_identity

    def normalised(self) -> dict:
        """What the run folder keeps as steer.yaml: the identity with the title."""
        return {"title": self.spec.title, **self.key_identity}


def load_steer(source: str | Path | dict) -> LoadedSteer:
    """Validate a steering file and its swimmer (CaseError: one line per problem, naming the field)."""
    from pydantic import ValidationError

    from afms_cli.models.bar2d.case import Bar2DCase
    from afms_cli.inputs.validation import (
        validate,
        another_commands_case,
        command_of_case,
        format_validation_error,
        under,
    )
    from afms_cli.inputs.references import read_one_case
    from afms_cli.inputs.files import read_yaml
    from afms_cli.workflows.steer.case import SteerFile
    from afms_cli.engine.registry import case_models

    origin = None if isinstance(source, dict) else str(source)
    raw = copy.deepcopy(source) if isinstance(source, dict) else read_yaml(source, "steering file")
    folder = Path(source).parent if origin is not None else Path.cwd()
    try:
        try:
            spec = SteerFile.model_validate(raw)
        except ValidationError as error:
            raise CaseError(format_validation_error(error, model_cls=SteerFile)) from None
        swimmer_raw = read_one_case(spec.swimmer, folder, "swimmer", "the swimmer is one bar2d case")
        given = copy.deepcopy(swimmer_raw)  # as written, before the steering replaces its actuation

        def another_command() -> None:
            other = command_of_case(given, case_models(), exclude=Bar2DCase)
            if other is not None:
                raise CaseError(under("swimmer", another_commands_case(other, "bar2d")))

        actuation = swimmer_raw.get("actuation")
        if not isinstance(actuation, dict) or "frequency" not in actuation:
            another_command()
            raise CaseError("swimmer.actuation.frequency: missing (the acoustic frequency)")
        swimmer_raw["actuation"] = {key: value for key, value in actuation.items() if key not in REPLACED}
        if spec.flow is not None:
            swimmer_raw["flow"] = copy.deepcopy(spec.flow)
        if spec.initial is not None:
            swimmer_raw["initial"] = copy.deepcopy(spec.initial)
        if spec.numerics:
            swimmer_raw["numerics"] = {**(swimmer_raw.get("numerics") or {}), **spec.numerics}
        try:
            swimmer = validate(swimmer_raw, Bar2DCase, "")
        except CaseError as error:
            another_command()
            raise CaseError([under("swimmer", problem) for problem in error.problems]) from None
        if swimmer.numerics.formulation == "full":
            raise CaseError("swimmer.numerics.formulation: steer runs the reduced formulation (the magnet's torque "
                            "is added there); remove formulation: full")
    except CaseError as error:
        raise CaseError(error.problems, source=origin) from None
    from afms_cli.workflows.steer.dynamics import swimmer_case

    # flow, initial and numerics are in the swimmer's normalised case (its periods set by the steering)
    identity = spec.model_dump(mode="json", exclude_none=True, exclude={"title", "flow", "initial", "numerics"})
    identity["swimmer"] = swimmer_case(spec, swimmer).model_dump(mode="json", exclude_none=True)
    calibration = _calibration_case(swimmer, given, origin)
    if calibration is not None:  # the K depends on the swimmer's own actuation and numerics: part of the key
        identity["calibration"] = calibration.model_dump(mode="json", exclude_none=True)
    return LoadedSteer(spec, swimmer, identity, calibration=calibration)


def _calibration_case(swimmer, given: dict, origin: str | None):
    """The swimmer with its own actuation, on which a K {from: stokes2d} is calibrated (None for another K).

    The steering replaces the swimmer's actuation, but a K is calibrated "for this swimmer and actuation": the
    swimmer file's own head force (or target_y0a) and numerics are what its reference model is solved with.
    """
    from afms_cli.inputs.validation import under, validate
    from afms_cli.models.bar2d.case import Bar2DCommandCase
    from afms_cli.schema.k_source import KFromModel

    if not isinstance(swimmer.drag.K, KFromModel):
        return None
    try:
        return validate(given, Bar2DCommandCase, "")
    except CaseError as error:
        problems = [under("swimmer", problem) for problem in error.problems]
        raise CaseError([f"{problem} (drag.K {{from: {swimmer.drag.K.source}}} is calibrated on the swimmer's own "
                         "actuation)" for problem in problems], source=origin) from None


def load_input(source: str | Path | dict, context=None) -> LoadedSteer:
    """The pipeline's load step (engine.registry: steer.load_input)."""
    return load_steer(source)


def compute(loaded: LoadedSteer, context) -> Outcome:
    """The pipeline's compute step: the steered trajectory (SolverError naming the case if it fails)."""
    from afms_cli.workflows.steer.dynamics import solve

    swimmer = loaded.swimmer
    if loaded.calibration is not None:  # K {from: stokes2d}: calibrated on the swimmer's own actuation, then steered
        from afms_cli.engine.parallel import Execution
        from afms_cli.engine.registry import COMMANDS

        calibrated = COMMANDS["bar2d"].resolve("prepare")([loaded.calibration], context.store.root, Execution(jobs=1),
                                                          context.progress)[0]
        swimmer = swimmer.model_copy(update={"drag": calibrated.drag})
    try:
        result = solve(loaded.spec, swimmer, context.progress)
    except AfmsError:
        raise
    except Exception as error:  # numerical failure: name the case
        raise SolverError(f"afms steer failed: {type(error).__name__}: {error}") from error
    return Outcome(result=result.summary, tables=result.tables,
                   warnings=merge_warnings(warning.as_dict() for warning in result.warnings))
