"""What `afms fitk` prints under its first line: each fitted K, the shared K, the regressions."""

from __future__ import annotations


def describe(result: dict, entry=None) -> list[str]:
    """The printed lines of a run (entry: its registry entry, unused)."""
    lines: list[str] = []
    for fit in result.get("fits", []):
        line = (f"  {fit['case']}: K = {fit['K']:.6g} ({fit['drag']}, second_moment {fit.get('second_moment') or '-'}), "
                f"V = {fit['V_model_um_s']:.6g} um/s against FSI {fit['V_fsi_um_s']:.6g} ({fit['rel_error']:+.2e}), "
                f"{fit['solves']} solves")
        lines.append(line)
        if "direct_K" in fit:
            lines.append(f"    direct-K: V = {fit['direct_K']['V_model_um_s']:.6g} um/s ({fit['direct_K']['rel_error']:+.3f}); "
                         f"RFT (K = 0): {fit['rft']['V_model_um_s']:.6g} um/s ({fit['rft']['rel_error']:+.3f})")
        if fit.get("max_position_error") is not None:
            lines.append(f"    max |r_CRFT - r_FSI| / L over the compared periods: {fit['max_position_error']:.4g}")
    shared = result.get("shared")
    if shared:
        lines.append(f"  shared K = {shared['K']:.6g} (rms relative V error {shared['rms_rel_error']:.3g})")
    for regression in result.get("regression", []):
        terms = ", ".join(f"{name} = {value:.6g}" + (f" +- {regression['uncertainty'][name]:.2g}"
                                                     if regression["uncertainty"].get(name) is not None else "")
                          for name, value in regression["coefficients"].items())
        lines.append(f"  regression {regression['name']}: K({regression['x']}) {regression['form']}: {terms}; R^2 = {regression['r_squared']:.6g}")
    if result.get("regression_file"):
        lines.append(f"  K formulas: {result['regression_file']} in the run folder (use as drag.K: {{from: ..., name: ...}})")
    return lines
