"""The bar-joint model of Chapter 4 (afms bar2d): kernels against closed forms, the reduced coordinates
against the full (3N+3) system of Eq 4.38, the analytic Jacobian, limits it cannot be tuned to (rigid
body, uniform flow, rotation, dissipation), convergence in N and in tolerance, and the 1D limit."""

from __future__ import annotations

import copy
import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from afms_cli.models.bar2d.case import Bar2DCase
from afms_cli.physics import bar_joint, bar_joint_full, crft
from afms_cli.physics.drag import rft_drag_coefficients
from afms_cli.models.bar2d import solve as bar2d
from afms_cli.models.bar2d.dynamics import Dynamics
from afms_cli.models.bar2d.integrate import ATOL_FACTOR, integrate
from afms_cli.models.bar2d.model import FlowField, build_model, head_drag

#: The Sec 4.2 uniform headless flagellum (Fig 4-2), with the thesis's second-moment convention.
UNIFORM_HEADLESS = {
    "fluid": {"viscosity": "0.1 Pa*s"},
    "head": {"shape": "none"},
    "flagellum": {"length": "200 um", "section": "rectangular", "width": "12 um", "depth": "40 um",
                  "second_moment": "out_of_plane"},
    "material": {"youngs_modulus": "10 MPa", "viscosity": "10 Pa*s"},
    "drag": {"model": "crft", "K": 3.2},
    "actuation": {"frequency": "1000 Hz", "force_y": {"amplitude": "3.55 uN", "phase": "0 deg"}},
    "numerics": {"bars": 20, "periods": 25, "velocity_periods": 5},
}


#: V_ave of two integrations at rtol (different step paths) differs by up to ~1e3 rtol: the head's position
#: is good to ~10 rtol y0a at each end of the window (global error growth over a few periods; measured up
#: to 8 rtol y0a on these swimmers, rtol 1e-6 to 1e-10), and the window's drift is kappa = y0a / (V_ave
#: window / f) ~ 25-55 times smaller than the oscillation here. y0a itself is good to ~10 rtol (measured
#: < 1 rtol): two runs agree to Y0A_NOISE rtol.
V_AVE_NOISE = 1e3
Y0A_NOISE = 20.0
EPS = np.finfo(float).eps


def case_of(raw: dict, **numerics) -> Bar2DCase:
    raw = copy.deepcopy(raw)
    raw.setdefault("numerics", {}).update(numerics)
    return Bar2DCase.model_validate(raw)


def random_chain(rng, bars: int, head_radius: float = 2.0) -> bar_joint.BarChain:
    return bar_joint.BarChain(1.0, head_radius, rng.uniform(1, 2, bars), rng.uniform(2, 4, bars),
                              5.0 if head_radius else 0.0, 3.0 if head_radius else 0.0,
                              rng.uniform(10, 20, bars - 1), rng.uniform(1, 2, bars - 1))


# --- kernels --------------------------------------------------------------------------------------------


def test_crft_series_matches_its_inverted_form_to_fourth_order():
    """Eq 4.12/4.20 against the corrected Eq 4.14/4.21: they differ at O(1/ln^4(1/kappa))."""
    for K in (0.0, 3.2, -2.0):
        scaled = []
        for b in (6.0, 12.0, 24.0):
            width = 2.0 * math.exp(-b)  # kappa = width / (2 L) with L = 1
            c_par, c_perp = crft.crft_drag_coefficients(1.0, 1.0, width, K)
            inverse_par = 2 * np.pi / (b - 1.5 + np.log(2) + K / 4 - crft.SLENDER_CONSTANT / b)  # Eq 4.14
            inverse_perp = 4 * np.pi / (b - 0.5 + np.log(2) - K / 2 - crft.SLENDER_CONSTANT / b)  # Eq 4.21
            scaled.append((abs(c_par - inverse_par) / (2 * np.pi) * b**4, abs(c_perp - inverse_perp) / (4 * np.pi) * b**4))
        scaled = np.array(scaled)
        assert np.all(scaled < 10.0)  # bounded as b grows: fourth order


def test_crft_at_K_zero_is_the_classical_rft_to_fourth_order():
    b = 10.0
    width = 2.0 * math.exp(-b)
    series = np.array(crft.crft_drag_coefficients(1.0, 1.0, width, 0.0)).ravel()
    classical = np.array(rft_drag_coefficients(1.0, 1.0, width)).ravel()
    # the relative difference is 0.81 / b^3 (c_par) and 0.075 / b^3 (c_perp) for b = 5 ... 80: the series'
    # O(1/b^4) remainder over c ~ 1/b, a closed form (no round-off at this level)
    assert np.allclose(series, classical, rtol=5.0 / b**3)


def test_crft_coefficients_are_positive_for_every_K():
    K = np.linspace(-200, 200, 4001)
    c_par, c_perp = crft.crft_drag_coefficients(0.1, 200e-6, 12e-6, K)
    assert np.all(c_par > 0) and np.all(c_perp > 0)
    assert np.all(np.diff(c_perp[K > -1]) > 0)  # a larger K raises the normal drag (Eq 4.20)


