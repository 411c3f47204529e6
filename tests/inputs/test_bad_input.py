"""Bad input through the CLI (issue #14, section 2): one line naming the file or field and the problem, exit 2
(exit 1 naming the case's parameters for a solver failure), no traceback, no numpy/scipy warning text, and
nothing written under --runs.

Each test names the item of the issue it covers; the README's bad-input table lists these kinds beside
those the other test files cover.
"""

from __future__ import annotations

import copy
import json
import os
import re
import signal
import subprocess
import sys
import time
import warnings
from pathlib import Path

import pytest
import yaml

from afms_cli.errors import CaseError
from tests.helpers import INITIAL_SWIMMER, REPO, invoke
from tests.helpers import write_yaml as write

#: A cheap bar2d case (6 bars, 3 periods: ~0.1 s).
BAR = {
    "fluid": {"viscosity": "0.1 Pa*s"},
    "head": {"shape": "none"},
    "flagellum": {"length": "200 um", "section": "rectangular", "width": "12 um", "depth": "40 um"},
    "material": {"youngs_modulus": "10 MPa", "viscosity": "10 Pa*s"},
    "drag": {"model": "crft", "K": 3.2},
    "actuation": {"frequency": "1000 Hz", "force_y": {"amplitude": "2.7 uN", "phase": "0 deg"}},
    "numerics": {"bars": 6, "periods": 3, "velocity_periods": 1},
}
#: A cheap beam1d case (one frequency, 16 modes).
BEAM = copy.deepcopy(INITIAL_SWIMMER)
#: A cheap sweep of beam1d's block route.
SWEEP = {
    "command": "beam1d",
    "base": {"groups": {"Sp": 2, "omega_ns": 0, "gamma": 0, "xi0a": 1e-4, "theta0a": 1e-4, "phi_h": "180 deg"},
             "numerics": {"modes": 12}},
    "axes": [{"parameter": "Sp", "values": [1, 2, 3]}, {"parameter": "omega_ns", "values": [0, 10]}],
}
#: Python warning text that must never reach the user.
LIBRARY_NOISE = ("RuntimeWarning", "UserWarning", "Warning:", "warnings.warn", "Traceback")


def refused(result, expected: str, runs: Path, code: int = 2) -> str:
    """The single error line of a refused run, after checking the exit code, the noise and the run store."""
    assert result.exit_code == code, result.output
    errors = [line for line in result.stderr.splitlines() if line.startswith("error:")]
    assert len(errors) == 1, result.stderr
    assert expected in errors[0], result.stderr
    assert not any(noise in result.output for noise in LIBRARY_NOISE), result.output
    assert not runs.exists() or not any(runs.rglob("*")), sorted(runs.rglob("*"))
    return errors[0]


def never_solve(monkeypatch, *targets: str) -> None:
    """Make these solvers ('module' for its solve_point, or 'module:function') fail loudly if anything calls
    them: the refusal must come before any work.

    Every afms module is imported first, and every one holding the same function under any name is patched, so
    the guard follows the function wherever a caller imported it from (the bar2d `integrate` that steer and fitk
    call through their own names).
    """
    import importlib
    import pkgutil
    import sys

    import afms_cli

    for module_info in pkgutil.walk_packages(afms_cli.__path__, "afms_cli."):
        if not module_info.name.endswith("__main__"):  # running it would start the CLI
            importlib.import_module(module_info.name)

    def fail(*args, **kwargs):
        raise AssertionError("a solver ran although the input was refused first")

    for target in targets:
        module, _, name = target.partition(":")
        function = getattr(importlib.import_module(module), name or "solve_point")
        for loaded_name, loaded in list(sys.modules.items()):
            if loaded_name.startswith("afms_cli") and loaded is not None:
                for attribute, value in list(vars(loaded).items()):
                    if value is function:
                        monkeypatch.setattr(loaded, attribute, fail)


# --------------------------------------------------------------- the README's table: case-file refusals


def _beam(**sections) -> dict:
    raw = copy.deepcopy(BEAM)
    raw.update(copy.deepcopy(sections))
    return raw


