"""3D regularized Stokeslets on body surfaces (physics.surface3d) against Stokes' closed forms.

Units: mu = 1, lengths in units of the body (sphere radius 1, spheroid semi-axis 1). The blob is the
module's default eps = BLOB_RATIO h. Convergence is measured, not assumed: each refinement test asserts the
observed order of the error and bounds the extrapolated error by what the sequence itself implies (the
change between successive extrapolations), the estimate benchmarks/ribbons3d.py reports for bodies without
a closed form. Every test runs on one BLAS thread in well under 20 s (the largest system, 1590 points, is
4770 unknowns).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from threadpoolctl import threadpool_limits

from afms_cli.physics import surface3d as S
from tests.physics.exact3d import (
    sphere_drag,
    sphere_rotational_drag,
    spheroid_axial_drag,
    spheroid_rotational_drag,
    spheroid_transverse_drag,
)

#: Seed of this module's random points.
SEED = 20261218


@pytest.fixture
def single_thread_blas():
    with threadpool_limits(limits=1, user_api="blas"):
        yield


def _orders(errors, spacings):
    """Observed orders log(e_k / e_k+1) / log(h_k / h_k+1)."""
    e = np.abs(np.asarray(errors, float))
    h = np.asarray(spacings, float)
    return np.log(e[:-1] / e[1:]) / np.log(h[:-1] / h[1:])


# --- 1. the kernel -----------------------------------------------------------------------------------------


def _pressure(x, f, eps):
    """Cortez, Fauci & Medovikov's pressure of the same force: 8 pi p = (f . x) (2 r^2 + 5 eps^2) / R^5."""
    r2 = np.sum(x * x, axis=-1)
    return (x @ f) * (2.0 * r2 + 5.0 * eps**2) / (8.0 * np.pi * (r2 + eps**2) ** 2.5)


def test_kernel_entries_and_velocity_agree_with_the_formula(single_thread_blas):
    """Entries are (delta (r^2 + 2 eps^2) + x x^T) / (8 pi R^3); `velocity` is the matrix times the forces."""
    rng = np.random.default_rng(SEED)
    targets, sources, forces = rng.normal(size=(7, 3)), rng.normal(size=(5, 3)), rng.normal(size=(5, 3))
    eps = 0.3
    G = S.stokeslet_matrix(targets, sources, eps)
    for i in range(7):
        for j in range(5):
            x = targets[i] - sources[j]
            r2 = x @ x
            block = (np.eye(3) * (r2 + 2 * eps**2) + np.outer(x, x)) / (8 * np.pi * (r2 + eps**2) ** 1.5)
            np.testing.assert_allclose(G[3 * i:3 * i + 3, 3 * j:3 * j + 3], block, rtol=1e-14, atol=1e-16)
    np.testing.assert_allclose(S.velocity(targets, sources, forces, eps), (G @ forces.ravel()).reshape(7, 3),
                               rtol=1e-13, atol=1e-15)
    # the self block is isotropic, 2 eps^2 / (8 pi eps^3) = 1 / (4 pi eps)
    np.testing.assert_allclose(S.stokeslet_matrix(sources[:1], sources[:1], eps), np.eye(3) / (4 * np.pi * eps),
                               rtol=1e-14)


