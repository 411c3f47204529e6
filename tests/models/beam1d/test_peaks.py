"""Peak location: exact on an analytic response; independent of the grid on a real band."""

import copy

import numpy as np
import pytest

from afms_cli.models.beam1d import solve as beam1d
from afms_cli.models.beam1d.problem import build_problem
from afms_cli.models.beam1d.peaks import locate_peaks
from tests.helpers import validated


def test_lorentzian_peaks_and_widths_are_exact_even_on_a_coarse_grid():
    centres, widths = np.array([1.2e6, 2.0e6, 2.7e6]), np.array([3e3, 8e2, 4e4])  # half widths at half max

    def response(f):
        f = np.asarray(f)[..., None]
        return np.sum(1.0 / (1.0 + ((f - centres) / widths) ** 2), axis=-1)

    grid = np.linspace(1e6, 3e6, 51)  # 40 kHz steps: the narrow peaks fall between grid points
    peaks = locate_peaks(response, grid, response(grid), natural=centres)
    assert len(peaks) == 3
    for peak, centre, width in zip(peaks, centres, widths):
        # located to PEAK_XTOL 1e-10; a neighbour's sloping tail moves a maximum by up to 4e-3 Hz (3.6e-9)
        assert peak.frequency == pytest.approx(centre, rel=1e-7)
        # the neighbours' tails lift the peak by b (3.3e-3 under the 800 Hz one): its half maximum (1 + b) / 2
        # lies where 1 / (1 + u^2) = (1 - b) / 2. Left: the half points' xtol, 1e-10 f = 2e-4 Hz (2.5e-7 of the
        # narrowest width), and the tails' curvature across the peak (< 1e-7)
        background = response(centre) - 1.0
        assert peak.fwhm == pytest.approx(2 * width * np.sqrt((1 + background) / (1 - background)), rel=1e-6)
        assert peak.mode is not None


def test_band_peaks_do_not_depend_on_the_grid(initial_case):
    raw = copy.deepcopy(initial_case)
    results = []
    for points in (101, 20001):
        raw["actuation"] = {"band": {"start": "1 MHz", "stop": "3 MHz", "points": points}, "pressure": "60 kPa",
                            "head_motion": "droplet-phi90"}
        results.append(beam1d.solve_point(validated(raw)).summary["peaks"])
    coarse, fine = results
    assert [p["mode"] for p in coarse] == [p["mode"] for p in fine] == [5, 6, 7]
    for a, b in zip(coarse, fine):  # each grid's peaks are refined to PEAK_XTOL / HALF_XTOL 1e-10 (measured equal)
        assert a["f_Hz"] == pytest.approx(b["f_Hz"], rel=1e-8)
        assert a["v_um_s"] == pytest.approx(b["v_um_s"], rel=1e-8)
        assert a["fwhm_Hz"] == pytest.approx(b["fwhm_Hz"], rel=1e-6)


def test_resonance_width_follows_modal_damping(initial_case):
    """FWHM / f = (S_p^4 + gamma r_n^4) / omega_ns^2 at a resonance of a uniform flagellum (Eq 3.44-3.46)."""
    raw = copy.deepcopy(initial_case)
    raw["actuation"] = {"band": {"start": "1.8 MHz", "stop": "2.1 MHz", "points": 301}, "pressure": "60 kPa",
                        "head_motion": "droplet-phi90"}
    summary = beam1d.solve_point(validated(raw)).summary
    (peak,) = summary["peaks"]
    f = peak["f_Hz"]
    problem = build_problem(validated(raw), 64)
    ratio = f / problem.f_ref
    sperm4 = 2 * np.pi * problem.Z_root * ratio / problem.J_root
    resonance2 = 4 * np.pi**2 * problem.H_root * ratio**2 / problem.J_root
    assert peak["fwhm_Hz"] / f == pytest.approx(sperm4 / resonance2, rel=0.02)