#: Kinds of the README's bad-input table checked here (others have their own test files): file text -> message.
CASE_FILE_REFUSALS = {
    "not YAML": ("fluid: {viscosity: 1 Pa*s\n", "not valid YAML: line"),
    "not a mapping": ("- 1\n- 2\n", "a case file must be a mapping of sections"),
    "misspelt required key": (_beam(flagellum={"lenght": "250 um", "diameter_ratio": 0.1}),
                              "flagellum.lenght: unknown key; did you mean 'length' (required, missing)?"),
    "missing section": ({key: value for key, value in BEAM.items() if key != "fluid"}, "missing section(s): fluid"),
    "bare angle": (_beam(actuation={"frequency": "1 MHz", "head_motion": {"y0a": "1 um", "phi_h": 180}}),
                   "actuation.head_motion.phi_h: give the unit of this phase angle"),
    "not finite": (_beam(flagellum={"length": ".nan", "diameter_ratio": 0.1}),
                   "flagellum.length: must be a finite length, got"),
    "wrong dimension": (_beam(fluid={"viscosity": "3 MHz"}), "fluid.viscosity: expected a viscosity"),
    "two forms of one thing": (_beam(flagellum={"length": "250 um", "diameter": "25 um", "diameter_ratio": 0.1}),
                               "give exactly one of 'diameter' and 'diameter_ratio'"),
    "groups beside dimensions": (_beam(groups={"Sp": 1, "omega_ns": 0, "xi0a": 0.1, "theta0a": 0}),
                                 "'groups' describes the swimmer by itself"),
    "too many points": (_beam(scan={"parameter": "flagellum.length", "values": {"start": "200 um", "stop": "300 um",
                                                                               "num": 1000}},
                              series=[{"label": str(i), "set": {}} for i in range(101)]),
                        "scan x series expands to more than 100000 points; use afms sweep"),
}


@pytest.mark.parametrize("kind", sorted(CASE_FILE_REFUSALS))
def test_case_file_refusals_of_the_readme_table(tmp_path, app, kind):
    raw, expected = CASE_FILE_REFUSALS[kind]
    text = raw if isinstance(raw, str) else yaml.safe_dump(raw, sort_keys=False).replace("'.nan'", ".nan")
    refused(invoke(app, "beam1d", write(tmp_path, text), "--runs", tmp_path / "runs"), expected, tmp_path / "runs")


def test_a_missing_case_file_is_named(tmp_path, app):
    refused(invoke(app, "bar2d", tmp_path / "nope.yaml", "--runs", tmp_path / "runs"),
            "cannot read the case file (No such file or directory)", tmp_path / "runs")


# ------------------------------------------------------------------------- 2.1 alias bombs, huge files


def alias_bomb(levels: int = 7, width: int = 9) -> str:
    """Nested anchors: `levels` lists of `width` aliases of the level below, 9^7 = 4.8 million leaves."""
    lines = [f"a0: &a0 [{', '.join(['1 um'] * width)}]"]
    for level in range(1, levels):
        lines.append(f"a{level}: &a{level} [{', '.join([f'*a{level - 1}'] * width)}]")
    return "\n".join(lines)


def test_an_alias_bomb_in_scan_values_is_refused_at_once(tmp_path, app):
    """Item 2.1: 800 bytes that expand to gigabytes are refused while the file is read."""
    text = yaml.safe_dump(BEAM) + "x-anchors:\n  " + alias_bomb().replace("\n", "\n  ") + \
        "\nscan: {parameter: flagellum.length, values: *a6}\n"
    path = write(tmp_path, text)
    assert path.stat().st_size < 2000
    line = refused(invoke(app, "beam1d", path, "--runs", tmp_path / "runs"), "aliases expand to more than",
                   tmp_path / "runs")
    assert len(line) < 300  # the input is never rendered into the message


def test_an_alias_bomb_in_a_series_set_is_refused(tmp_path, app):
    text = yaml.safe_dump(BAR) + "bomb:\n  " + alias_bomb().replace("\n", "\n  ") + \
        "\nseries:\n  - {label: a, set: {numerics.bars: 6}}\n  - {label: b, set: {flow.velocity_x: *a6}}\n"
    refused(invoke(app, "bar2d", write(tmp_path, text), "--runs", tmp_path / "runs"), "aliases expand",
            tmp_path / "runs")


def test_dev_zero_as_a_case_file_is_refused_by_its_size(tmp_path, app):
    if not Path("/dev/zero").exists():
        pytest.skip("no /dev/zero here")
    refused(invoke(app, "beam1d", "/dev/zero", "--runs", tmp_path / "runs"), "larger than 1 MiB", tmp_path / "runs")


def test_a_large_yaml_file_is_refused_by_its_size(tmp_path, app):
    """Item 2.10: a 50 MB YAML parsed for a minute; now anything above 1 MiB is refused before parsing."""
    text = yaml.safe_dump(BEAM) + "title: " + "x" * (2 << 20) + "\n"
    refused(invoke(app, "beam1d", write(tmp_path, text), "--runs", tmp_path / "runs"), "larger than 1 MiB",
            tmp_path / "runs")


def test_a_long_title_is_refused_and_never_copied(tmp_path, app):
    """Item 2.10: a title is copied into every table's metadata; it has at most 300 characters."""
    raw = {**BEAM, "title": "t" * 5000}
    line = refused(invoke(app, "beam1d", write(tmp_path, raw), "--runs", tmp_path / "runs"),
                   "title: has 5,000 characters", tmp_path / "runs")
    assert "ttttt" not in line


