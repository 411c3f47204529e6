"""Pydantic model of an `afms fitk` fit file: calibrating the CRFT factor K against FSI results (Sec 4.6-4.7).

    title: ...
    base: ../fig4-2.yaml             # the bar2d case every FSI row starts from (path or mapping)
    fsi:
      table: sec4-2.csv              # FSI table (see afms_cli.workflows.fitk.fsi), relative to the fit file
      model: {from: stokes2d, drag: {domain: [2000 um, 500 um]}, set: {numerics.rtol: 1e-5}}
                                     # optional: solve each row with afms's 2D FSI (the table has no velocities)
      rows: [uniform-headless]       # optional: the rows (by case label) to use
      columns: {L_um: flagellum.length, y0a_um: actuation.target_y0a}   # CSV column -> case path
      ignore_columns: [Fa_uN]        # kept for reference, not used
      velocity_periods: [20, 25]     # trajectory rows: V_ave over these periods (default: the case's window)
    fit:
      mode: per_case                 # per_case | shared | per_bar
      K_formula: {from: ../k-formulas/table4-1.yaml, name: ...}   # per_bar: the direct-K formula K(alpha)
      bracket: [-2, 20]              # optional; default: found by stepping out from K_start
      K_start: 3.0                   # optional; default: the base case's K (or 1)
      v_rtol: 1e-4                   # stop when |V_CRFT / V_FSI - 1| is below this
      max_solves: 40
      second_moment: out_of_plane    # optional: override the base case's convention
    scan: {K: [0.1, 100], points: 13, spacing: log}   # optional: V_CRFT(K) for Fig 4-8
    k_points: table4-1-k.csv         # optional: K values to regress (columns set, alpha|lambda|beta, K)
    regression:
      - {name: headless-Wz40, x: alpha, form: linear, points: fits}

Modes: per_case fits one K per row; shared fits one K to all rows (least squares in relative V error);
per_bar is Sec 4.6's direct-K method (each bar's K from K_formula at its slenderness, nothing fitted, its
V error reported) beside the effective K (one K for all bars, fitted per row), as in Fig 4-12.
"""

from __future__ import annotations

from typing import Any, ClassVar, Literal

from pydantic import Field, model_validator

from afms_cli.schema.k_source import K_LIMITS, ReferenceModel
from afms_cli.schema.quantities import number
from afms_cli.schema.section import Section, Title

#: Most bar2d solves a single K search may use.
MAX_SOLVES_LIMIT = 200
KValue = number(ge=K_LIMITS[0], le=K_LIMITS[1])


class FsiSource(Section):
    """Where the FSI results are and how their columns map onto the bar2d case."""

    table: str = Field(title="FSI table (CSV), relative to the fit file")
    rows: list[str] | None = Field(None, min_length=1, title="case labels of the rows to use (default: all)")
    columns: dict[str, str] = Field(default_factory=dict, title="CSV column -> bar2d case path")
    ignore_columns: list[str] = Field(default_factory=list, title="columns kept for reference only")
    velocity_periods: tuple[number(ge=0.0), number(gt=0.0)] | None = Field(
        None, title="[start, stop] in actuation periods: V_ave of trajectory rows (default: the case's window)")
    model: ReferenceModel | None = Field(
        None, title="solve every row with afms's own model ({from: stokes2d} or sbt3d) instead of reading its velocity")

    @model_validator(mode="after")
    def _window(self):
        if self.velocity_periods is not None and not self.velocity_periods[1] > self.velocity_periods[0]:
            raise ValueError("velocity_periods: stop must be after start")
        return self


class KReference(Section):
    """A K formula in a formula file (what afms fitk writes as regression.yaml)."""

    model_config = {"populate_by_name": True}

    source: str = Field(alias="from", title="formula file, relative to the fit file")
    name: str | None = Field(None, title="the formula's name (needed when the file has several)")


class FitSpec(Section):
    """What is fitted and how."""

    mode: Literal["per_case", "shared", "per_bar"] = Field(
        "per_case", title="per_case: one K per row; shared: one K for all rows; per_bar: direct-K and effective K")
    K_formula: KReference | None = Field(None, title="per_bar: the K(alpha) formula of the direct-K method")
    bracket: tuple[KValue, KValue] | None = Field(None, title="[low, high] K bracket (default: found)")
    K_start: KValue | None = Field(None, title="first K tried (default: the base case's K, else 1)")
    v_rtol: float = Field(1e-4, gt=0.0, lt=0.5, title="tolerance on |V_CRFT / V_FSI - 1|")
    max_solves: int = Field(40, ge=3, le=MAX_SOLVES_LIMIT, title="most bar2d solves per K search")
    second_moment: Literal["in_plane", "out_of_plane"] | None = Field(
        None, title="override the base case's second-moment convention (rerun under the other one)")

    @model_validator(mode="after")
    def _consistent(self):
        if self.mode == "per_bar" and self.K_formula is None:
            raise ValueError("mode per_bar (direct-K, Sec 4.6) needs K_formula: {from: formulas.yaml, name: ...}")
        if self.mode != "per_bar" and self.K_formula is not None:
            raise ValueError(f"K_formula is the direct-K formula of mode per_bar, not of mode {self.mode}")
        if self.bracket is not None and not self.bracket[1] > self.bracket[0]:
            raise ValueError(f"bracket [{self.bracket[0]:g}, {self.bracket[1]:g}]: high must be above low")
        if self.bracket is not None and self.K_start is not None and not self.bracket[0] <= self.K_start <= self.bracket[1]:
            raise ValueError(f"K_start {self.K_start:g} is outside the bracket")
        return self


