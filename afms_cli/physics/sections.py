"""Equivalent radii of a slender body's cross-section: the inner problems of slender-body theory.

Slender-body theory for a body whose cross-section is not a circle (Batchelor 1970, J. Fluid Mech. 44,
419; Cox 1970, J. Fluid Mech. 44, 791) matches a 2D inner problem of the section to the outer line of
Stokeslets. The section enters only through one length per direction, its equivalent radius: the radius
of the circular section that gives the same inner constant. The section lies in the (y, z) plane: y is
the in-plane width direction (extent W_y, "width"), z the depth direction (extent W_z, "depth").

Axial (tangential) motion
    The axial velocity w solves 2D Laplace outside the section, w = U on it, w ~ -(f / 2 pi mu) ln r far
    away. The equivalent radius a_t is the logarithmic capacity (transfinite diameter) of the section:
    if a unit charge sigma on the boundary has the constant potential int sigma(y) (-ln|x - y|) ds_y = V
    there (V the Robin constant), a_t = exp(-V). A circle of radius a has capacity a; an ellipse of
    semi-axes p, q has (p + q) / 2; a square of side s has Gamma(1/4)^2 s / (4 pi^(3/2)) = 0.5901703 s;
    a segment (flat plate) of width w has w / 4.

    A rectangle of sides a >= b has a closed form from the Schwarz-Christoffel map of its exterior
    (Polya & Szego 1951, "Isoperimetric inequalities in mathematical physics"; the square's value is in
    Ransford 1995, "Potential theory in the complex plane", Table 5.1). As used here it reproduces the
    square's value to rounding and the boundary elements below to 3e-6 (tests/physics/test_sections.py):

        a_t = a / (4 (E(m) - m1 K(m))),  with m + m1 = 1 fixed by  a / b = (E(m) - m1 K(m)) / (E(m1) - m K(m1)),

    K, E the complete elliptic integrals of parameter m = k^2 (E(m1) - m K(m1) = m1 (R_F(0, m, 1) -
    R_D(0, m, 1) / 3) in Carlson's forms, free of cancellation for thin rectangles). For b / a = eps -> 0
    it expands to a_t = (a / 4) [1 + (eps / pi) (1 + ln(4 pi / eps)) + O(eps^2 ln^2 eps)].

Transverse motion along d (d = y, "width", or z, "depth")
    The section translates with velocity U along d through 2D Stokes flow and carries a force f per
    length. With the 2D Stokeslet 4 pi mu G = -ln(r / rho) I + r_hat r_hat (rho a reference length) the
    far flow is G f, and the equivalent radius a_d is defined by

        U_d = f_d / (4 pi mu) [ln(rho / a_d) + 1/2]      (rho -> infinity; a_d does not depend on rho).

    A circle of radius a gives exactly a_d = a: the flow is the Stokeslet f plus the source dipole
    -(f / 8 pi mu) a^2 (-I + 2 r_hat r_hat) / r^2; on r = a the dipole cancels the Stokeslet's
    (f / 4 pi mu) r_hat r_hat and adds (f / 8 pi mu) I, so U = f / (4 pi mu) [ln(rho / a) + 1/2].
    A segment of width w = 2c carries the force density f / (pi sqrt(c^2 - x^2)), whose log potential
    is ln(c / 2) on the segment; the r_hat r_hat term adds 1 along the segment (edgewise) and 0 across
    it (broadside), so edgewise a_d = (w / 4) e^(-1/2) and broadside a_d = (w / 4) e^(1/2) exactly.
    An ellipse with semi-axis p along the motion and q across it has

        a_d = ((p + q) / 2) exp(1/2 - p / (p + q)),

    which the boundary elements below reproduce to 3e-8 and which has the segment's two limits
    (q -> 0: edgewise, p -> 0: broadside). The same expression with p and q exchanged, as it is sometimes
    quoted, is wrong: it would give the edgewise plate the broadside plate's radius.

Method
    Both inner problems are solved by a boundary-element method on the polygon (the rectangle): the
    boundary is cut into straight panels carrying a constant density each, collocated at the panels'
    midpoints, with the panel integrals of -ln r and of r_hat r_hat in closed form (exact for the self
    panel and for near panels, so thin sections cost no quadrature). The densities are singular at
    the corners (r^(-1/3) for Laplace, r^(-0.46) for Stokes at a right angle), so each side's panels
    are graded toward both ends, s -> s^3 / (s^3 + (1 - s)^3); a side of length L gets
    ceil(n (L / L_min)^(1/2)) panels (thin sections need more panels along their long sides). The
    unknowns are the density and the constant: Laplace [S, -1; ds^T, 0] [sigma; V] = [0; 1]; Stokes
    [G, -E, n; ds^T E^T, 0, 0; (n ds)^T, 0, 0] [phi; C e; lambda] = [0; e; 0] for unit net force e (E
    spreads a constant vector over the panels; n ds the normals' pressure mode, the null vector of the
    single layer of a closed curve, removed by a multiplier). This gives the matrix C with
    4 pi mu U = (ln rho I + C) F, so a_d = exp(1/2 - C_dd) (C is diagonal for a section symmetric about
    both axes) without any reference length. The error is third order in the panel size (measured:
    log2 of successive differences 2.9-3.0, tests), so the results are Richardson-extrapolated from n
    and 2 n panels on the shortest side, (8 X(2n) - X(n)) / 7; with n = 8 the extrapolated a_t and a_d
    are within 1.5e-5 (relative) of converged values (for a_t: of the closed form) for aspect ratios
    1 to 1000, at 3-10 ms a section of aspect ratio <= 10. A regularized-Stokeslet solution
    (physics.stokes2d, Richardson in the spacing) agrees to 1e-4.

Lengths are in any unit; a_t and a_d are in that unit (a(lambda W_y, lambda W_z) = lambda a(W_y, W_z)).
Functions are pure (two are memoised on their arguments).
"""

