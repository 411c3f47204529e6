"""Chapter 4's published numbers (Sec 4.2, 4.5, 4.6) beside ours, as Markdown rows for REPRODUCTION.md.

Runs (or reads from runs/) the Chapter 4 case files through afms_cli.api, and the variants that explain
the differences: the second-moment convention, the head's rotational drag, a prescribed head heave
against beam1d, and the K each convention needs for the FSI's 383.4 um/s (scipy brentq on V(K)).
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


if __name__ == "__main__":
    main()
