"""afms sweep: the block route against the point route and the exact solution, resume after kills,
concurrent processes, failed points, bad sweep files, the CLI's JSON, optimisation and Dask."""

from __future__ import annotations

import copy
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from typer.testing import CliRunner

from afms_cli import api
from afms_cli.cli import build_app
from afms_cli.errors import CaseError, SolverError
from tests.helpers import INITIAL_SWIMMER, REPO, SEED
from tests.helpers import write_yaml as write

GROUPS = {"Sp": 5, "omega_ns": 298, "gamma": 0, "xi0a": 1e-4, "theta0a": 1e-4, "phi_h": "180 deg"}


def grid_sweep(**extra) -> dict:
    sweep = {
        "command": "beam1d",
        "base": {"groups": dict(GROUPS), "numerics": {"modes": 30}},
        "axes": [
            {"parameter": "Sp", "values": [0.5, 3, 8]},
            {"parameter": "omega_ns", "values": [0, 50, 298, 700]},
            {"parameter": "gamma", "values": [0, 0.01]},
        ],
    }
    sweep.update(extra)
    return sweep


def table_of(run) -> pd.DataFrame:
    return run.table("sweep")


# ------------------------------------------------------------------------------------ cross routes


def test_block_route_equals_point_route(tmp_path):
    block = api.sweep(grid_sweep(), runs_root=tmp_path, jobs=1)
    point = api.sweep(grid_sweep(route="point"), runs_root=tmp_path, jobs=1)
    assert block.result["route"]["route"].startswith("block")
    assert point.result["route"]["route"].startswith("beam1d solve_point")
    a, b = table_of(block), table_of(point)
    assert len(a) == len(b) == 24
    assert a["point"].tolist() == list(range(24))
    # the same modal systems solved in batches and one by one (other BLAS/LAPACK orderings): round-off times
    # their conditioning (measured 9e-14)
    np.testing.assert_allclose(a["V_cs"], b["V_cs"], rtol=1e-10, atol=1e-22)
    np.testing.assert_allclose(a["max_slope_rad"], b["max_slope_rad"], rtol=1e-10)
    # C order: the last axis (gamma) varies fastest
    assert a["groups.gamma"].tolist()[:4] == [0.0, 0.01, 0.0, 0.01]


def test_block_route_converges_to_the_exact_solution(tmp_path):
    """Modes chosen by the block planner (auto, rtol 1e-6) against the exact closed form route."""
    sweep = {
        "command": "beam1d",
        "base": {"groups": dict(GROUPS), "numerics": {"rtol": 1e-6}},
        "axes": [{"parameter": "Sp", "values": {"start": 1, "stop": 12, "num": 12}},
                 {"parameter": "omega_ns", "values": {"start": 0, "stop": 1400, "num": 57}}],
    }
    modal = api.sweep(sweep, runs_root=tmp_path, jobs=1)
    exact_sweep = copy.deepcopy(sweep)
    exact_sweep["base"]["numerics"] = {"method": "exact"}
    exact = api.sweep(exact_sweep, runs_root=tmp_path, jobs=1)
    route = modal.result["route"]
    assert route["modes_converged"] and route["modal_rel_change"] <= 1e-6  # the planner's own criterion (rtol)
    assert route["modes"] <= 120  # cost guard: the planner stops at its cap
    V_modal, V_exact = table_of(modal)["V_cs"].to_numpy(), table_of(exact)["V_cs"].to_numpy()
    slope = table_of(exact)["max_slope_rad"].to_numpy()
    inside = slope <= 0.25  # the linear beam's validity, where convergence is judged
    assert inside.sum() > 100
    assert np.max(np.abs(V_modal - V_exact)[inside]) <= 1e-4 * np.max(np.abs(V_exact[inside]))


def test_massless_row_is_the_hyper_diffusion_solution(tmp_path):
    """omega_ns = 0, gamma = 0: the block route against the exact route's massless limit (Sec 3.7)."""
    from afms_cli.physics import cantilever, propulsion, uniform

    Sp = np.array([0.5, 2.0, 5.0, 10.0, 20.0])
    sweep = {"command": "beam1d", "base": {"groups": {**GROUPS, "omega_ns": 0}, "numerics": {"modes": 60}},
             "axes": [{"parameter": "Sp", "values": Sp.tolist()}]}
    V_block = table_of(api.sweep(sweep, runs_root=tmp_path, jobs=1))["V_cs"].to_numpy()
    X, w = cantilever.gauss_legendre_unit(600)
    xi, dxi = uniform.exact_profile(Sp**4, 0.0, 0.0, 1e-4, -1e-4 + 0j, X)
    V_exact = propulsion.motility(propulsion.mean_thrust_kernel(2j * np.pi * xi, dxi), w)
    # the 60-mode truncation error: 1.6e-6 at S_p = 20 (n^-5.5 convergence, test_uniform), the same on any machine
    np.testing.assert_allclose(V_block, V_exact, rtol=1e-5)


