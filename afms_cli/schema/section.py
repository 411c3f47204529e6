"""The base of every case section."""

from __future__ import annotations

from typing import Annotated

from pydantic import BaseModel, BeforeValidator, ConfigDict


#: The validation context of one point of a scan, series or sweep: a case model may allow a point what it
#: refuses a whole case (cases.bar2d.Bar2DCommandCase lets a point be unforced).
POINT_CONTEXT = {"point": True}


class Section(BaseModel):
    """Base of every case section: unknown keys are errors, values are frozen."""

    model_config = ConfigDict(extra="forbid", frozen=True)


#: Longest title a file may carry: it is copied into every table's metadata and every plot.
MAX_TITLE_CHARACTERS = 300


def _bounded_title(value):
    if isinstance(value, str) and len(value) > MAX_TITLE_CHARACTERS:
        raise ValueError(f"has {len(value):,} characters; a title has at most {MAX_TITLE_CHARACTERS} "
                         "(put longer notes in YAML comments)")
    return value


#: A file's free-text title (never part of a run's key).
Title = Annotated[str, BeforeValidator(_bounded_title)]
