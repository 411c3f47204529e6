"""Reading case files: YAML -> validated cases, with scans and series expanded into points.

A case file may carry, beside its sections,

* ``series``: a list of ``{label, set: {dotted.path: value}}``, one line of a plot each;
* ``scan``: ``{parameter: dotted.path, values: [..] | {start, stop, num, spacing}}``, a one-parameter scan.

The base case, each series override and each scan value are applied to the raw mapping before it
is validated, so every point is a complete case checked by the same models. Problems are raised as
one CaseError listing one line per problem, each naming its field.
"""

from __future__ import annotations

import copy
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, ClassVar, Literal

from pydantic import BaseModel, Field

from afms_cli.schema.section import Section
from afms_cli.inputs.files import read_yaml
from afms_cli.inputs.paths import EXPANSION_KEYS, check_path, json_at, scan_readback, set_path
from afms_cli.inputs.references import resolve_references
from afms_cli.inputs.validation import OtherModels, validate, validate_part
from afms_cli.errors import CaseError

#: Keys a case file may carry beside its model's sections.
#: Most points a scan x series may expand to (a sweep is the tool for more).
MAX_POINTS = 100_000


class RangeSpec(Section):
    """Evenly spaced scan values between two quantities of the same unit."""

    start: str | float
    stop: str | float
    num: int = Field(ge=2, le=MAX_POINTS)
    spacing: Literal["linear", "log"] = "linear"


class Scan(Section):
    """A one-parameter scan over a dotted field path."""

    case_expansions: ClassVar[bool] = False  # not a case: no scan/series inside it

    parameter: str
    values: list[str | float] | RangeSpec


class SeriesMember(Section):
    """One line of a plot: overrides applied to the base case."""

    case_expansions: ClassVar[bool] = False

    label: str
    set: dict[str, Any] = Field(default_factory=dict)


@dataclass(frozen=True)
class CasePoint:
    """One fully specified case of a run.

    Attributes
    ----------
    series : str or None
        Label of the series it belongs to.
    scan_value : float, str or None
        Value of the scanned parameter in its canonical unit (a preset name for a text field).
    case : BaseModel
        The validated case.
    """

    series: str | None
    scan_value: float | str | None
    case: BaseModel


@dataclass(frozen=True)
class LoadedCase:
    """A case file, validated and expanded.

    Attributes
    ----------
    points : list of CasePoint
    scan_parameter, scan_unit : str or None
    base : BaseModel
        The case without scan and series.
    """

    points: list[CasePoint]
    scan_parameter: str | None
    scan_unit: str | None
    base: BaseModel
    series_sets: list[dict] = field(default_factory=list)
    scan_values: list = field(default_factory=list)
    #: The name the normalised case is written under in a run folder.
    case_file: ClassVar[str] = "case.yaml"

    def normalised(self) -> dict:
        """The normalised case, itself a case file: the base sections in canonical units, and the series
        overrides and scan values normalised the same way. Loading it again gives the same points."""
        out: dict[str, Any] = self.base.model_dump(mode="json", exclude_none=True)
        if self.series_sets:
            out["series"] = [dict(member) for member in self.series_sets]
        if self.scan_parameter is not None:
            out["scan"] = {"parameter": self.scan_parameter, "values": list(self.scan_values)}
        return out

    def identity(self) -> dict:
        """What identifies the run: the normalised case without its title (it changes no result)."""
        out = self.normalised()
        out.pop("title", None)
        return out


def _scan_values(scan: Scan) -> list[Any]:
    import numpy as np

    from afms_cli.units import unit_registry

    if isinstance(scan.values, list):
        if not scan.values:
            raise CaseError("scan.values: empty")
        return list(scan.values)
    spec = scan.values
    registry = unit_registry()
    try:
        start = registry.Quantity(spec.start) if isinstance(spec.start, str) else registry.Quantity(float(spec.start))
        stop = registry.Quantity(spec.stop) if isinstance(spec.stop, str) else registry.Quantity(float(spec.stop))
    except Exception as error:  # pint raises several kinds
        raise CaseError(f"scan.values: cannot read start/stop ({error})") from None
    if not isinstance(start, registry.Quantity):
        start = registry.Quantity(float(start))
    if not isinstance(stop, registry.Quantity):
        stop = registry.Quantity(float(stop))
    if start.dimensionality != stop.dimensionality:
        raise CaseError(f"scan.values: start ({spec.start}) and stop ({spec.stop}) have different units")
    start, stop = start.to_base_units(), stop.to(start.to_base_units().units)
    if spec.spacing == "log":
        if not (start.magnitude > 0 and stop.magnitude > 0):
            raise CaseError("scan.values: log spacing needs start and stop > 0")
        grid = np.geomspace(start.magnitude, stop.magnitude, spec.num)
    else:
        grid = np.linspace(start.magnitude, stop.magnitude, spec.num)
    unit = f"{start.units:~}" if not start.dimensionless else ""
    return [f"{float(value)!r} {unit}" if unit else float(value) for value in grid]