def test_kernel_solves_the_forced_stokes_equations_with_the_blob(single_thread_blas):
    """Lap u - grad p + f phi = 0 and div u = 0 for a unit force at the origin, by central differences
    (step 1e-3 eps, truncation ~ 1e-6 relative), at random points 0.1 eps < r < 10 eps: checks the kernel
    against the blob phi = 15 eps^4 / (8 pi R^7) of the module docstring."""
    rng = np.random.default_rng(SEED)
    eps, step = 0.4, 4e-4
    directions = rng.normal(size=(30, 3))
    x = (eps * 10.0 ** rng.uniform(-1.0, 1.0, 30))[:, None] * directions / np.linalg.norm(directions, axis=1)[:, None]
    f = np.array([0.3, -1.0, 0.6])
    origin = np.zeros((1, 3))

    def u(p):
        return S.velocity(p, origin, f[None, :], eps)

    laplacian = -6.0 * u(x)
    grad_p = np.zeros_like(x)
    divergence = np.zeros(len(x))
    for k in range(3):
        dx = np.zeros(3)
        dx[k] = step
        up, um = u(x + dx), u(x - dx)
        laplacian += up + um
        divergence += (up[:, k] - um[:, k]) / (2 * step)
        grad_p[:, k] = (_pressure(x + dx, f, eps) - _pressure(x - dx, f, eps)) / (2 * step)
    laplacian /= step**2
    r2 = np.sum(x * x, axis=1)
    phi = 15.0 * eps**4 / (8.0 * np.pi * (r2 + eps**2) ** 3.5)
    residual = laplacian - grad_p + phi[:, None] * f
    scale = np.abs(phi)[:, None] * np.linalg.norm(f) + np.abs(laplacian)
    assert np.max(np.abs(residual) / scale) < 2e-5  # measured 1.1e-6
    assert np.max(np.abs(divergence) * eps / np.linalg.norm(u(x), axis=1)) < 1e-6  # measured 9e-8


def test_kernel_tends_to_the_stokeslet_far_from_the_blob():
    """At r = 100 eps the regularized Stokeslet is the Stokeslet (f / r + (f . x) x / r^3) / (8 pi) to
    O(eps^2 / r^2) = 1e-4."""
    x = np.array([[60.0, -30.0, 70.0]])
    r = np.linalg.norm(x)
    f = np.array([1.0, 2.0, -0.5])
    exact = (f / r + (x[0] @ f) * x[0] / r**3) / (8 * np.pi)
    np.testing.assert_allclose(S.velocity(x, np.zeros((1, 3)), f[None], r / 100)[0], exact, rtol=3e-4)


# --- 2. point sets ------------------------------------------------------------------------------------------


def test_point_sets_weights_are_the_surface_areas():
    """The box's cells tile its faces (exact up to rounding, also when h does not divide the sides); the
    spheroid's bands have their exact area (closed form 2 pi b^2 (1 + a arcsin(e) / (b e))); the sphere's
    equal weights sum to 4 pi a^2."""
    for sides, h in [((200.0, 12.0, 40.0), 4.0), ((200.0, 12.0, 40.0), 2.83), ((1.0, 1.0, 1.0), 0.3),
                     ((3.0, 0.2, 0.5), 1.0)]:
        points, weights = S.box_points(*sides, h)
        L, W, D = sides
        assert math.isclose(weights.sum(), 2 * (L * W + L * D + W * D), rel_tol=1e-13)
        assert np.all(np.abs(points) <= 0.5 * np.array(sides) + 1e-12)
        # every point lies on a face: one coordinate at +-half a side
        on_face = np.isclose(np.abs(points), 0.5 * np.array(sides), rtol=0, atol=1e-12)
        assert np.all(on_face.sum(axis=1) == 1)
    for a, b in [(1.0, 0.2), (100.0, 5.0), (1.0, 1.0)]:
        points, weights = S.spheroid_points(a, b, 0.05 * a)
        if a == b:
            area = 4 * np.pi * a * a
        else:
            e = math.sqrt(1 - (b / a) ** 2)
            area = 2 * np.pi * b * b * (1 + a * math.asin(e) / (b * e))
        assert math.isclose(weights.sum(), area, rel_tol=1e-12)
        assert math.isclose(S.spheroid_area(a, b), area, rel_tol=1e-12)
        np.testing.assert_allclose((points[:, 0] / a) ** 2 + (points[:, 1] ** 2 + points[:, 2] ** 2) / b**2, 1.0,
                                   rtol=1e-12)
    points, weights = S.sphere_points(2.0, 0.3)
    assert math.isclose(weights.sum(), 16 * np.pi, rel_tol=1e-13)
    np.testing.assert_allclose(np.linalg.norm(points, axis=1), 2.0, rtol=1e-14)


