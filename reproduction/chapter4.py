"""Chapter 4's published numbers (Sec 4.2, 4.5, 4.6) beside ours, as Markdown rows for REPRODUCTION.md.

Runs (or reads from runs/) the Chapter 4 case files through afms_cli.api, and the variants that explain
the differences: the second-moment convention, the head's rotational drag, a prescribed head heave
against beam1d, and the K each convention needs for the FSI's 383.4 um/s (scipy brentq on V(K)).
Then the K calibration (issue #5): the fit files of configs/fsi/ through afms fitk, and what Table 4-1's
formulas predict for the same swimmers.
Run: python reproduction/chapter4.py  (or `make reproduce4`).
"""

from __future__ import annotations

import copy
import sys
from pathlib import Path

import numpy as np
import yaml
from scipy.optimize import brentq

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))

from afms_cli import api  # noqa: E402

CONFIGS = REPO / "configs"


def row(quantity: str, published: str, ours: str, note: str = "") -> None:
    print(f"| {quantity} | {published} | {ours} | {note} |")


def case(name: str) -> dict:
    raw = yaml.safe_load((CONFIGS / f"{name}.yaml").read_text())
    raw.pop("series", None)
    return raw


def bar2d(raw: dict) -> dict:
    return api.bar2d(raw).result


def with_(raw: dict, **sections) -> dict:
    out = copy.deepcopy(raw)
    for path, value in sections.items():
        section, key = path.split("__")
        out.setdefault(section, {})[key] = value
    return out


