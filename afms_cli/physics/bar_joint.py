"""The bar-joint swimmer of Sec 4.4 in reduced coordinates: kinematics, resistance, rates, Jacobian.

A swimmer is a head (centre H = (x_0, y_0), radius R_H, possibly 0) and N rigid bars of length 2l, bar 1
rigidly fixed to the head (Eq 4.33), bar i+1 starting where bar i ends (Eq 4.32). Its configuration is
fully given by the N + 2 reduced coordinates

    q = (x_0, y_0, theta_1, ..., theta_N),

the head angle being theta_1. Bar i's midpoint is (Eq 4.22 evaluated along the chain)

    m_i = H + sum_j c_ij e(theta_j),   c_ij = 2l (j < i), l (j = i), 0 (j > i), plus R_H for j = 1,

with e(theta) = (cos theta, sin theta) the tangent t and n = (-sin theta, cos theta) the normal. The
velocities of the bars are linear in q_dot, m_i_dot = G_i(q) q_dot (G_i is 2 x (N+2)). The overdamped
balance of the whole swimmer (Eq 4.30/4.31) and of the part before each joint (Eq 4.36/4.37), with the
constraints of Eq 4.32-4.34, is the same set of equations as the principle of virtual power in q:

    A(q) q_dot = b(q, t),
    A = sum_i G_i^T R_i G_i + sum_i r_i e_i e_i^T + c_H G_H^T G_H + c_HR e_1 e_1^T + (eta/E) K_el,
    b = -K_el q + (F_x, F_y, tau, 0, ...) + sum_i G_i^T R_i u_i + c_H G_H^T u_H,

where R_i = 2l (c_par t t^T + c_perp n n^T) is bar i's translational resistance, r_i = (2/3) c_perp l^3
its rotational one about its midpoint (NOTES.md, corrected Eq B.6), u_i the background flow at its
midpoint (Eq B.21/B.22), and K_el the tridiagonal joint stiffness of Eq 4.35 (spring k_i = E (I_i +
I_i+1) / 2 / (2l) between theta_i and theta_i+1; the Kelvin-Voigt part acts on the rates). A is symmetric
positive definite (a sum of dissipations). tests/test_bar2d.py checks this form against the full
(3N+3) system of Eq 4.38 (physics.bar_joint_full) term by term.

Every function is pure and takes any consistent units; the solver passes the dimensionless values of
Appendix C (lengths / l, time * f, forces / (l^2 f mu)).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class BarChain:
    """Constant properties of a bar-joint swimmer (any consistent units).

    Attributes
    ----------
    half_length : float
        l (each bar is 2l long).
    head_radius : float
        R_H (0: headless; H is then the driven end of bar 1).
    c_par, c_perp : ndarray, shape (N,)
        Drag per unit length of each bar.
    head_drag, head_rotational_drag : float
        c_H and c_HR of Eq 4.27.
    stiffness : ndarray, shape (N - 1,)
        Joint springs k_i = E (I_i + I_i+1) / (4 l) of Eq 4.35.
    damping : ndarray, shape (N - 1,)
        Kelvin-Voigt joint dampers eta (I_i + I_i+1) / (4 l) of Eq 4.35.
    """

    half_length: float
    head_radius: float
    c_par: np.ndarray
    c_perp: np.ndarray
    head_drag: float
    head_rotational_drag: float
    stiffness: np.ndarray
    damping: np.ndarray

    @property
    def bars(self) -> int:
        return int(self.c_par.size)

    @property
    def lever(self) -> np.ndarray:
        """c_ij, shape (N, N): the lever of theta_j in bar i's midpoint."""
        return lever_matrix(self.bars, self.half_length, self.head_radius)

    @property
    def joint_stiffness_matrix(self) -> np.ndarray:
        """K_el, shape (N+2, N+2): -K_el q is the generalised elastic force (Eq 4.35)."""
        return chain_laplacian(self.stiffness, self.bars)

    @property
    def joint_damping_matrix(self) -> np.ndarray:
        """The Kelvin-Voigt counterpart of K_el, shape (N+2, N+2)."""
        return chain_laplacian(self.damping, self.bars)


