"""drag model stokes2d: the bar-joint swimmer's drag from 2D Stokes flow around its whole outline.

At every state the outline of physics.outline2d (disc head, strip of width W_y(s) along the bars) is
sampled about `spacing` apart, and the resistance matrix R of its bodies (the head and each bar: force and
torque against each one's rigid motion v_x, v_y, omega) comes from regularized Stokeslets in the walled
box (physics.stokes2d). With J(q) the map from q_dot to the bodies' rigid motions (a bar's midpoint
velocity G_i q_dot and its rate theta_i_dot; the head's H_dot and theta_1_dot), the overdamped balance of
physics.bar_joint becomes

    (W_z J^T R J + C_el) q_dot = -K_el q + (F_x, F_y, tau, 0, ...),

the 2D flow being per unit depth (Sec 4.2: the FSI's fluid force is per depth; the swimmer's total is
W_z times it). The head force acts at the head centre, or at the driven end without a head, as in Sec 4.2.

Units: the solver's (Appendix C, models.bar2d.model): lengths / l, time x f, forces / (l^2 f mu). A 2D
drag per depth over mu is dimensionless, so R in solver units is (W_z / l) times R of the outline in
units of l.

Cost. The walls never move: their self-interaction is factorised once per integration; the swimmer sees
them through G_W sampled once on a Chebyshev grid over the region it occupies (physics.stokes2d.WallKernel,
rebuilt only when the swimmer leaves it), checked against the direct Schur complement at random points.
Per state, the outline's own matrix, the interpolated wall term and one bordered solve with 3B right-hand
sides remain (twice with the Richardson extrapolation, the second at half the points: about 30 % more). A state the integrator asks for twice (its Jacobian at the last right-hand side) reuses R.

This module owns `Stokes2DSpec` (the case's stokes2d drag in solver units), `stokes2d_spec`, and
`factorised_walls` and `Stokes2D` (one integration's wall kernel, last R and counters).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np

from afms_cli.errors import SolverError
from afms_cli.physics import bar_joint, outline2d, stokes2d

#: Relative accuracy asked of the interpolated wall term against the direct Schur complement.
WALL_KERNEL_RTOL = 1e-7
#: Chebyshev nodes per axis tried for the wall kernel, in order (beyond the last: the direct term).
WALL_KERNEL_NODES = (8, 12, 16, 24, 32)
#: Random pairs of points the wall kernel is checked at (fixed seed: the check is deterministic).
WALL_KERNEL_CHECKS = 24
WALL_KERNEL_SEED = 20261217
#: The wall kernel's region: the swimmer's bounding box grown by this fraction of its size on every side.
REGION_MARGIN = 0.3
#: The coarser outline of the Richardson extrapolation, in spacings.
RICHARDSON_RATIO = 2.0
#: Field targets evaluated at once (memory: FIELD_CHUNK x outline and wall points x 4 doubles).
FIELD_CHUNK = 1024
#: The walls' blob over their spacing. At 0.5 (the outline's default) fluid leaks between wall points (15 %
#: of the displaced flux at 0.1 of a channel's half-width, tests/physics/test_stokes2d.py), and a closed
#: box then drags less the longer it is; 1.5 closes the walls.
WALL_BLOB_RATIO = 1.5
#: Closest approach to a wall, in blobs of the coarsest walls used (2 x 1.5 x 2 = 6 wall spacings with the
#: Richardson walls), before a run is stopped (the swimmer reached a wall): nearer, the coarse walls'
#: blurred surface reaches the swimmer and the extrapolation stops being one.
WALL_CONTACT_BLOBS = 2.0


@dataclass(frozen=True)
class Stokes2DSpec:
    """The stokes2d drag in solver units (lengths / l).

    Attributes
    ----------
    spacing, blob : float
        The outline's point spacing h and blob size eps (= blob ratio x h).
    wall_spacing, wall_blob : float
    domain : (float, float)
        Box width and height.
    centre : (float, float)
        The box centre (the straight swimmer's midpoint at the start).
    walls : {'no_slip', 'none'}
    depth_ratio : float
        W_z / l (R per depth -> R of the swimmer).
    root_width, taper, taper_power, head_radius : float
        The outline (Eq 4.39).
    poisson_ratio : float
    """

    spacing: float
    blob: float
    wall_spacing: float
    wall_blob: float
    domain: tuple
    centre: tuple
    walls: str
    depth_ratio: float
    root_width: float
    taper: float
    taper_power: float
    head_radius: float
    poisson_ratio: float
    richardson: bool = True
    length_unit: float = 1.0  # l, m (for messages)

    @property
    def log_reference(self) -> float:
        """Free space: the radius where the flow of a net force vanishes (half the domain's diagonal)."""
        return 0.5 * math.hypot(*self.domain)


def stokes2d_spec(case, length_unit: float) -> Stokes2DSpec:
    """The case's stokes2d drag in solver units (length_unit = l, m)."""
    drag, flagellum = case.drag, case.flagellum
    l = length_unit
    angle = math.radians(case.initial.angle)
    half = 0.5 * flagellum.length / l
    return Stokes2DSpec(
        spacing=drag.spacing / l, blob=drag.blob * drag.spacing / l,
        wall_spacing=drag.wall_spacing / l, wall_blob=WALL_BLOB_RATIO * drag.wall_spacing / l,
        domain=(drag.domain[0] / l, drag.domain[1] / l), centre=(half * math.cos(angle), half * math.sin(angle)),
        walls=drag.walls, depth_ratio=flagellum.depth / l, root_width=flagellum.width / l, taper=flagellum.taper,
        taper_power=flagellum.taper_power, head_radius=case.head.radius / l, poisson_ratio=drag.poisson_ratio,
        richardson=drag.richardson, length_unit=l)


def factorised_walls(spec: Stokes2DSpec) -> stokes2d.ExtrapolatedWalls | None:
    """The box's walls, factorised (physics.stokes2d.prepare_walls), with richardson also at twice the
    wall spacing (physics.stokes2d.ExtrapolatedWalls); None without walls.

    Done once per solve (models.bar2d.model.build_model keeps it in the Model), so the trials of a
    target_y0a solve and the resolution check share one factorisation.
    """
    if spec.walls != "no_slip":
        return None

    def at(coarsening: float) -> stokes2d.Walls:  # (build_model holds BLAS to one thread around this)
        points, normals = outline2d.box_walls(spec.centre, spec.domain[0], spec.domain[1], coarsening * spec.wall_spacing)
        return stokes2d.prepare_walls(points, normals, coarsening * spec.wall_blob)

    return stokes2d.ExtrapolatedWalls(at(1.0), at(RICHARDSON_RATIO) if spec.richardson else None)


def one_blas_thread(spec):
    """A context holding BLAS to one thread for stokes2d and sbt3d work (any spec; nothing for None).

    Its dense solves are a few hundred unknowns, where OpenBLAS's threads cost more than they give: a
    424-unknown Cholesky took 83 ms threaded against 1.9 ms on one thread with both cores busy (measured,
    BENCHMARKS.md), and a sweep's workers use the cores instead. Used by integrate and build_model, so
    every caller gets it.
    """
    import contextlib

    if spec is None:
        return contextlib.nullcontext()
    from threadpoolctl import threadpool_limits

    return threadpool_limits(limits=1, user_api="blas")


def body_map(q: np.ndarray, lever: np.ndarray, has_head: bool) -> np.ndarray:
    """J: q_dot -> the bodies' rigid motions (v_x, v_y, omega), shape (3B, N+2): the head (if any) first.

    A bar's midpoint velocity is G_i q_dot (physics.bar_joint.velocity_maps) and its rate theta_i_dot; the
    head's are (x_0_dot, y_0_dot, theta_1_dot). Shared by the drag models stokes2d and sbt3d.
    """
    bars = lever.shape[0]
    n = bars + 2
    G = bar_joint.velocity_maps(q, lever)  # (N, 2, N+2), the bars' midpoint velocities
    bar_rows = np.zeros((bars, 3, n))
    bar_rows[:, :2, :] = G
    bar_rows[np.arange(bars), 2, 2 + np.arange(bars)] = 1.0
    rows = bar_rows.reshape(3 * bars, n)
    if has_head:
        head = np.zeros((3, n))
        head[0, 0] = head[1, 1] = head[2, 2] = 1.0
        rows = np.vstack([head, rows])
    return rows


def net_fluid_force(resistance: np.ndarray, J: np.ndarray, q_dot: np.ndarray, body_flow: np.ndarray | None) -> np.ndarray:
    """The fluid's total force on the bodies, shape (2,): -(R (J q_dot - u_bodies)) summed over the bodies.

    resistance : (3B, 3B); J : (3B, N+2) (body_map); body_flow : (3B,) the flow as the bodies' rigid motions
    (Dynamics.body_flow), or None. Shared by the drag models stokes2d and sbt3d.
    """
    motion = J @ q_dot
    if body_flow is not None:
        motion = motion - body_flow
    wrench = -(resistance @ motion).reshape(-1, 3)
    return wrench[:, :2].sum(axis=0)


@dataclass
class Counters:
    """Work of one integration: resistance evaluations and reuses, wall-kernel builds, seconds per part."""

    resistances: int = 0
    reused: int = 0
    kernel_builds: int = 0
    direct_wall_terms: int = 0
    kernel_nodes: int = 0
    points: int = 0
    seconds: dict = field(default_factory=lambda: {"geometry": 0.0, "matrix": 0.0, "solve": 0.0, "walls": 0.0})


class Stokes2D:
    """One integration's 2D Stokes drag: the walls (factorised once), the wall kernel, the last R.

    Parameters
    ----------
    spec : Stokes2DSpec
    bars : int
    """

    def __init__(self, spec: Stokes2DSpec, bars: int, walls: stokes2d.ExtrapolatedWalls | None = None):
        self.spec, self.bars = spec, bars
        self.lever = bar_joint.lever_matrix(bars, 1.0, spec.head_radius)
        self.counters = Counters()
        self.walls = None
        self.kernel: stokes2d.WallKernel | None = None
        self._direct = False
        self._last: tuple | None = None
        self._templates: dict[float, outline2d.OutlineTemplate] = {}
        if spec.walls == "no_slip":
            started = time.perf_counter()
            self.walls = walls if walls is not None else factorised_walls(spec)
            self.counters.seconds["walls"] += time.perf_counter() - started

    # geometry
    def outline(self, q: np.ndarray, coarsening: float = 1.0) -> outline2d.Outline:
        """The outline of state q (physics.outline2d), its spacing times `coarsening`: its template in the
        bodies' frames is built once per spacing and placed on each state."""
        template = self._templates.get(coarsening)
        if template is None:
            s = self.spec
            template = outline2d.outline_template(self.bars, 1.0, s.head_radius, s.root_width, s.taper,
                                                  s.taper_power, coarsening * s.spacing)
            self._templates[coarsening] = template
        return outline2d.place_outline(template, q, self.lever)

    @property
    def contact_gap(self) -> float:
        """The smallest gap to a wall a run may reach (WALL_CONTACT_BLOBS coarsest wall blobs), solver units."""
        s = self.spec
        return WALL_CONTACT_BLOBS * s.wall_blob * (RICHARDSON_RATIO if s.richardson else 1.0)

    def wall_gap(self, points: np.ndarray) -> float:
        """The smallest distance from the points (P, 2) to the box's walls (inf without walls)."""
        if self.walls is None:
            return math.inf
        (cx, cy), (w, h) = self.spec.centre, self.spec.domain
        return float(min(np.min(0.5 * w - np.abs(points[:, 0] - cx)), np.min(0.5 * h - np.abs(points[:, 1] - cy))))

    def body_map(self, q: np.ndarray) -> np.ndarray:
        """J: q_dot -> the bodies' rigid motions (v_x, v_y, omega), shape (3B, N+2) (module docstring)."""
        return body_map(q, self.lever, self.spec.head_radius > 0)

    # the fluid
    def _wall_term(self, points: np.ndarray) -> np.ndarray:
        """G_W between the outline's points: interpolated from the wall kernel, or direct near a wall."""
        started = time.perf_counter()
        if not self._direct and (self.kernel is None or not self.kernel.contains(points)):
            self._build_kernel(points)
        term = (stokes2d.wall_term(self.walls, points, points) if self._direct
                else self.kernel.correction(points))
        if self._direct:
            self.counters.direct_wall_terms += 1
        self.counters.seconds["walls"] += time.perf_counter() - started
        return term

    def _build_kernel(self, points: np.ndarray) -> None:
        """A wall kernel over the swimmer's region grown by REGION_MARGIN, checked against the direct term."""
        s = self.spec
        low, high = points.min(axis=0), points.max(axis=0)
        grow = REGION_MARGIN * max(high - low) + 2.0 * s.spacing
        (cx, cy), (w, h) = s.centre, s.domain
        inner = self.contact_gap  # the region ends where a run would stop
        bottom, top = cy - 0.5 * h + inner, cy + 0.5 * h - inner
        # across the box at most half way to the nearer wall: nearer, no kernel of WALL_KERNEL_NODES passes its
        # check and every evaluation falls back to the direct term (a 400 um swimmer's region grown by 0.3 of its
        # length came within 90 um of the 500 um box's walls: 0.37 s per evaluation instead of 5 ms)
        grow_y = min(grow, max(0.5 * min(low[1] - bottom, top - high[1]), 2.0 * s.spacing))
        region = (max(low[0] - grow, cx - 0.5 * w + inner), min(high[0] + grow, cx + 0.5 * w - inner),
                  max(low[1] - grow_y, bottom), min(high[1] + grow_y, top))
        rng = np.random.default_rng(WALL_KERNEL_SEED)
        probe = np.column_stack([rng.uniform(region[0], region[1], WALL_KERNEL_CHECKS),
                                 rng.uniform(region[2], region[3], WALL_KERNEL_CHECKS)])
        exact = stokes2d.wall_term(self.walls, probe, probe)
        scale = np.abs(exact).max()
        for nodes in WALL_KERNEL_NODES:
            aspect = (region[1] - region[0]) / max(region[3] - region[2], 1e-12)
            nx = nodes if aspect >= 1 else max(6, round(nodes * aspect**0.5))  # fewer nodes on the short side
            ny = nodes if aspect <= 1 else max(6, round(nodes / aspect**0.5))
            kernel = stokes2d.wall_kernel(self.walls, region, nx, ny)
            self.counters.kernel_builds += 1
            if np.abs(kernel.correction(probe) - exact).max() <= WALL_KERNEL_RTOL * scale:
                self.kernel, self._direct = kernel, False
                self.counters.kernel_nodes = nx * ny
                return
        self.kernel, self._direct = None, True  # too close to a wall for a smooth kernel: the direct term

    def resistance(self, q: np.ndarray) -> np.ndarray:
        """R of the bodies at state q, solver units (W_z / l times the outline's), shape (3B, 3B).

        With `richardson` (the default), R = 2 R(h) - R(2h): the regularized Stokeslets' error is first
        order in the spacing h (tests/physics/test_stokes2d.py), so the combination is second order.
        """
        last = self._last
        if last is not None and np.array_equal(last[0], q):
            self.counters.reused += 1
            return last[1]
        R = self._outline_resistance(q, 1.0)
        if self.spec.richardson:
            R = 2.0 * R - self._outline_resistance(q, RICHARDSON_RATIO)  # Richardson, first-order error
        R = self.spec.depth_ratio * R
        self.counters.resistances += 1
        self._last = (q.copy(), R)
        return R

    def _outline_resistance(self, q: np.ndarray, coarsening: float) -> np.ndarray:
        """R per unit depth of the outline sampled at the spacing times `coarsening`, shape (3B, 3B)."""
        started = time.perf_counter()
        outline = self.outline(q, coarsening)
        if coarsening == 1.0:
            gap = self.wall_gap(outline.points)
            if gap < self.contact_gap:
                um = self.spec.length_unit * 1e6
                raise SolverError(f"stokes2d: the swimmer reached a wall (gap {gap * um:.3g} um, below "
                                  f"{self.contact_gap * um:.3g} um: {WALL_CONTACT_BLOBS:g} blobs of the coarse walls)")
            self.counters.points = outline.points.shape[0]
        U = stokes2d.rigid_velocity_map(outline.points, outline.owners, outline.references)
        self.counters.seconds["geometry"] += time.perf_counter() - started
        started = time.perf_counter()
        s = self.spec
        log_reference = s.log_reference if self.walls is None else 1.0
        matrix = stokes2d.stokeslet_matrix(outline.points, outline.points, coarsening * s.blob, log_reference)
        self.counters.seconds["matrix"] += time.perf_counter() - started
        if self.walls is not None:
            matrix += self._wall_term(outline.points)
        started = time.perf_counter()
        R = stokes2d.resistance_matrix(matrix, outline.normals.reshape(-1), U)
        self.counters.seconds["solve"] += time.perf_counter() - started
        return R

    def generalized(self, q: np.ndarray) -> np.ndarray:
        """W_z J^T R J: the fluid's part of A(q), shape (N+2, N+2), symmetric positive definite."""
        J = self.body_map(q)
        return J.T @ self.resistance(q) @ J

    def fluid_force(self, q: np.ndarray, q_dot: np.ndarray, body_flow: np.ndarray | None = None) -> np.ndarray:
        """The total force of the fluid on the swimmer, shape (2,), solver units (for a tethered thrust).

        body_flow : the background flow as the bodies' rigid motions (Dynamics.body_flow), or None.
        """
        return net_fluid_force(self.resistance(q), self.body_map(q), q_dot, body_flow)

    def flow_field(self, q: np.ndarray, q_dot: np.ndarray, targets: np.ndarray):
        """The fluid's velocity and pressure at targets (T, 2) for state q moving at q_dot, solver units.

        Returns
        -------
        u : ndarray, shape (T, 2)
            Velocity / (l f).
        p : ndarray, shape (T,)
            Pressure / (mu f), up to a constant (the walls' pressure-mode constraint fixes it). The fields are
        those of the outline at the spacing h and of the fine walls (not extrapolated).
        inside : ndarray of bool, shape (T,)
            Targets inside the swimmer (their values are the rigid interior's, masked in plots).
        """
        s = self.spec
        outline = self.outline(q)
        U = stokes2d.rigid_velocity_map(outline.points, outline.owners, outline.references)
        velocity = U @ (self.body_map(q) @ q_dot)
        log_reference = s.log_reference if self.walls is None else 1.0
        matrix = stokes2d.stokeslet_matrix(outline.points, outline.points, s.blob, log_reference)
        if self.walls is not None:
            matrix = matrix + stokes2d.wall_correction(self.walls.fine, outline.points, outline.points)
        forces = stokes2d.bordered_solve(matrix, outline.normals.reshape(-1), velocity)
        sources = [(outline.points, s.blob, forces)]
        if self.walls is not None:
            wall_forces = stokes2d.wall_response(self.walls.fine, outline.points) @ forces
            sources.append((self.walls.fine.points, self.walls.fine.blob, wall_forces))
        u = np.zeros(2 * targets.shape[0])
        p = np.zeros(targets.shape[0])
        for start in range(0, targets.shape[0], FIELD_CHUNK):  # in chunks: the matrices stay small
            chunk = targets[start:start + FIELD_CHUNK]
            for points, blob, weights in sources:
                reference = log_reference if points is outline.points else 1.0
                u[2 * start:2 * (start + chunk.shape[0])] += stokes2d.stokeslet_matrix(chunk, points, blob, reference) @ weights
                p[start:start + chunk.shape[0]] += stokes2d.pressure_matrix(chunk, points, blob) @ weights
        return u.reshape(-1, 2), p, self.inside(q, targets)

    def inside(self, q: np.ndarray, targets: np.ndarray) -> np.ndarray:
        """Whether each target (T, 2) lies inside the swimmer (the head disc or within W_y(s)/2 of a bar)."""
        s = self.spec
        tangent, normal = bar_joint.frames(q[2:])
        mids = q[:2] + self.lever @ tangent
        inside = np.zeros(targets.shape[0], bool)
        length = 2.0 * self.bars
        for i in range(self.bars):
            rel = targets - mids[i]
            along, across = rel @ tangent[i], rel @ normal[i]
            X = (2.0 * i + 1.0 + along) / length
            half = 0.5 * outline2d.taper_width(s.root_width, s.taper, s.taper_power, X)
            inside |= (np.abs(along) <= 1.0) & (np.abs(across) <= half)
        if s.head_radius > 0:
            inside |= np.hypot(*(targets - q[:2]).T) <= s.head_radius
        return inside
