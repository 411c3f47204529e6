"""afms compare-exp: calibration, predictions against the models' own runs, deviations, CLI and bad input."""

from __future__ import annotations

import copy
import json

import numpy as np
import pytest
import yaml

from afms_cli import api
from afms_cli.errors import CaseError, SolverError
from afms_cli.workflows.compare_exp.calibration import deviation_statistics, fit_calibration, relative_deviation
from tests.helpers import CONFIGS, SEC39_SWIMMER, invoke
from tests.examples import DMA_HEADER, synthetic_dma
from tests.workflows.fitk.test_fitk import CHEAP

ROWS = "case,swimmer,f_Hz,y0a_um,V_ave_um_s,V_fsi_um_s\nA12,s,4600,12,220,234.26\nA19,s,4600,19,380,595.48\n"


def setup(tmp_path, rows: str = ROWS, models=None, **extra):
    (tmp_path / "rows.csv").write_text(rows)
    spec = {"experiments": {"table": "rows.csv"},
            "models": models or [{"name": "beam", "command": "beam1d", "case": copy.deepcopy(SEC39_SWIMMER)}],
            "curves": {"points": 0}, **extra}
    path = tmp_path / "compare.yaml"
    path.write_text(yaml.safe_dump(spec))
    return path


# ------------------------------------------------------------------------------------------ kernels


def test_l1_calibration_through_the_two_published_amplitudes():
    line = fit_calibration([100.0, 200.0], [0.11e-3, 0.17e-3])  # Fig 5-12: 0.11 mm at 100 Vpp, 0.17 mm at 200 Vpp
    # a line through two points: round-off (abs=0: pytest's default abs of 1e-12 would swamp 1e-6 m/V)
    assert line.slope == pytest.approx(0.6e-6, rel=1e-12, abs=0)
    assert line.intercept == pytest.approx(50e-6, rel=1e-12, abs=0)
    assert line.slope_std is None and line.points == 2
    assert float(line.amplitude(250.0)) == pytest.approx(200e-6, rel=1e-12, abs=0)
    assert float(line.voltage(110e-6)) == pytest.approx(100.0, rel=1e-12)


def test_noisy_calibration_recovers_its_line_within_its_standard_errors(rng):
    V = np.linspace(50, 250, 5).repeat(4)
    y = 20e-6 + 0.8e-6 * V + 3e-6 * rng.standard_normal(V.size)
    line = fit_calibration(V, y)
    # 4 standard errors (seeded noise; measured 0.02 and 0.01 of them)
    assert abs(line.slope - 0.8e-6) < 4 * line.slope_std
    assert abs(line.intercept - 20e-6) < 4 * line.intercept_std
    assert 0.9 < line.r_squared <= 1.0
    origin = fit_calibration(V, 0.8e-6 * V, through_origin=True)
    assert origin.slope == pytest.approx(0.8e-6, rel=1e-12, abs=0) and origin.intercept == 0.0


def test_calibration_refusals():
    with pytest.raises(ValueError, match="two or more voltages"):
        fit_calibration([100.0, 100.0], [1e-4, 1.1e-4])
    with pytest.raises(ValueError, match="must grow with the voltage"):
        fit_calibration([100.0, 200.0], [2e-4, 1e-4])


def test_deviation_statistics():
    assert relative_deviation(150.0, 100.0) == pytest.approx(0.5)
    assert relative_deviation(150.0, None) is None
    stats = deviation_statistics([0.1, -0.4, None, 0.2])
    assert stats == {"max_rel_deviation": pytest.approx(0.4), "median_rel_deviation": pytest.approx(0.2), "rows": 3}
    assert deviation_statistics([None])["max_rel_deviation"] is None


# ------------------------------------------------------------------------------------------ cross routes