from __future__ import annotations

import functools
import math

import numpy as np
from scipy.optimize import brentq
from scipy.special import ellipe, ellipkm1, elliprd, elliprf

#: Panels on a polygon's shortest side at the coarse level (the fine level has twice as many).
PANELS = 8
#: Exponent of the grading toward a side's ends, s -> s^q / (s^q + (1 - s)^q).
GRADING = 3.0
#: A side of length L gets ceil(PANELS (L / L_min)^LENGTH_POWER) panels.
LENGTH_POWER = 0.5
#: Observed order of the graded piecewise-constant BEM in the panel size (module docstring).
RICHARDSON_ORDER = 3
#: Names of the transverse directions: "width" is motion along W_y, "depth" along W_z.
DIRECTIONS = ("width", "depth")


# --- panels and single-layer matrices -------------------------------------------------------------------


def rectangle_vertices(width: float, depth: float) -> np.ndarray:
    """The corners of a width x depth rectangle centred at the origin, counter-clockwise.

    Returns
    -------
    ndarray, shape (4, 2)
        (y, z) of each corner: width along the first coordinate, depth along the second.
    """
    hw, hd = 0.5 * width, 0.5 * depth
    return np.array([[-hw, -hd], [hw, -hd], [hw, hd], [-hw, hd]], dtype=float)


def polygon_panels(vertices: np.ndarray, panels: int = PANELS, grading: float = GRADING,
                   length_power: float = LENGTH_POWER):
    """Straight panels on a closed polygon's sides, graded toward the corners.

    Parameters
    ----------
    vertices : ndarray, shape (M, 2)
        The corners in order (either orientation); the last side joins the last corner to the first.
    panels : int
        Panels on the shortest side; a side of length L gets ceil(panels (L / L_min)^length_power).
    grading : float
        q of the map s -> s^q / (s^q + (1 - s)^q) of each side's uniform parameter (1: uniform).
    length_power : float

    Returns
    -------
    starts, ends : ndarray, shape (N, 2) each
        The panels' end points, in order along the boundary.
    """
    vertices = np.asarray(vertices, float)
    following = np.roll(vertices, -1, axis=0)
    lengths = np.hypot(*(following - vertices).T)
    counts = np.ceil(panels * (lengths / lengths.min()) ** length_power - 1e-9).astype(int)
    starts, ends = [], []
    for P0, P1, count in zip(vertices, following, counts, strict=True):
        s = np.arange(count + 1) / count
        g = s**grading / (s**grading + (1.0 - s) ** grading)
        points = P0 + np.outer(g, P1 - P0)
        starts.append(points[:-1])
        ends.append(points[1:])
    return np.vstack(starts), np.vstack(ends)


