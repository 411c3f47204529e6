"""The materials step of compare-exp: DMA sweeps -> WLF constants, master curves, master.yaml (Sec 5.2, 5.4).

Owns fit_materials: the WLF fit of the DMA table (workflows.compare_exp.wlf), how far C1 and C2 move at
the neighbouring polynomial degrees, the IET anchor of E, the material at the requested frequencies, the
warnings (extrapolated material, undetermined C1 and C2, a loss factor not collapsed), the result, the
tables (master_curve, dma_points, shift_factors, material_at) and the text of master.yaml (a master-curve
file that beam1d and bar2d cases use as `material: {from: .../master.yaml}`).
"""

from __future__ import annotations

from afms_cli.errors import CaseError, SolverError
from afms_cli.engine.tables import table_column

#: The master-curve file a materials fit writes into its run folder.
MASTER_FILE = "master.yaml"
#: A WLF fit whose relative standard error or C1-C2 correlation exceeds these cannot separate C1 from C2.
UNDETERMINED_REL_STD, UNDETERMINED_CORRELATION = 0.5, 0.9999


def fit_materials(spec, dma) -> dict:
    """The WLF fit, the IET anchor and the master curves (Sec 5.2, 5.4).

    Parameters
    ----------
    spec : workflows.compare_exp.case.DmaSpec
        The file's `dma` section.
    dma : workflows.compare_exp.experiments.DmaData
        Its table, read.

    Returns
    -------
    dict
        result (C1, C2, their standard errors and correlation, residual rms, degree sensitivity, IET factor,
        master range, material_at, ...), tables (master_curve, dma_points, shift_factors, material_at),
        master_text (master.yaml), warnings and message (the progress line of the fit).

    Raises
    ------
    CaseError
        DMA data that cannot be fitted, or an IET anchor outside the master curve.
    SolverError
        A WLF fit that fails (naming T0 and the degree).
    """
    import numpy as np
    import yaml

    from afms_cli.physics.viscoelastic import master_curve_at, reduced_log_frequency
    from afms_cli.workflows.compare_exp.wlf import fit_master_curves, iet_factor

    where = f"dma ({dma.path})"
    try:
        fit = fit_master_curves(dma.temperature_C, dma.frequency_Hz, dma.storage_modulus_Pa, dma.tan_delta,
                                reference_C=spec.reference_temperature, degree=spec.degree, fit_on=tuple(spec.fit_on),
                                C_start=spec.C_start)
    except ValueError as error:
        raise CaseError(f"{where}: {error}") from None
    except SolverError as error:
        raise SolverError(f"{where}: {error} (T0 = {spec.reference_temperature:g} C, degree {spec.degree})") from None
    message = (f"compare-exp: WLF C1 = {fit.C1:.4g} +- {fit.C1_std:.2g}, C2 = {fit.C2:.4g} +- {fit.C2_std:.2g} K "
               f"(collapse rms {fit.residual_rms['storage']:.3g} / {fit.residual_rms['loss']:.3g} decades)")
    sensitivity = _degree_sensitivity(dma, spec, fit)
    curve = fit.curve(spec.curve_points)
    E_dma = np.asarray(curve["E_Pa"], float)
    factor, anchor = 1.0, None
    if spec.iet is not None:
        try:
            # Sec 5.4: the IET modulus is a room-temperature value "equivalent to the lowest frequency": by
            # default the sweep's lowest frequency read at T0, a measured point (the curve's low end when T0
            # is the highest temperature measured, as for PEG)
            frequency = spec.iet.frequency if spec.iet.frequency is not None else float(dma.frequency_Hz.min())
            factor, anchor = iet_factor(curve, spec.iet.modulus, frequency)
        except ValueError as error:
            raise CaseError(f"dma.iet: {error}") from None
    E_master = E_dma * factor
    log_f = np.asarray(curve["log10_f_Hz"], float)
    gamma = np.asarray(curve["loss_factor"], float)
    master = {
        "afms": "master-curve", "name": spec.name, "reference_temperature_C": float(spec.reference_temperature),
        "C1": float(fit.C1), "C2": float(fit.C2), "C1_std": float(fit.C1_std), "C2_std": float(fit.C2_std),
        "log10_f_Hz": [float(v) for v in log_f], "E_Pa": [float(v) for v in E_master],
        "loss_factor": [float(v) for v in gamma],
        "iet": None if spec.iet is None else {"modulus_Pa": float(spec.iet.modulus), "frequency_Hz": float(anchor),
                                               "factor": float(factor)},
        "residual_rms": {k: float(v) for k, v in fit.residual_rms.items()}, "fit_on": list(spec.fit_on),
        "source": f"afms compare-exp WLF fit of {dma.path.name} (degree {spec.degree}, fit on {', '.join(spec.fit_on)})",
    }
    master = {k: v for k, v in master.items() if v is not None}
    x = reduced_log_frequency(dma.frequency_Hz, dma.temperature_C, spec.reference_temperature, fit.C1, fit.C2)
    E_fit, gamma_fit, _ = master_curve_at(log_f, E_dma, gamma, 10.0**x)
    at_E, at_gamma, at_out = (master_curve_at(log_f, E_master, gamma, np.asarray(spec.evaluate_at, float))
                              if spec.evaluate_at else ([], [], []))
    material_at = [{"f_Hz": float(f), "E_Pa": float(E), "loss_factor": float(g), "extrapolated": bool(o)}
                   for f, E, g, o in zip(spec.evaluate_at, np.atleast_1d(at_E), np.atleast_1d(at_gamma),
                                         np.atleast_1d(at_out))]
    warnings = [{"bound": "material_extrapolated", "points": sum(item["extrapolated"] for item in material_at),
                 "message": f"dma.evaluate_at: beyond the master curve's {10**log_f[0]:.3g}-{10**log_f[-1]:.3g} Hz, "
                 "E and the loss factor are extrapolated (a straight line in log-log)"}] \
        if any(item["extrapolated"] for item in material_at) else []
    relative = max(fit.C1_std / fit.C1, fit.C2_std / fit.C2)
    if relative > UNDETERMINED_REL_STD or abs(fit.correlation) > UNDETERMINED_CORRELATION:
        warnings.append({"bound": "wlf_undetermined", "points": 1, "message": (
            f"the DMA data do not fix C1 and C2 apart (standard error {100 * relative:.0f} % of the constant, correlation "
            f"{fit.correlation:.5f}); only C1/C2 = {fit.C1 / fit.C2:.4g} 1/K is determined: measure more temperatures "
            "further from T0, or give dma.C_start from the literature")})
    if "loss" not in spec.fit_on:
        warnings.append({"bound": "loss_not_collapsed", "points": 1, "message": (
            f"the loss-factor master curve follows shifts fitted on E only (its collapse rms is "
            f"{fit.residual_rms['loss']:.3g} decades against {fit.residual_rms['storage']:.3g} for E): gamma on it is "
            "as good as TTS holds for the loss factor (Sec 5.4: it does not for PEG)")})
    result = {
        "C1": float(fit.C1), "C2": float(fit.C2), "C1_std": float(fit.C1_std), "C2_std": float(fit.C2_std),
        "C1_C2_correlation": float(fit.correlation), "reference_temperature_C": float(spec.reference_temperature),
        "residual_rms": {k: float(v) for k, v in fit.residual_rms.items()}, "fit_on": list(spec.fit_on),
        "degree": spec.degree, "nfev": int(fit.nfev), "iet_factor": float(factor),
        "master_range_Hz": [float(10 ** log_f[0]), float(10 ** log_f[-1])],
        "material_at": material_at, "master_file": MASTER_FILE, "degree_sensitivity": sensitivity,
    }
    temperatures = np.asarray(fit.temperatures_C, float)
    tables = {
        "master_curve": {"log10_f_Hz": log_f, "f_Hz": 10.0**log_f, "E_Pa": E_master, "E_dma_Pa": E_dma,
                         "loss_factor": gamma},
        "dma_points": {"T_C": dma.temperature_C, "f_Hz": dma.frequency_Hz, "reduced_f_Hz": 10.0**x,
                       "E_storage_Pa": dma.storage_modulus_Pa, "tan_delta": dma.tan_delta,
                       "E_curve_Pa": np.asarray(E_fit, float), "tan_delta_curve": np.asarray(gamma_fit, float)},
        "shift_factors": {"T_C": temperatures, "lg_aT_free": np.asarray(fit.free_shifts, float),
                          "lg_aT_wlf": np.asarray(fit.wlf_shifts, float)},
    }
    if material_at:
        tables["material_at"] = {key: table_column([item[key] for item in material_at]) for key in material_at[0]}
    text = ("# A master-curve file written by afms compare-exp: use it in a beam1d or bar2d case as\n"
            "#   material: {from: master.yaml, at: actuation}\n" + yaml.safe_dump(master, sort_keys=False))
    return {"result": result, "tables": tables, "master_text": text, "warnings": warnings, "message": message}


def _degree_sensitivity(dma, spec, fit) -> dict:
    """How far C1 and C2 move at the neighbouring degrees: a model error the standard errors leave out
    (the master curve's shape, REPRODUCTION.md note L). {C1, C2: largest |change|, degrees: those tried}."""
    from afms_cli.workflows.compare_exp.wlf import MAX_DEGREE, MIN_DEGREE, fit_master_curves

    changes, degrees = {"C1": 0.0, "C2": 0.0}, []
    for degree in (spec.degree - 1, spec.degree + 1):
        if not MIN_DEGREE <= degree <= MAX_DEGREE:
            continue
        try:
            other = fit_master_curves(dma.temperature_C, dma.frequency_Hz, dma.storage_modulus_Pa, dma.tan_delta,
                                      reference_C=spec.reference_temperature, degree=degree,
                                      fit_on=tuple(spec.fit_on), C_start=(fit.C1, fit.C2))
        except (ValueError, SolverError):
            continue  # too few points for that degree, or a fit that fails there: no figure from it
        degrees.append(degree)
        changes = {"C1": max(changes["C1"], abs(other.C1 - fit.C1)), "C2": max(changes["C2"], abs(other.C2 - fit.C2))}
    return {**changes, "degrees": degrees}

