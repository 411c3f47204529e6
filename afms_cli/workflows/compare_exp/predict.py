"""One model solve of a compare-exp run: a point model's case, validated and solved through the registry.

Owns case_model, validated_case and predict. Which model a compare-exp model is (its `command`) is looked
up in engine.registry: the entry's `case_model` validates the case, its `solve_point` solves it, and its
`velocity_key`, `amplitude_key` and `amplitude_to_um` say where the velocity (um/s) and the head amplitude
are in the point's summary. Nothing is scaled here: each model is dimensionless inside its own solver;
this module hands it an SI case and returns SI-based figures (velocities in um/s).
"""

from __future__ import annotations

import math

from afms_cli.errors import CaseError, SolverError
from afms_cli.engine.registry import ModelCommand, model_commands
from afms_cli.workflows.compare_exp.calibration import swimmer_reynolds


def model_entry(command: str) -> ModelCommand:
    """The registry entry of a point model.

    Parameters
    ----------
    command : str
        One of the point models compare-exp's schema allows ('beam1d', 'bar2d').

    Returns
    -------
    engine.registry.ModelCommand
    """
    return model_commands()[command]


def case_model(command: str):
    """The pydantic case model of a point model (its registry entry's `case_model`).

    Parameters
    ----------
    command : str
        A point model ('beam1d', 'bar2d').

    Returns
    -------
    type
        The case model class (Beam1DCase, Bar2DCommandCase).
    """
    return model_entry(command).resolve("case_model")


def validated_case(command: str, raw: dict):
    """A compare-exp case of the point model `command`, validated.

    It is validated as a point of that model (schema.section.POINT_CONTEXT), as a sweep validates its
    points: what drives a compare-exp model is checked by workflows.compare_exp.load (a prescribed head
    motion, or a head force scaled to each row's amplitude), not by the bar2d command's own check that its
    case is forced.

    Parameters
    ----------
    command : str
        A point model of the registry ('beam1d', 'bar2d').
    raw : dict
        The case mapping (references resolved).

    Returns
    -------
    pydantic model
        The validated case.

    Raises
    ------
    CaseError
        One line per problem, naming the case's field.
    """
    from pydantic import ValidationError

    from afms_cli.inputs.validation import format_validation_error
    from afms_cli.schema.section import POINT_CONTEXT

    model_cls = case_model(command)
    try:
        case = model_cls.model_validate(raw, context=POINT_CONTEXT)
    except ValidationError as error:
        raise CaseError(format_validation_error(error, model_cls=model_cls)) from None
    K = getattr(getattr(case, "drag", None), "K", None)
    if getattr(K, "source", None) in ("stokes2d", "sbt3d") and not hasattr(K, "form"):
        raise CaseError(f"drag.K: {{from: {K.source}}} is calibrated by afms bar2d, sweep and steer; compare-exp takes "
                        "a K value: run the case with afms bar2d and use its drag.K")
    return case


def predict(command: str, case_json: dict, measured_speed: float | None = None) -> dict:
    """Solve one model case (validated here; run in a worker) -> velocity, amplitude, material, warnings.

    Parameters
    ----------
    command : {'beam1d', 'bar2d'}
        A point model of the registry with a velocity_key and an amplitude_key.
    case_json : dict
        The normalised case.
    measured_speed : float, optional, m/s
        The measured velocity the swimming Reynolds number takes (else the model's).

    Returns
    -------
    dict
        V_um_s, y0a_um (the model's head amplitude), E_Pa and loss_factor (its material at the run's
        frequency), Re_swimming and Re_oscillation (`swimmer_reynolds`), warnings [(bound, message)].

    Raises
    ------
    CaseError
        A case that does not validate.
    SolverError
        Naming the command and the solver's message.
    """
    entry = model_entry(command)
    case = validated_case(command, case_json)
    result = entry.resolve("solve_point")(case)
    summary = result.summary
    velocity = summary[entry.velocity_key]
    y0a_um = summary[entry.amplitude_key] * entry.amplitude_to_um
    if not (math.isfinite(velocity) and math.isfinite(y0a_um)):
        raise SolverError(f"afms {command} gave a non-finite velocity")
    material = case.material
    gamma = getattr(material, "loss_factor", None)  # a beam1d material's loss factor; a bar2d one has none
    modulus = material.youngs_modulus
    if modulus is None:  # a bar2d flagellum given as E I: the E the joints use (E I_1 = B at the root)
        from afms_cli.models.bar2d.model import bar_sections, bending_modulus

        modulus = bending_modulus(case, bar_sections(case)[1])
    if gamma is None:  # a viscosity: gamma = 2 pi f eta / E at the run's frequency (Eq 5.1)
        gamma = material.viscosity * 2.0 * math.pi * case.actuation.frequency / modulus
    warnings = [(w.bound, w.message) for w in result.warnings]  # including a master curve's extrapolation
    speed = measured_speed if measured_speed is not None else velocity * 1e-6
    swimming, oscillation = swimmer_reynolds(case, speed, y0a_um * 1e-6, case.actuation.frequency)
    return {"V_um_s": float(velocity), "y0a_um": float(y0a_um), "E_Pa": modulus,
            "loss_factor": gamma, "Re_swimming": swimming, "Re_oscillation": oscillation, "warnings": warnings}
