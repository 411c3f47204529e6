"""`afms beam1d`: the 1D flagellum of Chapter 3 (Sec 3.3-3.9, Appendix A), one case point at a time.

Scaling. The solver works in the dimensionless model of Eq 3.23-3.24: X = x / L, t~ = f t, xi = y / L,
H(X) = rho_s A_s f^2 / E, Z(X) = c_perp f / E, J(X) = I / L^4 and gamma = eta omega / E. The profiles H
and Z are built once at a reference frequency f_ref and scaled by (f / f_ref)^2 and f / f_ref for other
frequencies. A steady beat is xi = Im[xi_hat(X) e^{i 2 pi t~}]; its period averages are exact
(physics.propulsion). Dimensional results come back through Eq 3.30: v = L^2 f / (L int c_par dX +
6 pi mu R_H) int (c_par - c_perp) <xi_t xi_X / (1 + xi_X^2)> dX. A case given by its groups (S_p,
omega_ns, gamma, xi0a, theta0a, phi_h) is the uniform problem with J = 1, Z = S_p^4 / (2 pi),
H = omega_ns^2 / (4 pi^2) at f_ref = 1: it has a motility V_cs but no dimensional speed.

Three routes give xi_hat: `modal` (Galerkin on cantilever modes, Eq 3.40-3.46; the thesis's method),
`exact` (uniform closed form) and `cauchy_euler` (Appendix A, massless linear taper). The modal route
reports how converged it is in modes and quadrature and, for a uniform flagellum, its difference from
the exact route.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np

from afms_cli.models.beam1d.case import Beam1DCase
from afms_cli.schema.common import HeadCoefficients
from afms_cli.schema.presets import PRESET_FREQUENCY_RANGE, PRESET_PRESSURE_RANGE
from afms_cli.errors import SolverError
from afms_cli.physics import cantilever, cauchy_euler, galerkin, propulsion, taper, uniform
from afms_cli.physics.drag import reynolds_number, rft_drag_coefficients, sphere_drag_coefficient
from afms_cli.models.base import PointResult, ValidityWarning, acoustic_pressure, naming_the_case, plausibility_warnings
from afms_cli.models.beam1d.peaks import locate_peaks

#: Frequencies evaluated at once (bounds memory: chunk x quadrature points complex arrays).
FREQUENCY_CHUNK = 2048
#: Largest number of modes the automatic choice goes to.
MAX_AUTO_MODES = 120
#: Most modes a case may give (cases.models.MAX_MODES).
MAX_MODES = 200
#: Smallest number of modes the automatic choice starts from.
AUTO_MODES_START = 8
#: Quadrature points of the exact and Cauchy-Euler routes (smooth integrands; checked against 1.5x).
CLOSED_FORM_QUADRATURE = 400
#: Validity bounds (Sec 3.1, 3.4, 3.6 and 5.5 of the thesis; see the README).
SLOPE_BOUND = 0.25  # rad, largest slope amplitude for the linear (small-rotation) beam, Eq 3.6
SLENDERNESS_BOUND = 0.1  # d_s / L for RFT (Sec 3.6, Table 3-3)
REYNOLDS_BOUND = 0.1  # rho_0 v L / mu (Sec 5.5 calls 0.09 low)
UNSTEADY_BOUND = 1.0  # rho_0 omega (d/2)^2 / mu: quasi-steady Stokes drag needs it small


@dataclass(frozen=True)
class Drive:
    """Head motion as a function of frequency (Eq 3.2 or prescribed, Eq 3.18).

    Attributes
    ----------
    heave, pitch : float
        y0a (m) and theta0a (rad) if `per_frequency` is False; K_u p (m Hz) and K_theta p (rad Hz) if True.
    phase : float, rad
    per_frequency : bool
    """

    heave: float
    pitch: float
    phase: float
    per_frequency: bool

    def amplitudes(self, frequency: np.ndarray, length: float):
        """xi0a and theta_hat = theta0a e^{i phi_h} at each frequency; shapes like frequency."""
        scale = 1.0 / frequency if self.per_frequency else np.ones_like(frequency)
        return self.heave * scale / length, self.pitch * scale * np.exp(1j * self.phase)

    def dimensional(self, frequency: np.ndarray):
        """y0a (m) and theta0a (rad) at each frequency."""
        scale = 1.0 / frequency if self.per_frequency else np.ones_like(frequency)
        return self.heave * scale, self.pitch * scale


@dataclass(frozen=True)
class BeamProblem:
    """The dimensionless 1D problem on a quadrature grid, and what makes its results dimensional.

    Attributes
    ----------
    X, weights : ndarray, shape (n_x,)
        Gauss-Legendre nodes and weights on [0, 1].
    f_ref : float, Hz
    H_ref, Z_ref, J : ndarray, shape (n_x,)
        Eq 3.23 profiles at f_ref.
    H_root, Z_root, J_root : float
        The same at X = 0 (for S_p and omega_ns of Eq 3.47-3.48).
    uniform : bool
    taper : float
    length : float, m (1 for a case given by groups)
    c_par, c_perp : ndarray, shape (n_x,), Pa s, or None for groups
    axial_drag : float or None, N s / m
    drive : Drive
    loss_factor : float or None
        gamma, if held fixed.
    eta_over_E : float or None, s
        eta / E, if the material viscosity is given (gamma = 2 pi f eta / E).
    """

    X: np.ndarray
    weights: np.ndarray
    f_ref: float
    H_ref: np.ndarray
    Z_ref: np.ndarray
    J: np.ndarray
    H_root: float
    Z_root: float
    J_root: float
    uniform: bool
    taper: float
    length: float
    c_par: np.ndarray | None
    c_perp: np.ndarray | None
    axial_drag: float | None
    drive: Drive
    loss_factor: float | None
    eta_over_E: float | None

    @property
    def dimensional(self) -> bool:
        return self.c_par is not None

    def gamma(self, frequency: np.ndarray) -> np.ndarray:
        if self.loss_factor is not None:
            return np.full_like(frequency, self.loss_factor)
        return 2.0 * np.pi * frequency * self.eta_over_E


def reference_frequency(case: Beam1DCase) -> float:
    """f_ref: the case's frequency, or its band's start (1 for groups)."""
    if case.groups is not None:
        return 1.0
    actuation = case.actuation
    return actuation.frequency if actuation.frequency is not None else actuation.band.start


def build_problem(case: Beam1DCase, n_quadrature: int) -> BeamProblem:
    """The dimensionless problem of a validated case on n_quadrature Gauss-Legendre points."""
    X, weights = cantilever.gauss_legendre_unit(n_quadrature)
    if case.groups is not None:
        g = case.groups
        ones = np.ones_like(X)
        H, Z = g.omega_ns**2 / (4 * np.pi**2), g.Sp**4 / (2 * np.pi)
        drive = Drive(g.xi0a, g.theta0a, np.deg2rad(g.phi_h), per_frequency=False)
        return BeamProblem(X, weights, 1.0, H * ones, Z * ones, ones, H, Z, 1.0, True, 0.0, 1.0,
                           None, None, None, drive, g.gamma, None)
    flag, mat, fluid = case.flagellum, case.material, case.fluid
    f_ref = reference_frequency(case)
    L, d0 = flag.length, flag.root_diameter
    section_at = lambda x: d0 * taper.taper_profile(x, flag.taper, flag.taper_power)  # noqa: E731
    diameter = section_at(X)
    area, second_moment = taper.circular_section(diameter)
    c_par, c_perp = rft_drag_coefficients(fluid.viscosity, L, diameter)  # Eq 3.20-3.21
    area_root, second_moment_root = taper.circular_section(d0)
    c_perp_beam = c_perp  # normal drag in the beam equation (Eq 3.24)
    if case.drag.profile == "averaged":  # Appendix A: Z = (f/E) int c_perp dX in the beam equation only;
        c_perp_beam = np.full_like(X, c_perp @ weights)  # the thrust (Eq 3.30) keeps the local coefficients
    c_perp_root = float(c_perp_beam[0]) if case.drag.profile == "averaged" else float(
        rft_drag_coefficients(fluid.viscosity, L, d0)[1])
    E = mat.youngs_modulus
    H = mat.density * area * f_ref**2 / E  # Eq 3.23
    Z = c_perp_beam * f_ref / E
    J = second_moment / L**4
    head_drag = sphere_drag_coefficient(fluid.viscosity, case.head.radius)  # Eq 3.27
    axial_drag = propulsion.axial_drag_coefficient(c_par, weights, L, head_drag)
    motion = case.actuation.head_motion
    if isinstance(motion, HeadCoefficients):
        p = acoustic_pressure(case.actuation, case.fluid)
        drive = Drive(motion.K_u * p, motion.K_theta * p, np.deg2rad(motion.phi_h), per_frequency=True)  # Eq 3.2
    else:
        drive = Drive(motion.y0a, motion.theta0a, np.deg2rad(motion.phi_h), per_frequency=False)
    return BeamProblem(
        X, weights, f_ref, H, Z, J,
        H_root=float(mat.density * area_root * f_ref**2 / E), Z_root=float(c_perp_root * f_ref / E),
        J_root=float(second_moment_root / L**4), uniform=flag.taper == 0.0, taper=flag.taper, length=L,
        c_par=c_par, c_perp=c_perp, axial_drag=axial_drag, drive=drive,
        loss_factor=mat.loss_factor, eta_over_E=None if mat.viscosity is None else mat.viscosity / E,
    )


@dataclass(frozen=True)
class ModalBasis:
    """Cantilever modes on the quadrature grid and the integrals of Eq 3.40 for one problem."""

    r: np.ndarray
    Phi: np.ndarray
    dPhi: np.ndarray
    S1: np.ndarray
    S2: np.ndarray
    integrals: galerkin.GalerkinIntegrals | None

    @staticmethod
    def build(problem: BeamProblem, n_modes: int, full_system: bool = False) -> "ModalBasis":
        """Modes on the problem's grid; the Galerkin integrals if tapered, or if `full_system` is asked."""
        r = cantilever.clamped_free_roots(n_modes)
        Phi, dPhi, d2Phi = cantilever.mode_shapes(r, problem.X, max_derivative=2)
        S1, S2 = Phi @ problem.weights, Phi @ (problem.weights * problem.X)
        integrals = None
        if full_system or not problem.uniform:
            integrals = galerkin.galerkin_integrals(Phi, d2Phi, problem.X, problem.weights,
                                                    problem.H_ref, problem.Z_ref, problem.J)
        return ModalBasis(r, Phi, dPhi, S1, S2, integrals)


