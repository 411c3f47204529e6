"""Reading a sweep file: validated against its base command's case, normalised into a Sweep.

`load_sweep` reads the file (or mapping), validates it (workflows.sweep.case.SweepFile), reads and
validates the base case, and normalises every axis and optimised parameter: each value is read back
through the base case's model in its field's canonical unit (a range stays a range, rounded to 12
significant digits), the cases at the corners of the axes and at the bounds are validated, and the
reports are checked against the swept parameters and the command's results. Every problem is a
CaseError naming its field, before any point is solved.
"""

from __future__ import annotations

import copy
import itertools
import math
from pathlib import Path
from typing import Any

from pydantic import ValidationError

from afms_cli.errors import CaseError
from afms_cli.inputs.files import read_yaml
from afms_cli.inputs.paths import check_path, json_at, scan_readback, set_path
from afms_cli.inputs.references import read_one_case
from afms_cli.inputs.validation import case_problems, format_validation_error, under
from afms_cli.schema.section import POINT_CONTEXT
from afms_cli.units import round_significant, to_unit
from afms_cli.workflows.sweep.case import (
    GROUP_NAMES,
    MAX_LISTED_VALUES,
    MAX_SWEEP_POINTS,
    Axis,
    OptimisedParameter,
    Report,
    Sweep,
    SweepAxis,
    SweepFile,
    SweepParameter,
)

def load_sweep(source: str | Path | dict, model_for: Any, ignored_sections_for: Any,
               result_keys_for: Any = lambda command: (), others: Any = None) -> Sweep:
    """Validate and normalise a sweep file (or mapping).

    Parameters
    ----------
    source : path or dict
    model_for : callable
        command name -> its case model class (CaseError if the command has none).
    ignored_sections_for : callable
        command name -> the sections it ignores.
    result_keys_for : callable
        command name -> its numeric headline results (what may be optimised or reported; empty: unchecked).
    others : callable, optional
        () -> {command: case model}: a base that is another command's case is named in one line.

    Raises
    ------
    CaseError
        One line per problem, naming the field ('axes[1].values.step: ...').
    """
    origin = None if isinstance(source, dict) else str(source)
    raw = dict(source) if isinstance(source, dict) else read_yaml(source)
    folder = Path(source).parent if origin is not None else Path.cwd()
    try:
        return _load_sweep(raw, folder, model_for, ignored_sections_for, result_keys_for, others)
    except CaseError as error:
        raise CaseError(error.problems, source=origin) from None


def _load_sweep(raw: dict, folder: Path, model_for, ignored_sections_for, result_keys_for, others) -> Sweep:
    try:
        sweep_file = SweepFile.model_validate(raw)
    except ValidationError as error:
        raise CaseError(format_validation_error(error, model_cls=SweepFile)) from None
    model_cls = model_for(sweep_file.command)
    base_raw = read_one_case(sweep_file.base, folder, "base", "a sweep's base case is one case; sweep with 'axes' instead")
    base_raw = {key: value for key, value in base_raw.items() if key not in ignored_sections_for(sweep_file.command)}
    base = _validate(model_cls, base_raw, "base", others)
    base_normal = base.model_dump(mode="json", exclude_none=True)
    axes = _axes(sweep_file, base_normal, model_cls)
    parameters = _parameters(sweep_file, base_normal, model_cls)
    results = tuple(result_keys_for(sweep_file.command))
    if sweep_file.optimise is not None and results and sweep_file.optimise.objective not in results:
        sense = "maximise" if sweep_file.optimise.maximise is not None else "minimise"
        raise CaseError(f"optimise.{sense}: '{sweep_file.optimise.objective}' is not a numeric result of "
                        f"{sweep_file.command} (one of: {', '.join(results)})")
    reports = _reports(sweep_file, axes, parameters, base_normal, results)
    return Sweep(command=sweep_file.command, title=sweep_file.title, base_raw=base_normal, base=base, axes=axes,
                 combine=sweep_file.combine, optimisation=sweep_file.optimise, parameters=parameters,
                 chunk_points=sweep_file.chunk_points, reports=reports, route=sweep_file.route)