def test_recursive_and_deeply_nested_yaml_are_refused(tmp_path, app):
    recursive = yaml.safe_dump(BEAM) + "loop: &loop [*loop]\n"
    refused(invoke(app, "beam1d", write(tmp_path, recursive), "--runs", tmp_path / "runs"),
            "an alias refers to the node that contains it", tmp_path / "runs")
    deep = yaml.safe_dump(BEAM) + "deep: " + "[" * 500 + "]" * 500 + "\n"
    refused(invoke(app, "beam1d", write(tmp_path, deep, "deep.yaml"), "--runs", tmp_path / "runs"),
            "nested deeper than", tmp_path / "runs")


def test_empty_files_unhashable_keys_and_unwritten_fifos_are_refused(tmp_path, app):
    refused(invoke(app, "beam1d", write(tmp_path, "\n# nothing\n", "empty.yaml"), "--runs", tmp_path / "runs"),
            "the case file is empty", tmp_path / "runs")
    refused(invoke(app, "beam1d", write(tmp_path, "? [1, 2]\n: 3\n", "key.yaml"), "--runs", tmp_path / "runs"),
            "line 1: a key must be a plain value, not a list", tmp_path / "runs")
    if hasattr(os, "mkfifo"):
        fifo = tmp_path / "fifo.yaml"
        os.mkfifo(fifo)  # nobody writes to it: read as empty at once, not waited on for ever
        refused(invoke(app, "beam1d", fifo, "--runs", tmp_path / "runs"), "the case file is empty", tmp_path / "runs")


def test_a_pipe_with_a_writer_is_read(tmp_path):
    """`afms beam1d <(generate-case)`: a FIFO with a writer is read as a file (blocking reads)."""
    from afms_cli.inputs.files import read_yaml

    read_end, write_end = os.pipe()
    os.write(write_end, yaml.safe_dump(BEAM).encode())
    os.close(write_end)
    try:
        assert read_yaml(f"/dev/fd/{read_end}") == BEAM
    finally:
        os.close(read_end)


def test_merge_keys_are_standard_yaml_and_accepted(tmp_path):
    """`<<: *anchor` merges a mapping; the case's own keys win; the case is the written-out one (same key)."""
    from afms_cli.inputs.expand import load_case
    from afms_cli.models.beam1d.case import Beam1DCase
    from afms_cli.engine.store import case_key

    text = """
fluid: &water {viscosity: 1 Pa*s, density: 1000 kg/m^3}
head: {radius: 25 um}
flagellum: {length: 250 um, diameter_ratio: 0.1}
material: {youngs_modulus: 200 MPa, density: 1200 kg/m^3, loss_factor: 0}
actuation: {frequency: 1.94 MHz, pressure: 60 kPa, head_motion: droplet-phi90}
series:
  - {label: water, set: {fluid.viscosity: 1 Pa*s}}
  - label: thicker
    set: {<<: {fluid.viscosity: 5 Pa*s, flagellum.length: 240 um}, flagellum.length: 250 um}
"""
    merged = load_case(write(tmp_path, text), Beam1DCase)
    plain = {key: value for key, value in copy.deepcopy(BEAM).items() if key != "numerics"}
    plain["fluid"] = {"viscosity": "1 Pa*s", "density": "1000 kg/m^3"}
    plain["series"] = [{"label": "water", "set": {"fluid.viscosity": "1 Pa*s"}},
                       {"label": "thicker", "set": {"fluid.viscosity": "5 Pa*s", "flagellum.length": "250 um"}}]
    expected = load_case(plain, Beam1DCase)
    assert case_key("beam1d", merged.identity()) == case_key("beam1d", expected.identity())
    assert merged.points[1].case.fluid.viscosity == 5.0 and merged.points[1].case.flagellum.length == 250e-6


def test_a_key_written_twice_is_refused_with_its_line(tmp_path, app):
    text = yaml.safe_dump(BEAM) + "fluid: {viscosity: 2 Pa*s}\n"
    refused(invoke(app, "beam1d", write(tmp_path, text), "--runs", tmp_path / "runs"), "key 'fluid' appears twice",
            tmp_path / "runs")


# ------------------------------------------------------------------------------ 2.2 unwritable --runs


def test_a_regular_file_as_runs_is_refused_before_any_work(tmp_path, app, monkeypatch):
    """Item 2.2: found before the solve (which never runs), exit 2."""
    never_solve(monkeypatch, "afms_cli.models.bar2d.solve", "afms_cli.models.bar2d.integrate:integrate")
    blocker = tmp_path / "runs-file"
    blocker.write_text("not a folder")
    for runs in (blocker, blocker / "below"):
        result = invoke(app, "bar2d", write(tmp_path, BAR), "--runs", runs)
        assert result.exit_code == 2, result.output
        errors = [line for line in result.stderr.splitlines() if line.startswith("error:")]
        assert len(errors) == 1 and f"--runs {runs}: cannot write runs there" in errors[0], result.stderr
        assert "runs-file is a file, not a folder" in errors[0]
    assert blocker.read_text() == "not a folder"


