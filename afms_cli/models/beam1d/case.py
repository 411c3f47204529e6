"""The beam1d case file: the flagellum, its material, drag, numerics, transient and outputs (Chapter 3).

Every section refuses unknown keys (extra='forbid'). Quantities carry units (schema.quantities). A
validated case is immutable; `model_dump(mode='json')` is its normalised form, written to `case.yaml`
and hashed for the run store.
"""

from __future__ import annotations

from typing import Any, Literal

from pydantic import Field, field_validator, model_validator

from afms_cli.schema.master_curve import MasterSource, RederivesMaterial, validated_with_master_values
from afms_cli.schema.quantities import (
    DensityOrZero,
    Length,
    Modulus,
    Phase,
    ViscosityOrZero,
    number,
)
from afms_cli.schema.section import Section, Title

from afms_cli.schema.common import Actuation, Fluid, Head, PrescribedHeadMotion

#: Most modes a case may ask for (the stable modes are exact far beyond this).
MAX_MODES = 200


class Flagellum(Section):
    """A circular flagellum, uniform or tapered (Eq 3.50-3.53)."""

    length: Length = Field(title="length L")
    diameter: Length | None = Field(None, title="diameter at the root d_s(0)")
    diameter_ratio: number(gt=0.0, lt=1.0) | None = Field(None, title="d_s(0) / L")
    taper: number(ge=0.0, lt=1.0) = Field(0.0, title="relative slope lambda of Eq 3.53")
    taper_power: number(gt=0.0) = Field(1.0, title="power Lambda of Eq 3.53")

    @model_validator(mode="after")
    def _one_diameter(self):
        if (self.diameter is None) == (self.diameter_ratio is None):
            raise ValueError("give exactly one of 'diameter' and 'diameter_ratio'")
        return self

    @property
    def root_diameter(self) -> float:
        """d_s(0) in m."""
        return self.diameter if self.diameter is not None else self.diameter_ratio * self.length


class Material(MasterSource):
    """Kelvin-Voigt viscoelastic material (Eq 3.8): modulus, density and damping.

    With `master` (a DMA master curve, schema.master_curve), E and the loss factor come from the curve at
    `at` (Sec 5.2): the case is built with them (Beam1DCase's wrap validator).
    """

    youngs_modulus: Modulus | None = Field(None, title="Young's (storage) modulus E")
    density: DensityOrZero = Field(title="density rho_s (0 = massless)")
    loss_factor: number(ge=0.0) | None = Field(
        None, title="loss factor gamma = eta omega / E, held fixed over a band (NOTES.md)"
    )
    viscosity: ViscosityOrZero | None = Field(None, title="material viscosity eta (gamma then varies with f)")

    @model_validator(mode="after")
    def _one_damping(self):
        if self.master is not None:
            if self.viscosity is not None:
                raise ValueError("a master curve gives the loss factor: remove 'viscosity'")
            return self
        if self.at is not None:
            raise ValueError("'at' places the case on a master curve: give material.from (a master-curve file)")
        if self.youngs_modulus is None:
            raise ValueError("youngs_modulus: missing (required), or give material.from (a master-curve file)")
        if (self.loss_factor is None) == (self.viscosity is None):
            raise ValueError("give exactly one of 'loss_factor' (gamma) and 'viscosity' (eta)")
        return self


class Drag(Section):
    """How the resistive-force drag is applied along the flagellum."""

    profile: Literal["local", "averaged"] = Field(
        "local", title="normal drag in the beam equation: local c_perp(d_s(x)), or its length mean as Appendix A "
        "takes it (the thrust of Eq 3.30 always uses the local coefficients)"
    )


class Transient(Section):
    """Time integration of Eq 3.40 from rest (scipy solve_ivp)."""

    periods: int = Field(60, ge=1, le=100_000)
    samples_per_period: int = Field(64, ge=8, le=4096)
    method: Literal["BDF", "Radau", "LSODA"] = "BDF"
    rtol: float = Field(1e-8, ge=1e-13, le=1e-2)


class Numerics(Section):
    """Numerical method and resolution of the 1D model."""

    method: Literal["modal", "exact", "cauchy_euler"] = Field(
        "modal", title="modal: Galerkin (Eq 3.40-3.46); exact: uniform closed form; cauchy_euler: Appendix A"
    )
    modes: int | Literal["auto"] = Field("auto", title="number of cantilever modes, or auto for rtol")
    rtol: float = Field(1e-4, gt=0.0, lt=0.1, title="target relative change of v when modes are chosen")
    quadrature: int | Literal["auto"] = Field("auto", title="Gauss-Legendre points along the flagellum")
    transient: Transient | None = None

    @field_validator("modes")
    @classmethod
    def _modes(cls, value):
        if value != "auto" and not 1 <= value <= MAX_MODES:
            raise ValueError(f"must be 'auto' or between 1 and {MAX_MODES}, got {value}")
        return value

    @field_validator("quadrature")
    @classmethod
    def _quadrature(cls, value):
        if value != "auto" and not 16 <= value <= 4000:
            raise ValueError(f"must be 'auto' or between 16 and 4000, got {value}")
        return value


