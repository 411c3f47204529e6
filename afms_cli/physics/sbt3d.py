"""3D Stokes flow of a slender swimmer: a regularized Stokeslet line on its centreline and a sphere head.

The fluid is 3D Stokes flow, mu Lap u = grad p, div u = 0 (no inertia; unbounded, or above a no-slip
plane wall). The flagellum is a chain of straight bars of half-length l (physics.bar_joint) carrying a
force density f(s) on its centreline; the head is a sphere of radius R_H carrying a force F_H and a torque
T_H at its centre. The flow is the superposition of their singular solutions, and the bodies' rigid
velocities are asked of it (Galerkin on each bar, Faxen's laws on the head).

Slender-body theory (thesis Sec 2.2, Eq 4.2; Keller & Rubinow 1976, Johnson 1980). For a circular
section of radius a, the velocity of the centreline at arclength s of a filament of length L is

    8 pi mu u(s) = [(I + t t) ln(4 s (L - s) / a^2) + (I - 3 t t)] f(s)
                   + int [(I + R R / |R|^2) / |R| f(s') - (I + t t) / |s - s'| f(s)] ds'.      (KR)

It is a first-kind equation and ill posed: its symbol turns negative for modes shorter than about a, and
its solution goes unbounded as a discretisation refines (Goetz 2000; Tornberg & Shelley 2004). Here the
flow of f is that of the regularized Stokeslet of Cortez, Fauci & Medovikov (2005), blob
15 eps^4 / (8 pi (r^2 + eps^2)^(7/2)),

    8 pi mu G_eps(x) = [(r^2 + 2 eps^2) I + x x] / (r^2 + eps^2)^(3/2),

plus a local term. On a straight line, G_eps gives the centreline velocity
[(I + t t) ln(4 s (L - s) / eps^2) + 2 (I - t t)] f / (8 pi mu) + O(eps^2 / s^2), and the far field of
(KR); the local term Lambda f / (8 pi mu) makes the local constants (KR)'s:

    Lambda = lambda_t t t + lambda_n n n + lambda_z e_z e_z,
    lambda_t = 4 ln(eps / a_t) - 2,   lambda_n = 2 ln(eps / a_n) - 1,   lambda_z = 2 ln(eps / a_z) - 1,

with a_t, a_n, a_z the section's equivalent radii for axial motion, motion across it in the swimming
plane and out of it (a circle: all a; a rectangle: physics.sections, Batchelor 1970's inner problems).
The blob is eps = exp((1 + c) / 2) max(a_t, a_n, a_z) with c = LOCAL_SPLIT, so that every lambda >= c > 0:
the operator is then G_eps (positive semi-definite) plus a positive local part, a second-kind equation
that stays well posed as the bars and quadrature refine (its Galerkin matrix is symmetric positive
definite with eigenvalues bounded below by c / (8 pi mu) times the mass matrix's). The price is
that features shorter than eps are resolved as locally as RFT does; eps is exp(3/4) a = 2.12 a for a
circle. c = 0 (eps = sqrt(e) a, the regularized line alone, whose local constants are already (KR)'s)
is the first-kind limit: its condition number grows from 1e4 to 4e10 between 20 and 80 bars of a
cylinder of aspect 17, and its Cholesky fails at 160 (tests/physics/test_sbt3d.py). c = 0.5 keeps it
about N^2 and fits the closed forms best: prolate spheroids of aspect 10 / 20 within 0.4 / 0.06 %
(axial), 0.7 / 0.3 % (transverse), 2.0 / 1.2 % (rotation) at 80 bars, against 1.0 / 0.25, 0.8 / 0.4,
2.3 / 1.2 % at c = 1 and 3.0 / 0.9, 1.2 / 0.5, 2.8 / 1.6 % at c = 2.

The head (Rotne-Prager / Faxen, the first reflection): a sphere's exact flow is (1 + R_H^2/6 Lap) G F_H
plus the rotlet T_H x r / (8 pi mu r^3), and it moves by Faxen's laws U_H = F_H / (6 pi mu R_H)
+ (1 + R_H^2/6 Lap) u(x_H), Omega_H = T_H / (8 pi mu R_H^3) + curl u(x_H) / 2. The coupling uses the
flagellum's G_eps both ways, so the mobility matrix is symmetric.

The wall (optional): a no-slip plane z = 0 below the swimming plane z = h. Each Stokeslet gets Blake's
(1971) image system (a Stokeslet, a Stokes doublet and a source doublet at the mirror point), singular:
the images are 2h away, beyond the blobs when h is at least the largest blob (models.bar2d.case refuses
nearer walls: there the blurred force reaches through the wall and the mobility stops being positive
definite). The head's image is that of its Stokeslet only, the leading order of its wall correction
(Lorentz's 1 - 9 R_H / 16 h at the head itself); the images of its rotlet and doublet and the image's
vorticity at the head are left out: adding them by finite differences changed J^T R J of a swimmer by
1.3 % at h = 2 R_H (the nearest wall a case may have), 0.35 % at 4 R_H and 0.06 % at 8 R_H. Near a wall
the in-plane motion drives out-of-plane forces: the swimmer is held in its plane (v_z = 0, no rotation
about in-plane axes), and its in-plane resistance is the in-plane block of the inverse mobility.

Units: any consistent length unit with mu = 1 (a force computed for unit speed is a drag over mu).

This module owns the kernels (`regularized_stokeslet`, `regularized_laplacian`, `regularized_rotlet`,
`blake_image`), `local_coefficients`, `blob_size`, the chain's Galerkin mobility `mobility_matrix` and
`resistance_from_mobility`, the local (RFT) limit `local_mobility`, and `line_mobility` for an arbitrary
centreline (the rigid-body tests).
"""

