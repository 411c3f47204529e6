"""What `afms compare-exp` prints under its first line: the WLF fit, the calibration, the deviations."""

from __future__ import annotations


def describe(result: dict, entry=None) -> list[str]:
    """The printed lines of a run (entry: its registry entry, unused)."""
    lines: list[str] = []
    if "C1" in result:
        rms = result["residual_rms"]
        lines.append(f"  WLF (T0 = {result['reference_temperature_C']:g} C): C1 = {result['C1']:.4g} +- {result['C1_std']:.2g}, "
                     f"C2 = {result['C2']:.4g} +- {result['C2_std']:.2g} K; collapse rms {rms['storage']:.3g} (E), "
                     f"{rms['loss']:.3g} (tan delta) decades; IET factor {result['iet_factor']:.4g}")
        sensitivity = result.get("degree_sensitivity") or {}
        if sensitivity.get("degrees"):
            lines.append(f"  at degrees {', '.join(map(str, sensitivity['degrees']))}: C1 moves by {sensitivity['C1']:.3g}, "
                         f"C2 by {sensitivity['C2']:.3g} K (the master curve's shape; not in the standard errors)")
        for item in result.get("material_at", []):
            lines.append(f"  at {item['f_Hz']:g} Hz: E = {item['E_Pa'] / 1e6:.4g} MPa, loss factor {item['loss_factor']:.4g}"
                  + (" (extrapolated)" if item["extrapolated"] else ""))
        lines.append(f"  master curve: {result['master_file']} in the run folder (use as material: {{from: ..., at: actuation}})")
    for line in result.get("calibration", []):
        lines.append(f"  calibration {line['group']}: y0a = {line['intercept_um']:.4g} um + {line['slope_um_per_V']:.4g} um/V x Vpp "
                     f"({line['points']} points)")
    for name, stats in result.get("models", {}).items():
        if stats["rows"]:
            lines.append(f"  {name}: |V_model / V_exp - 1| max {stats['max_rel_deviation']:.3f}, median "
                         f"{stats['median_rel_deviation']:.3f} over {stats['rows']} rows")
        else:
            lines.append(f"  {name}: predictions only (no measured velocities)")
    for row in result.get("rows", []):
        models = ", ".join(f"{name} {value:.4g}" for name, value in row["V_model_um_s"].items())
        measured = "-" if row["V_exp_um_s"] is None else f"{row['V_exp_um_s']:.4g}"
        lines.append(f"    {row['case']}: y0a = {row['y0a_um']:.4g} um ({row['y0a_source']}), V_exp = {measured} um/s; {models}")
    return lines
