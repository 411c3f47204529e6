"""Chapter 3's published numbers beside ours, as Markdown rows for REPRODUCTION.md.

Runs (or reads from runs/) the case files of configs/ through afms_cli.api, and evaluates the
evidence for the Table 3-3 discrepancy: Eq 3.37 as printed, in double precision, for several mode
counts. Run: python reproduction/chapter3.py  (or `make reproduce3`).
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))

from afms_cli import api  # noqa: E402
from afms_cli.inputs.expand import load_case
from afms_cli.models.beam1d.case import Beam1DCase
from afms_cli.physics import cantilever, propulsion, uniform  # noqa: E402
from afms_cli.physics.acoustics import pressure_from_intensity  # noqa: E402
from afms_cli.models.beam1d.problem import ModalBasis, build_problem  # noqa: E402
from afms_cli.models.beam1d.response import response  # noqa: E402

CONFIGS = REPO / "configs"


def run(name: str, command: str = "beam1d"):
    return getattr(api, command)(CONFIGS / f"{name}.yaml")


def row(quantity: str, published: str, ours: str, note: str = "") -> None:
    print(f"| {quantity} | {published} | {ours} | {note} |")


def points(result, series=None):
    rows = [p for p in result.result["points"] if series is None or p["series"] == series]
    return np.array([p["scan_value"] for p in rows], float), rows


def band_edges(x, values, threshold):
    above = values >= threshold
    changes = np.flatnonzero(np.diff(above.astype(int)))
    return x[changes[0] + 1], x[changes[-1]]


def printed_mode_velocity(case_name: str, frequency: float, n_modes: int, quadrature: int) -> float:
    """v (um/s) at one frequency with Eq 3.37 evaluated as printed in float64 (the hazard of NOTES.md)."""
    case = load_case(CONFIGS / f"{case_name}.yaml", Beam1DCase).points[0].case
    problem = build_problem(case, quadrature)
    r = cantilever.clamped_free_roots(n_modes)
    rc, X = r[:, None], problem.X[None, :]
    sigma = (np.sin(rc) - np.sinh(rc)) / (np.cosh(rc) + np.cos(rc))
    Phi = np.cosh(rc * X) - np.cos(rc * X) + sigma * (np.sinh(rc * X) - np.sin(rc * X))
    dPhi = rc * (np.sinh(rc * X) + np.sin(rc * X) + sigma * (np.cosh(rc * X) - np.cos(rc * X)))
    f = np.array([frequency])
    ratio = f / problem.f_ref
    xi0a, theta = problem.drive.amplitudes(f, problem.length)
    sperm4 = 2 * np.pi * problem.Z_root * ratio / problem.J_root
    resonance2 = 4 * np.pi**2 * problem.H_root * ratio**2 / problem.J_root
    w = problem.weights
    gamma = problem.gamma(f)
    a = uniform.modal_coefficients(sperm4, resonance2, gamma, xi0a, theta, r, Phi @ w, Phi @ (w * problem.X))
    xi, dxi = uniform.modal_profile(a, xi0a, theta, problem.X, Phi, dPhi)
    kernel = propulsion.mean_thrust_kernel(2j * np.pi * xi, dxi)
    thrust = propulsion.mean_thrust(kernel, problem.c_par, problem.c_perp, w, problem.length, f)
    return float(thrust[0] / problem.axial_drag * 1e6)


def grid_fwhm(case_name: str, points_in_band: int) -> tuple[float, float]:
    """(grid step, FWHM of the grid's highest peak from interpolated half-maximum crossings), Hz."""
    case = load_case(CONFIGS / f"{case_name}.yaml", Beam1DCase).points[0].case
    problem = build_problem(case, 200)
    basis = ModalBasis.build(problem, 40)
    f = np.linspace(case.actuation.band.start, case.actuation.band.stop, points_in_band)
    v = response(problem, "modal", basis, f)["velocity"]
    i = int(np.argmax(v))
    half = v[i] / 2
    left, right = i, i
    while left > 0 and v[left] >= half:
        left -= 1
    while right < f.size - 1 and v[right] >= half:
        right += 1
    f_left = np.interp(half, [v[left], v[left + 1]], [f[left], f[left + 1]])
    f_right = np.interp(half, [v[right], v[right - 1]], [f[right], f[right - 1]])
    return f[1] - f[0], f_right - f_left


def main() -> None:
    print("| Quantity | Published | Ours | Note |")
    print("| --- | --- | --- | --- |")
    p = pressure_from_intensity(np.array([0.125e4, 3e4]), 1000.0, 1500.0)
    row("Sec 3.2: pressure for I = 0.125-3 W/cm^2 (Eq 3.1)", "60-300 kPa", f"{p[0] / 1e3:.1f}-{p[1] / 1e3:.1f} kPa")
    head = run("table3-1", "head").result
    row("Sec 3.2: K_u against 1/(2 pi rho0 c0)", "same order", f"0.419 vs {head['K_u_particle_m_per_Pa_s'] * 1e6:.3f} "
        f"um/(Pa s) (y0a / A_acou = {head['y0a_over_A_acou']:.2f})")

    initial = run("table3-3-initial").result
    peaks = initial["peaks"]
    row("Table 3-3 initial: resonances in 1-3 MHz", "three", f"{len(peaks)}: " + ", ".join(
        f"{q['f_Hz'] / 1e6:.4f} MHz (mode {q['mode']})" for q in peaks))
    second = peaks[1]
    row("Table 3-3 initial: f of the largest v", "1.94 MHz (the second resonance)",
        f"{second['f_Hz'] / 1e6:.4f} MHz is the second; the largest is the third, {initial['f_at_max_Hz'] / 1e6:.4f} MHz",
        "peaks differ by 3.6 %, see note A")
    row("Table 3-3 initial: v at 1.94 MHz", "74.19 um/s", f"{second['v_um_s']:.2f} um/s "
        f"(max {initial['v_max_um_s']:.2f})", "note A")

    optimized = run("table3-3-optimized").result
    top = max(optimized["peaks"], key=lambda q: q["v_um_s"])
    row("Table 3-3 optimized: f of the largest v", "2.93 MHz", f"{top['f_Hz'] / 1e6:.4f} MHz")
    row("Table 3-3 optimized: mode of that resonance", "about the 14th", f"{top['mode']}")
    row("Table 3-3 optimized: largest v", "740.9 um/s", f"{top['v_um_s']:.1f} um/s", "note A")
    row("Fig 3-15: FWHM of the highest peak (gamma = 0)", "0.011 MHz (0.4 %)",
        f"{top['fwhm_Hz'] / 1e3:.2f} kHz ({top['fwhm_Hz'] / top['f_Hz'] * 100:.2f} %)", "note B")
    damped = run("fig3-16").result
    top16 = max(damped["peaks"], key=lambda q: q["v_um_s"])
    mode14 = next(q for q in damped["peaks"] if q["mode"] == 14)
    row("Fig 3-16: FWHM of the 14th-mode peak (gamma = 0.01)", "0.036 MHz (1.2 %)",
        f"{mode14['fwhm_Hz'] / 1e3:.2f} kHz ({mode14['fwhm_Hz'] / mode14['f_Hz'] * 100:.2f} %)", "note B")
    row("Fig 3-16: peak velocity (gamma = 0.01)", "120 um/s",
        f"{top16['v_um_s']:.1f} um/s (mode {top16['mode']}, {top16['f_Hz'] / 1e6:.4f} MHz); 14th mode "
        f"{mode14['v_um_s']:.1f} um/s", "note A")

    row("Sec 3.7: L for xi0a / theta0a = 1 (Table 3-1, phi_i = 90)", "115 um", f"{0.419e-6 / 0.00363 * 1e6:.1f} um")
    example = run("sec3-7-example").result
    v_example = 115e-6 * 3e6 * 1e-6 / example["c_bar"] * 1e6
    row("Sec 3.7: v for V_cs = 1 (x 1e-6), d = 10 um, L = 115 um, f = 3 MHz", "about 54 um/s",
        f"{v_example:.1f} um/s (c_bar = {example['c_bar']:.3f}, Eq 3.33)")

    sfb = run("sec3-7-sfb")
    x, rows = points(sfb, "S_p = 5")
    low, high = band_edges(x, np.array([q["V_cs_1e6"] for q in rows]), 2.0)
    row("Fig 3-19: omega_ns band with V_cs >= 2 at S_p = 5", "297.5-299.5", f"{low:.2f}-{high:.2f}", "grid step 0.02")
    x, rows = points(sfb, "S_p = 6")
    low, high = band_edges(x, np.array([q["V_cs_1e6"] for q in rows]), 1.0)
    row("Fig 3-19: widest SFB (V_cs >= 1), at S_p = 6", "omega_ns 296-301 (1.7 %)",
        f"{low:.2f}-{high:.2f} ({(high - low) / 298.56 * 100:.2f} %)", "thesis edges read from a contour map")
    r = cantilever.clamped_free_roots(12)
    row("Sec 3.7: resonant omega_ns = r_n^2, n = 8, 12", "555.17, 1305.3", f"{r[7] ** 2:.2f}, {r[11] ** 2:.1f}")
    row("Fig 3-21: non-resonant omega_ns = (r_3^2 + r_4^2)/2", "about 100", f"{(r[2] ** 2 + r[3] ** 2) / 2:.2f}")
    row("Fig 3-27: omega_ns = (r_9^2 + r_10^2)/2", "801.91", f"{(r[8] ** 2 + r[9] ** 2) / 2:.2f}")
    massless = run("sec3-7-massless")
    x, rows = points(massless, "omega_ns = 0 (massless)")
    row("Fig 3-21: massless V_cs (x 1e-6) saturates at", "0.014", f"{rows[-1]['V_cs_1e6']:.4f} at S_p = {x[-1]:.0f}")
    x1, rows1 = points(massless, "omega_ns = 1")
    gaps = np.array([abs(a["V_cs"] - b["V_cs"]) / abs(b["V_cs"]) for a, b in zip(rows1, rows)])
    row("Fig 3-21: small mass (omega_ns = 1) against massless", "acceptable error",
        f"{gaps[x1 >= 2].max():.1e} for S_p >= 2; {gaps.max():.2f} at S_p = {x1[np.argmax(gaps)]:.2f}",
        "the mass matters where omega_ns^2 is not small against S_p^4")

    fig28 = run("fig3-28")
    by_series = {s: points(fig28, s)[1] for s in dict.fromkeys(q["series"] for q in fig28.result["points"])}
    small, averaged, closed = (by_series["rho_s = 1 kg/m^3"], by_series["rho_s = 1 kg/m^3, averaged drag"],
                               by_series["massless, Appendix A"])
    local_gap = max(abs(a["v_um_s"] - c["v_um_s"]) / c["v_um_s"] for a, c in zip(small, closed))
    route_gap = max(abs(a["v_um_s"] - c["v_um_s"]) / c["v_um_s"] for a, c in zip(averaged, closed))
    row("Fig 3-28: small mass (rho_s = 1) against Appendix A", "less than 5 %", f"{local_gap * 100:.2f} %",
        f"same drag assumption: {route_gap:.1e} (note C)")
    fig29 = run("fig3-29")
    by29 = {s: points(fig29, s)[1] for s in dict.fromkeys(q["series"] for q in fig29.result["points"])}
    gap29 = max(abs(a["v_um_s"] - c["v_um_s"]) / c["v_um_s"]
                for a, c in zip(by29["rho_s = 1 kg/m^3"], by29["massless, Appendix A"]))
    v29 = [q["v_um_s"] for q in by29["rho_s = 1200 kg/m^3"]]
    row("Fig 3-29: small mass against Appendix A over lambda", "less than 5 %", f"{gap29 * 100:.2f} %")
    row("Fig 3-29: v increases with lambda", "yes", "yes" if np.all(np.diff(v29) > 0) else "no")

    fig30 = run("fig3-30-model")
    experiments = {12: 220.0, 19: 380.0, 26: 620.0, 33: 930.0, 40: 1200.0}  # Table 5-1, right column
    for label in ("lambda = 0.9", "lambda = 0 (uniform)"):
        x, rows = points(fig30, label)
        cells = []
        for amplitude, measured in experiments.items():
            v = rows[int(np.argmin(np.abs(x - amplitude * 1e-6)))]["v_um_s"]
            cells.append(f"{v:.0f} ({(v - measured) / measured * 100:+.0f} %)")
        row(f"Fig 3-30 / Table 5-1: v at y0a = 12, 19, 26, 33, 40 um, {label}",
            "experiments 220, 380, 620, 930, 1200 um/s", ", ".join(cells),
            "'adequately match'" if label.startswith("lambda = 0.9") else "'very poor agreement'")

    fig32 = run("fig3-32")
    x, rows = points(fig32, "L = 200 um")
    v = np.array([q["v_um_s"] for q in rows])
    drop_low = 1 - v[np.argmin(np.abs(x - 0.1))] / v[0]
    drop_high = 1 - v[-1] / v[np.argmin(np.abs(x - 0.1))]
    row("Fig 3-32: v declines rapidly only for gamma > 0.1", "yes",
        f"-{drop_low * 100:.0f} % from gamma = 0.001 to 0.1, -{drop_high * 100:.0f} % from 0.1 to 10 (L = 200 um)")
    fig33 = run("fig3-33")
    final = {s: points(fig33, s)[1][-1]["v_um_s"] for s in dict.fromkeys(q["series"] for q in fig33.result["points"])}
    row("Fig 3-33: v decreases with Lambda (at lambda = 0.95)", "yes",
        ", ".join(f"{s}: {v:.0f}" for s, v in final.items()))

    print()
    print("Evidence for note A: v (um/s) with Eq 3.37 evaluated as printed in float64, against ours.")
    print()
    targets = (("table3-3-initial", second["f_Hz"]), ("table3-3-optimized", top["f_Hz"]),
               ("fig3-16", mode14["f_Hz"]))
    print("| modes | initial, 1.9398 MHz (thesis 74.19) | optimized, 2.9393 MHz (thesis 740.9) | "
          "gamma = 0.01, 2.9393 MHz (thesis 120) |")
    print("| --- | --- | --- | --- |")
    for n_modes in (8, 12, 14, 16, 18, 20, 25, 30):
        cells = []
        for name, frequency in targets:
            values = [printed_mode_velocity(name, frequency, n_modes, q) for q in (4 * n_modes + 40, 400)]
            cells.append(" / ".join(f"{v:.4g}" for v in values))
        print(f"| {n_modes} | " + " | ".join(cells) + " |")
    print(f"| ours (stable modes, any count) | {second['v_um_s']:.2f} | {top['v_um_s']:.2f} | {mode14['v_um_s']:.2f} |")
    print()
    print("(each cell: with 4 n + 40 / 400 Gauss-Legendre points; the printed form depends on both)")
    print()
    print("Evidence for note B: the FWHM of the optimized swimmer's highest peak read off a frequency grid")
    print("(linear interpolation of the half-maximum crossings), against the located value.")
    print()
    print("| grid points in 1-3 MHz | step | FWHM read off the grid |")
    print("| --- | --- | --- |")
    for points_in_band in (101, 201, 401, 2001, 20001):
        step, width = grid_fwhm("table3-3-optimized", points_in_band)
        print(f"| {points_in_band} | {step / 1e3:.1f} kHz | {width / 1e3:.2f} kHz |")
    print(f"| located (afms) | - | {top['fwhm_Hz'] / 1e3:.2f} kHz |")


if __name__ == "__main__":
    main()