def lever_matrix(bars: int, half_length: float, head_radius: float) -> np.ndarray:
    """c_ij of the module docstring, shape (N, N): 2l below the diagonal, l on it, R_H added in column 1."""
    lever = np.tril(np.full((bars, bars), 2.0 * half_length), -1) + np.eye(bars) * half_length
    lever[:, 0] += head_radius
    return lever


def chain_laplacian(weights: np.ndarray, bars: int) -> np.ndarray:
    """Weighted path Laplacian on theta_1..theta_N, embedded in (N+2) x (N+2) (zero on x_0, y_0).

    Parameters
    ----------
    weights : ndarray, shape (N - 1,)
        Weight of the joint between bars i and i+1.
    """
    matrix = np.zeros((bars + 2, bars + 2))
    index = np.arange(bars - 1) + 2
    matrix[index, index] += weights
    matrix[index + 1, index + 1] += weights
    matrix[index, index + 1] -= weights
    matrix[index + 1, index] -= weights
    return matrix


def frames(theta: np.ndarray):
    """Tangents t_i and normals n_i of the bars, each shape (N, 2)."""
    c, s = np.cos(theta), np.sin(theta)
    return np.stack([c, s], axis=1), np.stack([-s, c], axis=1)


def midpoints(q: np.ndarray, lever: np.ndarray) -> np.ndarray:
    """Bar midpoints m_i, shape (N, 2), Eq 4.22 along the chain."""
    tangent, _ = frames(q[2:])
    return q[:2] + lever @ tangent


def nodes(q: np.ndarray, half_length: float, head_radius: float) -> np.ndarray:
    """The centreline's joints, root (joint 0) to tip (joint N), shape (N + 1, 2)."""
    tangent, _ = frames(q[2:])
    root = q[:2] + head_radius * tangent[0]
    steps = np.vstack([np.zeros((1, 2)), np.cumsum(2.0 * half_length * tangent, axis=0)])
    return root + steps


def velocity_maps(q: np.ndarray, lever: np.ndarray) -> np.ndarray:
    """G_i, shape (N, 2, N+2): bar i's midpoint velocity is G_i q_dot."""
    bars = lever.shape[0]
    _, normal = frames(q[2:])
    G = np.empty((bars, 2, bars + 2))
    G[:, :, 0] = (1.0, 0.0)
    G[:, :, 1] = (0.0, 1.0)
    G[:, :, 2:] = lever[:, None, :] * normal.T[None, :, :]
    return G


def bar_resistance(theta: np.ndarray, c_par: np.ndarray, c_perp: np.ndarray, half_length: float) -> np.ndarray:
    """R_i = 2l (c_par t t^T + c_perp n n^T), shape (N, 2, 2) (NOTES.md's corrected Eq B.6, A11..A22)."""
    tangent, _ = frames(theta)
    outer = tangent[:, :, None] * tangent[:, None, :]
    return 2.0 * half_length * (c_perp[:, None, None] * np.eye(2) + (c_par - c_perp)[:, None, None] * outer)


@dataclass(frozen=True)
class Flow:
    """Background flow sampled on the swimmer at one instant (Eq B.21/B.22).

    Attributes
    ----------
    bars : ndarray, shape (N, 2)
        u at each bar's midpoint.
    bars_gradient : ndarray, shape (N, 2, 2)
        du_a/dx_b there (used by the Jacobian only).
    head, head_gradient : ndarray, shapes (2,) and (2, 2)
    """

    bars: np.ndarray
    bars_gradient: np.ndarray
    head: np.ndarray
    head_gradient: np.ndarray


