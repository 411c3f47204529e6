"""drag model sbt3d: the bar-joint swimmer's drag from nonlocal 3D slender-body hydrodynamics.

At every state, physics.sbt3d's Galerkin mobility M of the swimmer (a regularized Stokeslet line on the
bars' centreline with the section's equivalent radii, a sphere head by Faxen's laws, optionally a no-slip
wall below the swimming plane) is inverted to the bodies' resistance R (force and torque of the head and
of each bar against each one's rigid motion), and with J(q) of models.bar2d.hydrodynamics.body_map the
overdamped balance of physics.bar_joint becomes

    (J^T R J + C_el) q_dot = -K_el q + (F_x, F_y, tau, 0, ...).

The fluid is 3D and unbounded (or bounded by the wall only): no depth factor, no box. The head force
acts at the head centre, or at the driven end without a head.

interaction local drops every interaction between bodies: each bar keeps RFT's drag (Eq 3.20/3.21 with
the section's equivalent diameters 2 a_t along and 2 a_n across it; for a circle, exactly the thesis's
RFT) and the head Stokes' (Eq 4.40). It is the local limit the nonlocal model is checked against.

Units: the solver's (Appendix C, models.bar2d.model): lengths / l, time x f, forces / (l^2 f mu). A 3D
drag over mu has the unit of a length, so physics.sbt3d's matrices in lengths / l are in solver units.

Cost: one mobility matrix of (3 + 3N) unknowns (5N + 6 with a wall) from N m quadrature points, one
Cholesky and one triangular solve with J's N + 2 columns (J^T R J as a Gram matrix); a state the
integrator asks for twice (its Jacobian at the last right-hand side) reuses the factor.

This module owns `SBT3DSpec` (the case's sbt3d drag in solver units), `sbt3d_spec` and `SBT3D` (one
integration's last R and counters).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np

from afms_cli.errors import SolverError
from afms_cli.models.bar2d.hydrodynamics import body_map, net_fluid_force
from afms_cli.physics import bar_joint, crft, sbt3d, sections
from afms_cli.physics.drag import rft_drag_coefficients


@dataclass(frozen=True)
class SBT3DSpec:
    """The sbt3d drag in solver units (lengths / l).

    Attributes
    ----------
    radii : ndarray, shape (N, 3)
        Each bar's equivalent radii (a_t, a_n, a_z): along, across in the plane, across out of it.
    blobs : ndarray, shape (N,)
        eps of each bar (physics.sbt3d.blob_size).
    local : ndarray, shape (3, N)
        lambda_t, lambda_n, lambda_z of each bar.
    quadrature : int
        Gauss points per bar.
    head_radius : float
        R_H / l (0: headless).
    height : float or None
        The swimming plane's height above a no-slip wall / l; None: unbounded.
    interaction : {'nonlocal', 'local'}
    c_par, c_perp : ndarray, shape (N,)
        The local limit's RFT drag per length / mu (equivalent diameters).
    points_per_blob : float
    length_unit : float
        l, m (for messages).
    """

    radii: np.ndarray
    blobs: np.ndarray
    local: np.ndarray
    quadrature: int
    head_radius: float
    height: float | None
    interaction: str
    c_par: np.ndarray
    c_perp: np.ndarray
    points_per_blob: float
    length_unit: float = 1.0


def equivalent_radii(case, widths: np.ndarray) -> np.ndarray:
    """Each bar's (a_t, a_n, a_z), m, shape (N, 3): d/2 for a circle, physics.sections for a rectangle
    (memoised there, so a uniform flagellum solves its section once)."""
    flagellum = case.flagellum
    if flagellum.section == "circular":
        return np.repeat(0.5 * widths[:, None], 3, axis=1)
    return np.array([sections.equivalent_radii(float(width), flagellum.depth) for width in widths])


#: Slack below an integer before quadrature_points rounds up (its ratio comes from exp and log).
CEILING_SLACK = 1e-9


def quadrature_points(blobs: np.ndarray, half_length: float, points_per_blob: float) -> int:
    """Gauss points per bar: at least 2, and the bar 2l over the smallest blob times points_per_blob."""
    return max(2, math.ceil(points_per_blob * 2.0 * half_length / float(np.min(blobs)) - CEILING_SLACK))


@dataclass(frozen=True)
class LineResolution:
    """What the line of a case needs, in m: the bars' widths W_y,i, equivalent radii (N, 3), blobs, and the
    Gauss points per bar. models.bar2d.case checks it; sbt3d_spec builds the solver's spec from it."""

    widths: np.ndarray
    radii: np.ndarray
    blobs: np.ndarray
    quadrature: int


