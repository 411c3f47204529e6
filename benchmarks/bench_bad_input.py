"""Benchmark: what refusing bad input costs (issue #14), and what the checks add to a good case.

Prints, whole-process (`python -m afms_cli`, median of several runs): the refusal of an alias bomb of
~800 bytes (which expanded to 3.2 GB and died after 39 s before), of /dev/zero and of a 2 MiB YAML file;
and in-process: reading a 1 MiB case file with the C loader against the pure-Python one, and the
plausibility walk of a bar2d case.
Run: python benchmarks/bench_bad_input.py
"""

from __future__ import annotations

import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import yaml

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _machine import machine  # noqa: E402

REPO = Path(__file__).resolve().parents[1]
RUNS = 7


def alias_bomb(levels: int = 7, width: int = 9) -> str:
    lines = [f"a0: &a0 [{', '.join(['1 um'] * width)}]"]
    for level in range(1, levels):
        lines.append(f"a{level}: &a{level} [{', '.join([f'*a{level - 1}'] * width)}]")
    return "\n".join(lines) + f"\nscan: {{parameter: flagellum.length, values: *a{levels - 1}}}\n"


def process_times(arguments: list[str]) -> tuple[float, int]:
    times, code = [], None
    for _ in range(RUNS):
        start = time.perf_counter()
        code = subprocess.run(arguments, capture_output=True).returncode
        times.append(time.perf_counter() - start)
    return statistics.median(times), code


def best_of(function, runs: int = 5) -> float:
    times = []
    for _ in range(runs):
        start = time.perf_counter()
        function()
        times.append(time.perf_counter() - start)
    return min(times)


def main() -> None:
    from afms_cli.inputs import files as reading
    from afms_cli.inputs.expand import load_case
    from afms_cli.engine.registry import COMMANDS
    from afms_cli.models.base import plausibility_warnings

    print(f"machine: {machine()}")
    afms = [sys.executable, "-m", "afms_cli"]
    with tempfile.TemporaryDirectory() as folder:
        folder = Path(folder)
        quick = (REPO / "configs" / "quickstart.yaml").read_text()
        (folder / "bomb.yaml").write_text(quick + alias_bomb())
        (folder / "large.yaml").write_text(quick + "notes: " + "x" * (2 << 20) + "\n")
        runs = str(folder / "runs")
        help_time, _ = process_times(afms + ["--help"])
        print(f"afms --help (for scale):              median {help_time:.3f} s")
        for label, path in (("alias bomb", folder / "bomb.yaml"), ("/dev/zero", Path("/dev/zero")),
                            ("2 MiB YAML", folder / "large.yaml")):
            if not path.exists():
                continue
            median, code = process_times(afms + ["beam1d", str(path), "--runs", runs])
            size = "" if path.is_char_device() else f", {path.stat().st_size:,} bytes"
            print(f"refusing {label + size + ':':<26} median {median:.3f} s (exit {code})")
        text = "values:\n" + "".join(f"  - {i}.5 um\n" for i in range(60_000))
        (folder / "values.yaml").write_text(text)
        size = (folder / "values.yaml").stat().st_size
        c_time = best_of(lambda: reading.read_yaml(folder / "values.yaml"))
        python_loader = getattr(yaml, "SafeLoader")
        python_time = best_of(lambda: yaml.load(text, Loader=python_loader), runs=2)
        print(f"reading {size / 2**20:.2f} MiB of YAML (60,000 values): afms (libyaml {yaml.__with_libyaml__}, "
              f"with its checks) {c_time:.3f} s; PyYAML's pure-Python SafeLoader {python_time:.3f} s")
        case = load_case(REPO / "configs" / "fig4-3.yaml", COMMANDS["bar2d"].resolve("case_model")).points[0].case
        walk = best_of(lambda: plausibility_warnings(case), runs=50)
        print(f"plausibility walk of the fig4-3 bar2d case: {walk * 1e3:.3f} ms")


if __name__ == "__main__":
    main()