def test_a_read_only_runs_folder_is_refused_before_any_work(tmp_path, app, monkeypatch):
    if os.geteuid() == 0:
        pytest.skip("root writes into read-only folders (the read-only filesystem test covers root)")
    never_solve(monkeypatch, "afms_cli.models.beam1d.solve")
    runs = tmp_path / "runs"
    runs.mkdir()
    runs.chmod(0o555)
    try:
        refused(invoke(app, "beam1d", write(tmp_path, BEAM), "--runs", runs), "cannot write runs there", runs)
    finally:
        runs.chmod(0o755)


def test_a_read_only_filesystem_is_refused_before_any_work(tmp_path, app, monkeypatch):
    """A folder on a filesystem nobody may write (sysfs or procfs here; skipped where none is read-only)."""
    candidates = [Path("/sys/afms-runs-test"), Path("/proc/afms-runs-test")]
    target = None
    for candidate in candidates:
        try:
            candidate.mkdir()
        except OSError:
            target = candidate
            break
        candidate.rmdir()
    if target is None:
        pytest.skip("no read-only filesystem here")
    never_solve(monkeypatch, "afms_cli.models.bar2d.solve", "afms_cli.models.bar2d.integrate:integrate")
    result = invoke(app, "bar2d", write(tmp_path, BAR), "--runs", target)
    assert result.exit_code == 2 and "cannot write runs there" in result.stderr, result.output


def test_a_sweep_to_an_unwritable_store_is_refused_before_any_point(tmp_path, app, monkeypatch):
    never_solve(monkeypatch, "afms_cli.models.beam1d.solve", "afms_cli.models.beam1d.block:solve_block")
    blocker = tmp_path / "runs"
    blocker.write_text("")
    result = invoke(app, "sweep", write(tmp_path, SWEEP), "--runs", blocker, "--jobs", "1")
    assert result.exit_code == 2 and "is a file, not a folder" in result.stderr, result.output


# ------------------------------------------------------------------------------------- 2.3 not UTF-8


@pytest.mark.parametrize("content", [("title: caf\xe9\n" + yaml.safe_dump(BEAM)).encode("latin-1"),
                                     bytes(range(256))], ids=["latin-1", "binary"])
def test_a_case_file_that_is_not_utf8_is_refused(tmp_path, app, content):
    path = tmp_path / "case.yaml"
    path.write_bytes(content)
    refused(invoke(app, "beam1d", path, "--runs", tmp_path / "runs"), "is not UTF-8 text (byte", tmp_path / "runs")
    from afms_cli import api

    with pytest.raises(CaseError, match="is not UTF-8 text"):  # the Python API raises the same CaseError
        api.beam1d(path, runs_root=tmp_path / "runs")


def test_a_byte_order_mark_is_accepted(tmp_path):
    from afms_cli.inputs.files import read_yaml

    path = tmp_path / "case.yaml"
    path.write_bytes(b"\xef\xbb\xbf" + yaml.safe_dump(BEAM).encode())
    assert read_yaml(path) == BEAM


# ------------------------------------------------------------------------ 2.4 and 2.5 absurd magnitudes


def _overflowing(command: str, base: dict, section: str, key: str, value: str) -> tuple[str, dict]:
    raw = copy.deepcopy(base)
    raw.setdefault(section, {})[key] = value
    return command, raw


@pytest.mark.parametrize("command, raw, parameters, implausible", [
    (*_overflowing("beam1d", BEAM, "flagellum", "length", "1e300 m"), "L=1e+300 m", "flagellum.length = 1e+300 m"),
    ("beam1d", {"groups": {"Sp": 2, "omega_ns": 1e300, "gamma": 0, "xi0a": 1e-3, "theta0a": 0, "phi_h": "180 deg"}},
     "omega_ns=1e+300", "groups.omega_ns"),
    (*_overflowing("bar2d", BAR, "material", "youngs_modulus", "1e300 Pa"), "E=1e+300 Pa",
     "material.youngs_modulus = 1e+300 Pa"),
], ids=["beam1d length", "resonance index", "bar2d modulus"])
def test_an_absurd_magnitude_that_overflows_fails_clearly(tmp_path, app, command, raw, parameters, implausible):
    """Item 2.4: overflow inside the solver is a clear failure (exit 1) with the case's parameters and the
    implausible value, and no numpy warning on stderr."""
    line = refused(invoke(app, command, write(tmp_path, raw), "--runs", tmp_path / "runs"), parameters,
                   tmp_path / "runs", code=1)
    assert f"implausible input: {implausible}" in line