def _panel_frames(starts: np.ndarray, ends: np.ndarray):
    """Each panel's length, tangent, normal; each midpoint's coordinates in each panel's frame.

    Returns lengths (N,), tangents (N, 2), normals (N, 2), midpoints (N, 2), and (N, N) arrays u1, u2
    (the panel's ends along its tangent relative to the target's foot) and eta (the target's signed
    distance along the panel's normal): target i, panel j.
    """
    chord = ends - starts
    lengths = np.hypot(chord[:, 0], chord[:, 1])
    tangents = chord / lengths[:, None]
    normals = np.stack([tangents[:, 1], -tangents[:, 0]], axis=1)
    midpoints = 0.5 * (starts + ends)
    rel_x = midpoints[:, None, 0] - starts[None, :, 0]
    rel_y = midpoints[:, None, 1] - starts[None, :, 1]
    xi = rel_x * tangents[None, :, 0] + rel_y * tangents[None, :, 1]
    eta = rel_x * normals[None, :, 0] + rel_y * normals[None, :, 1]
    return lengths, tangents, normals, midpoints, -xi, lengths[None, :] - xi, eta


def _log_antiderivative(u: np.ndarray, h: np.ndarray) -> np.ndarray:
    """F(u) = int ln sqrt(u^2 + h^2) du = u ln r - u + h atan(u / h), h >= 0 (r > 0: targets are midpoints)."""
    return 0.5 * u * np.log(u * u + h * h) - u + h * np.arctan2(u, h)


def laplace_single_layer(starts: np.ndarray, ends: np.ndarray) -> np.ndarray:
    """S: the potential int_panel_j (-ln|x_i - y|) ds_y at panel i's midpoint, shape (N, N), exact."""
    _, _, _, _, u1, u2, eta = _panel_frames(starts, ends)
    h = np.abs(eta)
    return -(_log_antiderivative(u2, h) - _log_antiderivative(u1, h))


def stokes_single_layer(starts: np.ndarray, ends: np.ndarray) -> np.ndarray:
    """4 pi mu times the velocity at panel i's midpoint of a unit force density on panel j, exact.

    The kernel is -ln r I + r_hat r_hat (rho = 1). In panel j's frame (tangent t, normal n, target at
    (xi, eta), u = t - xi along the panel), x - y = (-u, eta), and int u^2 / r^2 = u - h atan(u / h),
    int h^2 / r^2 = h atan(u / h), int u eta / r^2 = (eta / 2) ln r^2.

    Returns
    -------
    ndarray, shape (2N, 2N)
        Interleaved: u[2i + a] = sum_j G[2i + a, 2j + b] phi[2j + b].
    """
    _, tangents, normals, _, u1, u2, eta = _panel_frames(starts, ends)
    h = np.abs(eta)
    log_part = -(_log_antiderivative(u2, h) - _log_antiderivative(u1, h))
    i_hh = h * (np.arctan2(u2, h) - np.arctan2(u1, h))
    i_uu = (u2 - u1) - i_hh
    i_tn = -0.5 * eta * np.log((u2 * u2 + h * h) / (u1 * u1 + h * h))  # of (x - y)_t (x - y)_n = -u eta
    tx, ty = tangents[None, :, 0], tangents[None, :, 1]
    nx, ny = normals[None, :, 0], normals[None, :, 1]
    N = starts.shape[0]
    G = np.empty((N, 2, N, 2))
    G[:, 0, :, 0] = log_part + i_uu * tx * tx + i_hh * nx * nx + 2.0 * i_tn * tx * nx
    G[:, 1, :, 1] = log_part + i_uu * ty * ty + i_hh * ny * ny + 2.0 * i_tn * ty * ny
    G[:, 0, :, 1] = G[:, 1, :, 0] = i_uu * tx * ty + i_hh * nx * ny + i_tn * (tx * ny + nx * ty)
    return G.reshape(2 * N, 2 * N)


# --- the two inner constants on given panels ---------------------------------------------------------------


def panel_capacity(starts: np.ndarray, ends: np.ndarray) -> float:
    """The logarithmic capacity exp(-V) of the closed curve made of the panels (one BEM solve, no extrapolation).

    Solves [S, -1; ds^T, 0] [sigma; V] = [0; 1]: a unit charge at the constant potential V (the Robin
    constant).

    Parameters
    ----------
    starts, ends : ndarray, shape (N, 2)
        Panels in order along a closed curve (polygon_panels, or a polygon's sides as panels).

    Returns
    -------
    float, a length.
    """
    S = laplace_single_layer(starts, ends)
    N = S.shape[0]
    lengths = np.hypot(*(ends - starts).T)
    system = np.zeros((N + 1, N + 1))
    system[:N, :N] = S
    system[:N, N] = -1.0
    system[N, :N] = lengths
    rhs = np.zeros(N + 1)
    rhs[N] = 1.0
    return float(np.exp(-np.linalg.solve(system, rhs)[N]))


