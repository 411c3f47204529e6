"""drag model stokes2d in the bar-joint swimmer: the body map against the RFT assembly (a second route), a
cheap run end to end through the CLI (fields, plots, hydrodynamics keys, the store), the wall contact and
the bad input of a 2D Stokes case. The exact 2D Stokes solutions are in tests/physics/test_stokes2d.py."""

from __future__ import annotations

import copy
import json

import numpy as np
import pytest

from afms_cli.models.bar2d.case import Bar2DCommandCase
from afms_cli.models.bar2d.hydrodynamics import Stokes2D, stokes2d_spec
from afms_cli.models.bar2d.model import build_model
from afms_cli.physics import bar_joint
from tests.helpers import SEED, assert_refused, invoke, magnet_turn
from tests.helpers import write_yaml as write

#: A cheap stokes2d swimmer: 8 bars, 4 um outline spacing (about 110 points), 2 periods, a small field grid.
CHEAP = {
    "fluid": {"viscosity": "0.1 Pa*s"},
    "head": {"shape": "none"},
    "flagellum": {"length": "200 um", "section": "rectangular", "width": "12 um", "depth": "40 um"},
    "material": {"youngs_modulus": "10 MPa", "viscosity": "10 Pa*s"},
    "drag": {"model": "stokes2d", "spacing": "4 um", "resolution_check": False},
    "actuation": {"frequency": "1000 Hz", "force_y": {"amplitude": "2.7 uN", "phase": "0 deg"}},
    "numerics": {"bars": 8, "periods": 2, "velocity_periods": 1, "samples_per_period": 16},
    "outputs": {"field_periods": [2], "field_grid": [21, 11], "centreline_instants": 2},
}


def test_body_map_with_rft_blocks_is_the_rft_assembly():
    """J^T blockdiag(R_i, r_i; c_H, c_H, c_HR) J is physics.bar_joint's resistance (a second route for J)."""
    raw = copy.deepcopy(CHEAP)
    raw["head"] = {"shape": "cylinder", "radius": "20 um"}
    model = build_model(Bar2DCommandCase.model_validate(raw))
    chain = bar_joint.BarChain(model.chain.half_length, model.chain.head_radius, model.chain.c_par, model.chain.c_perp,
                               head_drag=1.7, head_rotational_drag=2.3, stiffness=model.chain.stiffness,
                               damping=model.chain.damping)
    hydro = Stokes2D(model.hydrodynamics, model.bars)
    rng = np.random.default_rng(SEED)
    q = np.concatenate([[0.3, -0.2], 0.3 * rng.standard_normal(model.bars)])
    blocks = [np.diag([1.7, 1.7, 2.3])]
    R_bars = bar_joint.bar_resistance(q[2:], chain.c_par, chain.c_perp, chain.half_length)
    for i in range(model.bars):
        block = np.zeros((3, 3))
        block[:2, :2] = R_bars[i]
        block[2, 2] = (2.0 / 3.0) * chain.c_perp[i] * chain.half_length**3
        blocks.append(block)
    R = np.zeros((3 * len(blocks), 3 * len(blocks)))
    for k, block in enumerate(blocks):
        R[3 * k:3 * k + 3, 3 * k:3 * k + 3] = block
    J = hydro.body_map(q)
    expected = bar_joint.resistance_by_bars(chain, q) - chain.joint_damping_matrix
    # both are sums of a few products of O(1) numbers: agreement to round-off
    assert np.allclose(J.T @ R @ J, expected, rtol=1e-12, atol=1e-12 * np.abs(expected).max())


def test_resistance_is_symmetric_positive_definite_and_mirror_symmetric():
    """The outline's R (head + bars) is SPD; a straight swimmer on the box's axis feels no x-y coupling."""
    raw = copy.deepcopy(CHEAP)
    case = Bar2DCommandCase.model_validate(raw)
    model = build_model(case)
    hydro = Stokes2D(model.hydrodynamics, model.bars)
    q = bar_joint.straight_state(model.bars)
    A = hydro.generalized(q)
    assert np.all(np.linalg.eigvalsh(A) > 0)
    # the box is symmetric about the swimmer's axis: x-y coupling of the whole swimmer is round-off
    # of sums over ~100 points (relative 1e-10 covers any BLAS's summation order with margin)
    assert abs(A[0, 1]) < 1e-10 * A[0, 0]