from __future__ import annotations

import functools
import math

import numpy as np
from scipy.linalg import solve_triangular
from scipy.linalg.lapack import dpotrf

#: 1 / (8 pi), the 3D Stokeslet's factor (mu = 1).
INV_8PI = 1.0 / (8.0 * math.pi)
#: c of the module docstring: the smallest local coefficient, which keeps the operator second kind.
LOCAL_SPLIT = 0.5


def blob_size(a_t, a_n, a_z, split: float = LOCAL_SPLIT):
    """The regularization eps = exp((1 + c) / 2) max(a_t, a_n, a_z) (module docstring)."""
    return math.exp(0.5 * (1.0 + split)) * np.maximum(np.maximum(a_t, a_n), a_z)


def local_coefficients(blob, a_t, a_n, a_z):
    """(lambda_t, lambda_n, lambda_z) of the local term Lambda (module docstring), each like `blob`."""
    blob = np.asarray(blob, float)
    return (4.0 * np.log(blob / a_t) - 2.0, 2.0 * np.log(blob / a_n) - 1.0, 2.0 * np.log(blob / a_z) - 1.0)


def regularized_stokeslet(x: np.ndarray, blob2: np.ndarray) -> np.ndarray:
    """G_eps(x) with mu = 1, shape x.shape + (3,): velocity per unit force (module docstring).

    Parameters
    ----------
    x : ndarray, shape (..., 3)
        From the force to the target.
    blob2 : ndarray, broadcastable to x.shape[:-1]
        eps^2 of each pair.
    """
    r2 = np.einsum("...i,...i->...", x, x)
    d2 = r2 + blob2
    inv3 = 1.0 / (d2 * np.sqrt(d2))
    G = x[..., :, None] * x[..., None, :] * inv3[..., None, None]
    G += ((r2 + 2.0 * blob2) * inv3)[..., None, None] * np.eye(3)
    return INV_8PI * G