def test_beam1d_predictions_are_afms_beam1d_at_the_rows_amplitudes(tmp_path):
    run = api.compare_exp(setup(tmp_path), runs_root=tmp_path / "runs", jobs=1)
    predictions = run.table("predictions")
    for amplitude, expected_exp in ((12, 220.0), (19, 380.0)):
        case = copy.deepcopy(SEC39_SWIMMER)
        case["actuation"]["head_motion"]["y0a"] = f"{amplitude} um"
        direct = api.beam1d(case, runs_root=tmp_path / "runs").result["v_um_s"]
        row = predictions[predictions["y0a_um"].round(9) == amplitude].iloc[0]
        # the same beam1d solve of the same 12-digit case: equal up to round-off
        assert row["V_model_um_s"] == pytest.approx(direct, rel=1e-12)
        assert row["rel_deviation"] == pytest.approx(direct / expected_exp - 1.0, rel=1e-12)
    result = run.result
    deviations = [abs(row["rel_deviation"]["beam"]) for row in result["rows"]]
    assert result["max_rel_deviation"] == pytest.approx(max(deviations))
    assert result["median_rel_deviation"] == pytest.approx(float(np.median(deviations)))
    assert result["fsi"]["max_rel_deviation"] == pytest.approx(595.48 / 380 - 1)


def test_bar2d_prediction_is_afms_bar2d_at_the_target_amplitude_and_K_overrides(tmp_path):
    rows = "swimmer,f_Hz,y0a_um,V_ave_um_s\ns,1000,4,150\n"
    model = {"name": "bars", "command": "bar2d", "case": copy.deepcopy(CHEAP), "K": 3.0}
    run = api.compare_exp(setup(tmp_path, rows, [model]), runs_root=tmp_path / "runs", jobs=1)
    case = copy.deepcopy(CHEAP)
    case["drag"]["K"] = 3.0
    case["actuation"]["target_y0a"] = "4 um"
    direct = api.bar2d(case, runs_root=tmp_path / "runs").result
    row = run.table("predictions").iloc[0]
    # the same bar2d solve of the same case (in-process, jobs=1): the same integration, equal up to round-off
    assert row["V_model_um_s"] == pytest.approx(direct["V_ave_um_s"], rel=1e-9)
    assert row["y0a_model_um"] == pytest.approx(direct["y0a_um"], rel=1e-9)
    assert run.result["models"]["bars"]["K"] == 3.0


def test_K_from_a_fitk_file_is_the_fits_K(tmp_path):
    (tmp_path / "fsi.csv").write_text("case,f_Hz,Fa_uN,V_ave_um_s\none,1000,2.7,200\n")
    base = copy.deepcopy(CHEAP)
    (tmp_path / "fit.yaml").write_text(yaml.safe_dump({
        "base": base, "fsi": {"table": "fsi.csv", "columns": {"f_Hz": "actuation.frequency",
                                                             "Fa_uN": "actuation.force_y.amplitude"}},
        "fit": {"K_start": 2.5}}))
    rows = "swimmer,f_Hz,y0a_um,V_ave_um_s\ns,1000,4,150\n"
    model = {"name": "bars", "command": "bar2d", "case": copy.deepcopy(CHEAP), "K": {"fit": "fit.yaml"}}
    run = api.compare_exp(setup(tmp_path, rows, [model]), runs_root=tmp_path / "runs", jobs=1)
    fitted = api.fitk(tmp_path / "fit.yaml", runs_root=tmp_path / "runs").result["fits"][0]["K"]
    assert run.result["models"]["bars"]["K"] == pytest.approx(fitted, rel=1e-12)  # the same fit, read back
    assert run.result["models"]["bars"]["K_source"] == "fit.yaml"


def test_rows_without_an_amplitude_take_the_calibrations(tmp_path):
    rows = "swimmer,f_Hz,Vpp_V,y0a_um,V_ave_um_s\ns,4600,100,10,\ns,4600,200,16,\ns,4600,150,,300\n"
    run = api.compare_exp(setup(tmp_path, rows, experiments={"table": "rows.csv", "calibration": {}}),
                          runs_root=tmp_path / "runs", jobs=1)
    predictions = run.table("predictions").set_index("Vpp_V")
    assert predictions.loc[150.0, "y0a_um"] == pytest.approx(13.0, rel=1e-12)
    assert predictions.loc[150.0, "y0a_source"] == "calibration"
    assert predictions.loc[100.0, "y0a_source"] == "measured"
    assert run.result["models"]["beam"]["rows"] == 1  # only one row has a velocity
    line = run.result["calibration"][0]
    assert line["slope_um_per_V"] == pytest.approx(0.06) and line["intercept_um"] == pytest.approx(4.0)


