"""The full (3N+3) bar-joint system of Eq 4.38 / Appendix B against independent closed forms.

The reference checks integrate the resistive-force-theory force density along each bar by
Gauss-Legendre quadrature, so they do not reuse the closed-form A_i of Eq B.6.
"""

from __future__ import annotations

import numpy as np
import pytest

from afms_cli.physics.bar_joint_full import (
    bar_resistance_matrices,
    full_system,
    head_resistance_matrix,
    solve_full,
)

SEED = 20261214
EPS = np.finfo(float).eps
GAUSS_S, GAUSS_W = np.polynomial.legendre.leggauss(
    8
)  # exact for the quadratic integrands


# --------------------------------------------------------------------------- helpers
def configuration(head_x, head_y, head_radius, half_length, angles):
    """Bar midpoints consistent with Eq 4.22 and 4.33, built from the head centre outwards."""
    angles = np.asarray(angles, float)
    tangent = np.stack([np.cos(angles), np.sin(angles)], axis=1)
    mids = np.empty((angles.size, 2))
    mids[0] = np.array([head_x, head_y]) + (head_radius + half_length) * tangent[0]
    for i in range(1, angles.size):
        mids[i] = mids[i - 1] + half_length * (tangent[i - 1] + tangent[i])
    return mids[:, 0], mids[:, 1]


def swimmer(rng, n_bars, *, head_radius=0.6, bent=True, headless=False):
    """A random but consistent swimmer as keyword arguments of full_system."""
    l = 0.5
    head = rng.normal(size=2)
    base = rng.uniform(-np.pi, np.pi)
    angles = base + (
        np.cumsum(rng.normal(scale=0.4, size=n_bars)) if bent else np.zeros(n_bars)
    )
    radius = 0.0 if headless else head_radius
    bar_x, bar_y = configuration(head[0], head[1], radius, l, angles)
    return {
        "bar_x": bar_x,
        "bar_y": bar_y,
        "bar_angle": angles,
        "head_x": head[0],
        "head_y": head[1],
        "half_length": l,
        "head_radius": radius,
        "c_par": rng.uniform(0.5, 1.0, n_bars),
        "c_perp": rng.uniform(1.0, 2.0, n_bars),
        "head_drag": 0.0 if headless else 3.0,
        "head_rotational_drag": 0.0 if headless else 0.7,
        "youngs_modulus": 2.0,
        "material_viscosity": 0.3,
        "second_moment": rng.uniform(0.5, 1.5, n_bars),
        "force_x": rng.normal(),
        "force_y": rng.normal(),
        "torque": rng.normal(),
    }


def unpack(q):
    """Head velocity (3,) and bar velocities (N, 3) of a solution vector."""
    return q[:3], q[3:].reshape(-1, 3)


def bar_points(kw, i):
    """Quadrature points s, weights, positions (m, 2) of bar i (0-based), Eq 4.22."""
    l = kw["half_length"]
    s = l * (GAUSS_S + 1.0)
    w = l * GAUSS_W
    t = np.array([np.cos(kw["bar_angle"][i]), np.sin(kw["bar_angle"][i])])
    mid = np.array([kw["bar_x"][i], kw["bar_y"][i]])
    return s, w, mid + np.outer(s - l, t)


def bar_load(kw, i, velocity_at, flow=None):
    """RFT force (2,) on bar i and the quadrature points/densities, given a velocity field."""
    _, w, points = bar_points(kw, i)
    flow = np.zeros(2) if flow is None else flow
    theta = kw["bar_angle"][i]
    t = np.array([np.cos(theta), np.sin(theta)])
    n = np.array([-np.sin(theta), np.cos(theta)])
    rel = velocity_at(points) - flow
    density = -(
        kw["c_par"][i] * np.outer(rel @ t, t) + kw["c_perp"][i] * np.outer(rel @ n, n)
    )
    return points, w, density


def cross(p, f):
    return p[..., 0] * f[..., 1] - p[..., 1] * f[..., 0]


