"""Chapter 4's K studies with afms's own FSI (issue #18), as Markdown rows for REPRODUCTION.md.

Reads (or runs) the fit files of `make fsi2d-k` through afms_cli.api: Figs 4-9 to 4-13 (each row's K, the
regression with its standard errors and R^2 beside Table 4-1's expression, and CRFT's V error with the
published K against our FSI), Sec 4.7's position errors, K against the box (1x, 2x, 4x) and the 3D model.
Run: python reproduction/k_studies.py [--runs DIR]  (or `make reproduce-k`).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))

from afms_cli import api  # noqa: E402

FITS = REPO / "configs" / "fsi2d"
STUDIES = ("fig4-9", "fig4-10", "fig4-11", "fig4-12", "fig4-13")
#: The same FSI runs refitted under the other convention (no published formula holds for it).
OTHER_CONVENTION = ("fig4-9-in_plane",)


def formula(coefficients: dict, uncertainty: dict | None = None, digits: int = 4) -> str:
    parts = []
    for name, value in coefficients.items():
        error = (uncertainty or {}).get(name)
        parts.append(f"{name} = {value:.{digits}g}" + (f" +- {error:.2g}" if error is not None else ""))
    return ", ".join(parts)


def studies(runs: str) -> None:
    print("| study | published (Table 4-1) | ours: coefficients +- standard error | R^2 | ours: K over the rows | "
          "CRFT with the published K against our FSI |")
    print("| --- | --- | --- | --- | --- | --- |")
    for name in STUDIES:
        run = api.fitk(FITS / f"{name}.yaml", runs_root=runs)
        fits = {fit["case"]: fit for fit in run.result["fits"]}
        for regression in run.result["regression"]:
            published = regression.get("published") or {}
            rows = published.get("rows", [])
            Ks = [fits[row["case"]]["K"] for row in rows] or []
            errors = [100 * row["rel_error"] for row in rows]
            print(f"| {regression['name']} | {formula(published.get('coefficients', {}))} | "
                  f"{formula(regression['coefficients'], regression['uncertainty'])} | {regression['r_squared']:.4f} | "
                  f"{min(Ks):.3f} ... {max(Ks):.3f} | V error {min(errors):+.1f} ... {max(errors):+.1f} % |")
    print()
    for name in STUDIES:
        run = api.fitk(FITS / f"{name}.yaml", runs_root=runs)
        print(f"{name}: " + "; ".join(
            f"{fit['case']} K = {fit['K']:.4f} (V_FSI {fit['V_fsi_um_s']:.1f} um/s"
            + (f", direct-K {100 * fit['direct_K']['rel_error']:+.1f} %, RFT {100 * fit['rft']['rel_error']:+.1f} %"
               if "direct_K" in fit else "") + ")" for fit in run.result["fits"]))
        print()


def other_convention(runs: str) -> None:
    for name in OTHER_CONVENTION:
        run = api.fitk(FITS / f"{name}.yaml", runs_root=runs)
        for regression in run.result["regression"]:
            print(f"{regression['name']}: {formula(regression['coefficients'], regression['uncertainty'])}, "
                  f"R^2 = {regression['r_squared']:.4f}")
        print("; ".join(f"{fit['case']} K = {fit['K']:.4f}" for fit in run.result["fits"]))
        print()


def claims(runs: str) -> None:
    run = api.fitk(FITS / "k-claims.yaml", runs_root=runs)
    print("y0a and eta (Sec 4.2 strip): " + "; ".join(
        f"{fit['case']} K = {fit['K']:.4f} (V_FSI {fit['V_fsi_um_s']:.1f} um/s)" for fit in run.result["fits"]))
    print()


def length(runs: str) -> None:
    run = api.fitk(FITS / "k-length-sbt3d.yaml", runs_root=runs)
    print("K against 3D at L = 200 and 400 um: " + "; ".join(
        f"{fit['case']} K = {fit['K']:.4f} (V_3D {fit['V_fsi_um_s']:.1f} um/s)" for fit in run.result["fits"]))
    print()


def verification(runs: str) -> None:
    run = api.fitk(FITS / "sec4-7.yaml", runs_root=runs)
    print("| Sec 4.7 swimmer | K (ours) | V_FSI (um/s) | max error / L, periods 20-25 | max error / L, 40 periods |")
    print("| --- | --- | --- | --- | --- |")
    for fit in run.result["fits"]:
        print(f"| {fit['case']} | {fit['K']:.4f} | {fit['V_fsi_um_s']:.2f} | {100 * fit['max_position_error']:.3f} % | "
              f"{100 * fit['max_position_error_all']:.3f} % |")
    print()


def references(runs: str) -> None:
    columns = {}
    for name in ("k-domain-1x", "k-domain-2x", "k-domain-4x", "k-sbt3d"):
        run = api.fitk(FITS / f"{name}.yaml", runs_root=runs)
        columns[name] = {fit["case"]: fit for fit in run.result["fits"]}
    print("| row | K, 1x box (V_FSI) | K, 2x box (V_FSI) | K, 4x box (V_FSI) | K, 3D sbt3d, sphere head (V_3D) |")
    print("| --- | --- | --- | --- | --- |")
    for case in columns["k-domain-1x"]:
        cells = [f"{columns[name][case]['K']:.3f} ({columns[name][case]['V_fsi_um_s']:.1f})" for name in columns]
        print(f"| {case} | " + " | ".join(cells) + " |")
    print()


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", default="runs", help="the run store (default runs/)")
    runs = parser.parse_args().runs
    studies(runs)
    other_convention(runs)
    claims(runs)
    length(runs)
    verification(runs)
    references(runs)


if __name__ == "__main__":
    main()