def main() -> None:
    print("| quantity | published | ours | note |")
    print("| --- | --- | --- | --- |")
    uniform = case("fig4-2")
    thesis_I = bar2d(uniform)
    in_plane = bar2d(with_(uniform, flagellum__second_moment="in_plane"))
    row("Sec 4.2 uniform headless, F_a for y0a = 20 um", "2.7 uN (FSI)",
        f"{thesis_I['F_a_N'] * 1e6:.3f} uN (I = W_y W_z^3/12); {in_plane['F_a_N'] * 1e6:.3f} uN (I = W_z W_y^3/12)",
        "note H")
    row("Sec 4.6 V_ave at K = 3.2, uniform headless (FSI 383.4 um/s)", "within 1 % of 383.4 um/s",
        f"{thesis_I['V_ave_um_s']:.1f} um/s ({(thesis_I['V_ave_um_s'] / 383.4 - 1) * 100:+.2f} %, W_y W_z^3/12); "
        f"{in_plane['V_ave_um_s']:.0f} um/s (W_z W_y^3/12)", "note H")

    def V_of_K(K: float, convention: str) -> float:
        raw = with_(uniform, flagellum__second_moment=convention, drag__K=float(K))
        return bar2d(raw)["V_ave_um_s"] - 383.4

    K_thesis = brentq(V_of_K, 2.0, 4.0, args=("out_of_plane",), xtol=1e-3)
    K_in_plane = brentq(V_of_K, -2.5, 2.0, args=("in_plane",), xtol=1e-3)
    row("K giving 383.4 um/s (Sec 4.6, Fig 4-8)", "3.2", f"{K_thesis:.3f} (W_y W_z^3/12); {K_in_plane:.3f} (W_z W_y^3/12)",
        "note H")
    sperm = bar2d(case("fig4-3"))
    row("Sec 4.2 sperm-like swimmer, F_a for y0a = 20 um", "4 uN (FSI)", f"{sperm['F_a_N'] * 1e6:.3f} uN", "note H")
    row("Sec 4.7 V_ave at K = 5.2, sperm-like (FSI 5537 um/s)", "within 5 % of 5537 um/s",
        f"{sperm['V_ave_um_s']:.0f} um/s ({(sperm['V_ave_um_s'] / 5537 - 1) * 100:+.1f} %)", "note H")

    sec45 = case("sec4-5")
    ours = bar2d(sec45)
    stokes_rotation = bar2d(with_(sec45, head__rotational_drag="auto"))
    row("Sec 4.5 F_a for y0a = 20 um (N = 20)", "344 uN",
        f"{ours['F_a_N'] * 1e6:.0f} uN (c_HR = 0, as the thesis states); {stokes_rotation['F_a_N'] * 1e6:.0f} uN "
        "(c_HR = 8 pi mu R_H^3)", "note I")
    sweep = api.sweep(CONFIGS / "fig4-7.yaml")
    table = sweep.table("sweep")
    N, V = np.asarray(table["numerics.bars"]), np.asarray(table["V_ave_um_s"])
    V_inf = 2 * V[N == 60][0] - V[N == 30][0]  # Richardson, V(N) = V_inf + a / N
    listing = ", ".join(f"{n}: {v:.1f}" for n, v in zip(N, V) if n in (2, 3, 5, 10, 20, 40, 60))
    row("Fig 4-7 V_ave against N (fifth period)", "rises with N, levels off above N = 20",
        f"peaks at N = 3, then falls slowly ({listing} um/s); within {abs(V[N == 20][0] / V_inf - 1) * 100:.1f} % of "
        f"V(N -> inf) = {V_inf:.1f} um/s at N = 20", "note I")
    row("Sec 4.5 converged V_ave", "~260 um/s", f"{V[N == 60][0]:.0f} um/s (N = 60); {stokes_rotation['V_ave_um_s']:.0f}"
        " um/s with c_HR = 8 pi mu R_H^3", "note I")
    beam = api.beam1d({
        "fluid": {"viscosity": "1 Pa*s"}, "head": {"radius": "25 um"},
        "flagellum": {"length": "180 um", "diameter": "25 um", "taper": 0.9},
        "material": {"youngs_modulus": "10 MPa", "density": "0 kg/m^3", "viscosity": "1730 Pa*s"},
        "actuation": {"frequency": "4600 Hz", "head_motion": {"y0a": "20 um", "theta0a": "0 rad", "phi_h": "180 deg"}},
    }).result
    prescribed = bar2d({
        "fluid": {"viscosity": "1 Pa*s"}, "head": {"shape": "sphere", "radius": "25 um", "rotational_drag": "none"},
        "flagellum": {"length": "180 um", "section": "circular", "width": "25 um", "taper": 0.9},
        "material": {"youngs_modulus": "10 MPa", "viscosity": "1730 Pa*s"}, "drag": {"model": "rft"},
        "actuation": {"frequency": "4600 Hz", "head_motion": {"y0a": "20 um", "theta0a": "0 rad", "phi_h": "180 deg"}},
        "numerics": {"bars": 40, "periods": 5, "velocity_periods": 2},
    })
    row("Sec 4.5 Chapter 3's velocity at y0a = 20 um", "~350 um/s",
        f"{beam['v_um_s']:.0f} um/s (beam1d, massless); bar2d with the heave prescribed (no pitch): "
        f"{prescribed['V_ave_um_s']:.0f} um/s (N = 40); with the head free to pitch: {ours['V_ave_um_s']:.0f} um/s", "note I")



def formula(name: str, x: float) -> float:
    """K of a Table 4-1 formula (configs/k-formulas/table4-1.yaml) at x (in the formula's units)."""
    from afms_cli.physics.k_formulas import evaluate_form

    formulas = {f["name"]: f for f in yaml.safe_load((CONFIGS / "k-formulas" / "table4-1.yaml").read_text())["formulas"]}
    entry = formulas[name]
    return float(evaluate_form(entry["form"], x, *entry["coefficients"].values()))


