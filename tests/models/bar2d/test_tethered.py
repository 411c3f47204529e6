"""A tethered bar2d root and what a user comparing afms with another filament code needs (issue #14, section 4):
thrust_N of a tethered heaved filament against the small-amplitude beam theory as the bars are refined, the
tethered thrust against the stall force of free runs, signed velocities, Sp, bending_stiffness, and the
refusals (no forcing, an amplitude beyond the flagellum, E and E I both given)."""

from __future__ import annotations

import copy
import functools
import math

import numpy as np
import pytest
import yaml

from afms_cli.models.bar2d.case import Bar2DCase, Bar2DCommandCase
from afms_cli.inputs.expand import load_case
from afms_cli.errors import CaseError
from afms_cli.physics import bar_joint
from afms_cli.models.bar2d import solve as bar2d
from afms_cli.models.bar2d.dynamics import Dynamics
from afms_cli.models.bar2d.integrate import integrate
from afms_cli.models.bar2d.model import build_model
from tests.helpers import CONFIGS, invoke

# --- the tethered heaved filament: Sp = 2, c_par / c_perp = 1/2, clamped angle -----------------------------

LENGTH = 100e-6  # m
FREQUENCY = 10.0  # Hz
OMEGA = 2 * math.pi * FREQUENCY
C_PAR, C_PERP = 1.0, 2.0  # Pa s
SPERM_NUMBER = 2.0
#: E I for Sp = 2: Sp^4 = omega c_perp L^4 / (E I) (Eq 3.47)
BENDING_STIFFNESS = OMEGA * C_PERP * LENGTH**4 / SPERM_NUMBER**4
#: Heave y0a / L = 1e-3: the thrust's nonlinear correction is O((y0a/L)^2) = 1e-6 relative (measured here)
HEAVE = LENGTH / 1000
#: Integrator tolerance of these runs: the thrust moves by 1e-8 relative from rtol 1e-9 to 1e-10
RTOL = 1e-9
#: The slowest shape mode decays as exp(-r_1^4 / Sp^4 2 pi t~) (r_1 = 1.875, Eq 3.38): 4e-9 after 4 periods,
#: so the fifth period is periodic to well below the integrator's tolerance
PERIODS = 5


def filament(bars: int, heave: float = HEAVE, tethered: bool = True, force_x: float = 0.0) -> dict:
    """The raw case of a headless filament heaved at its root with the root's angle clamped (theta0a = 0)."""
    actuation = {"frequency": f"{FREQUENCY} Hz",
                 "head_motion": {"y0a": f"{heave!r} m", "theta0a": "0 rad", "tethered": tethered}}
    if force_x:
        actuation["force_x"] = f"{force_x!r} N"
    return {
        "fluid": {"viscosity": "1 mPa*s"},  # only the Reynolds numbers use it: the drag is given
        "head": {"shape": "none"},
        "flagellum": {"length": f"{LENGTH!r} m", "section": "circular", "width": "1 um",
                      "bending_stiffness": f"{BENDING_STIFFNESS!r} N*m^2"},
        "material": {"viscosity": "0 Pa*s"},  # c_perp y_t = -E I y_xxxx: no Kelvin-Voigt term
        "drag": {"model": "coefficients", "c_par": f"{C_PAR} Pa*s", "c_perp": f"{C_PERP} Pa*s"},
        "actuation": actuation,
        "numerics": {"bars": bars, "periods": PERIODS, "velocity_periods": 1, "rtol": RTOL},
    }


@functools.lru_cache(maxsize=None)
def solved(bars: int, heave: float = HEAVE, tethered: bool = True, force_x: float = 0.0) -> dict:
    return bar2d.solve_point(Bar2DCommandCase.model_validate(filament(bars, heave, tethered, force_x))).summary


def beam_profile(sperm_number: float):
    """The linear heave solution of the massless, overdamped clamped-free beam, in closed form.

    c_perp y_t = -E I y_xxxx, y(0) = y0a sin wt, y_x(0) = 0, y_xx(L) = y_xxx(L) = 0. With y = y0a Im[Y(X)
    e^{i w t}], X = x / L: Y'''' = -i Sp^4 Y, Y = sum_j a_j e^{k_j X} with k_j^4 = -i Sp^4, and the four
    boundary conditions fix a_j. Returns (a, k).
    """
    k = sperm_number * np.exp(1j * (-np.pi / 8 + np.arange(4) * np.pi / 2))
    conditions = np.array([np.ones(4), k, k**2 * np.exp(k), k**3 * np.exp(k)])
    a = np.linalg.solve(conditions, np.array([1.0, 0.0, 0.0, 0.0], complex))
    return a, k


