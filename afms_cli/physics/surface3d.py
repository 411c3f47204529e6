"""Rigid-body Stokes resistance in 3D by regularized Stokeslets on the body's surface (a reference solver).

Method (Cortez, Fauci & Medovikov 2005, Phys. Fluids 17, 031504). A force density f spread over the blob

    phi_eps(r) = 15 eps^4 / (8 pi (r^2 + eps^2)^(7/2))

drives the exact Stokes flow, with R^2 = r^2 + eps^2 and x the vector from the force to the target,

    8 pi mu u(x) = f (r^2 + 2 eps^2) / R^3 + (f . x) x / R^3,

which tends to the Stokeslet as eps -> 0. The body's surface is sampled by points x_j with quadrature
weights w_j (area per point, `sphere_points`, `spheroid_points`, `box_points`); the unknowns are the
forces per area f_j, and no-slip asks the flow at every point to be the rigid velocity,

    sum_j S_eps(x_i - x_j) (w_j f_j) = U + Omega x (x_i - x_0),

a dense 3N x 3N system G g = u for the point forces g_j = w_j f_j. G is symmetric positive definite in
exact arithmetic (the blob's Fourier transform is positive), so it is factorised once by Cholesky
(scipy.linalg.cho_factor; an LU factorisation if rounding makes Cholesky fail) and solved for the six
rigid motions at once; the force sum_j g_j and torque sum_j (x_j - x_0) x g_j of each give a column of
the 6 x 6 resistance matrix (`resistance_matrix`).

Accuracy. The blob is a fixed fraction of the point spacing h, eps = blob_ratio h (default
`BLOB_RATIO` = 0.5). The error of a drag is then first order in h, D(h) = D + c1 h + c2 h^2 + ...: the
regularisation (the blob smears the surface's force over a layer ~ eps thick) raises the drag by ~ eps,
the quadrature lowers it, and their sum is c1 h. One computation is only a first-order estimate; the
result to quote is the Richardson extrapolation (`extrapolate`) of two spacings in ratio 2 (removing c1 h)
or of three (removing c2 h^2 too), and its change when a spacing is added is its error estimate.
Measured (tests/physics/test_surface3d.py, benchmarks/ribbons3d.py), eps = 0.5 h:

- unit sphere, h = 0.4, 0.2, 0.1: drag +4.2, +1.9, +0.87% (orders 1.15, 1.11), rotational drag +12.9,
  +6.2, +3.0% (orders 1.07, 1.04); extrapolated from all three: -0.05%, -0.007%;
- prolate spheroids of aspect ratio 5, 10, 20 (5 to 35 points around the girth): orders 1.0 to 1.2,
  three-spacing extrapolations within 0.12% (axial), 0.4% (transverse), 0.9% (rotation), each inside the
  change from the previous extrapolation;
- boxes (sharp edges): c1 nearly vanishes (the drags of a 200 x 12 x 40 bar change by < 0.5% between
  h = 6 and 2), so the extrapolation is a small correction.

Other ratios: eps = 0.25 h makes the quadrature error dominate (the sphere's drag -1.6% at h = 0.1, and
larger h^2 terms on slender spheroids); eps = h triples c1 and, on slender bodies, delays the asymptotic
regime (extrapolated errors 0.3 to 0.8% on the aspect-ratio-5 spheroid where eps = 0.5 h gives < 0.05%).

Units: mu = 1 and any consistent length unit; a force computed for unit velocity is a drag over mu
(e.g. in mu um for lengths in um), a torque for unit angular velocity a rotational drag over mu (mu um^3).

Cost: the matrix takes 72 N^2 bytes (N points) and the factorisation N^3 / 3 * 27 flops;
N = 5000 is 1.8 GB and about a minute on one core.

Errors: the functions raise ValueError for non-positive or non-finite sizes, spacings, blobs or weights
and for arrays of the wrong shape; numpy.linalg.LinAlgError if even the LU factorisation finds G singular
(it never has: the Cholesky factorisation succeeded on every body tried).
Nothing is printed or written.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.linalg import LinAlgError, cho_factor, cho_solve, lu_factor, lu_solve

#: Default blob over point spacing, eps = BLOB_RATIO * h (the choice is explained in the module docstring).
BLOB_RATIO = 0.5
#: 1 / (8 pi), the 3D Stokeslet's factor (mu = 1).
INV_8PI = 1.0 / (8.0 * np.pi)
#: Points per block row when the matrix is filled (bounds the temporaries to ~ 3 * ROW_BLOCK * N floats).
ROW_BLOCK = 256


def _positive(name: str, value: float) -> float:
    value = float(value)
    if not (math.isfinite(value) and value > 0.0):
        raise ValueError(f"{name} must be a positive finite number, got {value!r}")
    return value


def _points(name: str, x: np.ndarray) -> np.ndarray:
    x = np.asarray(x, dtype=float)
    if x.ndim != 2 or x.shape[1] != 3 or not np.all(np.isfinite(x)):
        raise ValueError(f"{name} must be a finite (N, 3) array, got shape {x.shape}")
    return x


# --- the kernel ---------------------------------------------------------------------------------------


def stokeslet_matrix(targets: np.ndarray, sources: np.ndarray, blob: float) -> np.ndarray:
    """The regularized Stokeslet matrix: velocities at `targets` of unit point forces at `sources` (mu = 1).

    Parameters
    ----------
    targets : ndarray, shape (M, 3)
        Where the velocity is evaluated (length units).
    sources : ndarray, shape (N, 3)
        Where the forces act (length units).
    blob : float
        The blob size eps (length units).

    Returns
    -------
    ndarray, shape (3M, 3N)
        Entry [3i + a, 3j + b] is component a of the velocity at target i of a unit force along b at
        source j: (delta_ab (r^2 + 2 eps^2) + x_a x_b) / (8 pi (r^2 + eps^2)^(3/2)), x = target - source.
    """
    targets = _points("targets", targets)
    sources = _points("sources", sources)
    eps = _positive("blob", blob)
    out = np.empty((3 * len(targets), 3 * len(sources)))
    _fill(out, targets, sources, eps)
    return out


def _fill(out: np.ndarray, targets: np.ndarray, sources: np.ndarray, eps: float) -> None:
    """Write the Stokeslet matrix into `out` (3M, 3N) in blocks of ROW_BLOCK targets."""
    n = len(sources)
    eps2 = eps * eps
    for start in range(0, len(targets), ROW_BLOCK):
        stop = min(start + ROW_BLOCK, len(targets))
        d = targets[start:stop, None, :] - sources[None, :, :]  # (m, n, 3)
        r2 = np.einsum("ijk,ijk->ij", d, d)
        inv_r3 = INV_8PI / ((r2 + eps2) * np.sqrt(r2 + eps2))
        diag = (r2 + 2.0 * eps2) * inv_r3
        block = out[3 * start:3 * stop].reshape(stop - start, 3, n, 3)
        for a in range(3):
            for b in range(a, 3):
                value = d[:, :, a] * d[:, :, b] * inv_r3
                if a == b:
                    value += diag
                block[:, a, :, b] = value
                if b != a:
                    block[:, b, :, a] = value


def velocity(targets: np.ndarray, sources: np.ndarray, forces: np.ndarray, blob: float) -> np.ndarray:
    """Flow at `targets` of point forces `forces` at `sources` (mu = 1), without forming the matrix.

    Parameters
    ----------
    targets : ndarray, shape (M, 3)
    sources : ndarray, shape (N, 3)
    forces : ndarray, shape (N, 3)
        Point forces g_j = w_j f_j (force per area times the area each point stands for; mu = 1).
    blob : float

    Returns
    -------
    ndarray, shape (M, 3)
        The velocity.
    """
    targets = _points("targets", targets)
    sources = _points("sources", sources)
    forces = _points("forces", forces)
    if len(forces) != len(sources):
        raise ValueError(f"forces has {len(forces)} rows, sources {len(sources)}")
    eps2 = _positive("blob", blob) ** 2
    u = np.empty((len(targets), 3))
    for start in range(0, len(targets), ROW_BLOCK):
        d = targets[start:start + ROW_BLOCK, None, :] - sources[None, :, :]
        r2 = np.einsum("ijk,ijk->ij", d, d)
        inv_r3 = INV_8PI / ((r2 + eps2) * np.sqrt(r2 + eps2))
        fx = np.einsum("ijk,jk->ij", d, forces)
        u[start:start + ROW_BLOCK] = ((r2 + 2.0 * eps2) * inv_r3) @ forces + np.einsum("ij,ijk->ik", fx * inv_r3, d)
    return u


# --- rigid-body resistance ----------------------------------------------------------------------------


@dataclass(frozen=True)
class Resistance:
    """A rigid body's 6 x 6 resistance matrix (mu = 1) and how it was computed.

    Attributes
    ----------
    matrix : ndarray, shape (6, 6)
        Symmetrised resistance, [F; T] = matrix @ [U; Omega]: F the force the body exerts on the fluid
        (mu length^2 / time), T the torque about `reference` (mu length^3 / time), U the velocity
        (length / time), Omega the angular velocity (1 / time). Blocks: translation [:3, :3] (mu length),
        coupling [:3, 3:] and [3:, :3] (mu length^2), rotation [3:, 3:] (mu length^3).
    raw : ndarray, shape (6, 6)
        The matrix as computed, before symmetrising.
    asymmetry : float
        max |raw - raw^T| / max |raw| (rounding only: raw = V^T G^-1 V with V the rigid motions).
    density : ndarray, shape (N, 3, 6)
        Force per area f_j at each point for each of the six unit motions (columns as `rigid_velocities`).
    reference : ndarray, shape (3,)
        The point torques and rotations are about.
    blob : float
        The blob eps used (length units).
    factorisation : str
        'cholesky', or 'lu' if rounding made the Cholesky factorisation fail.
    """

    matrix: np.ndarray
    raw: np.ndarray
    asymmetry: float
    density: np.ndarray
    reference: np.ndarray
    blob: float
    factorisation: str

    @property
    def points(self) -> int:
        """Surface points N (3N unknowns)."""
        return len(self.density)


def rigid_velocities(points: np.ndarray, reference: np.ndarray | None = None) -> np.ndarray:
    """The six unit rigid motions sampled at `points`: columns U = e_x, e_y, e_z, then Omega = e_x, e_y, e_z.

    Parameters
    ----------
    points : ndarray, shape (N, 3)
    reference : ndarray, shape (3,), optional
        Centre of the rotations (default the origin).

    Returns
    -------
    ndarray, shape (3N, 6)
        Row 3i + a is component a of the velocity at point i (length / time per unit U or Omega).
    """
    points = _points("points", points)
    r = points - _reference(reference)
    u = np.zeros((len(points), 3, 6))
    for k in range(3):
        u[:, k, k] = 1.0
        omega = np.zeros(3)
        omega[k] = 1.0
        u[:, :, 3 + k] = np.cross(omega, r)
    return u.reshape(3 * len(points), 6)


def _reference(reference) -> np.ndarray:
    x0 = np.zeros(3) if reference is None else np.asarray(reference, dtype=float)
    if x0.shape != (3,) or not np.all(np.isfinite(x0)):
        raise ValueError(f"reference must be a finite point (3,), got shape {x0.shape}")
    return x0


def resistance_matrix(points: np.ndarray, weights: np.ndarray, spacing: float, *,
                      blob_ratio: float = BLOB_RATIO, reference: np.ndarray | None = None) -> Resistance:
    """The 6 x 6 resistance of a rigid body whose surface is sampled by `points` (module docstring).

    One factorisation of G (3N x 3N), six solves (three translations, three rotations), then
    F = sum_j g_j and T = sum_j (x_j - x_0) x g_j for each.

    Parameters
    ----------
    points : ndarray, shape (N, 3)
        Surface points (length units), e.g. from `sphere_points`, `spheroid_points` or `box_points`.
    weights : ndarray, shape (N,)
        Quadrature weights, the area each point stands for (length^2). The solve is for the point forces
        g_j = w_j f_j, so the weights only turn them into the force densities f_j (`Resistance.density`).
    spacing : float
        The points' nominal spacing h (length units), which sets the blob eps = blob_ratio h.
    blob_ratio : float, optional
        eps / h (default `BLOB_RATIO`).
    reference : ndarray, shape (3,), optional
        Point the torques and rotations are about (default the origin).

    Returns
    -------
    Resistance
        The symmetrised matrix, the raw one, its asymmetry and the force densities.

    Raises
    ------
    ValueError
        Bad sizes or shapes.
    numpy.linalg.LinAlgError
        G singular to working precision (both factorisations failed).

    Notes
    -----
    Memory: the matrix, 72 N^2 bytes (factorised in place), plus O(N) temporaries per block of rows.
    """
    points = _points("points", points)
    weights = np.asarray(weights, dtype=float)
    if weights.shape != (len(points),) or not np.all(np.isfinite(weights)) or np.any(weights <= 0.0):
        raise ValueError(f"weights must be N = {len(points)} positive finite areas, got shape {weights.shape}")
    eps = _positive("blob_ratio", blob_ratio) * _positive("spacing", spacing)
    x0 = _reference(reference)
    rhs = rigid_velocities(points, x0)
    g, how = _solve(points, eps, rhs)
    g = g.reshape(len(points), 3, 6)
    force = g.sum(axis=0)  # (3, 6)
    torque = np.cross((points - x0)[:, :, None], g, axis=1).sum(axis=0)  # (3, 6)
    raw = np.vstack([force, torque])
    return Resistance(matrix=0.5 * (raw + raw.T), raw=raw,
                      asymmetry=float(np.max(np.abs(raw - raw.T)) / np.max(np.abs(raw))),
                      density=g / weights[:, None, None], reference=x0, blob=eps, factorisation=how)


def _solve(points: np.ndarray, eps: float, rhs: np.ndarray) -> tuple[np.ndarray, str]:
    """Solve G g = rhs, G the points' Stokeslet matrix, by Cholesky (else LU), factorising G in place.

    G is filled row-major and handed to LAPACK as its transpose, which is the same symmetric matrix in
    column-major order, so that no copy is made.
    """
    G = np.empty((3 * len(points), 3 * len(points)))
    _fill(G, points, points, eps)
    try:
        factor = cho_factor(G.T, lower=True, overwrite_a=True, check_finite=False)
        if not np.all(np.isfinite(np.diag(factor[0]))):
            raise LinAlgError("Cholesky factor not finite")
        return cho_solve(factor, rhs, check_finite=False), "cholesky"
    except LinAlgError:
        _fill(G, points, points, eps)  # the failed Cholesky overwrote part of G
        lu = lu_factor(G.T, overwrite_a=True, check_finite=False)
        if not np.all(np.isfinite(lu[0].diagonal())) or np.any(lu[0].diagonal() == 0.0):
            raise LinAlgError("the regularized Stokeslet matrix is singular to working precision") from None
        return lu_solve(lu, rhs, check_finite=False), "lu"


def mobility(resistance: np.ndarray, force: np.ndarray, torque: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The rigid motion (U, Omega) under a given force and torque: [U; Omega] = R^-1 [F; T].

    Parameters
    ----------
    resistance : ndarray, shape (6, 6)
        A resistance matrix (`Resistance.matrix`).
    force, torque : ndarray, shape (3,)
        External force and torque (about the matrix's reference point) on the body.

    Returns
    -------
    U, Omega : ndarray, shape (3,)
    """
    resistance = np.asarray(resistance, float)
    if resistance.shape != (6, 6):
        raise ValueError(f"resistance must be 6 x 6, got {resistance.shape}")
    motion = np.linalg.solve(resistance, np.concatenate([np.asarray(force, float).reshape(3),
                                                          np.asarray(torque, float).reshape(3)]))
    return motion[:3], motion[3:]


