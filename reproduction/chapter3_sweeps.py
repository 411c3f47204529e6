"""Chapter 3's numbers from the maps and the optimisation (Sec 3.6-3.8, issue #3) beside ours.

Runs (or reads from runs/) the sweep files configs/fig3-18.yaml ... fig3-27.yaml and
table3-3-optimize.yaml through afms_cli.api.sweep and prints Markdown rows for REPRODUCTION.md.
Run: python reproduction/chapter3_sweeps.py  (or `make reproduce3`).
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))

from afms_cli import api  # noqa: E402
from afms_cli.physics import cantilever  # noqa: E402
from afms_cli.models.beam1d.validity import SLOPE_BOUND  # noqa: E402

CONFIGS = REPO / "configs"
RESONANCES = cantilever.clamped_free_roots(13) ** 2


def sweep(name: str):
    return api.sweep(CONFIGS / f"{name}.yaml")


def row(quantity: str, published: str, ours: str, note: str = "") -> None:
    print(f"| {quantity} | {published} | {ours} | {note} |")


def report(run, kind: str, threshold: float | None = None) -> dict:
    return next(r for r in run.result["reports"] if r["kind"] == kind and (threshold is None or r.get("threshold") == threshold))


def curves(run, line: str, x: str = "groups.Sp"):
    table = run.table("sweep")
    return {key: part.sort_values(x) for key, part in table.groupby(line)}


def main() -> None:
    fig18 = sweep("fig3-18").table("sweep")
    column = fig18.groupby("groups.omega_ns")["V_cs_1e6"].max()
    above = column.to_numpy() >= 2
    bands = int(np.sum(np.diff(above.astype(int)) == 1) + above[0])
    inside = fig18[fig18["max_slope_rad"] <= SLOPE_BOUND]
    row("Fig 3-18: V_cs (x 1e-6) exceeds 2", "in narrow resonance bands", f"in {bands} bands of omega_ns (one per "
        f"resonance r_n^2 <= 1400: {int(np.sum(RESONANCES <= 1400))}), {100 * np.mean(fig18['V_cs_1e6'] >= 2):.2f} % of "
        f"the map; largest {fig18['V_cs_1e6'].max():.0f}, {inside['V_cs_1e6'].max():.1f} where the slope is <= "
        f"{SLOPE_BOUND} rad", "note E")

    fig19 = sweep("fig3-19")
    two, one = report(fig19, "band", 2.0), report(fig19, "band", 1.0)
    at5 = next(b for b in two["bands"] if abs(b["line"] - 5) < 1e-9)
    row("Fig 3-19: omega_ns band with V_cs >= 2 at S_p = 5", "297.5-299.5",
        f"{at5['low']:.2f}-{at5['high']:.2f} (edges interpolated, step 0.02)")
    w = two["widest"]
    row("Fig 3-19: the widest band with V_cs >= 2", "297.5-299.5, at S_p = 5",
        f"{w['low']:.2f}-{w['high']:.2f} at S_p = {w['line']:g}", "note E")
    w1 = one["widest"]
    at6 = next(b for b in one["bands"] if abs(b["line"] - 6) < 1e-9)
    row("Fig 3-19: widest SFB (V_cs >= 1)", "omega_ns 296-301 at S_p = 6 (1.7 %)",
        f"{w1['low']:.2f}-{w1['high']:.2f} at S_p = {w1['line']:g} ({100 * w1['relative_width']:.2f} %); at S_p = 6: "
        f"{at6['low']:.2f}-{at6['high']:.2f} ({100 * at6['relative_width']:.2f} %)", "note E")

    fig20 = curves(sweep("fig3-20"), "groups.omega_ns")
    peaks, valid_peaks, at10 = [], [], []
    for omega, part in fig20.items():
        i = part["V_cs_1e6"].idxmax()
        peaks.append((omega, part.loc[i, "groups.Sp"], part.loc[i, "V_cs_1e6"], part.loc[i, "max_slope_rad"]))
        valid = part[part["max_slope_rad"] <= SLOPE_BOUND]
        j = valid["V_cs_1e6"].idxmax()
        valid_peaks.append((omega, valid.loc[j, "groups.Sp"], valid.loc[j, "V_cs_1e6"]))
        at10.append(float(np.interp(10.0, part["groups.Sp"], part["V_cs_1e6"])))
    row("Fig 3-20: S_p of the V_cs peak at omega_ns = r_4^2, r_8^2, r_12^2", "grows with the order",
        ", ".join(f"{sp:.2f}" for _, sp, _, _ in peaks) + " (slope " + ", ".join(f"{s:.0f}" for *_, s in peaks)
        + " rad); largest V_cs with slope <= 0.25 rad at S_p = " + ", ".join(f"{sp:.2f}" for _, sp, _ in valid_peaks),
        "note E")
    row("Fig 3-20: peak V_cs (x 1e-6) with the order", "first grows, then falls",
        ", ".join(f"{v:.0f}" for _, _, v, _ in peaks), "note E")
    row("Fig 3-20: V_cs for S_p > 10", "almost vanishes", "at S_p = 10: " + ", ".join(
        f"{v:.3g} ({100 * v / p[2]:.1f} % of the peak)" for v, p in zip(at10, peaks)), "note E")

    fig21 = curves(sweep("fig3-21"), "groups.omega_ns")
    massless, small = fig21[0.0], fig21[1.0]
    row("Fig 3-21: massless V_cs (x 1e-6) at S_p = 20", "saturates at 0.014",
        f"{massless['V_cs_1e6'].iloc[-1]:.4f} (sweep, block route; {massless['V_cs_1e6'].iloc[-200]:.4f} at S_p = "
        f"{massless['groups.Sp'].iloc[-200]:.0f})")
    off = fig21[91.2996]["V_cs_1e6"].max()
    row("Fig 3-21: non-resonant peak against resonant peaks", "thousands of times less",
        f"{off:.4f}: {min(p[2] for p in peaks) / off:.0f}-{max(p[2] for p in peaks) / off:.0f} times less than "
        f"Fig 3-20's peaks, {min(v for *_, v in valid_peaks) / off:.0f} times less than its peaks within the linear beam")
    keep = massless["groups.Sp"].to_numpy() >= 2
    gap = np.max(np.abs(small["V_cs_1e6"].to_numpy()[keep] - massless["V_cs_1e6"].to_numpy()[keep])
                 / massless["V_cs_1e6"].to_numpy()[keep])
    row("Fig 3-21: small mass (omega_ns = 1) against massless, S_p >= 2", "acceptable error", f"{gap:.1e}")

    fig22 = sweep("fig3-22").table("sweep")
    def zone(table, r2):
        """S_p extent of V_cs >= 2 within 2 % of the resonance omega_ns = r2."""
        near = table[np.abs(table["groups.omega_ns"] - r2) <= 0.02 * r2]
        best = near.groupby("groups.Sp")["V_cs_1e6"].max()
        hot = best[best >= 2].index
        return (hot.min(), hot.max()) if len(hot) else (None, None)

    shifts = []
    for n in (4, 8, 12):
        (a0, a1), (b0, b1) = zone(fig18, RESONANCES[n - 1]), zone(fig22, RESONANCES[n - 1])
        shifts.append(f"n = {n}: S_p {a0:.2f}-{a1:.2f} -> {b0:.2f}-{b1:.2f}")
    row("Fig 3-22: zone with V_cs > 2 at a resonance, gamma = 0 -> 0.01", "moves to lower S_p, more for higher orders",
        "; ".join(shifts))

    def sfb_length(table, sp):
        line = table[np.isclose(table["groups.Sp"], sp)]
        return float(np.sum(line["V_cs_1e6"] >= 1))  # omega_ns step 1

    row("Fig 3-22: SFB (V_cs >= 1) at S_p = 2, total omega_ns width in 0-1400", "significantly wider with gamma = 0.01",
        f"{sfb_length(fig18, 2.0):.0f} (gamma = 0) -> {sfb_length(fig22, 2.0):.0f} (gamma = 0.01)")

    fig23 = sweep("fig3-23").table("sweep")
    best = fig23.groupby("groups.gamma")["V_cs_1e6"].max()
    above = best[best >= 1]
    shown = (1e-4, 1e-3, 1e-2, 0.03, 0.05, 0.1)
    row("Fig 3-23: gamma giving V_cs > 1 in resonance zones at S_p = 2", "0.001-0.01 (V_cs < 1 without damping, "
        "and for gamma > 0.05)", f"gamma <= {above.index.max():.2g}; largest V_cs over omega_ns at gamma = "
        + ", ".join(f"{g:g}" for g in shown) + ": " + ", ".join(
            f"{float(np.interp(np.log(g), np.log(best.index), best.to_numpy())):.3g}" for g in shown), "note E")

    for name, gamma, published in (("fig3-24", 0.001, "1/3-1/4"), ("fig3-25", 0.01, "1/30-1/40")):
        damped = curves(sweep(name), "groups.omega_ns")
        monotone = all(np.all(np.diff(part["V_cs_1e6"].to_numpy()) <= 1e-12) for part in damped.values())
        maxima = [part["V_cs_1e6"].max() for part in damped.values()]
        row(f"Fig {name[3:]}: V_cs against S_p at resonance, gamma = {gamma}", "no extremum; largest at the smallest S_p",
            f"{'monotonically decreasing' if monotone else 'not monotonic'} from S_p = 0; maxima "
            + ", ".join(f"{m:.2f}" for m in maxima))
        row(f"Fig {name[3:]}: its maxima over Fig 3-20's peaks", published,
            ", ".join(f"1/{p[2] / m:.0f}" for p, m in zip(peaks, maxima)), "note E")

    fig26 = report(sweep("fig3-26"), "maximum")
    fit, spread = fig26["fit"], [s["spread"] for s in fig26["spread"]]
    row("Fig 3-26: slope of max V_cs against gamma (log-log), n = 2-12", "-1",
        f"{fit['slope']:.3f} +- {fit['slope_stderr']:.3f} ({fit['points']} maxima)")
    row("Fig 3-26: spread of the maxima across orders at each gamma", "around 10 %",
        f"(max - min) / mean {100 * min(spread):.1f}-{100 * max(spread):.1f} %, i.e. +-{50 * min(spread):.1f}-"
        f"{50 * max(spread):.1f} % about the mean", "note E")

    fig27 = curves(sweep("fig3-27"), "groups.gamma")
    at = [2.0, 10.0, 20.0]

    def profile(gamma):
        part = fig27[gamma]
        i = part["V_cs_1e6"].idxmax()
        values = ", ".join(f"{float(np.interp(sp, part['groups.Sp'], part['V_cs_1e6'])):.4f}" for sp in at)
        return f"gamma = {gamma:g}: {values}; peak {part.loc[i, 'V_cs_1e6']:.4f} at S_p = {part.loc[i, 'groups.Sp']:.1f}"

    row("Fig 3-27: V_cs off resonance (omega_ns = 801.91) at S_p = 2, 10, 20, and its peak",
        "gamma = 0.1 remarkably larger for all S_p; the other gamma nearly the same",
        "; ".join(profile(g) for g in (0.0, 0.001, 0.01, 0.1)), "note G")

    optimum_run = sweep("table3-3-optimize")
    optimum = optimum_run.result["optimum"]
    p, point = optimum["parameters"], optimum["point"]
    thesis = api.beam1d(CONFIGS / "table3-3-optimized.yaml").result
    row("Table 3-3: optimised parameters (E, d_s/L, L, rho_s, f)", "57.9 MPa, 0.093, 399 um, 1865 kg/m^3, 2.93 MHz",
        f"{p['material.youngs_modulus'] / 1e6:.1f} MPa, {p['flagellum.diameter_ratio']:.3f}, "
        f"{p['flagellum.length'] * 1e6:.0f} um, {p['material.density']:.0f} kg/m^3, {point['f_at_max_Hz'] / 1e6:.3f} MHz",
        "note F")
    row("Table 3-3: optimised terminal velocity", "740.9 um/s",
        f"{optimum['value']:.1f} um/s (the thesis's optimum gives {thesis['v_max_um_s']:.1f} um/s in our model); "
        f"{optimum['evaluations']} evaluations, {optimum['generations']} generations ({optimum['message']})", "note F")
    row("Table 3-3: resonance order at the optimum", "about the 14th",
        f"omega_ns = {point['omega_ns']:.0f}, mode {int(np.searchsorted(cantilever.clamped_free_roots(60) ** 2, point['omega_ns'] * 0.999)) + 1}",
        "note F")


if __name__ == "__main__":
    main()
