"""Benchmark: drag model sbt3d (issue #17). The Sec 4.2 uniform headless case (configs/sbt3d/sec4-2-uniform.yaml):
the cost of one evaluation of the nonlocal operator (the mobility matrix, its Cholesky factor, J^T R J) and its
growth in the bars N, with a wall too; then one integration of 25 periods at N = 40 with the head force
given (no amplitude solve), against CRFT (K = 3.2) and the local limit on the same case. One BLAS thread, as
solve_point runs it. The whole `afms bar2d configs/sbt3d/sec4-2-uniform.yaml` is timed with /usr/bin/time
in BENCHMARKS.md.
Run: python benchmarks/bench_sbt3d.py
"""

from __future__ import annotations

import copy
import sys
import time
from pathlib import Path

import numpy as np
import yaml

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _machine import machine  # noqa: E402

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))

from threadpoolctl import threadpool_limits  # noqa: E402

from afms_cli.models.bar2d.case import Bar2DCase  # noqa: E402
from afms_cli.models.bar2d.dynamics import Dynamics  # noqa: E402
from afms_cli.models.bar2d.integrate import integrate  # noqa: E402
from afms_cli.models.bar2d.model import build_model  # noqa: E402

#: Random beating states the operator is evaluated at (seeded), and repetitions of each.
STATES = 20
REPEATS = 5
SEED = 20261217
#: The head force that gives y0a = 20 um with N = 40 (afms bar2d configs/sbt3d/sec4-2-uniform.yaml).
FORCE_UN = 4.766


def case_with(bars: int, drag: dict | None = None, periods: int = 25) -> Bar2DCase:
    raw = copy.deepcopy(yaml.safe_load((REPO / "configs/sbt3d/sec4-2-uniform.yaml").read_text()))
    if drag is not None:
        raw["drag"] = drag
    raw["actuation"].pop("target_y0a")
    raw["actuation"]["force_y"] = {"amplitude": f"{FORCE_UN} uN", "phase": "0 deg"}
    raw["numerics"] = {**raw["numerics"], "bars": bars, "periods": periods}
    return Bar2DCase.model_validate(raw)


def per_evaluation(bars: int, drag: dict | None = None) -> tuple[float, float, float, int]:
    """(matrix ms, factor + J^T R J ms, total ms, unknowns) per evaluation at random beats of 0.1 rad per bar."""
    model = build_model(case_with(bars, drag))
    hydro = Dynamics(model).hydrodynamics
    rng = np.random.default_rng(SEED)
    states = [np.concatenate([[0.0, 0.0], np.cumsum(0.1 * rng.standard_normal(bars)) / 3]) for _ in range(STATES)]
    hydro.generalized(states[0])  # warm up
    hydro.counters.seconds = {"matrix": 0.0, "solve": 0.0}
    started = time.perf_counter()
    for _ in range(REPEATS):
        for q in states:
            hydro._last = None  # no reuse: every evaluation from scratch
            hydro.generalized(q)
    total = (time.perf_counter() - started) / (REPEATS * STATES) * 1e3
    n = REPEATS * STATES
    return (hydro.counters.seconds["matrix"] / n * 1e3, hydro.counters.seconds["solve"] / n * 1e3, total,
            hydro.unknowns)


def main() -> None:
    print(machine())
    with threadpool_limits(limits=1, user_api="blas"):
        print("one evaluation of the nonlocal operator (mobility, Cholesky, J^T R J), ms:")
        print(f"{'N':>4} {'Gauss/bar':>9} {'unknowns':>8} {'matrix':>8} {'solve':>8} {'total':>8}")
        for bars in (10, 20, 40, 80, 160):
            model = build_model(case_with(bars))
            matrix, solve, total, unknowns = per_evaluation(bars)
            print(f"{bars:>4} {model.hydrodynamics.quadrature:>9} {unknowns:>8} {matrix:>8.3f} {solve:>8.3f} {total:>8.3f}")
        wall = {"model": "sbt3d", "wall_distance": "50 um"}
        matrix, solve, total, unknowns = per_evaluation(40, wall)
        print(f"  40 with a wall 50 um below: {unknowns} unknowns, {matrix:.3f} + {solve:.3f} = {total:.3f} ms")
        print("one integration, 25 periods, N = 40, head force given (no amplitude solve):")
        for label, drag in (("sbt3d nonlocal", None), ("sbt3d local", {"model": "sbt3d", "interaction": "local"}),
                            ("crft K = 3.2", {"model": "crft", "K": 3.2})):
            case = case_with(40, drag)
            model = build_model(case)
            started = time.perf_counter()
            run = integrate(model, case)
            seconds = time.perf_counter() - started
            print(f"  {label:<15} {seconds:6.2f} s  nfev {run.nfev}  ({seconds / run.nfev * 1e3:.3f} ms per evaluation)")


if __name__ == "__main__":
    main()