@dataclass(frozen=True)
class Prepared:
    """A chain's constant matrices, computed once per integration (see `prepare`)."""

    chain: BarChain
    lever: np.ndarray  # c_ij, (N, N)
    stiffness_matrix: np.ndarray  # K_el, (N+2, N+2)
    damping_matrix: np.ndarray  # C_el, (N+2, N+2)
    perp: np.ndarray  # 2l c_perp_i, (N,)
    excess: np.ndarray  # 2l (c_par_i - c_perp_i), (N,)
    perp_gram: np.ndarray  # C^T diag(2l c_perp) C, (N, N)
    perp_column: np.ndarray  # (2l c_perp) @ C, (N,)
    rotation: np.ndarray  # r_i = (2/3) c_perp_i l^3, (N,)


def prepare(chain: BarChain) -> Prepared:
    """The constant parts of A(q): the lever, K_el, C_el and the c_perp Gram matrix of the lever."""
    l = chain.half_length
    lever = chain.lever
    perp = 2.0 * l * chain.c_perp
    return Prepared(chain, lever, chain.joint_stiffness_matrix, chain.joint_damping_matrix, perp,
                    2.0 * l * (chain.c_par - chain.c_perp), lever.T @ (perp[:, None] * lever), perp @ lever,
                    (2.0 / 3.0) * chain.c_perp * l**3)


@dataclass(frozen=True)
class Assembly:
    """The linear system A q_dot = b at one state."""

    matrix: np.ndarray
    rhs: np.ndarray


def assemble(prepared: Prepared, q: np.ndarray, force: np.ndarray, flow: Flow | None) -> Assembly:
    """A(q) and b(q, t) of the module docstring, by blocks.

    With R_i = p_i I + e_i t_i t_i^T (p_i = 2l c_perp_i, e_i = 2l (c_par_i - c_perp_i)) and
    S_ij = t_i . n_j, the blocks of sum_i G_i^T R_i G_i are
        xx: sum_i R_i,
        x theta_j: (p C)_j n_j + sum_i c_ij e_i S_ij t_i,
        theta_j theta_k: (n_j . n_k) (C^T diag(p) C)_jk + ((C o S)^T diag(e) (C o S))_jk,
    the first of which is constant (precomputed by `prepare`).

    Parameters
    ----------
    prepared : Prepared
    q : ndarray, shape (N+2,)
    force : ndarray, shape (3,)
        Head force (F_x, F_y) at the head centre and head torque tau (Eq 4.31's F_0, about H).
    flow : Flow or None

    Returns
    -------
    Assembly
    """
    chain = prepared.chain
    n = chain.bars + 2
    theta = q[2:]
    c, s = np.cos(theta), np.sin(theta)
    e, C = prepared.excess, prepared.lever
    S = s[:, None] * c[None, :] - c[:, None] * s[None, :]  # S_ij = t_i . n_j
    Q = C * S
    eQ = e[:, None] * Q
    matrix = np.empty((n, n))
    ec, es = e * c, e * s
    sum_p = prepared.perp.sum()
    matrix[0, 0] = sum_p + ec @ c
    matrix[1, 1] = sum_p + es @ s
    matrix[0, 1] = matrix[1, 0] = ec @ s
    column = prepared.perp_column
    matrix[0, 2:] = matrix[2:, 0] = -column * s + c @ eQ
    matrix[1, 2:] = matrix[2:, 1] = column * c + s @ eQ
    matrix[2:, 2:] = prepared.perp_gram * (np.outer(c, c) + np.outer(s, s)) + Q.T @ eQ
    diagonal = np.arange(2, n)
    matrix[diagonal, diagonal] += prepared.rotation  # bar rotation about its midpoint (corrected Eq B.6, A33)
    matrix[0, 0] += chain.head_drag  # Eq 4.27
    matrix[1, 1] += chain.head_drag
    matrix[2, 2] += chain.head_rotational_drag
    matrix += prepared.damping_matrix  # Eq 4.35, Kelvin-Voigt part
    rhs = -(prepared.stiffness_matrix @ q)  # Eq 4.35, elastic part
    rhs[:3] += force
    if flow is not None:  # Eq B.21/B.22: sum_i G_i^T R_i u_i + c_H u_H
        u = flow.bars
        along = c * u[:, 0] + s * u[:, 1]
        Ru = prepared.perp[:, None] * u + (e * along)[:, None] * np.stack([c, s], axis=1)
        rhs[:2] += Ru.sum(axis=0) + chain.head_drag * flow.head
        lifted = C.T @ Ru
        rhs[2:] += -s * lifted[:, 0] + c * lifted[:, 1]
    return Assembly(matrix, rhs)