def test_an_absurd_angle_is_refused(tmp_path, app):
    """Item 2.4: 1e300 deg has no direction in floating point (its spacing there is 1e284 deg): refused."""
    raw = {**copy.deepcopy(BAR), "initial": {"angle": "1e300 deg"}}
    refused(invoke(app, "bar2d", write(tmp_path, raw), "--runs", tmp_path / "runs"),
            "initial.angle: must be <= 1e+09 deg, got 1e+300 deg (beyond it a double cannot place the direction)",
            tmp_path / "runs")


def test_a_heave_larger_than_the_flagellum_is_refused(tmp_path, app):
    """Item 2.5: the model is meaningless there (bar2d's target and beam1d's prescribed heave)."""
    raw = copy.deepcopy(BAR)
    raw["actuation"]["target_y0a"] = "1 m"
    refused(invoke(app, "bar2d", write(tmp_path, raw), "--runs", tmp_path / "runs"), "target_y0a", tmp_path / "runs")
    beam = copy.deepcopy(BEAM)
    beam["actuation"] = {"frequency": "1.94 MHz", "head_motion": {"y0a": "1 mm"}}
    refused(invoke(app, "beam1d", write(tmp_path, beam, "beam.yaml"), "--runs", tmp_path / "runs"),
            "head_motion.y0a (0.001 m) must be below flagellum.length", tmp_path / "runs")
    groups = {"groups": {"Sp": 2, "omega_ns": 0, "xi0a": 1.5, "theta0a": 0}}
    refused(invoke(app, "beam1d", write(tmp_path, groups, "groups.yaml"), "--runs", tmp_path / "runs"),
            "groups.xi0a", tmp_path / "runs")


def test_an_implausible_but_finite_modulus_runs_with_a_warning(tmp_path, app):
    """Item 2.5: E = 1e300 Pa on a beam is finite arithmetic, so it runs, and says what looks wrong."""
    raw = copy.deepcopy(BEAM)
    raw["material"]["youngs_modulus"] = "1e300 Pa"
    runs = tmp_path / "runs"
    result = invoke(app, "beam1d", write(tmp_path, raw), "--runs", runs, "--json")
    assert result.exit_code == 0, result.output
    assert "warning: [implausible_value] material.youngs_modulus = 1e+300 Pa" in result.stderr
    assert not any(noise in result.stderr for noise in LIBRARY_NOISE), result.stderr
    payload = json.loads(result.stdout)
    assert [w["bound"] for w in payload["warnings"]].count("implausible_value") == 1


def test_an_implausible_viscosity_is_named(tmp_path, app):
    raw = copy.deepcopy(BEAM)
    raw["fluid"]["viscosity"] = "1e-300 Pa*s"
    result = invoke(app, "beam1d", write(tmp_path, raw), "--runs", tmp_path / "runs")
    assert result.exit_code == 0, result.output
    assert "[implausible_value] fluid.viscosity = 1e-300 Pa*s" in result.stderr


def test_plausibility_ranges_cover_every_quantity_kind_of_the_cases():
    """Every dimensional quantity kind used by a case model has a plausible range (or is deliberately free)."""
    from afms_cli.schema import quantities

    free = {"heave coefficient K_u", "pitch coefficient K_theta", "magnetic field", "magnetic moment", "position",
            "turn rate (angle per period)", "number"}
    kinds = set()
    from afms_cli.models.bar2d.case import Bar2DCase
    from afms_cli.models.beam1d.case import Beam1DCase
    from afms_cli.models.head.case import HeadCase
    from afms_cli.workflows.steer.case import SteerFile

    def walk(cls, seen):
        import typing

        from pydantic import BaseModel

        for field in cls.model_fields.values():
            pending = [field.annotation, *field.metadata]
            while pending:
                item = pending.pop()
                if isinstance(item, quantities.QuantityInfo):
                    kinds.add(item.kind)
                for meta in getattr(item, "__metadata__", ()):
                    pending.append(meta)
                pending.extend(typing.get_args(item))
                if isinstance(item, type) and issubclass(item, BaseModel) and item not in seen:
                    seen.add(item)
                    walk(item, seen)

    for model in (HeadCase, Beam1DCase, Bar2DCase, SteerFile):
        walk(model, set())
    assert kinds - free <= set(quantities.PLAUSIBLE_RANGES), kinds - free - set(quantities.PLAUSIBLE_RANGES)


# ------------------------------------------------------------------------------- 2.6 to 2.9 one by one


def test_a_steering_schedule_that_drives_nothing_is_refused(tmp_path, app, monkeypatch):
    """Item 2.6: acoustic_force 0 uN throughout, and nothing else."""
    never_solve(monkeypatch, "afms_cli.models.bar2d.solve", "afms_cli.models.bar2d.integrate:integrate")
    swimmer = copy.deepcopy(BAR)
    spec = {"swimmer": swimmer, "periods": 3,
            "schedule": [{"actuator": "acoustic_force", "periods": [0, 3], "value": "0 uN"},
                         {"actuator": "acoustic_angle", "periods": [0, 3], "value": "90 deg"}]}
    refused(invoke(app, "steer", write(tmp_path, spec), "--runs", tmp_path / "runs"),
            "schedule: nothing drives the swimmer: schedule[0] is 0 throughout",
            tmp_path / "runs")