def beam_thrust(sperm_number: float = SPERM_NUMBER, heave: float = HEAVE) -> float:
    """Period-mean fluid x-force on the tethered beam, along tip -> head, to second order in the heave (N).

    Resistive force per length f = -c_par (u.t) t - c_perp (u - (u.t) t), u = (u_x, y_t), t ~ (1, y_x): to
    second order f_x = -c_par u_x - (c_par - c_perp) y_t y_x, and u_x (the points' sliding towards the root)
    is a time derivative of a periodic function, so <f_x> = (c_perp - c_par) <y_t y_x>. Here x runs from
    the root to the tip (the head at the origin, the flagellum along +x), so the thrust along tip -> head is
    -(c_perp - c_par) int_0^L <y_t y_x> dx, with <y_t y_x> = (y0a^2 w / (2L)) Re[i Y conj(Y')]. A wave
    travelling to the tip has y_t y_x < 0: the thrust is positive (the swimmer would go head first).
    """
    a, k = beam_profile(sperm_number)
    X, weights = np.polynomial.legendre.leggauss(48)
    X, weights = (X + 1) / 2, weights / 2
    modes = np.exp(np.outer(X, k))
    Y, dY = modes @ a, modes @ (a * k)
    integral = float(np.sum(weights * np.real(1j * Y * np.conj(dY))))  # int_0^1 Re[i Y conj(Y')] dX
    return -(C_PERP - C_PAR) * heave**2 * OMEGA / 2 * integral


def test_the_closed_form_beam_satisfies_its_equation_and_boundary_conditions():
    a, k = beam_profile(SPERM_NUMBER)
    assert np.allclose(k**4, -1j * SPERM_NUMBER**4, rtol=1e-14)
    assert abs(np.sum(a) - 1) < 1e-14 and abs(np.sum(a * k)) < 1e-14  # Y(0) = 1, Y'(0) = 0
    assert abs(np.sum(a * k**2 * np.exp(k))) < 1e-13 and abs(np.sum(a * k**3 * np.exp(k))) < 1e-13  # free tip
    assert beam_thrust() > 0


def test_tethered_thrust_converges_to_the_beam_theory_as_the_bars_are_refined():
    """thrust_N(N) against the beam's, N = 10, 20, 40.

    The error is first order in 1/N, and why is derived: the root's angle is clamped over the whole first
    bar (theta_1 is bar 1's angle), which in the continuum limit is the beam clamped at x = h/2 = L / (2N):
    a beam shorter by h/2, i.e. Sp_eff = Sp (1 - 1/(2N)) (the rigid half bar before it heaves along its
    own axis and gives no x-force). So the first-order error is T(Sp_eff) / T(Sp) - 1, with coefficient
    a = -(1/2) d ln T / d ln Sp (0.404 at Sp = 2), both from the closed form. Bound: once the clamp's shift
    is removed, what is left is the discretisation's next order, at most a / N^2 (its coefficient taken no
    larger than the first order's; measured 6, 14 and 36 times below it at N = 10, 20, 40).
    """
    theory = beam_thrust()
    errors, residuals = {}, {}
    for bars in (10, 20, 40):
        summary = solved(bars)
        assert summary["settled"] and summary["thrust_N"] > 0
        shifted = beam_thrust(SPERM_NUMBER * (1 - 1 / (2 * bars)))  # the beam clamped at h/2
        errors[bars] = summary["thrust_N"] / theory - 1
        residuals[bars] = summary["thrust_N"] / shifted - 1
    step = 1e-6
    slope = (math.log(beam_thrust(SPERM_NUMBER * (1 + step))) - math.log(beam_thrust(SPERM_NUMBER * (1 - step)))) / (2 * step)
    first_order = -slope / 2
    assert errors[10] > errors[20] > errors[40] > 0  # falls with N (2.25 %, 1.61 %, 0.91 %)
    order = math.log2(errors[20] / errors[40])
    assert 0.7 < order < 1.3  # first order (measured 0.82, tending to 1: 0.92 from 40 to 80)
    for bars, residual in residuals.items():
        assert abs(residual) < first_order / bars**2, bars  # measured 7e-4, 7e-5, 7e-6 against 4e-3, 1e-3, 2.5e-4
    assert abs(residuals[20] / residuals[40]) > 4  # the remainder is at least second order (measured 10)


