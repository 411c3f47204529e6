"""The sweep file's schema, as written (SweepFile) and as normalised (Sweep); no reading, no solving.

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
case given by its groups). workflows.sweep.load validates a file against its base command's case and
normalises it (every value in its field's canonical unit) into a Sweep: the normalised sweep is what the
run store hashes (`Sweep.identity`) and what the run folder keeps (`Sweep.normalised`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Literal

from pydantic import AliasChoices, Field, model_validator

from afms_cli.schema.section import Section, Title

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
        """The result optimised (the one named by `maximise` or `minimise`)."""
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
    """A normalised optimised parameter.

    Attributes
    ----------
    parameter : str
        Dotted field path (groups resolved).
    low, high : float
        The bounds, in `unit`.
    unit : str or None
        The field's canonical unit.
    scale : {'linear', 'log'}
        How the optimiser sees the value.
    """

    parameter: str
    low: float
    high: float
    unit: str | None
    scale: str

    def override(self, value: float) -> Any:
        """The raw case value that sets this parameter to `value` (a quantity string when it has a unit)."""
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
        """Values per axis (grid), or the one common length (zip)."""
        if self.combine == "zip":
            return (len(self.axes[0].values),)
        return tuple(len(axis.values) for axis in self.axes)

    @property
    def n_points(self) -> int:
        """Points the axes give (0 for an optimisation)."""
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
    """An axis's values as a sweep file gives them (a list, or a range with num), in quantity strings."""
    spec = axis.spec["values"]
    if isinstance(spec, list):
        return [axis.override(value) for value in spec]
    return {"start": axis.override(spec["start"]), "stop": axis.override(spec["stop"]), "num": spec["num"],
            "spacing": spec["spacing"]}