def beat(problem: BeamProblem, method: str, basis: ModalBasis | None, frequency: np.ndarray,
         X_eval: np.ndarray | None = None):
    """Complex profile xi_hat and slope amplitude at X_eval (default: quadrature nodes).

    Parameters
    ----------
    problem : BeamProblem
    method : {'modal', 'exact', 'cauchy_euler'}
    basis : ModalBasis or None (needed for 'modal')
    frequency : ndarray, shape (m,), Hz

    Returns
    -------
    xi_hat, dxi_hat : complex ndarray, shape (m, n_eval)
    """
    frequency = np.asarray(frequency, float)
    ratio = frequency / problem.f_ref
    gamma = problem.gamma(frequency)
    xi0a, theta_hat = problem.drive.amplitudes(frequency, problem.length)
    X = problem.X if X_eval is None else X_eval
    if method == "cauchy_euler":
        return cauchy_euler.profile(problem.Z_ref[0] * ratio, problem.J_root, gamma, problem.taper, xi0a, theta_hat, X)
    sperm4 = 2 * np.pi * problem.Z_root * ratio / problem.J_root  # S_p^4, Eq 3.47 (root section)
    resonance2 = 4 * np.pi**2 * problem.H_root * ratio**2 / problem.J_root  # omega_ns^2, Eq 3.48
    if method == "exact":
        return uniform.exact_profile(sperm4, resonance2, gamma, xi0a, theta_hat, X)
    if problem.uniform:
        a = uniform.modal_coefficients(sperm4, resonance2, gamma, xi0a, theta_hat, basis.r, basis.S1, basis.S2)
    else:
        a = galerkin.harmonic_coefficients(basis.integrals, ratio, gamma, xi0a, theta_hat)
    if X_eval is None:
        Phi, dPhi = basis.Phi, basis.dPhi
    else:
        Phi, dPhi = cantilever.mode_shapes(basis.r, X_eval, max_derivative=1)
    return uniform.modal_profile(a, xi0a, theta_hat, X, Phi, dPhi)