# --- Richardson extrapolation ---------------------------------------------------------------------------


def extrapolate(values, spacings, order: float = 1.0) -> np.ndarray:
    """Richardson extrapolation to zero spacing of values with error c_1 h^p + c_2 h^(p+1) + ...

    With k values at k spacings (any ratios), the polynomial value(h) = D + sum_{m=0}^{k-2} c_m h^(p+m)
    through all of them is fitted exactly and D returned: two spacings remove the h^p term, three also the
    h^(p+1) term.

    Parameters
    ----------
    values : array_like, shape (k, ...)
        Results at each spacing (any trailing shape, e.g. 6 x 6 matrices).
    spacings : array_like, shape (k,)
        The spacings, distinct and positive.
    order : float, optional
        p, the leading order (default 1, the regularized Stokeslet's).

    Returns
    -------
    ndarray, shape (...)
        The extrapolated value.
    """
    values = np.asarray(values, dtype=float)
    h = np.asarray(spacings, dtype=float).ravel()
    if len(h) != len(values) or len(h) < 1:
        raise ValueError(f"{len(values)} values but {len(h)} spacings")
    if np.any(~np.isfinite(h)) or np.any(h <= 0.0) or len(np.unique(h)) != len(h):
        raise ValueError(f"spacings must be distinct and positive, got {h}")
    _positive("order", order)
    if len(h) == 1:
        return values[0].copy()
    scale = h.max()
    columns = [np.ones_like(h)] + [(h / scale) ** (order + m) for m in range(len(h) - 1)]
    A = np.stack(columns, axis=1)
    coefficients = np.linalg.solve(A, values.reshape(len(h), -1))
    return coefficients[0].reshape(values.shape[1:])


