"""The registry's contract, checked for every command at once (a new model is covered the day it is added).

For every entry of engine.registry.COMMANDS:
- its 'module:attribute' strings resolve to importable callables (the case model to a pydantic model);
- a model's shown, ranking and velocity keys are among its result keys;
- an example run (tests/examples.py, the first case of the command) validates, solves to finite numbers,
  writes the tables its summary lists and the plots it names, and answers from the run store the second time;
- `afms plot RUN_DIR` redraws its plots without solving: every Parquet table and the summary's results stay
  byte for byte, and a deleted plot comes back;
- its describe() gives the lines the CLI prints.
"""

from __future__ import annotations

import hashlib
import json
import math

import pytest
from pydantic import BaseModel

from afms_cli.engine.registry import COMMANDS, OPTIONS, ModelCommand, Workflow
from tests.examples import CASES
from tests.helpers import invoke

TARGETS = ("load_input", "compute", "plot", "describe", "present", "case_model", "solve_point", "plan_block",
           "solve_block")


def first_example(command: str):
    assert command in CASES, f"{command} is in the registry but tests/examples.py has no example run of it"
    return next(iter(CASES[command].values()))


def digests(folder) -> dict[str, str]:
    """SHA-256 of every Parquet table and text file of a run folder (not its images)."""
    return {path.name: hashlib.sha256(path.read_bytes()).hexdigest() for path in sorted(folder.iterdir())
            if path.suffix in (".parquet", ".yaml", ".csv")}


def all_finite(value) -> bool:
    if isinstance(value, float):
        return math.isfinite(value)
    if isinstance(value, dict):
        return all(all_finite(item) for item in value.values())
    if isinstance(value, list):
        return all(all_finite(item) for item in value)
    return True


@pytest.mark.parametrize("command", sorted(COMMANDS))
def test_every_entry_names_what_exists(command):
    entry = COMMANDS[command]
    assert isinstance(entry, (ModelCommand, Workflow))
    for attribute in TARGETS:
        if getattr(entry, attribute, None) is not None:
            target = entry.resolve(attribute)
            assert callable(target), f"{command}.{attribute} = {getattr(entry, attribute)} is not callable"
    assert set(entry.options) <= set(OPTIONS)
    if isinstance(entry, ModelCommand):
        assert issubclass(entry.resolve("case_model"), BaseModel)
        assert set(entry.shown_keys) <= set(entry.result_keys), command
        assert set(entry.ranking_keys) <= set(entry.result_keys), command
        assert entry.velocity_key is None or entry.velocity_key in entry.result_keys, command
        assert entry.amplitude_key is None or entry.amplitude_key in entry.result_keys, command


@pytest.mark.parametrize("command", sorted(COMMANDS))
def test_an_example_solves_to_finite_numbers_plots_and_redraws(command, tmp_path, app):
    run = first_example(command)(tmp_path)
    assert not run.cached
    assert all_finite(run.result), f"{command}: a non-finite result reached the run folder"
    folder = run.run_dir
    for table in run.summary["tables"]:
        assert (folder / f"{table}.parquet").is_file(), f"{command}: summary lists {table}, not written"
    plots = run.summary["plots"]
    assert plots, f"{command}: the example drew no plot"
    for name in plots:
        assert (folder / name).stat().st_size > 1000, f"{command}: {name} is missing or empty"
    assert isinstance(COMMANDS[command].resolve("describe")(run.result, COMMANDS[command]), list)

    again = first_example(command)(tmp_path)
    assert again.cached and again.run_dir == folder

    before = digests(folder)
    result_before = json.loads((folder / "summary.json").read_text())["result"]
    (folder / plots[0]).unlink()
    redrawn = invoke(app, "plot", folder)
    assert redrawn.exit_code == 0, redrawn.output
    assert (folder / plots[0]).is_file(), f"{command}: afms plot did not draw {plots[0]} again"
    assert digests(folder) == before, f"{command}: afms plot changed a table or an input file"
    summary = json.loads((folder / "summary.json").read_text())
    assert summary["result"] == result_before
    assert sorted(summary["plots"]) == sorted(plots)


def test_plot_refuses_a_folder_that_is_not_a_run(tmp_path, app):
    result = invoke(app, "plot", tmp_path)
    assert result.exit_code == 2
    assert result.stderr.strip() == f"error: {tmp_path}: not a finished afms run folder (no summary.json)"