def test_reynolds_warning_when_the_swimmer_is_not_slow(tmp_path):
    case = copy.deepcopy(SEC39_SWIMMER)
    case["fluid"]["viscosity"] = "1 mPa*s"
    rows = "swimmer,f_Hz,y0a_um,V_ave_um_s\ns,4600,12,220000\n"
    run = api.compare_exp(setup(tmp_path, rows, [{"name": "beam", "command": "beam1d", "case": case}]),
                          runs_root=tmp_path / "runs", jobs=1)
    bounds = {warning["bound"] for warning in run.warnings}
    assert "reynolds_swimming" in bounds
    assert run.result["max_Re_swimming"] == pytest.approx(1000 * 0.22 * 180e-6 / 1e-3, rel=1e-9)  # closed form


def test_model_curves_cover_the_range(tmp_path):
    run = api.compare_exp(setup(tmp_path, curves={"points": 4, "range": ["10 um", "40 um"]}),
                          runs_root=tmp_path / "runs", jobs=1)
    curves = run.table("curves")
    np.testing.assert_allclose(sorted(curves["y0a_um"]), [10, 20, 30, 40])
    assert (np.diff(curves.sort_values("y0a_um")["V_model_um_s"]) > 0).all()


def test_a_failing_model_names_the_row_and_writes_nothing(tmp_path, monkeypatch):
    import afms_cli.workflows.compare_exp.compare as compare_exp

    def fail(task, command):
        raise RuntimeError("LSODA gave up")

    monkeypatch.setattr(compare_exp, "_solve_task", fail)
    with pytest.raises(SolverError, match=r"beam \(beam1d\) failed at row A12 .*LSODA gave up"):
        api.compare_exp(setup(tmp_path), runs_root=tmp_path / "runs", jobs=1)
    assert not (tmp_path / "runs" / "compare-exp").exists() or not any(
        p for p in (tmp_path / "runs" / "compare-exp").iterdir() if not p.name.startswith("."))


# ------------------------------------------------------------------------------------------ CLI


def test_json_keys_and_cache_and_key_follows_content(tmp_path, app):
    path = setup(tmp_path)
    runs = tmp_path / "runs"
    first = invoke(app, "compare-exp", path, "--json", "--runs", runs, "--jobs", "1")
    assert first.exit_code == 0, first.output
    payload = json.loads(first.stdout)
    for key in ("rows", "max_rel_deviation", "median_rel_deviation", "models", "calibration"):
        assert key in payload
    assert len(payload["rows"]) == 2 and not payload["cached"]
    again = json.loads(invoke(app, "compare-exp", path, "--json", "--runs", runs).stdout)
    assert again["cached"] and again["case_hash"] == payload["case_hash"]
    (tmp_path / "rows.csv").write_text("# a comment changes nothing\n" + ROWS)
    assert json.loads(invoke(app, "compare-exp", path, "--json", "--runs", runs).stdout)["cached"]
    (tmp_path / "rows.csv").write_text(ROWS.replace("220", "221"))
    changed = json.loads(invoke(app, "compare-exp", path, "--json", "--runs", runs, "--jobs", "1").stdout)
    assert changed["case_hash"] != payload["case_hash"]