def test_cylinder_head_drag_by_hand():
    """Eq 4.28 for the Sec 4.2 head: R_H = 20 um, W_z = 20 um, mu = 0.1 Pa s, rho U = 1 kg/(m^2 s)."""
    c_H, reynolds = crft.cylinder_head_drag(0.1, 20e-6, 20e-6, 1000.0, 1e-3)
    assert reynolds == pytest.approx(4e-4)
    # closed forms (abs=0: pytest's default abs of 1e-12 would swamp values of 1e-4 and 1e-13); 0.5772156649
    # is Euler's gamma to 10 digits, which moves c_H by ~1e-12 relative
    assert c_H == pytest.approx(4 * np.pi * 0.1 * 20e-6 / (0.5 - 0.5772156649 - np.log(5e-5)), rel=1e-9, abs=0)
    assert crft.cylinder_head_rotational_drag(0.1, 20e-6, 20e-6) == pytest.approx(4 * np.pi * 0.1 * 4e-10 * 20e-6,
                                                                                  rel=1e-12, abs=0)


def test_bar_widths_follow_eq_4_39():
    widths = crft.bar_widths(25e-6, 0.9, 1.0, 20)
    i = np.arange(1, 21)
    assert np.allclose(widths, 25e-6 * (1 - 0.9 * 2 * (180e-6 / 40) * (i - 1) / 180e-6))
    assert crft.second_moment("rectangular", 12.0, 40.0, "in_plane") == pytest.approx(40 * 12**3 / 12)
    assert crft.second_moment("rectangular", 12.0, 40.0, "out_of_plane") == pytest.approx(12 * 40**3 / 12)


# --- the reduced system against the full (3N+3) Eq 4.38 -----------------------------------------------


def _bar_velocities(q, q_dot, lever):
    G = bar_joint.velocity_maps(q, lever)
    return np.einsum("iak,k->ia", G, q_dot)


@pytest.mark.parametrize("bars, head_radius, with_flow", [(2, 0.0, False), (5, 2.0, False), (12, 1.5, True), (20, 0.0, True)])
def test_reduced_rates_satisfy_every_block_of_eq_4_38(rng, bars, head_radius, with_flow):
    """Term by term: the reduced solution, mapped to (X_0, X_1..X_N), zeroes each block row of Eq 4.38."""
    chain = random_chain(rng, bars, head_radius)
    prepared = bar_joint.prepare(chain)
    q = np.concatenate([rng.normal(0, 1, 2), rng.normal(0, 0.6, bars)])
    force = rng.normal(0, 2, 3)
    mids = bar_joint.midpoints(q, prepared.lever)
    flow = None
    if with_flow:
        u = rng.normal(0, 1, (bars, 2))
        flow = bar_joint.Flow(u, np.zeros((bars, 2, 2)), rng.normal(0, 1, 2), np.zeros((2, 2)))
    system = bar_joint.assemble(prepared, q, force, flow)
    q_dot = np.linalg.solve(system.matrix, system.rhs)
    X_dot = np.zeros(3 * bars + 3)
    X_dot[:3] = q_dot[0], q_dot[1], q_dot[2]
    X_dot[3:].reshape(bars, 3)[:, :2] = _bar_velocities(q, q_dot, prepared.lever)
    X_dot[3:].reshape(bars, 3)[:, 2] = q_dot[2:]
    # second moments and E, eta such that the joint springs and dampers are chain's (l = 1)
    joint = chain.stiffness * 2.0  # (I_i + I_i+1)/2 with E = 1
    moments = np.empty(bars)
    moments[0] = joint[0]
    for i in range(bars - 1):
        moments[i + 1] = 2 * joint[i] - moments[i]
    eta = chain.damping / chain.stiffness
    if not np.allclose(eta, eta[0]):  # the full system has one eta: give the chain a common ratio
        chain = bar_joint.BarChain(1.0, head_radius, chain.c_par, chain.c_perp, chain.head_drag,
                                   chain.head_rotational_drag, chain.stiffness, chain.stiffness * 0.1)
        prepared = bar_joint.prepare(chain)
        system = bar_joint.assemble(prepared, q, force, flow)
        q_dot = np.linalg.solve(system.matrix, system.rhs)
        X_dot[:3] = q_dot[0], q_dot[1], q_dot[2]
        X_dot[3:].reshape(bars, 3)[:, :2] = _bar_velocities(q, q_dot, prepared.lever)
        X_dot[3:].reshape(bars, 3)[:, 2] = q_dot[2:]
        eta = np.array([0.1])
    matrix, rhs = bar_joint_full.full_system(
        mids[:, 0], mids[:, 1], q[2:], q[0], q[1], 1.0, head_radius, chain.c_par, chain.c_perp,
        chain.head_drag, chain.head_rotational_drag, 1.0, float(eta[0]), moments, *force,
        bar_flow=None if flow is None else flow.bars, head_flow=None if flow is None else flow.head)
    residual = matrix @ X_dot - rhs
    scale = np.abs(rhs).max() + np.abs(matrix).max() * np.abs(X_dot).max()
    blocks = {"force/torque balance (Eq 4.31)": slice(0, 3),
              "joint constraints (Eq 4.32)": slice(3, 3 + 2 * (bars - 1)),
              "head constraint (Eq 4.33)": slice(3 + 2 * (bars - 1), 6 + 2 * (bars - 1)),
              "moment balance (Eq 4.37)": slice(6 + 2 * (bars - 1), None)}
    # round-off: each row sums O(3N) products of size <= scale (measured <= 2e-4 of the bound)
    for name, rows in blocks.items():
        assert np.abs(residual[rows]).max() < 1e-11 * scale, name
    # the full system's own solve: eps x cond (cond < 1e4 for such chains, test_bar_joint_full) ~ 1e-12
    assert np.allclose(np.linalg.solve(matrix, rhs), X_dot, rtol=1e-9, atol=1e-11 * np.abs(X_dot).max())