def test_a_reversed_colour_range_is_refused_before_any_point(tmp_path, app, monkeypatch):
    """Item 2.7: refused when the file is read, not after the whole sweep."""
    never_solve(monkeypatch, "afms_cli.models.beam1d.solve", "afms_cli.models.beam1d.block:solve_block")
    spec = {**SWEEP, "report": [{"kind": "contour", "x": "omega_ns", "y": "Sp", "value": "V_cs_1e6", "colour": "log",
                                 "colour_range": [10, 0.001]}]}
    refused(invoke(app, "sweep", write(tmp_path, spec), "--runs", tmp_path / "runs"),
            "report[0]: colour_range [10, 0.001] must be [low, high] with high > low", tmp_path / "runs")
    spec["report"][0]["colour_range"] = [0, 10]
    refused(invoke(app, "sweep", write(tmp_path, spec), "--runs", tmp_path / "runs"), "a log colour scale needs low > 0",
            tmp_path / "runs")


DMA_HEADER = "T_C,f_Hz,E_storage_Pa,tan_delta\n"


def dma_rows(frequencies=(0.1, 1.0, 10.0), temperatures=(5, 15, 25)) -> list[str]:
    return [f"{T},{f},{1e7 * (1 + 0.1 * T) * f ** 0.2:.6g},0.1" for T in temperatures for f in frequencies]


@pytest.mark.parametrize("rows, message", [
    (dma_rows() + [dma_rows()[4]], "row 10, column f_Hz: repeats row 5's measurement at T_C = 15, f_Hz = 1.0"),
    (dma_rows(frequencies=(1.0, 10.0)), "column f_Hz: the sweep at 5 degC has 2 distinct frequencies"),
], ids=["duplicate row", "two frequencies per temperature"])
def test_dma_tables_that_cannot_fix_the_shifts_are_refused(tmp_path, app, rows, message):
    """Item 2.8: a repeated row moved C1 and C2 silently; two frequencies per sweep gave 'Singular matrix'."""
    (tmp_path / "dma.csv").write_text(DMA_HEADER + "\n".join(rows) + "\n")
    path = write(tmp_path, {"dma": {"table": "dma.csv", "degree": 2}}, "m.yaml")
    line = refused(invoke(app, "compare-exp", path, "--runs", tmp_path / "runs"), message, tmp_path / "runs")
    assert "dma.csv" in line


def test_an_unreachable_dask_scheduler_is_bad_input(tmp_path, app):
    """Item 2.9: exit 2 naming the option, nothing written (it waits for the connection timeout, 10 s; the
    only test of it, to keep the suite short)."""
    pytest.importorskip("distributed")
    result = invoke(app, "sweep", write(tmp_path, SWEEP), "--runs", tmp_path / "runs", "--backend", "dask",
                    "--scheduler", "tcp://127.0.0.1:9")
    refused(result, "--scheduler tcp://127.0.0.1:9: cannot connect to a Dask scheduler", tmp_path / "runs")


def test_a_beta_regression_of_cases_given_by_their_bending_stiffness_is_refused(tmp_path, app, monkeypatch):
    """beta = mu f / E has no E when a case gives E I (flagellum.bending_stiffness): refused before any solve."""
    never_solve(monkeypatch, "afms_cli.models.bar2d.solve", "afms_cli.models.bar2d.integrate:integrate")
    base = copy.deepcopy(BAR)
    base["material"] = {"viscosity": "10 Pa*s"}
    base["flagellum"]["bending_stiffness"] = "5.76e-14 N*m^2"
    (tmp_path / "fsi.csv").write_text("case,mu_Pa_s,V_ave_um_s\na,0.1,380\nb,0.2,300\n")
    fit = {"base": base, "fsi": {"table": "fsi.csv", "columns": {"mu_Pa_s": "fluid.viscosity"}},
           "fit": {"mode": "per_case"}, "regression": [{"name": "b", "x": "beta", "form": "linear", "points": "fits"}]}
    refused(invoke(app, "fitk", write(tmp_path, fit, "fit.yaml"), "--runs", tmp_path / "runs"),
            "regression[0] (b): x = beta is mu f / E, and case 'a' gives flagellum.bending_stiffness", tmp_path / "runs")


@pytest.mark.parametrize("options, message", [
    (("--jobs", "0"), "jobs (--jobs): must be >= 1, got 0"),
    (("--backend", "spark"), "backend (--backend): must be one of loky, dask, got 'spark'"),
], ids=["no workers", "unknown backend"])
def test_bad_sweep_options_are_refused(tmp_path, app, options, message):
    refused(invoke(app, "sweep", write(tmp_path, SWEEP), "--runs", tmp_path / "runs", *options), message,
            tmp_path / "runs")


