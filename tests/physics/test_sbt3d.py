"""physics.sbt3d: the 3D kernels against their closed forms, the line against exact spheroids, well-posedness.

Tolerances: kernel identities are exact up to round-off of a few hundred flops on O(1) numbers (1e-12),
or to the finite-difference step's truncation (stated where used). Spheroid bounds come from the
slender-body error the theory claims, O((b/a)^2) up to logs for a spheroid, with the constants of the
measured errors (module docstring of physics.sbt3d) and a margin for the discretisation.
"""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest

from afms_cli.physics import sbt3d
from tests.physics import exact3d

RNG_SEED = 20261217


def _fd_laplacian(f, x, h):
    """Second-order central-difference Laplacian of f (returns arrays) at x."""
    total = -6.0 * f(x)
    for k in range(3):
        e = np.zeros(3)
        e[k] = h
        total = total + f(x + e) + f(x - e)
    return total / h**2


def test_regularized_stokeslet_tends_to_the_stokeslet():
    x = np.array([0.3, -0.7, 0.4])
    r = np.linalg.norm(x)
    singular = (np.eye(3) / r + np.outer(x, x) / r**3) / (8 * math.pi)
    assert np.allclose(sbt3d.regularized_stokeslet(x, 0.0), singular, rtol=1e-13, atol=0)
    # eps^2 / r^2 = 1e-8: the regularized kernel differs by O(eps^2 / r^2)
    assert np.allclose(sbt3d.regularized_stokeslet(x, 1e-8 * r * r), singular, rtol=1e-7, atol=0)


@pytest.mark.parametrize("blob2", [0.0, 0.09, 1.0])
def test_laplacian_and_rotlet_match_finite_differences(blob2):
    x = np.array([0.8, -0.5, 0.3])
    h = 1e-3  # central differences: truncation O(h^2) ~ 1e-6 relative, round-off 1e-16 / h^2 ~ 1e-10

    def G(y):
        return sbt3d.regularized_stokeslet(y, blob2)

    lap = _fd_laplacian(G, x, h)
    assert np.allclose(sbt3d.regularized_laplacian(x, blob2), lap, rtol=1e-5, atol=1e-6 * np.abs(lap).max())
    # curl u / 2 of u = G f: its components from finite differences
    f = np.array([0.2, 0.9, -0.4])
    J = np.empty((3, 3))  # J[a, b] = d u_a / d x_b
    for b in range(3):
        e = np.zeros(3)
        e[b] = h
        J[:, b] = (G(x + e) @ f - G(x - e) @ f) / (2 * h)
    curl = np.array([J[2, 1] - J[1, 2], J[0, 2] - J[2, 0], J[1, 0] - J[0, 1]])
    expected = sbt3d.regularized_rotlet(x, blob2) * np.cross(x, f)
    assert np.allclose(0.5 * curl, expected, rtol=1e-5, atol=1e-7 * np.abs(curl).max())


def test_blake_image_is_no_slip_and_symmetric():
    rng = np.random.default_rng(RNG_SEED)
    for _ in range(5):
        y = np.append(rng.uniform(-1, 1, 2), rng.uniform(0.2, 2.0))
        x_wall = np.append(rng.uniform(-2, 2, 2), 0.0)
        total = sbt3d.regularized_stokeslet(x_wall - y, 0.0) + sbt3d.blake_image(x_wall, y)
        assert np.abs(total).max() < 1e-14  # the flow vanishes on the wall (round-off of O(1) terms)
        x = np.append(rng.uniform(-2, 2, 2), rng.uniform(0.2, 2.0))
        forward = sbt3d.blake_image(x, y)
        backward = sbt3d.blake_image(y, x)
        assert np.allclose(forward, backward.T, rtol=0, atol=1e-14)  # Lorentz reciprocity: G_ij(x, y) = G_ji(y, x)