def test_bad_input_raises_value_error():
    with pytest.raises(ValueError):
        S.box_points(1.0, -1.0, 1.0, 0.1)
    with pytest.raises(ValueError):
        S.spheroid_points(1.0, 2.0, 0.1)  # oblate
    with pytest.raises(ValueError):
        S.sphere_points(1.0, float("nan"))
    points, weights = S.sphere_points(1.0, 0.5)
    with pytest.raises(ValueError):
        S.resistance_matrix(points, weights[:-1], 0.5)
    with pytest.raises(ValueError):
        S.resistance_matrix(points[:, :2], weights, 0.5)
    with pytest.raises(ValueError):
        S.extrapolate([1.0, 2.0], [0.1, 0.1])


def test_extrapolate_is_exact_for_the_error_model():
    """D + c1 h + c2 h^2 at three spacings gives D; two spacings remove c1 h (order 1) or c1 h^2 (order 2)."""
    h = np.array([0.4, 0.3, 0.2])
    np.testing.assert_allclose(S.extrapolate(7.0 + 3.0 * h - 5.0 * h**2, h), 7.0, rtol=1e-13)
    np.testing.assert_allclose(S.extrapolate(7.0 + 3.0 * h[:2], h[:2]), 7.0, rtol=1e-13)
    np.testing.assert_allclose(S.extrapolate(7.0 + 3.0 * h[:2] ** 2, h[:2], order=2), 7.0, rtol=1e-13)
    matrices = 1.0 + np.multiply.outer(h, np.ones((6, 6)))
    np.testing.assert_allclose(S.extrapolate(matrices, h), np.ones((6, 6)), rtol=1e-12)


# --- 3. the resistance matrix: symmetry, reference point, force-free motion ---------------------------------


def test_resistance_is_symmetric_positive_definite_and_moves_with_the_reference(single_thread_blas):
    """On a box (no symmetry used) with an off-centre reference: the raw matrix V^T G^-1 V is symmetric to
    rounding; shifting the reference x0 gives P^T R P, P = [[I, [x0]x], [0, I]] (torques about x0 are
    T - x0 x F, translations U' = U - x0 x Omega); the flow of the solved forces is the rigid motion."""
    points, weights = S.box_points(3.0, 1.0, 0.5, 0.25)
    x0 = np.array([0.7, -0.4, 0.2])
    about_centre = S.resistance_matrix(points, weights, 0.25)
    about_x0 = S.resistance_matrix(points, weights, 0.25, reference=x0)
    assert about_centre.factorisation == "cholesky"
    assert about_centre.asymmetry < 1e-12 and about_x0.asymmetry < 1e-12
    cross = np.array([[0.0, -x0[2], x0[1]], [x0[2], 0.0, -x0[0]], [-x0[1], x0[0], 0.0]])
    P = np.block([[np.eye(3), cross], [np.zeros((3, 3)), np.eye(3)]])
    np.testing.assert_allclose(about_x0.matrix, P.T @ about_centre.matrix @ P, rtol=0,
                               atol=1e-10 * np.max(np.abs(about_x0.matrix)))
    assert np.all(np.linalg.eigvalsh(about_x0.matrix) > 0.0)
    # the point forces reproduce the six rigid motions at the points (the solve's residual)
    g = about_x0.density * weights[:, None, None]
    rigid = S.rigid_velocities(points, x0).reshape(len(points), 3, 6)
    for k in range(6):
        np.testing.assert_allclose(S.velocity(points, points, g[:, :, k], about_x0.blob), rigid[:, :, k],
                                   rtol=0, atol=1e-9 * np.max(np.abs(rigid)))


