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
        source = fit.get("fsi_source") or {}
        if source.get("from") in ("stokes2d", "sbt3d"):
            lines.append(f"    FSI: {_reference(source)}")
        if fit.get("max_position_error") is not None:
            lines.append(f"    max |r_CRFT - r_FSI| / L over the compared periods: {fit['max_position_error']:.4g}"
                         + (f", over the whole run: {fit['max_position_error_all']:.4g}"
                            if fit.get("max_position_error_all") is not None else ""))
    shared = result.get("shared")
    if shared:
        lines.append(f"  shared K = {shared['K']:.6g} (rms relative V error {shared['rms_rel_error']:.3g})")
    for regression in result.get("regression", []):
        terms = ", ".join(f"{name} = {value:.6g}" + (f" +- {regression['uncertainty'][name]:.2g}"
                                                     if regression["uncertainty"].get(name) is not None else "")
                          for name, value in regression["coefficients"].items())
        lines.append(f"  regression {regression['name']}: K({regression['x']}) {regression['form']}: {terms}; R^2 = {regression['r_squared']:.6g}")
        published = regression.get("published")
        if published:
            printed = ", ".join(f"{name} = {value:.6g}" for name, value in published["coefficients"].items())
            worst = published["max_abs_rel_error"]
            lines.append(f"    published {published['name']}: {printed}; CRFT with it misses these FSI velocities by up to "
                         f"{100 * worst:.3g} %" if worst is not None else f"    published {published['name']}: {printed}")
    if result.get("regression_file"):
        lines.append(f"  K formulas: {result['regression_file']} in the run folder (use as drag.K: {{from: ..., name: ...}})")
    return lines


def _reference(source: dict) -> str:
    """One line naming a reference model's run: model, box or wall, V_ave, F_a and its run folder."""
    hydrodynamics = source.get("hydrodynamics") or {}
    if source["from"] == "stokes2d":
        where = (f"{' x '.join(f'{d:g}' for d in hydrodynamics.get('domain_um', []))} um box, walls "
                 f"{hydrodynamics.get('walls')}")
    else:
        wall = hydrodynamics.get("wall_distance_um")
        where = "unbounded" if wall is None else f"wall {wall:g} um below"
    return f"{source['from']} ({where}), V_ave {source['V_ave_um_s']:.6g} um/s, F_a {source['F_a_N'] * 1e6:.4g} uN [{source['run']}]"