def test_materials_fit_through_the_cli_recovers_the_wlf_constants(tmp_path, app, rng):
    (tmp_path / "dma.csv").write_text(synthetic_dma(rng))
    (tmp_path / "m.yaml").write_text(yaml.safe_dump({"dma": {"table": "dma.csv", "degree": 3,
                                                             "iet": {"modulus": "20 MPa"}, "evaluate_at": ["4600 Hz"]}}))
    result = invoke(app, "compare-exp", tmp_path / "m.yaml", "--json", "--runs", tmp_path / "runs")
    assert result.exit_code == 0, result.output
    payload = json.loads(result.stdout)
    # 3 standard errors (seeded noise; measured 1.1 of them)
    assert abs(payload["C1"] - 10.0) < 3 * payload["C1_std"]
    assert abs(payload["C2"] - 60.0) < 3 * payload["C2_std"]
    master = yaml.safe_load((tmp_path / "runs" / "compare-exp" / payload["case_hash"] / "master.yaml").read_text())
    assert master["afms"] == "master-curve"
    from afms_cli.physics.viscoelastic import master_curve_at

    E_anchor, _, _ = master_curve_at(np.array(master["log10_f_Hz"]), np.array(master["E_Pa"]),
                                     np.array(master["loss_factor"]), 0.1)
    # the IET anchor at the sweep's lowest frequency: exact by construction, up to the round-off of the log-log
    # interpolation (measured 2e-16)
    assert E_anchor == pytest.approx(20e6, rel=1e-9)


BAD_TABLES = [
    ("swimmer,y0a_um,V_ave_um_s\ns,12,220\n", "column f_Hz: missing"),
    ("swimmer,f_Hz,y0a_um,V_ave_um_s\ns,4600,twelve,220\n", "row 1, column y0a_um: 'twelve' is not a number"),
    ("swimmer,f_Hz,y0a_um,V_ave_um_s\ns,-4600,12,220\n", "row 1, column f_Hz: must be > 0"),
    ("swimmer,f_Hz,y0a_um,V_ave_um_s,colour\ns,4600,12,220,red\n", "column colour: not a column afms reads"),
    ("swimmer,f_MPa,y0a_um\ns,4600,12\n", "column f_MPa: its unit MPa is not a frequency"),
    ("swimmer,f_Hz,y0a_um,y0a_err_um\ns,4600,12,-1\n", "row 1, column y0a_err_um: an uncertainty"),
    ("swimmer,f_Hz,V_ave_um_s\ns,4600,220\n", "has no y0a and no calibration"),
]


@pytest.mark.parametrize("table, message", BAD_TABLES)
def test_bad_experiment_tables_are_one_line_exit_2_nothing_written(tmp_path, app, table, message):
    result = invoke(app, "compare-exp", setup(tmp_path, table), "--runs", tmp_path / "runs")
    assert result.exit_code == 2, result.output
    lines = [line for line in result.output.splitlines() if line.startswith("error:")]
    assert len(lines) == 1 and message in lines[0], result.output
    assert "Traceback" not in result.output
    assert not (tmp_path / "runs").exists()


BAD_DMA = [
    ("T_C,f_Hz,E_storage_Pa\n5,1,1e7\n", "give exactly one of tan_delta and E_loss_Pa"),
    (DMA_HEADER + "5,-1,1e7,0.1\n10,1,1e7,0.1\n", "row 1, column f_Hz: the frequency must be > 0"),
    (DMA_HEADER + "5,1,1e7,0.1\n10,1,abc,0.1\n", "row 2, column E_storage_Pa: 'abc' is not a number"),
    (DMA_HEADER + "5,1,1e7,0.1\n10,2,1e7,0.1\n", "at least 3 temperatures"),
    ("T_K,f_Hz,E_storage_Pa,tan_delta\n278,1,1e7,0.1\n", "column T_K"),
    (DMA_HEADER + "5,1,1e7,0.1\n10,1,1e7,0.1\n15,1,1e7,0.1\n", "dma"),
]


@pytest.mark.parametrize("table, message", BAD_DMA)
def test_bad_dma_tables_are_one_line_exit_2(tmp_path, app, table, message):
    (tmp_path / "dma.csv").write_text(table)
    (tmp_path / "m.yaml").write_text(yaml.safe_dump({"dma": {"table": "dma.csv"}}))
    result = invoke(app, "compare-exp", tmp_path / "m.yaml", "--runs", tmp_path / "runs")
    assert result.exit_code == 2, result.output
    lines = [line for line in result.output.splitlines() if line.startswith("error:")]
    assert len(lines) == 1 and message in lines[0] and "dma.csv" in lines[0], result.output
    assert not (tmp_path / "runs").exists()


