"""A reference model for K: the 2D FSI (stokes2d) or the 3D slender body (sbt3d) a CRFT case is calibrated to.

Two places take one (issue #18):

- a bar2d case's `drag: {model: crft, K: {from: stokes2d}}` (KFromModel): the K that makes CRFT
  reproduce the reference model for this very swimmer and actuation, computed once and cached, then used;
- a fit file's `fsi: {model: {from: stokes2d, ...}}` (ReferenceModel): its FSI rows are solved by afms
  instead of read from a CSV.

The reference case is the CRFT case with its drag replaced by `{model: <from>, **drag}`, its flagellum's
second-moment convention set to `second_moment` (default in_plane: the physical bending of a strip in its
plane, what the reference models resolve) and the case paths of `set` applied (`numerics.rtol: 1e-5`).
Everything else (swimmer, material, actuation, periods, bars) is the CRFT case's, so the two models see
the same swimmer. `reference_case_data` builds that mapping; the bar2d case validates it.
"""

from __future__ import annotations

import copy
from typing import Any, Literal

from pydantic import ConfigDict, Field, model_serializer, model_validator

from afms_cli.schema.quantities import number
from afms_cli.schema.section import Section

#: The models afms can calibrate CRFT's K against.
REFERENCE_MODELS = ("stokes2d", "sbt3d")
#: The K a search may reach (Eq 4.12/4.20 are positive for every K; Chapter 5 uses K up to 177).
K_LIMITS = (-100.0, 1000.0)
#: What a K reference's tolerance on |V_CRFT / V_reference - 1| defaults to.
DEFAULT_K_V_RTOL = 1e-4
#: Case paths a reference's `set` may not change: the reference is the same swimmer, driven the same way, over
#: the same periods (its V is read over the CRFT case's window).
FORBIDDEN_SET_PREFIXES = ("drag", "actuation", "numerics.periods", "numerics.velocity_periods")
#: The keys of a reference's drag that it may not set (the model is `from`; K is what is calibrated).
FORBIDDEN_DRAG_KEYS = ("model", "K", "c_par", "c_perp", "K_source")


class ReferenceModel(Section):
    """The reference model a CRFT case (or a fit file's rows) is solved with."""

    model_config = ConfigDict(populate_by_name=True)

    source: Literal["stokes2d", "sbt3d"] = Field(alias="from", title="stokes2d (afms's 2D FSI) or sbt3d (3D slender body)")
    drag: dict[str, Any] = Field(default_factory=dict,
                                 title="the reference drag's settings (its model's keys: spacing, domain, walls, wall_distance ...)")
    second_moment: Literal["in_plane", "out_of_plane"] = Field(
        "in_plane", title="the reference flagellum's bending convention (default in_plane: I = W_z W_y^3 / 12)")
    set: dict[str, Any] = Field(default_factory=dict, title="further case paths of the reference (numerics.rtol: 1e-5)")

    @model_validator(mode="after")
    def _own_keys(self):
        stray = [key for key in FORBIDDEN_DRAG_KEYS if key in self.drag]
        if stray:
            raise ValueError(f"drag.{stray[0]}: the reference's drag model is `from` ({self.source}) and its K is what "
                             "is calibrated; give only that model's settings here")
        for path in self.set:
            if path.split(".")[0] == "drag":
                raise ValueError(f"set.{path}: the reference's drag settings go in drag, not set")
            if any(path == prefix or path.startswith(prefix + ".") for prefix in FORBIDDEN_SET_PREFIXES[1:]):
                raise ValueError(f"set.{path}: the reference is the same swimmer, driven the same way over the same "
                                 "periods as the CRFT case (K matches their V over its window); change it in the case")
        return self

    @model_serializer(mode="wrap")
    def _from_as_written(self, handler):
        data = handler(self)
        if isinstance(data, dict) and "source" in data:
            data = {"from": data.pop("source"), **data}
        return data

    def settings(self) -> dict:
        """What names this reference in a report: {'from': ..., 'drag': ..., 'second_moment': ..., 'set': ...}."""
        return self.model_dump(mode="json")


class KFromModel(ReferenceModel):
    """drag.K of a CRFT case taken from a reference model: `K: {from: stokes2d}` (or sbt3d)."""

    v_rtol: number(gt=0.0, lt=0.5) = Field(DEFAULT_K_V_RTOL, title="tolerance on |V_CRFT / V_reference - 1|")
    max_solves: int = Field(40, ge=3, le=200, title="most CRFT solves of the K search")
    K_start: number(ge=K_LIMITS[0], le=K_LIMITS[1]) = Field(1.0, title="where the K search starts")


def is_model_reference(value: Any) -> bool:
    """Whether a raw drag.K mapping names a reference model (`{from: stokes2d}`) rather than a formula file."""
    return isinstance(value, dict) and value.get("from") in REFERENCE_MODELS


def reference_case_data(case_data: dict, reference: ReferenceModel) -> dict:
    """The reference case of a CRFT case, as a mapping to validate.

    Parameters
    ----------
    case_data : dict
        The CRFT case's normalised JSON (its drag.K is dropped).
    reference : ReferenceModel

    Returns
    -------
    dict
        The same swimmer and actuation with drag {model: reference.source, **reference.drag}, the
        flagellum's second_moment (rectangular sections), and reference.set applied.
    """
    data = copy.deepcopy(case_data)
    data["drag"] = {"model": reference.source, **copy.deepcopy(reference.drag)}
    flagellum = data.setdefault("flagellum", {})
    if flagellum.get("section", "circular") == "rectangular":
        flagellum["second_moment"] = reference.second_moment
    for path, value in reference.set.items():
        keys = path.split(".")
        target = data
        for key in keys[:-1]:
            target = target.setdefault(key, {})
            if not isinstance(target, dict):
                raise ValueError(f"set.{path}: {key} is not a section")  # noqa: TRY004 - pydantic reports ValueErrors
        target[keys[-1]] = copy.deepcopy(value)
    return data