def bar_velocity_field(q_bar, kw, i):
    """V_i(s) of Eq 4.23 as a function of the point."""
    mid = np.array([kw["bar_x"][i], kw["bar_y"][i]])

    def field(points):
        rel = points - mid
        return q_bar[:2] + q_bar[2] * np.stack([-rel[:, 1], rel[:, 0]], axis=1)

    return field


def loads_about(kw, q, point, bars, bar_flow=None, head_flow=None):
    """Fluid + external force (2,) and torque about ``point`` on the head and the given bars."""
    head, bar = unpack(q)
    n_bars = len(kw["bar_x"])
    bar_flow = np.zeros((n_bars, 2)) if bar_flow is None else bar_flow
    head_flow = np.zeros(2) if head_flow is None else head_flow
    p0 = np.array([kw["head_x"], kw["head_y"]])
    force = np.array([kw["force_x"], kw["force_y"]]) - kw["head_drag"] * (
        head[:2] - head_flow
    )
    torque = (
        kw["torque"] - kw["head_rotational_drag"] * head[2] + cross(p0 - point, force)
    )
    for i in bars:
        points, w, density = bar_load(
            kw, i, bar_velocity_field(bar[i], kw, i), bar_flow[i]
        )
        force = force + w @ density
        torque = torque + w @ cross(points - point, density)
    return force, torque


# --------------------------------------------------------------------------- tests
def test_shapes_and_ordering():
    rng = np.random.default_rng(SEED)
    for n_bars in (1, 2, 7):
        matrix, rhs = full_system(**swimmer(rng, n_bars))
        assert matrix.shape == (3 * n_bars + 3, 3 * n_bars + 3)
        assert rhs.shape == (3 * n_bars + 3,)
    kw = swimmer(rng, 4)
    matrix, _ = full_system(**kw)
    r0 = 3 + 2 * 3
    np.testing.assert_array_equal(
        matrix[r0 : r0 + 3, 0:3], -np.eye(3)
    )  # the -I block, Eq 4.34
    np.testing.assert_array_equal(matrix[3:r0, 0:3], 0.0)  # the 0 block of TV rows
    np.testing.assert_allclose(
        matrix[0:3, 0:3],
        head_resistance_matrix(
            kw["head_x"], kw["head_y"], kw["head_drag"], kw["head_rotational_drag"]
        ),
    )


def test_bad_shapes_raise():
    rng = np.random.default_rng(SEED)
    kw = swimmer(rng, 3)
    with pytest.raises(ValueError):
        full_system(**{**kw, "c_par": np.ones(2)})
    with pytest.raises(ValueError):
        full_system(**kw, bar_flow=np.zeros((3, 3)))
    with pytest.raises(ValueError):
        full_system(**kw, head_flow=np.zeros(3))


def test_resistance_matrices_match_quadrature():
    rng = np.random.default_rng(SEED)
    kw = swimmer(rng, 5)
    a = bar_resistance_matrices(
        kw["bar_x"],
        kw["bar_y"],
        kw["bar_angle"],
        kw["half_length"],
        kw["c_par"],
        kw["c_perp"],
    )
    for i in range(5):
        for k in range(3):
            unit = np.eye(3)[k]
            points, w, density = bar_load(kw, i, bar_velocity_field(unit, kw, i))
            expected = np.array([*(w @ density), w @ cross(points, density)])
            # 8-point Gauss is exact for these integrands: round-off only (entries O(1), measured 7e-16)
            np.testing.assert_allclose(a[i][:, k], expected, atol=1e-13)


@pytest.mark.parametrize("n_bars", [1, 3, 8])
def test_axial_push_translates_rigidly(n_bars):
    rng = np.random.default_rng(SEED + n_bars)
    kw = swimmer(rng, n_bars, bent=False)
    theta = kw["bar_angle"][0]
    push = 1.7
    kw.update(force_x=push * np.cos(theta), force_y=push * np.sin(theta), torque=0.0)
    head, bar = unpack(solve_full(**kw))
    speed = push / (kw["head_drag"] + np.sum(2 * kw["half_length"] * kw["c_par"]))
    expected = speed * np.array([np.cos(theta), np.sin(theta), 0.0])
    # round-off of the solve (velocities O(1), measured 8e-16)
    np.testing.assert_allclose(head, expected, atol=1e-12)
    np.testing.assert_allclose(bar, np.tile(expected, (n_bars, 1)), atol=1e-12)