# ----------------------------------------------------------------------------- store, resume, locks


def point_sweep() -> dict:
    """A sweep of 48 point-route cases (about 20 ms each), in chunks of two points."""
    return {
        "title": "kill test",
        "command": "beam1d",
        "base": {"groups": dict(GROUPS)},
        "axes": [{"parameter": "Sp", "values": {"start": 1, "stop": 8, "num": 6}},
                 {"parameter": "omega_ns", "values": {"start": 280, "stop": 320, "num": 8}}],
        "route": "point",
        "chunk_points": 2,
    }


def afms_process(path: Path, runs: Path, *extra: str) -> subprocess.Popen:
    env = {**os.environ, "PYTHONPATH": str(REPO)}
    return subprocess.Popen([sys.executable, "-m", "afms_cli", "sweep", str(path), "--runs", str(runs), *extra],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, env=env)


def stored_chunks(runs: Path) -> int:
    """Chunks stored so far under runs/sweep's partial folders, read while a sweep may be renaming one."""
    for _ in range(50):
        try:
            return sum(len(list(partial.glob("chunk-*.parquet"))) for partial in (runs / "sweep").glob(".partial-*"))
        except FileNotFoundError:  # a folder vanished between listing and reading it (the sweep finished it)
            time.sleep(0.01)
    raise RuntimeError("runs/sweep kept changing while being counted")


def test_killed_five_times_then_resumed_gives_the_uninterrupted_table(tmp_path):
    path = write(tmp_path, point_sweep())
    reference = table_of(api.sweep(path, runs_root=tmp_path / "reference", jobs=1))
    runs = tmp_path / "runs"
    rng = np.random.default_rng(SEED)
    stored = []
    for kill in range(5):
        before = stored_chunks(runs)
        process = afms_process(path, runs, "--jobs", "2" if kill == 2 else "1")
        deadline = time.monotonic() + 60
        while stored_chunks(runs) <= before and process.poll() is None and time.monotonic() < deadline:
            time.sleep(0.02)  # until this run has stored a chunk of its own
        time.sleep(float(rng.uniform(0.0, 0.4)))  # then a random moment
        process.send_signal(signal.SIGKILL)
        process.wait()
        stored.append(stored_chunks(runs))
    resumed = api.sweep(path, runs_root=runs, jobs=1)
    assert resumed.result["points_cached"] > 0, stored  # it did resume from stored chunks
    assert resumed.result["points_computed"] + resumed.result["points_cached"] == 48
    pd.testing.assert_frame_equal(table_of(resumed), reference)
    leftovers = [p.name for p in (runs / "sweep").iterdir()
                 if p.name not in (".locks", ".points", resumed.run_dir.name)]
    assert leftovers == []


def test_two_processes_at_once_leave_one_consistent_result(tmp_path):
    path = write(tmp_path, point_sweep())
    runs = tmp_path / "runs"
    processes = [afms_process(path, runs, "--jobs", "1", "--json") for _ in range(2)]
    outputs = [process.communicate(timeout=300) for process in processes]
    assert [process.returncode for process in processes] == [0, 0], outputs
    payloads = [json.loads(out) for out, _ in outputs]
    assert payloads[0]["run_dir"] == payloads[1]["run_dir"]
    assert sorted(payload["points_computed"] for payload in payloads) == [0, 48]  # the second waited
    folders = [p for p in (runs / "sweep").iterdir() if p.name not in (".locks", ".points")]
    assert len(folders) == 1
    reference = table_of(api.sweep(path, runs_root=tmp_path / "reference", jobs=1))
    pd.testing.assert_frame_equal(pd.read_parquet(payloads[0]["table"]), reference)


