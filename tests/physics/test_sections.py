"""Equivalent radii of slender-body cross-sections (physics.sections): capacity and the 2D Stokes inner problem.

Each check compares the boundary elements with a closed form (circle, ellipse, square, rectangle, segment),
with an independent method (regularized Stokeslets, physics.stokes2d) or with an exact invariance. The
tolerances are stated next to the measured errors they bound (the module docstring's accuracy table).
Smooth curves (circle, ellipse) are inscribed polygons with one panel a side, whose error is second order in
the side (measured: the polygons' errors fall 4x per doubling), extrapolated from M and 2M sides.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from threadpoolctl import threadpool_limits

from afms_cli.physics import outline2d as O
from afms_cli.physics import sections as SE
from afms_cli.physics import stokes2d as S

#: Gamma(1/4)^2 / (4 pi^(3/2)): the capacity of the unit square.
SQUARE_CAPACITY = math.gamma(0.25) ** 2 / (4.0 * math.pi**1.5)

#: Relative error of the extrapolated graded BEM at SE.PANELS (measured <= 1.2e-5 for aspect ratios 1 to
#: 1000 against n = 64 runs and the closed form): this bound leaves a factor 2.5.
BEM_RTOL = 3e-5


@pytest.fixture(autouse=True)
def single_thread_blas():
    """Dense solves of a few hundred to 1600 unknowns: BLAS threads only contend."""
    with threadpool_limits(limits=1, user_api="blas"):
        yield


def _ellipse_sides(p: float, q: float, count: int):
    """An inscribed polygon of the ellipse (semi-axes p along y, q along z), its sides as panels."""
    angle = 2.0 * math.pi * np.arange(count) / count
    vertices = np.stack([p * np.cos(angle), q * np.sin(angle)], axis=1)
    return vertices, np.roll(vertices, -1, axis=0)


def _smooth(quantity, p: float, q: float, count: int = 256):
    """quantity(panels) on inscribed polygons of `count` and 2 `count` sides, extrapolated at second order."""
    coarse, fine = quantity(*_ellipse_sides(p, q, count)), quantity(*_ellipse_sides(p, q, 2 * count))
    return (4.0 * fine - coarse) / 3.0


def _transverse(starts, ends):
    """(a_y, a_z) of the panels' curve: exp(1/2 - C_kk)."""
    return np.exp(0.5 - np.diag(SE.panel_stokes_constant(starts, ends)))


# --- circle and ellipse -----------------------------------------------------------------------------------


def test_circle_gives_its_radius_in_both_problems():
    """Capacity and both transverse radii of a circle are its radius; C has no off-diagonal part.

    The 256- and 512-gons alone are 6.3e-5 and 1.6e-5 low; the extrapolation leaves 3e-8 (bound 2e-6).
    """
    radius = 3.7
    assert _smooth(SE.panel_capacity, radius, radius) == pytest.approx(radius, rel=2e-6)
    np.testing.assert_allclose(_smooth(_transverse, radius, radius), [radius, radius], rtol=2e-6)
    C = SE.panel_stokes_constant(*_ellipse_sides(radius, radius, 128))
    assert abs(C[0, 1]) < 1e-12


@pytest.mark.parametrize("p, q", [(1.0, 0.3), (0.3, 1.0), (1.0, 0.05)])
def test_ellipse_capacity_is_mean_semi_axis(p, q):
    """(p + q) / 2 (extrapolated polygons: measured 3e-8, bound 2e-6)."""
    assert _smooth(SE.panel_capacity, p, q) == pytest.approx(0.5 * (p + q), rel=2e-6)
    assert SE.ellipse_equivalent_radii(p, q)[0] == 0.5 * (p + q)


@pytest.mark.parametrize("p, q", [(1.0, 0.3), (0.3, 1.0), (1.0, 0.05), (0.5, 0.45)])
def test_ellipse_transverse_radii_closed_form(p, q):
    """a = ((p + q) / 2) exp(1/2 - p / (p + q)) with p the semi-axis along the motion (extrapolated polygons
    agree to 3e-8, bound 5e-6); the form with p and q exchanged misses by e^(+-(p - q) / (p + q)) - 1."""
    numeric = _smooth(_transverse, p, q)
    _, a_y, a_z = SE.ellipse_equivalent_radii(p, q)
    np.testing.assert_allclose(numeric, [a_y, a_z], rtol=5e-6)
    mean = 0.5 * (p + q)
    exchanged = [mean * math.exp(0.5 - q / (p + q)), mean * math.exp(0.5 - p / (p + q))]
    mismatch = abs(math.exp((p - q) / (p + q)) - 1.0)  # exchanged / right for the y motion
    assert np.all(np.abs(np.asarray(exchanged) / numeric - 1.0) > 0.9 * mismatch / (1.0 + mismatch))