def panel_stokes_constant(starts: np.ndarray, ends: np.ndarray) -> np.ndarray:
    """C with 4 pi mu U = (ln rho I + C) F for the translating closed curve (one BEM solve, no extrapolation).

    For each unit net force e_k the density phi (constant per panel) solves G phi = C e_k (a uniform
    velocity, G of stokes_single_layer), sum_j phi_j ds_j = e_k and sum_j (n_j . phi_j) ds_j = 0 (the
    pressure mode removed by a multiplier lambda on n). A circle of radius a has C = (1/2 - ln a) I.

    Parameters
    ----------
    starts, ends : ndarray, shape (N, 2)

    Returns
    -------
    ndarray, shape (2, 2)
        C (dimensionless but shifting by -ln(lambda) when lengths scale by lambda), symmetric.
        The equivalent radius along a symmetry axis k is exp(1/2 - C[k, k]).
    """
    G = stokes_single_layer(starts, ends)
    size = G.shape[0]
    chord = ends - starts
    lengths = np.hypot(chord[:, 0], chord[:, 1])
    normals = np.stack([chord[:, 1], -chord[:, 0]], axis=1)  # n ds
    system = np.zeros((size + 3, size + 3))
    system[:size, :size] = G
    system[0:size:2, size] = -1.0
    system[1:size:2, size + 1] = -1.0
    system[:size, size + 2] = normals.reshape(-1)
    system[size, 0:size:2] = lengths
    system[size + 1, 1:size:2] = lengths
    system[size + 2, :size] = normals.reshape(-1)
    rhs = np.zeros((size + 3, 2))
    rhs[size, 0] = rhs[size + 1, 1] = 1.0
    C = np.linalg.solve(system, rhs)[size:size + 2]
    return 0.5 * (C + C.T)


# --- polygons: graded panels and Richardson ---------------------------------------------------------------


def _richardson(coarse, fine):
    """(2^p X(2n) - X(n)) / (2^p - 1), p = RICHARDSON_ORDER."""
    gain = 2.0**RICHARDSON_ORDER
    return (gain * fine - coarse) / (gain - 1.0)


def capacity(vertices: np.ndarray, panels: int = PANELS) -> float:
    """The logarithmic capacity of a polygon, by graded BEM at `panels` and 2 `panels`, Richardson-extrapolated.

    Parameters
    ----------
    vertices : ndarray, shape (M, 2)
        The polygon's corners in order.
    panels : int
        Panels on the shortest side at the coarse level (module docstring for the accuracy at 6).

    Returns
    -------
    float, a length: exp(-V) with V extrapolated.
    """
    robin = [-math.log(panel_capacity(*polygon_panels(vertices, k))) for k in (panels, 2 * panels)]
    return math.exp(-_richardson(*robin))


def stokes_constant(vertices: np.ndarray, panels: int = PANELS) -> np.ndarray:
    """C of panel_stokes_constant for a polygon, by graded BEM at `panels` and 2 `panels`, Richardson-extrapolated.

    Returns
    -------
    ndarray, shape (2, 2)
    """
    coarse, fine = (panel_stokes_constant(*polygon_panels(vertices, k)) for k in (panels, 2 * panels))
    return _richardson(coarse, fine)


# --- rectangles and ellipses -----------------------------------------------------------------------------


def _check_sides(width: float, depth: float) -> None:
    if not (np.isfinite(width) and np.isfinite(depth)) or width < 0.0 or depth < 0.0 or width + depth <= 0.0:
        raise ValueError(f"section sides must be finite, non-negative and not both zero: {width!r} x {depth!r}")


def _b_integral(m: float) -> float:
    """(E(x) - (1 - x) K(x)) / x at x = 1 - m, as R_F(0, m, 1) - R_D(0, m, 1) / 3 (no cancellation as x -> 0)."""
    return float(elliprf(0.0, m, 1.0) - elliprd(0.0, m, 1.0) / 3.0)


