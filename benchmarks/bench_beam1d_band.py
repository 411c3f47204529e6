"""Benchmark: 1-3 MHz response of the Table 3-3 optimised swimmer on 20,001 frequencies, 30 modes,
and the peak search (issue 2's goal: under 0.5 s). Prints the figures kept in BENCHMARKS.md.

Run: python benchmarks/bench_beam1d_band.py
"""

from __future__ import annotations

import statistics
import sys
import time
import tracemalloc
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _machine import machine  # noqa: E402

from afms_cli.inputs.expand import load_case
from afms_cli.models.beam1d.case import Beam1DCase
from afms_cli.models.beam1d import solve as beam1d  # noqa: E402
from afms_cli.models.beam1d.problem import ModalBasis, build_problem, natural_frequencies  # noqa: E402
from afms_cli.models.beam1d.response import response as beam_response  # noqa: E402
from afms_cli.models.beam1d.peaks import locate_peaks  # noqa: E402

CASE = Path(__file__).resolve().parents[1] / "configs" / "table3-3-optimized.yaml"
REPEATS = 5


def case_with(modes: int, points: int) -> Beam1DCase:
    import yaml

    raw = yaml.safe_load(CASE.read_text())
    raw["actuation"]["band"]["points"] = points
    raw["numerics"] = {"modes": modes}
    return load_case(raw, Beam1DCase).points[0].case


def time_band(modes: int, points: int, repeats: int = REPEATS):
    """(response seconds, peak-search seconds, peaks, peak memory MiB of the response), best of repeats."""
    case = case_with(modes, points)
    problem = build_problem(case, modes * 4 + 40)
    basis = ModalBasis.build(problem, modes)
    frequencies = np.linspace(1e6, 3e6, points)
    natural = natural_frequencies(problem, basis)
    response_times, peak_times = [], []
    for _ in range(repeats):
        start = time.perf_counter()
        velocity = beam_response(problem, "modal", basis, frequencies)["velocity"]
        middle = time.perf_counter()
        peaks = locate_peaks(lambda f: beam_response(problem, "modal", basis, f)["velocity"], frequencies,
                             velocity, natural)
        end = time.perf_counter()
        response_times.append(middle - start)
        peak_times.append(end - middle)
    tracemalloc.start()
    beam_response(problem, "modal", basis, frequencies)
    _, peak_bytes = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    return min(response_times), min(peak_times), peaks, peak_bytes / 2**20


def main() -> None:
    print(f"machine: {machine()}")
    response, search, peaks, memory = time_band(30, 20001)
    print(f"Table 3-3 optimised, 1-3 MHz, 20,001 frequencies, 30 modes (best of {REPEATS}):")
    print(f"  response {response:.3f} s + peak search {search:.3f} s = {response + search:.3f} s; "
          f"{len(peaks)} peaks; peak traced memory of the response {memory:.1f} MiB")
    top = max(peaks, key=lambda p: p.value)
    print(f"  highest peak {top.value * 1e6:.2f} um/s at {top.frequency / 1e6:.6f} MHz (mode {top.mode}), "
          f"FWHM {top.fwhm / 1e3:.3f} kHz")
    print("scaling of the response time (s) with modes (20,001 frequencies):")
    print("  " + ", ".join(f"{n} modes {time_band(n, 20001, 3)[0]:.3f}" for n in (10, 20, 30, 60)))
    print("scaling with frequencies (30 modes):")
    print("  " + ", ".join(f"{m} freq {time_band(30, m, 3)[0]:.4f}" for m in (2001, 20001, 200001)))
    whole = []
    for _ in range(3):
        start = time.perf_counter()
        beam1d.solve_point(case_with(30, 20001))
        whole.append(time.perf_counter() - start)
    print(f"whole solve_point (response, peaks, convergence report, profile): {statistics.median(whole):.3f} s median")


if __name__ == "__main__":
    main()