def _axes(sweep_file: SweepFile, base_normal: dict, model_cls) -> list[SweepAxis]:
    """The file's axes normalised; the sweep's size and the cases at its corners checked."""
    axes = [_axis(i, axis, base_normal, model_cls) for i, axis in enumerate(sweep_file.axes)]
    paths = [axis.parameter for axis in axes]
    if len(set(paths)) != len(paths):
        raise CaseError("axes: a parameter appears twice")
    if sweep_file.combine == "zip" and axes:
        lengths = {len(axis.values) for axis in axes}
        if len(lengths) > 1:
            raise CaseError(f"axes: combine 'zip' needs axes of one length, got {sorted(lengths)}")
    n_points = (len(axes[0].values) if sweep_file.combine == "zip" else math.prod(len(a.values) for a in axes)) if axes else 0
    if n_points > MAX_SWEEP_POINTS:
        raise CaseError(f"axes: the sweep has {n_points} points, more than {MAX_SWEEP_POINTS}")
    if axes:
        _check_corners(axes, sweep_file.combine, base_normal, model_cls)
    return axes


def _parameters(sweep_file: SweepFile, base_normal: dict, model_cls) -> list[SweepParameter]:
    """The optimised parameters normalised (none without `optimise`); the cases at their bounds checked."""
    if sweep_file.optimise is None:
        return []
    parameters = [_parameter(i, p, base_normal, model_cls) for i, p in enumerate(sweep_file.optimise.parameters)]
    if len({p.parameter for p in parameters}) != len(parameters):
        raise CaseError("optimise.parameters: a parameter appears twice")
    corners = [{p.parameter: p.override(p.low) for p in parameters}, {p.parameter: p.override(p.high) for p in parameters}]
    for corner in corners:
        _validate_with(model_cls, base_normal, corner, "optimise.parameters at its bounds")
    return parameters


def _reports(sweep_file: SweepFile, axes: list[SweepAxis], parameters: list[SweepParameter], base_normal: dict,
             results: tuple[str, ...]) -> list[Report]:
    """The reports checked against the swept parameters and the results, their group names resolved."""
    columns = {axis.parameter for axis in axes} | {p.parameter for p in parameters}
    text_axes = {axis.parameter for axis in axes if isinstance(axis.values[0], str)}
    for i, report in enumerate(sweep_file.report):
        for name in ("x", "y", "lines"):
            path = getattr(report, name)
            if path is not None and _resolve_group(path, base_normal) not in columns:
                raise CaseError(f"report[{i}].{name}: '{path}' is not a swept parameter "
                                f"(the sweep varies: {', '.join(sorted(columns))})")
        if report.kind in ("maximum", "band") and _resolve_group(report.x, base_normal) in text_axes:
            raise CaseError(f"report[{i}].x: a {report.kind} report runs along a numeric axis; '{report.x}' takes names "
                            "(use it as 'lines')")
        if results and report.value not in results:
            raise CaseError(f"report[{i}].value: '{report.value}' is not a numeric result of {sweep_file.command} "
                            f"(one of: {', '.join(results)})")
    return [report.model_copy(update={name: _resolve_group(getattr(report, name), base_normal)
                                      for name in ("x", "y", "lines") if getattr(report, name) is not None})
            for report in sweep_file.report]


def _validate(model_cls, raw: dict, where: str, others=None):
    try:
        return model_cls.model_validate(raw)
    except ValidationError as error:
        lines = case_problems(error, raw, model_cls, others)
        raise CaseError([under(where, line) if where else line for line in lines]) from None