def test_a_cheap_stokes2d_run_end_to_end(tmp_path, app):
    """A stokes2d case through `afms bar2d --json`: finite headline numbers, hydrodynamics, the gap to the
    walls, the fields table and the pressure plot; a second call answers from the store."""
    runs = tmp_path / "runs"
    case = write(tmp_path, CHEAP)
    result = invoke(app, "bar2d", case, "--json", "--runs", runs)
    assert result.exit_code == 0, result.output
    payload = json.loads(result.stdout)
    assert np.isfinite(payload["V_ave_um_s"]) and payload["V_ave_um_s"] > 0
    hydro = payload["hydrodynamics"]
    assert hydro["walls"] == "no_slip" and hydro["domain_um"] == [2000.0, 500.0] and hydro["nu"] == 0.4
    assert hydro["resolution"]["outline_points"] > 100
    # the straight swimmer starts 150 um from the top and bottom walls, 900 um from the ends; its beat is < 30 um
    assert 200.0 < payload["min_wall_gap_um"] < 250.0
    folder = runs / "bar2d" / payload["case_hash"]
    assert (folder / "fields.parquet").exists() and (folder / "pressure_t2.png").exists()
    import pandas as pd

    fields = pd.read_parquet(folder / "fields.parquet")
    assert len(fields) == 21 * 11 and np.isfinite(fields[["u_um_s", "v_um_s", "p_Pa"]].to_numpy()).all()
    again = json.loads(invoke(app, "bar2d", case, "--json", "--runs", runs).stdout)
    assert again["cached"] and again["V_ave_um_s"] == payload["V_ave_um_s"]
    (folder / "pressure_t2.png").unlink()  # afms plot redraws it from the fields table, without solving
    redrawn = invoke(app, "plot", folder)
    assert redrawn.exit_code == 0, redrawn.output
    assert (folder / "pressure_t2.png").exists()


def test_a_swimmer_that_reaches_a_wall_fails_with_exit_1_and_writes_nothing(tmp_path, app):
    """A constant side force in a low box drives the swimmer into a wall: exit 1, the case named, no run."""
    raw = copy.deepcopy(CHEAP)
    raw["drag"] = {**raw["drag"], "domain": ["400 um", "100 um"]}
    raw["actuation"] = {"frequency": "1000 Hz", "force_y": "30 uN"}
    raw["numerics"] = {**raw["numerics"], "periods": 4}
    raw.pop("outputs")
    runs = tmp_path / "runs"
    result = invoke(app, "bar2d", write(tmp_path, raw), "--runs", runs)
    assert result.exit_code == 1, result.output
    assert "reached a wall" in result.stderr and "N=8" in result.stderr and "Traceback" not in result.output
    assert " s (period " in result.stderr  # the time it happened
    assert not (runs / "bar2d").exists() or not any((runs / "bar2d").iterdir())


BAD = {
    "spacing coarser than the tip": ({"flagellum": {"taper": 0.9}, "drag": {"spacing": "4 um"}}, "too coarse for the strip"),
    "spacing longer than a bar": ({"numerics": {"bars": 80}, "drag": {"spacing": "4 um"}}, "longer than a bar"),
    "swimmer longer than the box": ({"drag": {"domain": ["150 um", "500 um"]}}, "does not fit"),
    "beat taller than the box": ({"drag": {"domain": ["2000 um", "120 um"]},
                                  "actuation": {"target_y0a": "20 um"}}, "do not fit"),
    "sphere head": ({"head": {"shape": "sphere", "radius": "10 um"}}, "a 2D head is a disc"),
    "a background flow": ({"flow": {"velocity_x": "1 um/s"}}, "background flow"),
    "stokes2d key with crft": ({"drag": {"model": "crft", "K": 3.2, "spacing": "2 um"}}, "belongs to model stokes2d"),
    "Poisson's ratio of 0.5": ({"drag": {"poisson_ratio": 0.5}}, "drag.poisson_ratio"),
    "field time after the run": ({"outputs": {"field_periods": [7]}}, "after the run's end"),
    "domain in a force unit": ({"drag": {"domain": ["2 N", "500 um"]}}, "drag.domain"),
}