def test_head_near_a_wall_has_lorentz_faxen_mobility():
    """The head's self-mobility with its Stokeslet's image is Lorentz's leading wall correction (Happel &
    Brenner 1965): parallel 1 - 9 a / (16 h), normal 1 - 9 a / (8 h), both exactly at this order."""
    a, h = 1.0, 7.0
    M = sbt3d._head_self(np.array([0.0, 0.0, h]), a, wall=True)
    stokes = 1.0 / (6 * math.pi * a)
    assert M[0, 0] == pytest.approx(stokes * (1 - 9 * a / (16 * h)), rel=1e-13)
    assert M[1, 1] == pytest.approx(stokes * (1 - 9 * a / (16 * h)), rel=1e-13)
    assert M[3, 3] == pytest.approx(stokes * (1 - 9 * a / (8 * h)), rel=1e-13)


def test_exact_spheroid_forms_tend_to_the_sphere():
    # e -> 0 by series: the forms are 6 pi a (1 + O(e^2)) and 8 pi a^3 (1 + O(e^2)); b = 1 - 1e-6 gives e^2 = 2e-6
    b = 1.0 - 1e-6
    assert exact3d.spheroid_axial_drag(1.0, b) == pytest.approx(exact3d.sphere_drag(1.0), rel=1e-5)
    assert exact3d.spheroid_transverse_drag(1.0, b) == pytest.approx(exact3d.sphere_drag(1.0), rel=1e-5)
    assert exact3d.spheroid_rotational_drag(1.0, b) == pytest.approx(exact3d.sphere_rotational_drag(1.0), rel=1e-5)


def spheroid_errors(aspect: float, bars: int, quadrature: int = 4, split: float = sbt3d.LOCAL_SPLIT):
    """The line's axial, transverse and rotational drag of a prolate spheroid (a = 1, b = 1 / aspect)
    over the closed forms, minus 1."""
    a, b = 1.0, 1.0 / aspect
    nodes = np.zeros((bars + 1, 3))
    nodes[:, 0] = np.linspace(-a, a, bars + 1)
    centres = 0.5 * (nodes[1:, 0] + nodes[:-1, 0])
    radius = b * np.sqrt(1.0 - (centres / a) ** 2)
    M, _, _ = sbt3d.line_mobility(nodes, radius, radius, radius, quadrature, split)
    R = sbt3d.resistance_from_mobility(M, 3 * bars)
    U = np.zeros((3 * bars, 3))  # translation x, y; rotation about z through the centre
    U[0::3, 0] = 1.0
    U[1::3, 1] = 1.0
    U[1::3, 2] = centres
    U[2::3, 2] = 1.0
    F = U.T @ R @ U
    return (F[0, 0] / exact3d.spheroid_axial_drag(a, b) - 1, F[1, 1] / exact3d.spheroid_transverse_drag(a, b) - 1,
            F[2, 2] / exact3d.spheroid_rotational_drag(a, b) - 1)


def test_prolate_spheroids_at_the_order_slender_body_theory_claims():
    """Aspect ratios 10 and 20, extrapolated in the bars (first order: 2 e(320) - e(160)): errors within
    0.5 / 0.7 / 1.7 % at 10 (measured 0.42 / 0.58 / 1.49 %) and falling like (b/a)^p with p >= 1.5 from 10 to
    20 (measured p = 1.8 / 1.8 / 1.7): slender-body theory's O((b/a)^2) up to logs."""
    def extrapolated(aspect):
        coarse, fine = np.array(spheroid_errors(aspect, 160)), np.array(spheroid_errors(aspect, 320))
        return 2 * fine - coarse

    e10, e20 = extrapolated(10), extrapolated(20)
    assert np.all(np.abs(e10) < [0.005, 0.007, 0.017])
    assert np.all(np.abs(e20) < np.abs(e10) * 2**-1.5)


def test_rotation_converges_in_bars():
    errors = [spheroid_errors(20, n)[2] for n in (40, 80, 160)]
    assert abs(errors[2]) < abs(errors[1]) < abs(errors[0])
    differences = abs(errors[1] - errors[0]), abs(errors[2] - errors[1])
    assert differences[1] < 0.75 * differences[0]  # at least first order in 1 / N (ratio 0.5)


