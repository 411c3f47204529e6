"""afms's own 2D FSI (drag model stokes2d) through the shipped case files: REPRODUCTION.md's Sec 4.2 rows
(issue #16, note M), pinned. Slow (about 1 and 3 minutes): pytest -m slow, or make test-slow.

A change here means the 2D Stokes model changed. The pins are afms's values; rel 2e-3 bounds what a
different BLAS's round-off can make of them through LSODA's step choices: the case files run at rtol
1e-5, and going to rtol 1e-6 (another step sequence altogether) moves V_ave by 0.09 %. The thesis's F_a of the uniform swimmer is met within
its 5 % tolerance; its V_ave is not (note M explains why).
"""

import pytest

from afms_cli import api
from tests.helpers import CONFIGS


@pytest.mark.slow
def test_sec_4_2_uniform_headless_in_2d_stokes_flow(runs_root):
    result = api.bar2d(CONFIGS / "fsi2d" / "sec4-2-uniform.yaml", runs_root=runs_root).result
    assert result["F_a_N"] == pytest.approx(2.7e-6, rel=0.05)  # the thesis's FSI force, within its 5 %
    assert result["F_a_N"] == pytest.approx(2.831e-6, rel=2e-3)
    assert result["V_ave_um_s"] == pytest.approx(568.68, rel=2e-3)  # thesis FSI 383.4 um/s: note M
    assert abs(result["resolution_check"]["V_relative_difference"]) < 0.01  # h against 2h
    assert result["hydrodynamics"]["walls"] == "no_slip" and result["min_wall_gap_um"] > 200


@pytest.mark.slow
def test_sec_4_2_sperm_like_in_2d_stokes_flow(runs_root):
    result = api.bar2d(CONFIGS / "fsi2d" / "sec4-2-sperm.yaml", runs_root=runs_root).result
    assert result["F_a_N"] == pytest.approx(2.078e-6, rel=2e-3)  # thesis FSI 4 uN: note M
    assert result["V_ave_um_s"] == pytest.approx(624.52, rel=2e-3)  # thesis FSI 5537 um/s: note M