def test_interrupted_sweep_keeps_its_chunks_and_resumes(tmp_path, monkeypatch):
    import afms_cli.workflows.sweep.chunks as chunks_module

    original, calls = chunks_module.point_task, {"n": 0}

    def interrupted(*args):
        calls["n"] += 1
        if calls["n"] == 4:
            raise KeyboardInterrupt
        return original(*args)

    monkeypatch.setattr(chunks_module, "point_task", interrupted)
    with pytest.raises(KeyboardInterrupt):
        api.sweep(point_sweep(), runs_root=tmp_path, jobs=1)
    monkeypatch.setattr(chunks_module, "point_task", original)
    partial = next((tmp_path / "sweep").glob(".partial-*"))
    assert len(list(partial.glob("chunk-*.parquet"))) == 3
    resumed = api.sweep(point_sweep(), runs_root=tmp_path, jobs=1)
    assert (resumed.result["points_cached"], resumed.result["points_computed"]) == (6, 42)
    again = api.sweep(point_sweep(), runs_root=tmp_path, jobs=1)
    assert again.cached and again.result["points_computed"] == 0 and again.result["points_cached"] == 48


def test_parallel_run_equals_serial_run(tmp_path):
    serial = table_of(api.sweep(point_sweep(), runs_root=tmp_path / "a", jobs=1))
    parallel = table_of(api.sweep(point_sweep(), runs_root=tmp_path / "b", jobs=2))
    pd.testing.assert_frame_equal(serial, parallel)


# --------------------------------------------------------------------------------- failed points


def test_a_failed_point_is_recorded_and_the_sweep_goes_on(tmp_path, monkeypatch):
    import afms_cli.models.beam1d.solve as beam1d

    original = beam1d.solve_point

    def fragile(case, progress=lambda m: None):
        if case.groups.Sp == 3.0 and case.groups.omega_ns == 298.0:
            raise SolverError("beam1d failed (LinAlgError: singular) [S_p=3, omega_ns=298]")
        return original(case, progress)

    monkeypatch.setattr(beam1d, "solve_point", fragile)
    path = write(tmp_path, grid_sweep(route="point"))
    result = CliRunner().invoke(build_app(), ["sweep", str(path), "--runs", str(tmp_path / "runs"), "--jobs", "1",
                                              "--json"])
    assert result.exit_code == 3, result.output
    payload = json.loads(result.stdout)
    assert payload["points_failed"] == 2  # gamma = 0 and 0.01
    assert payload["failed"][0]["groups.Sp"] == 3.0 and "singular" in payload["failed"][0]["error"]
    table = pd.read_parquet(payload["table"])
    bad = table[table["error"].notna()]
    assert len(bad) == 2 and bad["V_cs"].isna().all()
    assert table[table["error"].isna()]["V_cs"].notna().all() and len(table) == 24


def test_a_failing_block_is_redone_point_by_point(tmp_path, monkeypatch):
    import afms_cli.models.beam1d.block as block

    def broken(plan, columns):
        raise MemoryError("simulated")

    monkeypatch.setattr(block, "solve_block", broken)
    run = api.sweep(grid_sweep(), runs_root=tmp_path, jobs=1)
    assert run.result["points_failed"] == 0
    assert table_of(run)["V_cs"].notna().all()


# ---------------------------------------------------------------------------------- bad input


