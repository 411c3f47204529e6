"""The full (3N+3) linear system of the bar-joint model, Eq 4.38, exactly as Appendix B writes it.

The flagellum is cut into N rigid bars of length 2l joined by viscoelastic torsion springs
(Sec 4.4); bar 1 is rigidly attached to the head. At one instant the velocities

    q = [xdot_0, ydot_0, thetadot_0, xdot_1, ydot_1, thetadot_1, ..., xdot_N, ydot_N, thetadot_N]

(head centre first, then the midpoint velocity and angular rate of bars 1..N, Eq B.1-B.3) solve

    [A0   A ]       [-F0]     3 rows      whole-swimmer force/torque balance about the origin
    [0    TV]  q =  [ 0 ]     2(N-1) rows joint velocity constraints
    [-I   B ]       [ 0 ]     3 rows      head - bar 1 rigid constraint
    [D0   D ]       [ FE]     N-1 rows    moment balance of the part before each joint

(Eq 4.31, 4.34, 4.37 combined in Eq 4.38). The blocks follow Eq B.4-B.22 with the corrections of
shared/spec/NOTES.md: the components of A_i (Eq B.6), "j < i" in Eq B.14, the head centre
(x_0, y_0) in Eq B.20, /(2l) and u_jx, u_jy inside the sums of Eq B.22, and the Kelvin-Voigt term
of Eq 4.35 acting on the rates.

With a background flow (Eq B.21, B.22) bar j sees a uniform flow u_j (the value at its midpoint)
over its whole length and the head sees u_0. Eq B.21 as printed sums A_i u_i over the bars only;
the head's share -A_0 u_0 is included here too (Eq B.22 carries the head's u_0 terms, and without
it a swimmer could not drift with a uniform flow).

This is the reference route: it builds the dense matrix block by block for clarity. Any
consistent units may be used (SI or the dimensionless ones of Appendix C).
"""

from __future__ import annotations

import numpy as np

__all__ = [
    "bar_resistance_matrices",
    "full_system",
    "head_resistance_matrix",
    "solve_full",
]


def bar_resistance_matrices(bar_x, bar_y, bar_angle, half_length, c_par, c_perp):
    """Fluid resistive matrices A_i of the bars, Eq 4.26 with the corrected Eq B.6.

    F_flu_i = A_i Xdot_i is the fluid force (x, y) and the fluid torque about the origin on bar i
    moving with midpoint velocity (xdot_i, ydot_i) and angular rate thetadot_i in a fluid at rest.

    Parameters
    ----------
    bar_x, bar_y : array_like, shape (N,)
        Midpoint coordinates of the bars [length].
    bar_angle : array_like, shape (N,)
        Angle theta_i of each bar, anticlockwise from the x-axis [rad].
    half_length : float
        Half-length l of a bar [length].
    c_par, c_perp : array_like, shape (N,)
        Tangential and normal drag per unit length of each bar [force time / length^2], positive.

    Returns
    -------
    ndarray, shape (N, 3, 3)
        A_i; rows (force x, force y, torque about the origin), columns (xdot_i, ydot_i, thetadot_i).
    """
    x = np.asarray(bar_x, float)
    y = np.asarray(bar_y, float)
    c = np.cos(np.asarray(bar_angle, float))
    s = np.sin(np.asarray(bar_angle, float))
    c_par = np.asarray(c_par, float)
    c_perp = np.asarray(c_perp, float)
    length = 2.0 * half_length

    a = np.zeros((x.size, 3, 3))
    # Eq B.6 (NOTES.md): force = -2l (c_par t t^T + c_perp n n^T) V_mid, t = (c, s), n = (-s, c)
    a[:, 0, 0] = -length * (c_par * c**2 + c_perp * s**2)  # A_i11
    a[:, 1, 1] = -length * (c_par * s**2 + c_perp * c**2)  # A_i22
    a[:, 0, 1] = -length * (c_par - c_perp) * s * c  # A_i12
    a[:, 1, 0] = a[:, 0, 1]  # A_i21
    # A_i13 = A_i23 = 0: a bar spinning about its midpoint feels no net force.
    # Torque about the origin of the translational drag, x F_y - y F_x (Eq 4.26's P x f):
    a[:, 2, 0] = x * a[:, 1, 0] - y * a[:, 0, 0]  # A_i31
    a[:, 2, 1] = x * a[:, 1, 1] - y * a[:, 0, 1]  # A_i32
    # Spin about the midpoint: -int_0^2l c_perp (s - l)^2 ds = -(2/3) c_perp l^3
    a[:, 2, 2] = -(2.0 / 3.0) * c_perp * half_length**3  # A_i33
    return a