def _validate_with(model_cls, base_normal: dict, overrides: dict, where: str):
    raw = copy.deepcopy(base_normal)
    for path, value in overrides.items():
        set_path(raw, path, value)
    try:
        return model_cls.model_validate(raw, context=POINT_CONTEXT)
    except ValidationError as error:
        shown = ", ".join(f"{path} = {value}" for path, value in overrides.items())
        lines = format_validation_error(error, model_cls=model_cls)
        raise CaseError([f"{where} ({shown}): {line}" for line in lines]) from None


def _resolve_group(parameter: str, base_normal: dict) -> str:
    if parameter in GROUP_NAMES:
        if "groups" not in base_normal:
            raise CaseError(f"'{parameter}' is a dimensionless group: the base case must be given by its groups "
                            "(groups: {Sp, omega_ns, gamma, xi0a, theta0a, phi_h}); a dimensional base fixes them "
                            "through E, d_s, L, rho_s and f, so sweep those fields instead")
        return f"groups.{GROUP_NAMES[parameter]}"
    return parameter


def _readback(model_cls, base_normal: dict, path: str, value, where: str):
    case = _validate_with(model_cls, base_normal, {path: value}, where)
    canonical, unit = scan_readback(case, path)
    if not isinstance(canonical, (int, float, str)) or isinstance(canonical, bool):
        raise CaseError(f"{where}: '{path}' is not a number or a name that can be swept")
    if isinstance(canonical, int):
        canonical = int(canonical)
    return canonical, unit, json_at(case, path)


def _field_path(parameter: str, where: str, base_normal: dict, model_cls) -> str:
    """The dotted field path a swept or optimised parameter names (groups resolved); CaseError if none."""
    try:
        path = _resolve_group(parameter, base_normal)
    except CaseError as error:
        raise CaseError(f"{where}.parameter: {error.problems[0]}") from None
    check_path(model_cls, path, f"{where}.parameter")
    return path


def _axis(i: int, axis: Axis, base_normal: dict, model_cls) -> SweepAxis:
    import numpy as np

    where = f"axes[{i}]"
    path = _field_path(axis.parameter, where, base_normal, model_cls)
    if isinstance(axis.values, list):
        if not axis.values:
            raise CaseError(f"{where}.values: empty")
        if len(axis.values) > MAX_LISTED_VALUES:
            raise CaseError(f"{where}.values: more than {MAX_LISTED_VALUES} listed values; give a range")
        values, unit = [], None
        for j, value in enumerate(axis.values):
            canonical, unit, _ = _readback(model_cls, base_normal, path, value, f"{where}.values[{j}]")
            values.append(canonical)
        if len(set(values)) != len(values):
            raise CaseError(f"{where}.values: a value appears twice")
        kinds = {type(value) for value in values}
        if len(kinds) > 1:
            raise CaseError(f"{where}.values: mixes {' and '.join(sorted(k.__name__ for k in kinds))} values "
                            f"({values}); sweep one kind per axis (a column of the table has one type)")
        return SweepAxis(path, values, unit, {"parameter": path, "values": list(values), "unit": unit})
    spec = axis.values
    start, unit, _ = _readback(model_cls, base_normal, path, spec.start, f"{where}.values.start")
    stop, _, _ = _readback(model_cls, base_normal, path, spec.stop, f"{where}.values.stop")
    if not isinstance(start, float) and not isinstance(start, int):
        raise CaseError(f"{where}.values: a range needs a numeric parameter; '{path}' takes names")
    integer = isinstance(start, int) and isinstance(stop, int)
    start, stop = float(start), float(stop)
    if spec.step is not None:
        step = _step_value(spec.step, unit, f"{where}.values.step")
        if step == 0 or stop == start or (stop - start) / step < 0:
            raise CaseError(f"{where}.values.step: {spec.step} does not lead from start ({start:g}) to stop "
                            f"({stop:g}); the step must be non-zero and have the sign of stop - start")
        count = (stop - start) / step
        if abs(count - round(count)) > 1e-9 * max(1.0, abs(count)):
            raise CaseError(f"{where}.values.step: {spec.step} does not divide stop - start ({stop - start:g}) "
                            "into whole steps; give 'num' or a step that does")
        num = int(round(count)) + 1
        if num > MAX_SWEEP_POINTS:
            raise CaseError(f"{where}.values.step: gives {num} values, more than {MAX_SWEEP_POINTS}")
    else:
        num = spec.num
        if start == stop:
            raise CaseError(f"{where}.values: start and stop are equal ({start:g}); give a list for one value")
    if spec.spacing == "log" and not (start > 0 and stop > 0):
        raise CaseError(f"{where}.values: log spacing needs start and stop > 0, got {start:g} and {stop:g}")
    grid = np.geomspace(start, stop, num) if spec.spacing == "log" else np.linspace(start, stop, num)
    grid[0], grid[-1] = start, stop
    values = [round_significant(float(value)) for value in grid]
    if integer:  # an integer field (numerics.modes): whole values only, stored as int
        if any(value != round(value) for value in values):
            raise CaseError(f"{where}.values: '{path}' takes whole numbers; {num} values from {start:g} to {stop:g} "
                            "are not all whole (give a list, or a step of a whole number)")
        values = [int(round(value)) for value in values]
        start, stop = int(start), int(stop)
    normal = {"start": start, "stop": stop, "num": num, "spacing": spec.spacing}
    return SweepAxis(path, values, unit, {"parameter": path, "values": normal, "unit": unit})