BAD_SWEEPS = {
    "unknown field path": (lambda s: s["axes"][0].update(parameter="groups.Spp"), "axes[0].parameter"),
    "unknown section path": (lambda s: s["axes"][0].update(parameter="flagellum.lenght"), "axes[0].parameter"),
    "empty axis": (lambda s: s["axes"][0].update(values=[]), "axes[0].values: empty"),
    "step of the wrong sign": (lambda s: s["axes"][1].update(values={"start": 0, "stop": 10, "step": -1}),
                               "axes[1].values.step"),
    "step not dividing": (lambda s: s["axes"][1].update(values={"start": 0, "stop": 10, "step": 3}),
                          "axes[1].values.step"),
    "num and step": (lambda s: s["axes"][1].update(values={"start": 0, "stop": 10, "step": 1, "num": 3}),
                     "axes[1].values"),
    "impossible value": (lambda s: s["axes"][0].update(values=[1, -2]), "axes[0].values[1]"),
    "log range from zero": (lambda s: s["axes"][1].update(values={"start": 0, "stop": 10, "num": 3,
                                                                  "spacing": "log"}), "log spacing"),
    "unknown key": (lambda s: s.update(axis=[]), "axis: unknown key"),
    "missing command": (lambda s: s.pop("command"), "command: missing"),
    "compare-exp runs its own file": (lambda s: s.update(command="compare-exp"), "runs its own file"),
    "command with its own file": (lambda s: s.update(command="fitk"), "runs its own file"),
    "zip of unequal axes": (lambda s: s.update(combine="zip"), "zip"),
    "duplicate axis": (lambda s: s["axes"].append({"parameter": "groups.Sp", "values": [1]}), "appears twice"),
    "report of an unswept column": (lambda s: s.update(report=[{"kind": "lines", "x": "flagellum.length"}]),
                                    "report[0].x"),
    "axes and optimise": (lambda s: s.update(optimise={"maximise": "V_cs", "parameters": [
        {"parameter": "Sp", "bounds": [1, 2]}]}), "not both"),
    "base with a scan": (lambda s: s["base"].update(scan={"parameter": "groups.Sp", "values": [1, 2]}), "base.scan"),
    "mixed list": (lambda s: s["axes"].append({"parameter": "numerics.modes", "values": [4, "auto"]}), "mixes"),
    "fractional integer range": (lambda s: s["axes"].append(
        {"parameter": "numerics.modes", "values": {"start": 4, "stop": 9, "num": 3}}), "whole numbers"),
    "bare angle step": (lambda s: s["axes"].append(
        {"parameter": "phi_h", "values": {"start": "0 deg", "stop": "180 deg", "step": 10}}), "angle step"),
    "unknown report value": (lambda s: s.update(report=[{"kind": "lines", "x": "Sp", "value": "V_cs_typo"}]),
                             "report[0].value"),
    "unknown objective": (lambda s: optimise_instead(s, "V_cs_typo"), "optimise.maximise"),
    "text objective": (lambda s: optimise_instead(s, "method"), "optimise.maximise"),
    "integer optimised field": (lambda s: optimise_instead(s, "V_cs", "numerics.modes", [4, 40]), "whole numbers"),
}


def optimise_instead(sweep: dict, objective: str, parameter: str = "Sp", bounds=(1, 2)) -> None:
    sweep.pop("axes")
    sweep["optimise"] = {"maximise": objective, "parameters": [{"parameter": parameter, "bounds": list(bounds)}]}


@pytest.mark.parametrize("problem", sorted(BAD_SWEEPS))
def test_bad_sweep_files_exit_2_naming_the_problem(tmp_path, problem):
    edit, expected = BAD_SWEEPS[problem]
    sweep = grid_sweep()
    edit(sweep)
    path = write(tmp_path, sweep)
    runs = tmp_path / "runs"
    result = CliRunner().invoke(build_app(), ["sweep", str(path), "--runs", str(runs)])
    assert result.exit_code == 2, result.output
    assert "Traceback" not in result.output
    assert expected in result.stderr, result.stderr
    assert all(line.startswith("error: ") for line in result.stderr.strip().splitlines())
    assert not runs.exists()


def test_group_axis_needs_a_base_given_by_groups(tmp_path):
    sweep = {"command": "beam1d", "base": copy.deepcopy(INITIAL_SWIMMER),
             "axes": [{"parameter": "Sp", "values": [1, 2]}]}
    with pytest.raises(CaseError, match="dimensionless group"):
        api.sweep(sweep, runs_root=tmp_path)
    assert not tmp_path.joinpath("sweep").exists()


def test_dimensional_axes_use_their_units(tmp_path):
    base = copy.deepcopy(INITIAL_SWIMMER)
    sweep = {"command": "beam1d", "base": base,
             "axes": [{"parameter": "flagellum.length", "values": {"start": "240 um", "stop": "0.26 mm", "num": 3}}]}
    run = api.sweep(sweep, runs_root=tmp_path, jobs=1)
    table = table_of(run)
    np.testing.assert_allclose(table["flagellum.length"], [240e-6, 250e-6, 260e-6])
    assert run.result["axes"][0]["unit"] == "m"
    single = api.beam1d(base, runs_root=tmp_path)  # the middle point is the base case itself
    assert table["v_um_s"][1] == pytest.approx(single.result["v_um_s"], rel=1e-12)  # the same solve


# ---------------------------------------------------------------------------------- CLI and JSON