def test_the_nonlinear_correction_is_below_the_convergence_bound():
    """thrust / y0a^2 at y0a and 2 y0a: the O(y0a^4) term, (ratio - 1) / 3, is far below the N = 40 bound a / 40^2."""
    small, large = solved(10)["thrust_N"], solved(10, heave=2 * HEAVE)["thrust_N"]
    nonlinear = (large / (4 * small) - 1) / 3  # relative correction at y0a (measured -1.1e-6: -1.1 (y0a/L)^2)
    assert abs(nonlinear) < 10 * (HEAVE / LENGTH) ** 2
    assert abs(nonlinear) < 0.1 * 0.404 / 40**2


def test_tethered_thrust_equals_the_stall_force_of_free_runs():
    """Two routes: thrust_N of the held root, and the constant force_x at which the free swimmer's V_x is 0.

    V_x is linear in the applied force (the body is translation invariant; its slope is 1 / (c_par L) here):
    the stall force is interpolated from three free runs. Tolerance 1e-5: the integrator (rtol 1e-9) gives
    thrust and V_x to ~1e-8 relative, the transient left in the window is 4e-9, and a stalled root, unlike
    a held one, oscillates in x at 2 w, which changes the mean force at relative order (y0a/L)^2 = 1e-6
    (measured difference 7e-8).
    """
    bars = 10
    held = solved(bars)["thrust_N"]
    forces = np.array([0.0, 1.0, 2.0]) * beam_thrust()  # placed around the stall; the fit does not depend on it
    V_x = np.array([solved(bars, tethered=False, force_x=float(force))["V_x_um_s"] for force in forces])
    assert V_x[0] < 0 < V_x[2]  # free, it swims head first (towards -x); pushed harder it goes backwards
    slope = np.polyfit(forces, V_x * 1e-6, 1)[0]
    assert slope == pytest.approx(1 / (C_PAR * LENGTH), rel=1e-4)  # the filament's axial mobility, to O((y0a/L)^2)
    quadratic = np.polynomial.Polynomial.fit(forces, V_x, 2)
    stall = min(quadratic.roots().real, key=lambda root: abs(root - held))
    assert stall == pytest.approx(held, rel=1e-5)


# --- the tethered root with a head and a pitch ------------------------------------------------------------


def headed(tethered: bool = True, **update) -> dict:
    raw = filament(4, heave=5e-6, tethered=tethered)
    raw["head"] = {"shape": "sphere", "radius": "10 um"}
    raw["actuation"]["head_motion"].update(theta0a="0.2 rad", phi_h="90 deg")
    raw["numerics"].update(periods=2, samples_per_period=16, rtol=1e-8)
    raw.update(update)
    return raw


def test_a_tethered_root_stays_at_its_x_and_the_fluid_force_is_what_holds_it():
    """The root (on the head's surface) is held at its starting x while the head pitches; along the run the
    x-force the fluid exerts (physics.bar_joint.fluid_force, summed bar by bar) equals the generalised force
    of the held coordinate x_0 (b - A q_dot of the assembled system), to round-off."""
    case = Bar2DCommandCase.model_validate(headed())
    model = build_model(case)
    run = integrate(model, case)
    dynamics = Dynamics(model)
    radius = model.chain.head_radius
    root_x = run.q[:, 0] + radius * np.cos(run.q[:, 2])
    assert np.abs(root_x - root_x[0]).max() < 1e-12 * radius
    assert np.ptp(run.q[:, 0]) > 1e-3 * radius  # the head centre does move (on its arc)
    for t, q in zip(run.t[::5], run.q[::5]):
        q_dot, system, flow = dynamics.solve_rates(t, q)
        held = (system.rhs - system.matrix @ q_dot)[0]  # no applied x-force when tethered
        fluid = bar_joint.fluid_force(dynamics.prepared, q, q_dot, flow)[0]
        assert fluid == pytest.approx(held, abs=1e-12 * np.abs(system.matrix @ q_dot).max())
    summary = bar2d.solve_point(case).summary
    assert math.isfinite(summary["thrust_N"]) and summary["V_x_um_s"] == pytest.approx(0.0, abs=1e-9)


def test_thrust_is_reported_for_tethered_runs_only_and_an_untethered_case_normalises_as_before():
    free = Bar2DCommandCase.model_validate(headed(tethered=False))
    assert "thrust_N" not in bar2d.solve_point(free).summary  # free: the fluid force is -force_x at every instant
    assert "tethered" not in free.model_dump(mode="json", exclude_none=True)["actuation"]["head_motion"]
    assert "bending_stiffness" not in Bar2DCase.model_validate(
        {**headed(), "flagellum": {"length": "100 um", "section": "circular", "width": "1 um"},
         "material": {"youngs_modulus": "1 MPa", "viscosity": "0 Pa*s"}}).model_dump(
        mode="json", exclude_none=True)["flagellum"]
    held = Bar2DCommandCase.model_validate(headed())
    assert held.model_dump(mode="json", exclude_none=True)["actuation"]["head_motion"]["tethered"] is True


