"""`afms head`: head amplitudes from the acoustic drive, Sec 3.2 (Eq 3.1-3.3). SI units, no scaling.

The ratio y0a / A_acou compares the FEM head (Table 3-1) with a fluid particle of the plane wave;
Sec 3.2 expects K_u to be of the order of 1 / (2 pi rho0 c0).

Owns `solve_point` (the registry's entry: one case to a PointResult with the 'amplitudes' table) and the
head's validity warnings: Table 3-1 coefficients outside their fitted pressure and frequency, and a head
too large to move as a fluid particle (PARTICLE_BOUND).
"""

from __future__ import annotations

import numpy as np

from afms_cli.models.head.case import HeadCase
from afms_cli.schema.presets import PRESET_FREQUENCY_RANGE, PRESET_PRESSURE_RANGE
from afms_cli.physics.acoustics import head_amplitudes, particle_displacement_amplitude
from afms_cli.models.base import PointResult, ValidityWarning, acoustic_pressure, plausibility_warnings

#: The head is a particle of the acoustic field while its radius is below this fraction of the wavelength.
PARTICLE_BOUND = 0.1


def solve_point(case: HeadCase, progress=lambda message: None) -> PointResult:
    """Head amplitudes for one validated head case (one frequency or a band).

    Parameters
    ----------
    case : HeadCase
        Validated.
    progress : callable of str, optional
        Told each solver step (unused: the solve is one closed form).

    Returns
    -------
    PointResult
        summary: p_Pa, y0a_m, theta0a_rad, A_acou_m, y0a_over_A_acou, K_u_over_particle (at the frequency,
        or at the band's start); tables: 'amplitudes' (per frequency); warnings: 'head_coefficients',
        'acoustic_particle' and the plausibility warnings of models.base.
    """
    fluid, act, motion = case.fluid, case.actuation, case.actuation.head_motion
    if act.band is not None:
        spacing = np.geomspace if act.band.spacing == "log" else np.linspace
        frequency = spacing(act.band.start, act.band.stop, act.band.points)
    else:
        frequency = np.array([act.frequency])
    pressure = acoustic_pressure(act, fluid)  # Eq 3.1 if the intensity is given
    y0a, theta0a = head_amplitudes(motion.K_u, motion.K_theta, pressure, frequency)  # Eq 3.2
    particle = particle_displacement_amplitude(pressure, frequency, fluid.density, fluid.sound_speed)  # Eq 3.3
    particle_coefficient = 1.0 / (2 * np.pi * fluid.density * fluid.sound_speed)  # K_u of a fluid particle
    summary = {
        "p_Pa": pressure,
        "f_Hz": float(frequency[0]),
        "y0a_m": float(y0a[0]),
        "theta0a_rad": float(theta0a[0]),
        "phi_h_deg": motion.phi_h,
        "A_acou_m": float(particle[0]),
        "y0a_over_A_acou": float(y0a[0] / particle[0]),
        "K_u_particle_m_per_Pa_s": particle_coefficient,
    }
    tables = {"amplitudes": {"f_Hz": frequency, "p_Pa": np.full_like(frequency, pressure), "y0a_m": y0a,
                             "theta0a_rad": theta0a, "A_acou_m": particle}}
    warnings = []
    if motion.preset is not None:
        outside_f = frequency.min() < PRESET_FREQUENCY_RANGE[0] or frequency.max() > PRESET_FREQUENCY_RANGE[1]
        outside_p = not PRESET_PRESSURE_RANGE[0] <= pressure <= PRESET_PRESSURE_RANGE[1]
        if outside_f or outside_p:
            warnings.append(ValidityWarning(
                "head_coefficients", f"Table 3-1 coefficients ({motion.preset}) were fitted for p = 60-300 kPa and "
                f"f = 0.75-3.75 MHz; this case has p = {pressure:.4g} Pa, f = {frequency.min():.4g}-"
                f"{frequency.max():.4g} Hz"))
    if case.head is not None:
        wavelength = fluid.sound_speed / frequency.max()
        if case.head.radius > PARTICLE_BOUND * wavelength:
            warnings.append(ValidityWarning(
                "acoustic_particle", f"head radius {case.head.radius:.3g} m exceeds {PARTICLE_BOUND} of the acoustic "
                f"wavelength ({wavelength:.3g} m): the head no longer moves as a fluid particle (Sec 3.2)"))
    return PointResult(summary=summary, tables=tables, warnings=warnings + plausibility_warnings(case))
