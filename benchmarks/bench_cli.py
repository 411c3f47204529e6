"""Benchmark: whole-process times of `afms --help` and of an answer from the run store.

Issue 2's goal: each well under a second. Prints the median of several runs.
Run: python benchmarks/bench_cli.py
"""

from __future__ import annotations

import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _machine import machine  # noqa: E402

REPO = Path(__file__).resolve().parents[1]
RUNS = 9


def timed(arguments: list[str], runs: int = RUNS) -> list[float]:
    times = []
    for _ in range(runs):
        start = time.perf_counter()
        subprocess.run(arguments, check=True, capture_output=True)
        times.append(time.perf_counter() - start)
    return times


def main() -> None:
    print(f"machine: {machine()}")
    with tempfile.TemporaryDirectory() as runs:
        case = str(REPO / "configs" / "table3-3-initial.yaml")
        afms = [sys.executable, "-m", "afms_cli"]
        first = timed(afms + ["beam1d", case, "--runs", runs, "--json"], runs=1)[0]
        help_times = timed(afms + ["--help"])
        cached = timed(afms + ["beam1d", case, "--runs", runs, "--json"])
        bare = timed([sys.executable, "-c", "pass"])
    print(f"python -c pass:            median {statistics.median(bare):.3f} s")
    print(f"afms --help:               median {statistics.median(help_times):.3f} s (min {min(help_times):.3f})")
    print(f"afms beam1d, cached run:   median {statistics.median(cached):.3f} s (min {min(cached):.3f})")
    print(f"afms beam1d, first run of table3-3-initial (20,001 frequencies, plots): {first:.2f} s")


if __name__ == "__main__":
    main()
