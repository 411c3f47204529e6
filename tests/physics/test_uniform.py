"""Uniform flagellum: the modal closed form (Eq 3.43-3.46) against Eq 3.44-3.46 as printed and the exact route."""

import numpy as np
import pytest

from afms_cli.physics import cantilever, propulsion, uniform

#: (S_p, omega_ns, gamma) covering massless, resonant, damped and stiff cases.
CASES = [(0.5, 0.0, 0.0), (2.0, 0.0, 0.0), (5.0, 298.0, 0.0), (5.62, 298.5, 0.0), (9.0, 1798.0, 0.01),
         (20.0, 0.0, 0.0), (2.0, 120.9, 0.001), (12.0, 801.9, 0.1)]


def _basis(n_modes):
    r = cantilever.clamped_free_roots(n_modes)
    X, w = cantilever.gauss_legendre_unit(cantilever.quadrature_points_for(n_modes))
    Phi, dPhi = cantilever.mode_shapes(r, X, max_derivative=1)
    return r, X, w, Phi, dPhi


def _motility(xi_hat, dxi_hat, w):
    return float(propulsion.motility(propulsion.mean_thrust_kernel(2j * np.pi * xi_hat, dxi_hat), w)[0])


def test_complex_form_equals_eq_3_44_to_3_46_as_printed():
    """q_n = Q1 sin(2 pi t - psi) - Q2 cos(2 pi t - psi) with psi the four-quadrant angle (NOTES.md)."""
    r, X, w, Phi, dPhi = _basis(20)
    S1, S2 = Phi @ w, Phi @ (w * X)
    xi0a, theta0a, phi = 1e-4, 2e-4, np.deg2rad(170.0)
    for Sp, wns, gamma in CASES:
        Sp4, w2 = Sp**4, wns**2
        a = uniform.modal_coefficients(Sp4, w2, gamma, xi0a, theta0a * np.exp(1j * phi), r, S1, S2)
        D = np.sqrt((r**4 - w2) ** 2 + (Sp4 + gamma * r**4) ** 2)
        Q1 = (w2 * xi0a * S1 + w2 * theta0a * S2 * np.cos(phi) + Sp4 * theta0a * S2 * np.sin(phi)) / D  # Eq 3.44
        Q2 = (Sp4 * xi0a * S1 - w2 * theta0a * S2 * np.sin(phi) + Sp4 * theta0a * S2 * np.cos(phi)) / D  # Eq 3.45
        psi = np.arctan2(Sp4 + gamma * r**4, r**4 - w2)  # Eq 3.46, four-quadrant
        t = np.linspace(0, 1, 7)[:, None]
        printed = Q1 * np.sin(2 * np.pi * t - psi) - Q2 * np.cos(2 * np.pi * t - psi)
        ours = np.imag(a * np.exp(2j * np.pi * t))
        np.testing.assert_allclose(ours, printed, atol=1e-12 * np.abs(printed).max())  # round-off (measured 1e-18)


@pytest.mark.parametrize("Sp, wns, gamma", CASES)
def test_modal_converges_to_exact_solution(Sp, wns, gamma):
    xi0a, theta_hat = 1e-4, 1e-4 * np.exp(1j * np.pi)
    errors, modes = [], (10, 20, 40, 60)
    for n in modes:
        r, X, w, Phi, dPhi = _basis(n)
        a = uniform.modal_coefficients(Sp**4, wns**2, gamma, xi0a, theta_hat, r, Phi @ w, Phi @ (w * X))
        modal = _motility(*uniform.modal_profile(a[None], np.array([xi0a]), np.array([theta_hat]), X, Phi, dPhi), w)
        exact = _motility(*uniform.exact_profile(np.array([Sp**4]), wns**2, gamma, xi0a, theta_hat, X), w)
        errors.append(abs(modal - exact) / abs(exact))
    # the truncation error falls as n^-5 to n^-6 once asymptotic (measured 4.9-6.1 from 40 to 80 modes): at
    # least third order from 20 modes on, down to a round-off floor far below 1e-10; at 60 modes it is inside
    # the modal route's 1e-4 target (7.9e-6 at worst, the resonant S_p = 9, omega_ns = 1798)
    for (n0, e0), (n1, e1) in zip(zip(modes[1:], errors[1:]), zip(modes[2:], errors[2:])):
        assert e1 < max(e0 * (n0 / n1) ** 3, 1e-10), (n1, errors)
    assert errors[-1] < 1e-4
    assert errors[-1] <= errors[0]