def regularized_laplacian(x: np.ndarray, blob2: np.ndarray) -> np.ndarray:
    """Lap G_eps(x), shape x.shape + (3,) (derived with sympy; eps -> 0 gives 2 (I / r^3 - 3 x x / r^5))."""
    r2 = np.einsum("...i,...i->...", x, x)
    d2 = r2 + blob2
    inv7 = 1.0 / (d2**3 * np.sqrt(d2))
    iso = (2.0 * r2 * r2 + 7.0 * blob2 * r2 - 10.0 * blob2 * blob2) * inv7
    dyad = -3.0 * (2.0 * r2 + 7.0 * blob2) * inv7
    return INV_8PI * (x[..., :, None] * x[..., None, :] * dyad[..., None, None] + iso[..., None, None] * np.eye(3))


def regularized_rotlet(x: np.ndarray, blob2: np.ndarray) -> np.ndarray:
    """c(r) with curl u / 2 = c(r) x cross f at x from a force f at the origin, shape x.shape[:-1].

    c = -(2 r^2 + 5 eps^2) / (16 pi (r^2 + eps^2)^(5/2)); eps -> 0 gives the rotlet's -1 / (8 pi r^3).
    """
    r2 = np.einsum("...i,...i->...", x, x)
    d2 = r2 + blob2
    return -0.5 * INV_8PI * (2.0 * r2 + 5.0 * blob2) / (d2 * d2 * np.sqrt(d2))


def blake_image(targets: np.ndarray, sources: np.ndarray) -> np.ndarray:
    """The image part of Blake's (1971) Stokeslet above the wall z = 0, mu = 1, shape (..., 3, 3).

    G_wall(x, y) = G(x - y) + blake_image(x, y): velocity at x (z > 0) of a unit force at y (z > 0),
    zero on z = 0. With Y = x - y*, y* = (y_1, y_2, -h), h = y_3, and D = diag(1, 1, -1):

        8 pi mu G_im_ij = -S_ij(Y) + 2 h D_jk d/dY_k [h Y_i / |Y|^3 - (delta_i3 / |Y| + Y_i Y_3 / |Y|^3)],

    S the Stokeslet I / r + x x / r^3. Singular at the mirror point, so only for z > 0.
    targets, sources : ndarray, shape (..., 3), broadcast against each other.
    """
    targets, sources = np.broadcast_arrays(targets, sources)
    h = sources[..., 2]
    Y = targets - sources * np.array([1.0, 1.0, -1.0])
    R2 = np.einsum("...i,...i->...", Y, Y)
    R = np.sqrt(R2)
    inv3, inv5 = 1.0 / (R2 * R), 1.0 / (R2 * R2 * R)
    eye = np.eye(3)
    YY = Y[..., :, None] * Y[..., None, :]
    S = eye / R[..., None, None] + YY * inv3[..., None, None]
    Y3 = Y[..., 2]
    e3 = eye[2]
    # d Phi_i / d Y_k for Phi_i = h Y_i / R^3 - delta_i3 / R - Y_i Y_3 / R^3
    dPhi = (h * inv3)[..., None, None] * eye - (3.0 * h * inv5)[..., None, None] * YY
    dPhi += e3[:, None] * (Y * inv3[..., None])[..., None, :]  # + delta_i3 Y_k / R^3
    dPhi -= (Y3 * inv3)[..., None, None] * eye  # - delta_ik Y_3 / R^3
    dPhi -= (Y * inv3[..., None])[..., :, None] * e3[None, :]  # - Y_i delta_3k / R^3
    dPhi += (3.0 * Y3 * inv5)[..., None, None] * YY  # + 3 Y_i Y_3 Y_k / R^5
    D = np.array([1.0, 1.0, -1.0])
    image = -S + 2.0 * h[..., None, None] * (dPhi * D[None, :])  # [i, k] -> D_jk: column k scaled, j = k
    return INV_8PI * image


def _scratch(workspace: dict | None, name: str, shape: tuple) -> np.ndarray:
    """A work array of the given shape: the workspace's (reused from call to call) or a new one.

    A caller that evaluates many states (models.bar2d.slender) keeps a dict, so that arrays of a few
    hundred kB are not allocated and freed at every evaluation: glibc returns such blocks to the system
    and page-faults them back, which made one evaluation 2-3 times slower (BENCHMARKS.md). Results do
    not depend on it.
    """
    if workspace is None:
        return np.empty(shape)
    array = workspace.get(name)
    if array is None or array.shape != shape:
        array = workspace[name] = np.empty(shape)
    return array


