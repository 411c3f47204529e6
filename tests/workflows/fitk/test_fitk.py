"""afms fitk (Sec 4.6-4.7, Table 4-1): kernels against closed forms, the regression against known
coefficients, the K search's round trip (bar2d output written as FSI CSVs in both forms and fitted back),
its cost, shared and per-bar modes, K formulas in bar2d cases."""

from __future__ import annotations

import copy
from pathlib import Path

import numpy as np
import pytest
import yaml

from afms_cli import api
from afms_cli.models.bar2d.case import Bar2DCase
from afms_cli.inputs.expand import load_case
from afms_cli.errors import CaseError, SolverError
from afms_cli.physics import k_formulas
from afms_cli.workflows.fitk import fit as fitk
from tests.helpers import CONFIGS
from tests.models.bar2d.test_bar2d import UNIFORM_HEADLESS

#: A cheap uniform headless swimmer (Sec 4.2's, coarse): ~0.03 s per bar2d integration.
CHEAP = {**copy.deepcopy(UNIFORM_HEADLESS), "drag": {"model": "crft", "K": 2.5},
         "actuation": {"frequency": "1000 Hz", "force_y": {"amplitude": "2.7 uN", "phase": "0 deg"}},
         "numerics": {"bars": 8, "periods": 6, "velocity_periods": 2}}
#: The K the synthetic "FSI" data are made with.
K_TRUE = 2.5
COLUMNS = {"L_um": "flagellum.length", "f_Hz": "actuation.frequency", "Fa_uN": "actuation.force_y.amplitude"}


# ------------------------------------------------------------------------------------------ kernels


def test_column_units():
    from afms_cli.inputs.csv_tables import column_unit

    assert column_unit("V_ave_um_s") == ("V_ave", "um/s")
    assert column_unit("mu_Pa_s") == ("mu", "Pa*s")
    assert column_unit("mu_kPa_s") == ("mu", "kPa*s")
    assert column_unit("Wy0_um") == ("Wy0", "um")
    assert column_unit("lambda") == ("lambda", None)
    with pytest.raises(ValueError, match="cannot read the unit 'uN_s'"):
        column_unit("F_uN_s")  # not read as 'F_uN' in seconds


def test_forms_against_hand_values():
    assert k_formulas.evaluate_form("linear", 0.06, -204.0, 15.32) == pytest.approx(3.08)
    # Table 4-1's beta rows at the Fig 4-3 swimmer (beta = 10 in units of 1e-6) give Sec 4.7's K ~ 5.2
    assert k_formulas.evaluate_form("rational", 10.0, 0.036, 2.40, 24.5, 0.12) == pytest.approx(52.1 / 10.12)
    with pytest.raises(ValueError):
        k_formulas.evaluate_form("cubic", 1.0, 1.0)


@pytest.mark.parametrize("form, truth", [("linear", (72.0, -0.5)), ("rational", (0.036, 2.40, 24.5, 0.12))])
def test_initial_coefficients_are_exact_for_exact_data(form, truth):
    x = np.linspace(5.0, 70.0, 7) if form == "rational" else np.linspace(0.05, 0.07, 5)
    K = k_formulas.evaluate_form(form, x, *truth)
    # a linear least-squares solve on exact data: round-off times its conditioning (measured 6e-14)
    np.testing.assert_allclose(k_formulas.initial_coefficients(form, x, K), truth, rtol=1e-8)


def test_r_squared_limits():
    y = np.array([1.0, 2.0, 4.0])
    assert k_formulas.r_squared(y, y) == 1.0
    assert k_formulas.r_squared(y, np.full(3, y.mean())) == pytest.approx(0.0)


def test_window_velocity_of_a_straight_path():
    t = np.linspace(0.0, 2.0, 41)
    speed, heading = k_formulas.window_velocity(t, 3.0 * t, -4.0 * t, 0.5, 1.5)
    assert speed == pytest.approx(5.0)
    assert heading == pytest.approx(np.arctan2(-4.0, 3.0))


