"""drag model sbt3d in the bar-joint swimmer: its local limit against bar2d's RFT (a second route), the
small-amplitude limit against the linear solution of the same nonlocal equations, a wall far away against
none, a cheap run end to end through the CLI, and the bad input of a 3D slender-body case. The kernels
and the exact 3D solutions are in tests/physics/test_sbt3d.py."""

from __future__ import annotations

import copy
import json
import math

import numpy as np
import pytest

from afms_cli.models.bar2d.case import Bar2DCommandCase
from afms_cli.models.bar2d.dynamics import Dynamics
from afms_cli.models.bar2d.integrate import integrate
from afms_cli.models.bar2d.measure import measure
from afms_cli.models.bar2d.model import build_model
from afms_cli.physics import bar_joint
from tests.helpers import assert_refused, invoke, magnet_turn
from tests.helpers import write_yaml as write

#: A cheap sbt3d swimmer: the Sec 3.9 (Kaynak) swimmer's shape, circular and tapered, a sphere head,
#: 8 bars, 2 periods.
CHEAP = {
    "fluid": {"viscosity": "1 Pa*s"},
    "head": {"shape": "sphere", "radius": "25 um"},
    "flagellum": {"length": "180 um", "section": "circular", "width": "25 um", "taper": 0.5},
    "material": {"youngs_modulus": "10 MPa", "viscosity": "86.5 Pa*s"},
    "drag": {"model": "sbt3d"},
    "actuation": {"frequency": "4600 Hz", "force_y": {"amplitude": "2 mN", "phase": "0 deg"}},
    "numerics": {"bars": 8, "periods": 2, "velocity_periods": 1, "samples_per_period": 32},
}


def _motion(raw):
    case = Bar2DCommandCase.model_validate(raw)
    model = build_model(case)
    run = integrate(model, case)
    return model, run, measure(model, case, run)


def test_local_limit_is_bar2d_rft():
    """interaction local with a circular section is Eq 3.20/3.21 and Eq 4.40 exactly, so the run is bar2d's
    RFT run: the same matrices to round-off, so V_ave and y0a to the integrator's rtol (1e-6) of the beat."""
    local = copy.deepcopy(CHEAP)
    local["drag"] = {"model": "sbt3d", "interaction": "local"}
    rft = copy.deepcopy(CHEAP)
    rft["drag"] = {"model": "rft"}
    _, _, ours = _motion(local)
    _, _, theirs = _motion(rft)
    assert ours.y0a == pytest.approx(theirs.y0a, rel=1e-5)
    assert ours.V_ave == pytest.approx(theirs.V_ave, rel=1e-3)  # V is ~1 % of the beat speed: 1e-5 / 1e-2


def test_generalized_resistance_of_the_local_limit_is_the_rft_assembly():
    local = copy.deepcopy(CHEAP)
    local["drag"] = {"model": "sbt3d", "interaction": "local"}
    rft = copy.deepcopy(CHEAP)
    rft["drag"] = {"model": "rft"}
    ours = build_model(Bar2DCommandCase.model_validate(local))
    theirs = build_model(Bar2DCommandCase.model_validate(rft))
    q = np.concatenate([[0.3, -0.2], 0.2 * np.sin(np.arange(8))])
    A = Dynamics(ours).hydrodynamics.generalized(q)
    expected = bar_joint.resistance_by_bars(theirs.chain, q) - theirs.chain.joint_damping_matrix
    # sums of a few products of O(1) numbers and one block-diagonal inverse: round-off
    assert np.allclose(A, expected, rtol=1e-11, atol=1e-11 * np.abs(expected).max())


def _tip_height(model, q):
    return bar_joint.nodes(q, 1.0, model.chain.head_radius)[-1, 1]


def _first_harmonic(model, t, states):
    """The tip height's complex amplitude over the samples (one period, endpoint excluded)."""
    tip = np.array([_tip_height(model, q) for q in states])
    return 2.0 * np.mean(tip * np.exp(-2j * math.pi * t))  # trapezoid on a periodic signal: exact for low harmonics