# --- surface point sets ---------------------------------------------------------------------------------


def sphere_points(radius: float, spacing: float) -> tuple[np.ndarray, np.ndarray]:
    """A Fibonacci (golden-spiral) point set on a sphere centred at the origin, with equal-area weights.

    Parameters
    ----------
    radius : float
        The sphere's radius a (length units).
    spacing : float
        The nominal spacing h: N = round(4 pi a^2 / h^2) points (at least 12), each of area 4 pi a^2 / N.

    Returns
    -------
    points : ndarray, shape (N, 3)
    weights : ndarray, shape (N,)
        Sum exactly 4 pi a^2.
    """
    a = _positive("radius", radius)
    h = _positive("spacing", spacing)
    n = max(12, round(4.0 * np.pi * a * a / (h * h)))
    k = np.arange(n) + 0.5
    z = 1.0 - 2.0 * k / n
    rho = np.sqrt(1.0 - z * z)
    phi = np.pi * (3.0 - math.sqrt(5.0)) * k
    points = a * np.stack([rho * np.cos(phi), rho * np.sin(phi), z], axis=1)
    return points, np.full(n, 4.0 * np.pi * a * a / n)


def spheroid_points(a: float, b: float, spacing: float) -> tuple[np.ndarray, np.ndarray]:
    """Points on a prolate spheroid x^2/a^2 + (y^2 + z^2)/b^2 = 1 (axis along x), about `spacing` apart.

    Rings of constant x: the meridian (x, r) = (a cos t, b sin t), 0 <= t <= pi, is cut into
    n = max(2, round(meridian length / h)) bands of equal arc length; each band carries one ring at its
    arc-length midpoint with max(3, round(circumference / h)) points, equally spaced in azimuth (each
    ring turned by the golden angle against the last), each weighted by the band's exact area over its
    point count. The weights sum to the spheroid's area exactly.

    Parameters
    ----------
    a : float
        Semi-axis along x (length units), a >= b.
    b : float
        The equatorial radius (length units).
    spacing : float
        Nominal spacing h (length units).

    Returns
    -------
    points : ndarray, shape (N, 3)
    weights : ndarray, shape (N,)
        Area per point (length^2).
    """
    a = _positive("a", a)
    b = _positive("b", b)
    h = _positive("spacing", spacing)
    if b > a:
        raise ValueError(f"a prolate spheroid needs a >= b, got a = {a}, b = {b}")
    # arc length along the meridian, tabulated finely and inverted by interpolation
    t = np.linspace(0.0, np.pi, 20001)
    ds = np.sqrt((a * np.sin(t)) ** 2 + (b * np.cos(t)) ** 2)
    s = np.concatenate([[0.0], np.cumsum(0.5 * (ds[1:] + ds[:-1]) * np.diff(t))])
    bands = max(2, round(s[-1] / h))
    s_edges = np.linspace(0.0, s[-1], bands + 1)
    t_edges = np.interp(s_edges, s, t)
    t_mid = np.interp(0.5 * (s_edges[1:] + s_edges[:-1]), s, t)
    # band areas from x = a cos t (t from 0 to pi runs x from a down to -a)
    x_edges = a * np.cos(t_edges)
    cumulative = _zone_area(a, b, x_edges)
    areas = np.abs(np.diff(cumulative))
    golden = np.pi * (3.0 - math.sqrt(5.0))
    points, weights = [], []
    for k, (tm, area) in enumerate(zip(t_mid, areas)):
        r = b * np.sin(tm)
        m = max(3, round(2.0 * np.pi * r / h))
        phi = 2.0 * np.pi * np.arange(m) / m + golden * k
        points.append(np.stack([np.full(m, a * np.cos(tm)), r * np.cos(phi), r * np.sin(phi)], axis=1))
        weights.append(np.full(m, area / m))
    return np.concatenate(points), np.concatenate(weights)


