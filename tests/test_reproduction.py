"""Long reproductions of Chapter 3 through the shipped case files (pytest -m slow, make test-slow).

These pin afms's own values (REPRODUCTION.md), not the thesis's: where they differ, REPRODUCTION.md
explains why, and a change here means the physics changed. Each tolerance is a pin's last digit (half a
unit of it is the rounding) plus the route's own accuracy (peaks located to 1e-10, modes chosen for a 1e-4
relative change); measured at 0.02-0.5 of these bounds.
"""

import numpy as np
import pytest

from afms_cli import api
from tests.helpers import CONFIGS

pytestmark = pytest.mark.slow


def test_table_3_3_initial_three_resonances(runs_root):
    result = api.beam1d(CONFIGS / "table3-3-initial.yaml", runs_root=runs_root).result
    assert [p["mode"] for p in result["peaks"]] == [5, 6, 7]
    # 6 digits (<= 3.9e-6 relative) and 2 decimals (<= 0.005 um/s)
    assert [p["f_Hz"] for p in result["peaks"]] == pytest.approx([1.29852e6, 1.93981e6, 2.70936e6], rel=1e-5)
    assert result["peaks"][1]["v_um_s"] == pytest.approx(63.52, abs=0.01)
    assert result["convergence"]["exact_rel_diff"] < 1e-5


def test_table_3_3_optimized_peak_is_the_14th_mode(runs_root):
    result = api.beam1d(CONFIGS / "table3-3-optimized.yaml", runs_root=runs_root).result
    top = max(result["peaks"], key=lambda p: p["v_um_s"])
    assert top["mode"] == 14
    assert top["f_Hz"] == pytest.approx(2.93925e6, rel=1e-5)
    assert top["v_um_s"] == pytest.approx(181.26, abs=0.02)
    assert top["fwhm_Hz"] == pytest.approx(6193, rel=1e-3)
    assert result["convergence"]["exact_rel_diff"] < 1e-4


def test_satisfactory_band_of_fig_3_19(runs_root):
    result = api.beam1d(CONFIGS / "sec3-7-sfb.yaml", runs_root=runs_root).result
    rows = [p for p in result["points"] if p["series"] == "S_p = 5"]
    omega = np.array([p["scan_value"] for p in rows])
    above = omega[np.array([p["V_cs_1e6"] for p in rows]) >= 2.0]
    assert above.min() == pytest.approx(297.5, abs=0.05)
    assert above.max() == pytest.approx(299.6, abs=0.05)


def test_appendix_a_and_galerkin_agree_over_fig_3_28(runs_root):
    result = api.beam1d(CONFIGS / "fig3-28.yaml", runs_root=runs_root).result
    series = lambda label: [p["v_um_s"] for p in result["points"] if p["series"] == label]  # noqa: E731
    averaged, closed = series("rho_s = 1 kg/m^3, averaged drag"), series("massless, Appendix A")
    assert np.max(np.abs(np.array(averaged) / np.array(closed) - 1)) < 1e-4  # the modes' 1e-4 target (4.8e-5)


def _band_at(run, threshold, line):
    reduction = next(r for r in run.result["reports"] if r["kind"] == "band" and r["threshold"] == threshold)
    return next(b for b in reduction["bands"] if abs(b["line"] - line) < 1e-9)


def test_fig_3_19_map_bands(runs_root):
    run = api.sweep(CONFIGS / "fig3-19.yaml", runs_root=runs_root)
    band = _band_at(run, 2.0, 5.0)
    # 2 decimals (<= 0.005) of band edges interpolated on the map's grid
    assert (band["low"], band["high"]) == pytest.approx((297.49, 299.62), abs=0.01)  # thesis 297.5-299.5
    sfb = _band_at(run, 1.0, 6.0)
    assert (sfb["low"], sfb["high"]) == pytest.approx((296.43, 300.68), abs=0.01)  # thesis 296-301


def test_fig_3_26_slope_is_minus_one(runs_root):
    run = api.sweep(CONFIGS / "fig3-26.yaml", runs_root=runs_root)
    fit = next(r for r in run.result["reports"] if r["kind"] == "maximum")["fit"]
    assert fit["slope"] == pytest.approx(-0.991, abs=0.002)  # our value; the thesis's -1 (REPRODUCTION.md)