def rates(chain: BarChain, q: np.ndarray, force: np.ndarray, flow: Flow | None = None) -> np.ndarray:
    """q_dot = A(q)^-1 b(q, t), shape (N+2,)."""
    system = assemble(prepare(chain), q, force, flow)
    return np.linalg.solve(system.matrix, system.rhs)


def resistance_by_bars(chain: BarChain, q: np.ndarray) -> np.ndarray:
    """sum_i G_i^T R_i G_i + rotation + head terms, built bar by bar (the plain form, for checking)."""
    lever = chain.lever
    G = velocity_maps(q, lever)
    R = bar_resistance(q[2:], chain.c_par, chain.c_perp, chain.half_length)
    matrix = np.einsum("iak,iab,ibm->km", G, R, G)
    diagonal = np.arange(chain.bars) + 2
    matrix[diagonal, diagonal] += (2.0 / 3.0) * chain.c_perp * chain.half_length**3
    matrix[0, 0] += chain.head_drag
    matrix[1, 1] += chain.head_drag
    matrix[2, 2] += chain.head_rotational_drag
    return matrix + chain.joint_damping_matrix


def residual_jacobian(prepared: Prepared, q: np.ndarray, q_dot: np.ndarray, flow: Flow | None) -> np.ndarray:
    """d r / d q at fixed q_dot, for r(q, q_dot) = b(q, t) - A(q) q_dot; shape (N+2, N+2).

    The Jacobian of the rates is then d q_dot / d q = A^-1 (d r / d q). Analytic, by blocks like
    `assemble`: the elastic term is linear (-K_el); the geometric terms come from dn_i/dtheta_i = -t_i
    and dR_i/dtheta_i = e_i (n_i t_i^T + t_i n_i^T), acting on the drag f_i = R_i w_i of each bar
    (w_i = v_i - u_i its slip) and on w_i itself; the flow adds its gradient at the midpoints.
    """
    chain, C = prepared.chain, prepared.lever
    bars = chain.bars
    theta, theta_dot = q[2:], q_dot[2:]
    c, s = np.cos(theta), np.sin(theta)
    tangent = np.stack([c, s], axis=1)
    normal = np.stack([-s, c], axis=1)
    p, e = prepared.perp, prepared.excess
    # bar velocities v_i = H_dot + sum_j c_ij theta_dot_j n_j, slips w_i and drags f_i = R_i w_i
    velocity = q_dot[:2] + C @ (theta_dot[:, None] * normal)
    slip = velocity - (flow.bars if flow is not None else 0.0)
    along = np.sum(tangent * slip, axis=1)
    across = np.sum(normal * slip, axis=1)
    drag = p[:, None] * slip + (e * along)[:, None] * tangent

    jac = -prepared.stiffness_matrix.copy()
    index = np.arange(bars) + 2
    # d(G^T f)/d theta_k: rows theta_k only, -c_ik t_k . f_i
    lifted = C.T @ drag
    jac[index, index] += c * lifted[:, 0] + s * lifted[:, 1]
    # dR_i/dtheta_i w_i = g_i: rows x, y get -g_i, rows theta_j get -c_ij n_j . g_i
    g = e[:, None] * (normal * along[:, None] + tangent * across[:, None])
    jac[:2, 2:] -= g.T
    jac[2:, 2:] -= C.T * (normal @ g.T)
    # dw_i/dtheta_k = -c_ik theta_dot_k t_k, through G_i^T R_i
    S = s[:, None] * c[None, :] - c[:, None] * s[None, :]  # S_ij = t_i . n_j
    Z = C * (c[:, None] * c[None, :] + s[:, None] * s[None, :])  # c_ik t_i . t_k
    eZ = e[:, None] * Z
    jac[:2, 2:] += theta_dot[None, :] * (prepared.perp_column[None, :] * tangent.T + tangent.T @ eZ)
    jac[2:, 2:] += theta_dot[None, :] * (S.T * prepared.perp_gram + (C * S).T @ eZ)
    if flow is not None and np.any(flow.bars_gradient):
        # du_i/dq = grad u(m_i) G_i enters w_i with a minus sign: + sum_i G_i^T R_i grad u_i G_i
        G = velocity_maps(q, C)
        R = bar_resistance(theta, chain.c_par, chain.c_perp, chain.half_length)
        RgradG = np.einsum("iab,ibc,ick->iak", R, flow.bars_gradient, G)
        jac += G.reshape(2 * bars, -1).T @ RgradG.reshape(2 * bars, -1)
    if flow is not None:
        jac[:2, :2] += chain.head_drag * flow.head_gradient
    return jac