def test_exact_series_and_exponential_forms_agree_at_their_boundary():
    """The two closed forms of the exact route (|k| <= 2 and > 2) are the same function."""
    from afms_cli.physics.uniform import _exact_exponential, _exact_series

    X = np.linspace(0, 1, 51)
    for k in (0.5, 1.5, 2.0, 2.5):
        k4 = np.array([k**4 * np.exp(-0.3j)])
        a = _exact_series(k4, np.array([1e-4 + 0j]), np.array([-1e-4 + 0j]), X)
        b = _exact_exponential(k4, np.array([1e-4 + 0j]), np.array([-1e-4 + 0j]), X)
        # two closed forms of one function: round-off, growing with the cancellation of the series near |k| = 2
        # (measured 3e-14 relative)
        np.testing.assert_allclose(a[0], b[0], rtol=1e-9, atol=1e-16)
        np.testing.assert_allclose(a[1], b[1], rtol=1e-9, atol=1e-16)


def _tip_derivatives(dxi, X, width=0.02, degree=10):
    """Second and third derivatives of xi at X = 1, from the exact slope near the tip (polynomial fit)."""
    near = X >= 1 - width
    out = []
    for part in (dxi.real, dxi.imag):
        poly = np.polynomial.Polynomial.fit(X[near], part[near], degree)
        out.append((poly.deriv(1)(1.0), poly.deriv(2)(1.0)))
    return complex(out[0][0], out[1][0]), complex(out[0][1], out[1][1])


@pytest.mark.parametrize("Sp, wns, gamma", [(4.0, 50.0, 0.01), (1.0, 0.0, 0.0), (9.0, 1798.0, 0.0)])
def test_exact_profile_satisfies_boundary_conditions_and_equation(Sp, wns, gamma):
    """xi(0) = xi0a, xi'(0) = theta_hat, zero moment and shear at X = 1, and (1 + i gamma) xi'''' = k^4 xi."""
    X = np.linspace(0, 1, 4001)
    xi, dxi = (a[0] for a in uniform.exact_profile(np.array([Sp**4]), wns**2, gamma, 1e-4, 2e-4j, X))
    # round-off of the closed form (abs=0: pytest's default abs of 1e-12 is 1e-8 of these)
    assert xi[0] == pytest.approx(1e-4, rel=1e-10, abs=0)
    assert dxi[0] == pytest.approx(2e-4j, rel=1e-10, abs=0)
    k4 = (wns**2 - 1j * Sp**4) / (1 + 1j * gamma)
    k = abs(k4) ** 0.25
    second, third = _tip_derivatives(dxi, X)
    scale = np.abs(xi).max()
    assert abs(second) < 1e-6 * max(k, 1) ** 2 * scale
    assert abs(third) < 1e-5 * max(k, 1) ** 3 * scale
    # ODE residual by fourth differences on a grid with k h = 0.05 or finer: truncation ~ (k h)^2 / 6 <= 4.2e-4
    # (measured 3.8e-4), round-off ~ 16 eps / (k h)^4 ~ 6e-10
    Xc = np.linspace(0, 1, max(101, int(20 * k) + 1))
    xc = uniform.exact_profile(np.array([Sp**4]), wns**2, gamma, 1e-4, 2e-4j, Xc)[0][0]
    h = Xc[1] - Xc[0]
    d4 = (xc[4:] - 4 * xc[3:-1] + 6 * xc[2:-2] - 4 * xc[1:-3] + xc[:-4]) / h**4
    residual = np.abs(d4 - k4 * xc[2:-2]).max() / np.abs(k4 * xc).max()
    assert residual < 1e-3


def test_small_mass_tends_to_massless_hyperdiffusion():
    """omega_ns -> 0: V_cs converges to the massless solution as omega_ns^2 (Sec 3.7, Fig 3-21)."""
    X, w = cantilever.gauss_legendre_unit(400)
    values = {}
    for wns in (0.0, 0.5, 1.0, 2.0):
        values[wns] = _motility(*uniform.exact_profile(np.array([5.0**4]), wns**2, 0.0, 1e-4, -1e-4, X), w)
    d_half = abs(values[0.5] - values[0.0])
    d1 = abs(values[1.0] - values[0.0])
    d2 = abs(values[2.0] - values[0.0])
    # second-order convergence in omega_ns (the mass enters as omega_ns^2)
    assert d2 / d1 == pytest.approx(4.0, rel=0.05)
    assert d1 / d_half == pytest.approx(4.0, rel=0.05)


def test_massless_motility_rises_and_saturates():
    """Fig 3-21: the massless V_cs rises with S_p and saturates (xi0a = theta0a = 1e-4).

    Regression pin of our value, 0.01453 (units of 1e-6) at S_p = 20; the thesis reads 0.014 off its figure.
    """
    X, w = cantilever.gauss_legendre_unit(400)
    v = [_motility(*uniform.exact_profile(np.array([Sp**4]), 0.0, 0.0, 1e-4, -1e-4, X), w) * 1e6
         for Sp in (2.0, 5.0, 10.0, 20.0)]
    assert np.all(np.diff(v) > 0)
    assert v[-1] == pytest.approx(0.01453, rel=1e-3)  # the pin's 4 digits (<= 3.4e-4; 0.014531 here)
