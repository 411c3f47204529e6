"""K without COMSOL (issue #18): fitk's FSI rows solved by afms's 2D FSI, and drag.K {from: stokes2d} on demand.

Cross-routes: the K calibrated on demand equals fitk's K for the same swimmer from a model row (the same search
on the same reference, so to round-off); the FSI CSV a fit writes, fitted again from its files alone, gives the
K back within what its 9-digit series and v_rtol allow; a Dask cluster gives the local fit. Caching: a second
run solves no reference and no calibration again. Bad input: one line, exit 2, nothing written.

The reference is made cheap (h = 4 um, 8 bars, 3 periods, no resolution check): about 5 s a
solve. Its accuracy is not what is tested here (tests/models/bar2d/test_stokes2d_drag.py and REPRODUCTION.md).
"""

from __future__ import annotations

import copy
import json
import math

import pandas as pd
import pytest
import yaml

from afms_cli import api
from afms_cli.errors import CaseError
from tests.helpers import CONFIGS, assert_refused, invoke
from tests.models.bar2d.test_bar2d import UNIFORM_HEADLESS

#: The Sec 4.2 uniform headless strip, CRFT under the thesis's convention, its head force solved for y0a = 20 um
#: (at a fixed force CRFT cannot reach this FSI's speed at any K: a larger K also shrinks the beat).
SWIMMER = {**{k: v for k, v in copy.deepcopy(UNIFORM_HEADLESS).items() if k != "drag"},
           "actuation": {"frequency": "1000 Hz", "force_y": {"amplitude": "2.7 uN", "phase": "0 deg"},
                         "target_y0a": "20 um"},
           "numerics": {"bars": 8, "periods": 3, "velocity_periods": 1, "rtol": 1e-5}}
#: A cheap 2D FSI reference (the accuracy of stokes2d is tested elsewhere).
REFERENCE = {"from": "stokes2d", "drag": {"spacing": "4 um", "wall_spacing": "8 um", "resolution_check": False}}
V_RTOL = 1e-4


def on_demand(**reference) -> dict:
    case = copy.deepcopy(SWIMMER)
    case["drag"] = {"model": "crft", "K": {**copy.deepcopy(REFERENCE), "v_rtol": V_RTOL, "K_start": 3.0, **reference}}
    return case


def fit_file(folder, rows: str, **extra) -> dict:
    (folder / "rows.csv").write_text(rows)
    base = {**copy.deepcopy(SWIMMER), "drag": {"model": "crft", "K": 3.0}}
    return {"base": base, "fsi": {"table": str(folder / "rows.csv"), "columns": {"Wy0_um": "flagellum.width"},
                                  "model": copy.deepcopy(REFERENCE)},
            "fit": {"mode": "per_case", "K_start": 3.0, "v_rtol": V_RTOL}, **extra}


@pytest.fixture(scope="module")
def calibrated(runs_root):
    """The on-demand case run twice (the second from a fresh bar2d run, its reference and K from the store)."""
    first = api.bar2d(on_demand(), runs_root=runs_root)
    references = sorted((runs_root / "bar2d").iterdir())
    again = api.bar2d(on_demand(), runs_root=runs_root, force=True)
    return first, again, references


def test_k_on_demand_reproduces_its_reference(calibrated):
    first, _, _ = calibrated
    drag = first.summary["result"]["drag"]
    source = drag["K_source"]
    assert source["from"] == "stokes2d" and source["converged"]
    assert source["hydrodynamics"]["walls"] == "no_slip" and source["hydrodynamics"]["domain_um"] == [2000.0, 500.0]
    # the search stops when |V_CRFT / V_ref - 1| < v_rtol. The run solves its amplitude again (to v_rtol / 4, as
    # the search did: two amplitudes within v_rtol / 4 each move V ~ y0a^2 by v_rtol at most): within 2 v_rtol
    assert abs(source["V_model_um_s"] / source["V_reference_um_s"] - 1) < V_RTOL
    assert abs(first.summary["result"]["V_ave_um_s"] / source["V_reference_um_s"] - 1) < 2 * V_RTOL
    assert source["target_rtol"] == V_RTOL / 4
    assert drag["second_moment"] == "out_of_plane" and source["settings"]["second_moment"] == "in_plane"


def test_k_on_demand_is_computed_once(calibrated, runs_root):
    first, again, references = calibrated
    assert again.cached is False  # --force recomputes the run ...
    assert sorted((runs_root / "bar2d").iterdir()) == references  # ... but no new reference was solved
    assert again.summary["result"]["drag"]["K"] == first.summary["result"]["drag"]["K"]  # the stored calibration
    assert (runs_root / first.summary["result"]["drag"]["K_source"]["calibration"] / "k.json").is_file()