def fluid_force(prepared: Prepared, q: np.ndarray, q_dot: np.ndarray, flow: Flow | None = None) -> np.ndarray:
    """The total force the fluid exerts on the swimmer, shape (2,).

    -sum_i R_i w_i - c_H (H_dot - u_H), w_i = v_i - u_i the slip of bar i's midpoint (Eq 4.27, corrected
    Eq B.6; a bar's rotation about its midpoint adds a torque, no force). For a swimmer held at x (a
    tethered root) it is minus the force that holds it.

    Parameters
    ----------
    prepared : Prepared
    q, q_dot : ndarray, shape (N+2,)
        State and its rate.
    flow : Flow or None

    Returns
    -------
    ndarray, shape (2,)
        (F_x, F_y), in the units of the chain's drag times a speed.
    """
    chain = prepared.chain
    theta, theta_dot = q[2:], q_dot[2:]
    tangent, normal = frames(theta)
    velocity = q_dot[:2] + prepared.lever @ (theta_dot[:, None] * normal)
    slip = velocity - (flow.bars if flow is not None else 0.0)
    along = np.sum(tangent * slip, axis=1)
    drag = prepared.perp[:, None] * slip + (prepared.excess * along)[:, None] * tangent  # R_i w_i
    head_slip = q_dot[:2] - (flow.head if flow is not None else 0.0)
    return -drag.sum(axis=0) - chain.head_drag * head_slip


def dissipation(chain: BarChain, q: np.ndarray, q_dot: np.ndarray, flow: Flow | None = None) -> tuple[float, float]:
    """Power dissipated in the fluid and in the Kelvin-Voigt joints, each >= 0.

    Returns
    -------
    fluid, material : float
        sum_i (w_i . R_i w_i + r_i theta_dot_i^2) + c_H |H_dot - u_H|^2 + c_HR theta_dot_1^2, and
        q_dot . C_el q_dot.
    """
    G = velocity_maps(q, chain.lever)
    R = bar_resistance(q[2:], chain.c_par, chain.c_perp, chain.half_length)
    slip = np.einsum("iak,k->ia", G, q_dot) - (flow.bars if flow is not None else 0.0)
    head_slip = q_dot[:2] - (flow.head if flow is not None else 0.0)
    fluid = (np.einsum("ia,iab,ib->", slip, R, slip)
             + np.sum((2.0 / 3.0) * chain.c_perp * chain.half_length**3 * q_dot[2:] ** 2)
             + chain.head_drag * head_slip @ head_slip + chain.head_rotational_drag * q_dot[2] ** 2)
    material = q_dot @ chain.joint_damping_matrix @ q_dot
    return float(fluid), float(material)


def elastic_energy(chain: BarChain, q: np.ndarray) -> float:
    """Energy stored in the joint springs, q . K_el q / 2 (Eq 4.35)."""
    return float(0.5 * q @ chain.joint_stiffness_matrix @ q)


def straight_state(bars: int, angle: float = 0.0, head=(0.0, 0.0)) -> np.ndarray:
    """q of a straight swimmer with its head at `head`, pointing along `angle` (rad) from head to tip."""
    return np.concatenate([np.asarray(head, float), np.full(bars, float(angle))])