@functools.lru_cache(maxsize=1024)
def axial_equivalent_radius(width: float, depth: float) -> float:
    """a_t of a width x depth rectangle: its logarithmic capacity, by the closed form (module docstring).

    Parameters
    ----------
    width, depth : float
        W_y and W_z (length); one may be zero (a segment: a_t = length / 4).

    Returns
    -------
    float
        a_t (length). Agrees with capacity(rectangle_vertices(width, depth)) to 1e-6.
    """
    _check_sides(width, depth)
    a, b = max(width, depth), min(width, depth)
    if b == 0.0:
        return 0.25 * a
    log_ratio = math.log(a / b)

    def mismatch(t):
        m1 = math.exp(t)
        return log_ratio - (math.log(ellipe(1.0 - m1) - m1 * ellipkm1(m1)) - t - math.log(_b_integral(1.0 - m1)))

    t = brentq(mismatch, math.log(1e-300), math.log(0.75), xtol=1e-15, rtol=1e-15)  # m1 = 1/2 for a square
    m1 = math.exp(t)
    return float(a / (4.0 * (ellipe(1.0 - m1) - m1 * ellipkm1(m1))))


@functools.lru_cache(maxsize=1024)
def _transverse_pair(width: float, depth: float) -> tuple:
    """(a_width, a_depth) of a rectangle (one Stokes BEM at each of two levels)."""
    if width == 0.0 or depth == 0.0:  # a segment (module docstring): edgewise e^(-1/2), broadside e^(1/2)
        length = width + depth
        edgewise, broadside = 0.25 * length * math.exp(-0.5), 0.25 * length * math.exp(0.5)
        return (edgewise, broadside) if depth == 0.0 else (broadside, edgewise)
    C = stokes_constant(rectangle_vertices(width, depth))
    return float(math.exp(0.5 - C[0, 0])), float(math.exp(0.5 - C[1, 1]))


def transverse_equivalent_radius(width: float, depth: float, direction: str) -> float:
    """a_d of a width x depth rectangle translating along `direction` (2D Stokes inner problem, BEM).

    Parameters
    ----------
    width, depth : float
        W_y and W_z (length); one may be zero (a segment, exact).
    direction : {"width", "depth"}
        "width": motion along W_y (in the plane of the width); "depth": along W_z.

    Returns
    -------
    float
        a_d (length), defined by U_d = f_d / (4 pi mu) [ln(rho / a_d) + 1/2] (module docstring);
        within 1.5e-5 relative of the converged BEM for aspect ratios up to 1000. Memoised on the arguments.
    """
    _check_sides(width, depth)
    if direction not in DIRECTIONS:
        raise ValueError(f"direction must be one of {DIRECTIONS}, not {direction!r}")
    return _transverse_pair(float(width), float(depth))[DIRECTIONS.index(direction)]


def ellipse_equivalent_radii(semi_width: float, semi_depth: float) -> tuple:
    """(a_t, a_width, a_depth) of an elliptic section with semi-axes p = semi_width (along y), q = semi_depth.

    a_t = (p + q) / 2; motion along y: ((p + q) / 2) exp(1/2 - p / (p + q)); along z: the same with p and
    q exchanged (module docstring; checked against the BEM in the tests). A circle gives its radius
    three times, exactly.

    Returns
    -------
    tuple of float (lengths)
    """
    _check_sides(semi_width, semi_depth)
    mean = 0.5 * (semi_width + semi_depth)
    total = semi_width + semi_depth
    return (mean, mean * math.exp(0.5 - semi_width / total), mean * math.exp(0.5 - semi_depth / total))


def equivalent_radii(width: float, depth: float, shape: str = "rectangle") -> tuple:
    """(a_t, a_width, a_depth) of a section of extents width x depth.

    Parameters
    ----------
    width, depth : float
        W_y and W_z (length).
    shape : {"rectangle", "ellipse"}
        "rectangle": a width x depth rectangle (a_t closed form, a_d by BEM); "ellipse": the ellipse of
        diameters width and depth (closed forms); a circle of diameter d (width = depth = d) gives
        d / 2 three times, exactly.

    Returns
    -------
    tuple of float
        (a_t, a_width, a_depth), lengths.
    """
    if shape == "ellipse":
        return ellipse_equivalent_radii(0.5 * width, 0.5 * depth)
    if shape != "rectangle":
        raise ValueError(f"shape must be 'rectangle' or 'ellipse', not {shape!r}")
    _check_sides(width, depth)
    return (axial_equivalent_radius(float(width), float(depth)), *_transverse_pair(float(width), float(depth)))