def response(problem: BeamProblem, method: str, basis: ModalBasis | None, frequency: np.ndarray) -> dict:
    """Period-averaged results at each frequency (Eq 3.30-3.35), computed in chunks.

    Returns
    -------
    dict of ndarray, shape (m,)
        'V_cs', 'max_slope', and for a dimensional case 'velocity' (m/s) and 'efficiency'.
    """
    frequency = np.atleast_1d(np.asarray(frequency, float))
    parts: dict[str, list[np.ndarray]] = {}
    for start in range(0, frequency.size, FREQUENCY_CHUNK):
        f = frequency[start : start + FREQUENCY_CHUNK]
        xi_hat, dxi_hat = beat(problem, method, basis, f)
        P, Q = 2j * np.pi * xi_hat, dxi_hat  # amplitudes of d xi/d t~ and d xi/d X
        kernel = propulsion.mean_thrust_kernel(P, Q)
        out = {"V_cs": propulsion.motility(kernel, problem.weights), "max_slope": np.abs(Q).max(axis=-1)}
        if problem.dimensional:
            thrust = propulsion.mean_thrust(kernel, problem.c_par, problem.c_perp, problem.weights, problem.length, f)
            power = propulsion.transverse_power(P, Q, problem.c_par, problem.c_perp, problem.weights,
                                                problem.length, f)
            out["velocity"] = thrust / problem.axial_drag  # Eq 3.29/3.30
            out["efficiency"] = propulsion.actuation_efficiency(thrust, problem.axial_drag, power)  # Eq 3.34
        for key, value in out.items():
            parts.setdefault(key, []).append(value)
    return {key: np.concatenate(value) for key, value in parts.items()}