def _step_value(step, unit: str | None, where: str) -> float:
    if isinstance(step, (int, float)) and not isinstance(step, bool):
        if unit in ("deg", "rad") and step != 0:
            raise CaseError(f"{where}: give the unit of this angle step, e.g. '{step} deg' or '{step} rad'")
        return float(step)
    try:
        return float(to_unit(step, unit or "dimensionless", "step"))
    except ValueError as error:
        raise CaseError(f"{where}: {error}") from None


def _check_corners(axes: list[SweepAxis], combine: str, base_normal: dict, model_cls) -> None:
    """Validate the cases at the extremes of the axes (every value of each axis was checked alone)."""
    if combine == "zip":
        rows = {0, len(axes[0].values) - 1}
        combos = [tuple(axis.values[row] for axis in axes) for row in sorted(rows)]
    else:
        ends = [sorted({0, len(axis.values) - 1}) for axis in axes]
        combos = [tuple(axis.values[j] for axis, j in zip(axes, index)) for index in itertools.product(*ends)][:64]
    for combo in combos:
        overrides = {axis.parameter: axis.override(value) for axis, value in zip(axes, combo)}
        _validate_with(model_cls, base_normal, overrides, "axes")


def _parameter(i: int, parameter: OptimisedParameter, base_normal: dict, model_cls) -> SweepParameter:
    where = f"optimise.parameters[{i}]"
    path = _field_path(parameter.parameter, where, base_normal, model_cls)
    low, unit, _ = _readback(model_cls, base_normal, path, parameter.bounds[0], f"{where}.bounds[0]")
    high, _, _ = _readback(model_cls, base_normal, path, parameter.bounds[1], f"{where}.bounds[1]")
    if isinstance(low, str) or isinstance(high, str):
        raise CaseError(f"{where}: '{path}' takes names; only numeric parameters can be optimised")
    if isinstance(low, int) or isinstance(high, int):
        raise CaseError(f"{where}: '{path}' takes whole numbers; differential evolution varies real-valued "
                        "parameters (sweep it with an axis instead)")
    if not float(low) < float(high):
        raise CaseError(f"{where}.bounds: the lower bound ({low:g}) must be below the upper ({high:g})")
    if parameter.scale == "log" and not float(low) > 0:
        raise CaseError(f"{where}.scale: log needs bounds > 0, got {low:g}")
    return SweepParameter(path, float(low), float(high), unit, parameter.scale)
