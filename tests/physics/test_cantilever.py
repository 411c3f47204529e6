"""Cantilever modes (Eq 3.37-3.39) against closed forms and a high-precision evaluation of the printed form."""

import mpmath
import numpy as np
import pytest

from afms_cli.physics import cantilever

#: Published clamped-free eigenvalues (any vibration text), to the digits given.
PUBLISHED_ROOTS = [1.8751, 4.6941, 7.8548, 10.9955, 14.1372]


def test_first_roots_match_published_values():
    r = cantilever.clamped_free_roots(5)
    # the published values are rounded to 4 decimals: half a unit, 5e-5 (7.8548 is 4.3e-5 from 7.85475744)
    np.testing.assert_allclose(r, PUBLISHED_ROOTS, atol=5e-5)


def test_roots_solve_characteristic_equation_in_high_precision():
    mpmath.mp.dps = 50
    for n, r in enumerate(cantilever.clamped_free_roots(60), start=1):
        exact = mpmath.findroot(lambda x: mpmath.cos(x) + 1 / mpmath.cosh(x), (n - 0.5) * mpmath.pi)
        assert abs(r - float(exact)) < 1e-12 * r  # a double root: ~eps r (measured <= 3e-15 r)


def test_modes_are_orthonormal_to_1e10_up_to_60():
    r = cantilever.clamped_free_roots(60)
    X, w = cantilever.gauss_legendre_unit(cantilever.quadrature_points_for(60))
    (Phi,) = cantilever.mode_shapes(r, X, max_derivative=0)
    gram = (Phi * w) @ Phi.T
    # Gauss quadrature is exact for these products: round-off of ~250-term sums (measured 3e-14)
    assert np.max(np.abs(gram - np.eye(60))) < 1e-10


def test_stable_modes_equal_printed_form_evaluated_in_high_precision():
    """Eq 3.37 as printed, in 120-digit arithmetic (cosh(r_60) ~ 1e81), against our stable double form."""
    mpmath.mp.dps = 120
    r = cantilever.clamped_free_roots(60)
    X = np.linspace(0, 1, 41)
    Phi, dPhi = cantilever.mode_shapes(r, X, max_derivative=1)
    for n in (1, 13, 30, 60):
        rn = mpmath.mpf(float(r[n - 1]))  # the same r_n: the comparison is of the mode formula
        sigma = (mpmath.sin(rn) - mpmath.sinh(rn)) / (mpmath.cosh(rn) + mpmath.cos(rn))
        for j, x in enumerate(X):
            x = mpmath.mpf(float(x))
            exact = mpmath.cosh(rn * x) - mpmath.cos(rn * x) + sigma * (mpmath.sinh(rn * x) - mpmath.sin(rn * x))
            assert abs(Phi[n - 1, j] - float(exact)) < 1e-10  # round-off of the stable form (measured 2e-14)


def test_printed_form_in_double_precision_fails_beyond_mode_13():
    """Regression test for the hazard of NOTES.md: the printed Eq 3.37 loses all digits for n >= 13."""
    r = cantilever.clamped_free_roots(20)
    X = np.linspace(0, 1, 201)
    stable = cantilever.mode_shapes(r, X, max_derivative=0)[0]
    rc, Xr = r[:, None], X[None, :]
    sigma = (np.sin(rc) - np.sinh(rc)) / (np.cosh(rc) + np.cos(rc))
    printed = np.cosh(rc * Xr) - np.cos(rc * Xr) + sigma * (np.sinh(rc * Xr) - np.sin(rc * Xr))
    error = np.max(np.abs(printed - stable), axis=1)
    # the printed form cancels terms of size cosh(r_n): each of them rounds to within a few ulps, so its error
    # is a few eps cosh(r_n) (measured <= 1.8), which reaches O(1) near mode 13 (eps cosh(r_13) ~ 12)
    assert np.all(error[:12] < 8 * np.finfo(float).eps * np.cosh(r[:12]))
    assert error[19] > 1e-2


def test_boundary_conditions_of_a_cantilever():
    r = cantilever.clamped_free_roots(60)
    ends = np.array([0.0, 1.0])
    Phi, dPhi, d2Phi, d3Phi = cantilever.mode_shapes(r, ends, max_derivative=3)
    # round-off (measured 1e-16 and 3e-14, the tip's derivatives carrying the rounding of r_n)
    assert np.max(np.abs(Phi[:, 0])) < 1e-12
    assert np.max(np.abs(dPhi[:, 0]) / r) < 1e-12
    assert np.max(np.abs(d2Phi[:, 1]) / r**2) < 1e-10
    assert np.max(np.abs(d3Phi[:, 1]) / r**3) < 1e-10


def test_mode_integral_has_closed_form_two_sigma_over_r():
    """S_n1 = int Phi_n dX = 2 sigma_n / r_n (integrating Eq 3.37)."""
    r = cantilever.clamped_free_roots(60)
    X, w = cantilever.gauss_legendre_unit(cantilever.quadrature_points_for(60))
    (Phi,) = cantilever.mode_shapes(r, X, max_derivative=0)
    # a 280-point sum with cancellation: at worst n eps sum|Phi w| = 280 eps 0.9 = 5.6e-14, below the bound's
    # 1e-14 + 1e-11 |S_n| >= 1.2e-13 (|S_n| >= 0.0107; measured 2e-14)
    np.testing.assert_allclose(Phi @ w, 2 * cantilever.mode_sigma(r) / r, rtol=1e-11, atol=1e-14)


@pytest.mark.parametrize("n", [1, 5, 40])
def test_stiffness_integral_is_r4(n):
    """int Phi_j'' Phi_n'' = r_n^4 delta_jn: the uniform S_J of Eq 3.40."""
    r = cantilever.clamped_free_roots(50)
    X, w = cantilever.gauss_legendre_unit(cantilever.quadrature_points_for(50))
    d2 = cantilever.mode_shapes(r, X, max_derivative=2)[2]
    row = (d2[n - 1] * w) @ d2.T
    expected = np.zeros(50)
    expected[n - 1] = r[n - 1] ** 4
    # a 240-point sum of terms ~ r_j^2 r_n^2: at worst n eps (r_50 / r_1)^2 = 240 eps 6.9e3 = 3.7e-10 after
    # dividing by r_n^4 (measured 1e-10)
    np.testing.assert_allclose(row / r[n - 1] ** 4, expected / r[n - 1] ** 4, atol=1e-9)
