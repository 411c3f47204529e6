"""Where a beam1d result leaves the model's validity: the bounds and the warnings that name them.

Owns the validity bounds of the 1D model (Sec 3.1, 3.4, 3.6 and 5.5 of the thesis; see the README):
the linear small-rotation beam (SLOPE_BOUND, shared with the block route), RFT's slenderness, the
swimming and oscillatory Reynolds numbers, and the fitted range of the Table 3-1 head coefficients
(`validity_warnings`); and the warnings of a master-curve material used outside its data
(`material_warnings`, Sec 5.2).
"""

from __future__ import annotations

import numpy as np

from afms_cli.models.base import ValidityWarning, acoustic_pressure
from afms_cli.models.beam1d.case import Beam1DCase
from afms_cli.models.beam1d.problem import BeamProblem
from afms_cli.physics.drag import reynolds_number
from afms_cli.schema.common import HeadCoefficients
from afms_cli.schema.presets import PRESET_FREQUENCY_RANGE, PRESET_PRESSURE_RANGE

#: Largest slope amplitude (rad) for the linear (small-rotation) beam, Eq 3.6.
SLOPE_BOUND = 0.25
#: Largest d_s / L for RFT (Sec 3.6, Table 3-3).
SLENDERNESS_BOUND = 0.1
#: Largest swimming Reynolds number rho_0 v L / mu (Sec 5.5 calls 0.09 low).
REYNOLDS_BOUND = 0.1
#: Largest oscillatory Reynolds number rho_0 omega (d/2)^2 / mu: quasi-steady Stokes drag needs it small.
UNSTEADY_BOUND = 1.0


def validity_warnings(case: Beam1DCase, problem: BeamProblem, frequencies: np.ndarray,
                      values: dict) -> list[ValidityWarning]:
    """Warnings for the bounds of the model crossed anywhere in the case's frequencies.

    Parameters
    ----------
    case : Beam1DCase
    problem : BeamProblem
    frequencies : ndarray, shape (m,), Hz
    values : dict of ndarray, shape (m,)
        What `response` returned at `frequencies` ('max_slope', and 'velocity' for a dimensional case).

    Returns
    -------
    list of ValidityWarning
        Bounds 'linear_beam'; for a dimensional case also 'rft_slenderness', 'reynolds', 'unsteady_stokes'
        and 'head_coefficients' (a Table 3-1 preset outside its fitted p and f).
    """
    warnings = []
    max_slope = float(np.max(values["max_slope"]))
    if max_slope > SLOPE_BOUND:
        warnings.append(ValidityWarning(
            "linear_beam", f"slope amplitude {max_slope:.3g} rad exceeds {SLOPE_BOUND} rad: the "
            "small-rotation beam (Eq 3.6) and the linear velocity of Eq 3.29 are outside their validity"))
    if not problem.dimensional:
        return warnings
    flag, fluid = case.flagellum, case.fluid
    slenderness = flag.root_diameter / flag.length
    if slenderness > SLENDERNESS_BOUND * (1 + 1e-9):
        warnings.append(ValidityWarning(
            "rft_slenderness", f"d_s/L = {slenderness:.3g} exceeds {SLENDERNESS_BOUND}: RFT drag (Eq 3.20-3.21) "
            "assumes a slender flagellum (Sec 3.4, 3.6)"))
    reynolds = float(reynolds_number(fluid.density, np.max(np.abs(values["velocity"])), flag.length, fluid.viscosity))
    if reynolds > REYNOLDS_BOUND:
        warnings.append(ValidityWarning(
            "reynolds", f"swimming Reynolds number rho0 v L / mu = {reynolds:.3g} exceeds {REYNOLDS_BOUND}: "
            "RFT assumes Stokes flow"))
    f_high = float(np.max(frequencies))
    unsteady = fluid.density * 2 * np.pi * f_high * (flag.root_diameter / 2) ** 2 / fluid.viscosity
    if unsteady > UNSTEADY_BOUND:
        depth = np.sqrt(2 * fluid.viscosity / (fluid.density * 2 * np.pi * f_high))
        warnings.append(ValidityWarning(
            "unsteady_stokes", f"oscillatory Reynolds number rho0 omega (d/2)^2 / mu = {unsteady:.3g} at "
            f"{f_high:.4g} Hz exceeds {UNSTEADY_BOUND}: the viscous penetration depth ({depth * 1e6:.3g} um) is "
            "smaller than the flagellum radius, so RFT's quasi-steady drag is not exact at this frequency"))
    motion = case.actuation.head_motion
    if isinstance(motion, HeadCoefficients) and motion.preset is not None:
        p = acoustic_pressure(case.actuation, case.fluid)
        f_low_fit, f_high_fit = PRESET_FREQUENCY_RANGE
        outside_f = np.min(frequencies) < f_low_fit or f_high > f_high_fit
        if outside_f or not PRESET_PRESSURE_RANGE[0] <= p <= PRESET_PRESSURE_RANGE[1]:
            warnings.append(ValidityWarning(
                "head_coefficients", f"Table 3-1 coefficients ({motion.preset}) were fitted for p = 60-300 kPa "
                f"and f = 0.75-3.75 MHz; this case has p = {p:.4g} Pa, f = {np.min(frequencies):.4g}-{f_high:.4g} Hz"))
    return warnings


def material_warnings(case: Beam1DCase) -> list[ValidityWarning]:
    """Warnings of a master-curve material outside its data (Sec 5.2); none for a case given by groups.

    Parameters
    ----------
    case : Beam1DCase

    Returns
    -------
    list of ValidityWarning
        One per bound schema.master_curve.master_warnings names (at the case's frequency, or for a band
        without one).
    """
    if case.material is None:
        return []
    from afms_cli.schema.master_curve import master_warnings

    return [ValidityWarning(bound, message) for bound, message in
            master_warnings(case.material, case.actuation.frequency if case.actuation.band is None else None)]
