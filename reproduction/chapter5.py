"""Chapter 5's published numbers (Sec 5.4, 5.5, Table 5-1) and Sec 3.9's Fig 3-30 beside ours, as Markdown rows.

Runs (or reads from runs/) the compare-exp files of `make chapter5` through afms_cli.api: the WLF fits of
the synthetic DMA tables (a recovery check of the thesis's constants, not a reproduction: the measured
DMA curves are only in Figs 5-8 to 5-11), Table 5-1's measured velocities against the 1D beam, the
bar-joint model and the thesis's FSI, and swimmer L1's amplitude calibration (Fig 5-12/5-13).
Run: python reproduction/chapter5.py  (or `make reproduce5`).
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
from joblib import Parallel, delayed

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))

from afms_cli import api  # noqa: E402
from afms_cli.workflows.compare_exp.calibration import fit_calibration  # noqa: E402

CONFIGS = REPO / "configs"
#: Table 5-1 (thesis Sec 5.5): amplitude (um), FSI velocity, Kaynak et al.'s measured velocity (um/s).
TABLE_5_1 = [(12, 234.26, 220), (19, 595.48, 380), (26, 1106.6, 620), (33, 1763.6, 930), (40, 2613.8, 1200)]


def row(quantity: str, published: str, ours: str, note: str = "") -> None:
    print(f"| {quantity} | {published} | {ours} | {note} |")


def percent(values) -> str:
    return ", ".join(f"{100 * v:+.0f} %" for v in values)


def _bar2d_velocity(viscosity_Pa_s: float, amplitude_um: float, K: float) -> float:
    """V (um/s) of Table 5-1's bar-joint swimmer in another fluid, at one head amplitude, K fixed."""
    import copy

    import yaml

    from afms_cli.models.bar2d.case import Bar2DCase
    from afms_cli.inputs.expand import load_case
    from afms_cli.workflows.compare_exp.predict import predict

    raw = yaml.safe_load((CONFIGS / "swimmers" / "kaynak-bar2d.yaml").read_text())
    raw = copy.deepcopy(raw)
    raw.pop("title", None)
    raw["fluid"]["viscosity"] = f"{viscosity_Pa_s} Pa*s"
    raw["drag"]["K"] = K
    raw["actuation"]["target_y0a"] = f"{amplitude_um} um"
    case = load_case(raw, Bar2DCase).points[0].case
    return predict("bar2d", case.model_dump(mode="json", exclude_none=True))["V_um_s"]


