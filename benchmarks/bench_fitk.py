"""Benchmark: one K fit per FSI case (issue #5's goal: under 10 s per case on this machine).

For each FSI case the thesis gives in text (Sec 4.2's uniform headless and sperm-like swimmers, one
Table 5-1 PEG amplitude), the K search of `afms fitk` (bracket from K_start, then brentq, to
|V_CRFT / V_FSI - 1| < 1e-4, the head amplitude re-solved at every K) is timed in this process, with the
bar2d solves and integrations it used. Each case is run REPEATS times (the median and range are
printed); joblib is not used, so the figures are per case on one core. The thesis: "several seconds" per
V_CRFT and "several minutes" to find K by sweeping.
Run: python benchmarks/bench_fitk.py
"""

from __future__ import annotations

import statistics
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _machine import machine  # noqa: E402

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))

from afms_cli.workflows.fitk.load import load_fit  # noqa: E402
from afms_cli.workflows.fitk.rows import fit_row  # noqa: E402

REPEATS = 3
CASES = (("configs/fsi/sec4-2.yaml", "uniform-headless"), ("configs/fsi/sec4-2.yaml", "sperm-like"),
         ("configs/fsi/table5-1.yaml", "A26"))


def main() -> None:
    print(machine())
    print(f"{'fit file':28s} {'case':17s} {'K':>9s} {'rel V error':>12s} {'solves':>6s} {'integr.':>7s} "
          f"{'median s':>9s} {'range s':>13s}")
    for path, label in CASES:
        loaded = load_fit(REPO / path)
        row = next(r for r in loaded.rows if r.label == label)
        fit = loaded.spec.fit.model_dump(mode="json", exclude={"K_formula"}) | {"mode": "per_case"}
        times, answer = [], None
        for _ in range(REPEATS):
            started = time.perf_counter()
            answer = fit_row(row.label, row.case_json, row.V_fsi, row.window, fit, loaded.K_start, None, None, None)
            times.append(time.perf_counter() - started)
        print(f"{path:28s} {label:17s} {answer['K']:9.5f} {answer['rel_error']:12.2e} {answer['solves']:6d} "
              f"{answer['integrations']:7d} {statistics.median(times):9.2f} {min(times):6.2f}-{max(times):.2f}")


if __name__ == "__main__":
    main()
