"""Sweep files: a base case of any built command, axes to vary, or parameters to optimise.

A sweep file looks like::

    title: Fig 3-18
    command: beam1d                  # the solver of the base case
    base: {groups: {Sp: 1, omega_ns: 0, xi0a: 1e-4, theta0a: 1e-4, phi_h: 180 deg}}   # or a path
    axes:
      - {parameter: Sp, values: {start: 0, stop: 20, step: 0.05}}
      - {parameter: omega_ns, values: {start: 0, stop: 1400, num: 1401}}
    combine: grid                    # or zip (axes in step)
    report:                          # plots and reductions of the table
      - {kind: contour, x: groups.omega_ns, y: groups.Sp, value: V_cs_1e6, colour: log}

or, instead of `axes`, an optimisation::

    optimise:
      maximise: v_max_um_s
      parameters:
        - {parameter: material.youngs_modulus, bounds: [10 MPa, 1000 MPa], scale: log}
      seed: 1

An axis names a dotted field of the base case (`flagellum.length`) or one of the dimensionless groups
of Chapter 3 (Sp, omega_ns, gamma, xi0a, theta0a, phi_h: short for `groups.<name>`, which needs a base
case given by its groups). This module validates the file and normalises it (every value in its
field's canonical unit): the normalised sweep is what the run store hashes.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

from pydantic import AliasChoices, Field, ValidationError, model_validator

from afms_cli.inputs.validation import case_problems, format_validation_error, under
from afms_cli.inputs.paths import check_path, json_at, scan_readback, set_path
from afms_cli.inputs.references import read_one_case
from afms_cli.inputs.files import read_yaml
from afms_cli.schema.section import Section
from afms_cli.schema.section import POINT_CONTEXT, Title
from afms_cli.errors import CaseError

#: Short names of the dimensionless groups (Sec 3.7-3.8) an axis may use.
GROUP_NAMES = {"Sp": "Sp", "S_p": "Sp", "omega_ns": "omega_ns", "gamma": "gamma", "xi0a": "xi0a",
               "theta0a": "theta0a", "phi_h": "phi_h"}
#: Most points one sweep may have.
MAX_SWEEP_POINTS = 20_000_000
#: Most values one listed axis may have (longer axes are ranges).
MAX_LISTED_VALUES = 100_000


class AxisRange(Section):
    """Evenly spaced values from start to stop: `num` of them, or every `step` (linear only)."""

    start: str | float
    stop: str | float
    num: int | None = Field(None, ge=2, le=MAX_SWEEP_POINTS)
    step: str | float | None = None
    spacing: Literal["linear", "log"] = "linear"

    @model_validator(mode="after")
    def _one_of(self):
        if (self.num is None) == (self.step is None):
            raise ValueError("give either 'num' (number of values) or 'step' (their spacing), not both or neither")
        if self.step is not None and self.spacing == "log":
            raise ValueError("a log range takes 'num', not 'step'")
        return self


class Axis(Section):
    """One swept parameter: a dotted field path (or a group name) and its values."""

    parameter: str
    values: list[str | float] | AxisRange


class OptimisedParameter(Section):
    """A parameter the optimiser varies between bounds (in a linear or log scale)."""

    parameter: str
    bounds: list[str | float] = Field(min_length=2, max_length=2)
    scale: Literal["linear", "log"] = "linear"


class Optimisation(Section):
    """Maximise (or minimise) one headline result over bounded parameters (scipy differential_evolution)."""

    maximise: str | None = Field(None, validation_alias=AliasChoices("maximise", "maximize"))
    minimise: str | None = Field(None, validation_alias=AliasChoices("minimise", "minimize"))
    parameters: list[OptimisedParameter] = Field(min_length=1)
    seed: int = Field(1, ge=0)
    generations: int = Field(100, ge=1, le=100_000, title="most generations (differential_evolution maxiter)")
    population: int = Field(15, ge=4, le=1000, title="population per parameter (popsize)")
    tol: float = Field(0.01, ge=0.0, lt=1.0, title="relative convergence tolerance of the population")
    mutation: list[float] = Field([0.5, 1.0], min_length=2, max_length=2)
    recombination: float = Field(0.7, gt=0.0, le=1.0)

    @model_validator(mode="after")
    def _objective(self):
        if (self.maximise is None) == (self.minimise is None):
            raise ValueError("give one of 'maximise' or 'minimise' (the result to optimise)")
        return self

    @property
    def objective(self) -> str:
        return self.maximise or self.minimise

    @property
    def sense(self) -> float:
        """+1 to maximise, -1 to minimise."""
        return 1.0 if self.maximise is not None else -1.0


class Report(Section):
    """A plot (and for `maximum` / `band`, a reduction in the summary) drawn from the sweep table.

    kind: contour (value over x and y), lines (value against x, a line per `lines` value), maximum
    (the largest value over the other axes, against x, a line per `lines` value; `fit: power_law`
    fits log value = a + slope log x), band (along x, the widest interval where value >= threshold,
    for each value of `lines`).
    """

    kind: Literal["contour", "lines", "maximum", "band"]
    x: str
    y: str | None = None
    lines: str | None = None
    value: str = "V_cs_1e6"
    colour: Literal["linear", "log"] = "linear"
    colour_range: list[float] | None = Field(None, min_length=2, max_length=2,
                                             title="[low, high] of the colour scale (log: default 6 decades)")
    log_x: bool = False
    log_y: bool = False
    fit: Literal["none", "power_law"] = "none"
    threshold: float | None = None
    title: Title | None = None

    @model_validator(mode="after")
    def _needs(self):
        if self.kind == "contour" and self.y is None:
            raise ValueError("a contour report needs 'y'")
        if self.kind == "band" and self.threshold is None:
            raise ValueError("a band report needs 'threshold' (the value to reach)")
        if self.colour_range is not None:
            low, high = self.colour_range
            if not (math.isfinite(low) and math.isfinite(high)) or not high > low:
                raise ValueError(f"colour_range [{low:g}, {high:g}] must be [low, high] with high > low")
            if self.colour == "log" and not low > 0:
                raise ValueError(f"colour_range [{low:g}, {high:g}]: a log colour scale needs low > 0")
        return self


class SweepFile(Section):
    """A sweep file as written (before the base case and the values are normalised)."""

    title: Title | None = None
    command: str
    base: str | dict
    axes: list[Axis] = Field(default_factory=list)
    combine: Literal["grid", "zip"] = "grid"
    optimise: Optimisation | None = Field(None, validation_alias=AliasChoices("optimise", "optimize"))
    chunk_points: int | Literal["auto"] = "auto"
    route: Literal["auto", "point"] = Field(
        "auto", title="auto: whole chunks through the solver's block route where it has one; point: one case at a time")
    report: list[Report] = Field(default_factory=list)

    @model_validator(mode="after")
    def _axes_or_optimisation(self):
        if not self.axes and self.optimise is None:
            raise ValueError("give 'axes' (values to sweep) or 'optimise' (parameters to optimise)")
        if self.axes and self.optimise is not None:
            raise ValueError("give 'axes' or 'optimise', not both (an optimisation varies its own parameters)")
        if self.chunk_points != "auto" and not 1 <= self.chunk_points <= 1_000_000:
            raise ValueError(f"chunk_points must be 'auto' or between 1 and 1000000, got {self.chunk_points}")
        return self


@dataclass(frozen=True)
class SweepAxis:
    """A normalised axis: its field path, its values in the field's canonical unit, and that unit.

    Attributes
    ----------
    parameter : str
        Dotted field path (groups resolved: 'groups.Sp').
    values : list of float or str
        Canonical values (float in `unit`, or text for a text field).
    unit : str or None
    spec : dict
        The normalised form hashed for the run store (a range stays a range).
    """

    parameter: str
    values: list
    unit: str | None
    spec: dict

    def override(self, value) -> Any:
        """The raw case value that sets this parameter to `value` (a quantity string when it has a unit)."""
        if self.unit and isinstance(value, float):
            return f"{value!r} {self.unit}"
        return value


@dataclass(frozen=True)
class SweepParameter:
    """A normalised optimised parameter: path, canonical bounds and unit, scale."""

    parameter: str
    low: float
    high: float
    unit: str | None
    scale: str

    def override(self, value: float) -> Any:
        return f"{value!r} {self.unit}" if self.unit else value


@dataclass(frozen=True)
class Sweep:
    """A validated, normalised sweep.

    Attributes
    ----------
    command : str
    title : str or None
    base_raw : dict
        The normalised base case (a runnable case file of `command`).
    base : pydantic model
        The validated base case.
    axes : list of SweepAxis
    combine : str
    optimisation : Optimisation or None
    parameters : list of SweepParameter
    chunk_points : int or 'auto'
    reports : list of Report
    route : {'auto', 'point'}
    """

    command: str
    title: Title | None
    base_raw: dict
    base: Any
    axes: list[SweepAxis]
    combine: str
    optimisation: Optimisation | None
    parameters: list[SweepParameter]
    chunk_points: int | str
    reports: list[Report]
    route: str = "auto"

    @property
    def shape(self) -> tuple[int, ...]:
        if self.combine == "zip":
            return (len(self.axes[0].values),)
        return tuple(len(axis.values) for axis in self.axes)

    @property
    def n_points(self) -> int:
        return math.prod(self.shape) if self.axes else 0

    def identity(self, with_reports: bool = False) -> dict:
        """What identifies the sweep's points (hashed), without the title; `with_reports`: and its reports
        (the reductions in the summary and the plots), which identify the run folder."""
        out: dict[str, Any] = {"command": self.command, "base": self.base_raw}
        if with_reports:
            out["report"] = [report.model_dump(mode="json") for report in self.reports]
        if self.axes:
            out["axes"] = [axis.spec for axis in self.axes]
            out["combine"] = self.combine
        if self.optimisation is not None:
            out["optimise"] = {
                **self.optimisation.model_dump(mode="json", exclude={"parameters"}),
                "parameters": [{"parameter": p.parameter, "bounds": [p.low, p.high], "unit": p.unit,
                                "scale": p.scale} for p in self.parameters],
            }
        out["chunk_points"] = self.chunk_points
        out["route"] = self.route
        return out

    def normalised(self) -> dict:
        """The normalised sweep file (itself a valid sweep file)."""
        out: dict[str, Any] = {}
        if self.title:
            out["title"] = self.title
        out["command"] = self.command
        out["base"] = self.base_raw
        if self.axes:
            out["axes"] = [{"parameter": axis.parameter, "values": _spec_as_file(axis)} for axis in self.axes]
            out["combine"] = self.combine
        if self.optimisation is not None:
            out["optimise"] = {
                **self.optimisation.model_dump(mode="json", exclude_none=True, exclude={"parameters"}),
                "parameters": [{"parameter": p.parameter, "bounds": [p.override(p.low), p.override(p.high)],
                                "scale": p.scale} for p in self.parameters],
            }
        out["chunk_points"] = self.chunk_points
        out["route"] = self.route
        if self.reports:
            out["report"] = [report.model_dump(mode="json", exclude_defaults=True) | {"kind": report.kind, "x": report.x}
                             for report in self.reports]
        return out


def _spec_as_file(axis: SweepAxis):
    spec = axis.spec["values"]
    if isinstance(spec, list):
        return [axis.override(value) for value in spec]
    return {"start": axis.override(spec["start"]), "stop": axis.override(spec["stop"]), "num": spec["num"],
            "spacing": spec["spacing"]}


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

    parameters = []
    if sweep_file.optimise is not None:
        parameters = [_parameter(i, p, base_normal, model_cls) for i, p in enumerate(sweep_file.optimise.parameters)]
        if len({p.parameter for p in parameters}) != len(parameters):
            raise CaseError("optimise.parameters: a parameter appears twice")
        corners = [{p.parameter: p.override(p.low) for p in parameters}, {p.parameter: p.override(p.high) for p in parameters}]
        for corner in corners:
            _validate_with(model_cls, base_normal, corner, "optimise.parameters at its bounds")
    results = tuple(result_keys_for(sweep_file.command))
    if sweep_file.optimise is not None and results and sweep_file.optimise.objective not in results:
        sense = "maximise" if sweep_file.optimise.maximise is not None else "minimise"
        raise CaseError(f"optimise.{sense}: '{sweep_file.optimise.objective}' is not a numeric result of "
                        f"{sweep_file.command} (one of: {', '.join(results)})")
    columns = set(paths) | {p.parameter for p in parameters}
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
    reports = [report.model_copy(update={name: _resolve_group(getattr(report, name), base_normal)
                                         for name in ("x", "y", "lines") if getattr(report, name) is not None})
               for report in sweep_file.report]
    return Sweep(command=sweep_file.command, title=sweep_file.title, base_raw=base_normal, base=base, axes=axes,
                 combine=sweep_file.combine, optimisation=sweep_file.optimise, parameters=parameters,
                 chunk_points=sweep_file.chunk_points, reports=reports, route=sweep_file.route)


def _validate(model_cls, raw: dict, where: str, others=None):
    try:
        return model_cls.model_validate(raw)
    except ValidationError as error:
        lines = case_problems(error, raw, model_cls, others)
        raise CaseError([under(where, line) if where else line for line in lines]) from None


def _validate_with(model_cls, base_normal: dict, overrides: dict, where: str):
    import copy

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
    from afms_cli.units import round_significant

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
    from afms_cli.units import to_unit

    try:
        return float(to_unit(step, unit or "dimensionless", "step"))
    except ValueError as error:
        raise CaseError(f"{where}: {error}") from None


def _check_corners(axes: list[SweepAxis], combine: str, base_normal: dict, model_cls) -> None:
    """Validate the cases at the extremes of the axes (every value of each axis was checked alone)."""
    import itertools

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
