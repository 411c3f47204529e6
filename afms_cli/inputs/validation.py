"""Validating input mappings against the pydantic models: one line per problem, each naming its field.

Owns the formatting of pydantic's errors (field paths written `axes[0].num`, misspellings paired with
"did you mean", union noise dropped), the one `validate(raw, model_cls, where)` every file and nested case
goes through, and the recognition of another command's case given in the wrong place.
"""

from __future__ import annotations

import re
from typing import Any, Callable, Mapping

from pydantic import BaseModel, ValidationError

from afms_cli.errors import CaseError, shorten, shown
from afms_cli.inputs.paths import EXPANSION_KEYS, classes_at
from afms_cli.schema.section import POINT_CONTEXT, Section


def _type_tags() -> set[str]:
    names = set()
    stack = [Section]
    while stack:
        cls = stack.pop()
        names.add(cls.__name__)
        stack.extend(cls.__subclasses__())
    return names | {"coefficients", "prescribed", "constant", "harmonic", "scheduled",
                    "K_number", "K_per_bar", "K_formula", "K_from_model"}  # drag.K's kinds (models.bar2d.case)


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
                classes, _ = classes_at(model_cls, names)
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


def validate_part(model_cls: type[BaseModel], raw: Any, prefix: str) -> BaseModel:
    """One part of a file (a scan, a series member) validated, its problems prefixed with where it stands."""
    try:
        return model_cls.model_validate(raw)
    except ValidationError as error:
        raise CaseError(format_validation_error(error, prefix=prefix, model_cls=model_cls)) from None


#: What names the other commands' case models: a callable returning {command: case model class}, called only
#: when a case does not validate (the registry's `case_models`, passed in by the layers above).
OtherModels = Callable[[], Mapping[str, type[BaseModel]]]


def validate(raw: dict, model_cls: type[BaseModel], where: str, others: OtherModels | None = None) -> BaseModel:
    """`raw` validated as `model_cls`; CaseError with one line per problem.

    Parameters
    ----------
    raw : dict
    model_cls : pydantic model class
    where : str
        '' for a case file of its own (another command's case is then named in one line, with `others`);
        else the part of a file it stands for (a sweep point, 'base'), which prefixes every line and lets a
        point pass through zero force (POINT_CONTEXT).
    others : callable, optional
        The registry's case models, to recognise another command's case.
    """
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