def headline(problem: BeamProblem, values: dict) -> np.ndarray:
    """The quantity a case is judged by: the velocity, or V_cs for a case given by groups."""
    return values["velocity"] if problem.dimensional else values["V_cs"]


def relative_change(new: np.ndarray, old: np.ndarray) -> float:
    """max |new - old| / max |new|: how much a headline quantity changed (0 if new is all zero)."""
    scale = float(np.max(np.abs(new)))
    return float(np.max(np.abs(new - old)) / scale) if scale > 0 else 0.0


@dataclass(frozen=True)
class Resolution:
    """Modes and quadrature used, and how converged the headline quantity is in modes."""

    modes: int | None
    quadrature: int
    modal_change: float | None
    converged: bool


def _resonances_below(problem: BeamProblem, frequencies: np.ndarray) -> int:
    """Uniform-beam estimate of how many natural frequencies lie below the highest frequency (Eq 3.49)."""
    ratio = float(np.max(frequencies)) / problem.f_ref
    omega_ns = 2 * np.pi * np.sqrt(problem.H_root * ratio**2 / problem.J_root)
    return int(np.searchsorted((np.arange(1, 400) - 0.5) ** 2 * np.pi**2, omega_ns))


def choose_resolution(case: Beam1DCase, frequencies: np.ndarray, progress: Callable[[str], None]):
    """Pick modes (for rtol) and quadrature; returns (Resolution, problem, basis)."""
    numerics = case.numerics
    method = numerics.method
    if method != "modal":
        n_quad = CLOSED_FORM_QUADRATURE if numerics.quadrature == "auto" else numerics.quadrature
        return Resolution(None, n_quad, None, True), build_problem(case, n_quad), None

    def setup(n_modes: int):
        n_quad = cantilever.quadrature_points_for(n_modes) if numerics.quadrature == "auto" else numerics.quadrature
        problem = build_problem(case, n_quad)
        return problem, ModalBasis.build(problem, n_modes)

    if numerics.modes != "auto":
        problem, basis = setup(numerics.modes)
        return Resolution(numerics.modes, problem.X.size, None, True), problem, basis

    probe = build_problem(case, 64)
    n_modes = min(MAX_AUTO_MODES, max(AUTO_MODES_START, _resonances_below(probe, frequencies) + 4))
    problem, basis = setup(n_modes)
    current = headline(problem, response(problem, method, basis, frequencies))
    while True:
        n_next = min(MAX_AUTO_MODES, n_modes + max(4, n_modes // 4))
        problem_next, basis_next = setup(n_next)
        following = headline(problem_next, response(problem_next, method, basis_next, frequencies))
        change = relative_change(following, current)
        progress(f"modes {n_modes} -> {n_next}: relative change {change:.2e}")
        n_modes, problem, basis, current = n_next, problem_next, basis_next, following
        if change <= numerics.rtol or n_modes >= MAX_AUTO_MODES:
            return Resolution(n_modes, problem.X.size, change, change <= numerics.rtol), problem, basis


def natural_frequencies(problem: BeamProblem, basis: ModalBasis | None) -> np.ndarray:
    """Natural frequencies in Hz (Eq 3.49 for a uniform flagellum; Galerkin eigenvalues if tapered)."""
    if not problem.dimensional or problem.H_root == 0.0:
        return np.zeros(0)
    if problem.uniform or basis is None:
        n = 60 if basis is None else basis.r.size
        r = cantilever.clamped_free_roots(n)
        omega_ns_ref = 2 * np.pi * np.sqrt(problem.H_root / problem.J_root)  # Eq 3.48 at f_ref
        return problem.f_ref * r**2 / omega_ns_ref  # Eq 3.49: f / f_n = omega_ns / r_n^2
    return problem.f_ref * galerkin.natural_frequency_ratios(basis.integrals)


def _groups_at(problem: BeamProblem, frequency: float) -> dict:
    ratio = frequency / problem.f_ref
    return {
        "Sp": float(uniform.sperm_number(problem.Z_root * ratio, problem.J_root)),
        "omega_ns": float(uniform.resonance_index(problem.H_root * ratio**2, problem.J_root)),
        "gamma": float(problem.gamma(np.array([frequency]))[0]),
    }


def _scalars(problem: BeamProblem, method: str, basis, frequency: float, values: dict, i: int) -> dict:
    """Headline figures at one frequency (index i of `values`)."""
    out: dict = {"V_cs": float(values["V_cs"][i]), "V_cs_1e6": float(values["V_cs"][i] * 1e6)}
    out.update(_groups_at(problem, frequency))
    out["max_slope_rad"] = float(values["max_slope"][i])
    if problem.dimensional:
        velocity = float(values["velocity"][i])
        y0a, theta0a = problem.drive.dimensional(np.array([frequency]))
        xi_tip, _ = beat(problem, method, basis, np.array([frequency]), np.array([1.0]))
        out.update({
            "f_Hz": frequency,
            "v_um_s": velocity * 1e6,
            "c_bar": float(values["V_cs"][i] * problem.length * frequency / velocity) if velocity != 0 else None,
            "efficiency": float(values["efficiency"][i]),
            "y0a_m": float(y0a[0]),
            "theta0a_rad": float(theta0a[0]),
            "tip_amplitude_m": float(np.abs(xi_tip[0, 0]) * problem.length),
        })
    return out


def _profile_table(problem: BeamProblem, method: str, basis, frequency: float, case: Beam1DCase) -> dict:
    """Tail profile at instants of one period (Fig 3-31): rows (instant, x)."""
    X_out = np.linspace(0.0, 1.0, case.outputs.profile_points)
    xi_hat, _ = beat(problem, method, basis, np.array([frequency]), X_out)
    instants = np.arange(case.outputs.profile_instants) / case.outputs.profile_instants
    xi = np.imag(xi_hat[0][None, :] * np.exp(2j * np.pi * instants)[:, None])  # (instants, x)
    scale = problem.length if problem.dimensional else 1.0
    table = {
        "instant": np.repeat(np.arange(instants.size), X_out.size),
        "t_over_T": np.repeat(instants, X_out.size),
        "X": np.tile(X_out, instants.size),
    }
    if problem.dimensional:
        table["x_um"] = table["X"] * scale * 1e6
        table["y_um"] = xi.ravel() * scale * 1e6
    else:
        table["xi"] = xi.ravel()
    return table


def _validity(case: Beam1DCase, problem: BeamProblem, frequencies: np.ndarray, values: dict) -> list[ValidityWarning]:
    """Warnings for the bounds of the model crossed anywhere in the case's frequencies."""
    warnings = []
    max_slope = float(np.max(values["max_slope"]))
    if max_slope > SLOPE_BOUND:
        warnings.append(ValidityWarning(
            "linear_beam", f"slope amplitude {max_slope:.3g} rad exceeds {SLOPE_BOUND} rad: the "
            "small-rotation beam (Eq 3.6) and the linear velocity of Eq 3.29 are outside their validity"))
    if not problem.dimensional:
        return warnings
    flag, fluid = case.flagellum, case.fluid
    slenderness = flag.root_diameter / flag.length
    if slenderness > SLENDERNESS_BOUND * (1 + 1e-9):
        warnings.append(ValidityWarning(
            "rft_slenderness", f"d_s/L = {slenderness:.3g} exceeds {SLENDERNESS_BOUND}: RFT drag (Eq 3.20-3.21) "
            "assumes a slender flagellum (Sec 3.4, 3.6)"))
    reynolds = float(reynolds_number(fluid.density, np.max(np.abs(values["velocity"])), flag.length, fluid.viscosity))
    if reynolds > REYNOLDS_BOUND:
        warnings.append(ValidityWarning(
            "reynolds", f"swimming Reynolds number rho0 v L / mu = {reynolds:.3g} exceeds {REYNOLDS_BOUND}: "
            "RFT assumes Stokes flow"))
    f_high = float(np.max(frequencies))
    unsteady = fluid.density * 2 * np.pi * f_high * (flag.root_diameter / 2) ** 2 / fluid.viscosity
    if unsteady > UNSTEADY_BOUND:
        depth = np.sqrt(2 * fluid.viscosity / (fluid.density * 2 * np.pi * f_high))
        warnings.append(ValidityWarning(
            "unsteady_stokes", f"oscillatory Reynolds number rho0 omega (d/2)^2 / mu = {unsteady:.3g} at "
            f"{f_high:.4g} Hz exceeds {UNSTEADY_BOUND}: the viscous penetration depth ({depth * 1e6:.3g} um) is "
            "smaller than the flagellum radius, so RFT's quasi-steady drag is not exact at this frequency"))
    motion = case.actuation.head_motion
    if isinstance(motion, HeadCoefficients) and motion.preset is not None:
        p = acoustic_pressure(case.actuation, case.fluid)
        f_low_fit, f_high_fit = PRESET_FREQUENCY_RANGE
        outside_f = np.min(frequencies) < f_low_fit or f_high > f_high_fit
        if outside_f or not PRESET_PRESSURE_RANGE[0] <= p <= PRESET_PRESSURE_RANGE[1]:
            warnings.append(ValidityWarning(
                "head_coefficients", f"Table 3-1 coefficients ({motion.preset}) were fitted for p = 60-300 kPa "
                f"and f = 0.75-3.75 MHz; this case has p = {p:.4g} Pa, f = {np.min(frequencies):.4g}-{f_high:.4g} Hz"))
    return warnings


def _check_finite(values: dict) -> None:
    for key, array in values.items():
        if not np.all(np.isfinite(array)):
            raise SolverError(f"beam1d produced non-finite '{key}'")


def describe(case: Beam1DCase) -> str:
    """A one-line description of a case's parameters, for error messages."""
    if case.groups is not None:
        g = case.groups
        return f"S_p={g.Sp:g}, omega_ns={g.omega_ns:g}, gamma={g.gamma:g}, xi0a={g.xi0a:g}, theta0a={g.theta0a:g}"
    f, m = case.flagellum, case.material
    drive = case.actuation.frequency if case.actuation.frequency is not None else (
        f"{case.actuation.band.start:g}-{case.actuation.band.stop:g} Hz")
    return (f"L={f.length:g} m, d0={f.root_diameter:g} m, lambda={f.taper:g}, E={m.youngs_modulus:g} Pa, "
            f"rho_s={m.density:g} kg/m^3, f={drive}")


def solve_point(case: Beam1DCase, progress: Callable[[str], None] = lambda message: None) -> PointResult:
    """Solve one validated beam1d case (single frequency or band, optional transient).

    Returns
    -------
    PointResult
        summary: headline figures (see the README, "afms beam1d"); tables: 'profile' and, for a band,
        'response', 'peaks', 'natural_frequencies'; for a transient, 'transient'.

    Raises
    ------
    SolverError
        Naming the case's parameters, if a solve fails or gives non-finite values.
    """
    with naming_the_case("beam1d", describe(case), case):
        result = _solve_point(case, progress)
    result.warnings.extend(plausibility_warnings(case))
    return result


def _solve_point(case: Beam1DCase, progress: Callable[[str], None]) -> PointResult:
    band = None if case.groups is not None else case.actuation.band
    if band is not None:
        spacing = np.geomspace if band.spacing == "log" else np.linspace
        frequencies = spacing(band.start, band.stop, band.points)
    else:
        frequencies = np.array([reference_frequency(case)])
    method = case.numerics.method
    resolution, problem, basis = choose_resolution(case, frequencies, progress)
    values = response(problem, method, basis, frequencies)
    _check_finite(values)
    quantity = headline(problem, values)
    i_best = int(np.argmax(quantity)) if band is not None else 0
    tables: dict = {}
    summary: dict = {"method": method}

    natural = natural_frequencies(problem, basis)
    if band is not None:
        def evaluate(f):
            return headline(problem, response(problem, method, basis, f))

        peaks = locate_peaks(evaluate, frequencies, quantity, natural)
        best = max([(p.value, p.frequency) for p in peaks] + [(float(quantity[i_best]), float(frequencies[i_best]))])
        f_best = best[1]
        best_values = response(problem, method, basis, np.array([f_best]))
        summary.update(_scalars(problem, method, basis, f_best, best_values, 0))
        summary["peaks"] = [
            {"f_Hz": p.frequency, "v_um_s": p.value * 1e6, "fwhm_Hz": p.fwhm, "mode": p.mode} for p in peaks
        ]
        summary["v_max_um_s"] = best[0] * 1e6
        summary["f_at_max_Hz"] = f_best
        y0a, theta0a = problem.drive.dimensional(frequencies)
        ratio = frequencies / problem.f_ref
        tables["response"] = {
            "f_Hz": frequencies,
            "v_um_s": values["velocity"] * 1e6,
            "V_cs": values["V_cs"],
            "efficiency": values["efficiency"],
            "max_slope_rad": values["max_slope"],
            "y0a_m": y0a,
            "theta0a_rad": theta0a,
            "Sp": uniform.sperm_number(problem.Z_root * ratio, problem.J_root),
            "omega_ns": uniform.resonance_index(problem.H_root * ratio**2, problem.J_root),
            "gamma": problem.gamma(frequencies),
        }
        tables["peaks"] = {
            "f_Hz": np.array([p.frequency for p in peaks]),
            "v_um_s": np.array([p.value * 1e6 for p in peaks]),
            "fwhm_Hz": [p.fwhm for p in peaks],  # None (null) where a neighbour or the band edge comes first
            "mode": [p.mode for p in peaks],
        }
    else:
        f_best = float(frequencies[0])
        summary.update(_scalars(problem, method, basis, f_best, values, 0))
    if natural.size:
        tables["natural_frequencies"] = {"mode": np.arange(1, natural.size + 1), "f_Hz": natural}
        summary["natural_frequencies_Hz"] = [float(f) for f in natural if band is None or f <= band.stop * 1.5]

    summary["convergence"] = _convergence(case, resolution, problem, basis, f_best)
    tables["profile"] = _profile_table(problem, method, basis, f_best, case)
    if case.numerics.transient is not None:
        from afms_cli.models.beam1d.transient import integrate

        transient_summary, transient_table = integrate(problem, basis, case.numerics.transient, summary, progress)
        summary["transient"] = transient_summary
        tables["transient"] = transient_table
    warnings = _validity(case, problem, frequencies, values) + _convergence_warnings(case, summary["convergence"])
    if case.material is not None:  # a master-curve material outside its data (Sec 5.2)
        from afms_cli.schema.master_curve import master_warnings

        warnings += [ValidityWarning(bound, message) for bound, message in
                     master_warnings(case.material, case.actuation.frequency if case.actuation.band is None else None)]
    return PointResult(summary=summary, tables=tables, warnings=warnings)


def _convergence_warnings(case: Beam1DCase, report: dict) -> list[ValidityWarning]:
    """Warnings when the modal solution is not converged to numerics.rtol (modes, or against the exact route)."""
    rtol = case.numerics.rtol
    warnings = []
    if report["modes_converged"] is False:
        warnings.append(ValidityWarning(
            "modal_convergence", f"with {report['modes']} modes v still changes by {report['modal_rel_change']:.2e} "
            f"relative when modes are added, above numerics.rtol = {rtol:g}; give more modes"))
    if report.get("exact_rel_diff", 0.0) > 10 * rtol:
        warnings.append(ValidityWarning(
            "modal_vs_exact", f"the modal solution differs from the exact uniform solution by "
            f"{report['exact_rel_diff']:.2e} relative (above 10 x numerics.rtol); give more modes or method: exact"))
    return warnings


def _convergence(case: Beam1DCase, resolution: Resolution, problem: BeamProblem, basis, frequency: float) -> dict:
    """Convergence report at the headline frequency: modes, quadrature, and exact route if uniform."""
    f = np.array([frequency])
    method = case.numerics.method
    here = float(headline(problem, response(problem, method, basis, f))[0])
    finer_quad = build_problem(case, int(1.5 * resolution.quadrature))
    finer_basis = ModalBasis.build(finer_quad, basis.r.size) if basis is not None else None
    finer = float(headline(finer_quad, response(finer_quad, method, finer_basis, f))[0])
    modal_change, converged = resolution.modal_change, resolution.converged
    if method == "modal" and modal_change is None:  # modes given: measure the change with more modes here
        n = basis.r.size
        other = n + max(4, n // 4) if n + max(4, n // 4) <= MAX_MODES else n - max(4, n // 4)
        other_value = float(headline(problem, response(problem, method, ModalBasis.build(problem, other), f))[0])
        modal_change = abs(other_value - here) / abs(here) if here != 0 else 0.0
        converged = modal_change <= case.numerics.rtol
    report = {
        "modes": resolution.modes,
        "modes_converged": converged,
        "modal_rel_change": modal_change,
        "quadrature_points": resolution.quadrature,
        "quadrature_rel_change": abs(finer - here) / abs(finer) if finer != 0 else 0.0,
    }
    if method == "modal" and problem.uniform:
        exact = float(headline(problem, response(problem, "exact", None, f))[0])
        report["exact_rel_diff"] = abs(here - exact) / abs(exact) if exact != 0 else 0.0
    return report