def test_fitk_from_the_model_equals_k_on_demand(calibrated, runs_root, tmp_path):
    """Two routes, one search: fitk's model row and the on-demand K (same reference, same K_start and v_rtol)."""
    first, _, _ = calibrated
    run = api.fitk(fit_file(tmp_path, "case,Wy0_um\nsec4-2,12\n"), runs_root=runs_root, jobs=1)
    fit = run.result["fits"][0]
    assert fit["fsi_source"]["from"] == "stokes2d"
    assert fit["fsi_source"]["run"] == first.summary["result"]["drag"]["K_source"]["run"]  # the same reference run
    # identical solves in the same order: equal to round-off (the integrator is deterministic on one machine)
    assert math.isclose(fit["K"], first.summary["result"]["drag"]["K"], rel_tol=1e-9)


def test_the_written_fsi_csv_refits_to_the_same_k(runs_root, tmp_path):
    spec = fit_file(tmp_path, "case,Wy0_um\nnarrow,11\nwide,13\n",
                    regression=[{"name": "k", "x": "alpha", "form": "linear", "rows": ["narrow", "wide"],
                                 "published": {"from": str(CONFIGS / "k-formulas" / "table4-1.yaml"),
                                               "name": "fig4-9-headless-Wz40"}}])
    run = api.fitk(spec, runs_root=runs_root, jobs=2)
    folder = run.run_dir
    table = (folder / "fsi.csv").read_text().splitlines()
    assert table[1] == "case,Wy0_um,Fa_uN,trajectory" and table[2].startswith("narrow,11,")
    series = pd.read_csv(folder / "fsi-001.csv")
    assert list(series.columns) == ["t_s", "x_um", "y_um"] and series["t_s"].iloc[0] == 0
    refit = api.fitk(folder / "fsi-refit.yaml", runs_root=tmp_path / "refit", jobs=1)
    for before, after in zip(run.result["fits"], refit.result["fits"]):
        assert after["fsi_source"]["from"] == "csv"
        # the series are written to 9 digits, so V_FSI moves by ~1e-9 and the search may stop elsewhere within
        # v_rtol: |dK| <= 2 v_rtol / (d ln V / d K), with d ln V / d K > 0.3 here (V doubles within dK = 2.3)
        assert abs(after["K"] - before["K"]) < 2 * V_RTOL / 0.3
        assert math.isclose(after["V_fsi_um_s"], before["V_fsi_um_s"], rel_tol=1e-6)
    published = run.result["regression"][0]["published"]
    # the published K at each row, and V_CRFT with it, against an independent CRFT run at that K
    row = published["rows"][0]
    alpha = 11 / 200
    assert math.isclose(row["K"], -204 * alpha + 15.32, rel_tol=1e-12)
    check = copy.deepcopy(SWIMMER) | {"drag": {"model": "crft", "K": row["K"]}, "flagellum": {
        **SWIMMER["flagellum"], "width": "11 um"}}
    check["numerics"]["target_rtol"] = V_RTOL / 4  # fitk solves each amplitude to v_rtol / 4
    direct = api.bar2d(check, runs_root=tmp_path / "check")
    # two amplitude solves to v_rtol / 4 from different starts: V ~ y0a^2 differs by v_rtol at most
    assert math.isclose(direct.summary["result"]["V_ave_um_s"], row["V_model_um_s"], rel_tol=V_RTOL)


def test_a_dask_cluster_gives_the_local_fit(tmp_path):
    distributed = pytest.importorskip("distributed")
    spec = fit_file(tmp_path, "case,Wy0_um\nsec4-2,12\n")
    local = api.fitk(spec, runs_root=tmp_path / "local", jobs=1)
    # a worker process: the reference's arguments and answer are pickled to it and back
    with distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        remote = api.fitk(spec, runs_root=tmp_path / "dask", backend="dask", scheduler=cluster.scheduler_address)
    assert remote.result["fits"][0]["fsi_source"]["V_ave_um_s"] == local.result["fits"][0]["fsi_source"]["V_ave_um_s"]
    assert remote.result["fits"][0]["K"] == local.result["fits"][0]["K"]


def test_a_sweep_calibrates_each_point(runs_root, tmp_path):
    base = on_demand()
    sweep = {"command": "bar2d", "base": base, "axes": [{"parameter": "actuation.target_y0a",
                                                         "values": ["15 um", "20 um"]}]}
    run = api.sweep(sweep, runs_root=runs_root, jobs=1)
    table = run.table("sweep")
    assert run.result["points_failed"] == 0
    assert table["drag.K"].nunique() == 2  # each amplitude its own reference and K
    assert table["drag.model"].eq("crft").all()


# ------------------------------------------------------------------------------------------ bad input


def test_k_source_on_a_stokes2d_case_is_refused(tmp_path, app):
    case = {**copy.deepcopy(SWIMMER), "drag": {"model": "stokes2d", "K": {"from": "stokes2d"}}}
    path = tmp_path / "case.yaml"
    path.write_text(yaml.safe_dump(case))
    runs = tmp_path / "runs"
    assert_refused(invoke(app, "bar2d", path, "--runs", runs), "calibrates CRFT's K against stokes2d", runs)