def rigid_resistance(kw):
    """3x3 resistance (force, torque about the head centre) of the whole swimmer moving rigidly
    with head-centre velocity U and rate Omega, from the head drag and RFT quadrature."""
    p0 = np.array([kw["head_x"], kw["head_y"]])
    resistance = np.zeros((3, 3))
    for k in range(3):
        motion = np.eye(3)[k]

        def field(points, motion=motion):
            rel = points - p0
            return motion[:2] + motion[2] * np.stack([-rel[:, 1], rel[:, 0]], axis=1)

        force = -kw["head_drag"] * motion[:2]
        torque = -kw["head_rotational_drag"] * motion[2]
        for i in range(len(kw["bar_x"])):
            points, w, density = bar_load(kw, i, field)
            force = force + w @ density
            torque = torque + w @ cross(points - p0, density)
        resistance[:, k] = [*force, torque]
    return resistance


@pytest.mark.parametrize("bent", [False, True])
def test_stiff_swimmer_moves_as_rigid_body(bent):
    """As the joints' damping eta grows the flagellum stiffens: the velocities tend to the rigid body's
    (head drag + RFT quadrature) with a deviation first order in 1/eta, the flagellum's compliance."""
    rng = np.random.default_rng(SEED + 11)
    kw = swimmer(rng, 6, bent=bent)
    theta = kw["bar_angle"][0]
    # perpendicular push at the head (plus a torque in the bent case)
    kw.update(force_x=-1.3 * np.sin(theta), force_y=1.3 * np.cos(theta), torque=0.4 if bent else 0.0)
    motion = np.linalg.solve(
        rigid_resistance(kw), -np.array([kw["force_x"], kw["force_y"], kw["torque"]])
    )
    rel = np.stack([kw["bar_x"] - kw["head_x"], kw["bar_y"] - kw["head_y"]], axis=1)
    mids = motion[:2] + motion[2] * np.stack([-rel[:, 1], rel[:, 0]], axis=1)
    rigid = np.concatenate([motion, np.column_stack([mids, np.full(6, motion[2])]).ravel()])
    deviation, roundoff = {}, {}
    for eta in (1e5, 1e6):
        kw["material_viscosity"] = eta
        matrix, _ = full_system(**kw)
        q = solve_full(**kw)
        deviation[eta] = np.abs(q - rigid).max()
        roundoff[eta] = matrix.shape[0] * EPS * np.linalg.cond(matrix) * np.abs(q).max()  # worst case
    # the deviation is the flagellum's compliance, small against the motion itself (an absolute check that
    # does not depend on the ratio below: a wrong rigid reference fails it)
    assert deviation[1e6] < 1e-3 * np.abs(rigid).max()
    # tenfold per decade of eta, up to the second-order part (~ deviation / |v| at the larger eta) and the
    # solve's round-off
    slack = 10 * deviation[1e6] / np.abs(rigid).max() + 2 * roundoff[1e6] / deviation[1e6]
    assert deviation[1e5] / deviation[1e6] == pytest.approx(10.0, rel=slack)


@pytest.mark.parametrize("n_bars", [1, 4, 12])
def test_uniform_flow_advects_the_swimmer(n_bars):
    rng = np.random.default_rng(SEED + 2 * n_bars)
    u = np.array([0.8, -0.3])
    # bent and unloaded: no spring moment (E = 0), no external load
    kw = swimmer(rng, n_bars)
    kw.update(youngs_modulus=0.0, force_x=0.0, force_y=0.0, torque=0.0)
    head, bar = unpack(solve_full(**kw, bar_flow=np.tile(u, (n_bars, 1)), head_flow=u))
    # exact in exact arithmetic: the solve's round-off, at most n eps cond(A) |v| (cond up to ~2e3 here)
    matrix, _ = full_system(**kw)
    roundoff = matrix.shape[0] * EPS * np.linalg.cond(matrix) * np.abs(u).max()
    np.testing.assert_allclose(head, [*u, 0.0], atol=roundoff)
    np.testing.assert_allclose(bar, np.tile([*u, 0.0], (n_bars, 1)), atol=roundoff)

    # Galilean invariance: with springs and loads, a uniform flow only adds u to every velocity
    kw = swimmer(rng, n_bars)
    still = solve_full(**kw)
    moving = solve_full(**kw, bar_flow=np.tile(u, (n_bars, 1)), head_flow=u)
    shift = np.tile([*u, 0.0], n_bars + 1)
    matrix, _ = full_system(**kw)
    scale = max(np.abs(still).max(), np.abs(moving).max())
    np.testing.assert_allclose(moving - still, shift, atol=2 * matrix.shape[0] * EPS * np.linalg.cond(matrix) * scale)