def test_cube_is_isotropic_and_between_its_inscribed_and_circumscribed_spheres(single_thread_blas):
    """A unit cube (h = 1/6, 216 points): its grids share the cube's symmetries, so the translation and
    rotation blocks are multiples of the identity and the coupling vanishes (to rounding); and its drags lie
    between those of the inscribed (a = 1/2) and circumscribed (a = sqrt(3)/2) spheres (a body's Stokes
    drag grows with the body, Hill & Power 1956). Measured: F = 12.73, T = 8.01 (the bounds: 9.42-16.3 and
    3.14-16.3)."""
    points, weights = S.box_points(1.0, 1.0, 1.0, 1.0 / 6.0)
    R = S.resistance_matrix(points, weights, 1.0 / 6.0).matrix
    F, T = R[0, 0], R[3, 3]
    np.testing.assert_allclose(R[:3, :3], F * np.eye(3), rtol=0, atol=1e-11 * F)
    np.testing.assert_allclose(R[3:, 3:], T * np.eye(3), rtol=0, atol=1e-11 * T)
    np.testing.assert_allclose(R[:3, 3:], 0.0, atol=1e-11 * F)
    assert sphere_drag(0.5) < F < sphere_drag(math.sqrt(3) / 2)
    assert sphere_rotational_drag(0.5) < T < sphere_rotational_drag(math.sqrt(3) / 2)


def test_force_free_rigid_body_does_not_move(single_thread_blas):
    """Zero force and torque give zero motion (R is positive definite, so rest is the only force-free rigid
    motion); a given force and torque give the motion whose resistance returns them; a sphere falling under a
    force F moves at F / (6 pi a) to the resistance's own error (+2.4% at h = 0.25 a; tolerance 4%)."""
    points, weights = S.sphere_points(1.0, 0.25)
    R = S.resistance_matrix(points, weights, 0.25).matrix
    U, Omega = S.mobility(R, np.zeros(3), np.zeros(3))
    assert np.all(U == 0.0) and np.all(Omega == 0.0)
    force, torque = np.array([0.0, 0.0, -1.0]), np.array([0.2, 0.0, 0.1])
    U, Omega = S.mobility(R, force, torque)
    np.testing.assert_allclose(R @ np.concatenate([U, Omega]), np.concatenate([force, torque]), atol=1e-13)
    np.testing.assert_allclose(U, force / sphere_drag(1.0), rtol=0, atol=0.04 / sphere_drag(1.0))


# --- 4. convergence against closed forms ---------------------------------------------------------------------

#: Sphere spacings (radius 1): 79, 314 and 1257 points.
SPHERE_SPACINGS = [0.4, 0.2, 0.1]


def test_sphere_drags_converge_first_order_and_extrapolate(single_thread_blas):
    """Translation (6 pi a) and rotation (8 pi a^3) of a unit sphere at h = 0.4, 0.2, 0.1.

    Measured (BLOB_RATIO 0.5): relative errors of F +4.2%, +1.9%, +0.87% (orders 1.15, 1.11) and of T +12.9%,
    +6.2%, +3.0% (orders 1.07, 1.04): first order. Two-spacing Richardson (0.2, 0.1): F -0.14%, T -0.15%;
    three-spacing: F -0.05%, T -0.007%. Tolerances: orders in [0.9, 1.3] (the measured ones, +-0.15); each
    extrapolation within the change from the previous one (two-spacing: the change between (0.4, 0.2) and
    (0.2, 0.1), F 0.26%, T 0.43%; three-spacing: its change from the finest two-spacing value, F 0.09%,
    T 0.14%) -- the error estimate the benchmark uses -- and at least 5x better than the finest raw value.
    The diagonal's anisotropy (the Fibonacci points are not symmetric) is below 0.2%.
    """
    values = []
    for h in SPHERE_SPACINGS:
        points, weights = S.sphere_points(1.0, h)
        R = S.resistance_matrix(points, weights, h).matrix
        diagonal = np.diag(R)
        assert np.ptp(diagonal[:3]) < 2e-3 * diagonal[0] and np.ptp(diagonal[3:]) < 2e-3 * diagonal[3]
        values.append([diagonal[:3].mean(), diagonal[3:].mean()])
    exact = np.array([sphere_drag(1.0), sphere_rotational_drag(1.0)])
    values = np.array(values)
    errors = values / exact - 1.0
    assert np.all(errors > 0.0)
    for column in range(2):
        assert np.all((_orders(errors[:, column], SPHERE_SPACINGS) > 0.9)
                      & (_orders(errors[:, column], SPHERE_SPACINGS) < 1.3))
    coarse = S.extrapolate(values[:2], SPHERE_SPACINGS[:2])
    fine = S.extrapolate(values[1:], SPHERE_SPACINGS[1:])
    three = S.extrapolate(values, SPHERE_SPACINGS)
    assert np.all(np.abs(fine - exact) <= np.abs(fine - coarse))
    assert np.all(np.abs(three - exact) <= np.abs(three - fine))
    assert np.all(np.abs(fine / exact - 1.0) < np.abs(errors[-1]) / 5.0)
    assert np.all(np.abs(three / exact - 1.0) < 1e-3)