def test_block_assembly_equals_the_bar_by_bar_sum(rng):
    chain = random_chain(rng, 9)
    q = np.concatenate([[0.3, -0.2], rng.normal(0, 0.7, 9)])
    system = bar_joint.assemble(bar_joint.prepare(chain), q, np.zeros(3), None)
    # the same sums in another order: round-off (entries up to ~7e2, measured 2e-13)
    assert np.allclose(system.matrix, bar_joint.resistance_by_bars(chain, q), rtol=1e-12, atol=1e-12)
    assert np.allclose(system.matrix, system.matrix.T)
    assert np.all(np.linalg.eigvalsh(system.matrix) > 0)  # a sum of dissipations


def _plane_wave_flow(chain, q, t=0.0):
    field = FlowField(uniform=np.array([0.2, -0.1]), amplitude=0.4, direction=np.array([0.6, 0.8]),
                            wavenumber=0.3, phase=0.7)
    return field.at(q, chain.lever, t)


@pytest.mark.parametrize("with_flow", [False, True])
def test_analytic_jacobian_equals_finite_differences(rng, with_flow):
    chain = random_chain(rng, 7)
    prepared = bar_joint.prepare(chain)
    force = np.array([0.5, 2.0, 0.3])

    def rates(q):
        flow = _plane_wave_flow(chain, q) if with_flow else None
        system = bar_joint.assemble(prepared, q, force, flow)
        return np.linalg.solve(system.matrix, system.rhs)

    q = np.concatenate([[0.3, -0.2], rng.normal(0, 0.5, 7)])
    flow = _plane_wave_flow(chain, q) if with_flow else None
    system = bar_joint.assemble(prepared, q, force, flow)
    q_dot = np.linalg.solve(system.matrix, system.rhs)
    analytic = np.linalg.solve(system.matrix, bar_joint.residual_jacobian(prepared, q, q_dot, flow))
    h = 1e-6
    numeric = np.column_stack([(rates(q + h * e) - rates(q - h * e)) / (2 * h) for e in np.eye(q.size)])
    # central differences: truncation ~h^2 = 1e-12, round-off ~eps |rates| / h ~ 2e-10 (relative)
    assert np.abs(analytic - numeric).max() < 1e-7 * np.abs(numeric).max()


def test_prescribed_motion_jacobian_equals_finite_differences():
    raw = copy.deepcopy(UNIFORM_HEADLESS)
    raw["head"] = {"shape": "sphere", "radius": "20 um"}
    raw["actuation"] = {"frequency": "1000 Hz", "head_motion": {"y0a": "20 um", "theta0a": "0.2 rad", "phi_h": "90 deg"}}
    model = build_model(case_of(raw, bars=6))
    dynamics = Dynamics(model)
    y = dynamics.initial() + np.linspace(0.0, 0.3, dynamics.free.size)
    analytic = dynamics.jacobian(0.13, y)
    h = 1e-6
    numeric = np.column_stack([(dynamics.rhs(0.13, y + h * e) - dynamics.rhs(0.13, y - h * e)) / (2 * h)
                               for e in np.eye(y.size)])
    assert np.abs(analytic - numeric).max() < 1e-6 * np.abs(numeric).max()


def test_full_formulation_route_agrees_with_the_reduced_one():
    fast = bar2d.solve_point(case_of(UNIFORM_HEADLESS, bars=5, periods=3, velocity_periods=1, rtol=1e-9))
    full = bar2d.solve_point(case_of(UNIFORM_HEADLESS, bars=5, periods=3, velocity_periods=1, rtol=1e-9,
                                     formulation="full"))
    # two integrations at rtol 1e-9 along different step paths (the full route has a finite-difference Jacobian)
    assert full.summary["V_ave_um_s"] == pytest.approx(fast.summary["V_ave_um_s"], rel=V_AVE_NOISE * 1e-9)
    assert full.summary["y0a_um"] == pytest.approx(fast.summary["y0a_um"], rel=Y0A_NOISE * 1e-9)


