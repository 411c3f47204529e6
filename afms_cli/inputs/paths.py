"""Dotted field paths (`flagellum.length`) into raw case mappings and validated case models.

Scans, series, sweeps, fits and compare-exp's `set:` all address a case's fields by such paths; this
module sets them in raw mappings, checks that a model has them, and reads normalised values back.
"""

from __future__ import annotations

import typing
from typing import Any

from pydantic import BaseModel

from afms_cli.errors import CaseError

#: Keys of a case file that are not sections: they expand one case into points.
EXPANSION_KEYS = ("scan", "series")


def set_path(mapping: dict, path: str, value: Any) -> None:
    """Set the dotted field `path` ('flagellum.length') in a raw mapping to `value`, creating sections on the way;
    CaseError when a key on the way is not a section."""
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


def get_path(model: BaseModel, path: str) -> Any:
    """The value at a dotted field path of a validated model (None when a section on the way is absent)."""
    node: Any = model
    for key in path.split("."):
        node = getattr(node, key, None)
        if node is None:
            return None
    return node


def model_classes(annotation) -> list[type[BaseModel]]:
    """The pydantic models inside a field annotation (through Optional, Union, Annotated)."""

    classes, pending = [], [annotation]
    while pending:
        item = pending.pop()
        if isinstance(item, type) and issubclass(item, BaseModel):
            classes.append(item)
        else:
            pending.extend(typing.get_args(item))
    return classes


def classes_at(model_cls: type[BaseModel], keys: list[str]) -> tuple[list[type[BaseModel]], str | None]:
    """Section classes reached by following `keys`; and the first key that is not a field, if any."""
    classes = [model_cls]
    for key in keys:
        annotations = [cls.model_fields[key].annotation for cls in classes if key in cls.model_fields]
        if not annotations:
            return classes, key
        classes = [cls for annotation in annotations for cls in model_classes(annotation)]
    return classes, None


def check_path(model_cls: type[BaseModel], path: str, where: str) -> None:
    """CaseError unless `path` names a field of `model_cls` (through nested sections and unions)."""
    classes, bad_key = classes_at(model_cls, path.split("."))
    if bad_key is not None:
        known = sorted({name for cls in classes for name in cls.model_fields})
        raise CaseError(f"{where}: unknown field '{path}' ('{bad_key}' is not one of: {', '.join(known)})")


def json_at(case: BaseModel, path: str) -> Any:
    """The normalised (JSON) value of a dotted field path of a validated case."""
    node: Any = case.model_dump(mode="json", exclude_none=True)
    for key in path.split("."):
        node = node.get(key) if isinstance(node, dict) else None
    return node


def scan_readback(case: BaseModel, path: str) -> tuple[Any, str | None]:
    """The scanned field's value in its canonical unit, and that unit, from the validated case."""
    parent_path, _, leaf = path.rpartition(".")
    parent = get_path(case, parent_path) if parent_path else case
    dumped = parent.model_dump(mode="json").get(leaf) if isinstance(parent, BaseModel) else None
    value = getattr(parent, leaf, None)
    if isinstance(value, BaseModel):
        value = getattr(value, "preset", None) or str(dumped)
        return value, None
    if isinstance(dumped, str) and isinstance(value, float):
        unit = dumped.split(" ", 1)[1] if " " in dumped else None
        return value, unit
    return value, None
