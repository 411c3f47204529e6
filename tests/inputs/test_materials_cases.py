"""Master-curve materials in beam1d and bar2d cases (Sec 5.2, 5.4) and the shipped master-curve files."""

from __future__ import annotations

import copy
import importlib.util
import math

import numpy as np
import pytest
import yaml

from afms_cli import api
from afms_cli.models.bar2d.case import Bar2DCase
from afms_cli.inputs.expand import load_case
from afms_cli.models.beam1d.case import Beam1DCase
from afms_cli.errors import CaseError
from afms_cli.units import NORMALISED_DIGITS
from tests.helpers import CONFIGS, SEC39_SWIMMER
from tests.workflows.fitk.test_fitk import CHEAP

MASTER = CONFIGS / "materials" / "phrozen.master.yaml"
#: A derived material value is rounded to the case's 12 significant digits (<= 5e-12 relative): twice that.
CASE_RTOL = 10.0 ** (1 - NORMALISED_DIGITS)


def beam_case(tmp_path, frequency="100 Hz", **material):
    raw = copy.deepcopy(SEC39_SWIMMER)
    raw["actuation"]["frequency"] = frequency
    raw["material"] = {"from": str(MASTER), "density": "1200 kg/m^3", **material}
    path = tmp_path / "case.yaml"
    path.write_text(yaml.safe_dump(raw))
    return path


def master():
    from afms_cli.schema.master_curve import MasterCurve
    from afms_cli.inputs.references import read_master_file

    return MasterCurve.model_validate(read_master_file(MASTER))


# ------------------------------------------------------------------------------------------ in cases


def test_beam1d_gets_E_and_gamma_of_the_curve_at_its_frequency(tmp_path):
    for frequency in (100.0, 500.0, 4600.0):
        case = load_case(beam_case(tmp_path, f"{frequency} Hz"), Beam1DCase).points[0].case
        E, gamma, outside = master().at(frequency)
        assert not outside
        assert case.material.youngs_modulus == pytest.approx(E, rel=CASE_RTOL)
        assert case.material.loss_factor == pytest.approx(gamma, rel=CASE_RTOL)


def test_at_a_fixed_frequency_ignores_the_actuation(tmp_path):
    case = load_case(beam_case(tmp_path, "4600 Hz", at="100 Hz"), Beam1DCase).points[0].case
    assert case.material.youngs_modulus == pytest.approx(master().at(100.0)[0], rel=CASE_RTOL)


def test_normalised_case_keeps_the_curve_not_the_derived_values_and_reloads_alike(tmp_path):
    loaded = load_case(beam_case(tmp_path), Beam1DCase)
    normalised = loaded.normalised()
    assert "youngs_modulus" not in normalised["material"] and "master" in normalised["material"]
    assert normalised["material"]["at"] == "actuation"
    again = load_case(normalised, Beam1DCase)
    assert again.points[0].case == loaded.points[0].case
    assert again.identity() == loaded.identity()


def test_a_scan_over_frequency_rederives_the_material_at_every_point(tmp_path):
    path = beam_case(tmp_path)
    raw = yaml.safe_load(path.read_text())
    raw["scan"] = {"parameter": "actuation.frequency", "values": ["100 Hz", "1000 Hz"]}
    path.write_text(yaml.safe_dump(raw))
    points = load_case(path, Beam1DCase).points
    moduli = [point.case.material.youngs_modulus for point in points]
    assert moduli[1] > moduli[0]
    assert moduli == pytest.approx([master().at(100.0)[0], master().at(1000.0)[0]], rel=CASE_RTOL)


def test_bar2d_gets_the_kelvin_voigt_viscosity_of_eq_5_1(tmp_path):
    raw = copy.deepcopy(CHEAP)
    raw["material"] = {"from": str(MASTER), "at": "actuation"}
    case = load_case(raw, Bar2DCase).points[0].case
    E, gamma, _ = master().at(1000.0)
    assert case.material.youngs_modulus == pytest.approx(E, rel=CASE_RTOL)
    assert case.material.viscosity == pytest.approx(gamma * E / (2 * math.pi * 1000.0), rel=CASE_RTOL)  # Eq 5.1