def test_cli_json_reports_points_and_answers_from_the_store(tmp_path):
    path = write(tmp_path, grid_sweep())
    app, runs = build_app(), tmp_path / "runs"
    first = CliRunner().invoke(app, ["sweep", str(path), "--runs", str(runs), "--json", "--jobs", "1"])
    assert first.exit_code == 0, first.output
    payload = json.loads(first.stdout)
    assert {"points", "points_computed", "points_cached", "table"} <= set(payload)
    assert (payload["points"], payload["points_computed"], payload["points_cached"]) == (24, 24, 0)
    assert Path(payload["table"]).is_file()
    second = json.loads(CliRunner().invoke(app, ["sweep", str(path), "--runs", str(runs), "--json"]).stdout)
    assert second["cached"] and (second["points_computed"], second["points_cached"]) == (0, 24)
    human = CliRunner().invoke(app, ["sweep", str(path), "--runs", str(runs)])
    assert "24 points" in human.stdout and "answered from the run store" in human.stdout


def test_the_key_ignores_title_and_reports_but_not_values(tmp_path):
    first = api.sweep(grid_sweep(title="one"), runs_root=tmp_path, jobs=1)
    retitled = api.sweep(grid_sweep(title="two"), runs_root=tmp_path, jobs=1)
    assert retitled.cached and retitled.run_dir == first.run_dir
    other = grid_sweep()
    other["axes"][0]["values"] = [0.5, 3, 9]
    assert api.sweep(other, runs_root=tmp_path, jobs=1).run_dir != first.run_dir


# ---------------------------------------------------------------------------------- optimisation


def optimisation() -> dict:
    return {
        "command": "beam1d",
        "base": {"groups": dict(GROUPS), "numerics": {"modes": 24}},
        "optimise": {"maximise": "V_cs", "seed": 3, "generations": 4, "population": 4,
                     "parameters": [{"parameter": "Sp", "bounds": [2, 10]},
                                    {"parameter": "omega_ns", "bounds": [290, 310]}]},
    }


def test_optimisation_is_seeded_and_reports_its_history(tmp_path):
    first = api.sweep(optimisation(), runs_root=tmp_path / "a", jobs=1)
    second = api.sweep(optimisation(), runs_root=tmp_path / "b", jobs=2)
    optimum = first.result["optimum"]
    assert optimum == second.result["optimum"]
    assert optimum["evaluations"] <= (4 + 1) * 4 * 2  # (generations + 1) x population x parameters
    assert 2 <= optimum["parameters"]["groups.Sp"] <= 10 and 290 <= optimum["parameters"]["groups.omega_ns"] <= 310
    table = table_of(first)
    assert optimum["value"] == pytest.approx(table["V_cs"].max())
    history = first.table("history")
    assert list(history["generation"]) == list(range(1, len(history) + 1))
    assert np.all(np.diff(history["best"]) >= 0)  # the best so far never gets worse
    assert (first.run_dir / "optimum.yaml").is_file()
    rerun = api.beam1d(str(first.run_dir / "optimum.yaml"), runs_root=tmp_path / "c")
    assert rerun.result["V_cs"] == pytest.approx(optimum["value"], rel=1e-12)  # the same 12-digit case, solved again


def test_interrupted_optimisation_resumes_to_the_same_optimum(tmp_path, monkeypatch):
    import afms_cli.workflows.sweep.chunks as chunks_module

    reference = api.sweep(optimisation(), runs_root=tmp_path / "reference", jobs=1)
    original, calls = chunks_module.point_task, {"n": 0}

    def interrupted(*args):
        calls["n"] += 1
        if calls["n"] == 10:  # inside the third population (pieces of two trials)
            raise KeyboardInterrupt
        return original(*args)

    monkeypatch.setattr(chunks_module, "point_task", interrupted)
    with pytest.raises(KeyboardInterrupt):
        api.sweep(optimisation(), runs_root=tmp_path / "runs", jobs=1)
    monkeypatch.setattr(chunks_module, "point_task", original)
    resumed = api.sweep(optimisation(), runs_root=tmp_path / "runs", jobs=1)
    assert resumed.result["points_cached"] > 0
    assert resumed.result["optimum"] == reference.result["optimum"]
    pd.testing.assert_frame_equal(table_of(resumed), table_of(reference))


# ------------------------------------------------------------------------------------------ dask


