"""The command line end to end through typer's CliRunner: runs, the run store, JSON, exit codes."""

import json
import os
import subprocess
import sys

import pyarrow.parquet as pq
import pytest

from afms_cli.engine.registry import COMMANDS
from tests.helpers import CONFIGS, invoke, write_yaml

DESIGN_CARD_COMMANDS = ["head", "beam1d", "sweep", "fitk", "bar2d", "steer", "compare-exp"]


def test_help_lists_the_seven_commands(app):
    result = invoke(app, "--help")
    assert result.exit_code == 0
    for name in DESIGN_CARD_COMMANDS:
        assert name in result.output
    assert set(COMMANDS) == set(DESIGN_CARD_COMMANDS)


def test_beam1d_runs_then_answers_from_the_store(app, tmp_path, initial_case):
    case = write_yaml(tmp_path, initial_case)
    runs = tmp_path / "runs"
    first = invoke(app, "beam1d", case, "--json", "--runs", runs)
    assert first.exit_code == 0, first.output
    payload = json.loads(first.stdout)
    for key in ("run_dir", "cached", "case_hash", "v_um_s", "V_cs", "c_bar", "efficiency", "Sp", "omega_ns"):
        assert key in payload
    assert payload["cached"] is False
    run_dir = tmp_path / payload["run_dir"] if not os.path.isabs(payload["run_dir"]) else payload["run_dir"]
    files = set(os.listdir(run_dir))
    assert {"case.yaml", "summary.json", "profile.parquet", "profile.png"} <= files
    metadata = pq.read_schema(os.path.join(run_dir, "profile.parquet")).metadata
    assert json.loads(metadata[b"afms.case"])["flagellum"]["length"] == "0.00025 m"
    second = invoke(app, "beam1d", case, "--json", "--runs", runs)
    again = json.loads(second.stdout)
    assert again["cached"] is True and again["case_hash"] == payload["case_hash"]
    assert again["v_um_s"] == payload["v_um_s"]
    forced = json.loads(invoke(app, "beam1d", case, "--json", "--force", "--runs", runs).stdout)
    assert forced["cached"] is False and forced["v_um_s"] == payload["v_um_s"]


def test_normalised_case_yaml_reruns_into_the_same_folder(app, tmp_path):
    """case.yaml of a run is itself a case file whose key is the run's key (normalisation is idempotent)."""
    runs = tmp_path / "runs"
    first = json.loads(invoke(app, "beam1d", CONFIGS / "fig3-30-model.yaml", "--json", "--runs", runs).stdout)
    again = json.loads(invoke(app, "beam1d", os.path.join(first["run_dir"], "case.yaml"), "--json",
                              "--runs", runs).stdout)
    assert again["cached"] is True and again["case_hash"] == first["case_hash"]
    assert len(first["points"]) == 62


def test_json_mode_prints_only_json_on_stdout(app, tmp_path, sec39_case):
    case = write_yaml(tmp_path, sec39_case)
    result = invoke(app, "beam1d", case, "--json", "--runs", tmp_path / "runs")
    assert result.exit_code == 0
    json.loads(result.stdout)  # one object, nothing else
    assert "warning: [rft_slenderness]" in result.stderr  # d/L = 0.139 > 0.1: runs, with a warning


def test_warning_is_recorded_in_summary(app, tmp_path, sec39_case):
    case = write_yaml(tmp_path, sec39_case)
    payload = json.loads(invoke(app, "beam1d", case, "--json", "--runs", tmp_path / "runs").stdout)
    summary = json.loads(open(os.path.join(payload["run_dir"], "summary.json")).read())
    assert [w["bound"] for w in summary["warnings"]] == ["rft_slenderness"]


@pytest.mark.parametrize("mutate, fragment", [
    (lambda raw: raw["flagellum"].update(length="-250 um"), "flagellum.length: must be > 0"),
    (lambda raw: raw["flagellum"].update(taper=1), "flagellum.taper: must be < 1"),
    (lambda raw: raw["fluid"].update(viscosity="2 MHz"), "fluid.viscosity: expected a viscosity"),
    (lambda raw: raw.update(extra={}), "extra: unknown key"),
])
def test_bad_input_exits_2_with_one_line_and_writes_nothing(app, tmp_path, initial_case, mutate, fragment):
    mutate(initial_case)
    case = write_yaml(tmp_path, initial_case)
    runs = tmp_path / "runs"
    result = invoke(app, "beam1d", case, "--json", "--runs", runs)
    assert result.exit_code == 2
    assert result.stdout == ""
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and fragment in lines[0] and "Traceback" not in result.stderr
    assert not runs.exists()


def test_missing_file_exits_2(app, tmp_path):
    result = invoke(app, "beam1d", tmp_path / "nope.yaml", "--runs", tmp_path / "runs")
    assert result.exit_code == 2
    assert "cannot read the case file" in result.stderr


def test_head_json_keys(app, tmp_path):
    result = invoke(app, "head", CONFIGS / "table3-1.yaml", "--json", "--runs", tmp_path / "runs")
    assert result.exit_code == 0, result.output
    payload = json.loads(result.stdout)
    for key in ("p_Pa", "y0a_m", "theta0a_rad", "A_acou_m", "y0a_over_A_acou", "points"):
        assert key in payload
    assert payload["p_Pa"] == 60000.0
    # Eq 3.2 in closed form (abs=0: pytest's default abs of 1e-12 is 1e-4 of this 1.3e-8 m)
    assert payload["y0a_m"] == pytest.approx(0.419e-6 * 60e3 / 1.94e6, rel=1e-12, abs=0)


def test_band_json_keys_and_tables(app, tmp_path, initial_case):
    initial_case["actuation"] = {"band": {"start": "1.8 MHz", "stop": "2.1 MHz", "points": 301},
                                 "pressure": "60 kPa", "head_motion": "droplet-phi90"}
    case = write_yaml(tmp_path, initial_case)
    payload = json.loads(invoke(app, "beam1d", case, "--json", "--runs", tmp_path / "runs").stdout)
    assert {"peaks", "v_max_um_s", "f_at_max_Hz"} <= set(payload)
    assert set(payload["peaks"][0]) == {"f_Hz", "v_um_s", "fwhm_Hz", "mode"}
    files = set(os.listdir(payload["run_dir"]))
    assert {"response.parquet", "peaks.parquet", "natural_frequencies.parquet", "response.png",
            "efficiency.png"} <= files


def test_module_entry_point_and_help_as_a_process(tmp_path):
    result = subprocess.run([sys.executable, "-m", "afms_cli", "--help"], capture_output=True, text=True, check=False)
    assert result.returncode == 0 and "beam1d" in result.stdout


def test_help_does_not_import_the_numerical_stack():
    code = ("import sys; from afms_cli.cli import build_app; build_app(); "
            "print(any(m in sys.modules for m in ('numpy', 'scipy', 'pandas', 'matplotlib', 'pint')))")
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert result.stdout.strip() == "False"
