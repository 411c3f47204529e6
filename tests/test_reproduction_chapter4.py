"""Chapter 4 through the shipped case files: afms's own values of REPRODUCTION.md (Chapter 4), pinned.

The Sec 4.2 pins are fast and run by default; the Fig 4-7 study is slow (pytest -m slow). A change here
means the physics changed; REPRODUCTION.md notes H and I explain the differences from the thesis.
"""

import numpy as np
import pytest

from afms_cli import api
from tests.helpers import CONFIGS


def test_fig_4_2_uniform_headless_at_K_3p2(runs_root):
    points = {p["series"]: p for p in api.bar2d(CONFIGS / "fig4-2.yaml", runs_root=runs_root).result["points"]}
    thesis_convention = points["I = W_y W_z^3/12 (thesis K)"]
    assert thesis_convention["V_ave_um_s"] == pytest.approx(380.1, rel=2e-3)  # FSI 383.4 um/s
    assert thesis_convention["F_a_N"] == pytest.approx(3.552e-6, rel=2e-3)
    assert thesis_convention["y0a_um"] == pytest.approx(20.0, rel=1e-4)  # target_y0a, met to target_rtol
    assert points["I = W_z W_y^3/12 (in-plane bending)"]["V_ave_um_s"] == pytest.approx(3575, rel=2e-3)


def test_fig_4_3_sperm_like_at_K_5p2(runs_root):
    result = api.bar2d(CONFIGS / "fig4-3.yaml", runs_root=runs_root).result
    assert result["V_ave_um_s"] == pytest.approx(5658, rel=2e-3)  # FSI 5537 um/s
    assert result["F_a_N"] == pytest.approx(4.086e-6, rel=2e-3)  # FSI 4 uN
    assert result["settled"]


@pytest.mark.slow
def test_fig_4_7_convergence_in_N(runs_root):
    table = api.sweep(CONFIGS / "fig4-7.yaml", runs_root=runs_root).table("sweep")
    N, V = np.asarray(table["numerics.bars"]), np.asarray(table["V_ave_um_s"])
    assert V[N == 20][0] == pytest.approx(149.7, rel=2e-3)
    assert V[N == 60][0] == pytest.approx(148.3, rel=2e-3)
    assert np.all(np.abs(np.diff(V[N >= 5])) < 3.0)  # nearly flat above N = 5


def test_sec_4_2_fitted_Ks(runs_root):
    """Note J: the K of each Sec 4.2 FSI case (thesis: 3.2 and 5.2), second moment W_y W_z^3/12."""
    fits = {fit["case"]: fit for fit in api.fitk(CONFIGS / "fsi" / "sec4-2.yaml", runs_root=runs_root).result["fits"]}
    assert fits["uniform-headless"]["K"] == pytest.approx(3.2171, rel=1e-3)
    assert fits["sperm-like"]["K"] == pytest.approx(5.1405, rel=1e-3)
    for fit in fits.values():
        # the file's v_rtol (1e-4), met by a converged fit; and a cost guard of the K search
        assert abs(fit["rel_error"]) < 1e-4 and fit["solves"] <= 8
        assert fit["second_moment"] == "out_of_plane" and fit["drag"] == "crft"


def test_fig_4_12_direct_K_and_RFT_errors(runs_root):
    """Note J: direct-K -12.0 % (thesis: around 12 %), RFT -93.8 % (thesis: over 90 %) at lambda = 0.9."""
    fit = api.fitk(CONFIGS / "fsi" / "fig4-12.yaml", runs_root=runs_root).result["fits"][0]
    # pinned to 3 decimals (<= 5e-4; -0.1205 here) plus the fitted K's share (v_rtol 1e-4)
    assert fit["direct_K"]["rel_error"] == pytest.approx(-0.120, abs=2e-3)
    assert fit["rft"]["rel_error"] == pytest.approx(-0.938, abs=2e-3)
    assert fit["K"] == pytest.approx(5.1405, rel=1e-3)


@pytest.mark.slow
def test_table_5_1_shared_K(runs_root):
    result = api.fitk(CONFIGS / "fsi" / "table5-1.yaml", runs_root=runs_root).result
    assert result["shared"]["K"] == pytest.approx(3.708, rel=2e-3)
    assert result["shared"]["rms_rel_error"] == pytest.approx(0.028, abs=2e-3)
    Ks = [fit["K"] for fit in result["fits"]]
    assert Ks == sorted(Ks)  # K rises slowly with the amplitude


def test_fig_4_20_acoustic_manoeuvre(runs_root):
    """Note K: about 5 deg after the first turn, close to 60 deg after 100 periods, then a line at ~60 deg."""
    periods = api.steer(CONFIGS / "fig4-20.yaml", runs_root=runs_root).table("periods")
    body = np.degrees(np.unwrap(np.radians(periods["body_angle_deg"].to_numpy())))
    # the file's rtol 1e-5 holds these angles to ~0.01 deg of rtol 1e-6 at periods 10 and 110, less later
    # (BENCHMARKS.md): 0.05 and 0.1 deg are that accuracy (measured 2e-4 to 0.022 deg on OpenBLAS's kernels)
    assert body[9] == pytest.approx(4.33, abs=0.05)
    assert body[109] == pytest.approx(55.58, abs=0.05)
    assert periods["heading_deg"].to_numpy()[120:150].mean() == pytest.approx(61.45, abs=0.1)
