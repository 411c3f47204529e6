"""Benchmark: 25 periods of the Sec 4.5 swimmer at N = 20 (issue #4's goal: 0.3 s or less at a tolerance
that gives V_ave to 0.1 %), the function and Jacobian evaluations, and how the cost grows with N.

For each integrator (LSODA through scipy.integrate.odeint, solve_ivp's BDF and Radau) it finds the
loosest rtol (1e-3, 1e-4, ...) whose V_ave is within 0.1 % of a tight reference (LSODA, rtol 1e-10), then
times the integration (the median of 5 runs, the F_a of Sec 4.5 given, no amplitude solve). The stiffer
Sec 4.2 uniform headless swimmer (eta = 10 Pa s against 1730) is measured the same way.
Run: python benchmarks/bench_bar2d.py
"""

from __future__ import annotations

import copy
import statistics
import sys
import time
from pathlib import Path

import yaml

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _machine import machine  # noqa: E402

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))

from afms_cli.models.bar2d.case import Bar2DCase  # noqa: E402
from afms_cli.models.bar2d.integrate import integrate  # noqa: E402
from afms_cli.models.bar2d.measure import measure  # noqa: E402
from afms_cli.models.bar2d.model import build_model  # noqa: E402
from afms_cli.models.bar2d.solve import solve_point  # noqa: E402

TOLERANCES = (1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8)
REPEATS = 5


def swimmer(name: str) -> dict:
    raw = yaml.safe_load((REPO / "configs" / f"{name}.yaml").read_text())
    raw.pop("series", None)
    raw["actuation"].pop("target_y0a", None)
    return raw


SEC45 = swimmer("sec4-5")  # F_a = 344 uN as the thesis gives it
SEC42 = swimmer("fig4-2")
SEC42["actuation"]["force_y"] = {"amplitude": "3.552 uN", "phase": "0 deg"}  # y0a = 20 um in our model


def case(raw: dict, **numerics) -> Bar2DCase:
    raw = copy.deepcopy(raw)
    raw["numerics"] = {**raw.get("numerics", {}), "periods": 25, "velocity_periods": 5, **numerics}
    return Bar2DCase.model_validate(raw)


def solve(raw: dict, **numerics):
    c = case(raw, **numerics)
    model = build_model(c)
    start = time.perf_counter()
    run = integrate(model, c)
    elapsed = time.perf_counter() - start
    return elapsed, measure(model, c, run).V_ave * 1e6, run


def timed(raw: dict, **numerics):
    times, last = [], None
    for _ in range(REPEATS):
        elapsed, V, run = solve(raw, **numerics)
        times.append(elapsed)
        last = (V, run)
    return statistics.median(times), last[0], last[1]


def study(label: str, raw: dict, bars: int = 20) -> float:
    _, reference, _ = solve(raw, bars=bars, rtol=1e-10)
    print(f"{label}, N = {bars}, 25 periods: reference V_ave {reference:.4f} um/s (LSODA, rtol 1e-10)")
    chosen = None
    for method in ("LSODA", "BDF", "Radau"):
        for rtol in TOLERANCES:
            _, V, _ = solve(raw, bars=bars, rtol=rtol, method=method)
            if abs(V / reference - 1) <= 1e-3:
                seconds, V, run = timed(raw, bars=bars, rtol=rtol, method=method)
                print(f"  {method:5s}: loosest rtol with V_ave to 0.1 %: {rtol:.0e}; {seconds:.3f} s (median of "
                      f"{REPEATS}), V_ave {V:.4f} ({(V / reference - 1) * 100:+.3f} %), nfev {run.nfev}, njev {run.njev}"
                      + (f", nlu {run.nlu}" if method != "LSODA" else ""))
                if method == "LSODA":
                    chosen = rtol
                break
    return chosen


def scaling(label: str, raw: dict, rtol: float) -> None:
    print(f"{label}: cost against N (LSODA, rtol {rtol:.0e}, 25 periods):")
    for bars in (10, 20, 40, 80):
        seconds, V, run = timed(raw, bars=bars, rtol=rtol)
        print(f"  N = {bars:2d}: {seconds:.3f} s, nfev {run.nfev}, njev {run.njev}, "
              f"{seconds / run.nfev * 1e6:.0f} us per evaluation, V_ave {V:.3f} um/s")


def main() -> None:
    print(f"machine: {machine()}")
    rtol45 = study("Sec 4.5 swimmer (F_a = 344 uN, f = 4600 Hz, eta = 1730 Pa s)", SEC45)
    scaling("Sec 4.5 swimmer", SEC45, rtol45)
    rtol42 = study("Sec 4.2 uniform headless (F_a = 3.552 uN, f = 1000 Hz, eta = 10 Pa s)", SEC42)
    scaling("Sec 4.2 uniform headless", SEC42, rtol42)
    c = case(SEC45, bars=20)
    start = time.perf_counter()
    result = solve_point(c)
    print(f"whole solve_point of the Sec 4.5 swimmer (default rtol {c.numerics.rtol:.0e}, tables and measures): "
          f"{time.perf_counter() - start:.3f} s, V_ave {result.summary['V_ave_um_s']:.3f} um/s")


if __name__ == "__main__":
    main()