def line_resolution(case) -> LineResolution:
    """The line's resolution for a case (its bars' proximal widths, Eq 4.39, as every bar2d model)."""
    flagellum, bars = case.flagellum, case.numerics.bars
    widths = crft.bar_widths(flagellum.width, flagellum.taper, flagellum.taper_power, bars)
    radii = equivalent_radii(case, np.asarray(widths, float))
    blobs = sbt3d.blob_size(radii[:, 0], radii[:, 1], radii[:, 2])
    half_length = flagellum.length / (2 * bars)
    return LineResolution(np.asarray(widths, float), radii, blobs,
                          quadrature_points(blobs, half_length, case.drag.points_per_blob))


def sbt3d_spec(case, length_unit: float) -> SBT3DSpec:
    """The case's sbt3d drag in solver units (length_unit = l, m), from its line_resolution."""
    drag, flagellum = case.drag, case.flagellum
    l = length_unit
    line = line_resolution(case)
    radii, blobs = line.radii / l, line.blobs / l
    local = np.array(sbt3d.local_coefficients(blobs, radii[:, 0], radii[:, 1], radii[:, 2]))
    mu = case.fluid.viscosity
    c_par, _ = rft_drag_coefficients(mu, flagellum.length, 2.0 * line.radii[:, 0])  # Eq 3.21, d = 2 a_t
    _, c_perp = rft_drag_coefficients(mu, flagellum.length, 2.0 * line.radii[:, 1])  # Eq 3.20, d = 2 a_n
    return SBT3DSpec(
        radii=radii, blobs=blobs, local=local, quadrature=line.quadrature,
        head_radius=case.head.radius / l,
        height=None if drag.wall_distance is None else drag.wall_distance / l,
        interaction=drag.interaction, c_par=np.asarray(c_par) / mu, c_perp=np.asarray(c_perp) / mu,
        points_per_blob=drag.points_per_blob, length_unit=l)


def sbt3d_summary(case, spec: SBT3DSpec) -> dict:
    """The summary's 'hydrodynamics' of an sbt3d run: method, resolution, wall distance, equivalent radii."""
    um = spec.length_unit * 1e6
    nonlocal_ = spec.interaction == "nonlocal"
    method = ("regularized Stokeslet line (Cortez et al. 2005) with a local term (second kind), Galerkin on the bars; "
              "sphere head by Faxen's laws" + ("; Blake's wall images" if spec.height is not None else "")
              if nonlocal_ else "local: RFT (Eq 3.20/3.21) with the equivalent diameters, Stokes' sphere; no interaction")
    return {
        "method": method,
        "interaction": spec.interaction,
        "resolution": {"bars": int(spec.radii.shape[0]), "gauss_points_per_bar": spec.quadrature,
                       "points_per_blob": spec.points_per_blob,
                       "blob_um": [float(spec.blobs.min() * um), float(spec.blobs.max() * um)],
                       "local_split": sbt3d.LOCAL_SPLIT},
        "equivalent_radii_um": {"root": [float(a * um) for a in spec.radii[0]],
                                "tip": [float(a * um) for a in spec.radii[-1]], "order": "a_t, a_n, a_z"},
        "wall_distance_um": None if spec.height is None else float(spec.height * um),
    }


@dataclass
class Counters:
    """Work of one integration: resistance evaluations and reuses, seconds in the mobility and the solve."""

    resistances: int = 0
    reused: int = 0
    seconds: dict = field(default_factory=lambda: {"matrix": 0.0, "solve": 0.0})


