"""Tapered flagellum: Galerkin (Eq 3.40-3.42) against Appendix A and against the uniform closed form."""

import copy

import numpy as np
import pytest

from afms_cli.physics import cantilever, cauchy_euler, galerkin, propulsion
from afms_cli.solvers import beam1d
from tests.conftest import validated


def test_cauchy_euler_roots_solve_eq_a5(rng):
    c = rng.normal(size=5) + 1j * rng.normal(size=5) * 100
    roots = cauchy_euler.characteristic_roots(c)
    residual = roots**4 + 2 * roots**3 - roots**2 - 2 * roots + c[:, None]
    assert np.max(np.abs(residual)) < 1e-9 * np.max(np.abs(c))


def test_cauchy_euler_profile_meets_boundary_conditions():
    X = np.array([0.0, 1.0 - 1e-6, 1.0])
    xi, dxi = cauchy_euler.profile(2e-3, np.pi * 0.1**4 / 64, 0.0, 0.9, 0.1, 0.02 - 0.01j, X)
    assert xi[0] == pytest.approx(0.1, rel=1e-10)
    assert dxi[0] == pytest.approx(0.02 - 0.01j, rel=1e-10)
    # free end: the slope stops changing (zero moment) -> d(slope)/dX ~ 0
    assert abs(dxi[2] - dxi[1]) / 1e-6 < 1e-3 * abs(dxi[0]) / 1e-2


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
    assert errors[-1] < 2e-4


def test_galerkin_of_a_uniform_flagellum_is_the_diagonal_closed_form(initial_case):
    """lambda = 0 through the full Galerkin system equals Eq 3.43-3.46 (a reduced vs full system)."""
    case = validated(initial_case)
    problem = beam1d.build_problem(case, 120)
    basis = beam1d.ModalBasis.build(problem, 16)
    full_basis = beam1d.ModalBasis.build(problem, 16, full_system=True)
    tapered_view = beam1d.BeamProblem(**{**problem.__dict__, "uniform": False})
    f = np.array([1.0e6, 1.94e6, 2.5e6])
    diagonal = beam1d.response(problem, "modal", basis, f)["velocity"]
    general = beam1d.response(tapered_view, "modal", full_basis, f)["velocity"]
    np.testing.assert_allclose(general, diagonal, rtol=1e-9)


def test_tapered_natural_frequencies_reduce_to_eq_3_49(initial_case):
    case = validated(initial_case)
    problem = beam1d.build_problem(case, 200)
    basis = beam1d.ModalBasis.build(problem, 30, full_system=True)
    from_eigen = problem.f_ref * galerkin.natural_frequency_ratios(basis.integrals)
    eq_3_49 = beam1d.natural_frequencies(problem, basis)
    np.testing.assert_allclose(from_eigen[:20], eq_3_49[:20], rtol=1e-10)


def test_solver_routes_agree_for_massless_linear_taper(sec39_case):
    """Fig 3-28's comparison done under Appendix A's own assumption (length-averaged drag)."""
    raw = copy.deepcopy(sec39_case)
    raw["material"].update(density="0 kg/m^3", loss_factor=0)
    raw["drag"] = {"profile": "averaged"}
    modal = beam1d.solve_point(validated({**raw, "numerics": {"modes": 60}})).summary["v_um_s"]
    closed = beam1d.solve_point(validated({**raw, "numerics": {"method": "cauchy_euler"}})).summary["v_um_s"]
    assert modal == pytest.approx(closed, rel=2e-4)


def test_modal_convergence_in_modes_for_a_taper(sec39_case):
    values = [beam1d.solve_point(validated({**sec39_case, "numerics": {"modes": n}})).summary["v_um_s"]
              for n in (8, 16, 32, 64)]
    changes = np.abs(np.diff(values)) / abs(values[-1])
    assert changes[-1] < 1e-4
    assert changes[-1] < changes[0]
