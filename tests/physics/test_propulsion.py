"""Period averages of Eq 3.29-3.35 in closed form against time quadrature; drag and acoustics kernels."""

import numpy as np
import pytest

from afms_cli.physics import acoustics, drag, propulsion

TIME_SAMPLES = 4096  # trapezoid on a periodic integrand: exact to round-off for these harmonics


def _sampled(P, Q):
    t = np.arange(TIME_SAMPLES) / TIME_SAMPLES
    phase = np.exp(2j * np.pi * t)[:, None]
    xi_t, xi_X = np.imag(P[None, :] * phase), np.imag(Q[None, :] * phase)
    return xi_t, xi_X


def test_thrust_kernel_equals_time_average_also_for_large_slopes(rng):
    P = rng.normal(size=64) + 1j * rng.normal(size=64)
    Q = (rng.normal(size=64) + 1j * rng.normal(size=64)) * np.linspace(0.01, 3.0, 64)
    xi_t, xi_X = _sampled(P, Q)
    brute = np.mean(xi_t * xi_X / (1 + xi_X**2), axis=0)
    np.testing.assert_allclose(propulsion.mean_thrust_kernel(P, Q), brute, rtol=1e-10, atol=1e-14)


def test_thrust_kernel_reduces_to_bilinear_average_for_small_slopes(rng):
    P = rng.normal(size=8) + 1j * rng.normal(size=8)
    Q = 1e-6 * (rng.normal(size=8) + 1j * rng.normal(size=8))
    # with the next term of 1 / (1 + xi_X^2): <xi_t xi_X^3> = (3/4) |Q|^2 <xi_t xi_X> for harmonics (7e-12
    # here); what is left is O(|Q|^4) ~ 1e-22 and round-off (measured 7e-16)
    bilinear = 0.5 * np.real(P * np.conj(Q))
    np.testing.assert_allclose(propulsion.mean_thrust_kernel(P, Q), bilinear * (1 - 0.75 * np.abs(Q) ** 2), rtol=1e-13)


def test_fourth_order_average_equals_time_average(rng):
    P = rng.normal(size=16) + 1j * rng.normal(size=16)
    Q = rng.normal(size=16) + 1j * rng.normal(size=16)
    xi_t, xi_X = _sampled(P, Q)
    np.testing.assert_allclose(propulsion.mean_square_product(P, Q), np.mean(xi_t**2 * xi_X**2, axis=0), rtol=1e-10)
    np.testing.assert_allclose(propulsion.mean_square(P), np.mean(xi_t**2, axis=0), rtol=1e-10)


def test_travelling_wave_swims_headwards():
    """A wave travelling from head to tip gives positive (headward) thrust and positive V_cs (Eq 3.32)."""
    X = np.linspace(0, 1, 401)
    w = np.full_like(X, 1 / X.size)
    k = 2 * np.pi
    xi_hat = 0.01 * np.exp(-1j * k * X)  # xi = 0.01 sin(2 pi t - k X): travels towards X = 1
    P, Q = 2j * np.pi * xi_hat, -1j * k * xi_hat
    kernel = propulsion.mean_thrust_kernel(P, Q)
    assert propulsion.motility(kernel, w) > 0
    c_par, c_perp = drag.rft_drag_coefficients(0.02, 250e-6, np.full_like(X, 25e-6))
    assert propulsion.mean_thrust(kernel, c_par, c_perp, w, 250e-6, 1e6) > 0


def test_drag_coefficients_of_eq_3_20_3_21():
    mu, L, d = 0.02, 115e-6, 10e-6
    c_par, c_perp = drag.rft_drag_coefficients(mu, L, d)
    log = np.log(2 * L / d)
    corr = (1 - np.pi**2 / 12) / log
    # the same closed form evaluated alike (measured equal); abs=0, since pytest's default abs of 1e-12 is
    # 1e-11 of c_perp
    assert c_perp == pytest.approx(4 * np.pi * mu / (log - 0.5 + np.log(2) - corr), rel=1e-14, abs=0)
    assert c_par == pytest.approx(2 * np.pi * mu / (log - 1.5 + np.log(2) - corr), rel=1e-14, abs=0)
    assert 1.3 < c_perp / c_par < 2.0  # slender-body anisotropy, tends to 2 as L/d grows


def test_efficiency_is_zero_without_motion_and_positive_otherwise():
    assert propulsion.actuation_efficiency(np.array([0.0]), 1.0, np.array([0.0]))[0] == 0.0
    assert propulsion.actuation_efficiency(np.array([2.0]), 1.0, np.array([8.0]))[0] == pytest.approx(0.5)


def test_intensity_range_of_sec_3_2_gives_60_to_300_kPa():
    """Sec 3.2: 0.125-3 W/cm^2 in water-like tissue (rho0 c0 = 1.5e6) gives 60-300 kPa (Eq 3.1)."""
    p = acoustics.pressure_from_intensity(np.array([0.125e4, 3e4]), 1000.0, 1500.0)
    np.testing.assert_allclose(p, np.sqrt(2 * np.array([0.125e4, 3e4]) * 1000.0 * 1500.0), rtol=1e-14)  # Eq 3.1
    assert list(np.round(p / 10e3) * 10) == [60.0, 300.0]  # kPa: the thesis's figures, to the nearest 10 kPa


def test_head_and_particle_amplitudes_of_eq_3_2_3_3():
    # closed forms (abs=0: pytest's default abs of 1e-12 is 1e-4 of y0a and a third of A)
    y0a, theta0a = acoustics.head_amplitudes(0.419e-6, 0.00363, 60e3, 1.94e6)
    assert y0a == pytest.approx(0.419e-6 * 60e3 / 1.94e6, rel=1e-12, abs=0)
    assert theta0a == pytest.approx(0.00363 * 60e3 / 1.94e6, rel=1e-12, abs=0)
    A = acoustics.particle_displacement_amplitude(60e3, 1.94e6, 1000.0, 1500.0)
    assert A == pytest.approx(60e3 / (2 * np.pi * 1.94e6 * 1.5e6), rel=1e-12, abs=0)