class KScan(Section):
    """V_CRFT at a list of K (Fig 4-8's curve), for every fitted row."""

    K: tuple[KValue, KValue] = Field(title="[first, last] K")
    points: int = Field(13, ge=2, le=200)
    spacing: Literal["linear", "log"] = "log"

    @model_validator(mode="after")
    def _range(self):
        if not self.K[1] > self.K[0]:
            raise ValueError("K: last must be above first")
        if self.spacing == "log" and self.K[0] <= 0:
            raise ValueError("K: a log spacing needs K > 0 (use spacing: linear)")
        return self


class Regression(Section):
    """A Table 4-1 regression of K on alpha, lambda or beta."""

    name: str = Field(title="name of the formula written")
    x: Literal["alpha", "lambda", "beta"] = Field(title="alpha = W_y0/L, lambda = taper, beta = mu f/E")
    form: Literal["linear", "rational"] = Field(title="linear a x + b, or (a x^2 + b x + c)/(x + d)")
    scale: number(gt=0.0) = Field(1.0, title="unit of x (Table 4-1's beta: 1e-6)")
    points: Literal["fits", "k_points"] = Field("fits", title="this fit's K values, or the k_points table")
    rows: list[str] | None = Field(None, min_length=1, title="fits: the FSI rows (case labels) to regress (default: all)")
    published: KReference | None = Field(
        None, title="fits: a published formula to compare with (its K at each row, and CRFT's V error with it)")
    set: str | None = Field(None, title="k_points: the rows whose 'set' column has this value")
    second_moment: Literal["in_plane", "out_of_plane"] | None = Field(
        None, title="k_points: the convention the K values hold for (fits: taken from the cases)")


class FitFile(Section):
    """An `afms fitk` fit file."""

    case_expansions: ClassVar[bool] = False  # no scan/series at its top level (load.format_validation_error)

    title: Title | None = None
    base: str | dict[str, Any] | None = Field(None, title="bar2d case file (relative to the fit file) or mapping")
    fsi: FsiSource | None = None
    fit: FitSpec = FitSpec()
    scan: KScan | None = None
    k_points: str | None = Field(None, title="CSV of K values to regress (set, alpha|lambda|beta, K)")
    regression: list[Regression] = Field(default_factory=list)

    @model_validator(mode="after")
    def _consistent(self):
        if self.fsi is None and not self.regression:
            raise ValueError("give fsi (FSI results to fit K to) or regression (of a k_points table)")
        if self.fsi is not None and self.base is None:
            raise ValueError("fsi needs base: the bar2d case the FSI rows start from")
        if self.fsi is None and self.scan is not None:
            raise ValueError("scan draws V_CRFT(K) against FSI rows: it needs fsi")
        names = [item.name for item in self.regression]
        if len(set(names)) != len(names):
            raise ValueError("regression: names must be distinct")
        for i, item in enumerate(self.regression):
            if item.points == "k_points" and self.k_points is None:
                raise ValueError(f"regression[{i}] ({item.name}) uses points k_points: give k_points (a CSV)")
            if item.points == "fits" and self.fsi is None:
                raise ValueError(f"regression[{i}] ({item.name}) uses this fit's K values: it needs fsi")
            if item.points == "fits" and (item.set is not None or item.second_moment is not None):
                raise ValueError(f"regression[{i}] ({item.name}): set and second_moment describe k_points rows; "
                                 "remove them (fits take both from the cases)")
            if item.published is not None and item.points != "fits":
                raise ValueError(f"regression[{i}] ({item.name}): published compares a formula with this fit's rows "
                                 "(points: fits)")
            if item.rows is not None and item.points != "fits":
                raise ValueError(f"regression[{i}] ({item.name}): rows picks FSI rows of this fit (points: fits); for "
                                 "k_points use set")
            if item.points == "fits" and self.fit.mode == "shared":
                raise ValueError(f"regression[{i}] ({item.name}): mode shared fits one K, nothing to regress")
        return self
