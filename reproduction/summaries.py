"""Record and compare the JSON summaries (and Parquet tables) of every case file of `make chapter3/4/5`.

Used to show that a change of code layout changes no number (issue #15):

    python reproduction/summaries.py record before.json --runs /tmp/runs-before
    ... move code ...
    python reproduction/summaries.py record after.json --runs /tmp/runs-after
    python reproduction/summaries.py compare before.json after.json

`record` runs each `$(AFMS) <command> <file>` line of the Makefile's chapter targets with `--json`
into the given run store (use an empty one for a cold run) and keeps every printed summary.
`compare` walks both records: strings and run keys may differ, every number is compared, and so is
every numeric column of every Parquet table in the two run folders. It prints the largest relative
difference per case file and overall, and exits 1 if any structure (keys, table names, shapes)
differs.
"""

from __future__ import annotations

import argparse
import json
import math
import re
import subprocess
import sys
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
TARGETS = ("chapter3", "chapter4", "chapter5")
#: Keys that name the run or measure this machine's time, not a result.
IGNORED_KEYS = {"run_dir", "case_hash", "cached", "files", "timing"}


def case_lines(targets=TARGETS):
    """The (target, command, file) triples of the Makefile's chapter targets, in order."""
    lines, target = [], None
    for line in (REPO / "Makefile").read_text().splitlines():
        if match := re.match(r"^([\w-]+):", line):
            target = match.group(1)
        elif target in targets and (match := re.match(r"^\t\$\(AFMS\) (\S+) (\S+)", line)):
            lines.append((target, match.group(1), match.group(2)))
    return lines


def record(path: Path, runs: Path, targets, only=()) -> None:
    records = []
    for target, command, case_file in case_lines(targets):
        if only and case_file not in only:
            continue
        start = time.perf_counter()
        done = subprocess.run(
            [sys.executable, "-m", "afms_cli", command, case_file, "--json", "--runs", str(runs)],
            cwd=REPO, capture_output=True, text=True, check=False,
        )
        seconds = time.perf_counter() - start
        print(f"{target} {command} {case_file}: exit {done.returncode}, {seconds:.1f} s", flush=True)
        summary = json.loads(done.stdout) if done.returncode == 0 else None
        records.append({"target": target, "command": command, "file": case_file,
                        "exit": done.returncode, "seconds": seconds, "summary": summary,
                        "stderr": done.stderr[-2000:]})
        path.write_text(json.dumps(records, indent=1))


def _walk(a, b, where, out):
    """Compare two JSON values; append (where, relative difference) or a structural problem."""
    if isinstance(a, dict) and isinstance(b, dict):
        keys_a, keys_b = set(a) - IGNORED_KEYS, set(b) - IGNORED_KEYS
        if keys_a != keys_b:
            out["structure"].append(f"{where}: keys {sorted(keys_a ^ keys_b)} on one side only")
        for key in sorted(keys_a & keys_b):
            _walk(a[key], b[key], f"{where}.{key}", out)
    elif isinstance(a, list) and isinstance(b, list):
        if len(a) != len(b):
            out["structure"].append(f"{where}: lengths {len(a)} and {len(b)}")
        for i, (x, y) in enumerate(zip(a, b)):
            _walk(x, y, f"{where}[{i}]", out)
    elif isinstance(a, bool) or isinstance(b, bool) or isinstance(a, str) or a is None:
        if a != b and not (isinstance(a, str) and "/" in a):
            out["structure"].append(f"{where}: {a!r} and {b!r}")
    elif isinstance(a, (int, float)) and isinstance(b, (int, float)):
        out["numbers"] += 1
        out["largest"] = max(out["largest"], (_relative(a, b), where), key=lambda t: t[0])
    else:
        out["structure"].append(f"{where}: types {type(a).__name__} and {type(b).__name__}")


def _relative(a: float, b: float) -> float:
    if a == b or (math.isnan(a) and math.isnan(b)):
        return 0.0
    return abs(a - b) / max(abs(a), abs(b))


