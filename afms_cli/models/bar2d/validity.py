"""Where a bar2d result leaves the model's assumptions: the validity warnings a run reports.

This module owns `validity` and its bounds (slender-body drag, Stokes flow, the head's Reynolds number of
Eq 4.28, the bending resolved by the bars, a K formula inside its fitted range, a settled motion), and
adds a master curve's extrapolation (schema.master_curve) and the case's plausibility warnings
(models.base).
"""

from __future__ import annotations

import math

import numpy as np

from afms_cli.models.bar2d.case import SBT3D_ACCURATE, SBT3D_ERROR_FACTOR, Bar2DCase
from afms_cli.models.bar2d.integrate import Integration
from afms_cli.models.bar2d.measure import Motion
from afms_cli.models.bar2d.model import Model, formula_regressor
from afms_cli.models.base import ValidityWarning, plausibility_warnings
from afms_cli.physics.drag import reynolds_number
from afms_cli.schema.k_formula import KFormula
from afms_cli.schema.master_curve import master_warnings

#: Validity bounds (see the README).
SLENDERNESS_BOUND = 0.1  # width / L for slender-body drag (Sec 3.4, 4.6)
REYNOLDS_BOUND = 0.1  # rho_0 V L / mu
HEAD_REYNOLDS_BOUND = 0.1  # Re of Eq 4.28 (Lamb's cylinder formula needs Re << 1)
JOINT_ANGLE_BOUND = 0.3  # rad between neighbouring bars: more bars needed to resolve the bending
#: Relative slack on a bound a value is compared with: a value on the bound up to round-off is inside it.
BOUND_SLACK = 1e-9


def validity(case: Bar2DCase, model: Model, run: Integration, motion: Motion) -> list[ValidityWarning]:
    """The validity warnings of one solved case.

    Parameters
    ----------
    case : Bar2DCase
    model : Model
        The case in solver units (model.build_model).
    run : Integration
        Its trajectory (the joint angles are read from it).
    motion : Motion
        What the trajectory measures (V_ave for the Reynolds number, settling).

    Returns
    -------
    list of ValidityWarning
        In this order, those that apply: rft_slenderness, reynolds, head_reynolds, bar_resolution,
        k_formula_range, unsettled, material_extrapolated, then the plausibility warnings.
    """
    warnings = []
    fl, fluid = case.flagellum, case.fluid
    slenderness = fl.width / fl.length
    stokes2d = case.drag.model == "stokes2d"
    if stokes2d and fl.second_moment == "out_of_plane":
        warnings.append(ValidityWarning("plane_strain", "flagellum.second_moment out_of_plane with drag model stokes2d: "
                                        "the strip bends as if W_z were its in-plane thickness, not as the 2D strip "
                                        "(plane strain, E W_y^3 / (12 (1 - nu^2)) per depth) it is drawn as"))
    sbt3d = case.drag.model == "sbt3d"
    if sbt3d:  # the 3D line's own bound, on the section's largest dimension (models.bar2d.case)
        largest_side = fl.largest_side / fl.length
        if largest_side > SBT3D_ACCURATE * (1 + BOUND_SLACK):
            error = SBT3D_ERROR_FACTOR * largest_side**2
            warnings.append(ValidityWarning("sbt3d_slenderness", f"the section's largest side / L = {largest_side:.3g} "
                                            f"exceeds {SBT3D_ACCURATE}: the slender-body line's error is about "
                                            f"{SBT3D_ERROR_FACTOR:g} (W/L)^2 = {100 * error:.2g} % (prolate spheroids)"))
    if slenderness > SLENDERNESS_BOUND * (1 + BOUND_SLACK) and not (stokes2d or sbt3d):  # they have their own
        warnings.append(ValidityWarning("rft_slenderness", f"W_y0/L = {slenderness:.3g} exceeds {SLENDERNESS_BOUND}: "
                                        "slender-body drag (Eq 3.20/3.21, 4.12/4.20) assumes a slender flagellum"))
    reynolds = float(reynolds_number(fluid.density, motion.V_ave, fl.length, fluid.viscosity))
    if reynolds > REYNOLDS_BOUND:
        warnings.append(ValidityWarning("reynolds", f"swimming Reynolds number rho0 V L / mu = {reynolds:.3g} exceeds "
                                        f"{REYNOLDS_BOUND}: RFT assumes Stokes flow"))
    if model.head_reynolds is not None and model.head_reynolds > HEAD_REYNOLDS_BOUND:
        warnings.append(ValidityWarning("head_reynolds", f"head Reynolds number {model.head_reynolds:.3g} of Eq 4.28 "
                                        f"exceeds {HEAD_REYNOLDS_BOUND}: Lamb's cylinder drag needs Re << 1"))
    joint_angles = np.abs(np.diff(run.q[:, 2:], axis=1))
    largest = float(joint_angles.max()) if joint_angles.size else 0.0
    if largest > JOINT_ANGLE_BOUND:
        warnings.append(ValidityWarning("bar_resolution", f"neighbouring bars turn by up to {largest:.3g} rad "
                                        f"(> {JOINT_ANGLE_BOUND}): use more bars to resolve the bending"))
    formula = case.drag.K if isinstance(case.drag.K, KFormula) else None
    if formula is not None and formula.x_range is not None:
        x = np.atleast_1d(formula_regressor(case, formula, model.widths))
        low, high = formula.x_range
        if x.min() < low * (1 - BOUND_SLACK) or x.max() > high * (1 + BOUND_SLACK):
            warnings.append(ValidityWarning("k_formula_range", f"drag.K: {formula.x} / {formula.scale:g} spans "
                                            f"{x.min():.4g}-{x.max():.4g} here, outside the range the formula "
                                            f"{formula.name or ''} was fitted over ({low:.4g}-{high:.4g})"))
    if not motion.settled:
        spread = f"varies by {motion.spread:.3g}" if math.isfinite(motion.spread) else "cannot be judged from one period"
        quantity = "thrust" if motion.thrust is not None else "speed"
        warnings.append(ValidityWarning("unsettled", f"the per-period {quantity} {spread} (settle_rtol "
                                        f"{case.numerics.settle_rtol:g}) over the last "
                                        f"{max(case.numerics.velocity_periods, 2)} periods: integrate more periods"))
    warnings += [ValidityWarning(bound, message) for bound, message in
                 master_warnings(case.material, case.actuation.frequency)]  # a master curve outside its data (Sec 5.2)
    return warnings + plausibility_warnings(case)
