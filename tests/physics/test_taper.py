"""Tapered flagellum: Galerkin (Eq 3.40-3.42) against Appendix A and against the uniform closed form."""

import copy

import numpy as np
import pytest

from afms_cli.physics import cantilever, cauchy_euler, galerkin, propulsion
from afms_cli.models.beam1d import solve as beam1d
from afms_cli.models.beam1d.problem import BeamProblem, ModalBasis, build_problem, natural_frequencies
from afms_cli.models.beam1d.response import response
from tests.helpers import validated


def test_cauchy_euler_roots_solve_eq_a5(rng):
    c = rng.normal(size=5) + 1j * rng.normal(size=5) * 100
    roots = cauchy_euler.characteristic_roots(c)
    residual = roots**4 + 2 * roots**3 - roots**2 - 2 * roots + c[:, None]
    assert np.max(np.abs(residual)) < 1e-9 * np.max(np.abs(c))  # round-off of the quartic's roots (measured 5e-16)


@pytest.mark.parametrize("lam, gamma", [(0.3, 0.0), (0.9, 0.0), (0.99, 0.05)])
def test_cauchy_euler_solution_meets_equation_and_boundary_conditions(lam, gamma):
    """Eq A.3: the ODE in h and its four conditions, with exact derivatives of the power basis."""
    Z, J0, xi0a, theta = 2e-3, np.pi * 0.1**4 / 64, 0.1, 0.02 - 0.01j
    r, G, h_ref = cauchy_euler.solution(Z, J0, gamma, lam, xi0a, theta)

    def derivative(h, order):  # d^order/dh^order of sum G (h / h_ref)^r
        falling = np.prod([r - k for k in range(order)], axis=0) if order else np.ones_like(r)
        return np.sum(G * falling * (h / h_ref) ** r / h**order)

    h_tip = 1 - lam
    # round-off of the power basis (measured <= 6e-15; the tip conditions carry h_tip^-r's growth)
    assert derivative(1.0, 0) == pytest.approx(xi0a, rel=1e-12)
    assert derivative(1.0, 1) == pytest.approx(-theta / lam, rel=1e-12)
    scale = max(abs(derivative(h_tip, 0)), xi0a)
    assert abs(derivative(h_tip, 2)) * h_tip**2 < 1e-10 * scale  # zero moment at the tip
    assert abs(derivative(h_tip, 3)) * h_tip**3 < 1e-10 * scale  # zero shear at the tip
    for h in (0.95, 0.5 + lam / 2, h_tip + 0.01):  # J0 (1 + i gamma) lam^4 (h^4 xi_hh)_hh + i 2 pi Z xi = 0
        bending = h**4 * derivative(h, 4) + 8 * h**3 * derivative(h, 3) + 12 * h**2 * derivative(h, 2)
        residual = J0 * (1 + 1j * gamma) * lam**4 * bending + 2j * np.pi * Z * derivative(h, 0)
        assert abs(residual) < 1e-9 * abs(2j * np.pi * Z * derivative(h, 0))


def _galerkin_motility(lam, n_modes, Z=2e-3, J0=np.pi * 0.1**4 / 64, xi0a=0.1, theta=0.0 + 0j):
    r = cantilever.clamped_free_roots(n_modes)
    X, w = cantilever.gauss_legendre_unit(cantilever.quadrature_points_for(n_modes))
    Phi, dPhi, d2Phi = cantilever.mode_shapes(r, X, max_derivative=2)
    S = galerkin.galerkin_integrals(Phi, d2Phi, X, w, np.zeros_like(X), np.full_like(X, Z), J0 * (1 - lam * X) ** 4)
    a = galerkin.harmonic_coefficients(S, 1.0, 0.0, xi0a, theta)
    xi, dxi = xi0a + X * theta + a @ Phi, theta + a @ dPhi
    return float(propulsion.motility(propulsion.mean_thrust_kernel(2j * np.pi * xi, dxi), w)[0])


def _appendix_a_motility(lam, Z=2e-3, J0=np.pi * 0.1**4 / 64, xi0a=0.1, theta=0.0 + 0j):
    X, w = cantilever.gauss_legendre_unit(600)
    xi, dxi = cauchy_euler.profile(Z, J0, 0.0, lam, xi0a, theta, X)
    return float(propulsion.motility(propulsion.mean_thrust_kernel(2j * np.pi * xi, dxi), w))


@pytest.mark.parametrize("lam", [0.3, 0.9])
def test_galerkin_converges_to_appendix_a_with_modes(lam):
    exact = _appendix_a_motility(lam)
    errors = [abs(_galerkin_motility(lam, n) - exact) / abs(exact) for n in (8, 16, 32, 64)]
    assert all(b < a for a, b in zip(errors, errors[1:]))
    assert errors[-1] < 1e-6  # measured 5e-9 (lambda 0.3) and 9e-8 (lambda 0.9)


