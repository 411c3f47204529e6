"""afms's 3D nonlocal slender-body model (drag model sbt3d) through the shipped case files: REPRODUCTION.md's
Sec 4.2 rows (issue #17, note N), pinned. Slow (about 20 s each): pytest -m slow, or make test-slow.

A change here means the 3D model changed. The pins are afms's values; rel 2e-3 bounds what a different
BLAS's round-off can make of them through LSODA's step choices (rtol 1e-6; rtol 1e-7 moves V_ave by
1e-5, N = 20 or 80 bars by 3e-4). They are not the thesis's 2D FSI numbers (383.4 and 5537 um/s): note N.
"""

import pytest

from afms_cli import api
from tests.helpers import CONFIGS


@pytest.mark.slow
def test_sec_4_2_uniform_headless_in_3d(runs_root):
    result = api.bar2d(CONFIGS / "sbt3d" / "sec4-2-uniform.yaml", runs_root=runs_root).result
    assert result["F_a_N"] == pytest.approx(4.766e-6, rel=2e-3)
    assert result["V_ave_um_s"] == pytest.approx(1233.06, rel=2e-3)
    assert result["hydrodynamics"]["wall_distance_um"] is None


@pytest.mark.slow
def test_sec_4_2_sperm_like_in_3d(runs_root):
    result = api.bar2d(CONFIGS / "sbt3d" / "sec4-2-sperm.yaml", runs_root=runs_root).result
    assert result["F_a_N"] == pytest.approx(5.562e-6, rel=2e-3)
    assert result["V_ave_um_s"] == pytest.approx(380.68, rel=2e-3)