@pytest.mark.parametrize("headless", [False, True])
def test_constraints_and_equilibrium_hold(headless):
    rng = np.random.default_rng(SEED + 5)
    n_bars = 7
    kw = swimmer(rng, n_bars, headless=headless)
    bar_flow = rng.normal(size=(n_bars, 2))
    head_flow = rng.normal(size=2)
    q = solve_full(**kw, bar_flow=bar_flow, head_flow=head_flow)
    head, bar = unpack(q)
    l = kw["half_length"]
    theta = kw["bar_angle"]

    def point_velocity(i, s):  # Eq 4.23 for bar i (0-based) at arclength s
        return bar[i, :2] + bar[i, 2] * (s - l) * np.array(
            [-np.sin(theta[i]), np.cos(theta[i])]
        )

    # residuals of the solved equations (backward errors, ~eps |A| |v| ~ 1e-15; measured <= 4e-15)
    # Eq 4.32: the joints hold together
    for i in range(n_bars - 1):
        np.testing.assert_allclose(
            point_velocity(i, 2 * l), point_velocity(i + 1, 0.0), atol=1e-12
        )
    # Eq 4.33: the head rides on bar 1
    np.testing.assert_allclose(
        head[:2], point_velocity(0, -kw["head_radius"]), atol=1e-12
    )
    assert head[2] == pytest.approx(bar[0, 2], abs=1e-12)

    # Eq 4.30: the whole swimmer is force- and torque-free (about any point)
    force, torque = loads_about(
        kw, q, np.array([0.3, -1.1]), range(n_bars), bar_flow, head_flow
    )
    np.testing.assert_allclose(force, 0.0, atol=1e-12)
    assert torque == pytest.approx(0.0, abs=1e-12)

    # Eq 4.35/4.36: the spring moment balances the load on the part before each joint
    inertia = kw["second_moment"]
    for i in range(n_bars - 1):
        joint = np.array(
            [
                kw["bar_x"][i] + l * np.cos(theta[i]),
                kw["bar_y"][i] + l * np.sin(theta[i]),
            ]
        )
        _, torque = loads_about(kw, q, joint, range(i + 1), bar_flow, head_flow)
        mean_i = 0.5 * (inertia[i] + inertia[i + 1])
        spring = (
            kw["youngs_modulus"] * mean_i * (theta[i + 1] - theta[i])
            + kw["material_viscosity"] * mean_i * (bar[i + 1, 2] - bar[i, 2])
        ) / (2 * l)
        assert spring + torque == pytest.approx(0.0, abs=1e-12)


@pytest.mark.parametrize("n_bars", [2, 5, 20])
@pytest.mark.parametrize("headless", [False, True])
def test_nonsingular_for_random_bent_swimmers(n_bars, headless):
    rng = np.random.default_rng(SEED + n_bars + 100 * headless)
    for _ in range(5):
        kw = swimmer(rng, n_bars, headless=headless)
        matrix, rhs = full_system(**kw)
        assert np.linalg.matrix_rank(matrix) == 3 * n_bars + 3
        assert np.linalg.cond(matrix) < 1e10  # far from singular (measured <= 6.4e3)
        q = solve_full(**kw)
        np.testing.assert_allclose(matrix @ q, rhs, atol=1e-10)  # backward error ~eps |A| |v| (measured 1e-14)