def test_dask_backend_equals_the_local_run(tmp_path):
    distributed = pytest.importorskip("distributed")
    local = table_of(api.sweep(grid_sweep(), runs_root=tmp_path / "local", jobs=1))
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=False, dashboard_address=None) as cluster:
        remote = api.sweep(grid_sweep(), runs_root=tmp_path / "dask", backend="dask", scheduler=cluster.scheduler_address)
    pd.testing.assert_frame_equal(local, table_of(remote))


def test_dask_backend_without_a_scheduler_is_bad_input(tmp_path):
    with pytest.raises(CaseError, match="--scheduler"):
        api.sweep(grid_sweep(), runs_root=tmp_path, backend="dask")


# ------------------------------------------------------------------------- other commands, combine


def test_zip_combine_pairs_the_axes_and_base_may_be_a_path(tmp_path):
    base = write(tmp_path, {"groups": dict(GROUPS), "numerics": {"modes": 30}}, name="base.yaml")
    sweep = {"command": "beam1d", "base": "base.yaml", "combine": "zip",
             "axes": [{"parameter": "Sp", "values": [1, 2, 3]}, {"parameter": "omega_ns", "values": [10, 20, 30]}]}
    run = api.sweep(write(tmp_path, sweep), runs_root=tmp_path / "runs", jobs=1)
    table = table_of(run)
    assert table[["groups.Sp", "groups.omega_ns"]].values.tolist() == [[1, 10], [2, 20], [3, 30]]
    assert base.is_file()


def test_a_head_case_sweeps_through_its_point_route(tmp_path):
    sweep = {"command": "head",
             "base": {"fluid": {"viscosity": "0.02 Pa*s"},
                      "actuation": {"frequency": "1 MHz", "pressure": "60 kPa", "head_motion": "droplet-phi90"}},
             "axes": [{"parameter": "actuation.pressure", "values": {"start": "60 kPa", "stop": "300 kPa", "num": 5}}]}
    run = api.sweep(sweep, runs_root=tmp_path, jobs=1)
    table = table_of(run)
    assert run.result["route"]["route"].startswith("head solve_point")
    np.testing.assert_allclose(table["y0a_m"], 0.419e-6 * table["actuation.pressure"] / 1e6, rtol=1e-9)  # Eq 3.2, closed form


# ------------------------------------------------------------------------------------ reductions


def test_band_reduction_interpolates_its_edges():
    from afms_cli.workflows.sweep.report import widest_bands

    x = np.linspace(0, 10, 101)
    frame = pd.DataFrame({"x": np.tile(x, 2), "line": np.repeat([1.0, 2.0], x.size),
                          "v": np.concatenate([4 - (x - 5) ** 2, 1 - (x - 5) ** 2])})
    result = widest_bands(frame, "x", "v", 0.0, "line")
    first, second = result["bands"]
    assert first["low"] == pytest.approx(3.0, abs=2e-3) and first["high"] == pytest.approx(7.0, abs=2e-3)
    assert second["width"] == pytest.approx(2.0, abs=2e-3)
    assert result["widest"]["line"] == 1.0


def test_band_reduction_takes_the_largest_value_over_the_other_axes():
    """Regression test for issue #14's plot review: with a third axis the rows of every value of it were
    sorted into one run along x, so a band reported 292-306 where the plotted maxima were above from 290."""
    from afms_cli.workflows.sweep.report import widest_bands

    x = np.linspace(280, 320, 41)
    low = 1 - ((x - 300) / 10) ** 2  # above 0 on 290-310
    frame = pd.DataFrame({"x": np.tile(x, 2), "other": np.repeat([0.0, 1.0], x.size),
                          "v": np.concatenate([low, low - 5.0])})
    band = widest_bands(frame, "x", "v", 0.0, None)["bands"][0]
    assert band["low"] == pytest.approx(290.0) and band["high"] == pytest.approx(310.0)  # exact: linear crossing


def test_power_law_fit_recovers_the_exponent():
    from afms_cli.workflows.sweep.report import maximum

    gamma = np.geomspace(1e-3, 1e-2, 7)
    rows = [{"g": g, "n": n, "s": s, "v": (1 + 0.1 * n) * 0.02 / g * np.exp(-s)} for g in gamma
            for n in (1, 2, 3) for s in (0.0, 0.5)]
    result = maximum(pd.DataFrame(rows), "g", "v", "n", "power_law")
    # exact power laws: the least-squares fit on their logs is exact up to round-off (measured 4e-16)
    assert result["fit"]["slope"] == pytest.approx(-1.0, abs=1e-12)
    assert result["spread"][0]["spread"] == pytest.approx(0.2 / 1.2, rel=1e-12)