BAD_FILES = [
    ({"models": []}, "give 'dma'"),
    ({"experiments": {"table": "rows.csv"}}, "models: missing"),
    ({"experiments": {"table": "rows.csv"}, "models": [{"name": "b", "command": "beam1d", "case": SEC39_SWIMMER,
                                                         "K": 3}]}, "remove it from a beam1d model"),
    ({"experiments": {"table": "rows.csv"}, "models": [{"name": "b", "command": "head", "case": SEC39_SWIMMER}]},
     "models[0].command"),
    ({"experiments": {"table": "nothing.csv"}, "models": [{"name": "b", "command": "beam1d", "case": SEC39_SWIMMER}]},
     "experiments.table: no such file"),
    ({"experiments": {"table": "rows.csv"}, "colour": 1, "models": [{"name": "b", "command": "beam1d",
                                                                       "case": SEC39_SWIMMER}]}, "colour: unknown key"),
    ({"experiments": {"table": "rows.csv"}, "models": [{"name": "b", "command": "beam1d", "case": SEC39_SWIMMER,
                                                         "set": {"flagellum.colour": 1}}]}, "unknown field"),
    ({"experiments": {"table": "rows.csv"}, "models": [{"name": "b", "command": "beam1d", "case": {
        **SEC39_SWIMMER, "actuation": {"frequency": "4600 Hz", "pressure": "1 kPa", "head_motion": "droplet-phi90"}}}]},
     "give a prescribed head_motion"),
    ({"experiments": {"table": "rows.csv"}, "models": [{"name": "b", "command": "beam1d",
                                                         "case": {**SEC39_SWIMMER, "scan": {}}}]}, "a model is one case"),
    ({"experiments": {"table": "rows.csv"}, "models": [{"name": "b", "command": "beam1d", "case": SEC39_SWIMMER,
                                                         "swimmers": ["s"]}]}, "the first model is the primary one"),
    ({"experiments": {"table": "rows.csv"}, "models": [{"name": "b", "command": "beam1d", "case": {
        **SEC39_SWIMMER, "actuation": {"band": {"start": "1 kHz", "stop": "5 kHz"}, "head_motion": {
            "y0a": "12 um", "theta0a": "0 rad", "phi_h": "180 deg"}}}}]}, "a model case has one frequency"),
]


@pytest.mark.parametrize("spec, message", BAD_FILES)
def test_bad_compare_files_are_one_line_exit_2(tmp_path, app, spec, message):
    (tmp_path / "rows.csv").write_text(ROWS)
    (tmp_path / "c.yaml").write_text(yaml.safe_dump(spec))
    result = invoke(app, "compare-exp", tmp_path / "c.yaml", "--runs", tmp_path / "runs")
    assert result.exit_code == 2, result.output
    assert message in result.output and "Traceback" not in result.output, result.output
    assert not (tmp_path / "runs").exists()


def test_shipped_compare_files_load():
    from afms_cli.workflows.compare_exp.load import load_compare

    for name in ("fig3-30", "chapter5-L1", "materials/phrozen", "materials/peg"):
        loaded = load_compare(CONFIGS / f"{name}.yaml")
        assert loaded.identity


def test_load_names_the_file_for_a_bad_model_case(tmp_path):
    from afms_cli.workflows.compare_exp.load import load_compare

    case = copy.deepcopy(SEC39_SWIMMER)
    case["flagellum"]["length"] = "-1 um"
    with pytest.raises(CaseError, match=r"models\[0\] \(b\)\.case: .*flagellum.length"):
        load_compare(setup(tmp_path, models=[{"name": "b", "command": "beam1d", "case": case}]))


def test_a_bad_row_fails_before_any_fitk_file_is_run(tmp_path, app):
    (tmp_path / "fit.yaml").write_text(yaml.safe_dump({"base": copy.deepcopy(CHEAP), "fsi": {
        "table": "fsi.csv", "columns": {"f_Hz": "actuation.frequency"}}}))
    (tmp_path / "fsi.csv").write_text("case,f_Hz,V_ave_um_s\none,1000,200\n")
    rows = "swimmer,f_Hz,Vpp_V\ns,1000,100\n"  # no amplitude and no calibration
    model = {"name": "bars", "command": "bar2d", "case": copy.deepcopy(CHEAP), "K": {"fit": "fit.yaml"}}
    result = invoke(app, "compare-exp", setup(tmp_path, rows, [model]), "--runs", tmp_path / "runs")
    assert result.exit_code == 2 and "has no y0a and no calibration" in result.output, result.output
    assert not (tmp_path / "runs").exists()  # not even the fit