# --- signed velocity, Sp, bending_stiffness ----------------------------------------------------------------

#: A rectangular tapered flagellum driven by a head force, started at an angle (all directions signed).
DRIVEN = {
    "fluid": {"viscosity": "0.1 Pa*s"},
    "head": {"shape": "none"},
    "flagellum": {"length": "200 um", "section": "rectangular", "width": "12 um", "depth": "40 um", "taper": 0.5},
    "material": {"youngs_modulus": "10 MPa", "viscosity": "10 Pa*s"},
    "drag": {"model": "crft", "K": 3.2},
    "actuation": {"frequency": "1000 Hz", "force_y": {"amplitude": "3.55 uN", "phase": "0 deg"},
                  "force_x": {"amplitude": "1 uN", "phase": "90 deg"}},
    "initial": {"angle": "37 deg"},
    "numerics": {"bars": 6, "periods": 3, "velocity_periods": 2, "rtol": 1e-10},
}


@functools.lru_cache(maxsize=None)
def driven_result():
    return bar2d.solve_point(Bar2DCommandCase.model_validate(DRIVEN))


def test_signed_velocity_is_the_window_mean_of_the_head_and_agrees_with_V_ave_and_heading():
    result = driven_result()
    summary, trajectory = result.summary, result.tables["trajectory"]
    V_x, V_y = summary["V_x_um_s"], summary["V_y_um_s"]
    assert math.hypot(V_x, V_y) == pytest.approx(summary["V_ave_um_s"], rel=1e-12)
    assert math.degrees(math.atan2(V_y, V_x)) == pytest.approx(summary["heading_deg"], abs=1e-9)
    samples = 32
    x, y = np.asarray(trajectory["x_um"]), np.asarray(trajectory["y_um"])
    assert V_x == pytest.approx((x[-1] - x[-1 - 2 * samples]) * 1000 / 2, rel=1e-12)  # um over 2 periods x f / 2
    assert V_y == pytest.approx((y[-1] - y[-1 - 2 * samples]) * 1000 / 2, rel=1e-12)
    assert V_x < 0 and V_y < 0  # head-first along -(cos 37, sin 37): both components negative
    free = solved(10, tethered=False)
    assert free["V_x_um_s"] < 0 and abs(free["V_y_um_s"]) < 1e-9 * abs(free["V_x_um_s"])  # heaved along y: swims along -x
    assert free["V_ave_um_s"] == pytest.approx(-free["V_x_um_s"], rel=1e-12)


def test_Sp_is_eq_3_47_at_the_root_and_the_model_is_massless():
    result = driven_result()
    bars = result.tables["bars"]
    c_perp, I_root = float(bars["c_perp_Pa_s"][0]), 40e-6 * 12e-6**3 / 12  # in_plane W_z W_y^3 / 12 at the root
    expected = 200e-6 * (2 * math.pi * 1000 * c_perp / (10e6 * I_root)) ** 0.25
    assert result.summary["Sp"] == pytest.approx(expected, rel=1e-12)
    assert result.summary["omega_ns"] == 0.0
    assert solved(10)["Sp"] == pytest.approx(SPERM_NUMBER, rel=1e-11)  # B parsed to 12 digits
    assert result.summary["beta"] == pytest.approx(0.1 * 1000 / 10e6, rel=1e-12)


def test_bending_stiffness_is_the_modulus_route_to_round_off():
    """B = E I(0) given directly: the joints' springs B I_i / I_1 equal E I_i to a few ulps (B is E I_1 read back
    to 12 digits: exact here), so the run is the same; beta needs E and is not reported."""
    I_root = 40e-6 * 12e-6**3 / 12
    raw = copy.deepcopy(DRIVEN)
    raw["flagellum"]["bending_stiffness"] = f"{10e6 * I_root!r} N*m^2"
    del raw["material"]["youngs_modulus"]
    by_modulus, by_stiffness = Bar2DCommandCase.model_validate(DRIVEN), Bar2DCommandCase.model_validate(raw)
    assert by_stiffness.flagellum.bending_stiffness == pytest.approx(10e6 * I_root, rel=1e-12)  # 12 digits kept
    a, b = build_model(by_modulus), build_model(by_stiffness)
    assert np.allclose(b.chain.stiffness, a.chain.stiffness, rtol=1e-14, atol=0)  # round-off of B / I_1 * I_i
    assert np.array_equal(b.chain.damping, a.chain.damping)  # eta I_i, I from the section in both
    assert b.modulus == pytest.approx(a.modulus, rel=1e-14)
    summary = bar2d.solve_point(by_stiffness).summary
    reference = driven_result().summary
    for key in ("V_x_um_s", "V_y_um_s", "y0a_um", "Sp"):
        # inputs equal to 1e-14: the run agrees far inside the integrator's rtol (1e-10), even if a step differs
        assert summary[key] == pytest.approx(reference[key], rel=1e-8), key
    assert "beta" not in summary