def cylinder(bars: int, split: float, aspect: float = 1.0 / 0.06):
    """A straight cylinder of length 1, radius 1 / (2 aspect): (cond(M), axial, transverse, rotational drag)."""
    a = 0.5 / aspect
    nodes = np.zeros((bars + 1, 3))
    nodes[:, 0] = np.linspace(0.0, 1.0, bars + 1)
    radius = np.full(bars, a)
    M, centres, _ = sbt3d.line_mobility(nodes, radius, radius, radius, 4, split)
    R = sbt3d.resistance_from_mobility(M, 3 * bars)
    U = np.zeros((3 * bars, 3))
    U[0::3, 0] = 1.0
    U[1::3, 1] = 1.0
    U[1::3, 2] = centres[:, 0] - 0.5
    U[2::3, 2] = 1.0
    F = U.T @ R @ U
    return np.linalg.cond(M), F[0, 0], F[1, 1], F[2, 2]


def test_first_kind_limit_is_ill_posed_and_the_local_split_is_not():
    """split 0 (the regularized line alone) loses its conditioning exponentially with the bars; the
    default's condition number grows like N^2 (the moment modes' 1 / l^3 scaling) and its drags converge."""
    first_kind = [cylinder(n, 0.0)[0] for n in (20, 40, 80)]
    assert first_kind[2] > 1e3 * first_kind[0] ** 1.5  # measured 1.3e4, 7.2e5, 4.3e10
    ours = [cylinder(n, sbt3d.LOCAL_SPLIT) for n in (20, 40, 80, 160)]
    for coarse, fine in itertools.pairwise(ours):
        assert fine[0] < 5.0 * coarse[0]  # N^2: a factor 4 per doubling (measured 3.9-4.0)
    for k in (1, 2, 3):
        assert abs(ours[3][k] / ours[2][k] - 1) < 1e-3


def test_cylinder_against_the_bead_model_fits():
    """A flat-ended cylinder (L / d = 16.7) against Tirado & Garcia de la Torre's (1979/1980) fits of bead-model
    computations (quoted accurate to about 1-2 %): translation along and across, rotation about a diameter."""
    aspect = 1.0 / 0.06
    _, axial, transverse, rotation = cylinder(160, sbt3d.LOCAL_SPLIT, aspect)
    p = aspect
    axial_fit = 2 * math.pi / (math.log(p) - 0.207 + 0.980 / p - 0.133 / p**2)
    transverse_fit = 4 * math.pi / (math.log(p) + 0.839 + 0.185 / p + 0.233 / p**2)
    rotation_fit = math.pi / (3 * (math.log(p) - 0.662 + 0.917 / p - 0.050 / p**2))
    assert axial == pytest.approx(axial_fit, rel=0.02)
    assert transverse == pytest.approx(transverse_fit, rel=0.03)
    assert rotation == pytest.approx(rotation_fit, rel=0.02)


def test_mobility_is_symmetric_positive_definite_with_head_and_wall():
    rng = np.random.default_rng(RNG_SEED)
    bars = 12
    angles = np.cumsum(rng.normal(0, 0.2, bars))
    tangents = np.column_stack([np.cos(angles), np.sin(angles), np.zeros(bars)])
    head = np.array([0.0, 0.0, 3.0])
    centres = np.empty((bars, 3))
    centres[0] = head + 1.5 * tangents[0] + tangents[0]  # the root on the head's surface, half a bar on
    for i in range(1, bars):
        centres[i] = centres[i - 1] + tangents[i - 1] + tangents[i]
    blobs = np.full(bars, 0.8)
    local = sbt3d.local_coefficients(blobs, 0.35, 0.3, 0.4)
    for wall in (False, True):
        c = centres.copy()
        if not wall:
            c[:, 2] = 0.0
        M = sbt3d.mobility_matrix(c, tangents, 1.0, blobs, local, 3,
                                  head_centre=np.array([0.0, 0.0, 3.0 if wall else 0.0]), head_radius=1.5, wall=wall)
        assert np.allclose(M, M.T, rtol=0, atol=1e-14 * np.abs(M).max())
        assert np.linalg.eigvalsh(M).min() > 0