#: Prolate spheroid a = 1, b = 0.2 (aspect ratio 5): 205, 404, 802 and 1589 points.
SPHEROID_SPACINGS = [0.1, 0.1 / math.sqrt(2), 0.05, 0.05 / math.sqrt(2)]


def test_spheroid_drags_converge_first_order_and_extrapolate(single_thread_blas):
    """Axial, transverse and minor-axis rotational drag of the aspect-ratio-5 prolate spheroid.

    Measured (BLOB_RATIO 0.5) at h = 0.1, 0.071, 0.05, 0.035: errors axial +3.8, +2.6, +1.8, +1.3%,
    transverse +2.8, +1.8, +1.2, +0.80%, rotation +7.3, +4.8, +3.1, +2.1% (orders 1.03-1.22: first order).
    First-order Richardson of the pairs h, h/2 leaves -0.05 to -0.56% (the next term is not negligible
    on 5 to 10 points around the girth); three spacings (fitting h and h^2) leave -0.03, -0.04, -0.01%
    with the finest three and +0.20, -0.19, -0.36% with the coarsest three. Tolerances: orders in
    [0.9, 1.4]; every three-spacing value within 0.5% (the measured ones, rounded up); the finest within
    its change from the coarser three-spacing value (0.23, 0.16, 0.34%), the estimate the benchmark uses;
    and the two-spacing values within 1%.
    """
    a, b = 1.0, 0.2
    values = []
    for h in SPHEROID_SPACINGS:
        points, weights = S.spheroid_points(a, b, h)
        R = S.resistance_matrix(points, weights, h).matrix
        values.append([R[0, 0], 0.5 * (R[1, 1] + R[2, 2]), 0.5 * (R[4, 4] + R[5, 5])])
    values = np.array(values)
    exact = np.array([spheroid_axial_drag(a, b), spheroid_transverse_drag(a, b), spheroid_rotational_drag(a, b)])
    errors = values / exact - 1.0
    assert np.all(errors > 0.0)
    for column in range(3):
        orders = _orders(errors[:, column], SPHEROID_SPACINGS)
        assert np.all((orders > 0.9) & (orders < 1.4)), orders
    pairs = [S.extrapolate(values[k::2], SPHEROID_SPACINGS[k::2]) for k in range(2)]
    assert np.all(np.abs(np.array(pairs) / exact - 1.0) < 1e-2)
    coarse = S.extrapolate(values[:3], SPHEROID_SPACINGS[:3])
    fine = S.extrapolate(values[1:], SPHEROID_SPACINGS[1:])
    assert np.all(np.abs(np.array([coarse, fine]) / exact - 1.0) < 5e-3)
    assert np.all(np.abs(fine - exact) <= np.abs(fine - coarse))