def test_the_key_follows_the_curve_content_not_the_file_name(tmp_path):
    copy_path = tmp_path / "renamed.master.yaml"
    copy_path.write_text(MASTER.read_text())
    first = load_case(beam_case(tmp_path), Beam1DCase).identity()
    raw = yaml.safe_load((tmp_path / "case.yaml").read_text())
    raw["material"]["from"] = str(copy_path)
    second = load_case(raw, Beam1DCase).identity()
    assert first == second
    changed = yaml.safe_load(MASTER.read_text())
    changed["E_Pa"][10] *= 1.01
    copy_path.write_text("afms: master-curve\n" + yaml.safe_dump({k: v for k, v in changed.items() if k != "afms"}))
    assert load_case(raw, Beam1DCase).identity() != first


def test_extrapolation_is_flagged_in_the_run(tmp_path):
    raw = copy.deepcopy(SEC39_SWIMMER)
    raw["actuation"]["frequency"] = "1 GHz"
    raw["material"] = {"from": str(MASTER), "density": "1200 kg/m^3"}
    run = api.beam1d(raw, runs_root=tmp_path / "runs")
    assert any(warning["bound"] == "material_extrapolated" for warning in run.warnings)


@pytest.mark.parametrize("material, message", [
    ({"youngs_modulus": "10 MPa"}, "material.youngs_modulus: the master curve"),
    ({"colour": "grey"}, "material.colour: unknown key"),
])
def test_bad_material_references(tmp_path, material, message):
    with pytest.raises(CaseError) as error:
        load_case(beam_case(tmp_path, **material), Beam1DCase)
    assert message in str(error.value)


def test_a_band_needs_a_fixed_at(tmp_path):
    raw = yaml.safe_load(beam_case(tmp_path).read_text())
    raw["actuation"].pop("frequency")
    raw["actuation"]["band"] = {"start": "100 Hz", "stop": "1 kHz", "points": 11}
    with pytest.raises(CaseError, match="a band has none"):
        load_case(raw, Beam1DCase)
    raw["material"]["at"] = "500 Hz"
    case = load_case(raw, Beam1DCase).points[0].case
    assert case.material.youngs_modulus == pytest.approx(master().at(500.0)[0], rel=CASE_RTOL)


def test_missing_and_wrong_master_files(tmp_path):
    raw = yaml.safe_load(beam_case(tmp_path).read_text())
    raw["material"]["from"] = str(tmp_path / "nothing.yaml")
    with pytest.raises(CaseError, match="no such master-curve file"):
        load_case(raw, Beam1DCase)
    (tmp_path / "other.yaml").write_text("afms: k-formulas\nformulas: []\n")
    raw["material"]["from"] = str(tmp_path / "other.yaml")
    with pytest.raises(CaseError, match="not a master-curve file"):
        load_case(raw, Beam1DCase)


def test_at_without_a_curve_is_refused():
    raw = copy.deepcopy(SEC39_SWIMMER)
    raw["material"]["at"] = "100 Hz"
    with pytest.raises(CaseError, match="'at' places the case on a master curve"):
        load_case(raw, Beam1DCase)


# ------------------------------------------------------------------------------------------ shipped files