def test_undetermined_wlf_constants_are_flagged(tmp_path, rng):
    (tmp_path / "dma.csv").write_text(synthetic_dma(rng, C1=40.0, C2=290.0, temperatures=(15, 20, 25)))
    (tmp_path / "m.yaml").write_text(yaml.safe_dump({"dma": {"table": "dma.csv", "degree": 3}}))
    run = api.compare_exp(tmp_path / "m.yaml", runs_root=tmp_path / "runs")
    warning = next(w for w in run.warnings if w["bound"] == "wlf_undetermined")
    assert "only C1/C2" in warning["message"]
    assert run.result["degree_sensitivity"]["degrees"] == [2, 4]


def test_a_storage_only_fit_says_its_loss_factor_is_not_collapsed(tmp_path):
    run = api.compare_exp(CONFIGS / "materials" / "peg.yaml", runs_root=tmp_path / "runs")
    assert any(w["bound"] == "loss_not_collapsed" for w in run.warnings)
    master = yaml.safe_load((run.run_dir / "master.yaml").read_text())
    assert master["fit_on"] == ["storage"]


def test_measured_values_come_back_as_written(tmp_path):
    predictions = api.compare_exp(setup(tmp_path), runs_root=tmp_path / "runs", jobs=1).table("predictions")
    assert list(predictions["V_exp_um_s"]) == [220.0, 380.0]
    assert list(predictions["y0a_um"]) == [12.0, 19.0]


def test_an_interrupted_comparison_resumes_without_solving_again(tmp_path, monkeypatch):
    import afms_cli.workflows.compare_exp.compare as compare_exp

    real, calls = compare_exp._solve_task, []

    def interrupted(task, command):
        calls.append(task.label)
        if task.label == "A19":
            raise KeyboardInterrupt
        return real(task, command)

    monkeypatch.setattr(compare_exp, "_solve_task", interrupted)
    path = setup(tmp_path)
    with pytest.raises(KeyboardInterrupt):
        api.compare_exp(path, runs_root=tmp_path / "runs", jobs=1)
    assert not list((tmp_path / "runs" / "compare-exp").glob("[!.]*"))  # no run folder
    calls.clear()
    monkeypatch.setattr(compare_exp, "_solve_task", lambda task, command: calls.append(task.label) or real(task, command))
    run = api.compare_exp(path, runs_root=tmp_path / "runs", jobs=1)
    assert calls == ["A19"]  # A12 came from the partial folder
    assert len(run.result["rows"]) == 2
    assert not list((tmp_path / "runs" / "compare-exp").glob(".partial-*"))



def test_every_plot_is_drawn(tmp_path, rng):
    """Plots are drawn from the stored tables; a plotting failure would only be a progress message."""
    rows = "swimmer,f_Hz,Vpp_V,y0a_um,V_ave_um_s,V_fsi_um_s\ns,4600,100,10,150,160\ns,4600,200,16,400,\n"
    run = api.compare_exp(setup(tmp_path, rows, experiments={"table": "rows.csv", "calibration": {}},
                                curves={"points": 3}), runs_root=tmp_path / "runs", jobs=1)
    assert set(run.summary["plots"]) == {"velocity.png", "deviation.png", "calibration.png"}
    (tmp_path / "dma.csv").write_text(synthetic_dma(rng))
    (tmp_path / "m.yaml").write_text(yaml.safe_dump({"dma": {"table": "dma.csv", "degree": 3}}))
    materials = api.compare_exp(tmp_path / "m.yaml", runs_root=tmp_path / "runs")
    assert materials.summary["plots"] == ["master_curves.png"]
    for name in run.summary["plots"]:
        assert (run.run_dir / name).stat().st_size > 10_000