# --- limits the model cannot be tuned to ------------------------------------------------------------------


def _rigid_resistance(c_H, c_HR, c_par, c_perp, R, L):
    """Rigid straight rod from x = R to R + L on a head at the origin: 3x3 resistance about the head centre,
    in the body frame (closed-form drag integrals)."""
    a = c_H + c_par * L
    b = c_H + c_perp * L
    d = c_perp * ((R + L) ** 2 - R**2) / 2
    e = c_HR + c_perp * ((R + L) ** 3 - R**3) / 3
    return np.array([[a, 0, 0], [0, b, d], [0, d, e]])


RIGID = {
    "fluid": {"viscosity": "1 Pa*s"},
    "head": {"shape": "sphere", "radius": "20 um"},
    "flagellum": {"length": "200 um", "section": "circular", "width": "10 um"},
    "material": {"youngs_modulus": "100 GPa", "viscosity": "0 Pa*s"},
    "drag": {"model": "rft"},
    "numerics": {"bars": 8, "rtol": 1e-10},
}


def _rigid_resistance_of(case: Bar2DCase) -> np.ndarray:
    """_rigid_resistance of a uniform RIGID-like case (head at the origin, flagellum along +x)."""
    model = build_model(case)
    c_H, c_HR = head_drag(case)[:2]
    return _rigid_resistance(c_H, c_HR, float(model.c_par[0]), float(model.c_perp[0]), case.head.radius,
                             case.flagellum.length)


def test_a_rigid_flagellum_moves_as_the_rigid_body_drag_says():
    """Very stiff joints: the swimmer under a constant head force and torque turns and drifts exactly as a
    rigid rod-and-head body does (its 3x3 resistance integrated in closed form, then solve_ivp)."""
    raw = copy.deepcopy(RIGID)
    raw["actuation"] = {"frequency": "0.05 Hz", "force_y": "1 nN", "torque": "2e-15 N*m", "force_x": "0.3 nN"}
    raw["numerics"].update(periods=1, velocity_periods=1)
    case = Bar2DCase.model_validate(raw)
    traj = bar2d.solve_point(case).tables["trajectory"]
    resistance = _rigid_resistance_of(case)
    force = np.array([0.3e-9, 1e-9, 2e-15])

    def rigid(t, state):
        angle = state[2]
        c, s = math.cos(angle), math.sin(angle)
        to_body = np.array([[c, s, 0], [-s, c, 0], [0, 0, 1]])
        body_velocity = np.linalg.solve(resistance, to_body @ force)
        return to_body.T @ body_velocity

    reference = solve_ivp(rigid, (0, traj["t_s"][-1]), [0, 0, 0], rtol=1e-11, atol=1e-16, t_eval=traj["t_s"]).y
    assert np.allclose(traj["x_um"] * 1e-6, reference[0], atol=1e-6 * np.abs(reference[:2]).max())
    assert np.allclose(traj["y_um"] * 1e-6, reference[1], atol=1e-6 * np.abs(reference[:2]).max())
    assert np.allclose(traj["theta_1_rad"], reference[2], atol=1e-6 * abs(reference[2]).max())
    assert abs(reference[2, -1]) > 0.1  # it does turn


@pytest.mark.parametrize("method", ["BDF", "LSODA"])
def test_a_uniform_flow_carries_an_unforced_swimmer_exactly(method):
    """No force in a uniform flow: every bar moves with the fluid and the swimmer stays straight, exactly in
    exact arithmetic. The rates come from a solve good to (N + 2) eps cond(A) (cond ~ 1e2 here).

    BDF (Newton steps on the exact Jacobian) keeps the straight state to round-off. LSODA starts in its
    non-stiff Adams mode, in which the joints' fast relaxation amplifies that round-off until its error
    test stops it (or it switches to BDF): its local error, a weighted RMS over the N + 2 components, stays
    below 1, so no angle exceeds sqrt(N + 2) atol, atol = 1e-2 rtol (4e-10 rad measured at atol 1e-8), and
    the relaxation of such a bend moves the head by at most that times l."""
    raw = copy.deepcopy(UNIFORM_HEADLESS)
    raw["head"] = {"shape": "cylinder", "radius": "20 um"}
    raw["actuation"] = {"frequency": "1000 Hz"}
    raw["flow"] = {"velocity_x": "300 um/s", "velocity_y": "-200 um/s"}
    bars, rtol = 6, 1e-6
    case = case_of(raw, bars=bars, periods=3, velocity_periods=1, method=method, rtol=rtol)
    result = bar2d.solve_point(case)
    traj = result.tables["trajectory"]
    t, x, y = (np.asarray(traj[k]) for k in ("t_s", "x_um", "y_um"))
    angles = np.column_stack([traj[k] for k in traj if k.startswith("theta")])
    l_um = 200.0 / (2 * bars)  # the solver's length unit, half a bar
    speed, window_um = math.hypot(300, 200), math.hypot(300, 200) * 1e-3  # um/s; um over the 1-period window
    if method == "BDF":
        model = build_model(case)
        dynamics = Dynamics(model)
        _, system, _ = dynamics.solve_rates(0.0, dynamics.initial())
        rate = (bars + 2) * EPS * np.linalg.cond(system.matrix) * speed / (l_um * 1000.0)  # rad per period
        angle_bound = rate * 3.0  # over the 3 periods, without the (strong) relaxation that damps it
        # each step adds one rounding of the running position; then the unit conversions (a few ulps)
        position_bound = (result.summary["nfev"] + 10) * EPS * np.abs(np.concatenate([x, y])).max()
    else:
        angle_bound = math.sqrt(bars + 2) * ATOL_FACTOR * rtol
        position_bound = angle_bound * l_um
    assert np.abs(angles).max() < angle_bound
    assert np.abs(x - 300 * t).max() < position_bound
    assert np.abs(y + 200 * t).max() < position_bound
    assert result.summary["V_ave_um_s"] == pytest.approx(speed, rel=2 * position_bound / window_um)


