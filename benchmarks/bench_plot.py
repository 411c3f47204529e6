"""How long `afms plot RUN_DIR` takes to redraw a finished run of each command, and a cached answer.

Runs one small case file of each of the seven commands into a fresh run store (configs/ shipped with
afms), then times `python -m afms_cli plot RUN_DIR` (a new process each time, as a user runs it:
interpreter start and imports included) and the cached answer of the same case. Prints one line per
command: the run folder's tables and plots, and the best of three redraws and cached answers.
"""

from __future__ import annotations

import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _machine import machine  # noqa: E402

REPO = Path(__file__).resolve().parents[1]
CASES = [("head", "configs/fig3-7.yaml"), ("beam1d", "configs/table3-3-initial.yaml"),
         ("sweep", "configs/fig3-18.yaml"), ("bar2d", "configs/fig4-3.yaml"), ("fitk", "configs/fsi/sec4-2.yaml"),
         ("steer", "configs/fig4-20.yaml"), ("compare-exp", "configs/fig3-30.yaml")]
REPEATS = 3


def afms(*args: str) -> tuple[float, subprocess.CompletedProcess]:
    start = time.perf_counter()
    done = subprocess.run([sys.executable, "-m", "afms_cli", *args], cwd=REPO, capture_output=True, text=True,
                          check=True)
    return time.perf_counter() - start, done


def main() -> None:
    print(machine())
    with tempfile.TemporaryDirectory() as runs:
        print(f"{'command':12s} {'case file':32s} {'tables':>6s} {'plots':>5s} {'solve s':>8s} "
              f"{'afms plot s':>11s} {'cached s':>8s}")
        for command, case_file in CASES:
            solve_s, done = afms(command, case_file, "--json", "--runs", runs)
            payload = json.loads(done.stdout)
            folder = Path(payload["run_dir"])
            summary = json.loads((folder / "summary.json").read_text())
            plot_s = min(afms("plot", str(folder))[0] for _ in range(REPEATS))
            cached_s = min(afms(command, case_file, "--json", "--runs", runs)[0] for _ in range(REPEATS))
            print(f"{command:12s} {case_file:32s} {len(summary['tables']):6d} {len(summary['plots']):5d} "
                  f"{solve_s:8.2f} {plot_s:11.2f} {cached_s:8.2f}")


if __name__ == "__main__":
    main()