def test_a_report_on_a_value_no_point_has_is_named(tmp_path, app):
    """thrust_N is reported by tethered runs only: a sweep of free runs drawing it warns instead of a blank plot."""
    spec = {"command": "bar2d", "base": copy.deepcopy(BAR),
            "axes": [{"parameter": "fluid.viscosity", "values": ["0.1 Pa*s", "0.2 Pa*s"]}],
            "report": [{"kind": "lines", "x": "fluid.viscosity", "value": "thrust_N"}]}
    result = invoke(app, "sweep", write(tmp_path, spec), "--runs", tmp_path / "runs", "--jobs", "1")
    assert result.exit_code == 0, result.output
    assert "warning: [empty_report] report[0] (thrust_N): no point of the sweep has this value" in result.stderr


NAVIGATION = {"waypoints": [["-300 um", "0 um"]], "acoustic_force": "4 uN", "arrival_radius": "40 um"}


@pytest.mark.parametrize("spec, message", [
    ({"navigation": {**NAVIGATION, "actuators": "acoustic+magnetic", "field_strength": "10 mT"}},
     "navigation with actuators acoustic+magnetic needs magnet and navigation.field_strength"),
    ({"navigation": {**NAVIGATION, "actuators": "acoustic"},
      "schedule": [{"actuator": "acoustic_angle", "periods": [0, 3], "value": "90 deg"}]},
     "navigation commands acoustic_angle: remove them from the schedule"),
    ({"schedule": [{"actuator": "field_angle", "periods": [0, 3], "value": "90 deg"}]},
     "act on a magnet: give magnet"),
], ids=["magnetic without a magnet", "a commanded angle scheduled", "a field without a magnet"])
def test_bad_navigation_is_refused(tmp_path, app, monkeypatch, spec, message):
    never_solve(monkeypatch, "afms_cli.models.bar2d.integrate:integrate")
    spec = {"swimmer": copy.deepcopy(BAR), "periods": 3, **spec}
    refused(invoke(app, "steer", write(tmp_path, spec), "--runs", tmp_path / "runs"), message, tmp_path / "runs")


# --------------------------------------------------------------------------------------- 2.11 messages


def test_one_problem_gives_one_line_with_bracketed_paths(tmp_path, app):
    """Item 2.11: `num: 0` no longer adds 'axes.0.values: Input should be a valid list'."""
    spec = copy.deepcopy(SWEEP)
    spec["axes"][0]["values"] = {"start": 1, "stop": 3, "num": 0}
    refused(invoke(app, "sweep", write(tmp_path, spec), "--runs", tmp_path / "runs"),
            "axes[0].values.num: Input should be greater than or equal to 2", tmp_path / "runs")


def test_series_and_schedule_problems_name_their_index(tmp_path, app):
    raw = {**copy.deepcopy(BEAM), "series": [{"label": "a", "set": {"flagellum.length": "240 um"}},
                                               {"label": "b", "set": {"flagellum.lenght": "240 um"}}]}
    refused(invoke(app, "beam1d", write(tmp_path, raw), "--runs", tmp_path / "runs"), "series[1].set: unknown field",
            tmp_path / "runs")
    spec = {"swimmer": copy.deepcopy(BAR), "periods": 3,
            "schedule": [{"actuator": "acoustic_force", "periods": [0, 3], "value": "4 uN"},
                         {"actuator": "acoustic_force", "periods": [2, 3], "value": "4 uN"}]}
    refused(invoke(app, "steer", write(tmp_path, spec, "steer.yaml"), "--runs", tmp_path / "runs"),
            "schedule[0] and schedule[1]: acoustic_force segments", tmp_path / "runs")


def test_another_commands_case_is_named_in_one_line(tmp_path, app):
    """Item 2.11: a beam1d case as a fit's base (or given to bar2d) is said to be one, in one line."""
    beam = write(tmp_path, BEAM, "beam.yaml")
    fit = {"base": "beam.yaml", "fsi": {"table": str(REPO / "configs" / "fsi" / "sec4-2.csv"),
                                        "columns": {"L_um": "flagellum.length"}}, "fit": {"mode": "per_case"}}
    refused(invoke(app, "fitk", write(tmp_path, fit, "fit.yaml"), "--runs", tmp_path / "runs"),
            "base: this is an afms beam1d case, not an afms bar2d case", tmp_path / "runs")
    refused(invoke(app, "bar2d", beam, "--runs", tmp_path / "runs"), "this is an afms beam1d case", tmp_path / "runs")
    refused(invoke(app, "beam1d", write(tmp_path, BAR, "bar.yaml"), "--runs", tmp_path / "runs"),
            "this is an afms bar2d case, not an afms beam1d case", tmp_path / "runs")


# ----------------------------------------------------------------------------------- 2.12 stderr noise