def test_position_error_of_shifted_and_identical_paths():
    t = np.linspace(0.0, 1.0, 11)
    path = np.column_stack([t, t**2])
    # origins removed: (path + 7) - 7 keeps the rounding of adding 7, <= eps x 8 per coordinate, over L = 2
    eps = np.finfo(float).eps
    np.testing.assert_allclose(k_formulas.position_error(t, path, t, path + 7.0, 2.0), 0.0, atol=2 * 8 * eps / 2.0)
    stretched = np.column_stack([2 * t, t**2])
    np.testing.assert_allclose(k_formulas.position_error(t, stretched, t, path, 2.0), t / 2.0)


# ----------------------------------------------------------------------------------------- regression


@pytest.mark.parametrize("form, truth, x", [
    ("linear", (72.0, -0.5), np.linspace(0.05, 0.07, 12)),
    ("rational", (0.036, 2.40, 24.5, 0.12), np.linspace(5.0, 70.0, 15)),
])
def test_regression_recovers_known_coefficients_within_their_uncertainty(rng, form, truth, x):
    noise = 0.02
    K = k_formulas.evaluate_form(form, x, *truth) + rng.normal(0.0, noise, x.size)
    fitted = fitk.regress(form, x, K)
    for name, value in zip(("a", "b", "c", "d"), truth):  # 4 standard errors (seeded noise)
        assert abs(fitted.coefficients[name] - value) < 4 * fitted.uncertainty[name], name
    assert 0.9 < fitted.r_squared <= 1.0
    assert fitted.points == x.size and fitted.x_range == (x.min(), x.max())


def test_regression_needs_enough_points_and_spread():
    with pytest.raises(SolverError, match="at least 4"):
        fitk.regress("rational", [1.0, 2.0, 3.0], [1.0, 2.0, 3.0])
    with pytest.raises(SolverError, match="same regressor"):
        fitk.regress("linear", [1.0, 1.0, 1.0], [1.0, 2.0, 3.0])


def test_table4_1_regression_gives_the_published_coefficients_back(tmp_path):
    run = api.fitk(CONFIGS / "fsi" / "table4-1.yaml", runs_root=tmp_path)
    published = {f["name"]: f for f in yaml.safe_load((CONFIGS / "k-formulas" / "table4-1.yaml").read_text())["formulas"]}
    assert len(run.result["regression"]) == 11 and len(published) == 12
    for entry in run.result["regression"]:
        # the K points carry 10 significant digits and curve_fit stops at xtol 1.5e-8; the rational forms'
        # conditioning makes that up to 1.3e-7 of a coefficient (d = 0.12 of fig4-13-beta-f)
        for name, value in published[entry["name"]]["coefficients"].items():
            assert entry["coefficients"][name] == pytest.approx(value, rel=1e-6, abs=1e-9), (entry["name"], name)
        assert entry["r_squared"] == pytest.approx(1.0)
    written = yaml.safe_load((run.run_dir / "regression.yaml").read_text())
    assert written["afms"] == "k-formulas" and len(written["formulas"]) == 11
    assert (run.run_dir / "k_regression.png").is_file()


# ---------------------------------------------------------------------------- the round trip (both forms)


def synthetic_fsi(tmp_path: Path, case: dict, label: str = "synthetic", with_series: bool = True):
    """bar2d at K_TRUE, written as an FSI table row (V_ave) and a time series; returns the run."""
    run = api.bar2d(case, runs_root=tmp_path / "truth")
    trajectory = run.table("trajectory")
    if with_series:
        series = trajectory[["t_s", "x_um", "y_um"]].copy()
        series["x_um"] += 123.0  # an FSI export need not start at the origin
        series.to_csv(tmp_path / f"{label}-head.csv", index=False)
    return run


def fit_file(tmp_path: Path, rows: list[str], base: dict, **fit) -> Path:
    (tmp_path / "fsi.csv").write_text("case,L_um,f_Hz,Fa_uN,V_ave_um_s,trajectory\n" + "\n".join(rows) + "\n")
    spec = {"base": base, "fsi": {"table": "fsi.csv", "columns": COLUMNS}, "fit": {"K_start": 1.5, "v_rtol": 1e-5, **fit}}
    path = tmp_path / "fit.yaml"
    path.write_text(yaml.safe_dump(spec))
    return path