@pytest.mark.parametrize("label", sorted(BAD))
def test_bad_stokes2d_input_is_one_line_exit_2_and_nothing_written(tmp_path, app, label):
    update, expected = BAD[label]
    raw = copy.deepcopy(CHEAP)
    for section, values in update.items():
        base = {} if section == "drag" and values.get("model") == "crft" else raw.get(section, {})
        raw[section] = {**base, **values}
    runs = tmp_path / "runs"
    result = invoke(app, "bar2d", write(tmp_path, raw), "--runs", runs)
    assert_refused(result, expected, runs)


def test_spec_scales_to_solver_units():
    """Stokes2DSpec holds lengths in units of l = L / (2N) and W_z / l as the depth factor."""
    case = Bar2DCommandCase.model_validate(copy.deepcopy(CHEAP))
    l = 200e-6 / 16
    spec = stokes2d_spec(case, l)
    assert spec.spacing == pytest.approx(4e-6 / l) and spec.depth_ratio == pytest.approx(40e-6 / l)
    assert spec.domain == pytest.approx((2000e-6 / l, 500e-6 / l)) and spec.centre == pytest.approx((8.0, 0.0))


def test_a_2d_swimmer_of_half_the_depth_under_half_the_force_moves_identically():
    """The 2D model is per unit depth: drag W_z R_2D and stiffness E W_z W_y^3 / 12 (1 - nu^2) both scale
    with W_z, so W_z / 2 under F / 2 is the same motion (V_ave at fixed y0a does not depend on W_z, F_a
    scales with it). Same integrator, same steps: agreement to a few rtol (1e-6) of the beat."""
    from afms_cli.models.bar2d.integrate import integrate
    from afms_cli.models.bar2d.measure import measure

    motions = []
    for depth, force in (("40 um", "2.7 uN"), ("20 um", "1.35 uN")):
        raw = copy.deepcopy(CHEAP)
        raw["flagellum"]["depth"] = depth
        raw["actuation"]["force_y"] = {"amplitude": force, "phase": "0 deg"}
        case = Bar2DCommandCase.model_validate(raw)
        model = build_model(case)
        motions.append(measure(model, case, integrate(model, case)))
    deep, shallow = motions
    assert shallow.y0a == pytest.approx(deep.y0a, rel=1e-5)
    assert shallow.V_ave == pytest.approx(deep.V_ave, rel=1e-3)  # V is 0.3 % of the beat speed: 1e-5 / 3e-3


def test_a_tethered_stokes2d_root_reports_the_fluid_force_of_the_outline():
    """Tethered (root heaved and held): thrust_N comes from the outline's resistance, and the fluid force
    at every instant balances what holds the root (the swimmer is overdamped): fluid + holding = 0."""
    from afms_cli.models.bar2d.dynamics import Dynamics
    from afms_cli.models.bar2d.integrate import integrate

    raw = copy.deepcopy(CHEAP)
    raw["actuation"] = {"frequency": "1000 Hz", "head_motion": {"y0a": "10 um", "theta0a": 0.0, "tethered": True}}
    raw.pop("outputs")
    case = Bar2DCommandCase.model_validate(raw)
    model = build_model(case)
    run = integrate(model, case)
    dynamics = Dynamics(model)
    t, q = run.t[-5], run.q[-5]
    q_dot, system, _ = dynamics.solve_rates(t, q)
    holding = -(system.rhs - system.matrix @ q_dot)[:2]  # the generalised force the held coordinates lack
    fluid = dynamics.hydrodynamics.fluid_force(q, q_dot)
    # A = W_z J^T R J + C_el and the elastic forces are internal: the held root's force is minus the
    # fluid's, to round-off of the (N+2) solve
    assert np.allclose(fluid, -holding, rtol=1e-8, atol=1e-10 * np.abs(holding).max())


