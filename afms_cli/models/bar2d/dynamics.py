"""The equations of motion the integrator steps: q_dot = A(q)^-1 r(t, q) and its analytic Jacobian.

The state is the reduced coordinates q = (x_0, y_0, theta_1..theta_N) of physics.bar_joint (or, with
head_motion prescribed, its free part: (x_0, theta_2..theta_N), or tethered theta_2..theta_N); the
resistance matrix A is symmetric positive definite, so every solve is a Cholesky one (`solve_spd`). The
Jacobian is A^-1 dr/dq of physics.bar_joint.residual_jacobian, reusing the right-hand side's last
assembly. numerics.formulation: full solves the (3N+3) system of Eq 4.38 (physics.bar_joint_full) at
every step instead, with a finite-difference Jacobian: a slower, independent route for checking.

This module owns `Dynamics` and `solve_spd`. A caller that adds a state-dependent head torque (afms steer's
magnet) subclasses Dynamics and overrides its `extra_head_torque` hook; the hook enters the right-hand
side (through `applied_force`, in `assemble`), the subclass adds its derivative to `jacobian`.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.linalg.lapack import dposv

from afms_cli.errors import SolverError
from afms_cli.models.bar2d.hydrodynamics import Stokes2D
from afms_cli.models.bar2d.model import Model
from afms_cli.models.bar2d.slender import SBT3D, SBT3DSpec
from afms_cli.physics import bar_joint, bar_joint_full


def solve_spd(matrix: np.ndarray, rhs: np.ndarray) -> np.ndarray:
    """Solve A x = rhs with A symmetric positive definite (LAPACK dposv, Cholesky).

    Parameters
    ----------
    matrix : ndarray, shape (n, n)
        A, symmetric positive definite (the resistance matrix of physics.bar_joint).
    rhs : ndarray, shape (n,) or (n, m)

    Returns
    -------
    ndarray, the shape of `rhs`

    Raises
    ------
    numpy.linalg.LinAlgError
        If A is not positive definite.
    """
    _, solution, info = dposv(matrix, rhs)
    if info != 0:
        raise np.linalg.LinAlgError(f"the resistance matrix is not positive definite (dposv info {info})")
    return solution


class Dynamics:
    """Right-hand side and Jacobian of the integration, with the last assembly reused by the Jacobian.

    Parameters
    ----------
    model : Model
    formulation : {'reduced', 'full'}
        numerics.formulation (the module docstring).
    harmonic_scale : float
        Factor on the actuation's harmonic parts (a target_y0a solve scales them).

    Attributes
    ----------
    free, fixed : ndarray of int
        Indices into q of the integrated coordinates and of the prescribed ones (empty unless head_motion).
    prepared : physics.bar_joint.Prepared
        The chain's constant parts; `lever` its midpoint levers.
    latest_time : float or None
        The latest time the integrator evaluated (for naming a failure's time).
    """

    def __init__(self, model: Model, formulation: str = "reduced", harmonic_scale: float = 1.0):
        self.model, self.chain = model, model.chain
        self.harmonic_scale = harmonic_scale
        self.formulation = formulation
        self.prepared = bar_joint.prepare(self.chain)
        self.lever = self.prepared.lever
        n = self.chain.bars + 2
        if model.prescribed is None:
            self.free = np.arange(n)
            self.fixed = np.array([], int)
        elif model.prescribed.tethered:  # the root held at its x as well: x_0, y_0, theta_1 prescribed
            self.free = np.arange(3, n)
            self.fixed = np.array([0, 1, 2])
        else:
            self.free = np.concatenate([[0], np.arange(3, n)])
            self.fixed = np.array([1, 2])
        self._last = None
        self.latest_time: float | None = None  # the latest time the integrator evaluated (for failures)
        self.hydrodynamics = _hydrodynamics(model)  # drag models stokes2d and sbt3d

    # prescribed head motion (Eq 3.18 at the root): y_root = xi sin 2 pi t, theta_1 = theta_0 + theta_a sin(2 pi t + phi);
    # tethered: x_root = R cos theta_1(0) too, the root's starting x (the head centre starts at the origin)
    def prescribed_state(self, t: float):
        """Values and rates of the fixed coordinates ((y_0, theta_1), or (x_0, y_0, theta_1) tethered) at t."""
        drive = self.model.prescribed
        w = 2 * math.pi
        theta = self.model.initial_angle + drive.pitch * math.sin(w * t + drive.phase)
        theta_dot = drive.pitch * w * math.cos(w * t + drive.phase)
        R = self.chain.head_radius
        y0 = drive.heave * math.sin(w * t) - R * math.sin(theta)
        y0_dot = drive.heave * w * math.cos(w * t) - R * math.cos(theta) * theta_dot
        if not drive.tethered:
            return np.array([y0, theta]), np.array([y0_dot, theta_dot])
        x0 = R * (math.cos(self.model.initial_angle + drive.pitch * math.sin(drive.phase)) - math.cos(theta))
        x0_dot = R * math.sin(theta) * theta_dot
        return np.array([x0, y0, theta]), np.array([x0_dot, y0_dot, theta_dot])

    def full_state(self, t: float, y: np.ndarray) -> np.ndarray:
        """The full q (N+2,) from the integrated coordinates y at t (the prescribed ones filled in)."""
        if self.model.prescribed is None:
            return y
        q = np.empty(self.chain.bars + 2)
        q[self.free] = y
        q[self.fixed] = self.prescribed_state(t)[0]
        return q

    def initial(self) -> np.ndarray:
        """The integrated coordinates at t = 0: straight, at rest, along initial.angle (or the root's angle)."""
        q = bar_joint.straight_state(self.chain.bars, self.model.initial_angle)
        if self.model.prescribed is not None:
            fixed, _ = self.prescribed_state(0.0)
            q[self.fixed] = fixed
            q[3:] = fixed[-1]  # straight, along the root's starting angle
        return q[self.free]

    def extra_head_torque(self, t: float, q: np.ndarray) -> float | None:
        """A head torque (solver units) that depends on the state, added to the actuation's; None: there is none.

        The hook a subclass overrides (afms steer: a magnet's m x b). It enters the right-hand side; the
        subclass adds its derivative to `jacobian` itself.
        """
        return None

    def applied_force(self, t: float, q: np.ndarray) -> np.ndarray:
        """(F_x, F_y, tau) on the head at (t, q), shape (3,), solver units: the actuation plus extra_head_torque."""
        force = self.model.force(t, self.harmonic_scale)
        torque = self.extra_head_torque(t, q)
        if torque is not None:
            force[2] += torque
        return force

    def assemble(self, t: float, q: np.ndarray):
        """The resistance system A q_dot = r at (t, q) (physics.bar_joint.assemble) and the flow it used.

        Returns
        -------
        system : physics.bar_joint.Assembly
            matrix A, shape (N+2, N+2), and rhs r, shape (N+2,).
        flow : physics.bar_joint.Flow or None
        """
        force = self.applied_force(t, q)
        flow = self.model.flow.at(q, self.lever, t) if self.model.flow is not None else None
        if self.hydrodynamics is not None:  # the 2D outline's or the 3D line's resistance replaces the bars' drag
            try:
                matrix = self.hydrodynamics.generalized(q) + self.prepared.damping_matrix
            except SolverError as error:  # the swimmer reached a wall: say when
                raise SolverError(f"{error} at t = {t / self.model.scales.frequency:.4g} s "
                                  f"(period {int(t) + 1})") from error
            rhs = -(self.prepared.stiffness_matrix @ q)  # Eq 4.35, elastic part
            rhs[:3] += force
            if flow is not None:  # the bodies' drag against the flow at each one (Eq B.21/B.22's J^T R u)
                J = self.hydrodynamics.body_map(q)
                rhs += J.T @ (self.hydrodynamics.resistance(q) @ self.body_flow(flow))
            return bar_joint.Assembly(matrix, rhs), flow
        return bar_joint.assemble(self.prepared, q, force, flow), flow

    def body_flow(self, flow: bar_joint.Flow) -> np.ndarray:
        """The flow as the bodies' rigid motions (u_x, u_y, 0) at the head centre and the bars' midpoints."""
        bodies = [flow.bars] if self.model.chain.head_radius <= 0 else [flow.head[None, :], flow.bars]
        u = np.vstack(bodies)
        return np.column_stack([u, np.zeros(u.shape[0])]).reshape(-1)

    def solve_rates(self, t: float, q: np.ndarray):
        """Full q_dot at (t, q) and the assembly it came from: (q_dot, system, flow)."""
        system, flow = self.assemble(t, q)
        if self.model.prescribed is None:
            q_dot = solve_spd(system.matrix, system.rhs)
        else:
            _, fixed_rates = self.prescribed_state(t)
            A, f, p = system.matrix, self.free, self.fixed
            q_dot = np.empty_like(q)
            q_dot[p] = fixed_rates
            q_dot[f] = solve_spd(A[np.ix_(f, f)], system.rhs[f] - A[np.ix_(f, p)] @ fixed_rates)
        return q_dot, system, flow

    def rhs(self, t: float, y: np.ndarray) -> np.ndarray:
        """dy/dt of the integrated coordinates y at t (the integrator's right-hand side)."""
        self.latest_time = t if self.latest_time is None else max(self.latest_time, t)
        q = self.full_state(t, y)
        if self.formulation == "full":
            return self._full_rates(t, q)[self.free]
        q_dot, system, flow = self.solve_rates(t, q)
        self._last = (t, y.copy(), q, q_dot, system, flow)
        return q_dot[self.free]

    def jacobian(self, t: float, y: np.ndarray) -> np.ndarray:
        """d(rhs)/dy, shape (len(y), len(y)): A^-1 dr/dq (the reduced formulation only)."""
        last = self._last
        if last is not None and last[0] == t and np.array_equal(last[1], y):
            _, _, q, q_dot, system, flow = last
        else:
            q = self.full_state(t, y)
            q_dot, system, flow = self.solve_rates(t, q)
        if self.hydrodynamics is not None:  # A's own dependence on q left out: Newton's matrix, not the rates'
            dr = -self.prepared.stiffness_matrix
        else:
            dr = bar_joint.residual_jacobian(self.prepared, q, q_dot, flow)
        if self.model.prescribed is None:
            return solve_spd(system.matrix, dr)
        f = self.free
        return solve_spd(system.matrix[np.ix_(f, f)], dr[np.ix_(f, f)])

    def _full_rates(self, t: float, q: np.ndarray) -> np.ndarray:
        """q_dot from the (3N+3) system of Eq 4.38 (the checking route)."""
        chain, model = self.chain, self.model
        mids = bar_joint.midpoints(q, self.lever)
        force = self.applied_force(t, q)
        flow = model.flow.at(q, self.lever, t) if model.flow is not None else None
        matrix, rhs = bar_joint_full.full_system(
            mids[:, 0], mids[:, 1], q[2:], q[0], q[1], chain.half_length, chain.head_radius,
            chain.c_par, chain.c_perp, chain.head_drag, chain.head_rotational_drag,
            model.modulus, model.material_viscosity, model.bar_moments, force[0], force[1], force[2],
            bar_flow=None if flow is None else flow.bars, head_flow=None if flow is None else flow.head)
        X_dot = np.linalg.solve(matrix, rhs)  # a prescribed head is refused with this route (models.bar2d.case)
        return np.concatenate([X_dot[:2], X_dot[2::3][1:]])


def _hydrodynamics(model: Model):
    """The drag model's resistance of the whole swimmer (Stokes2D, SBT3D), or None for the bars' local drag."""
    spec = model.hydrodynamics
    if spec is None:
        return None
    if isinstance(spec, SBT3DSpec):
        return SBT3D(spec, model.chain.bars)
    return Stokes2D(spec, model.chain.bars, model.walls)