def _planar_stokeslet_matrix(points: np.ndarray, blob2: np.ndarray, workspace: dict | None = None) -> np.ndarray:
    """regularized_stokeslet's in-plane blocks between points (P, 2) in one plane, interleaved: (2P, 2P)."""
    n = points.shape[0]
    dx = _scratch(workspace, "dx", (n, n))
    dy = _scratch(workspace, "dy", (n, n))
    r2 = _scratch(workspace, "r2", (n, n))
    inv3 = _scratch(workspace, "inv3", (n, n))
    iso = _scratch(workspace, "iso", (n, n))
    np.subtract(points[:, None, 0], points[None, :, 0], out=dx)
    np.subtract(points[:, None, 1], points[None, :, 1], out=dy)
    np.multiply(dx, dx, out=r2)
    r2 += dy * dy
    np.add(r2, blob2, out=inv3)  # d2 = r^2 + eps^2
    np.multiply(inv3, np.sqrt(inv3), out=inv3)
    np.divide(INV_8PI, inv3, out=inv3)  # 1 / (8 pi d2^(3/2))
    np.add(r2, 2.0 * blob2, out=iso)
    iso *= inv3
    G = _scratch(workspace, "G", (n, 2, n, 2))
    np.multiply(dx * dx, inv3, out=G[:, 0, :, 0])
    G[:, 0, :, 0] += iso
    np.multiply(dy * dy, inv3, out=G[:, 1, :, 1])
    G[:, 1, :, 1] += iso
    np.multiply(dx * dy, inv3, out=G[:, 0, :, 1])
    G[:, 1, :, 0] = G[:, 0, :, 1]
    return G.reshape(2 * n, 2 * n)


@functools.lru_cache(maxsize=64)
def _gauss(points: int):
    """Gauss-Legendre nodes and weights on [-1, 1] (cached: read-only arrays)."""
    xi, w = np.polynomial.legendre.leggauss(points)
    xi.flags.writeable = False
    w.flags.writeable = False
    return xi, w


def _bar_modes(normals3: np.ndarray, half_length: float, xi: np.ndarray, weights: np.ndarray, full: bool):
    """V[i, k, a, :]: weight x mode a of bar i at its quadrature point k, shape (N, m, modes, 3).

    Modes (module docstring of mobility_matrix): uniform x, uniform y, the in-plane moment 3 s n / (2 l^3),
    and with `full` uniform z and the out-of-plane moment 3 s e_z / (2 l^3). A mode's coefficient is the
    bar's force or torque (about its midpoint), and its Galerkin test is the bar's rigid velocity.
    """
    bars, m = normals3.shape[0], xi.size
    modes = 5 if full else 3
    V = np.zeros((bars, m, modes, 3))
    uniform = 0.5 * weights  # l w_k / (2 l)
    moment = 1.5 * weights * xi / half_length  # l w_k 3 (l xi_k) / (2 l^3)
    V[:, :, 0, 0] = uniform
    V[:, :, 1, 1] = uniform
    V[:, :, 2, :] = moment[None, :, None] * normals3[:, None, :]
    if full:
        V[:, :, 3, 2] = uniform
        V[:, :, 4, 2] = moment
    return V


