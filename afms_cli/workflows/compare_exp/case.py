"""Schema of `afms compare-exp` files: materials from DMA, and experiments against the models (Chapter 5).

    title: ...
    dma:                                   # a materials fit (Sec 5.2, 5.4); optional
      table: phrozen-dma.csv               # T_C, f_Hz, E_storage_Pa, tan_delta (afms_cli.workflows.compare_exp.experiments)
      name: phrozen
      reference_temperature: 25 C          # T0 of Eq 5.3
      degree: 4                            # polynomial master curves in log10 of the reduced frequency
      fit_on: [storage, loss]              # which curves C1 and C2 collapse
      iet: {modulus: 100 MPa}              # anchors E at the DMA's lowest frequency at T0 (or at `frequency`)
      evaluate_at: [100 Hz, 500 Hz]        # E and gamma reported at these frequencies
    experiments:                           # optional
      table: L1.csv                        # swimmer, f_Hz, Vpp_V, y0a_um, V_ave_um_s, ... (afms_cli.workflows.compare_exp.experiments)
      calibration: {table: L1-amplitudes.csv, through_origin: false}   # head amplitude vs voltage (Fig 5-13)
    models:                                # predict every row
      - {name: "1D, lambda = 0.9", command: beam1d, case: fig3-30-model.yaml}
      - {name: "bar-joint", command: bar2d, case: ../swimmer.yaml, K: {fit: fsi/table5-1.yaml}}
    curves: {points: 9}                    # model curves over the rows' amplitudes (0: none)
    reynolds_limit: 0.1                    # warn above (Sec 5.5)

Paths are relative to the file. A model's case is a beam1d or bar2d case (path or mapping, no scan or
series); each row sets its actuation.frequency and its head amplitude (beam1d: head_motion.y0a; bar2d:
target_y0a, or head_motion.y0a for a prescribed motion). K of a bar2d model is a number, a K-formula
reference as in bar2d cases, or `{fit: a fitk file}` (the fit's shared K, or its one case's K).
"""

from __future__ import annotations

from typing import Any, ClassVar, Literal

from pydantic import Field, field_validator, model_validator

from afms_cli.schema.master_curve import temperature_C
from afms_cli.schema.quantities import Frequency, Length, Modulus, number
from afms_cli.schema.section import Section, Title

#: Most rows of an experiment table x models a run may solve (a sweep is the tool for more).
MAX_PREDICTIONS = 5_000
#: Commands a model can be.
MODEL_COMMANDS = ("beam1d", "bar2d")


class IetSpec(Section):
    """The impulse-excitation modulus that anchors E (Sec 5.4)."""

    modulus: Modulus = Field(title="IET modulus E")
    frequency: Frequency | None = Field(None, title="reduced frequency it holds at (default: the DMA's lowest frequency, at T0)")


class DmaSpec(Section):
    """A materials fit: DMA sweeps -> WLF constants and master curves (Sec 5.2, Eq 5.3)."""

    table: str = Field(title="DMA CSV (T_C, f_Hz, E_storage_Pa, tan_delta), relative to this file")
    name: str | None = Field(None, title="the material")
    reference_temperature: Any = Field(25.0, title="T0 of Eq 5.3 ('25 C', '298.15 K'; bare: Celsius)")
    degree: int = Field(4, ge=1, le=8, title="degree of the polynomial master curves")
    fit_on: list[Literal["storage", "loss"]] = Field(["storage", "loss"], min_length=1,
                                                     title="curves that fix C1, C2 (storage: E, loss: tan delta)")
    C_start: tuple[number(gt=0.0), number(gt=0.0)] | None = Field(None, title="start of (C1, C2), else estimated")
    iet: IetSpec | None = Field(None, title="IET anchor of E")
    curve_points: int = Field(64, ge=8, le=1024, title="points of the tabulated master curve (master.yaml)")
    evaluate_at: list[Frequency] = Field(default_factory=list, title="frequencies E and gamma are reported at")

    @field_validator("reference_temperature", mode="before")
    @classmethod
    def _temperature(cls, value):
        return temperature_C(value, "a temperature")

    @field_validator("fit_on")
    @classmethod
    def _distinct(cls, value):
        if len(set(value)) != len(value):
            raise ValueError("list each curve once")
        return value