def test_solver_steps_are_shown_only_with_verbose(tmp_path, app):
    """Item 2.12: beam1d's `modes N -> M` lines are solver steps, printed with --verbose only."""
    raw = copy.deepcopy(BEAM)
    raw["numerics"] = {"modes": "auto"}
    path = write(tmp_path, raw)
    quiet = invoke(app, "beam1d", path, "--runs", tmp_path / "runs")
    assert quiet.exit_code == 0 and "modes" not in quiet.stderr, quiet.stderr
    verbose = invoke(app, "beam1d", path, "--runs", tmp_path / "runs", "--force", "--verbose")
    assert verbose.exit_code == 0 and re.search(r"^modes \d+ -> \d+: relative change", verbose.stderr, re.M), \
        verbose.stderr


def test_a_tethered_fit_base_is_refused(tmp_path, app, monkeypatch):
    """A held root does not swim: fitk fits K to free-swimming velocities (it failed after 8 solves before)."""
    never_solve(monkeypatch, "afms_cli.models.bar2d.solve", "afms_cli.models.bar2d.integrate:integrate")
    base = copy.deepcopy(BAR)
    base["actuation"] = {"frequency": "1000 Hz", "head_motion": {"y0a": "20 um", "tethered": True}}
    (tmp_path / "fsi.csv").write_text("case,mu_Pa_s,V_ave_um_s\na,0.1,380\n")
    fit = {"base": base, "fsi": {"table": "fsi.csv", "columns": {"mu_Pa_s": "fluid.viscosity"}}}
    refused(invoke(app, "fitk", write(tmp_path, fit, "fit.yaml"), "--runs", tmp_path / "runs"),
            "base.actuation.head_motion.tethered: a held root does not swim", tmp_path / "runs")


def test_a_scan_may_pass_through_zero_forcing(tmp_path, app):
    """V(F) through the origin: a point at F = 0 is at rest (V = 0, settled), only a whole unforced case is refused."""
    raw = {**copy.deepcopy(BAR), "scan": {"parameter": "actuation.force_y.amplitude", "values": ["0 uN", "1 uN"]}}
    result = invoke(app, "bar2d", write(tmp_path, raw), "--runs", tmp_path / "runs", "--json")
    assert result.exit_code == 0, result.output
    points = json.loads(result.stdout)["points"]
    assert points[0]["V_ave_um_s"] == 0.0 and points[0]["settled"] and points[1]["V_ave_um_s"] > 0
    assert "unsettled" not in result.stderr


def test_a_bar2d_case_with_no_forcing_is_refused(tmp_path, app):
    """Item 2.12: no force, torque, head motion or flow gave an incoherent 'unsettled' warning; now refused."""
    raw = copy.deepcopy(BAR)
    raw["actuation"] = {"frequency": "1000 Hz"}
    refused(invoke(app, "bar2d", write(tmp_path, raw), "--runs", tmp_path / "runs"), "actuation",
            tmp_path / "runs")


def test_an_interrupted_joblib_map_closes_without_the_cancelled_warning():
    """Item 2.12: joblib warns 'N tasks ... have been cancelled' when its generator is closed early."""
    from joblib import Parallel, delayed

    from afms_cli.engine.parallel import quietly_closed

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        results = quietly_closed(Parallel(n_jobs=2, backend="loky", return_as="generator")(
            delayed(time.sleep)(0.2) for _ in range(8)))
        next(results)
        results.close()
    assert not [w for w in caught if "cancelled" in str(w.message)], [str(w.message) for w in caught]


def test_ctrl_c_in_a_sweep_prints_one_line_and_exit_130(tmp_path):
    """Item 2.12 end to end: SIGINT to a running sweep; its stderr has the resume hint and no joblib warning."""
    spec = {**copy.deepcopy(SWEEP), "route": "point", "chunk_points": 1,
            "axes": [{"parameter": "Sp", "values": {"start": 1, "stop": 8, "num": 40}}]}
    path = write(tmp_path, spec)
    env = {**os.environ, "PYTHONPATH": str(REPO)}
    process = subprocess.Popen([sys.executable, "-m", "afms_cli", "sweep", str(path), "--runs", str(tmp_path / "runs"),
                                "--jobs", "2"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, env=env)
    deadline = time.monotonic() + 120
    while not list((tmp_path / "runs" / "sweep").glob(".partial-*/chunk-*.parquet")) and time.monotonic() < deadline:
        if process.poll() is not None:
            break
        time.sleep(0.05)
    process.send_signal(signal.SIGINT)
    _, stderr = process.communicate(timeout=120)
    text = stderr.decode()
    if process.returncode == 0:
        pytest.skip("the sweep finished before the interrupt")
    assert process.returncode == 130, text
    assert "interrupted; the finished chunks are stored" in text
    assert "cancelled" not in text and "Traceback" not in text and "Warning" not in text, text
