"""Benchmark: Fig 4-9 with afms's own FSI from a cold run store (issue #18's goal: at most 15 minutes on 2 cores).

Runs `afms fitk configs/fsi2d/fig4-9.yaml` (ten 2D FSI runs, both W_z, five alphas each, then CRFT's K for
each and the two regressions) into a fresh temporary run store with the given worker counts, and prints the
wall time, the FSI part and the CRFT fits' part. From the measured wall time of each FSI run it then
predicts how the FSI part scales on n workers: the runs are independent, so a longest-first schedule of
their measured times over n workers (plus the measured fit time divided by min(n, rows)) bounds the wall time
(the cluster's own overheads not included).
Run: python benchmarks/bench_k_studies.py [--workers 2 1] [--study fig4-9]   (about 5 min per worker count of 2)
"""

from __future__ import annotations

import argparse
import heapq
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _machine import machine  # noqa: E402

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))

from afms_cli import api  # noqa: E402


def longest_first(seconds: list[float], workers: int) -> float:
    """The makespan of independent jobs of the given durations on `workers` (LPT: longest job first)."""
    loads = [0.0] * workers
    for duration in sorted(seconds, reverse=True):
        heapq.heapreplace(loads, loads[0] + duration)
    return max(loads)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--workers", type=int, nargs="+", default=[2])
    parser.add_argument("--study", default="fig4-9")
    arguments = parser.parse_args()
    print(machine())
    path = REPO / "configs" / "fsi2d" / f"{arguments.study}.yaml"
    measured = {}
    for jobs in arguments.workers:
        with tempfile.TemporaryDirectory() as runs:
            started = time.perf_counter()
            run = api.fitk(path, runs_root=runs, jobs=jobs)
            wall = time.perf_counter() - started
        timing = run.result["timing"]
        rows = timing["fsi_rows_s"]
        measured[jobs] = (wall, timing, rows)
        print(f"{arguments.study}, {len(run.result['fits'])} rows, {len(rows)} FSI runs, {jobs} worker(s), cold store: "
              f"wall {wall:.1f} s (FSI {timing['fsi_s']:.1f} s, CRFT fits {timing['fit_s']:.1f} s)")
        print(f"  FSI runs: {min(rows):.1f} - {max(rows):.1f} s each, {sum(rows):.1f} s in all")
        for regression in run.result["regression"]:
            terms = ", ".join(f"{k} = {v:.4g}" for k, v in regression["coefficients"].items())
            print(f"  {regression['name']}: {terms}, R^2 = {regression['r_squared']:.4f}")
    jobs = min(measured)
    wall, timing, rows = measured[jobs]
    serial_fit = timing["fit_s"] * min(jobs, len(rows))
    print(f"predicted from the {jobs}-worker run (FSI runs longest first, CRFT fits spread over the workers):")
    for n in (1, 2, 4, 8, 16, len(rows)):
        predicted = longest_first(rows, n) + serial_fit / min(n, len(rows))
        print(f"  {n:3d} workers: {predicted:7.1f} s")


if __name__ == "__main__":
    main()