# --- rectangles: the capacity --------------------------------------------------------------------------------


def test_square_capacity():
    """Gamma(1/4)^2 s / (4 pi^(3/2)) = 0.5901703 s: the closed form to rounding, the BEM to BEM_RTOL."""
    side = 2.5
    assert SE.axial_equivalent_radius(side, side) == pytest.approx(SQUARE_CAPACITY * side, rel=1e-13)
    assert SQUARE_CAPACITY == pytest.approx(0.5901702995, rel=1e-9)
    assert SE.capacity(SE.rectangle_vertices(side, side)) == pytest.approx(SQUARE_CAPACITY * side, rel=BEM_RTOL)


@pytest.mark.parametrize("width, depth", [(1.0, 1.0), (0.3, 1.0), (12.0, 40.0), (2.0, 20.0), (1.0, 0.01)])
def test_rectangle_capacity_closed_form_matches_bem(width, depth):
    """The elliptic-integral closed form against the graded BEM (measured <= 4e-6 at these ratios)."""
    closed = SE.axial_equivalent_radius(width, depth)
    assert SE.capacity(SE.rectangle_vertices(width, depth)) == pytest.approx(closed, rel=BEM_RTOL)


def test_graded_bem_is_third_order():
    """log2 of successive differences of the raw capacity at n = 8, 16, 32, 64 on the square: 2.9-3.0
    (the reason for the (8 X(2n) - X(n)) / 7 extrapolation)."""
    values = [SE.panel_capacity(*SE.polygon_panels(SE.rectangle_vertices(1.0, 1.0), n)) for n in (8, 16, 32, 64)]
    steps = np.abs(np.diff(values))
    orders = np.log2(steps[:-1] / steps[1:])
    assert np.all((orders > 2.8) & (orders < 3.2)), orders


def test_flat_plate_capacity_limit():
    """A w x t rectangle tends to the segment's w / 4 as (w / 4) [1 + (eps / pi)(1 + ln(4 pi / eps))], eps = t / w
    (expansion of the closed form for m1 -> 0): the remainder is below (eps ln(4 pi / eps) / pi)^2 (measured
    0.17, 0.14, 0.11, 0.06 of it at eps = 0.1, 0.01, 0.001, 1e-6)."""
    width = 3.0
    assert SE.axial_equivalent_radius(width, 0.0) == 0.25 * width
    assert SE.axial_equivalent_radius(0.0, width) == 0.25 * width
    previous = math.inf
    for eps in (0.1, 0.01, 1e-3, 1e-6):
        exact = SE.axial_equivalent_radius(width, eps * width)
        expansion = 0.25 * width * (1.0 + eps / math.pi * (1.0 + math.log(4.0 * math.pi / eps)))
        assert abs(exact / expansion - 1.0) < (eps * math.log(4.0 * math.pi / eps) / math.pi) ** 2
        assert 0.25 * width < exact < previous  # decreasing to the segment's
        previous = exact


# --- rectangles: the transverse problem ---------------------------------------------------------------------


@pytest.mark.parametrize("width, depth", [(1.0, 1.0), (0.3, 1.0)])
def test_transverse_agrees_with_regularized_stokeslets(width, depth):
    """physics.stokes2d's regularized Stokeslets (blob h / 2, log_reference 1e3, error first order in h)
    at h and h / 2, extrapolated, against the BEM: measured 5e-5 (square), 1e-4 (0.3 x 1); bound 4e-4."""
    reference = 1e3
    estimates = []
    for h in (0.025, 0.0125):
        points, normals = O.box_walls((0.0, 0.0), width, depth, h)
        G = S.stokeslet_matrix(points, points, 0.5 * h, reference)
        U = S.rigid_velocity_map(points, np.zeros(points.shape[0], int), np.zeros((1, 2)))
        drag = np.diag(S.resistance_matrix(G, normals.reshape(-1), U))[:2]  # F / U (mu = 1)
        estimates.append(reference * np.exp(0.5 - 4.0 * np.pi / drag))  # U = F / (4 pi) [ln(rho / a) + 1/2]
    regularized = 2.0 * estimates[1] - estimates[0]
    bem = [SE.transverse_equivalent_radius(width, depth, d) for d in SE.DIRECTIONS]
    np.testing.assert_allclose(bem, regularized, rtol=4e-4)