def test_small_heave_matches_the_linear_solution_of_the_same_equations():
    """A root heaved by y0a = 0.01 um (5.6e-5 L), clamped (theta0a = 0): the nonlinear run against the exact
    solution of the linear equations A(q0) q_dot = -K q about the straight state, A(q0) the nonlocal
    resistance there: the frequency-domain part (i omega A + K) Q = forcing plus the transient from rest,
    expm(B t) (-Re Q), B = -A_ff^-1 K_ff (its slowest mode decays by 0.074 per period: e^-0.6 is left at
    period 8, so the transient matters). The tip's first harmonic in period 8 agrees to O((y0a / L)^2) ~ 3e-9
    plus the integrator's rtol (1e-9) on the beat: bound 1e-5."""
    from scipy.linalg import expm

    raw = copy.deepcopy(CHEAP)
    raw["actuation"] = {"frequency": "4600 Hz", "head_motion": {"y0a": "0.01 um", "theta0a": 0.0}}
    raw["numerics"] = {**raw["numerics"], "periods": 8, "rtol": 1e-9}
    case = Bar2DCommandCase.model_validate(raw)
    model = build_model(case)
    run = integrate(model, case)
    samples = case.numerics.samples_per_period
    last = slice(len(run.t) - samples - 1, len(run.t) - 1)
    nonlinear = _first_harmonic(model, run.t[last], run.q[last])

    dynamics = Dynamics(model)
    q0 = bar_joint.straight_state(model.bars)
    A = dynamics.hydrodynamics.generalized(q0) + dynamics.prepared.damping_matrix
    K = dynamics.prepared.stiffness_matrix
    f, p = dynamics.free, dynamics.fixed  # prescribed: y_0 = y0a sin(2 pi t), theta_1 = 0
    heave, omega = model.prescribed.heave, 2.0 * math.pi
    Q_p = np.array([-1j * heave, 0.0])  # y0a sin(omega t) = Re(-i y0a e^(i omega t))
    Q_f = np.linalg.solve(1j * omega * A[np.ix_(f, f)] + K[np.ix_(f, f)],
                          -(1j * omega * A[np.ix_(f, p)] + K[np.ix_(f, p)]) @ Q_p)
    B = -np.linalg.solve(A[np.ix_(f, f)], K[np.ix_(f, f)])
    t = run.t[last]
    states = np.zeros((t.size, model.bars + 2))
    for k, time in enumerate(t):
        states[k, f] = (Q_f * np.exp(1j * omega * time)).real - expm(B * time) @ Q_f.real
        states[k, p] = (Q_p * np.exp(1j * omega * time)).real
    linear = _first_harmonic(model, t, states)
    assert abs(nonlinear - linear) < 1e-5 * abs(linear)
    assert abs(linear) > 0.05 * heave  # the tip does move (not a vacuous comparison)
    Q = np.zeros(model.bars + 2, complex)
    Q[f], Q[p] = Q_f, Q_p
    steady = Q[1] + model.chain.head_radius * Q[2] + 2.0 * Q[2:].sum()  # y_tip to first order, settled
    assert abs(linear - steady) > 1e-4 * abs(steady)  # period 8 is not yet settled: the transient was needed


def test_a_wall_far_away_is_no_wall_and_a_near_one_slows_the_beat():
    """wall_distance 1e4 L changes V_ave and y0a by O(a / h) ~ 1e-5 (the images' strength); a wall 60 um below
    the plane adds drag, so the same force beats less."""
    free = _motion(copy.deepcopy(CHEAP))[2]
    far = copy.deepcopy(CHEAP)
    far["drag"] = {"model": "sbt3d", "wall_distance": "1.8 m"}
    far_motion = _motion(far)[2]
    assert far_motion.y0a == pytest.approx(free.y0a, rel=1e-4)
    assert far_motion.V_ave == pytest.approx(free.V_ave, rel=1e-3)
    near = copy.deepcopy(CHEAP)
    near["drag"] = {"model": "sbt3d", "wall_distance": "60 um"}  # the bound: 2 R_H = 50 um, the blob 26.5 um
    assert _motion(near)[2].y0a < 0.95 * free.y0a