def test_an_oscillating_uniform_flow_without_force_is_followed_exactly():
    """The acoustic oscillation of Sec 4.8 with an infinite wavelength: the swimmer rides the fluid."""
    raw = copy.deepcopy(UNIFORM_HEADLESS)
    raw["actuation"] = {"frequency": "1000 Hz"}
    raw["flow"] = {"acoustic": {"amplitude": "5 um", "angle": "30 deg", "phase": "0 deg"}}
    traj = bar2d.solve_point(case_of(raw, bars=4, periods=2, velocity_periods=1, rtol=1e-9)).tables["trajectory"]
    displacement = 5 * (np.cos(2 * np.pi * traj["period"]) - 1)  # A cos(wt) - A cos(0), along the wave
    # the ride is integrated from the flow's time-dependent velocity: the position is neutral, so LSODA's
    # local errors (~rtol A) add up over its steps (measured 20-130 rtol A for rtol 1e-6 to 1e-10)
    bound = 1e3 * 1e-9 * 5.0
    assert np.allclose(traj["x_um"], displacement * math.cos(math.radians(30)), rtol=0, atol=bound)
    assert np.allclose(traj["y_um"], displacement * math.sin(math.radians(30)), rtol=0, atol=bound)


def test_rotating_the_whole_problem_rotates_the_answer():
    angle = 37.0
    base = bar2d.solve_point(case_of(UNIFORM_HEADLESS, bars=8, periods=4, velocity_periods=2, rtol=1e-9))
    raw = copy.deepcopy(UNIFORM_HEADLESS)
    a = math.radians(angle)
    raw["actuation"] = {"frequency": "1000 Hz",
                        "force_x": {"amplitude": f"{3.55 * math.sin(a)} uN", "phase": "180 deg"},
                        "force_y": {"amplitude": f"{3.55 * math.cos(a)} uN", "phase": "0 deg"}}
    raw["initial"] = {"angle": f"{angle} deg"}
    turned = bar2d.solve_point(case_of(raw, bars=8, periods=4, velocity_periods=2, rtol=1e-9))
    b, t = base.tables["trajectory"], turned.tables["trajectory"]
    c, s = math.cos(a), math.sin(a)
    # two integrations at rtol 1e-9 (the rotated one weighs x and y errors differently): positions good to
    # ~10 rtol y0a each (measured 4e-7 um, atol 2e-5 um), V_ave to V_AVE_NOISE rtol
    assert np.allclose(t["x_um"], c * b["x_um"] - s * b["y_um"], atol=1e-6 * np.abs(b["y_um"]).max())
    assert np.allclose(t["y_um"], s * b["x_um"] + c * b["y_um"], atol=1e-6 * np.abs(b["y_um"]).max())
    assert turned.summary["V_ave_um_s"] == pytest.approx(base.summary["V_ave_um_s"], rel=V_AVE_NOISE * 1e-9)
    assert (turned.summary["heading_deg"] - base.summary["heading_deg"] - angle + 180) % 360 == pytest.approx(180, abs=1e-3)


def test_dissipated_power_is_never_negative_and_balances_the_work_done():
    """Along a trajectory: fluid and material dissipation >= 0, and the head force's work equals the
    dissipated energy plus the change of the springs' energy (to the quadrature's accuracy)."""
    case = case_of(UNIFORM_HEADLESS, bars=10, periods=2, velocity_periods=1, rtol=1e-10, samples_per_period=400)
    model = build_model(case)
    run = integrate(model, case)
    dynamics = Dynamics(model)
    power_in, dissipated = [], []
    for t, q in zip(run.t, run.q):
        q_dot = dynamics.solve_rates(t, q)[0]
        fluid, material = bar_joint.dissipation(model.chain, q, q_dot)
        assert fluid >= 0.0 and material >= 0.0
        dissipated.append(fluid + material)
        power_in.append(model.force(t)[:2] @ q_dot[:2])
    second = run.t >= 1.0  # the second period (the first starts with a jump from rest)
    t, first_row = run.t[second], int(np.argmax(second))
    work = np.trapezoid(np.asarray(power_in)[second], t)
    stored = bar_joint.elastic_energy(model.chain, run.q[-1]) - bar_joint.elastic_energy(model.chain, run.q[first_row])
    assert work == pytest.approx(np.trapezoid(np.asarray(dissipated)[second], t) + stored, rel=1e-5)
    assert work > 0