def synthetic_generator():
    spec = importlib.util.spec_from_file_location("synthetic_dma", CONFIGS / "materials" / "synthetic_dma.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.mark.parametrize("name", ["phrozen", "peg"])
def test_shipped_master_files_are_what_their_fits_write(tmp_path, name):
    run = api.compare_exp(CONFIGS / "materials" / f"{name}.yaml", runs_root=tmp_path / "runs")
    written = yaml.safe_load((run.run_dir / "master.yaml").read_text())
    shipped = yaml.safe_load((CONFIGS / "materials" / f"{name}.master.yaml").read_text())
    assert written.keys() == shipped.keys()
    for key in ("C1", "C2", "E_Pa", "loss_factor", "log10_f_Hz"):
        # the same fit of the same file: it stops at LSQ_TOL = 1e-10, far inside this (measured 1e-13)
        np.testing.assert_allclose(written[key], shipped[key], rtol=1e-8)


def test_shipped_synthetic_dma_is_what_the_generator_writes(tmp_path):
    generator = synthetic_generator()
    rng = np.random.default_rng(generator.SEED)
    for name in generator.MATERIALS:
        path = generator.write(name, tmp_path, rng)
        assert path.read_text() == (CONFIGS / "materials" / path.name).read_text()


def test_phrozen_master_gives_the_generating_curve_at_the_actuation_frequencies():
    """The synthetic data's own truth, which no fit parameter can tune: E and gamma at 100 and 500 Hz."""
    spec = synthetic_generator().MATERIALS["phrozen"]
    a, b, x_t, w = spec["E"]
    g0, g1, x_p, s = spec["tan"]

    def E_true(f):
        x = math.log10(f)
        return 10.0 ** (a + b * (1.0 + math.tanh((x - x_t) / w)) / 2.0)

    anchor = 1e8 / E_true(0.1)  # the IET anchor at the sweep's lowest frequency read at T0
    for f in (100.0, 500.0):
        E, gamma, outside = master().at(f)
        x = math.log10(f)
        assert not outside
        # 3 standard errors of a degree-7 curve through the 130 noisy points (1 % on E, 2 % on tan delta):
        # 1.0 % for E over its anchor, 0.9 % for gamma (measured 0.36 % and 0.52 %)
        E_error, gamma_error = curve_standard_errors(f, 0.1)
        assert E == pytest.approx(anchor * E_true(f), rel=3 * E_error)
        assert gamma == pytest.approx(g0 + g1 * math.exp(-0.5 * ((x - x_p) / s) ** 2), rel=3 * gamma_error)


def curve_standard_errors(frequency_Hz: float, anchor_Hz: float, degree: int = 7) -> tuple[float, float]:
    """Relative standard errors of E(f) / E(anchor) and of gamma(f) of a least-squares polynomial master curve
    through the shipped phrozen DMA points at the master file's WLF shifts (numpy.polyfit's covariance, the
    residuals giving the noise): the statistical error of such a curve, which afms does not report."""
    from afms_cli.physics.viscoelastic import wlf_log_shift

    curve = yaml.safe_load(MASTER.read_text())
    T, f, E, tan = np.genfromtxt(CONFIGS / "materials" / "phrozen-synthetic-dma.csv", delimiter=",", comments="#",
                                 skip_header=2, unpack=True)
    x = np.log10(f) + wlf_log_shift(T, curve["reference_temperature_C"], curve["C1"], curve["C2"])
    centre, half_width = (x.max() + x.min()) / 2, (x.max() - x.min()) / 2

    def powers(frequency):
        return np.vander([(math.log10(frequency) - centre) / half_width], degree + 1)[0]

    errors = []
    for values, row in ((E, powers(frequency_Hz) - powers(anchor_Hz)), (tan, powers(frequency_Hz))):
        _, covariance = np.polyfit((x - centre) / half_width, np.log10(values), degree, cov=True)
        errors.append(math.log(10.0) * math.sqrt(row @ covariance @ row))
    return errors[0], errors[1]


def test_a_copy_with_another_frequency_rederives_the_material(tmp_path):
    """Regression test for issue #7's review: model_copy kept the E derived at the old frequency."""
    raw = copy.deepcopy(CHEAP)
    raw["material"] = {"from": str(MASTER)}
    case = load_case(raw, Bar2DCase).points[0].case
    moved = case.model_copy(update={"actuation": case.actuation.model_copy(update={"frequency": 100.0})})
    assert moved.material.youngs_modulus == pytest.approx(master().at(100.0)[0], rel=CASE_RTOL)
    assert case.material.youngs_modulus == pytest.approx(master().at(1000.0)[0], rel=CASE_RTOL)