def test_a_cheap_sbt3d_run_end_to_end(tmp_path, app):
    """An sbt3d case through `afms bar2d --json`: finite numbers, the hydrodynamics keys, the store."""
    runs = tmp_path / "runs"
    case = write(tmp_path, CHEAP)
    result = invoke(app, "bar2d", case, "--json", "--runs", runs)
    assert result.exit_code == 0, result.output
    payload = json.loads(result.stdout)
    assert np.isfinite(payload["V_ave_um_s"]) and payload["V_ave_um_s"] != 0
    hydro = payload["hydrodynamics"]
    assert hydro["interaction"] == "nonlocal" and hydro["wall_distance_um"] is None
    assert hydro["resolution"]["gauss_points_per_bar"] >= 2
    assert hydro["equivalent_radii_um"]["root"] == pytest.approx([12.5, 12.5, 12.5])
    again = json.loads(invoke(app, "bar2d", case, "--json", "--runs", runs).stdout)
    assert again["cached"] and again["V_ave_um_s"] == payload["V_ave_um_s"]


def test_other_drag_models_hash_as_before():
    """A crft drag's normal form carries no sbt3d keys (run folders of existing cases keep their hashes)."""
    raw = copy.deepcopy(CHEAP)
    raw["drag"] = {"model": "crft", "K": 3.2}
    dumped = Bar2DCommandCase.model_validate(raw).model_dump()["drag"]
    assert not {"interaction", "points_per_blob", "wall_distance"} & set(dumped)


BAD = {
    "cylinder head": ({"head": {"shape": "cylinder", "radius": "25 um", "depth": "25 um"}}, "a 3D head is a sphere"),
    "not slender": ({"flagellum": {"width": "60 um"}}, "needs at most 0.3"),
    "wall inside the line's blob": ({"drag": {"model": "sbt3d", "wall_distance": "20 um"}}, "must be at least"),
    "local with a wall": ({"drag": {"model": "sbt3d", "interaction": "local", "wall_distance": "80 um"}},
                          "interaction local has no wall"),
    "no head rotational drag": ({"head": {"shape": "sphere", "radius": "25 um", "rotational_drag": "none"}},
                                "head.rotational_drag none"),
    "a uniform flow over a wall": ({"drag": {"model": "sbt3d", "wall_distance": "80 um"},
                                    "flow": {"velocity_x": "1 um/s"}}, "not a Stokes flow"),
    "too many points on the line": ({"flagellum": {"length": "2 mm", "width": "4 um", "taper": 0.0},
                                     "numerics": {"bars": 400}, "drag": {"model": "sbt3d", "points_per_blob": 16}},
                                    "points on the line"),
    "sbt3d key with crft": ({"drag": {"model": "crft", "K": 3.2, "wall_distance": "50 um"}}, "belongs to model sbt3d"),
    "unknown interaction": ({"drag": {"model": "sbt3d", "interaction": "nonlocl"}}, "drag.interaction"),
    "wall distance in a force unit": ({"drag": {"model": "sbt3d", "wall_distance": "2 N"}}, "drag.wall_distance"),
    "too many Gauss points": ({"flagellum": {"taper": 0.9}, "numerics": {"bars": 2}, "drag": {"model": "sbt3d", "points_per_blob": 16}},
                              "Gauss points per bar"),
    "full formulation": ({"numerics": {"formulation": "full"}}, "formulation reduced"),
}


@pytest.mark.parametrize("label", sorted(BAD))
def test_bad_sbt3d_input_is_one_line_exit_2_and_nothing_written(tmp_path, app, label):
    update, expected = BAD[label]
    raw = copy.deepcopy(CHEAP)
    for section, values in update.items():
        base = {} if section == "drag" else raw.get(section, {})
        raw[section] = {**base, **values}
    runs = tmp_path / "runs"
    result = invoke(app, "bar2d", write(tmp_path, raw), "--runs", runs)
    assert_refused(result, expected, runs)


