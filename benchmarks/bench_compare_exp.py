"""Benchmark: afms compare-exp's parts (issue #7) -- the WLF master-curve fit, and model predictions.

Times, median of REPEATS: the WLF fit of the synthetic Phrozen DMA table (130 points, 10 temperatures) at
degrees 4 and 7 with the evaluations it takes; one beam1d and one bar2d prediction (workflows.compare_exp.predict,
the Table 5-1 swimmers at 26 um, bar2d with its head force solved for the amplitude); and whole cold runs
(no run store hit) of configs/fig3-30.yaml (10 predictions + 62 curve points, beam1d: always in-process) and
configs/chapter5-L1.yaml (5 bar2d predictions with their head forces solved) at 1 and 2 workers.
Run: python benchmarks/bench_compare_exp.py
"""

from __future__ import annotations

import statistics
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _machine import machine  # noqa: E402

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))

from afms_cli import api  # noqa: E402
from afms_cli.workflows.compare_exp.load import load_compare  # noqa: E402
from afms_cli.workflows.compare_exp.experiments import read_dma  # noqa: E402
from afms_cli.workflows.compare_exp.predict import predict  # noqa: E402
from afms_cli.workflows.compare_exp.wlf import fit_master_curves  # noqa: E402

REPEATS = 3
CONFIGS = REPO / "configs"


def timed(function, repeats: int = REPEATS):
    times, value = [], None
    for _ in range(repeats):
        started = time.perf_counter()
        value = function()
        times.append(time.perf_counter() - started)
    return statistics.median(times), min(times), max(times), value


def main() -> None:
    print(machine())
    dma = read_dma(CONFIGS / "materials" / "phrozen-synthetic-dma.csv")
    for degree in (4, 7):
        median, low, high, fit = timed(lambda: fit_master_curves(dma.temperature_C, dma.frequency_Hz,
                                                                 dma.storage_modulus_Pa, dma.tan_delta, degree=degree))
        print(f"WLF fit, {dma.temperature_C.size} points, degree {degree}: {1e3 * median:.0f} ms (median of {REPEATS}; "
              f"{1e3 * low:.0f}-{1e3 * high:.0f}), joint-fit nfev {fit.nfev}; C1 = {fit.C1:.2f}, C2 = {fit.C2:.1f}")
    loaded = load_compare(CONFIGS / "table5-1.yaml", run_fits=False)
    for command in ("beam1d", "bar2d"):
        task = next(t for t in loaded.tasks if t.kind == "row" and loaded.models[t.model].command == command
                    and abs(t.amplitude - 26e-6) < 1e-9)
        median, low, high, answer = timed(lambda: predict(command, task.case_json))
        print(f"one {command} prediction at 26 um{' (K = 3, the fit file K_start)' if command == 'bar2d' else ''}: {median:.3f} s (median of {REPEATS}; {low:.3f}-{high:.3f}), "
              f"V = {answer['V_um_s']:.1f} um/s")
    for name in ("fig3-30", "chapter5-L1"):
        for jobs in (1, 2):
            def cold():
                with tempfile.TemporaryDirectory() as runs:
                    run = api.compare_exp(CONFIGS / f"{name}.yaml", runs_root=runs, jobs=jobs)
                    curves = len(run.table("curves")) if (run.run_dir / "curves.parquet").is_file() else 0
                    return len(run.table("predictions")), curves
            median, low, high, (rows, curve_points) = timed(cold)
            print(f"{name}.yaml cold, {jobs} worker(s): {median:.2f} s (median of {REPEATS}; {low:.2f}-{high:.2f}), "
                  f"{rows} predictions + {curve_points} curve points, plots included")


if __name__ == "__main__":
    main()
