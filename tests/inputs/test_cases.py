"""Case files: units, normalisation, and one clear line naming the field for every kind of bad input."""

import copy

import pytest

from afms_cli.inputs.expand import load_case
from afms_cli.models.beam1d.case import Beam1DCase
from afms_cli.models.head.case import HeadCase
from afms_cli.errors import CaseError


def problems(raw, model=Beam1DCase, ignore=()):
    with pytest.raises(CaseError) as caught:
        load_case(raw, model, ignore_sections=ignore)
    return caught.value.problems


def modified(base, path, value):
    raw = copy.deepcopy(base)
    node = raw
    keys = path.split(".")
    for key in keys[:-1]:
        node = node.setdefault(key, {})
    node[keys[-1]] = value
    return raw


@pytest.mark.parametrize("path, value, expected", [
    ("flagellum.length", "-250 um", "flagellum.length: must be > 0 m"),
    ("flagellum.length", "250 MHz", "flagellum.length: expected a length"),
    ("flagellum.length", "250 parsecz", "flagellum.length: cannot read"),
    ("flagellum.lenght", "250 um", "flagellum.lenght: unknown key (allowed here: diameter"),
    ("flagellum.taper", 1.0, "flagellum.taper: must be < 1"),
    ("flagellum.taper", -0.1, "flagellum.taper: must be >= 0"),
    ("material.youngs_modulus", "200 kg", "material.youngs_modulus: expected a modulus"),
    ("material.density", "-1 kg/m^3", "material.density: must be >= 0"),
    ("fluid.viscosity", "0.02 Pa", "fluid.viscosity: expected a viscosity"),
    ("actuation.head_motion", "droplet", "actuation.head_motion: unknown head-response preset 'droplet'"),
    ("actuation.head_motion", {"y0a": "10 um", "phi_h": 180}, "actuation.head_motion.phi_h: give the unit"),
    ("numerics.modes", 0, "numerics.modes: must be 'auto' or between 1 and 200"),
    ("numerics.method", "spectral", "numerics.method: Input should be 'modal', 'exact' or 'cauchy_euler'"),
    ("bogus", 1, "bogus: unknown key (allowed here: actuation"),
])
def test_bad_input_is_one_line_naming_the_field(initial_case, path, value, expected):
    lines = problems(modified(initial_case, path, value))
    assert len(lines) == 1
    assert lines[0].startswith(expected), lines[0]


def test_inconsistent_sections_are_named(initial_case):
    raw = copy.deepcopy(initial_case)
    raw["flagellum"]["diameter"] = "25 um"
    assert problems(raw) == ["flagellum: give exactly one of 'diameter' and 'diameter_ratio'"]
    raw = copy.deepcopy(initial_case)
    raw["actuation"]["band"] = {"start": "1 MHz", "stop": "3 MHz"}
    assert problems(raw) == ["actuation: give exactly one of 'frequency' and 'band'"]
    raw = copy.deepcopy(initial_case)
    raw["actuation"]["band"] = {"start": "3 MHz", "stop": "1 MHz"}
    del raw["actuation"]["frequency"]
    assert problems(raw)[0].startswith("actuation.band: stop")
    raw = copy.deepcopy(initial_case)
    raw["numerics"] = {"method": "cauchy_euler"}
    assert "Appendix A" in problems(raw)[0]


def test_equal_quantities_normalise_alike(initial_case):
    a = load_case(modified(initial_case, "flagellum.length", "0.25 mm"), Beam1DCase).identity()
    b = load_case(modified(initial_case, "flagellum.length", "250 um"), Beam1DCase).identity()
    c = load_case(modified(initial_case, "flagellum.length", 0.00025), Beam1DCase).identity()
    assert a == b == c


def test_titles_do_not_enter_the_identity(initial_case):
    a = load_case({**initial_case, "title": "one"}, Beam1DCase).identity()
    b = load_case({**initial_case, "title": "two"}, Beam1DCase).identity()
    assert a == b


def test_presets_expand_to_table_3_1(initial_case):
    case = load_case(initial_case, Beam1DCase).points[0].case
    motion = case.actuation.head_motion
    assert (motion.K_u, motion.K_theta, motion.phi_h, motion.preset) == (4.19e-7, 0.00363, 180.0, "droplet-phi90")


def test_length_of_sec_3_7_from_the_presets():
    """xi0a / theta0a = K_u / (K_theta L) = 1 gives L = 115 um (Sec 3.7)."""
    from afms_cli.schema.presets import HEAD_RESPONSE_PRESETS

    K_u, K_theta, _, _ = HEAD_RESPONSE_PRESETS["droplet-phi90"]
    assert K_u / K_theta == pytest.approx(115.4e-6, rel=1e-3)  # 115.4 to its 4 digits (115.43 um)


def test_scan_and_series_expand_into_validated_points(initial_case):
    raw = copy.deepcopy(initial_case)
    raw["scan"] = {"parameter": "flagellum.length", "values": {"start": "100 um", "stop": "300 um", "num": 3}}
    raw["series"] = [{"label": "a", "set": {"material.loss_factor": 0.01}}, {"label": "b", "set": {}}]
    loaded = load_case(raw, Beam1DCase)
    assert len(loaded.points) == 6
    assert [p.scan_value for p in loaded.points[:3]] == pytest.approx([1e-4, 2e-4, 3e-4])
    assert loaded.scan_unit == "m"
    assert loaded.points[0].case.material.loss_factor == 0.01


@pytest.mark.parametrize("scan, expected", [
    ({"parameter": "flagellum.lenght", "values": [1]}, "scan.parameter: unknown field 'flagellum.lenght'"),
    ({"parameter": "flagellum.length", "values": []}, "scan.values: empty"),
    ({"parameter": "flagellum.length", "values": {"start": "1 um", "stop": "1 MHz", "num": 3}}, "scan.values: start"),
    ({"parameter": "flagellum.length", "values": {"start": "-1 um", "stop": "1 um", "num": 3}},
     "[flagellum.length = -1e-06 m] flagellum.length: must be > 0"),
])
def test_bad_scans(initial_case, scan, expected):
    lines = problems({**initial_case, "scan": scan})
    assert lines[0].startswith(expected), lines


def test_head_case_ignores_beam_sections_but_not_unknown_ones(initial_case):
    ignore = ("flagellum", "material", "numerics")
    loaded = load_case(initial_case, HeadCase, ignore_sections=ignore)
    assert loaded.points[0].case.actuation.pressure == 60000.0
    assert problems({**initial_case, "flagelum": {}}, HeadCase, ignore) == [
        "flagelum: unknown key (allowed here: actuation, fluid, head, scan, series, title)"]


def test_yaml_errors_name_the_line(tmp_path):
    path = tmp_path / "bad.yaml"
    path.write_text("fluid:\n  viscosity: 1 Pa*s\nfluid:\n  viscosity: 2 Pa*s\n")
    with pytest.raises(CaseError) as caught:
        load_case(path, Beam1DCase)
    assert caught.value.lines() == [f"{path}: line 3: key 'fluid' appears twice"]
    path.write_text("fluid: [unclosed\n")
    with pytest.raises(CaseError) as caught:
        load_case(path, Beam1DCase)
    assert "not valid YAML" in caught.value.lines()[0]


def test_a_misspelt_required_key_is_one_line_with_the_right_name(initial_case):
    raw = copy.deepcopy(initial_case)
    raw["flagellum"]["lenght"] = raw["flagellum"].pop("length")
    assert problems(raw) == ["flagellum.lenght: unknown key; did you mean 'length' (required, missing)?"]