def _tables(run_dir: Path, out, label):
    import numpy as np
    import pandas as pd

    return {p.name: pd.read_parquet(p).select_dtypes(include=[np.number])
            for p in sorted(run_dir.glob("*.parquet"))}


def _compare_tables(dir_a: Path, dir_b: Path, out, label):
    import numpy as np

    tables_a, tables_b = _tables(dir_a, out, label), _tables(dir_b, out, label)
    if set(tables_a) != set(tables_b):
        out["structure"].append(f"{label}: tables {sorted(set(tables_a) ^ set(tables_b))}")
    for name in sorted(set(tables_a) & set(tables_b)):
        a, b = tables_a[name], tables_b[name]
        if list(a.columns) != list(b.columns) or a.shape != b.shape:
            out["structure"].append(f"{label}/{name}: columns or shape differ")
            continue
        x, y = a.to_numpy(float), b.to_numpy(float)
        out["table_values"] += x.size
        scale = np.maximum(np.abs(x), np.abs(y))
        with np.errstate(invalid="ignore", divide="ignore"):
            rel = np.where(x == y, 0.0, np.abs(x - y) / scale)
        rel = np.where(np.isnan(x) & np.isnan(y), 0.0, rel)
        if rel.size and np.nanmax(rel) > out["table_largest"][0]:
            i = np.unravel_index(np.nanargmax(rel), rel.shape)
            out["table_largest"] = (float(rel[i]), f"{label}/{name}:{a.columns[i[1]]}")


def compare(before: Path, after: Path, subset: bool = False) -> int:
    first, second = json.loads(before.read_text()), json.loads(after.read_text())
    if subset:  # compare only the case files the second record holds
        held = {(r["command"], r["file"]) for r in second}
        first = [r for r in first if (r["command"], r["file"]) in held]
    problems, overall = 0, (0.0, "")
    pairs = {(r["command"], r["file"]): r for r in second}
    print(f"{'case file':42s} {'numbers':>8s} {'largest rel diff (JSON)':>24s} {'tables':>9s} "
          f"{'largest rel diff (Parquet)':>27s}")
    for rec in first:
        other = pairs.get((rec["command"], rec["file"]))
        label = f"{rec['command']} {rec['file']}"
        if other is None or rec["exit"] != other["exit"]:
            print(f"{label}: missing or a different exit code")
            problems += 1
            continue
        if rec["summary"] is None:
            print(f"{label}: exit {rec['exit']} both times")
            continue
        out = {"structure": [], "numbers": 0, "largest": (0.0, ""), "table_values": 0,
               "table_largest": (0.0, "")}
        _walk(rec["summary"], other["summary"], "", out)
        _compare_tables(Path(rec["summary"]["run_dir"]), Path(other["summary"]["run_dir"]), out, label)
        print(f"{label:42s} {out['numbers']:8d} {out['largest'][0]:24.3g} {out['table_values']:9d} "
              f"{out['table_largest'][0]:27.3g}")
        for line in out["structure"]:
            print(f"    structure: {line}")
        problems += len(out["structure"])
        for candidate in (out["largest"], out["table_largest"]):
            if candidate[0] > overall[0]:
                overall = (candidate[0], f"{label} {candidate[1]}")
    print(f"largest relative difference overall: {overall[0]:.3g} ({overall[1] or 'none'})")
    print(f"structural differences: {problems}")
    return 1 if problems else 0


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="mode", required=True)
    rec = sub.add_parser("record")
    rec.add_argument("output", type=Path)
    rec.add_argument("--runs", type=Path, required=True)
    rec.add_argument("--targets", nargs="*", default=list(TARGETS))
    rec.add_argument("--only", nargs="*", default=[], help="only these case files (as the Makefile names them)")
    cmp_ = sub.add_parser("compare")
    cmp_.add_argument("before", type=Path)
    cmp_.add_argument("after", type=Path)
    cmp_.add_argument("--subset", action="store_true", help="compare only the case files `after` holds")
    args = parser.parse_args()
    if args.mode == "record":
        record(args.output, args.runs, tuple(args.targets), tuple(args.only))
        return 0
    return compare(args.before, args.after, args.subset)


if __name__ == "__main__":
    sys.exit(main())