def mobility_matrix(centres: np.ndarray, tangents: np.ndarray, half_length: float, blobs: np.ndarray,
                    local: tuple, quadrature: int, head_centre: np.ndarray | None = None,
                    head_radius: float = 0.0, wall: bool = False, workspace: dict | None = None) -> np.ndarray:
    """The swimmer's Galerkin mobility M (symmetric positive definite): velocities = M wrenches.

    Unknowns, in-plane first: the head's (F_x, F_y, T_z) if it has one, each bar's (F_x, F_y, T_z); with
    a wall then also the head's (F_z, T_x, T_y) and each bar's (F_z, M) (M the moment of the bar's
    out-of-plane force about its midpoint). Each bar's force density is its uniform force / (2l) plus its
    moment's 3 s / (2 l^3) along n (or e_z); the rows are the matching rigid velocities (v_x, v_y, omega_z,
    ...), so a resistance R = M^-1 is in the body convention of models.bar2d (force on the fluid against
    the rigid motion).

    Parameters
    ----------
    centres : ndarray, shape (N, 3)
        Bar midpoints (z = h above a wall, 0 without).
    tangents : ndarray, shape (N, 3)
        Unit tangents (in the plane z = const).
    half_length : float
        l.
    blobs : ndarray, shape (N,)
        Each bar's eps (blob_size); a pair uses eps^2 = (eps_i^2 + eps_j^2) / 2.
    local : tuple of three ndarray, shape (N,)
        lambda_t, lambda_n, lambda_z of each bar (local_coefficients).
    quadrature : int
        Gauss points per bar.
    head_centre : ndarray, shape (3,), optional
    head_radius : float
    wall : bool
        A no-slip wall at z = 0 (Blake's images; module docstring).
    workspace : dict, optional
        Work arrays reused from call to call (`_scratch`); the result does not depend on it.

    Returns
    -------
    ndarray, shape (n, n): n = 3B (+ 2N + 3 with a wall), B the bodies. A new array.
    """
    bars = centres.shape[0]
    xi, w = _gauss(quadrature)
    normals = np.column_stack([-tangents[:, 1], tangents[:, 0], np.zeros(bars)])
    V = _bar_modes(normals, half_length, xi, w, wall)  # (N, m, modes, 3)
    modes = V.shape[2]
    points = centres[:, None, :] + (half_length * xi)[None, :, None] * tangents[:, None, :]  # (N, m, 3)
    P = points.reshape(-1, 3)
    blob2 = np.repeat(blobs**2, quadrature)
    pair2 = _scratch(workspace, "pair2", (blob2.size, blob2.size))
    np.add(blob2[:, None], blob2[None, :], out=pair2)
    pair2 *= 0.5
    dims = 3 if wall else 2
    if wall:
        G = regularized_stokeslet(P[:, None, :] - P[None, :, :], pair2) + blake_image(P[:, None, :], P[None, :, :])
        G = G.transpose(0, 2, 1, 3).reshape(P.shape[0] * 3, P.shape[0] * 3)
    else:  # in the plane z = const the in-plane and z components decouple: the 2 x 2 block only
        G = _planar_stokeslet_matrix(P[:, :2], pair2, workspace)
    Vflat = V[..., :dims].reshape(bars * quadrature, modes, dims)
    # M[i a, j b] = sum_{k, k', p, q} V[i k a p] G[i k p, j k' q] V[j k' b q]
    width = quadrature * dims
    Gb = G.reshape(bars, width, bars * width)  # rows (i; k p), columns (j k' q): a view
    Vb = V[..., :dims].transpose(0, 1, 3, 2).reshape(bars, width, modes)  # (i; k p; a)
    half = np.matmul(Vb.transpose(0, 2, 1), Gb, out=_scratch(workspace, "half", (bars, modes, bars * width)))
    half = half.reshape(bars * modes, bars, width).transpose(1, 0, 2)  # (j, i a, k' q), a view
    product = np.matmul(half, Vb, out=_scratch(workspace, "product", (bars, bars * modes, modes)))  # (j, i a, b)
    bar_block = _scratch(workspace, "bar_block", (bars * modes, bars * modes))
    np.copyto(bar_block.reshape(bars * modes, bars, modes), product.transpose(1, 0, 2))  # (i a, j b)
    _add_local(bar_block, tangents, normals, half_length, local, wall)
    has_head = head_centre is not None and head_radius > 0.0
    head_modes = (6 if wall else 3) if has_head else 0
    n_plane = 3 * (bars + (1 if has_head else 0))
    n = n_plane + (2 * bars + (3 if has_head else 0) if wall else 0)
    M = np.empty((n, n))
    if not wall:  # the unknowns in order: the head's 3, then the bars' (x, y, theta)
        M[head_modes:, head_modes:] = bar_block
        head_index = slice(0, head_modes)
        bar_index = slice(head_modes, n)
    else:
        index = _wall_unknown_index(bars, has_head)
        bar_index = index["bars"].ravel()
        head_index = index.get("head")
        M[np.ix_(bar_index, bar_index)] = bar_block
    if has_head:
        H = _head_rows(head_centre, head_radius, P, blob2, wall)  # (head_modes, m N, dims)
        cross = np.einsum("hpd,pad->hpa", H, Vflat).reshape(head_modes, bars, quadrature, modes).sum(axis=2)
        cross = cross.reshape(head_modes, bars * modes)
        head_self = _head_self(head_centre, head_radius, wall)
        if wall:
            M[np.ix_(head_index, bar_index)] = cross
            M[np.ix_(bar_index, head_index)] = cross.T
            M[np.ix_(head_index, head_index)] = head_self
        else:
            M[head_index, bar_index] = cross
            M[bar_index, head_index] = cross.T
            M[head_index, head_index] = head_self
    return M  # symmetric: V^T G V, and each coupling written both ways