def test_transverse_square_converges():
    """The extrapolated a_d at PANELS against n = 32 (itself within 1e-7): measured 9e-6."""
    square = SE.rectangle_vertices(1.0, 1.0)
    fine = np.exp(0.5 - np.diag(SE.stokes_constant(square, 32)))
    np.testing.assert_allclose([SE.transverse_equivalent_radius(1.0, 1.0, d) for d in SE.DIRECTIONS], fine,
                               rtol=BEM_RTOL)
    C = SE.stokes_constant(SE.rectangle_vertices(0.3, 1.0))
    assert abs(C[0, 1]) < 1e-10  # symmetric section: no coupling


def test_flat_plate_transverse_limit():
    """A w x t rectangle tends to the segment's exact radii, edgewise (w / 4) e^(-1/2), broadside (w / 4)
    e^(1/2), from above. Not derived here but observed (eps = t / w = 0.01, 0.001): the edgewise excess
    follows (2 eps / pi)(1 + ln(4 pi / eps)), twice the capacity's, to 0.3% (0.0520, 0.00663), the broadside
    one 0.54 eps; the bounds (10% of the law, 0.4-0.7 eps) guard that approach."""
    width = 2.0
    edgewise, broadside = 0.25 * width * math.exp(-0.5), 0.25 * width * math.exp(0.5)
    assert SE.transverse_equivalent_radius(width, 0.0, "width") == edgewise
    assert SE.transverse_equivalent_radius(width, 0.0, "depth") == broadside
    assert SE.transverse_equivalent_radius(0.0, width, "depth") == edgewise
    for eps in (0.01, 0.001):
        along = SE.transverse_equivalent_radius(width, eps * width, "width") / edgewise - 1.0
        across = SE.transverse_equivalent_radius(width, eps * width, "depth") / broadside - 1.0
        assert along == pytest.approx(2.0 * eps / math.pi * (1.0 + math.log(4.0 * math.pi / eps)), rel=0.1)
        assert 0.4 * eps < across < 0.7 * eps


def test_thin_section_moves_edgewise_more_easily():
    """Along its width a flat section has the smaller equivalent radius (less drag), across it the larger."""
    a_t, a_width, a_depth = SE.equivalent_radii(40.0, 12.0)
    assert a_width < a_t < a_depth


# --- invariances and the convenience function ----------------------------------------------------------------


@pytest.mark.parametrize("width, depth", [(12.0, 40.0), (2.0, 20.0), (20.0, 20.0)])
def test_symmetry_and_scale_invariance(width, depth):
    """a_width(W_y, W_z) = a_depth(W_z, W_y) (the same panels turned by 90 degrees) and
    a(lambda W_y, lambda W_z) = lambda a(W_y, W_z): both to rounding (measured 7e-15, bound 1e-11)."""
    a_t, a_w, a_d = SE.equivalent_radii(width, depth)
    b_t, b_w, b_d = SE.equivalent_radii(depth, width)
    np.testing.assert_allclose([b_t, b_w, b_d], [a_t, a_d, a_w], rtol=1e-11)
    for scale in (1e-3, 7.3):
        scaled = SE.equivalent_radii(scale * width, scale * depth)
        np.testing.assert_allclose(scaled, scale * np.array([a_t, a_w, a_d]), rtol=1e-11)


def test_circular_section_gives_radius_exactly():
    """shape="ellipse" with equal diameters: d / 2 three times, exactly."""
    diameter = 17.3
    assert SE.equivalent_radii(diameter, diameter, shape="ellipse") == (0.5 * diameter,) * 3


def test_refuses_bad_input():
    with pytest.raises(ValueError):
        SE.transverse_equivalent_radius(1.0, 1.0, "length")
    with pytest.raises(ValueError):
        SE.equivalent_radii(1.0, -1.0)
    with pytest.raises(ValueError):
        SE.equivalent_radii(0.0, 0.0)
    with pytest.raises(ValueError):
        SE.equivalent_radii(1.0, 1.0, shape="hexagon")
