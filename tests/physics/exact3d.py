"""Closed forms of 3D Stokes resistance (mu = 1) that the 3D hydrodynamics is tested against.

Sphere of radius a: Stokes' F = 6 pi a U and T = 8 pi a^3 Omega. Prolate spheroid with semi-axes
a (along its axis) > b, eccentricity e = sqrt(1 - b^2/a^2), L_e = ln((1 + e) / (1 - e)) (Oberbeck 1876;
Chwang & Wu 1974, J. Fluid Mech. 63, 607, eqs 2.16-2.20 and 2.30):

    along the axis      F = 16 pi a e^3 U / [(1 + e^2) L_e - 2 e]
    across the axis     F = 32 pi a e^3 U / [2 e + (3 e^2 - 1) L_e]
    about a minor axis  T = 32 pi a^3 e^3 (2 - e^2) Omega / (3 [(1 + e^2) L_e - 2 e])

Each tends to the sphere's as e -> 0 (tests/physics/test_sbt3d.py checks the limits by series), and in
the slender limit to slender-body theory's 4 pi (2a) / (2 ln(2a/b) - 1), 8 pi (2a) / (2 ln(2a/b) + 1) and
(32/3) pi a^3 / (4 ln(2a/b) - 2).
"""

from __future__ import annotations

import math


def sphere_drag(radius: float) -> float:
    """Stokes' drag 6 pi a (mu = 1)."""
    return 6.0 * math.pi * radius


def sphere_rotational_drag(radius: float) -> float:
    """Stokes' rotational drag 8 pi a^3 (mu = 1)."""
    return 8.0 * math.pi * radius**3


def _eccentricity(a: float, b: float) -> tuple[float, float]:
    e = math.sqrt(1.0 - (b / a) ** 2)
    return e, math.log((1.0 + e) / (1.0 - e))


def spheroid_axial_drag(a: float, b: float) -> float:
    """Prolate spheroid translating along its axis, F / U (mu = 1)."""
    e, L = _eccentricity(a, b)
    return 16.0 * math.pi * a * e**3 / ((1.0 + e * e) * L - 2.0 * e)


def spheroid_transverse_drag(a: float, b: float) -> float:
    """Prolate spheroid translating across its axis, F / U (mu = 1)."""
    e, L = _eccentricity(a, b)
    return 32.0 * math.pi * a * e**3 / (2.0 * e + (3.0 * e * e - 1.0) * L)


def spheroid_rotational_drag(a: float, b: float) -> float:
    """Prolate spheroid rotating about a minor (equatorial) axis, T / Omega (mu = 1)."""
    e, L = _eccentricity(a, b)
    return 32.0 * math.pi * a**3 * e**3 * (2.0 - e * e) / (3.0 * ((1.0 + e * e) * L - 2.0 * e))
