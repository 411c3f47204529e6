"""Benchmark: `afms sweep` (issue 3).

1. Fig 3-18 at S_p step 0.05 and omega_ns step 1 (401 x 1401 = 561,801 points), cold, 2 workers:
   wall time of the whole process and peak memory of the process tree (goal: < 30 s, < 2 GiB).
2. The same sweep on 1 worker (the block route's parallel speed-up).
3. Parallel efficiency where points are expensive: transient tapered beam1d cases one at a time,
   1 and 2 workers (goal: 2 workers 1.7x faster or better), and the machine's ceiling for the same work
   (two independent 1-worker sweeps at once).
4. A cached answer of the finished 561,801-point sweep, whole process (goal: < 2 s).

Run: python benchmarks/bench_sweep.py
"""

from __future__ import annotations

import json
import statistics
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

import yaml

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _machine import machine  # noqa: E402

REPO = Path(__file__).resolve().parents[1]
AFMS = [sys.executable, "-m", "afms_cli", "sweep"]

#: Expensive points: the Sec 3.5 transient (solve_ivp BDF from rest, 24 modes) of the tapered Sec 3.9
#: swimmer, integrated for 40 periods, over flagellum length and taper: 40 cases of about 1 s, one at a time.
EXPENSIVE_SWEEP = {
    "title": "benchmark: transient tapered beam1d cases, one at a time",
    "command": "beam1d",
    "base": "SEC35",
    "axes": [{"parameter": "flagellum.length", "values": {"start": "150 um", "stop": "240 um", "num": 10}},
             {"parameter": "flagellum.taper", "values": [0.6, 0.7, 0.8, 0.9]},
             {"parameter": "numerics.transient.periods", "values": [40]}],
    "chunk_points": 1,
}


def tree_memory(pid: int) -> int:
    """Resident memory (bytes) of a process and its descendants (psutil)."""
    import psutil

    try:
        process = psutil.Process(pid)
        members = [process] + process.children(recursive=True)
    except psutil.NoSuchProcess:
        return 0
    total = 0
    for member in members:
        try:
            total += member.memory_info().rss
        except psutil.NoSuchProcess:
            pass
    return total


def run(arguments: list[str]) -> tuple[float, int, dict]:
    """Wall time, peak tree memory (sampled every 20 ms) and the JSON payload of one afms process."""
    start = time.perf_counter()
    process = subprocess.Popen(arguments, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL)
    peak = [0]

    def sample() -> None:
        while process.poll() is None:
            peak[0] = max(peak[0], tree_memory(process.pid))
            time.sleep(0.02)

    sampler = threading.Thread(target=sample, daemon=True)
    sampler.start()
    out, _ = process.communicate()
    elapsed = time.perf_counter() - start
    sampler.join()
    if process.returncode != 0:
        raise SystemExit(f"afms failed ({process.returncode}): {' '.join(arguments)}")
    return elapsed, peak[0], json.loads(out)


def main() -> None:
    print(f"machine: {machine()}")
    fig318 = str(REPO / "configs" / "fig3-18.yaml")
    with tempfile.TemporaryDirectory() as root:
        root = Path(root)
        t2, memory2, payload = run(AFMS + [fig318, "--runs", str(root / "two"), "--json", "--jobs", "2"])
        route = payload["route"]
        table_mib = Path(payload["table"]).stat().st_size / 2**20
        print(f"Fig 3-18, {payload['points']:,} points, block route, {route['modes']} modes, "
              f"{route['quadrature_points']} quadrature points, modal change {route['modal_rel_change']:.1e}:")
        print(f"  2 workers: {t2:.2f} s whole process ({payload['points'] / t2:,.0f} points/s), "
              f"peak memory of the process tree {memory2 / 2**30:.2f} GiB; table {table_mib:.1f} MiB")
        t1, memory1, _ = run(AFMS + [fig318, "--runs", str(root / "one"), "--json", "--jobs", "1"])
        print(f"  1 worker:  {t1:.2f} s, peak memory {memory1 / 2**30:.2f} GiB; speed-up 2 vs 1 workers: {t1 / t2:.2f}x")
        cached = []
        for _ in range(7):
            elapsed, _, answer = run(AFMS + [fig318, "--runs", str(root / "two"), "--json"])
            assert answer["cached"] and answer["points_computed"] == 0
            cached.append(elapsed)
        print(f"  cached answer of the finished {payload['points']:,}-point sweep: median {statistics.median(cached):.3f} s "
              f"(min {min(cached):.3f}), whole process")

        sweep_file = root / "transient.yaml"
        sweep_file.write_text(yaml.safe_dump({**EXPENSIVE_SWEEP, "base": str(REPO / "configs" / "sec3-5-transient.yaml")},
                                             sort_keys=False))
        times, solving = {}, {}
        for jobs in (1, 2):
            elapsed, _, expensive = run(AFMS + [str(sweep_file), "--runs", str(root / f"transient-{jobs}"), "--json",
                                                "--jobs", str(jobs)])
            times[jobs], solving[jobs] = elapsed, expensive["timing"]["points_s"]
        per_point = solving[1] / expensive["points"]
        print(f"transient tapered beam1d cases one at a time ({expensive['points']} points, "
              f"{per_point:.2f} s per point on 1 worker):")
        print(f"  solving the points (workers started, chunks stored): 1 worker {solving[1]:.2f} s, 2 workers "
              f"{solving[2]:.2f} s: parallel speed-up {solving[1] / solving[2]:.2f}x")
        print(f"  whole process (imports, plots): 1 worker {times[1]:.2f} s, 2 workers {times[2]:.2f} s: "
              f"{times[1] / times[2]:.2f}x")
        # The machine's own ceiling for this work: two independent 1-worker sweeps at the same time.
        processes = [subprocess.Popen(AFMS + [str(sweep_file), "--runs", str(root / f"ceiling-{i}"), "--json", "--jobs", "1"],
                                      stdout=subprocess.PIPE, stderr=subprocess.DEVNULL) for i in range(2)]
        together = [json.loads(process.communicate()[0])["timing"]["points_s"] for process in processes]
        ceiling = 2 * solving[1] / max(together)
        print(f"  ceiling of this machine for this work: two independent 1-worker sweeps at once take "
              f"{together[0]:.2f} s and {together[1]:.2f} s (alone {solving[1]:.2f} s): at most {ceiling:.2f}x")


if __name__ == "__main__":
    main()