def test_galerkin_of_a_uniform_flagellum_is_the_diagonal_closed_form(initial_case):
    """lambda = 0 through the full Galerkin system equals Eq 3.43-3.46 (a reduced vs full system)."""
    case = validated(initial_case)
    problem = build_problem(case, 120)
    basis = ModalBasis.build(problem, 16)
    full_basis = ModalBasis.build(problem, 16, full_system=True)
    tapered_view = BeamProblem(**{**problem.__dict__, "uniform": False})
    f = np.array([1.0e6, 1.94e6, 2.5e6])
    diagonal = response(problem, "modal", basis, f)["velocity"]
    general = response(tapered_view, "modal", full_basis, f)["velocity"]
    np.testing.assert_allclose(general, diagonal, rtol=1e-9)  # one system, two assemblies: round-off (measured 2e-14)


def _shooting_natural_frequencies(H, J, guesses):
    """Natural frequencies of (J xi'')'' = 4 pi^2 f^2 H xi, clamped-free, by shooting (independent of modes).

    H, J : callables of X (dimensionless at f = 1); guesses : approximate f (dimensionless).
    """
    from scipy.integrate import solve_ivp
    from scipy.optimize import brentq

    def tip_determinant(f):
        def rhs(X, y):  # y = (xi, xi', M = J xi'', M')
            return [y[1], y[2] / J(X), y[3], 4 * np.pi**2 * f**2 * H(X) * y[0]]

        ends = [solve_ivp(rhs, (0, 1), start, rtol=1e-12, atol=1e-14).y[:, -1] for start in ([0, 0, 1, 0], [0, 0, 0, 1])]
        return ends[0][2] * ends[1][3] - ends[0][3] * ends[1][2]

    return [brentq(tip_determinant, g * 0.97, g * 1.03, xtol=1e-13 * g) for g in guesses]


def test_tapered_natural_frequencies_match_shooting(sec39_case):
    """Galerkin eigenvalues of a tapered beam (Eq 3.49's generalisation) against an ODE shooting solution."""
    case = validated({**sec39_case, "flagellum": {**sec39_case["flagellum"], "taper": 0.6, "taper_power": 2}})
    problem = build_problem(case, 240)
    basis = ModalBasis.build(problem, 40)
    galerkin_f = galerkin.natural_frequency_ratios(basis.integrals)[:4]
    d0, L, lam = 25e-6, 180e-6, 0.6
    rho, E = 1200.0, 10e6
    h = lambda X: 1 - lam * X**2  # noqa: E731
    H = lambda X: rho * np.pi * (d0 * h(X)) ** 2 / 4 * problem.f_ref**2 / E  # noqa: E731  (Eq 3.23 at f_ref)
    J = lambda X: np.pi * (d0 * h(X)) ** 4 / 64 / L**4  # noqa: E731
    shooting = _shooting_natural_frequencies(H, J, galerkin_f)
    np.testing.assert_allclose(galerkin_f, shooting, rtol=1e-6)


def test_tapered_natural_frequencies_reduce_to_eq_3_49(initial_case):
    case = validated(initial_case)
    problem = build_problem(case, 200)
    basis = ModalBasis.build(problem, 30, full_system=True)
    from_eigen = problem.f_ref * galerkin.natural_frequency_ratios(basis.integrals)
    eq_3_49 = natural_frequencies(problem, basis)
    # a backward-stable symmetric eigensolver errs by ~n eps lambda_max in each eigenvalue, so f_n = sqrt(lambda_n)
    # is good to n eps lambda_max / (2 lambda_n): 2e-8 for f_1, below 1e-12 from mode 12 on (measured 3-7e-12
    # for f_2 across OpenBLAS's kernels, 0.3-0.9 of eps lambda_max / (2 lambda_n))
    lam = from_eigen**2
    bound = lam.size * np.finfo(float).eps * lam.max() / (2 * lam[:20])
    assert np.all(np.abs(from_eigen[:20] / eq_3_49[:20] - 1) < bound)


def test_solver_routes_agree_for_massless_linear_taper(sec39_case):
    """Fig 3-28's comparison done under Appendix A's own assumption (length-averaged drag)."""
    raw = copy.deepcopy(sec39_case)
    raw["material"].update(density="0 kg/m^3", loss_factor=0)
    raw["drag"] = {"profile": "averaged"}
    modal = beam1d.solve_point(validated({**raw, "numerics": {"modes": 100}})).summary["v_um_s"]
    closed = beam1d.solve_point(validated({**raw, "numerics": {"method": "cauchy_euler"}})).summary["v_um_s"]
    # the 100-mode truncation error, 6e-8: what 1.3e-6 at 60 modes gives at the n^-6 convergence of these modes
    assert modal == pytest.approx(closed, rel=2e-7)


def test_modal_convergence_in_modes_for_a_taper(sec39_case):
    values = [beam1d.solve_point(validated({**sec39_case, "numerics": {"modes": n}})).summary["v_um_s"]
              for n in (8, 16, 32, 64)]
    changes = np.abs(np.diff(values)) / abs(values[-1])
    assert changes[-1] < 1e-4
    assert changes[-1] < changes[0]