def test_bar_joint_velocity_converges_to_beam1d_massless_with_N():
    """Head heave prescribed (Eq 3.18), small amplitude, classical RFT: the bar-joint velocity tends to the
    1D massless beam's (Chapter 3), its error falling with the number of bars."""
    from afms_cli.models.beam1d.solve import solve_point as beam1d_point
    from tests.helpers import validated

    beam = {
        "fluid": {"viscosity": "1 Pa*s"},
        "head": {"radius": "25 um"},
        "flagellum": {"length": "180 um", "diameter": "10 um"},
        "material": {"youngs_modulus": "10 MPa", "density": "0 kg/m^3", "viscosity": "20 Pa*s"},
        "actuation": {"frequency": "4600 Hz", "head_motion": {"y0a": "1.8 um", "theta0a": "0 rad", "phi_h": "180 deg"}},
        "numerics": {"method": "exact"},
    }
    v_beam = beam1d_point(validated(beam)).summary["v_um_s"]
    raw = {
        "fluid": {"viscosity": "1 Pa*s"},
        "head": {"shape": "sphere", "radius": "25 um"},
        "flagellum": {"length": "180 um", "section": "circular", "width": "10 um"},
        "material": {"youngs_modulus": "10 MPa", "viscosity": "20 Pa*s"},
        "drag": {"model": "rft"},
        "actuation": {"frequency": "4600 Hz", "head_motion": {"y0a": "1.8 um", "theta0a": "0 rad", "phi_h": "180 deg"}},
        "numerics": {"periods": 12, "velocity_periods": 2, "rtol": 1e-9},
    }
    errors = []
    for bars in (5, 10, 20, 40):
        result = bar2d.solve_point(case_of(raw, bars=bars))
        assert result.summary["settled"]
        errors.append(abs(result.summary["V_ave_um_s"] / v_beam - 1.0))
    ratios = [earlier / later for earlier, later in zip(errors, errors[1:])]
    # the discretisation error (the integration's, ~1e3 x 1e-9, is far below): second order in 1/N, the
    # ratios falling towards 4 (5.6, 5.1, 4.5), and at N = 40 what the N = 20 error over 3.5 allows (0.42 %)
    assert min(ratios) > 3.5
    assert errors[-1] < 0.006


# --- convergence and cost -----------------------------------------------------------------------------------


def test_V_ave_converges_in_tolerance_and_the_default_meets_0p1_percent():
    reference = bar2d.solve_point(case_of(UNIFORM_HEADLESS, rtol=1e-9)).summary
    default = bar2d.solve_point(case_of(UNIFORM_HEADLESS))
    # the README's claim for the default rtol 1e-6, i.e. V_AVE_NOISE rtol (measured 1.3e-4 to 1.6e-4)
    assert default.summary["V_ave_um_s"] == pytest.approx(reference["V_ave_um_s"], rel=V_AVE_NOISE * 1e-6)
    loose = bar2d.solve_point(case_of(UNIFORM_HEADLESS, rtol=1e-3)).summary
    assert abs(loose["V_ave_um_s"] / reference["V_ave_um_s"] - 1) > abs(default.summary["V_ave_um_s"] / reference["V_ave_um_s"] - 1)
    # cost guard (counts, not seconds): 25 periods at N = 20 with the default tolerance; 3572 and 306 with
    # scipy 1.17's LSODA, bounded loosely enough for other scipy releases
    assert default.summary["nfev"] < 6000 and default.summary["njev"] < 600
    assert default.summary["integrator_fallbacks"] == 0


def test_V_ave_converges_in_the_number_of_bars():
    values = {bars: bar2d.solve_point(case_of(UNIFORM_HEADLESS, bars=bars, periods=8, velocity_periods=2)).summary["V_ave_um_s"]
              for bars in (10, 20, 40)}
    # the N = 10 to 20 change (2.6e-3 relative) stands above the integration's noise at the default rtol
    # (V_AVE_NOISE x 1e-6 at most), which is all the N = 20 to 40 change (~1e-5) is
    assert abs(values[40] - values[20]) < abs(values[20] - values[10])
    assert abs(values[40] / values[20] - 1) < 0.02