def test_round_trip_recovers_K_from_both_csv_forms(tmp_path):
    """v_rtol is the default 1e-4, which the integration can reach: V_CRFT(K) jitters by up to ~4e-5 at rtol
    1e-6 (test_V_of_K_is_smooth_to_the_integrators_noise), so a fit to 1e-5 stalls on that noise (README)."""
    truth = synthetic_fsi(tmp_path, CHEAP)
    V = truth.result["V_ave_um_s"]
    rows = [f"table-form,200,1000,2.7,{V!r},", "series-form,200,1000,2.7,,synthetic-head.csv"]
    v_rtol = 1e-4
    run = api.fitk(fit_file(tmp_path, rows, CHEAP, v_rtol=v_rtol), runs_root=tmp_path / "runs", jobs=1)
    fits = {fit["case"]: fit for fit in run.result["fits"]}
    for label in ("table-form", "series-form"):
        # the fit stops once |V_CRFT / V_FSI - 1| < v_rtol; the smooth V(K) can be off by that plus twice the
        # jitter (the target is itself one sample of it): |dK| <= (1e-4 + 8e-5) / (dlnV/dK = 0.22) = 8e-4,
        # 3e-4 of K_TRUE
        assert fits[label]["converged"], label
        assert abs(fits[label]["rel_error"]) < v_rtol, label
        assert fits[label]["K"] == pytest.approx(K_TRUE, rel=1e-3), label
        assert fits[label]["drag"] == "crft" and fits[label]["second_moment"] == "out_of_plane"
    # the same window of periods, read back from the CSV: x + 123 um and back costs ~eps x 123 um, 1e-13 of
    # the window's ~0.3 um
    assert fits["series-form"]["V_fsi_um_s"] == pytest.approx(V, rel=1e-9)
    assert fits["series-form"]["max_position_error"] < 1e-4  # the model retraces the "FSI" path
    assert fits["table-form"]["solves"] <= 8  # cost guard: bracket + brentq
    for name in ("fits", "evaluations", "trajectories"):
        assert not run.table(name).empty, name
    assert (run.run_dir / "trajectory_comparison.png").is_file()


def test_round_trip_with_the_amplitude_solved_for(tmp_path):
    case = copy.deepcopy(CHEAP)
    case["actuation"]["target_y0a"] = "20 um"
    truth = synthetic_fsi(tmp_path, case, with_series=False)
    rows = [f"amplitude,200,1000,2.7,{truth.result['V_ave_um_s']!r},"]
    base = copy.deepcopy(case)
    base["actuation"]["force_y"]["amplitude"] = "2 uN"  # a different first guess than the truth's
    run = api.fitk(fit_file(tmp_path, rows, base, v_rtol=1e-4), runs_root=tmp_path / "runs", jobs=1)
    fit = run.result["fits"][0]
    assert fit["K"] == pytest.approx(K_TRUE, rel=1e-3)
    assert fit["y0a_um"] == pytest.approx(20.0, rel=1e-4)  # solved to v_rtol / 4 = 2.5e-5


def test_shared_K_of_two_rows_made_with_one_K(tmp_path):
    """At rtol 1e-7 V_CRFT(K) jitters by < 1e-5 (7e-6 over K = 2.5 +- 0.05), so v_rtol = 1e-5 is reachable
    (at the default 1e-6 the row fits stall on a jitter of ~3e-5)."""
    base = copy.deepcopy(CHEAP)
    base["numerics"] = {**base["numerics"], "rtol": 1e-7}
    rows = []
    for label, amplitude in (("weak", "2.0"), ("strong", "3.0")):
        case = copy.deepcopy(base)
        case["actuation"]["force_y"]["amplitude"] = f"{amplitude} uN"
        truth = synthetic_fsi(tmp_path, case, with_series=False)
        rows.append(f"{label},200,1000,{amplitude},{truth.result['V_ave_um_s']!r},")
    path = fit_file(tmp_path, rows, base, mode="shared", v_rtol=1e-5)
    run = api.fitk(path, runs_root=tmp_path / "runs", jobs=2)
    assert run.result["shared"]["K"] == pytest.approx(K_TRUE, rel=1e-3)
    # the rows were made with one K, so what is left is twice the jitter (each target is one sample of it)
    # plus the K tolerance's share, dlnV/dK x v_rtol x K = 0.22 x 2.5e-5: <= 2e-5 (measured 2e-6)
    assert run.result["shared"]["rms_rel_error"] < 1e-4
    for fit in run.result["fits"]:
        assert fit["K"] == pytest.approx(K_TRUE, rel=1e-3)