def _wall_unknown_index(bars: int, has_head: bool) -> dict:
    """Positions of the unknowns in M with a wall (in-plane first; mobility_matrix's docstring). Without a
    wall they are in order: the head's 3, then each bar's (x, y, theta)."""
    h = 1 if has_head else 0
    bar_plane = 3 * h + np.arange(3 * bars).reshape(bars, 3)
    start = 3 * (bars + h)
    bar_extra = start + 3 * h + np.arange(2 * bars).reshape(bars, 2)
    index = {"bars": np.concatenate([bar_plane, bar_extra], axis=1)}  # modes x, y, theta, z, moment_z
    if has_head:  # F_x, F_y, T_z, F_z, T_x, T_y -> the head's order in _head_rows
        index["head"] = np.concatenate([np.arange(3), start + np.arange(3)])
    return index


def _add_local(bar_block: np.ndarray, tangents, normals, half_length, local, wall) -> None:
    """Add the local term's Galerkin block to bar_block (in place): bar-diagonal, lambda / (8 pi) on each
    mode's mass (analytic)."""
    lam_t, lam_n, lam_z = (np.asarray(c, float) for c in local)
    bars = tangents.shape[0]
    modes = 5 if wall else 3
    if not bar_block.flags.c_contiguous:
        raise ValueError("_add_local needs a C-contiguous bar block")
    step = bar_block.itemsize
    diagonal = np.lib.stride_tricks.as_strided(  # bar i's own (modes x modes) block, a writable view
        bar_block, shape=(bars, modes, modes), strides=((bars * modes + 1) * modes * step, bars * modes * step, step))
    t2, n2 = tangents[:, :2], normals[:, :2]
    uniform = INV_8PI / (2.0 * half_length)  # int (1 / 2l)^2 ds
    moment = INV_8PI * 1.5 / half_length**3  # int (3 s / 2 l^3)^2 ds
    Lam = lam_t[:, None, None] * t2[:, :, None] * t2[:, None, :] + lam_n[:, None, None] * n2[:, :, None] * n2[:, None, :]
    diagonal[:, :2, :2] += uniform * Lam
    diagonal[:, 2, 2] += moment * lam_n
    if wall:
        diagonal[:, 3, 3] += uniform * lam_z
        diagonal[:, 4, 4] += moment * lam_z