def fit_rows() -> None:
    print()
    print("| quantity | published | ours | note |")
    print("| --- | --- | --- | --- |")
    fits = {fit["case"]: fit for fit in api.fitk(CONFIGS / "fsi" / "sec4-2.yaml").result["fits"]}
    in_plane = {fit["case"]: fit for fit in api.fitk(CONFIGS / "fsi" / "sec4-2-in-plane.yaml").result["fits"]}
    headless, sperm = fits["uniform-headless"], fits["sperm-like"]
    row("K of the uniform headless swimmer (Sec 4.6, Fig 4-8; FSI 383.4 um/s)", "3.2 (error < 1 %)",
        f"{headless['K']:.4f} ({headless['solves']} solves, |error| {abs(headless['rel_error']):.1e}; W_y W_z^3/12); "
        f"{in_plane['uniform-headless']['K']:.4f} (W_z W_y^3/12)", "note J")
    row("Table 4-1 at that swimmer (W_z = 40 um, alpha = 0.06)", "K = -204 alpha + 15.32",
        f"{formula('fig4-9-headless-Wz40', 0.06):.3f}, against our fitted {headless['K']:.3f}", "note J")
    row("K of the sperm-like swimmer (Sec 4.7, Fig 4-18; FSI 5537 um/s)", "5.2",
        f"{sperm['K']:.4f} (W_y W_z^3/12); {in_plane['sperm-like']['K']:.4f} (W_z W_y^3/12)", "note J")
    tapered = api.fitk(CONFIGS / "fsi" / "fig4-12.yaml").result["fits"][0]
    row("Effective K at lambda = 0.9 (Fig 4-12)", f"-1.29 lambda + 6.43 = {formula('fig4-12-taper', 0.9):.3f}",
        f"{tapered['K']:.4f} ({(tapered['K'] / formula('fig4-12-taper', 0.9) - 1) * 100:+.1f} %)", "note J")
    row("Direct-K error at lambda = 0.9 (Fig 4-12, K_i = 72 alpha_i - 0.5)", "around 12 % (lambda > 0.2)",
        f"{tapered['direct_K']['rel_error'] * 100:+.1f} % (V = {tapered['direct_K']['V_model_um_s']:.0f} um/s)", "note J")
    row("RFT error at lambda = 0.9 (K_i = 0, Fig 4-12)", "exceeds 90 %",
        f"{tapered['rft']['rel_error'] * 100:+.1f} % (V = {tapered['rft']['V_model_um_s']:.0f} um/s)", "note J")
    beta = 0.1 * 1000 / 10e6 / 1e-6
    row("Table 4-1's beta rows at the Fig 4-3 swimmer (beta = 10 x 1e-6)", "(f, E, mu rows)",
        ", ".join(f"{formula(name, beta):.3f}" for name in ("fig4-13-beta-f", "fig4-13-beta-E", "fig4-13-beta-mu"))
        + f", against our fitted {sperm['K']:.3f}", "note J")
    peg = api.fitk(CONFIGS / "fsi" / "table5-1.yaml").result
    listing = ", ".join(f"{fit['case'][1:]} um: {fit['K']:.3f}" for fit in peg["fits"])
    row("K for Table 5-1's PEG FSI velocities (assumed swimmer)", "not given",
        f"{listing}; one shared K = {peg['shared']['K']:.3f} (rms V error {peg['shared']['rms_rel_error'] * 100:.1f} %)",
        "note J")



def steer_rows() -> None:
    print()
    print("| quantity | published | ours | note |")
    print("| --- | --- | --- | --- |")
    periods = api.steer(CONFIGS / "fig4-20.yaml").table("periods")
    body = np.degrees(np.unwrap(np.radians(periods["body_angle_deg"].to_numpy())))
    heading = periods["heading_deg"].to_numpy()
    row("Fig 4-20: swimmer angle after the wave vector turns 90 -> 60 deg (period 10)", "around 5 deg",
        f"{body[9]:.2f} deg", "note K")
    row("Fig 4-20: swimmer angle after 100 periods at 60 deg (period 110)", "close to 60 deg", f"{body[109]:.2f} deg", "note K")
    row("Fig 4-21: path after the wave vector turns to 150 deg (periods 121-150)", "along the straight line of 60 deg",
        f"heading {heading[120:150].mean():.2f} deg (range {heading[120:150].min():.2f} to {heading[120:150].max():.2f}); "
        f"body {body[149]:.2f} deg at period 150, {body[219]:.2f} deg at 220", "note K")
    magneto = api.steer(CONFIGS / "fig4-22.yaml").table("periods")
    turn = np.degrees(np.unwrap(np.radians(magneto["body_angle_deg"].to_numpy())))
    row("Figs 4-22/4-23: magneto-acoustic turn (2e-11 N m, periods 30-60)", "a turn (figure only)",
        f"body angle {turn[29]:.1f} -> {turn[59]:.1f} deg during the torque, {turn[99]:.1f} deg at period 100; heading "
        f"{magneto['heading_deg'].iloc[99]:.1f} deg at the end", "note K")


if __name__ == "__main__":
    main()
    fit_rows()
    steer_rows()