def test_far_wall_and_far_head_recover_the_unbounded_line():
    """A wall 1e4 lengths away changes the line's resistance by O(a / h) (< 1e-4)."""
    bars = 10
    tangents = np.tile([1.0, 0.0, 0.0], (bars, 1))
    centres = np.column_stack([2.0 * np.arange(bars) + 1.0, np.zeros(bars), np.zeros(bars)])
    blobs = np.full(bars, 0.5)
    local = sbt3d.local_coefficients(blobs, 0.2, 0.2, 0.2)
    free = sbt3d.resistance_from_mobility(sbt3d.mobility_matrix(centres, tangents, 1.0, blobs, local, 3), 3 * bars)
    far = centres.copy()
    far[:, 2] = 2e5
    walled = sbt3d.resistance_from_mobility(sbt3d.mobility_matrix(far, tangents, 1.0, blobs, local, 3, wall=True), 3 * bars)
    assert np.allclose(walled, free, rtol=0, atol=1e-4 * np.abs(free).max())


def test_local_mobility_is_rfts_bar_resistance():
    """The local limit's bars are Eq B.6 (corrected): 2l (c_par t t + c_perp n n) and (2/3) c_perp l^3."""
    theta = np.array([0.3, -1.1])
    tangents = np.column_stack([np.cos(theta), np.sin(theta), np.zeros(2)])
    c_par, c_perp = np.array([1.3, 1.1]), np.array([2.2, 2.0])
    R = np.linalg.inv(sbt3d.local_mobility(tangents, 0.7, c_par, c_perp))
    for i, angle in enumerate(theta):
        t, n = np.array([math.cos(angle), math.sin(angle)]), np.array([-math.sin(angle), math.cos(angle)])
        block = 2 * 0.7 * (c_par[i] * np.outer(t, t) + c_perp[i] * np.outer(n, n))
        assert np.allclose(R[3 * i:3 * i + 2, 3 * i:3 * i + 2], block, rtol=1e-13)
        assert R[3 * i + 2, 3 * i + 2] == pytest.approx((2 / 3) * c_perp[i] * 0.7**3, rel=1e-13)


def test_head_and_line_interact_as_stokeslets_far_apart():
    """Far apart (100 lengths), the head's cross-mobility with a bar's uniform force is the Stokeslet
    G(r) / (8 pi) to O(l^2 / r^2 + R^2 / r^2)."""
    tangents = np.array([[1.0, 0.0, 0.0]])
    centres = np.array([[100.0, 0.0, 0.0]])
    blobs = np.array([0.1])
    local = sbt3d.local_coefficients(blobs, 0.04, 0.04, 0.04)
    M = sbt3d.mobility_matrix(centres, tangents, 1.0, blobs, local, 4, head_centre=np.zeros(3), head_radius=1.0)
    r = 100.0
    stokeslet_xx, stokeslet_yy = 2.0 / (8 * math.pi * r), 1.0 / (8 * math.pi * r)
    assert M[0, 3] == pytest.approx(stokeslet_xx, rel=1e-3)
    assert M[1, 4] == pytest.approx(stokeslet_yy, rel=1e-3)


def test_planar_head_rows_are_the_3d_kernels_in_plane():
    """Without a wall the head's rows use closed forms in the plane: they equal the 3D kernels' in-plane
    parts, (1 + R^2/6 Lap) G_eps and curl / 2 (round-off)."""
    rng = np.random.default_rng(RNG_SEED)
    points = np.column_stack([rng.uniform(-5, 5, (7, 2)), np.zeros(7)])
    blob2 = rng.uniform(0.1, 2.0, 7)
    centre, radius = np.array([0.3, -0.2, 0.0]), 1.3
    rows = sbt3d._head_rows(centre, radius, points, blob2, wall=False)
    x = centre - points
    K = sbt3d.regularized_stokeslet(x, blob2) + radius**2 / 6 * sbt3d.regularized_laplacian(x, blob2)
    torque = sbt3d.regularized_rotlet(x, blob2)[:, None] * np.cross(np.array([0.0, 0.0, 1.0]), x)
    expected = np.stack([K[:, 0, :2], K[:, 1, :2], torque[:, :2]])
    assert np.allclose(rows, expected, rtol=1e-12, atol=1e-15)