def test_target_amplitude_is_met_and_F_a_reported():
    result = bar2d.solve_point(case_of({**UNIFORM_HEADLESS, "actuation": {
        "frequency": "1000 Hz", "force_y": {"amplitude": "2.7 uN"}, "target_y0a": "20 um"}}, bars=10, periods=6,
        velocity_periods=2))
    assert result.summary["y0a_um"] == pytest.approx(20.0, rel=1e-4)  # numerics.target_rtol, met by the solve
    assert 2e-6 < result.summary["F_a_N"] < 5e-6
    # cost guard: two starting solves and two or three secant steps from 2.7 uN (5, or 4 with OpenBLAS's
    # Nehalem kernels); one more when y0a's integration noise (~10 rtol = 1e-5) puts a step on the edge of
    # the target's 1e-4
    assert result.summary["amplitude_solves"] <= 6


def test_a_torque_schedule_turns_a_rigid_swimmer_only_while_it_acts():
    """A pure head torque on [1, 2] periods: no motion before, a turn of tau T / (e - d^2 / b) during
    (the rigid body's rotational resistance with its translation free), none after."""
    raw = copy.deepcopy(RIGID)
    raw["actuation"] = {"frequency": "0.05 Hz", "torque": {"schedule": [{"periods": [1, 2], "value": "2e-15 N*m"}]}}
    raw["numerics"].update(periods=3, velocity_periods=1)
    case = Bar2DCase.model_validate(raw)
    traj = bar2d.solve_point(case).tables["trajectory"]
    R = _rigid_resistance_of(case)
    rate = 2e-15 / (R[2, 2] - R[1, 2] ** 2 / R[1, 1])
    theta, period = np.asarray(traj["theta_1_rad"]), np.asarray(traj["period"])
    assert np.abs(theta[period <= 1]).max() < 1e-12  # nothing acts: zero up to round-off
    # the rigid law holds up to the joints' compliance, first order in 1/E: 1.8e-7 of the turn here (1.8e-8
    # at 10 E), against the integration's ~10 rtol = 1e-9; allclose adds its default atol 1e-8 rad
    assert np.allclose(theta[period >= 2], rate * 20.0, rtol=1e-7)
    during = (period > 1) & (period < 2)
    assert np.allclose(theta[during], rate * 20.0 * (period[during] - 1), rtol=1e-6)


def test_prescribed_heave_of_a_rigid_swimmer_needs_the_rigid_body_force():
    """Root heave y0a sin wt, pitch 0, stiff joints: the swimmer translates along y, so the head force it
    needs is omega y0a (c_H + c_perp L) and it does not swim."""
    raw = copy.deepcopy(RIGID)
    raw["actuation"] = {"frequency": "100 Hz", "head_motion": {"y0a": "5 um", "theta0a": "0 rad", "phi_h": "180 deg"}}
    raw["numerics"].update(periods=2, velocity_periods=1)
    case = Bar2DCase.model_validate(raw)
    result = bar2d.solve_point(case)
    model = build_model(case)
    expected = 2 * np.pi * 100 * 5e-6 * (head_drag(case)[0] + float(model.c_perp[0]) * 200e-6)
    # c_perp omega L^4 / EI = 0.06 here: the flagellum bends a little, which changes the force at O(1e-5)
    assert result.summary["F_a_N"] == pytest.approx(expected, rel=1e-4)
    # it swims only by bending: V_ave ~ 1/E, 2.1e-5 of the heave speed here (2.1e-6 at 10 E)
    assert result.summary["V_ave_um_s"] < 1e-4 * 2 * np.pi * 100 * 5.0  # against the heave speed, um/s
    assert result.summary["y0a_um"] == pytest.approx(5.0, rel=1e-6)  # prescribed: exact up to round-off


def test_full_formulation_agrees_in_an_acoustic_flow():
    raw = copy.deepcopy(UNIFORM_HEADLESS)
    raw["head"] = {"shape": "cylinder", "radius": "20 um"}
    raw["flow"] = {"velocity_x": "50 um/s", "acoustic": {"amplitude": "2 um", "angle": "60 deg", "wavelength": "1 mm"}}
    fast = bar2d.solve_point(case_of(raw, bars=4, periods=2, velocity_periods=1, rtol=1e-9))
    full = bar2d.solve_point(case_of(raw, bars=4, periods=2, velocity_periods=1, rtol=1e-9, formulation="full"))
    # two integrations at rtol 1e-9: V_ave and the heading (its direction, rad ~ the same relative noise)
    # to V_AVE_NOISE rtol, y0a to Y0A_NOISE rtol
    for key, noise in (("V_ave_um_s", V_AVE_NOISE), ("y0a_um", Y0A_NOISE), ("heading_deg", V_AVE_NOISE)):
        assert full.summary[key] == pytest.approx(fast.summary[key], rel=noise * 1e-9), key