def test_a_stokes2d_case_with_series_draws_one_pressure_plot_per_point(tmp_path, app):
    """Regression test: the fields of several series were drawn as one grid (a reshape error)."""
    raw = copy.deepcopy(CHEAP)
    raw["numerics"] = {**raw["numerics"], "periods": 1}
    raw["outputs"] = {"field_periods": [1], "field_grid": [11, 7], "centreline_instants": 2}
    raw["series"] = [{"label": "nu 0.4", "set": {}}, {"label": "nu 0", "set": {"drag.poisson_ratio": 0.0}}]
    runs = tmp_path / "runs"
    result = invoke(app, "bar2d", write(tmp_path, raw), "--json", "--runs", runs)
    assert result.exit_code == 0, result.output
    payload = json.loads(result.stdout)
    assert "warnings" not in payload or not any("plots could not" in str(w) for w in payload["warnings"])
    folder = runs / "bar2d" / payload["case_hash"]
    assert (folder / "pressure_t1_1.png").exists() and (folder / "pressure_t1_2.png").exists()


def test_a_series_that_changes_the_number_of_bars_keeps_every_point_s_bar_angles(tmp_path, app):
    """Regression test: a series changing N failed in assembling the trajectory table (ArrowInvalid); the
    bar angles a point does not have are null in its rows."""
    import pandas as pd

    raw = copy.deepcopy(CHEAP)
    raw["drag"] = {"model": "crft", "K": 3.2}
    raw.pop("outputs")
    raw["numerics"] = {**raw["numerics"], "periods": 1}
    raw["series"] = [{"label": "N = 8", "set": {}}, {"label": "N = 10", "set": {"numerics.bars": 10}}]
    runs = tmp_path / "runs"
    result = invoke(app, "bar2d", write(tmp_path, raw), "--json", "--runs", runs)
    assert result.exit_code == 0, result.output
    folder = runs / "bar2d" / json.loads(result.stdout)["case_hash"]
    trajectory = pd.read_parquet(folder / "trajectory.parquet")
    angles = [column for column in trajectory.columns if column.startswith("theta_")]
    for series, bars in (("N = 8", 8), ("N = 10", 10)):
        rows = trajectory[trajectory["series"] == series]
        complete = [column for column in angles if rows[column].notna().all()]
        assert len(complete) == bars and all(rows[column].isna().all() for column in angles if column not in complete)


def test_afms_steer_takes_a_stokes2d_swimmer_with_its_magnet(tmp_path):
    """afms steer runs a stokes2d swimmer unchanged (its magnet torque through Dynamics' hook): finite and
    moving, and the torque turns it (the final heading differs from a run without the field)."""
    swimmer = copy.deepcopy(CHEAP)
    swimmer.pop("outputs")
    swimmer["head"] = {"shape": "cylinder", "radius": "20 um"}
    swimmer["numerics"] = {"bars": 8, "velocity_periods": 1, "rtol": 1e-5}
    headings = magnet_turn(swimmer, tmp_path, "4 uN", "2e-9 A*m^2")
    assert abs(headings[1] - headings[0]) > 0.1  # degrees; the field's torque turns the body


def test_the_wall_kernel_serves_a_long_swimmer_in_the_thesis_box():
    """Cost guard (counts, not time): a 400 um swimmer with a head in the 2000 x 500 um box. Its kernel region,
    grown by 0.3 of its length, once came within 90 um of the walls; no kernel passed its check there and every
    evaluation fell back to the direct wall term (0.37 s instead of 13 ms). Across the box the region now grows at
    most half way to the nearer wall."""
    raw = copy.deepcopy(CHEAP)
    raw["head"] = {"shape": "cylinder", "radius": "20 um"}
    raw["flagellum"].update(length="400 um", width="20 um", depth="20 um")
    raw["numerics"]["bars"] = 20
    model = build_model(Bar2DCommandCase.model_validate(raw))
    hydro = Stokes2D(model.hydrodynamics, model.bars, model.walls)
    q = bar_joint.straight_state(model.bars)
    hydro.resistance(q)
    hydro.resistance(q + 1e-3)
    assert hydro.counters.direct_wall_terms == 0 and hydro.counters.kernel_nodes > 0
    assert hydro.counters.kernel_builds <= len((8, 12, 16, 24, 32))  # one region, its node counts tried once