def test_V_of_K_is_smooth_to_the_integrators_noise():
    """V_CRFT(K) jitters at ~1e-5 relative (LSODA's step choices change with K), which bounds v_rtol."""
    curve = fitk.VelocityOfK(Bar2DCase.model_validate(CHEAP), (4.0, 6.0))
    K = K_TRUE + np.linspace(-1e-4, 1e-4, 5)
    V = np.array([curve(k) for k in K])
    slope = np.polyfit(K, V, 1)
    jitter = np.abs(V - np.polyval(slope, K)).max() / V.mean()
    # the premise of the default v_rtol (1e-4): measured 1-4e-5 on OpenBLAS's kernels, 3e-5 over K = 2.5 +- 0.05
    # (~30 rtol)
    assert jitter < 1e-4
    assert slope[0] > 0  # V rises with K here (c_perp grows faster than c_par, Eq 4.12/4.20)


def test_no_bracket_is_said_with_the_Ks_tried(tmp_path):
    case = Bar2DCase.model_validate(CHEAP)
    curve = fitk.VelocityOfK(case, (4.0, 6.0))
    with pytest.raises(SolverError, match="one sign over the bracket"):
        fitk.fit_K(curve, 1e-12, 1.0, 1e-4, 10, bracket=(0.0, 3.0))
    curve = fitk.VelocityOfK(case, (4.0, 6.0))
    with pytest.raises(SolverError, match="no K within 6 solves"):
        fitk.fit_K(curve, 1e-12, 1.0, 1e-4, 6)


def test_direct_K_gives_each_bar_the_K_of_its_slenderness():
    case = copy.deepcopy(CHEAP)
    case["flagellum"]["taper"] = 0.5
    validated = Bar2DCase.model_validate(case)
    formula = load_case({**case, "drag": {"model": "crft", "K": {"from": str(CONFIGS / "k-formulas" / "table4-1.yaml"),
                                                                   "name": "fig4-10-RH20-Wz20"}}}, Bar2DCase).points[0].case.drag.K
    K = fitk.direct_K(validated, formula)
    widths = 12.0 * (1 - 0.5 * np.arange(8) / 8)  # Eq 4.39 at each bar's proximal end, um
    np.testing.assert_allclose(K, 72.0 * widths / 200.0 - 0.5)


# ----------------------------------------------------------------------------- K formulas in bar2d cases


def with_formula(name: str, **changes) -> dict:
    case = copy.deepcopy(CHEAP)
    case["drag"] = {"model": "crft", "K": {"from": str(CONFIGS / "k-formulas" / "table4-1.yaml"), "name": name}}
    for path, value in changes.items():
        section, key = path.split(".")
        case[section][key] = value
    return case


def test_bar2d_with_a_formula_equals_the_K_it_gives(tmp_path):
    taper = 0.5
    by_formula = api.bar2d(with_formula("fig4-12-taper", **{"flagellum.taper": taper}), runs_root=tmp_path)
    plain = copy.deepcopy(CHEAP)
    plain["flagellum"]["taper"] = taper
    plain["drag"]["K"] = -1.29 * taper + 6.43
    by_value = api.bar2d(plain, runs_root=tmp_path)
    # the same K (both 12-digit case values, 5.785): the same integration, so V_ave agrees to round-off
    assert by_formula.result["V_ave_um_s"] == pytest.approx(by_value.result["V_ave_um_s"], rel=1e-9)
    assert by_formula.result["drag"]["K_formula"]["name"] == "fig4-12-taper"
    assert by_formula.case_hash != by_value.case_hash


def test_a_formula_is_refused_under_the_other_convention():
    with pytest.raises(CaseError, match="holds for second_moment out_of_plane"):
        load_case(with_formula("fig4-12-taper", **{"flagellum.second_moment": "in_plane"}), Bar2DCase)


def test_a_formula_reference_must_name_one_formula(tmp_path):
    case = with_formula("fig4-12-taper")
    case["drag"]["K"].pop("name")
    with pytest.raises(CaseError, match="holds 12 formulas; name one"):
        load_case(case, Bar2DCase)
    case["drag"]["K"]["name"] = "no-such"
    with pytest.raises(CaseError, match="no formula 'no-such'"):
        load_case(case, Bar2DCase)


