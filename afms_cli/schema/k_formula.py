"""K formulas in case files: `drag: {K: {from: formulas.yaml, name: ...}}` (Sec 4.6, Table 4-1).

A formula file (what `afms fitk` writes as regression.yaml) is

    afms: k-formulas
    formulas:
      - {name: ..., x: alpha | lambda | beta, scale: 1, form: linear | rational,
         coefficients: {a: .., b: ..}, uncertainty: {...}, r_squared: .., x_range: [lo, hi], points: n,
         drag: crft, second_moment: out_of_plane, source: ...}

Loading a case replaces the reference with the formula itself (`resolve_k_formulas`), so the run key
covers the formula's content, not the file's name. The regressor: alpha is each bar's W_y / L (the
direct-K method of Sec 4.6: every bar gets the K of its own slenderness), lambda is the case's taper,
beta is mu f / E (Sec 4.6). Table 4-1's beta is in units of 1e-6 (its range 5-20 is mu f / E x 1e6 for
the Fig 4-3 swimmer), so its formulas carry scale 1e-6.
"""

from __future__ import annotations

from typing import Literal

from pydantic import Field, model_validator

from afms_cli.schema.section import Section
from afms_cli.schema.quantities import number

#: Coefficient names of each Table 4-1 form: linear K = a x + b; rational K = (a x^2 + b x + c) / (x + d).
FORM_COEFFICIENTS = {"linear": ("a", "b"), "rational": ("a", "b", "c", "d")}
#: The first key of a formula file.
FORMULA_FILE_TAG = "k-formulas"


class KFormula(Section):
    """K as a function of one regressor (Table 4-1)."""

    name: str | None = Field(None, title="name of the formula in its file")
    x: Literal["alpha", "lambda", "beta"] = Field(title="regressor: alpha = W_y/L (per bar), lambda, beta = mu f/E")
    scale: number(gt=0.0) = Field(1.0, title="unit of x: K takes x / scale (Table 4-1's beta: 1e-6)")
    form: Literal["linear", "rational"] = Field(title="linear a x + b, or rational (a x^2 + b x + c)/(x + d)")
    coefficients: dict[str, number()] = Field(title="a, b (linear) or a, b, c, d (rational)")
    uncertainty: dict[str, number(ge=0.0) | None] | None = Field(None, title="one standard error per coefficient")
    r_squared: number() | None = None
    x_range: tuple[number(), number()] | None = Field(None, title="range of x / scale the formula was fitted over")
    points: int | None = Field(None, title="how many K values it was fitted to")
    drag: Literal["crft"] = Field("crft", title="the drag form K belongs to (Eq 4.12/4.20)")
    second_moment: Literal["in_plane", "out_of_plane"] | None = Field(
        None, title="the second-moment convention the K values hold for (NOTES.md)")
    source: str | None = Field(None, title="where the formula came from")

    @model_validator(mode="after")
    def _coefficients(self):
        expected = FORM_COEFFICIENTS[self.form]
        if set(self.coefficients) != set(expected):
            raise ValueError(f"a {self.form} formula has coefficients {', '.join(expected)}; "
                             f"got {', '.join(sorted(self.coefficients)) or 'none'}")
        return self

    def ordered(self) -> tuple[float, ...]:
        """The coefficients in the order of FORM_COEFFICIENTS."""
        return tuple(self.coefficients[name] for name in FORM_COEFFICIENTS[self.form])