def main() -> None:
    print("| quantity | thesis | afms | note |")
    print("|---|---|---|---|")
    for name, C1, C2, iet in (("phrozen", 40, 290, "100 MPa"), ("peg", 10, 60, "20 MPa")):
        result = api.compare_exp(CONFIGS / "materials" / f"{name}.yaml").result
        row(f"Sec 5.4 WLF constants, {name} (T0 = 25 C)", f"C1 = {C1}, C2 = {C2}",
            f"C1 = {result['C1']:.2f} +- {result['C1_std']:.2f}, C2 = {result['C2']:.1f} +- {result['C2_std']:.1f} "
            f"(collapse rms {result['residual_rms']['storage']:.4f} / {result['residual_rms']['loss']:.4f} decades; "
            f"{result['degree_sensitivity']['C1']:.2f} / {result['degree_sensitivity']['C2']:.1f} at degree "
            f"{' and '.join(map(str, result['degree_sensitivity']['degrees']))})",
            "recovered from SYNTHETIC DMA generated with the thesis's constants (note L)")
        at = ", ".join(f"{item['f_Hz']:g} Hz: E = {item['E_Pa'] / 1e6:.1f} MPa, gamma = {item['loss_factor']:.3f}"
                       for item in result["material_at"])
        row(f"Sec 5.4 IET anchor, {name}", f"{iet} at the lowest frequency", f"factor {result['iet_factor']:.4f}; {at}",
            "synthetic curve: a workflow check")

    measured = np.array([v for _, _, v in TABLE_5_1], float)
    fsi = np.array([v for _, v, _ in TABLE_5_1], float)
    row("Table 5-1: FSI / experiment - 1 at 12-40 um", "(from the table)", percent(fsi / measured - 1),
        "the thesis's FSI (20 Pa s) against Kaynak et al.")
    row("Table 5-1: experiment / FSI - 1", "(from the table)", percent(measured / fsi - 1),
        "|.| <= 50 % at 12-33 um, 54 % at 40 um")
    table = api.compare_exp(CONFIGS / "table5-1.yaml")
    predictions = table.table("predictions")
    for model, stats in table.result["models"].items():
        mine = predictions[predictions["model"] == model].sort_values("y0a_um")
        values = ", ".join(f"{v:.0f}" for v in mine["V_model_um_s"])
        K = f" (K = {stats['K']:.4g})" if stats.get("K") is not None else ""
        row(f"Table 5-1 / Fig 3-30: {model}{K}, um/s", "experiments 220, 380, 620, 930, 1200",
            f"{values} ({percent(mine['rel_deviation'])})",
            f"max |dev| {stats['max_rel_deviation']:.2f}, median {stats['median_rel_deviation']:.2f}")
    bar = predictions[predictions["command"] == "bar2d"].sort_values("y0a_um")
    if len(bar):
        row("Table 5-1: bar-joint model against the FSI column", "CRFT 'conforms well' to FSI (Sec 5.5)",
            percent(bar["model_vs_fsi"]), "one shared K fitted to the five FSI velocities (afms fitk)")

    # Sec 5.5's choice of 20 Pa s "where the error is the smallest", asked of the bar-joint model with its K held
    K = table.result["models"][next(name for name, m in table.result["models"].items() if m["command"] == "bar2d")]["K"]
    viscosities = (2, 5, 10, 20, 50, 100)
    velocities = Parallel(n_jobs=2)(delayed(_bar2d_velocity)(mu, amplitude, K)
                                    for mu in viscosities for amplitude, _, _ in TABLE_5_1)
    errors = []
    for i, mu in enumerate(viscosities):
        deviation = np.array(velocities[5 * i:5 * i + 5]) / measured - 1
        errors.append(f"{mu}: {np.sqrt(np.mean(deviation**2)):.2f}")
    row("Sec 5.5: the fluid viscosity with the smallest error (Table 5-1)", "20 Pa s (by FSI)",
        "rms deviation of the bar-joint model from the experiments, K held at " f"{K:.4g}, by mu in Pa s: "
        + ", ".join(errors), "falls through 20 Pa s: note L")

    line = fit_calibration([100.0, 200.0], [0.11e-3, 0.17e-3])
    proportional = fit_calibration([100.0, 200.0], [0.11e-3, 0.17e-3], through_origin=True)
    row("Fig 5-12/5-13: L1 amplitude at 100 Hz", "0.11 mm at 100 Vpp, 0.17 mm at 200 Vpp; 'proportional'",
        f"y0a = {line.intercept * 1e6:.0f} um + {line.slope * 1e6:.2f} um/V Vpp (exact); through the origin "
        f"{proportional.slope * 1e6:.2f} um/V misses them by {percent(proportional.amplitude([100, 200]) / np.array([0.11e-3, 0.17e-3]) - 1)}",
        "the two numbers are linear, not proportional (note L)")
    L1 = api.compare_exp(CONFIGS / "chapter5-L1.yaml")
    rows = L1.result["rows"]
    row("Sec 5.5: L1 at 100 Hz, 50-250 Vpp (K = 94), um/s", "measured only in Fig 5-17",
        ", ".join(f"{next(iter(r['V_model_um_s'].values())):.0f}" for r in rows) + " at y0a = "
        + ", ".join(f"{r['y0a_um']:.0f}" for r in rows) + " um",
        f"assumed dimensions, synthetic DMA; max swimming Re {L1.result['max_Re_swimming']:.2g}, head "
        f"oscillation Re {L1.result['max_Re_oscillation']:.2g}")
    row("Sec 5.5: deviations < 30 % above 160 Vpp, < 50 % below (L1, L2)", "Figs 5-17 to 5-20", "not checkable",
        "the measured and FSI velocities of L1 and L2 are only in the figures")


if __name__ == "__main__":
    main()