class SBT3D:
    """One integration's 3D slender-body drag: the last R and the counters.

    Parameters
    ----------
    spec : SBT3DSpec
    bars : int
    """

    def __init__(self, spec: SBT3DSpec, bars: int):
        self.spec, self.bars = spec, bars
        self.lever = bar_joint.lever_matrix(bars, 1.0, spec.head_radius)
        self.counters = Counters()
        self._last: tuple | None = None
        self._workspace: dict = {}  # physics.sbt3d's work arrays, reused from state to state

    @property
    def unknowns(self) -> int:
        """The mobility matrix's size."""
        bodies = self.bars + (1 if self.spec.head_radius > 0 else 0)
        extra = (2 * self.bars + (3 if self.spec.head_radius > 0 else 0)) if self.spec.height is not None else 0
        return 3 * bodies + extra

    def body_map(self, q: np.ndarray) -> np.ndarray:
        """J: q_dot -> the bodies' rigid motions, shape (3B, N+2) (models.bar2d.hydrodynamics.body_map)."""
        return body_map(q, self.lever, self.spec.head_radius > 0)

    def geometry(self, q: np.ndarray):
        """Bar midpoints and tangents in 3D (z the height above the wall, 0 unbounded), shapes (N, 3)."""
        tangent, _ = bar_joint.frames(q[2:])
        mids = q[:2] + self.lever @ tangent
        z = self.spec.height if self.spec.height is not None else 0.0
        centres = np.column_stack([mids, np.full(self.bars, z)])
        return centres, np.column_stack([tangent, np.zeros(self.bars)])

    def mobility(self, q: np.ndarray) -> np.ndarray:
        """physics.sbt3d's mobility of state q (or its local limit), solver units."""
        s = self.spec
        centres, tangents = self.geometry(q)
        if s.interaction == "local":
            return sbt3d.local_mobility(tangents, 1.0, s.c_par, s.c_perp, s.head_radius)
        head = None
        if s.head_radius > 0:
            head = np.array([q[0], q[1], s.height if s.height is not None else 0.0])
        return sbt3d.mobility_matrix(centres, tangents, 1.0, s.blobs, tuple(s.local), s.quadrature,
                                     head_centre=head, head_radius=s.head_radius, wall=s.height is not None,
                                     workspace=self._workspace)

    def factor(self, q: np.ndarray) -> np.ndarray:
        """The in-plane mobility's Cholesky factor at state q (physics.sbt3d.in_plane_factor), kept for reuse."""
        last = self._last
        if last is not None and np.array_equal(last[0], q):
            self.counters.reused += 1
            return last[1]
        started = time.perf_counter()
        M = self.mobility(q)
        self.counters.seconds["matrix"] += time.perf_counter() - started
        started = time.perf_counter()
        in_plane = 3 * (self.bars + (1 if self.spec.head_radius > 0 else 0))
        try:
            C = sbt3d.in_plane_factor(M, in_plane)
        except np.linalg.LinAlgError as error:
            raise SolverError(f"sbt3d: the mobility matrix is not positive definite ({error})") from error
        self.counters.seconds["solve"] += time.perf_counter() - started
        self.counters.resistances += 1
        self._last = (q.copy(), C)
        return C

    def resistance(self, q: np.ndarray) -> np.ndarray:
        """R of the bodies at state q, solver units, shape (3B, 3B), symmetric positive definite."""
        C = self.factor(q)
        return sbt3d.projected_resistance(C, np.eye(C.shape[0]))

    def generalized(self, q: np.ndarray) -> np.ndarray:
        """J^T R J: the fluid's part of A(q), shape (N+2, N+2), symmetric positive definite."""
        C = self.factor(q)
        started = time.perf_counter()
        A = sbt3d.projected_resistance(C, self.body_map(q))
        self.counters.seconds["solve"] += time.perf_counter() - started
        return A

    def fluid_force(self, q: np.ndarray, q_dot: np.ndarray, body_flow: np.ndarray | None = None) -> np.ndarray:
        """The total force of the fluid on the swimmer, shape (2,), solver units (for a tethered thrust).

        body_flow : the background flow as the bodies' rigid motions (Dynamics.body_flow), or None.
        """
        return net_fluid_force(self.resistance(q), self.body_map(q), q_dot, body_flow)