# ------------------------------------------------------------------------------- review findings


def test_changing_a_report_reuses_the_points_and_reports_anew(tmp_path):
    sweep = {"command": "beam1d", "base": {"groups": dict(GROUPS), "numerics": {"modes": 30}},
             "axes": [{"parameter": "omega_ns", "values": {"start": 290, "stop": 305, "num": 61}}],
             "report": [{"kind": "band", "x": "omega_ns", "threshold": 1.0}]}
    first = api.sweep(sweep, runs_root=tmp_path, jobs=1)
    sweep["report"][0]["threshold"] = 0.1
    second = api.sweep(sweep, runs_root=tmp_path, jobs=1)
    assert second.run_dir != first.run_dir and not second.cached
    assert (second.result["points_computed"], second.result["points_cached"]) == (0, 61)
    wide, narrow = second.result["reports"][0]["widest"], first.result["reports"][0]["widest"]
    assert second.result["reports"][0]["threshold"] == 0.1 and wide["width"] > narrow["width"]
    pd.testing.assert_frame_equal(table_of(first), table_of(second))


def test_a_range_on_an_integer_field_gives_whole_values(tmp_path):
    sweep = grid_sweep()
    sweep["axes"] = [{"parameter": "numerics.modes", "values": {"start": 10, "stop": 30, "step": 10}}]
    table = table_of(api.sweep(sweep, runs_root=tmp_path, jobs=1))
    assert table["numerics.modes"].tolist() == [10, 20, 30] and table["numerics.modes"].dtype.kind == "i"


def test_a_maximum_report_along_a_text_axis_is_bad_input(tmp_path):
    sweep = {"command": "beam1d", "base": copy.deepcopy(INITIAL_SWIMMER),
             "axes": [{"parameter": "actuation.head_motion", "values": ["droplet-phi90", "droplet-phi89.983"]},
                      {"parameter": "flagellum.length", "values": ["240 um", "250 um"]}],
             "report": [{"kind": "maximum", "x": "actuation.head_motion", "value": "v_um_s"}]}
    with pytest.raises(CaseError, match="numeric axis"):
        api.sweep(sweep, runs_root=tmp_path)
    sweep["report"] = [{"kind": "maximum", "x": "flagellum.length", "lines": "actuation.head_motion",
                        "value": "v_um_s"}]
    run = api.sweep(sweep, runs_root=tmp_path, jobs=1)
    maxima = run.result["reports"][0]["maxima"]
    assert {row["actuation.head_motion"] for row in maxima} == {"droplet-phi90", "droplet-phi89.983"}


def test_an_optimisation_whose_first_population_all_fails_stops_at_once(tmp_path, monkeypatch):
    import afms_cli.models.beam1d.solve as beam1d

    def broken(case, progress=lambda m: None):
        raise SolverError("simulated failure [S_p=...]")

    monkeypatch.setattr(beam1d, "solve_point", broken)
    sweep = optimisation()
    with pytest.raises(SolverError, match="first population failed"):
        api.sweep(sweep, runs_root=tmp_path, jobs=1)
    assert not list((tmp_path / "sweep").glob("[0-9a-f]*"))


def test_chunks_cut_under_another_plan_are_recomputed(tmp_path):
    reference = table_of(api.sweep(point_sweep(), runs_root=tmp_path / "reference", jobs=1))
    runs = tmp_path / "runs"
    import afms_cli.workflows.sweep.run as sweep_module
    from afms_cli.workflows.sweep.load import load_sweep
    from afms_cli.engine.store import case_key

    loaded = load_sweep(point_sweep(), sweep_module._case_model, sweep_module._ignored_sections)
    partial = runs / "sweep" / f".partial-{case_key('sweep', loaded.identity())}"
    partial.mkdir(parents=True)
    (partial / "plan.json").write_text(json.dumps({"points": 48, "chunk_points": 8, "route": "point"}))
    pd.DataFrame({"point": range(8), "V_cs": [0.0] * 8}).to_parquet(partial / "chunk-0000000.parquet")
    resumed = api.sweep(point_sweep(), runs_root=runs, jobs=1)
    assert resumed.result["points_computed"] == 48
    pd.testing.assert_frame_equal(table_of(resumed), reference)