class CalibrationSpec(Section):
    """Head amplitude against drive voltage, linear (Fig 5-13), for rows without a measured amplitude."""

    table: str | None = Field(None, title="CSV of calibration points (swimmer, f_Hz, Vpp_V, y0a_um)")
    use_rows: bool = Field(True, title="also use the experiment rows that have both Vpp and y0a")
    by: Literal["frequency", "swimmer_and_frequency"] = Field(
        "frequency", title="one line per frequency (L1 and L2 are indistinguishable, Sec 5.5) or per swimmer too")
    through_origin: bool = Field(False, title="y0a = b Vpp instead of y0a = a + b Vpp")


class ExperimentsSpec(Section):
    """The measured swimmer states."""

    table: str = Field(title="experiment CSV (swimmer, f_Hz, Vpp_V, y0a_um, V_ave_um_s, ...), relative to this file")
    calibration: CalibrationSpec | None = Field(None, title="amplitude-voltage calibration")


class KFit(Section):
    """K from an `afms fitk` file (run, or answered from the run store)."""

    fit: str = Field(title="fitk file, relative to this file")


class ModelSpec(Section):
    """One model predicting every row."""

    name: str = Field(min_length=1, title="label in tables and plots")
    command: Literal["beam1d", "bar2d"] = Field(title="the model")
    case: str | dict = Field(title="the swimmer: a case file (relative to this file) or a mapping")
    K: number(ge=-100.0, le=1000.0) | KFit | dict | None = Field(
        None, title="bar2d: CRFT K (a number, {fit: fitk file} or {from: K-formula file, name})")
    set: dict[str, Any] = Field(default_factory=dict, title="overrides of the case: {dotted.path: value}")
    swimmers: list[str] | None = Field(None, title="swimmers this model predicts (default: all)")

    @model_validator(mode="after")
    def _k_for_bar2d(self):
        if self.K is not None and self.command != "bar2d":
            raise ValueError("K is the bar-joint model's CRFT factor: remove it from a beam1d model")
        if isinstance(self.K, dict) and set(self.K) - {"from", "name"}:
            raise ValueError("K: a number, {fit: fitk file} or {from: K-formula file, name: ...}")
        return self


class CurvesSpec(Section):
    """Model curves for the plots: each model over the amplitudes of each (swimmer, frequency) group."""

    points: int = Field(9, ge=0, le=201, title="points per curve (0: no curves)")
    margin: number(ge=0.0, le=1.0) = Field(0.1, title="relative margin beyond the rows' amplitudes")
    range: tuple[Length, Length] | None = Field(None, title="head amplitudes of the curves (default: the rows' +- margin)")

    @model_validator(mode="after")
    def _ordered(self):
        if self.range is not None and not self.range[1] > self.range[0]:
            raise ValueError(f"range: the second amplitude must be above the first, got {list(self.range)}")
        return self


class CompareExpFile(Section):
    """An `afms compare-exp` file: a materials fit, experiments against models, or both."""

    case_expansions: ClassVar[bool] = False

    title: Title | None = None
    dma: DmaSpec | None = None
    experiments: ExperimentsSpec | None = None
    models: list[ModelSpec] = Field(default_factory=list)
    curves: CurvesSpec = CurvesSpec()
    reynolds_limit: number(gt=0.0) = Field(0.1, title="warn when the swimmer's Reynolds number exceeds this (Sec 5.5)")

    @model_validator(mode="after")
    def _something_to_do(self):
        if self.dma is None and self.experiments is None:
            raise ValueError("give 'dma' (a materials fit), 'experiments' (with 'models'), or both")
        if self.experiments is not None and not self.models:
            raise ValueError("models: missing (required): the models that predict the experiments")
        if self.models and self.experiments is None:
            raise ValueError("models need 'experiments' to predict")
        if self.models and self.models[0].swimmers is not None:
            raise ValueError("models[0].swimmers: the first model is the primary one (its deviations head the results) "
                             "and predicts every row; restrict a later model, or list this one second")
        names = [model.name for model in self.models]
        if len(set(names)) != len(names):
            raise ValueError("models: names must be distinct")
        return self