def load_case(source: str | Path | dict, model_cls: type[BaseModel], ignore_sections: tuple[str, ...] = (),
              others: OtherModels | None = None) -> LoadedCase:
    """Validate a case file (or mapping) against `model_cls` and expand its scan and series.

    Parameters
    ----------
    source : path or dict
        The case file, or its mapping.
    model_cls : pydantic model class
        The command's case model.
    ignore_sections : tuple of str
        Top-level sections other commands use, dropped without error (e.g. `head` ignores
        `flagellum`).
    others : callable, optional
        The other commands' case models (`OtherModels`): a case of one of them is named in one line.

    Returns
    -------
    LoadedCase

    Raises
    ------
    CaseError
        One line per problem, each naming the field.
    """
    origin = None if isinstance(source, dict) else str(source)
    raw = copy.deepcopy(source) if isinstance(source, dict) else read_yaml(source)
    folder = Path(source).parent if origin is not None else Path.cwd()
    try:
        raw = resolve_references(raw, folder)
        return _load(raw, model_cls, ignore_sections, others)
    except CaseError as error:
        raise CaseError(error.problems, source=origin) from None


def _load(raw: dict, model_cls: type[BaseModel], ignore_sections: tuple[str, ...], others: OtherModels | None) -> LoadedCase:
    raw = {key: value for key, value in raw.items() if key not in ignore_sections}
    expansion = {key: raw.pop(key) for key in EXPANSION_KEYS if key in raw}
    if "series" in expansion and not isinstance(expansion["series"], list):
        raise CaseError("series: must be a list of {label, set}")
    scan = validate_part(Scan, expansion["scan"], "scan") if "scan" in expansion else None
    series_list = [validate_part(SeriesMember, item, f"series[{i}]") for i, item in enumerate(expansion.get("series") or [])]
    if "series" in expansion and not series_list:
        raise CaseError("series: empty")
    labels = [member.label for member in series_list]
    if len(set(labels)) != len(labels):
        raise CaseError("series: labels must be distinct")
    if scan is not None:
        check_path(model_cls, scan.parameter, "scan.parameter")
    for i, member in enumerate(series_list):
        for path in member.set:
            check_path(model_cls, path, f"series[{i}].set")

    base = validate(raw, model_cls, "", others)
    values = _scan_values(scan) if scan is not None else [None]
    if len(values) * max(1, len(series_list)) > MAX_POINTS:
        raise CaseError(f"scan x series expands to more than {MAX_POINTS} points; use afms sweep")
    points = []
    scan_unit = None
    series_sets: list[dict] = []
    scan_json: list = []
    for member in series_list or [None]:
        variant = copy.deepcopy(raw)
        if member is not None:
            for path, value in member.set.items():
                set_path(variant, path, value)
        for value in values:
            point_raw = variant
            where = f"series[{labels.index(member.label)}] '{member.label}'" if member is not None else ""
            if scan is not None:
                point_raw = copy.deepcopy(variant)
                set_path(point_raw, scan.parameter, value)
                where = f"{where}, {scan.parameter} = {value}".lstrip(", ")
            case = validate(point_raw, model_cls, where)
            scan_value = None
            if scan is not None:
                scan_value, scan_unit = scan_readback(case, scan.parameter)
                if member is None or member is series_list[0]:  # the normalised scan values, once
                    scan_json.append(json_at(case, scan.parameter))
            if member is not None and value is values[0]:  # the member's overrides, normalised
                series_sets.append({"label": member.label, "set": {path: json_at(case, path) for path in member.set}})
            points.append(CasePoint(series=member.label if member else None, scan_value=scan_value, case=case))
    return LoadedCase(points=points, scan_parameter=scan.parameter if scan else None, scan_unit=scan_unit, base=base,
                      series_sets=series_sets, scan_values=scan_json)