def _zone_area(a: float, b: float, x: np.ndarray) -> np.ndarray:
    """Area of the prolate spheroid's surface with x-coordinate below x (exact; 0 at x = -a)."""
    x = np.asarray(x, float)
    if a == b:
        return 2.0 * np.pi * a * (x + a)
    e = math.sqrt(1.0 - (b / a) ** 2)

    def primitive(u):
        return 0.5 * (u * np.sqrt(1.0 - u * u) + np.arcsin(u))

    return 2.0 * np.pi * b * a / e * (primitive(np.clip(e * x / a, -e, e)) - primitive(-e))


def spheroid_area(a: float, b: float) -> float:
    """Total surface area of the prolate spheroid with semi-axes a (along x) >= b."""
    return float(_zone_area(_positive("a", a), _positive("b", b), np.array(a)))


def box_points(length: float, width: float, depth: float, spacing: float) -> tuple[np.ndarray, np.ndarray]:
    """Cell-centred grids on the six faces of a rectangular box (a bar or ribbon) centred at the origin.

    Each face's side of length s is cut into max(1, round(s / h)) equal cells (so cells are about h
    square, exactly when h divides the sides); the points are the cell centres, the weights the cell
    areas, which tile each face exactly.

    Parameters
    ----------
    length : float
        Extent along x (length units).
    width : float
        Extent along y.
    depth : float
        Extent along z.
    spacing : float
        Nominal spacing h.

    Returns
    -------
    points : ndarray, shape (N, 3)
    weights : ndarray, shape (N,)
        Sum 2 (L W + L D + W D) up to rounding.
    """
    sizes = np.array([_positive("length", length), _positive("width", width), _positive("depth", depth)])
    h = _positive("spacing", spacing)
    cells = [max(1, round(s / h)) for s in sizes]
    centres = [(np.arange(n) + 0.5) * s / n - 0.5 * s for n, s in zip(cells, sizes)]
    points, weights = [], []
    for normal in range(3):
        i, j = [k for k in range(3) if k != normal]
        u, v = np.meshgrid(centres[i], centres[j], indexing="ij")
        area = sizes[i] / cells[i] * sizes[j] / cells[j]
        for side in (-0.5, 0.5):
            face = np.empty((u.size, 3))
            face[:, i] = u.ravel()
            face[:, j] = v.ravel()
            face[:, normal] = side * sizes[normal]
            points.append(face)
            weights.append(np.full(u.size, area))
    return np.concatenate(points), np.concatenate(weights)
