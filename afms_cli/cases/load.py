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
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, ClassVar, Literal, Mapping

from pydantic import BaseModel, Field, ValidationError

from afms_cli.cases.models import Section
from afms_cli.cases.section import POINT_CONTEXT
from afms_cli.cases.reading import read_yaml  # noqa: F401 - the reader every input file goes through
from afms_cli.errors import CaseError, shorten, shown

#: Keys a case file may carry beside its model's sections.
EXPANSION_KEYS = ("scan", "series")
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


def _type_tags() -> set[str]:
    names = set()
    stack = [Section]
    while stack:
        cls = stack.pop()
        names.add(cls.__name__)
        stack.extend(cls.__subclasses__())
    return names | {"coefficients", "prescribed", "constant", "harmonic", "scheduled"}


_TYPE_TOKEN = re.compile(r"^(int|float|str|bool|none|literal\[.*\]|function-.*|list\[.*\]|dict\[.*\]|union\[.*\])$")


#: pydantic error types that only say "the input is not of this type" (one branch of a union refusing it).
_TYPE_MISMATCH = re.compile(r"^(.*_type|is_instance_of|model_attributes_type|literal_error|union_tag_invalid)$")


def field_path(parts) -> str:
    """A field path in the style of every afms message: 'axes[0].num', 'series[2].set', 'schedule[1]'."""
    out = ""
    for part in parts:
        if isinstance(part, int):
            out += f"[{part}]"
        else:
            out += f".{part}" if out else str(part)
    return out


def format_validation_error(error: ValidationError, prefix: str = "", model_cls=None) -> list[str]:
    """One line per problem, '<field.path>: <message>', from a pydantic ValidationError.

    Field paths are written as `field_path` does (`axes[0].num`). Where a union's branches all refuse
    an input, only the branch the input was meant for speaks: a branch that merely says "not a list"
    is dropped when another branch found a real problem with the value (or inside it). With `model_cls`, an unknown key's
    line lists the keys allowed where it stands.
    """
    tags = _type_tags()
    items = []
    for item in error.errors():
        parts = [p for p in item["loc"] if not (isinstance(p, str) and (p in tags or _TYPE_TOKEN.match(p)))]
        items.append((tuple(parts), item))
    substantive = [parts for parts, item in items if not _TYPE_MISMATCH.match(item["type"])]
    explained = {parts[:k] for parts in substantive for k in range(len(parts) + 1)}  # at or above a real problem
    by_location: dict[str, list[str]] = {}
    inputs: dict[str, Any] = {}
    for parts, item in items:
        kind = item["type"]
        if _TYPE_MISMATCH.match(kind) and parts in explained:
            continue  # another branch of the union took this value and found what is wrong with it
        location = field_path(parts)  # empty for a whole-case check, whose message names its fields
        if prefix:
            location = (f"{prefix}{location}" if location.startswith("[") else f"{prefix}.{location}") if parts else prefix
        if kind == "extra_forbidden":
            message = "unknown key"
            if model_cls is not None:
                names = [p for p in parts[:-1] if isinstance(p, str)]
                classes, _ = _classes_at(model_cls, names)
                known = sorted({name for cls in classes for name in cls.model_fields})
                if len(parts) == 1 and getattr(model_cls, "case_expansions", True):
                    known = sorted(known + list(EXPANSION_KEYS))
                if known:
                    message += f" (allowed here: {', '.join(known)})"
        elif kind == "missing":
            message = "missing (required)"
        else:
            message = shorten(re.sub(r"^(Value error|Assertion failed), ", "", item["msg"]), 300)
        by_location.setdefault(location, [])
        if message not in by_location[location]:
            by_location[location].append(message)
        inputs.setdefault(location, item.get("input"))
    _pair_misspellings(by_location)
    lines = []
    for location, messages in by_location.items():
        lead = f"{location}: " if location else ""
        if len(messages) == 1:
            lines.append(f"{lead}{messages[0]}")
        else:
            lines.append(f"{lead}invalid value {shown(inputs[location])} ({'; or '.join(messages)})")
    return lines


def _pair_misspellings(by_location: dict[str, list[str]]) -> None:
    """A misspelt key gives 'unknown key' and, for the field it meant, 'missing': make it one line."""
    import difflib

    def split(location):
        parent, _, leaf = location.rpartition(".")
        return parent, leaf

    missing = {location for location, messages in by_location.items() if messages == ["missing (required)"]}
    for location, messages in list(by_location.items()):
        if not messages or not messages[0].startswith("unknown key"):
            continue
        parent, leaf = split(location)
        candidates = {split(m)[1]: m for m in missing if split(m)[0] == parent}
        match = difflib.get_close_matches(leaf, list(candidates), n=1, cutoff=0.6)
        if match:
            by_location[location] = [f"unknown key; did you mean '{match[0]}' (required, missing)?"]
            del by_location[candidates[match[0]]]
            missing.discard(candidates[match[0]])


