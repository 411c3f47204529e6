"""Acoustic actuation of the head, Sec 3.2 (Eq 3.1-3.3). SI units throughout.

The head is small against the acoustic wavelength (about 1 mm at MHz), so it moves with the
fluid: its heave and pitch amplitudes are proportional to the pressure amplitude and to 1/f
(Eq 3.2, coefficients K_u and K_theta fitted to FEM results, Table 3-1).
"""

from __future__ import annotations

import numpy as np


def pressure_from_intensity(intensity, fluid_density, sound_speed):
    """Pressure amplitude of a plane wave, Eq 3.1: p = sqrt(2 I rho0 c0).

    Parameters
    ----------
    intensity : float or ndarray, W/m^2
    fluid_density : float, kg/m^3
    sound_speed : float, m/s

    Returns
    -------
    p : float or ndarray, Pa
    """
    return np.sqrt(2.0 * np.asarray(intensity) * fluid_density * sound_speed)


def head_amplitudes(K_u, K_theta, pressure, frequency):
    """Heave and pitch amplitudes of the head, Eq 3.2a,b: y0a = K_u p / f, theta0a = K_theta p / f.

    Parameters
    ----------
    K_u : float, m / (Pa s)
    K_theta : float, rad / (Pa s)
    pressure : float or ndarray, Pa
    frequency : float or ndarray, Hz

    Returns
    -------
    y0a : ndarray, m
    theta0a : ndarray, rad
    """
    ratio = np.asarray(pressure) / np.asarray(frequency)
    return K_u * ratio, K_theta * ratio


def particle_displacement_amplitude(pressure, frequency, fluid_density, sound_speed):
    """Displacement amplitude of a fluid particle in a plane wave, Eq 3.3: A = p / (omega rho0 c0).

    Parameters
    ----------
    pressure : float or ndarray, Pa
    frequency : float or ndarray, Hz
    fluid_density : float, kg/m^3
    sound_speed : float, m/s

    Returns
    -------
    A_acou : ndarray, m
    """
    return np.asarray(pressure) / (2.0 * np.pi * np.asarray(frequency) * fluid_density * sound_speed)
