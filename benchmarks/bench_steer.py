"""Benchmark: the 220-period acoustic manoeuvre of Fig 4-20 at N = 20 (issue #6's goal: 1 s; a
straightforward implementation takes about 2.5 s).

Times solvers.steer.solve on configs/fig4-20.yaml (the integration, the per-sample outputs and the
frames; no plots, no run store), median of REPEATS, at the file's rtol (1e-5) and at the bar2d default
1e-6 and a looser 1e-4, with the body angle after the first turn (period 10), after the hold (period 110)
and at the end, so that the accuracy each tolerance buys is visible.
Run: python benchmarks/bench_steer.py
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

from afms_cli.workflows.steer.dynamics import solve  # noqa: E402
from afms_cli.workflows.steer.run import load_steer  # noqa: E402

REPEATS = 3


def main() -> None:
    print(machine())
    loaded = load_steer(REPO / "configs" / "fig4-20.yaml")
    print(f"Fig 4-20: {loaded.spec.periods} periods, N = {loaded.swimmer.numerics.bars}, LSODA")
    for rtol in (1e-6, loaded.swimmer.numerics.rtol, 1e-4):
        swimmer = loaded.swimmer.model_copy(update={"numerics": loaded.swimmer.numerics.model_copy(update={"rtol": rtol})})
        times = []
        for _ in range(REPEATS):
            started = time.perf_counter()
            result = solve(loaded.spec, swimmer)
            times.append(time.perf_counter() - started)
        body = result.tables["periods"]["body_angle_deg"]
        print(f"  rtol {rtol:.0e}: {statistics.median(times):.2f} s (median of {REPEATS}; {min(times):.2f}-{max(times):.2f}), "
              f"nfev {result.summary['nfev']}, njev {result.summary['njev']}; body angle at periods 10, 110, 220: "
              f"{body[9]:.2f}, {body[109]:.2f}, {body[219]:.2f} deg")


if __name__ == "__main__":
    main()