def read_one_case(reference: str | dict, folder: Path, where: str, expansion_hint: str) -> dict:
    """The mapping of one case another file names (a sweep's base, a fit's base, a steering file's swimmer).

    Parameters
    ----------
    reference : str or dict
        A case file's path (relative to `folder`) or an inline mapping.
    folder : Path
        Folder of the file that holds the reference.
    where : str
        The reference's key, for messages ('base', 'swimmer').
    expansion_hint : str
        What to say when the case has a scan or series (it must be one case).

    Returns
    -------
    dict
        A copy, without its title, with its references resolved (`resolve_references`).
    """
    if isinstance(reference, dict):
        raw, own_folder = copy.deepcopy(reference), folder
    else:
        path = Path(reference) if Path(reference).is_absolute() else folder / reference
        try:
            raw = read_yaml(path)
        except CaseError as error:
            raise CaseError([f"{where}: {problem}" for problem in error.problems]) from None
        own_folder = path.parent
    for key in EXPANSION_KEYS:
        if key in raw:
            raise CaseError(f"{where}.{key}: {expansion_hint}")
    raw.pop("title", None)
    return resolve_references(raw, own_folder)


def referenced_path(name: str | Path, folder: Path) -> Path:
    """A path a file names: as given if absolute, else relative to `folder` (the naming file's folder)."""
    path = Path(str(name))
    return path if path.is_absolute() else folder / path


def referenced_file(name: str | Path, folder: Path, where: str, what: str = "file") -> Path:
    """`referenced_path`, which must be a file; else a CaseError naming the field `where` and `what` it is."""
    path = referenced_path(name, folder)
    if not path.is_file():
        raise CaseError(f"{where}: {'is not a file' if path.exists() else f'no such {what}'}: {path}")
    return path


def resolve_references(raw: dict, folder: Path) -> dict:
    """A case mapping with the files it names replaced by their content: `drag.K: {from: ...}` by the K
    formula (cases.k_formula) and `material: {from: ...}` by the master curve (cases.materials), so the
    run key follows the content, not the file names. `folder` is where relative names start."""
    from afms_cli.cases.k_formula import resolve_k_formulas
    from afms_cli.cases.materials import resolve_material

    return resolve_material(resolve_k_formulas(raw, folder), folder)


def _set_path(mapping: dict, path: str, value: Any) -> None:
    keys = path.split(".")
    node = mapping
    for key in keys[:-1]:
        child = node.get(key)
        if child is None:
            child = node[key] = {}
        if not isinstance(child, dict):
            raise CaseError(f"{path}: '{key}' is not a section here, cannot set '{path}'")
        node = child
    node[keys[-1]] = value


def _get_path(model: BaseModel, path: str) -> Any:
    node: Any = model
    for key in path.split("."):
        node = getattr(node, key, None)
        if node is None:
            return None
    return node


def _model_classes(annotation) -> list[type[BaseModel]]:
    """The pydantic models inside a field annotation (through Optional, Union, Annotated)."""
    import typing

    classes, pending = [], [annotation]
    while pending:
        item = pending.pop()
        if isinstance(item, type) and issubclass(item, BaseModel):
            classes.append(item)
        else:
            pending.extend(typing.get_args(item))
    return classes


def _classes_at(model_cls: type[BaseModel], keys: list[str]) -> tuple[list[type[BaseModel]], str | None]:
    """Section classes reached by following `keys`; and the first key that is not a field, if any."""
    classes = [model_cls]
    for key in keys:
        annotations = [cls.model_fields[key].annotation for cls in classes if key in cls.model_fields]
        if not annotations:
            return classes, key
        classes = [cls for annotation in annotations for cls in _model_classes(annotation)]
    return classes, None


def _check_path(model_cls: type[BaseModel], path: str, where: str) -> None:
    """CaseError unless `path` names a field of `model_cls` (through nested sections and unions)."""
    classes, bad_key = _classes_at(model_cls, path.split("."))
    if bad_key is not None:
        known = sorted({name for cls in classes for name in cls.model_fields})
        raise CaseError(f"{where}: unknown field '{path}' ('{bad_key}' is not one of: {', '.join(known)})")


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
    scan = _validate_part(Scan, expansion["scan"], "scan") if "scan" in expansion else None
    series_list = [_validate_part(SeriesMember, item, f"series[{i}]") for i, item in enumerate(expansion.get("series") or [])]
    if "series" in expansion and not series_list:
        raise CaseError("series: empty")
    labels = [member.label for member in series_list]
    if len(set(labels)) != len(labels):
        raise CaseError("series: labels must be distinct")
    if scan is not None:
        _check_path(model_cls, scan.parameter, "scan.parameter")
    for i, member in enumerate(series_list):
        for path in member.set:
            _check_path(model_cls, path, f"series[{i}].set")

    base = _validate(raw, model_cls, "", others)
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
                _set_path(variant, path, value)
        for value in values:
            point_raw = variant
            where = f"series[{labels.index(member.label)}] '{member.label}'" if member is not None else ""
            if scan is not None:
                point_raw = copy.deepcopy(variant)
                _set_path(point_raw, scan.parameter, value)
                where = f"{where}, {scan.parameter} = {value}".lstrip(", ")
            case = _validate(point_raw, model_cls, where)
            scan_value = None
            if scan is not None:
                scan_value, scan_unit = _scan_readback(case, scan.parameter)
                if member is None or member is series_list[0]:  # the normalised scan values, once
                    scan_json.append(_json_at(case, scan.parameter))
            if member is not None and value is values[0]:  # the member's overrides, normalised
                series_sets.append({"label": member.label, "set": {path: _json_at(case, path) for path in member.set}})
            points.append(CasePoint(series=member.label if member else None, scan_value=scan_value, case=case))
    return LoadedCase(points=points, scan_parameter=scan.parameter if scan else None, scan_unit=scan_unit, base=base,
                      series_sets=series_sets, scan_values=scan_json)