def test_the_run_key_follows_the_formula_content_not_the_file_name(tmp_path):
    source = yaml.safe_load((CONFIGS / "k-formulas" / "table4-1.yaml").read_text())
    copy_path = tmp_path / "copy.yaml"
    copy_path.write_text(yaml.safe_dump(source))
    case = with_formula("fig4-12-taper")
    original = load_case(case, Bar2DCase)
    case["drag"]["K"]["from"] = str(copy_path)
    copied = load_case(case, Bar2DCase)
    assert original.identity() == copied.identity()
    source["formulas"][8]["coefficients"]["b"] = 6.0
    copy_path.write_text(yaml.safe_dump(source))
    changed = load_case(case, Bar2DCase)
    assert changed.identity() != copied.identity()


def test_a_formula_outside_its_range_warns(tmp_path):
    run = api.bar2d(with_formula("fig4-12-taper"), runs_root=tmp_path)  # lambda = 0 < 0.1
    assert any(w["bound"] == "k_formula_range" for w in run.warnings)


def test_an_interrupted_fit_resumes_from_the_rows_it_finished(tmp_path, monkeypatch):
    from afms_cli.workflows.fitk import rows as runner

    rows = []
    for label, amplitude in (("first", "2.0"), ("second", "3.0")):
        case = copy.deepcopy(CHEAP)
        case["actuation"]["force_y"]["amplitude"] = f"{amplitude} uN"
        rows.append(f"{label},200,1000,{amplitude},{api.bar2d(case, runs_root=tmp_path / 'truth').result['V_ave_um_s']!r},")
    path = fit_file(tmp_path, rows, CHEAP)
    real, calls = runner.fit_row, []

    def interrupted(label, *args):
        calls.append(label)
        if label == "second":
            raise KeyboardInterrupt
        return real(label, *args)

    monkeypatch.setattr(runner, "fit_row", interrupted)
    with pytest.raises(KeyboardInterrupt):
        api.fitk(path, runs_root=tmp_path / "runs", jobs=1)
    assert not list((tmp_path / "runs" / "fitk").glob("[!.]*"))  # no run folder
    calls.clear()
    monkeypatch.setattr(runner, "fit_row", lambda label, *args: calls.append(label) or real(label, *args))
    run = api.fitk(path, runs_root=tmp_path / "runs", jobs=1)
    assert calls == ["second"]  # the first row came from the partial folder
    assert [fit["K"] for fit in run.result["fits"]] == pytest.approx([K_TRUE, K_TRUE], rel=1e-3)
    assert not list((tmp_path / "runs" / "fitk").glob(".partial-*"))


def test_a_fitk_regression_file_feeds_a_bar2d_case_and_a_sweep(tmp_path):
    """regression.yaml of a fitk run is a K-formula file: drag.K: {from: it, name: ...} in bar2d and sweeps."""
    fit = api.fitk(CONFIGS / "fsi" / "table4-1.yaml", runs_root=tmp_path)
    case = copy.deepcopy(CHEAP)
    case["flagellum"]["taper"] = 0.5
    case["drag"]["K"] = {"from": str(fit.run_dir / "regression.yaml"), "name": "fig4-12-taper"}
    run = api.bar2d(case, runs_root=tmp_path)
    assert run.result["drag"]["K"] == pytest.approx(-1.29 * 0.5 + 6.43, rel=1e-9)  # 12-digit values
    base = tmp_path / "base.yaml"
    case["drag"]["K"]["from"] = "formulas.yaml"  # relative to the base case file
    (tmp_path / "formulas.yaml").write_text((fit.run_dir / "regression.yaml").read_text())
    base.write_text(yaml.safe_dump(case))
    sweep = {"command": "bar2d", "base": "base.yaml",
             "axes": [{"parameter": "flagellum.taper", "values": [0.3, 0.6]}]}
    (tmp_path / "sweep.yaml").write_text(yaml.safe_dump(sweep))
    table = api.sweep(tmp_path / "sweep.yaml", runs_root=tmp_path, jobs=1).table("sweep")
    assert len(table) == 2 and table["V_ave_um_s"].notna().all()