def head_resistance_matrix(head_x, head_y, head_drag, head_rotational_drag):
    """Fluid resistive matrix A_0 of the head, Eq 4.27 / B.7.

    Parameters
    ----------
    head_x, head_y : float
        Head centre (x_0, y_0) [length].
    head_drag : float
        Translational drag coefficient c_H [force time / length].
    head_rotational_drag : float
        Rotational drag coefficient c_HR [force length time].

    Returns
    -------
    ndarray, shape (3, 3)
    """
    c_h = float(head_drag)
    return np.array(
        [
            [-c_h, 0.0, 0.0],
            [0.0, -c_h, 0.0],
            [c_h * head_y, -c_h * head_x, -float(head_rotational_drag)],
        ]
    )  # Eq B.7


def _velocity_transform(angle, offset):
    """T_Vi(s) of Eq 4.23 for a point at signed distance ``offset`` = s - l from the midpoint.

    Returns shape (2, 3): V = T_V Xdot_i.
    """
    return np.array(
        [
            [1.0, 0.0, -offset * np.sin(angle)],
            [0.0, 1.0, offset * np.cos(angle)],
        ]
    )


def full_system(
    bar_x,
    bar_y,
    bar_angle,
    head_x,
    head_y,
    half_length,
    head_radius,
    c_par,
    c_perp,
    head_drag,
    head_rotational_drag,
    youngs_modulus,
    material_viscosity,
    second_moment,
    force_x,
    force_y,
    torque,
    bar_flow=None,
    head_flow=None,
):
    """Assemble the (3N+3) linear system of Eq 4.38 of the bar-joint model (Appendix B).

    Unknowns, shape (3N+3,): [xdot_0, ydot_0, thetadot_0, xdot_1, ydot_1, thetadot_1, ...,
    xdot_N, ydot_N, thetadot_N] -- head centre first, then the midpoints of bars 1..N.

    Rows: 3 whole-swimmer force/torque balance about the origin (Eq 4.31, B.4-B.7);
    2(N-1) joint velocity constraints, two per joint 1..N-1 (Eq 4.32, B.8-B.10);
    3 head - bar 1 rigid constraint (Eq 4.33, B.11-B.12);
    N-1 moment balance of the part before joints 1..N-1 (Eq 4.36/4.37, B.13-B.20, B.22).

    The geometry is taken as given; the caller keeps it consistent (Eq 4.22, 4.33): bar i+1
    starts where bar i ends, P_i(2l) = P_{i+1}(0), and the head centre lies on bar 1's line at
    s = -R_H, x_0 = x_1 - (R_H + l) cos theta_1, y_0 = y_1 - (R_H + l) sin theta_1.

    Parameters
    ----------
    bar_x, bar_y : array_like, shape (N,)
        Midpoint coordinates (x_i, y_i) of bars 1..N [length].
    bar_angle : array_like, shape (N,)
        Angles theta_i, anticlockwise from the x-axis [rad].
    head_x, head_y : float
        Head centre (x_0, y_0) [length]; for a headless swimmer, the driven end of bar 1.
    half_length : float
        Half-length l of every bar (bar length 2l) [length].
    head_radius : float
        Head radius R_H [length]; 0 for a headless swimmer (then head_drag and
        head_rotational_drag are 0).
    c_par, c_perp : array_like, shape (N,)
        Tangential and normal drag per unit length of each bar [force time / length^2], positive.
    head_drag : float
        Head translational drag c_H [force time / length] (Eq 4.27, 4.28).
    head_rotational_drag : float
        Head rotational drag c_HR [force length time] (Eq 4.27, 4.29).
    youngs_modulus : float
        E [force / length^2].
    material_viscosity : float
        Kelvin-Voigt viscosity eta [force time / length^2] (Eq 4.35).
    second_moment : array_like, shape (N,)
        Second moment of area I_i of each bar [length^4]; joint i uses (I_i + I_{i+1}) / 2.
    force_x, force_y : float
        External force on the head, applied at its centre [force].
    torque : float
        External torque on the head [force length].
    bar_flow : array_like, shape (N, 2), optional
        Background flow velocity u_j at the midpoint of each bar [length / time]; taken uniform
        over the bar. None means a fluid at rest.
    head_flow : array_like, shape (2,), optional
        Background flow velocity u_0 at the head centre [length / time]. None means at rest.

    Returns
    -------
    matrix : ndarray, shape (3N+3, 3N+3)
    rhs : ndarray, shape (3N+3,)
        Units of each row: force (rows 0-1), torque (row 2), velocity (constraint rows),
        torque (moment rows).
    """
    x = np.atleast_1d(np.asarray(bar_x, float))
    y = np.atleast_1d(np.asarray(bar_y, float))
    theta = np.atleast_1d(np.asarray(bar_angle, float))
    n_bars = x.size
    if n_bars < 1:
        raise ValueError("the bar-joint model needs at least one bar")
    c_par = _per_bar(c_par, n_bars, "c_par")
    c_perp = _per_bar(c_perp, n_bars, "c_perp")
    inertia = _per_bar(second_moment, n_bars, "second_moment")
    for name, values in (("bar_y", y), ("bar_angle", theta)):
        if values.shape != (n_bars,):
            raise ValueError(f"{name} must have shape ({n_bars},), got {values.shape}")
    u_bar = np.zeros((n_bars, 2)) if bar_flow is None else np.asarray(bar_flow, float)
    if u_bar.shape != (n_bars, 2):
        raise ValueError(f"bar_flow must have shape ({n_bars}, 2), got {u_bar.shape}")
    u_head = np.zeros(2) if head_flow is None else np.asarray(head_flow, float)
    if u_head.shape != (2,):
        raise ValueError(f"head_flow must have shape (2,), got {u_head.shape}")

    l = float(half_length)
    x0 = float(head_x)
    y0 = float(head_y)
    c_h = float(head_drag)
    size = 3 * n_bars + 3
    matrix = np.zeros((size, size))
    rhs = np.zeros(size)

    def bar_cols(i):
        """Columns of Xdot_i, i = 1..N (Eq B.1)."""
        return slice(3 * i, 3 * i + 3)

    a_bars = bar_resistance_matrices(x, y, theta, l, c_par, c_perp)  # Eq B.6
    a_head = head_resistance_matrix(x0, y0, c_h, head_rotational_drag)  # Eq B.7

    # --- rows 0..2: [A0 A] [Xdot0; Xdot] = -F0 (Eq 4.30, 4.31, B.4) --------------------------
    matrix[0:3, 0:3] = a_head
    for i in range(1, n_bars + 1):
        matrix[0:3, bar_cols(i)] = a_bars[i - 1]
    # F0 = [F_x, F_y, tau + x_0 F_y - y_0 F_x] (Eq 4.31) minus the flow's share (Eq B.21):
    # the fluid load on body k is A_k (Xdot_k - u_k), u_k = (u_kx, u_ky, 0), head included.
    f0 = np.array([force_x, force_y, torque + x0 * force_y - y0 * force_x], float)
    f0 -= a_head[:, :2] @ u_head  # Eq B.21 (head's share, see module docstring)
    f0 -= np.einsum("nij,nj->i", a_bars[:, :, :2], u_bar)  # Eq B.21
    rhs[0:3] = -f0

    # --- rows 3..2N: [0 TV] joint constraints V_i(2l) = V_{i+1}(0) (Eq 4.32, B.8) -------------
    for i in range(1, n_bars):
        rows = slice(3 + 2 * (i - 1), 3 + 2 * i)
        matrix[rows, bar_cols(i)] = -_velocity_transform(
            theta[i - 1], l
        )  # -T_Vi(2l), Eq B.9
        matrix[rows, bar_cols(i + 1)] = _velocity_transform(
            theta[i], -l
        )  # T_V(i+1)(0), Eq B.10

    # --- next 3 rows: [-I B] head rigidly fixed to bar 1 (Eq 4.33, B.11, B.12) ----------------
    r0 = 3 + 2 * (n_bars - 1)
    arm = float(head_radius) + l
    b0 = np.array(
        [
            [1.0, 0.0, arm * np.sin(theta[0])],
            [0.0, 1.0, -arm * np.cos(theta[0])],
            [0.0, 0.0, 1.0],
        ]
    )  # Eq B.12: B0 = I_a T_V1(-R_H) + e3 (x) e3
    matrix[r0 : r0 + 3, 0:3] = -np.eye(3)
    matrix[r0 : r0 + 3, bar_cols(1)] = b0

    # --- last N-1 rows: [D0 D] [Xdot0; Xdot] = FE, moment balance about joint i (Eq 4.36, 4.37)
    r1 = r0 + 3
    # Joint i is the end of bar i, P_i(2l) = (x_i + l cos theta_i, y_i + l sin theta_i).
    joint_x = x + l * np.cos(theta)
    joint_y = y + l * np.sin(theta)
    for i in range(1, n_bars):
        row = r1 + i - 1
        xj = joint_x[i - 1]
        yj = joint_y[i - 1]
        # Kelvin-Voigt coefficient of the joint, eta (I_i + I_{i+1}) / 2 / (2l) (Eq 4.35, NOTES.md)
        damping = material_viscosity * (inertia[i - 1] + inertia[i]) / (4.0 * l)
        stiffness = youngs_modulus * (inertia[i - 1] + inertia[i]) / (4.0 * l)
        # Eq B.18: D_0i = [c_H (y_Ji - y_0), c_H (x_0 - x_Ji), c_HR]
        matrix[row, 0:3] = [
            c_h * (yj - y0),
            c_h * (x0 - xj),
            float(head_rotational_drag),
        ]
        # Eq B.14 (j < i) and B.15 (j = i): fluid torque of bar j about joint i, with sign flipped
        d_fluid = np.zeros((i, 3))
        for j in range(1, i + 1):
            a_j = a_bars[j - 1]
            d_fluid[j - 1] = xj * a_j[1] - yj * a_j[0] - a_j[2]  # Eq B.14
            matrix[row, bar_cols(j)] = d_fluid[j - 1]
        matrix[row, 3 * i + 2] += (
            damping  # Eq B.15: + eta (I_i + I_{i+1}) / 4l on thetadot_i
        )
        matrix[row, 3 * (i + 1) + 2] = -damping  # Eq B.16: on thetadot_{i+1}
        # Eq B.20 / B.22: FE_i = spring + external load about joint i + the flow's share
        fe = stiffness * (
            theta[i] - theta[i - 1]
        )  # E (I_i + I_{i+1})/2 (theta_{i+1} - theta_i)/(2l)
        fe += (
            (yj - y0) * force_x + (x0 - xj) * force_y + torque
        )  # Eq B.20, (x_H, y_H) = (x_0, y_0)
        fe += (
            d_fluid[:, :2].ravel() @ u_bar[:i].ravel()
        )  # Eq B.22, sums over j < i+1 with u_j
        fe += c_h * (
            (yj - y0) * u_head[0] + (x0 - xj) * u_head[1]
        )  # Eq B.22, head's u_0
        rhs[row] = fe
    return matrix, rhs


def solve_full(*args, **kwargs):
    """Solve Eq 4.38 for the velocities at one instant.

    Same parameters as :func:`full_system`.

    Returns
    -------
    ndarray, shape (3N+3,)
        [xdot_0, ydot_0, thetadot_0, xdot_1, ydot_1, thetadot_1, ..., thetadot_N]
        [length / time, rad / time].
    """
    matrix, rhs = full_system(*args, **kwargs)
    return np.linalg.solve(matrix, rhs)


def _per_bar(values, n_bars, name):
    """A per-bar parameter as a float array of shape (N,); a scalar is broadcast."""
    array = np.asarray(values, float)
    if array.ndim == 0:
        return np.full(n_bars, float(array))
    if array.shape != (n_bars,):
        raise ValueError(f"{name} must have shape ({n_bars},), got {array.shape}")
    return array