def test_a_torque_ramp_turns_a_rigid_swimmer_quadratically():
    raw = copy.deepcopy(RIGID)
    raw["actuation"] = {"frequency": "0.05 Hz", "torque": {"schedule": [{"periods": [0, 2], "ramp": ["0 N*m", "2e-15 N*m"]}]}}
    raw["numerics"].update(periods=2, velocity_periods=1, rtol=1e-8)
    case = Bar2DCase.model_validate(raw)
    traj = bar2d.solve_point(case).tables["trajectory"]
    R = _rigid_resistance_of(case)
    rate_per_torque = 1.0 / (R[2, 2] - R[1, 2] ** 2 / R[1, 1])
    period = np.asarray(traj["period"])
    expected = rate_per_torque * 2e-15 / 2 * 20.0 * period**2 / 2  # integral of tau(t) = tau_max t / (2T)
    # absolute: the first samples lag the rigid law by the joints' O(1e-11 s) relaxation after t = 0; the
    # rest is the joints' compliance, 1.8e-7 relative as in the torque-schedule test
    assert np.allclose(traj["theta_1_rad"], expected, rtol=0, atol=1e-6 * expected.max())


def test_a_harmonic_carried_schedule_equals_the_harmonic_force():
    carried = copy.deepcopy(UNIFORM_HEADLESS)
    carried["actuation"] = {"frequency": "1000 Hz", "force_y": {
        "schedule": [{"periods": [0, 3], "value": "3.55 uN"}], "carrier": "harmonic", "phase": "0 deg"}}
    a = bar2d.solve_point(case_of(carried, bars=6, periods=3, velocity_periods=1, rtol=1e-9)).summary
    b = bar2d.solve_point(case_of(UNIFORM_HEADLESS, bars=6, periods=3, velocity_periods=1, rtol=1e-9)).summary
    # the same force up to round-off, so the two integrations differ only where a step choice flips
    assert a["V_ave_um_s"] == pytest.approx(b["V_ave_um_s"], rel=V_AVE_NOISE * 1e-9)
    assert a["y0a_um"] == pytest.approx(b["y0a_um"], rel=Y0A_NOISE * 1e-9)


def test_per_bar_K_and_given_coefficients_reproduce_the_single_K():
    single = bar2d.solve_point(case_of(UNIFORM_HEADLESS, bars=5, periods=3, velocity_periods=1, rtol=1e-9))
    per_bar = copy.deepcopy(UNIFORM_HEADLESS)
    per_bar["drag"] = {"model": "crft", "K": [3.2] * 5}
    # the same drag arrays, so the same arithmetic: equal up to a few ulps of the summary's own operations
    assert bar2d.solve_point(case_of(per_bar, bars=5, periods=3, velocity_periods=1, rtol=1e-9)).summary[
        "V_ave_um_s"] == pytest.approx(single.summary["V_ave_um_s"], rel=1e-14, abs=0)
    c_par, c_perp = float(single.tables["bars"]["c_par_Pa_s"][0]), float(single.tables["bars"]["c_perp_Pa_s"][0])
    given = copy.deepcopy(UNIFORM_HEADLESS)
    given["drag"] = {"model": "coefficients", "c_par": f"{c_par!r} Pa*s", "c_perp": f"{c_perp!r} Pa*s"}
    run = bar2d.solve_point(case_of(given, bars=5, periods=3, velocity_periods=1, rtol=1e-9))
    # the case keeps 12 significant digits (<= 5e-12 relative), so the drag is the same ...
    for key, value in (("c_par_Pa_s", c_par), ("c_perp_Pa_s", c_perp)):
        np.testing.assert_allclose(run.tables["bars"][key], value, rtol=1e-11, atol=0)
    # ... and V_ave differs by the integration's noise where a step choice flips (2e-8 with OpenBLAS's
    # Prescott kernels, 1e-10 to 1e-8 with others)
    assert run.summary["V_ave_um_s"] == pytest.approx(single.summary["V_ave_um_s"], rel=V_AVE_NOISE * 1e-9)


def test_y0a_follows_the_oscillation_whatever_the_drift():
    """A nearly rigid swimmer barely swims, so its drift direction is arbitrary: y0a is still the head's
    oscillation amplitude (here along y), and a target amplitude is met."""
    raw = copy.deepcopy(RIGID)
    raw["material"] = {"youngs_modulus": "1 GPa", "viscosity": "0 Pa*s"}
    raw["actuation"] = {"frequency": "100 Hz", "force_y": {"amplitude": "1 nN"}}
    raw["numerics"].update(periods=3, velocity_periods=1, rtol=1e-8)
    result = bar2d.solve_point(Bar2DCase.model_validate(raw))
    y = np.asarray(result.tables["trajectory"]["y_um"])[-33:]
    assert result.summary["y0a_um"] == pytest.approx((y.max() - y.min()) / 2, rel=0.02)
    raw["actuation"]["target_y0a"] = "0.01 um"
    solved = bar2d.solve_point(Bar2DCase.model_validate(raw)).summary
    assert solved["y0a_um"] == pytest.approx(0.01, rel=1e-4) and solved["F_a_N"] > 0  # target_rtol
