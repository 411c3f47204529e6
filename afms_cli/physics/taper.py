"""Geometry of a tapered circular flagellum, Eq 3.50-3.53 (dimensionless abscissa X = x / L).

d_s(X) = d_s(0) h(X),  h(X) = 1 - lambda X^Lambda  (0 <= lambda < 1),
A_s = pi d_s^2 / 4,  I = pi d_s^4 / 64.
"""

from __future__ import annotations

import numpy as np


def taper_profile(X, taper, taper_power):
    """h(X) = 1 - lambda X^Lambda, Eq 3.53.

    Parameters
    ----------
    X : ndarray, shape (n,)
        Abscissae in [0, 1].
    taper : float
        Relative slope lambda, 0 <= lambda < 1.
    taper_power : float
        Power Lambda > 0 (1 = linear taper).

    Returns
    -------
    h : ndarray, shape (n,)
    """
    return 1.0 - taper * np.asarray(X, float) ** taper_power


def circular_section(diameter):
    """Area and second moment of a circular section, Eq 3.50 and Eq 3.51.

    Parameters
    ----------
    diameter : ndarray, m

    Returns
    -------
    area : ndarray, m^2
    second_moment : ndarray, m^4
    """
    diameter = np.asarray(diameter, float)
    return np.pi * diameter**2 / 4.0, np.pi * diameter**4 / 64.0