def _validate_part(model_cls: type[BaseModel], raw: Any, prefix: str) -> BaseModel:
    """One part of a file (a scan, a series member) validated, its problems prefixed with where it stands."""
    try:
        return model_cls.model_validate(raw)
    except ValidationError as error:
        raise CaseError(format_validation_error(error, prefix=prefix, model_cls=model_cls)) from None


def _json_at(case: BaseModel, path: str) -> Any:
    """The normalised (JSON) value of a dotted field path of a validated case."""
    node: Any = case.model_dump(mode="json", exclude_none=True)
    for key in path.split("."):
        node = node.get(key) if isinstance(node, dict) else None
    return node


def _scan_readback(case: BaseModel, path: str) -> tuple[Any, str | None]:
    """The scanned field's value in its canonical unit, and that unit, from the validated case."""
    parent_path, _, leaf = path.rpartition(".")
    parent = _get_path(case, parent_path) if parent_path else case
    dumped = parent.model_dump(mode="json").get(leaf) if isinstance(parent, BaseModel) else None
    value = getattr(parent, leaf, None)
    if isinstance(value, BaseModel):
        value = getattr(value, "preset", None) or str(dumped)
        return value, None
    if isinstance(dumped, str) and isinstance(value, float):
        unit = dumped.split(" ", 1)[1] if " " in dumped else None
        return value, unit
    return value, None


#: What names the other commands' case models: a callable returning {command: case model class}, called only
#: when a case does not validate (the registry's `case_models`, passed in by the layers above).
OtherModels = Callable[[], Mapping[str, type[BaseModel]]]


def _validate(raw: dict, model_cls: type[BaseModel], where: str, others: OtherModels | None = None) -> BaseModel:
    try:
        return model_cls.model_validate(raw, context=POINT_CONTEXT if where else None)
    except ValidationError as error:
        lines = case_problems(error, raw, model_cls, others) if not where else \
            format_validation_error(error, model_cls=model_cls)
        if where:
            lines = [f"[{where}] {line}" for line in lines]
        raise CaseError(lines) from None


def under(where: str, problem: str) -> str:
    """A problem line of a nested case, placed under `where`: 'base.flagellum.length: ...' for a field's
    problem, 'base: ...' for a line that names no field."""
    head, separator, _ = problem.partition(": ")
    is_path = bool(separator and head) and " " not in head and not head.startswith("[")
    return f"{where}.{problem}" if is_path else f"{where}: {problem}"


def case_problems(error: ValidationError, raw: Any, model_cls: type[BaseModel], others: OtherModels | None = None) -> list[str]:
    """The lines of a case that does not validate; one line if it is another command's case.

    A beam1d case given where a bar2d case is expected fails on a dozen fields; what is wrong is that it is
    the other command's case, and that is what the user is told (`command_of_case`, with `others`).
    """
    if others is not None:
        models = others()
        other = command_of_case(raw, models, exclude=model_cls)
        if other is not None:
            expected = next((name for name, cls in models.items() if _related(cls, model_cls)), model_cls.__name__)
            return [another_commands_case(other, expected)]
    return format_validation_error(error, model_cls=model_cls)


def another_commands_case(other: str, expected: str) -> str:
    """The one line for a case of command `other` given where a case of `expected` belongs."""
    return (f"this is an afms {other} case, not an afms {expected} case (it validates as {other}): run "
            f"`afms {other}` on it, or give a {expected} case here")


def _related(a: type, b: type) -> bool:
    """One case model is the other or derives from it (a command's model may refine a shared one)."""
    return issubclass(a, b) or issubclass(b, a)


def command_of_case(raw: Any, models: Mapping[str, type[BaseModel]], exclude: type[BaseModel] | None = None) -> str | None:
    """The command whose case model `raw` validates against as it stands (no section dropped), if any."""
    if not isinstance(raw, dict):
        return None
    for name, cls in models.items():
        if exclude is not None and _related(cls, exclude):
            continue
        try:
            cls.model_validate(raw)
        except (ValidationError, CaseError, ValueError):
            continue
        return name
    return None
