"""Kernels of steering (Sec 4.8): magnetic torque m x b in the plane, angles, and path geometry.

Pure functions on floats and arrays (SI or any consistent units).
"""

from __future__ import annotations

import math

import numpy as np


def wrap_angle(angle):
    """Angle(s) in rad mapped to (-pi, pi]."""
    return -((-np.asarray(angle, float) + np.pi) % (2 * np.pi) - np.pi)


def magnetic_torque(moment: float, moment_angle, field: float, field_angle):
    """z-component of m x b for in-plane m and b (Sec 4.8): m b sin(angle_b - angle_m).

    Parameters
    ----------
    moment : float, A m^2
    moment_angle : float or ndarray, rad (the easy axis's direction in the plane)
    field : float, T
    field_angle : float or ndarray, rad

    Returns
    -------
    torque : float or ndarray, N m (positive anticlockwise: it turns m towards b)
    """
    return moment * field * np.sin(np.asarray(field_angle) - np.asarray(moment_angle))


def segment_distance(points, a, b) -> np.ndarray:
    """Distance of each point (P, 2) to the segment from a to b (2,), shape (P,)."""
    points, a, b = np.atleast_2d(points).astype(float), np.asarray(a, float), np.asarray(b, float)
    d = b - a
    length2 = float(d @ d)
    s = np.clip(((points - a) @ d) / length2, 0.0, 1.0) if length2 > 0 else np.zeros(len(points))
    return np.hypot(*(points - (a + s[:, None] * d)).T)


def polyline_distance(points, vertices) -> np.ndarray:
    """Distance of each point (P, 2) to a polyline with vertices (V, 2), V >= 2: the cross-track error."""
    vertices = np.asarray(vertices, float)
    return np.min([segment_distance(points, a, b) for a, b in zip(vertices[:-1], vertices[1:])], axis=0)


def path_length(points) -> float:
    """Length of a sampled path (P, 2)."""
    points = np.asarray(points, float)
    return float(np.sum(np.hypot(*np.diff(points, axis=0).T)))


def bearing(origin, target) -> float:
    """Direction (rad) from origin to target (line of sight)."""
    return math.atan2(float(target[1] - origin[1]), float(target[0] - origin[0]))
