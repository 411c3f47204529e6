"""The dimensionless beam1d problem of a case: its drive, its profiles on a grid, its modal basis.

Owns the step from a validated `Beam1DCase` to arrays (scaling of Eq 3.23-3.24, stated in
afms_cli.models.beam1d.solve): `Drive` (the head motion against frequency, Eq 3.2 or prescribed),
`BeamProblem` (H, Z, J on Gauss-Legendre nodes at f_ref, the RFT coefficients and the axial drag that
make results dimensional), `build_problem`, `ModalBasis` (cantilever modes and the Galerkin integrals of
Eq 3.40) and `natural_frequencies` (Eq 3.49, or the Galerkin eigenvalues of a tapered flagellum).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from afms_cli.models.base import acoustic_pressure
from afms_cli.models.beam1d.case import Beam1DCase
from afms_cli.physics import cantilever, galerkin, propulsion, taper
from afms_cli.physics.drag import rft_drag_coefficients, sphere_drag_coefficient
from afms_cli.schema.common import HeadCoefficients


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
        """xi0a and theta_hat = theta0a e^{i phi_h} at each frequency.

        Parameters
        ----------
        frequency : ndarray, shape (m,), Hz
        length : float, m
            L, to make the heave dimensionless (1 for a case given by groups).

        Returns
        -------
        xi0a : ndarray, shape (m,)
        theta_hat : complex ndarray, shape (m,), rad
        """
        scale = 1.0 / frequency if self.per_frequency else np.ones_like(frequency)
        return self.heave * scale / length, self.pitch * scale * np.exp(1j * self.phase)

    def dimensional(self, frequency: np.ndarray):
        """y0a (m) and theta0a (rad) at each frequency.

        Parameters
        ----------
        frequency : ndarray, shape (m,), Hz

        Returns
        -------
        y0a : ndarray, shape (m,), m
        theta0a : ndarray, shape (m,), rad
        """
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
        """Whether the case is dimensional (given by its flagellum, not by its groups)."""
        return self.c_par is not None

    def gamma(self, frequency: np.ndarray) -> np.ndarray:
        """The loss factor gamma at each frequency (held fixed, or 2 pi f eta / E); shape like frequency."""
        if self.loss_factor is not None:
            return np.full_like(frequency, self.loss_factor)
        return 2.0 * np.pi * frequency * self.eta_over_E


def reference_frequency(case: Beam1DCase) -> float:
    """f_ref: the case's frequency, or its band's start (1 for groups).

    Parameters
    ----------
    case : Beam1DCase

    Returns
    -------
    float, Hz
    """
    if case.groups is not None:
        return 1.0
    actuation = case.actuation
    return actuation.frequency if actuation.frequency is not None else actuation.band.start


def build_problem(case: Beam1DCase, n_quadrature: int) -> BeamProblem:
    """The dimensionless problem of a validated case on n_quadrature Gauss-Legendre points.

    Parameters
    ----------
    case : Beam1DCase
        Validated; given by its groups or by its flagellum, material, fluid and actuation.
    n_quadrature : int
        Gauss-Legendre points on [0, 1].

    Returns
    -------
    BeamProblem
        Profiles of Eq 3.23 at f_ref (`reference_frequency`); RFT coefficients (Eq 3.20-3.21) and the
        axial drag (Eq 3.27) for a dimensional case.
    """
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
    """Cantilever modes on the quadrature grid and the integrals of Eq 3.40 for one problem.

    Attributes
    ----------
    r : ndarray, shape (n_modes,)
        Clamped-free roots r_n.
    Phi, dPhi : ndarray, shape (n_modes, n_x)
        Mode shapes and their slopes at the problem's nodes.
    S1, S2 : ndarray, shape (n_modes,)
        int Phi dX and int X Phi dX (the forcing of a uniform flagellum, Eq 3.44-3.46).
    integrals : galerkin.GalerkinIntegrals or None
        The Galerkin integrals of Eq 3.40 (tapered flagellum, or the full system asked for).
    """

    r: np.ndarray
    Phi: np.ndarray
    dPhi: np.ndarray
    S1: np.ndarray
    S2: np.ndarray
    integrals: galerkin.GalerkinIntegrals | None

    @staticmethod
    def build(problem: BeamProblem, n_modes: int, full_system: bool = False) -> "ModalBasis":
        """Modes on the problem's grid; the Galerkin integrals if tapered, or if `full_system` is asked.

        Parameters
        ----------
        problem : BeamProblem
        n_modes : int
        full_system : bool, optional
            Assemble the Galerkin integrals of a uniform flagellum too (the transient needs them).

        Returns
        -------
        ModalBasis
        """
        r = cantilever.clamped_free_roots(n_modes)
        Phi, dPhi, d2Phi = cantilever.mode_shapes(r, problem.X, max_derivative=2)
        S1, S2 = Phi @ problem.weights, Phi @ (problem.weights * problem.X)
        integrals = None
        if full_system or not problem.uniform:
            integrals = galerkin.galerkin_integrals(Phi, d2Phi, problem.X, problem.weights,
                                                    problem.H_ref, problem.Z_ref, problem.J)
        return ModalBasis(r, Phi, dPhi, S1, S2, integrals)


def natural_frequencies(problem: BeamProblem, basis: ModalBasis | None) -> np.ndarray:
    """Natural frequencies in Hz (Eq 3.49 for a uniform flagellum; Galerkin eigenvalues if tapered).

    Parameters
    ----------
    problem : BeamProblem
    basis : ModalBasis or None
        None for the closed-form routes (60 modes of Eq 3.49 are then given).

    Returns
    -------
    ndarray, shape (n,), Hz
        Empty for a case given by groups or a massless flagellum.
    """
    if not problem.dimensional or problem.H_root == 0.0:
        return np.zeros(0)
    if problem.uniform or basis is None:
        n = 60 if basis is None else basis.r.size
        r = cantilever.clamped_free_roots(n)
        omega_ns_ref = 2 * np.pi * np.sqrt(problem.H_root / problem.J_root)  # Eq 3.48 at f_ref
        return problem.f_ref * r**2 / omega_ns_ref  # Eq 3.49: f / f_n = omega_ns / r_n^2
    return problem.f_ref * galerkin.natural_frequency_ratios(basis.integrals)
