"""Resistive-force drag of a slender flagellum and of a spherical head. SI units.

Eq 3.20 and 3.21 (Lighthill's slender-body coefficients as used by the thesis) give the drag
per unit length normal and tangent to the centreline; the logarithm uses the flagellum length L,
also for a tapered flagellum (local diameter d_s(x)) and when a flagellum is cut into bars
(NOTES.md). Eq 3.27 is Stokes' drag of the head sphere.
"""

from __future__ import annotations

import numpy as np

#: Slender-body correction constant (1 - pi^2/12) of Eq 3.20-3.21.
SLENDER_CORRECTION = 1.0 - np.pi**2 / 12.0


def rft_drag_coefficients(viscosity, length, diameter):
    """Tangent and normal drag per unit length, Eq 3.21 and Eq 3.20.

    c_par  = 2 pi mu / (ln(2L/d) - 3/2 + ln 2 - (1 - pi^2/12) / ln(2L/d))
    c_perp = 4 pi mu / (ln(2L/d) - 1/2 + ln 2 - (1 - pi^2/12) / ln(2L/d))

    Parameters
    ----------
    viscosity : float, Pa s
    length : float, m
        Flagellum length L (the log always uses the whole length).
    diameter : float or ndarray, m
        Local diameter d_s(x).

    Returns
    -------
    c_par, c_perp : ndarray, Pa s (N s / m^2)
    """
    log_aspect = np.log(2.0 * length / np.asarray(diameter, float))
    correction = SLENDER_CORRECTION / log_aspect
    c_par = 2.0 * np.pi * viscosity / (log_aspect - 1.5 + np.log(2.0) - correction)  # Eq 3.21
    c_perp = 4.0 * np.pi * viscosity / (log_aspect - 0.5 + np.log(2.0) - correction)  # Eq 3.20
    return c_par, c_perp


def sphere_drag_coefficient(viscosity, radius):
    """Stokes drag coefficient of the head sphere, Eq 3.27: F_head = 6 pi mu R_H v.

    Parameters
    ----------
    viscosity : float, Pa s
    radius : float, m (0 for a headless flagellum)

    Returns
    -------
    float, N s / m
    """
    return 6.0 * np.pi * viscosity * radius


def reynolds_number(density, speed, length, viscosity):
    """Reynolds number Re = rho U L / mu, the bound of every resistive-force model (Sec 3.4, 5.1, 5.5).

    afms's swimming Reynolds number takes the swimming speed and the flagellum length L (beam1d, bar2d and
    compare-exp alike); the head's oscillation Reynolds number takes 2 pi f y0a and the head diameter 2 R_H
    (as Eq 4.28 takes 2 R_H). Sec 5.1 keeps Re in 0.009-0.09 for the 1-2 mm swimmers.

    Parameters
    ----------
    density : float or ndarray, kg/m^3
    speed : float or ndarray, m/s
    length : float or ndarray, m
    viscosity : float or ndarray, Pa s
        Dynamic viscosity mu.

    Returns
    -------
    Re : float or ndarray, dimensionless
    """
    return np.asarray(density) * np.asarray(speed) * np.asarray(length) / np.asarray(viscosity)
