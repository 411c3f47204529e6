"""Drag of the bar-joint swimmer: the corrected RFT (Sec 4.3), the head (Eq 4.27-4.29, 4.40), sections.

The corrected resistive-force theory (CRFT) keeps the second-order slender-body series of Eq 4.11 and
Eq 4.19 with one correction factor K (K_11 = K, K_22 = -K, a zero-divergence tensor):

    c_par  = 2 pi mu [1/b + (3/2 - ln2 - K/4)/b^2 + ((3/2 - ln2 - K/4)^2 + 1 - pi^2/12)/b^3]   (Eq 4.12)
    c_perp = 4 pi mu [1/b + (1/2 - ln2 + K/2)/b^2 + ((1/2 - ln2 + K/2)^2 + 1 - pi^2/12)/b^3]   (Eq 4.20)

with b = ln(1/kappa) and kappa the half-width of the body over its length. As for Eq 3.20/3.21
(NOTES.md), the length is the whole flagellum's L, also when it is cut into bars, and the half-width is
the local one (d/2 for a circular section, W_y/2, the in-plane width, for a rectangular one). Both
coefficients are positive for every K (each bracket is a quadratic in K with no real root). K = 0 is the
series form of the classical RFT, not the inverted form of Eq 3.20/3.21; the two differ at O(1/b^4).
All functions take SI values (or any consistent units) and are pure.
"""

from __future__ import annotations

import numpy as np

#: Euler's constant Gamma of Eq 4.28.
EULER_GAMMA = 0.5772156649015329
#: The slender-body constant 1 - pi^2/12 of Eq 4.12/4.20.
SLENDER_CONSTANT = 1.0 - np.pi**2 / 12.0


def crft_drag_coefficients(viscosity, length, width, K):
    """Tangent and normal drag per unit length of the corrected RFT, Eq 4.12 and Eq 4.20.

    Parameters
    ----------
    viscosity : float, Pa s
    length : float, m
        Flagellum length L.
    width : float or ndarray, m
        Local width (diameter, or in-plane width W_y) of each bar; kappa = width / (2 L).
    K : float or ndarray
        Correction factor, one value or one per bar (broadcast against width).

    Returns
    -------
    c_par, c_perp : ndarray, Pa s (N s / m^2)
    """
    b = np.log(2.0 * length / np.asarray(width, float))  # ln(1/kappa)
    K = np.asarray(K, float)
    a_par = 1.5 - np.log(2.0) - K / 4.0
    a_perp = 0.5 - np.log(2.0) + K / 2.0
    c_par = 2.0 * np.pi * viscosity * (1.0 / b + a_par / b**2 + (a_par**2 + SLENDER_CONSTANT) / b**3)  # Eq 4.12
    c_perp = 4.0 * np.pi * viscosity * (1.0 / b + a_perp / b**2 + (a_perp**2 + SLENDER_CONSTANT) / b**3)  # Eq 4.20
    return np.broadcast_arrays(c_par, c_perp)


def cylinder_head_drag(viscosity, radius, depth, density, speed):
    """Translational drag of a 2D circular (cylindrical) head of depth W_z, Eq 4.28 (Lamb's cylinder).

    c_H = 4 pi mu W_z / (1/2 - Gamma - ln(Re / 8)), Re = 2 rho_0 U R_H / mu (NOTES.md: not 2 R_H / mu).

    Parameters
    ----------
    viscosity : float, Pa s
    radius : float, m
    depth : float, m
        Out-of-plane depth W_z.
    density : float, kg/m^3
    speed : float, m/s
        Characteristic speed U of the Reynolds number (the thesis takes 1 mm/s).

    Returns
    -------
    c_H : float, N s / m
    reynolds : float
        Re; the formula needs 1/2 - Gamma - ln(Re/8) > 0, i.e. Re < 7.4 (and Re << 1 to be accurate).
    """
    reynolds = 2.0 * density * speed * radius / viscosity
    denominator = 0.5 - EULER_GAMMA - np.log(reynolds / 8.0)
    return 4.0 * np.pi * viscosity * depth / denominator, reynolds


def cylinder_head_rotational_drag(viscosity, radius, depth):
    """Rotational drag of a cylindrical head, Eq 4.29: c_HR = 4 pi mu R_H^2 W_z (N m s)."""
    return 4.0 * np.pi * viscosity * radius**2 * depth


def sphere_head_drag(viscosity, radius):
    """Stokes drag of a spherical head, Eq 4.40 (= Eq 3.27): c_H = 6 pi mu R_H (N s / m)."""
    return 6.0 * np.pi * viscosity * radius


def sphere_head_rotational_drag(viscosity, radius):
    """Stokes rotational drag of a sphere, 8 pi mu R_H^3 (N m s); Sec 4.5 sets it to 0 instead."""
    return 8.0 * np.pi * viscosity * radius**3


def second_moment(section, width, depth=None, convention="in_plane"):
    """Second moment of area of each bar's section for bending in the swimming plane.

    Parameters
    ----------
    section : {'circular', 'rectangular'}
    width : ndarray, m
        Diameter, or in-plane width W_y.
    depth : float, m
        Out-of-plane depth W_z (rectangular only).
    convention : {'in_plane', 'out_of_plane'}
        Rectangular only: 'in_plane' bends across the in-plane width, I = W_z W_y^3 / 12 (NOTES.md, the
        physical choice); 'out_of_plane' takes I = W_y W_z^3 / 12, the other reading of the thesis.

    Returns
    -------
    ndarray, m^4
    """
    width = np.asarray(width, float)
    if section == "circular":
        return np.pi * width**4 / 64.0  # Eq 3.51
    if convention == "in_plane":
        return depth * width**3 / 12.0
    return width * depth**3 / 12.0


def bar_widths(root_width, taper, taper_power, bars):
    """Width of each bar, taken at its proximal end P_i(0), Eq 4.39 (with Eq 3.53's power Lambda).

    W_yi = W_y0 [1 - lambda X_i^Lambda],  X_i = 2 l (i - 1) / L = (i - 1) / N,  i = 1..N.

    Returns
    -------
    ndarray, shape (bars,), m (may be <= 0 for lambda >= 1: the caller refuses such a case)
    """
    X = np.arange(bars, dtype=float) / bars
    return root_width * (1.0 - taper * X**taper_power)