def test_afms_steer_takes_an_sbt3d_swimmer_with_its_magnet_and_acoustic_fluid(tmp_path):
    """afms steer runs an sbt3d swimmer unchanged: its magnet torque through Dynamics' hook and the fluid's
    acoustic oscillation through the bodies' drag (J^T R u); the field's torque turns it."""
    swimmer = copy.deepcopy(CHEAP)
    swimmer["numerics"] = {"bars": 8, "velocity_periods": 1, "rtol": 1e-5}
    headings = magnet_turn(swimmer, tmp_path, "2 mN", "2e-7 A*m^2", {"acoustic_fluid": {"amplitude": "5 um"}})
    assert abs(headings[1] - headings[0]) > 0.1  # degrees; the field's torque turns the body


def test_a_uniform_flow_carries_an_sbt3d_swimmer_with_it():
    """A uniform background flow and no forcing: the swimmer drifts with the flow (the bodies' drag against
    u at each one, Eq B.21/B.22's J^T R u): V = u to the integrator's tolerance."""
    raw = copy.deepcopy(CHEAP)
    raw["actuation"] = {"frequency": "4600 Hz"}
    raw["flow"] = {"velocity_x": "100 um/s", "velocity_y": "-40 um/s"}
    case = Bar2DCommandCase.model_validate(raw, context={"point": True})
    model = build_model(case)
    motion = measure(model, case, integrate(model, case))
    assert motion.velocity[0] == pytest.approx(100e-6, rel=1e-5)
    assert motion.velocity[1] == pytest.approx(-40e-6, rel=1e-5)


def test_the_fluid_force_is_relative_to_the_flow():
    """A swimmer moving with a uniform flow (q_dot = u) feels no fluid force: the thrust of a tethered
    swimmer in a flow is taken against the flow, as RFT's (physics.bar_joint.fluid_force)."""
    raw = copy.deepcopy(CHEAP)
    raw["flow"] = {"velocity_x": "100 um/s", "velocity_y": "-40 um/s"}
    model = build_model(Bar2DCommandCase.model_validate(raw))
    dynamics = Dynamics(model)
    q = np.concatenate([[0.1, 0.2], 0.1 * np.sin(np.arange(model.bars))])
    flow = model.flow.at(q, dynamics.lever, 0.0)
    q_dot = np.zeros(model.bars + 2)
    q_dot[:2] = flow.head
    force = dynamics.hydrodynamics.fluid_force(q, q_dot, dynamics.body_flow(flow))
    scale = np.abs(dynamics.hydrodynamics.resistance(q)).max() * np.abs(flow.head).max()
    assert np.abs(force).max() < 1e-12 * scale  # round-off of the 3B-long products


def test_a_sweep_over_an_sbt3d_case(tmp_path, app):
    """afms sweep runs sbt3d points (2 workers) and reports each one's V_ave."""
    base = write(tmp_path, CHEAP, "base.yaml")
    sweep = {"title": "sbt3d sweep", "command": "bar2d", "base": "base.yaml",
             "axes": [{"parameter": "drag.interaction", "values": ["nonlocal", "local"]}],
             "report": [{"kind": "lines", "x": "drag.interaction", "value": "V_ave_um_s"}]}
    assert base.exists()
    result = invoke(app, "sweep", write(tmp_path, sweep, "sweep.yaml"), "--json", "--runs", tmp_path / "runs")
    assert result.exit_code == 0, result.output
    payload = json.loads(result.stdout)
    assert payload["points"] == 2 and payload["points_failed"] == 0
    import pandas as pd

    table = pd.read_parquet(payload["table"])
    assert np.isfinite(table["V_ave_um_s"]).all() and table["V_ave_um_s"].nunique() == 2  # nonlocal differs from local