def _head_rows(centre, radius, points, blob2, wall) -> np.ndarray:
    """Each head unknown's velocity row against a unit force at each point, shape (modes, P, dims).

    Force rows: (1 + R^2/6 Lap) G_eps (Faxen), plus the Stokeslet's image with a wall; torque rows:
    curl / 2 of G_eps (regularized_rotlet). Order F_x, F_y, T_z (, F_z, T_x, T_y); dims 2 without a wall
    (the head and the points in one plane: only in-plane components), 3 with one.
    """
    x = centre[None, :] - points  # from each point to the head
    if not wall:
        return _planar_head_rows(x[:, :2], radius, blob2)
    K = regularized_stokeslet(x, blob2) + (radius**2 / 6.0) * regularized_laplacian(x, blob2)
    K = K + blake_image(np.broadcast_to(centre, points.shape), points)
    c = regularized_rotlet(x, blob2)
    eye = np.eye(3)

    def torque_row(axis):  # Omega . e = c (x cross f) . e = c f . (e cross x)
        return c[:, None] * np.cross(eye[axis][None, :], x)

    return np.stack([K[:, 0, :], K[:, 1, :], torque_row(2), K[:, 2, :], torque_row(0), torque_row(1)])


def _planar_head_rows(x: np.ndarray, radius: float, blob2: np.ndarray) -> np.ndarray:
    """_head_rows in one plane, shape (3, P, 2): the in-plane parts of (1 + R^2/6 Lap) G_eps and of the rotlet."""
    r2 = x[:, 0] ** 2 + x[:, 1] ** 2
    d2 = r2 + blob2
    root = np.sqrt(d2)
    inv3 = 1.0 / (d2 * root)
    inv5 = inv3 / d2
    inv7 = inv5 / d2
    faxen = radius**2 / 6.0
    iso = (r2 + 2.0 * blob2) * inv3 + faxen * (2.0 * r2 * r2 + 7.0 * blob2 * r2 - 10.0 * blob2 * blob2) * inv7
    dyad = inv3 - faxen * 3.0 * (2.0 * r2 + 7.0 * blob2) * inv7
    c = -0.5 * (2.0 * r2 + 5.0 * blob2) * inv5  # regularized_rotlet x 8 pi
    rows = np.empty((3, x.shape[0], 2))
    rows[0, :, 0] = iso + dyad * x[:, 0] ** 2
    rows[0, :, 1] = rows[1, :, 0] = dyad * x[:, 0] * x[:, 1]
    rows[1, :, 1] = iso + dyad * x[:, 1] ** 2
    rows[2, :, 0] = -c * x[:, 1]  # (e_z cross x) = (-x_y, x_x)
    rows[2, :, 1] = c * x[:, 0]
    return INV_8PI * rows


def _head_self(centre, radius, wall) -> np.ndarray:
    """The head's self-mobility: 1 / (6 pi R) and 1 / (8 pi R^3), plus its Stokeslet image with a wall."""
    modes = 6 if wall else 3
    M = np.zeros((modes, modes))
    translation = 1.0 / (6.0 * math.pi * radius)
    rotation = 1.0 / (8.0 * math.pi * radius**3)
    force_rows = [0, 1, 3] if wall else [0, 1]
    for k in force_rows:
        M[k, k] = translation
    for k in ([2, 4, 5] if wall else [2]):
        M[k, k] = rotation
    if wall:
        image = blake_image(centre, centre)  # (3, 3), regular at the head itself (Faxen's leading order)
        components = [0, 1, 2]
        M[np.ix_(force_rows, force_rows)] += image[np.ix_(components, components)]
    return M


def in_plane_factor(M: np.ndarray, in_plane: int) -> np.ndarray:
    """Lower Cholesky factor C of the in-plane mobility: (M^-1)_pp = (C C^T)^-1.

    Without out-of-plane unknowns that block is M itself; with them (a wall) it is the Schur complement
    M_pp - M_po M_oo^-1 M_op, the mobility of the in-plane wrenches when the out-of-plane velocities are
    held at zero. Raises numpy.linalg.LinAlgError if M is not positive definite.
    """
    if M.shape[0] > in_plane:
        outer = _cholesky_lower(M[in_plane:, in_plane:])
        coupling = solve_triangular(outer, M[in_plane:, :in_plane], lower=True, check_finite=False)
        M = M[:in_plane, :in_plane] - coupling.T @ coupling
    return _cholesky_lower(M[:in_plane, :in_plane])