class Outputs(Section):
    """What is written beside the headline figures."""

    profile_instants: int = Field(6, ge=2, le=100, title="instants of the tail profile over a period (Fig 3-31)")
    profile_points: int = Field(101, ge=11, le=10_001, title="points along the flagellum in the profile table")


class DimensionlessGroups(Section):
    """A uniform flagellum given by its dimensionless groups (Sec 3.7-3.8) instead of dimensions."""

    Sp: number(ge=0.0, plausible=(0.0, 1e3)) = Field(title="sperm number S_p (Eq 3.47)")
    omega_ns: number(ge=0.0, plausible=(0.0, 1e6)) = Field(title="resonance index omega_ns (Eq 3.48)")
    gamma: number(ge=0.0, plausible=(0.0, 1e3)) = Field(0.0, title="loss factor gamma")
    xi0a: number(ge=0.0, lt=1.0) = Field(title="heave amplitude y0a / L (below 1: an amplitude below the length)")
    theta0a: number(ge=0.0, plausible=(0.0, 6.283185307179586)) = Field(title="pitch amplitude theta0a in rad")
    phi_h: Phase = Field(180.0, title="phase phi_h")


class Beam1DCase(RederivesMaterial, Section):
    """Case of `afms beam1d`: a swimmer with a 1D flagellum (Chapter 3), or its dimensionless groups."""

    title: Title | None = None
    fluid: Fluid | None = None
    head: Head | None = None
    flagellum: Flagellum | None = None
    material: Material | None = None
    actuation: Actuation | None = None
    groups: DimensionlessGroups | None = None
    drag: Drag = Drag()
    numerics: Numerics = Numerics()
    outputs: Outputs = Outputs()

    @model_validator(mode="after")
    def _complete(self):
        physical = {"fluid": self.fluid, "head": self.head, "flagellum": self.flagellum,
                    "material": self.material, "actuation": self.actuation}
        if self.groups is not None:
            given = [name for name, section in physical.items() if section is not None]
            if given:
                raise ValueError(f"'groups' describes the swimmer by itself; remove {', '.join(given)}")
            if self.numerics.method == "cauchy_euler":
                raise ValueError("numerics.method cauchy_euler needs a tapered flagellum, not 'groups'")
            if self.numerics.transient is not None and self.numerics.method != "modal":
                raise ValueError("numerics.transient integrates the modal equations: use numerics.method modal")
            return self
        missing = [name for name, section in physical.items() if section is None]
        if missing:
            raise ValueError(f"missing section(s): {', '.join(missing)} (or give 'groups')")
        return self

    @model_validator(mode="wrap")
    @classmethod
    def _material_from_master(cls, data: Any, handler):
        """Sec 5.2: E and gamma from the master curve at the frequency, in the case as it is built."""
        return validated_with_master_values(handler(data), handler, ("youngs_modulus", "loss_factor"))

    @model_validator(mode="after")
    def _physical_consistent(self):
        """The checks of a physical swimmer (not 'groups'), with the material's derived values."""
        if self.groups is not None:
            return self
        flagellum, method = self.flagellum, self.numerics.method
        motion = self.actuation.head_motion
        if isinstance(motion, PrescribedHeadMotion) and motion.y0a >= flagellum.length:
            raise ValueError(f"actuation.head_motion.y0a ({motion.y0a:g} m) must be below flagellum.length "
                             f"({flagellum.length:g} m): the small-slope beam model is meaningless for larger heaves")
        if method == "exact" and flagellum.taper != 0.0:
            raise ValueError("numerics.method exact is the uniform closed form; it needs flagellum.taper = 0")
        if method == "cauchy_euler":
            if not (flagellum.taper > 0.0 and flagellum.taper_power == 1.0):
                raise ValueError("numerics.method cauchy_euler (Appendix A) needs a linear taper: taper > 0, taper_power = 1")
            if self.material.density != 0.0:
                raise ValueError("numerics.method cauchy_euler (Appendix A) is massless: set material.density: 0")
            if self.drag.profile != "averaged":
                raise ValueError("numerics.method cauchy_euler (Appendix A) takes the length-averaged normal drag in "
                                 "the beam equation: set drag.profile: averaged")
        if self.numerics.transient is not None and self.actuation.band is not None:
            raise ValueError("numerics.transient needs a single actuation.frequency, not a band")
        if self.numerics.transient is not None and method != "modal":
            raise ValueError("numerics.transient integrates the modal equations: use numerics.method modal")
        return self
