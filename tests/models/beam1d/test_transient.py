"""Transient solution of Eq 3.40 (solve_ivp) settling onto the steady state; a cost guard on the stiff solve."""

import copy

import pytest

from afms_cli.models.beam1d import solve as beam1d
from tests.helpers import validated

#: Cost allowed for 20 periods of the damped Sec 3.9 swimmer with 16 modes (BDF, rtol 1e-8, constant
#: analytic Jacobian): measured 6563 evaluations and 562 LU factorisations on 2026-12-14, 6278-6507 and
#: 530-554 on another CPU with OpenBLAS's Haswell, Sandybridge and Prescott kernels (the step sequence
#: follows the round-off).
NFEV_BOUND_DAMPED = 8000
NLU_BOUND_DAMPED = 700


def test_transient_of_damped_swimmer_settles_on_steady_state(sec39_case):
    raw = copy.deepcopy(sec39_case)
    raw["numerics"] = {"modes": 16, "transient": {"periods": 20}}
    result = beam1d.solve_point(validated(raw))
    transient = result.summary["transient"]
    # what is left of the transient after 20 periods (2.7e-5; 4e-6 after 40): physics, not tolerance (the
    # integration's error is ~rtol = 1e-8)
    assert transient["rel_diff_to_steady"] < 1e-4
    assert transient["settled"]
    assert transient["njev"] == 0  # the constant analytic Jacobian is used, never a finite-difference one
    assert transient["nfev"] < NFEV_BOUND_DAMPED
    assert transient["nlu"] < NLU_BOUND_DAMPED
    periods = result.tables["transient"]["v_um_s"]
    assert abs(periods[-1] - result.summary["v_um_s"]) < abs(periods[0] - result.summary["v_um_s"])


def test_transient_of_massless_flagellum_settles(initial_case):
    raw = copy.deepcopy(initial_case)
    raw["material"]["density"] = "0 kg/m^3"
    raw["numerics"] = {"modes": 10, "transient": {"periods": 4}}
    transient = beam1d.solve_point(validated(raw)).summary["transient"]
    # the slowest mode decays by only 0.078 per period: its near-static bend is still there and changes the
    # mean thrust at second order (2.5e-5, the same after 8 periods); integration error ~rtol = 1e-8
    assert transient["rel_diff_to_steady"] < 1e-4


@pytest.mark.parametrize("method", ["BDF", "Radau", "LSODA"])
def test_transient_integrators_agree(sec39_case, method):
    raw = copy.deepcopy(sec39_case)
    raw["numerics"] = {"modes": 12, "transient": {"periods": 20, "rtol": 1e-7, "method": method}}
    transient = beam1d.solve_point(validated(raw)).summary["transient"]
    # the transient's remainder after 20 periods (3e-5, as with BDF at rtol 1e-8); the methods differ by ~rtol
    assert transient["rel_diff_to_steady"] < 1e-4


def test_transient_converges_with_tolerance(sec39_case):
    raw = copy.deepcopy(sec39_case)
    last = []
    for rtol in (1e-6, 1e-8, 1e-10):
        raw["numerics"] = {"modes": 12, "transient": {"periods": 10, "rtol": rtol}}
        last.append(beam1d.solve_point(validated(raw)).summary["transient"]["last_period_v_um_s"])
    reference = last[2]
    assert abs(last[1] - reference) < abs(last[0] - reference)
    # an integration over 10 periods is good to rtol times the global error's growth: measured 4-50 rtol at
    # rtol 1e-6 to 1e-8 on OpenBLAS's kernels (the error at one rtol moves 5x with the round-off), 124 at 1e-10
    assert abs(last[1] - reference) / abs(reference) < 1e3 * 1e-8