def _cholesky_lower(matrix: np.ndarray) -> np.ndarray:
    """LAPACK's dpotrf on the lower triangle (the upper one is zeroed), without scipy's wrapper checks."""
    factor, info = dpotrf(matrix, lower=1, clean=1, overwrite_a=0)
    if info != 0:
        raise np.linalg.LinAlgError(f"the mobility matrix is not positive definite (dpotrf info {info})")
    return factor


def resistance_from_mobility(M: np.ndarray, in_plane: int) -> np.ndarray:
    """The in-plane resistance: the leading (in_plane x in_plane) block of M^-1, symmetric by construction.

    Raises numpy.linalg.LinAlgError if M is not positive definite.
    """
    return projected_resistance(in_plane_factor(M, in_plane), np.eye(in_plane))


def projected_resistance(factor: np.ndarray, J: np.ndarray) -> np.ndarray:
    """J^T R J for R = (C C^T)^-1 and C = in_plane_factor(...): the Gram matrix of C^-1 J (n_q x n_q).

    One triangular solve with J's columns instead of R's: symmetric positive (semi-)definite by construction.
    """
    X = solve_triangular(factor, J, lower=True, check_finite=False)
    return X.T @ X


def local_mobility(tangents: np.ndarray, half_length: float, c_par: np.ndarray, c_perp: np.ndarray,
                   head_radius: float = 0.0) -> np.ndarray:
    """The local limit: RFT's bars (drag per length c_par, c_perp) and Stokes' sphere, no interaction.

    The same unknowns and rows as mobility_matrix without a wall: block diagonal, each bar's
    [2l (c_par t t + c_perp n n), (2/3) c_perp l^3]^-1 (Eq B.6 corrected, NOTES.md), the head's
    [6 pi R, 6 pi R, 8 pi R^3]^-1 (Eq 4.40).
    """
    bars = tangents.shape[0]
    has_head = head_radius > 0.0
    n = 3 * (bars + (1 if has_head else 0))
    M = np.zeros((n, n))
    offset = 0
    if has_head:
        M[0, 0] = M[1, 1] = 1.0 / (6.0 * math.pi * head_radius)
        M[2, 2] = 1.0 / (8.0 * math.pi * head_radius**3)
        offset = 3
    t, nrm = tangents[:, :2], np.column_stack([-tangents[:, 1], tangents[:, 0]])
    blocks = (t[:, :, None] * t[:, None, :] / c_par[:, None, None]
              + nrm[:, :, None] * nrm[:, None, :] / c_perp[:, None, None]) / (2.0 * half_length)
    rows = offset + 3 * np.arange(bars)
    for a in range(2):
        for b in range(2):
            M[rows + a, rows + b] = blocks[:, a, b]
    M[rows + 2, rows + 2] = 1.5 / (c_perp * half_length**3)
    return M


def line_mobility(nodes: np.ndarray, radii_t, radii_n, radii_z, quadrature: int,
                  split: float = LOCAL_SPLIT) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """mobility_matrix for a straight polyline of equal segments with each segment's equivalent radii.

    For the rigid-body tests (a spheroid's radius varies along it): nodes (N + 1, 3) equally spaced along
    x in the plane z = 0; radii per segment, shape (N,). Returns (M, centres, tangents).
    """
    nodes = np.asarray(nodes, float)
    centres = 0.5 * (nodes[1:] + nodes[:-1])
    steps = nodes[1:] - nodes[:-1]
    half = 0.5 * np.linalg.norm(steps, axis=1)
    if not np.allclose(half, half[0]):
        raise ValueError("line_mobility needs equal segments")
    tangents = steps / (2.0 * half[:, None])
    blobs = blob_size(radii_t, radii_n, radii_z, split)
    local = local_coefficients(blobs, radii_t, radii_n, radii_z)
    return mobility_matrix(centres, tangents, float(half[0]), blobs, local, quadrature), centres, tangents