def test_a_row_the_2d_model_cannot_represent_is_refused(tmp_path, app):
    spec = fit_file(tmp_path, "case,Wy0_um\nround,12\n")  # a 3D circular flagellum: CRFT takes it, a 2D model cannot
    spec["base"]["flagellum"] = {"length": "200 um", "section": "circular", "width": "12 um"}
    path = tmp_path / "fit.yaml"
    path.write_text(yaml.safe_dump(spec))
    runs = tmp_path / "runs"
    assert_refused(invoke(app, "fitk", path, "--runs", runs), "cannot represent this row", runs)
    assert "rectangular section" in invoke(app, "fitk", path, "--runs", runs).stderr


@pytest.mark.parametrize("change, expected", [
    (lambda c: c["drag"]["K"]["drag"].update(model="rft"), "drag.model"),
    (lambda c: c["drag"].update(K_source={"from": "stokes2d"}), "drag.K_source"),
    (lambda c: c["drag"]["K"].update({"from": "sbt3d", "drag": {}}) or c.update(
        head={"shape": "cylinder", "radius": "10 um"}), "a 3D head is a sphere"),
    (lambda c: c["drag"]["K"]["drag"].update(spacing="30 um"), "spacing"),
    (lambda c: c["drag"]["K"].update(set={"actuation.frequency": "2000 Hz"}), "the same swimmer, driven the same way"),
    (lambda c: c["actuation"].update(head_motion={"y0a": "20 um", "tethered": True}, force_y="0 N", target_y0a=None)
     or c["actuation"].pop("target_y0a"), "a held root does not swim"),
])
def test_bad_k_references_are_refused(tmp_path, app, change, expected):
    case = on_demand()
    change(case)
    path = tmp_path / "case.yaml"
    path.write_text(yaml.safe_dump(case))
    runs = tmp_path / "runs"
    assert_refused(invoke(app, "bar2d", path, "--runs", runs), expected, runs)


def test_a_velocity_column_beside_fsi_model_is_refused(tmp_path):
    spec = fit_file(tmp_path, "case,Wy0_um,V_ave_um_s\nsec4-2,12,500\n")
    with pytest.raises(CaseError, match="fsi.model solves every row"):
        api.fitk(spec, runs_root=tmp_path / "runs")
    assert not (tmp_path / "runs").exists()


def test_a_regression_of_unknown_rows_is_refused(tmp_path):
    spec = fit_file(tmp_path, "case,Wy0_um\na,11\nb,12\n",
                    regression=[{"name": "k", "x": "alpha", "form": "linear", "rows": ["a", "c"]}])
    with pytest.raises(CaseError, match=r"rows: no FSI row 'c'"):
        api.fitk(spec, runs_root=tmp_path / "runs")


def test_the_summary_names_the_reference(calibrated):
    first, _, _ = calibrated
    text = json.dumps(first.summary["result"]["drag"]["K_source"])
    assert "bar2d/" in text and "k/" in text


def test_steer_calibrates_on_the_swimmers_own_actuation(calibrated, runs_root):
    """steer drops the swimmer's actuation, but its K {from: stokes2d} is calibrated on it (the same K as bar2d)."""
    first, _, _ = calibrated
    spec = {"swimmer": on_demand(), "periods": 2,
            "schedule": [{"actuator": "acoustic_force", "periods": [0, 2], "value": "2.7 uN"},
                         {"actuator": "acoustic_angle", "periods": [0, 2], "value": "90 deg"}]}
    references = sorted((runs_root / "bar2d").iterdir())
    run = api.steer(spec, runs_root=runs_root)
    assert run.result["displacement_um"] > 0
    assert sorted((runs_root / "bar2d").iterdir()) == references  # the bar2d case's reference and calibration
    assert run.result["drag"]["K"] == first.summary["result"]["drag"]["K"]
    assert run.result["drag"]["K_source"]["run"] == first.summary["result"]["drag"]["K_source"]["run"]


def test_k_from_sbt3d_works_like_k_from_stokes2d(tmp_path):
    case = copy.deepcopy(SWIMMER)
    case["drag"] = {"model": "crft", "K": {"from": "sbt3d", "v_rtol": V_RTOL, "K_start": 3.0}}
    run = api.bar2d(case, runs_root=tmp_path)
    source = run.summary["result"]["drag"]["K_source"]
    assert source["from"] == "sbt3d" and source["hydrodynamics"]["wall_distance_um"] is None
    assert abs(source["V_model_um_s"] / source["V_reference_um_s"] - 1) < V_RTOL  # the search's stopping rule
    assert math.isfinite(run.summary["result"]["drag"]["K"]) and source["run"].startswith("bar2d/")


def test_an_uncalibrated_case_reaching_a_solver_is_a_solver_error():
    """Every command calibrates first; a solver handed the case as written says so (not a NameError, not NaN)."""
    from afms_cli.errors import SolverError
    from afms_cli.models.bar2d.case import Bar2DCase
    from afms_cli.models.bar2d.model import build_model

    with pytest.raises(SolverError, match="is calibrated by afms bar2d, sweep and steer"):
        build_model(Bar2DCase.model_validate(on_demand()))
