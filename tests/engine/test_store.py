"""Run store: keys cover what changes a result; writes are atomic; a failed run leaves nothing."""

import json

import pytest

from afms_cli.engine import pipeline
from afms_cli.engine import store
from afms_cli.errors import SolverError


def test_key_changes_with_case_command_schema_and_model_version(monkeypatch):
    case = {"case": {"a": "1.0 m"}}
    key = store.case_key("beam1d", case)
    assert key == store.case_key("beam1d", json.loads(json.dumps(case)))
    assert key != store.case_key("head", case)
    assert key != store.case_key("beam1d", {"case": {"a": "2.0 m"}})
    monkeypatch.setattr(store, "MODEL_VERSION", "999")
    assert key != store.case_key("beam1d", case)
    monkeypatch.undo()
    monkeypatch.setattr(store, "SCHEMA_VERSION", "999")
    assert key != store.case_key("beam1d", case)


def test_commit_is_all_or_nothing(tmp_path):
    run_store = store.RunStore(tmp_path)
    with pytest.raises(RuntimeError):
        with run_store.staging("beam1d", "abc") as staged:
            (staged / "half.parquet").write_text("partial")
            raise RuntimeError("killed")
    assert list((tmp_path / "beam1d").iterdir()) == []
    assert run_store.find("beam1d", "abc") is None


def test_first_commit_wins_without_force(tmp_path):
    run_store = store.RunStore(tmp_path)
    for content in ("first", "second"):
        with run_store.staging("beam1d", "k") as staged:
            store.atomic_write_text(staged / store.SUMMARY_FILE, json.dumps({"v": content}))
            run_store.commit(staged, "beam1d", "k", replace=False)
    assert run_store.read_summary(tmp_path / "beam1d" / "k") == {"v": "first"}
    with run_store.staging("beam1d", "k") as staged:
        store.atomic_write_text(staged / store.SUMMARY_FILE, json.dumps({"v": "forced"}))
        run_store.commit(staged, "beam1d", "k", replace=True)
    assert run_store.read_summary(tmp_path / "beam1d" / "k") == {"v": "forced"}
    assert sorted(p.name for p in (tmp_path / "beam1d").iterdir()) == ["k"]


def test_solver_failure_writes_nothing_and_names_the_case(tmp_path, initial_case, monkeypatch):
    from afms_cli.models.beam1d import solve as beam1d

    def broken(problem, method, basis, frequency):
        raise FloatingPointError("overflow in the modal solve")

    monkeypatch.setattr(beam1d, "response", broken)
    with pytest.raises(SolverError) as caught:
        pipeline.execute("beam1d", initial_case, runs_root=tmp_path)
    message = str(caught.value)
    assert "overflow" in message and "L=0.00025 m" in message and "E=2e+08 Pa" in message  # the case is named
    assert not any(p.name.startswith("beam1d") and any(p.iterdir()) for p in tmp_path.iterdir())


def test_non_finite_results_are_refused(tmp_path, initial_case, monkeypatch):
    from afms_cli.models.beam1d import solve as beam1d

    original = beam1d.response

    def with_nan(*args, **kwargs):
        values = original(*args, **kwargs)
        values["velocity"] = values["velocity"] * float("nan")
        return values

    monkeypatch.setattr(beam1d, "response", with_nan)
    with pytest.raises(SolverError, match="non-finite"):
        pipeline.execute("beam1d", initial_case, runs_root=tmp_path)
    assert not (tmp_path / "beam1d").exists() or not any((tmp_path / "beam1d").iterdir())


def _key(raw):
    from afms_cli.inputs.expand import load_case
    from afms_cli.models.beam1d.case import Beam1DCase

    return store.case_key("beam1d", load_case(raw, Beam1DCase).identity())


@pytest.mark.parametrize("section, change", [
    ("numerics", {"modes": 17}),
    ("numerics", {"rtol": 1e-5}),
    ("numerics", {"method": "exact"}),
    ("numerics", {"transient": {"periods": 5}}),
    ("drag", {"profile": "averaged"}),
    ("outputs", {"profile_instants": 8}),
    ("fluid", {"viscosity": "0.03 Pa*s"}),
    ("head", {"radius": "20 um"}),
    ("material", {"youngs_modulus": "201 MPa", "density": "1200 kg/m^3", "loss_factor": 0}),
    ("actuation", {"frequency": "1.95 MHz", "pressure": "60 kPa", "head_motion": "droplet-phi90"}),
    ("scan", {"parameter": "flagellum.length", "values": ["250 um", "260 um"]}),
    ("series", [{"label": "a", "set": {"material.loss_factor": 0.01}}]),
])
def test_every_section_of_a_real_case_enters_its_key(initial_case, section, change):
    changed = {**initial_case, section: change}
    assert _key(changed) != _key(initial_case)


def test_title_and_equivalent_units_do_not_change_the_key(initial_case):
    same = {**initial_case, "title": "another title",
            "flagellum": {"length": "0.25 mm", "diameter_ratio": 0.1}}
    assert _key(same) == _key(initial_case)


def test_code_digest_enters_the_key(initial_case, monkeypatch):
    key = _key(initial_case)
    monkeypatch.setattr(store, "code_digest", lambda: "0000000000000000")
    assert _key(initial_case) != key