# --- refusals ------------------------------------------------------------------------------------------------


def problems_of(raw: dict, model=Bar2DCommandCase) -> list[str]:
    with pytest.raises(CaseError) as error:
        load_case(raw, model)
    return error.value.problems


def test_modulus_and_bending_stiffness_at_once_is_refused_in_one_line():
    raw = copy.deepcopy(DRIVEN)
    raw["flagellum"]["bending_stiffness"] = "1e-13 N*m^2"
    problems = problems_of(raw)
    assert len(problems) == 1 and "bending_stiffness" in problems[0] and "youngs_modulus" in problems[0]
    raw["material"] = {"viscosity": "10 Pa*s"}
    raw["flagellum"]["second_moment"] = "out_of_plane"  # the formula's convention
    raw["drag"] = {"model": "crft", "K": {"from": str(CONFIGS / "k-formulas" / "table4-1.yaml"), "name": "fig4-13-beta-E"}}
    problems = problems_of(raw)
    assert len(problems) == 1 and problems[0].startswith("drag.K") and "youngs_modulus" in problems[0]  # K(beta) needs E


def test_neither_modulus_nor_bending_stiffness_is_refused():
    raw = copy.deepcopy(DRIVEN)
    del raw["material"]["youngs_modulus"]
    problems = problems_of(raw)
    assert len(problems) == 1 and problems[0].startswith("material.youngs_modulus") and "bending_stiffness" in problems[0]


def test_a_case_with_no_forcing_is_refused_but_a_swimmer_for_steer_or_a_flow_is_not():
    raw = copy.deepcopy(DRIVEN)
    raw["actuation"] = {"frequency": "1000 Hz"}
    problems = problems_of(raw)
    assert len(problems) == 1 and problems[0].startswith("actuation") and "nothing drives" in problems[0]
    assert load_case(raw, Bar2DCase).points  # afms steer's swimmer: its forcing comes from the schedule
    raw["actuation"]["force_x"] = {"schedule": [{"periods": [0, 1], "value": "0 N"}]}
    assert len(problems_of(raw)) == 1  # a schedule of zeros drives nothing either
    raw["flow"] = {"velocity_x": "300 um/s"}
    assert load_case(raw, Bar2DCommandCase).points  # carried by a uniform flow (tests/test_bar2d.py)


@pytest.mark.parametrize("where", ["head_motion", "target_y0a"])
def test_an_amplitude_as_large_as_the_flagellum_is_refused(where):
    raw = copy.deepcopy(DRIVEN)
    if where == "head_motion":
        raw["actuation"] = {"frequency": "1000 Hz", "head_motion": {"y0a": "200 um"}}
        raw["initial"] = {"angle": "0 deg"}
    else:
        raw["actuation"]["target_y0a"] = "250 um"
    problems = problems_of(raw)
    assert len(problems) == 1 and problems[0].startswith(f"actuation.{where}") and "flagellum.length" in problems[0]


def test_a_tethered_root_with_a_force_x_is_refused():
    raw = filament(4, force_x=1e-12)
    problems = problems_of(raw)
    assert len(problems) == 1 and "tethered" in problems[0] and "force_x" in problems[0]


def test_the_cli_refuses_an_unforced_case_in_one_line_and_writes_nothing(tmp_path, app):
    raw = copy.deepcopy(DRIVEN)
    raw["actuation"] = {"frequency": "1000 Hz"}
    path = tmp_path / "case.yaml"
    path.write_text(yaml.safe_dump(raw))
    runs = tmp_path / "runs"
    result = invoke(app, "bar2d", path, "--runs", runs)
    assert result.exit_code == 2, result.output
    lines = [line for line in result.stderr.splitlines() if line.strip()]
    assert len(lines) == 1 and "actuation" in lines[0] and "nothing drives" in lines[0], result.stderr
    assert "Traceback" not in result.output
    assert not runs.exists()
