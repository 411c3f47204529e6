"""The `afms` command line: parses arguments, calls afms_cli.engine.pipeline.run, turns exceptions into exit codes.

Exit codes: 0 done (warnings allowed); 1 a solver failed; 2 bad input or a command not built yet; 3 a sweep
finished but some of its points failed;
130 interrupted. With --json, stdout carries one JSON object and nothing else; messages go to stderr.
"""

from __future__ import annotations

import json
import os
import sys
import time
import warnings
from pathlib import Path

import typer

from afms_cli.errors import (
    EXIT_BAD_INPUT,
    EXIT_INTERRUPTED,
    EXIT_OK,
    EXIT_POINTS_FAILED,
    EXIT_SOLVER_FAILED,
    shorten,
)
from afms_cli.engine.registry import SOLVERS

#: Headline keys printed (in this order) by the human-readable output, when present.
SHOWN_KEYS = ("p_Pa", "y0a_m", "theta0a_rad", "A_acou_m", "f_Hz", "v_um_s", "V_cs_1e6", "c_bar", "efficiency",
              "V_ave_um_s", "V_x_um_s", "V_y_um_s", "heading_deg", "y0a_um", "F_a_N", "thrust_N",
              "Sp", "omega_ns", "v_max_um_s", "f_at_max_Hz")

#: Headline keys not printed for a tethered bar2d run (it reports thrust_N): its velocity is ~0 and its
#: heading noise (they stay in --json and summary.json).
MEANINGLESS_WHEN_HELD = ("V_ave_um_s", "V_x_um_s", "V_y_um_s", "heading_deg")

app = typer.Typer(
    name="afms",
    help="Predict how artificial flagellated micro-swimmers move and steer (thesis models, cached runs).",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
    rich_markup_mode=None,
)


def _stderr(message: str) -> None:
    print(message, file=sys.stderr, flush=True)


def _run(command: str, case: Path, as_json: bool, force: bool, runs: Path, execution: dict | None = None,
         verbose: bool = False) -> int:
    """Run one command and print its outcome; numpy's, scipy's and joblib's own warnings are shown with --verbose
    only (afms's validity warnings always are), in this process and in its worker processes."""
    saved = os.environ.get("PYTHONWARNINGS")
    if not verbose:
        os.environ["PYTHONWARNINGS"] = "ignore"  # inherited by the worker processes started during the run
    try:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always" if verbose else "ignore")
            code = _run_and_report(command, case, as_json, force, runs, execution, verbose)
    finally:
        if saved is None:
            os.environ.pop("PYTHONWARNINGS", None)
        else:
            os.environ["PYTHONWARNINGS"] = saved
    if verbose:
        for item in caught:
            _stderr(f"python warning: {item.category.__name__}: {item.message} ({Path(item.filename).name}:{item.lineno})")
    return code


def _run_and_report(command: str, case: Path, as_json: bool, force: bool, runs: Path, execution: dict | None,
                    verbose: bool) -> int:
    from afms_cli.errors import CaseError, NotBuiltError, SolverError
    from afms_cli.engine.pipeline import run

    started = time.perf_counter()
    detail = _stderr if verbose else None
    try:
        if execution is not None and command == "sweep":
            from afms_cli.workflows.sweep.run import Execution, run_sweep

            result = run_sweep(case, runs_root=runs, force=force, execution=Execution(**execution), progress=_stderr)
        elif execution is not None:  # another command that runs itself (fitk), with its options
            result = SOLVERS[command].load("runner")(case, runs_root=runs, force=force, progress=_stderr, **execution)
        else:
            result = run(command, case, runs_root=runs, force=force, progress=_stderr, detail=detail)
    except CaseError as error:
        for line in error.lines():
            _stderr(f"error: {line}")
        return EXIT_BAD_INPUT
    except NotBuiltError as error:
        _stderr(f"error: {error}")
        return EXIT_BAD_INPUT
    except SolverError as error:
        _stderr(f"error: {error}")
        return EXIT_SOLVER_FAILED
    except KeyboardInterrupt:
        if command == "sweep":
            _stderr("interrupted; the finished chunks are stored: run the same command again to resume")
        elif command in ("fitk", "compare-exp"):
            _stderr("interrupted; the solves finished so far are kept: run the same command again to resume")
        else:
            _stderr("interrupted; nothing was written")
        return EXIT_INTERRUPTED
    except Exception as error:  # noqa: BLE001 - last line of defence: a message, not a traceback
        if os.environ.get("AFMS_DEBUG"):
            raise
        _stderr(f"error: internal error in afms {command}: {type(error).__name__}: {shorten(str(error))} "
                "(set AFMS_DEBUG=1 for the traceback)")
        return EXIT_SOLVER_FAILED
    for warning in result.warnings:
        _stderr(f"warning: [{warning['bound']}] {warning['message']}")
    failed = result.result.get("points_failed") or 0
    code = EXIT_POINTS_FAILED if failed else EXIT_OK
    if failed:
        _stderr(f"error: {failed} of {result.result['points']} points failed; their errors are in the table "
                f"(column 'error'), the first: {result.result['failed'][0]['error']}")
    if as_json:
        print(json.dumps(result.payload(), allow_nan=False))
        return code
    elapsed = time.perf_counter() - started
    how = "answered from the run store" if result.cached else f"computed in {elapsed:.2f} s"
    print(f"afms {command}: {how}: {result.run_dir}")
    hidden = MEANINGLESS_WHEN_HELD if "thrust_N" in result.result else ()
    shown = [f"{key} = {result.result[key]:.6g}" for key in SHOWN_KEYS
             if isinstance(result.result.get(key), (int, float)) and key not in hidden]
    if shown:
        print("  " + ", ".join(shown))
    if result.result.get("peaks"):
        print(f"  {len(result.result['peaks'])} peaks located (see peaks.parquet)")
    if command == "sweep":
        _print_sweep(result.result)
    if command == "fitk":
        _print_fitk(result.result)
    if command == "steer":
        _print_steer(result.result)
    if command == "compare-exp":
        _print_compare(result.result)
    if result.summary.get("plots"):
        print(f"  plots: {', '.join(result.summary['plots'])}")
    return code


def _print_sweep(result: dict) -> None:
    print(f"  {result['points']} points ({result['points_computed']} computed now, {result['points_cached']} stored), "
          f"{result['points_failed']} failed; table: {result['table']}")
    best = result.get("best")
    if best:
        print(f"  best point by {best['ranked_by']}: " + ", ".join(
            f"{key} = {value:.6g}" for key, value in best.items() if isinstance(value, float)))
    optimum = result.get("optimum")
    if optimum:
        print(f"  optimum: {optimum['objective']} = {optimum['value']:.6g} after {optimum['evaluations']} evaluations, "
              f"{optimum['generations']} generations ({optimum['message']})")
        print("  at " + ", ".join(f"{path} = {value:.6g}" for path, value in optimum["parameters"].items()))


def _print_fitk(result: dict) -> None:
    for fit in result.get("fits", []):
        line = (f"  {fit['case']}: K = {fit['K']:.6g} ({fit['drag']}, second_moment {fit.get('second_moment') or '-'}), "
                f"V = {fit['V_model_um_s']:.6g} um/s against FSI {fit['V_fsi_um_s']:.6g} ({fit['rel_error']:+.2e}), "
                f"{fit['solves']} solves")
        print(line)
        if "direct_K" in fit:
            print(f"    direct-K: V = {fit['direct_K']['V_model_um_s']:.6g} um/s ({fit['direct_K']['rel_error']:+.3f}); "
                  f"RFT (K = 0): {fit['rft']['V_model_um_s']:.6g} um/s ({fit['rft']['rel_error']:+.3f})")
        if fit.get("max_position_error") is not None:
            print(f"    max |r_CRFT - r_FSI| / L over the compared periods: {fit['max_position_error']:.4g}")
    shared = result.get("shared")
    if shared:
        print(f"  shared K = {shared['K']:.6g} (rms relative V error {shared['rms_rel_error']:.3g})")
    for entry in result.get("regression", []):
        terms = ", ".join(f"{name} = {value:.6g}" + (f" +- {entry['uncertainty'][name]:.2g}"
                                                     if entry["uncertainty"].get(name) is not None else "")
                          for name, value in entry["coefficients"].items())
        print(f"  regression {entry['name']}: K({entry['x']}) {entry['form']}: {terms}; R^2 = {entry['r_squared']:.6g}")
    if result.get("regression_file"):
        print(f"  K formulas: {result['regression_file']} in the run folder (use as drag.K: {{from: ..., name: ...}})")


#: Commands that run themselves with worker processes: (what the file is, what the workers do).
JOBS_COMMANDS = {"fitk": ("Fit file (YAML).", "the FSI rows"),
                 "compare-exp": ("Compare-exp file (YAML): a materials fit and/or experiments.", "the model solves")}


def _register_with_jobs(name: str) -> None:
    entry = SOLVERS[name]
    file_help, workers_help = JOBS_COMMANDS[name]

    def command(
        input_file: Path = typer.Argument(..., help=file_help, show_default=False),
        as_json: bool = typer.Option(False, "--json", help="Print one JSON object on stdout, nothing else."),
        force: bool = typer.Option(False, "--force", help="Recompute even if the run store has this input."),
        runs: Path = typer.Option(Path("runs"), "--runs", envvar="AFMS_RUNS", help="Root of the run store."),
        verbose: bool = typer.Option(False, "--verbose", "-v", help="Also print each solver step and library warnings."),
        jobs: int = typer.Option(2, "--jobs", "-j", help=f"Worker processes for {workers_help} (joblib loky)."),
    ) -> None:
        raise typer.Exit(_run(name, input_file, as_json, force, runs, {"jobs": jobs}, verbose))

    app.command(name, help=entry.summary)(command)


def _print_compare(result: dict) -> None:
    if "C1" in result:
        rms = result["residual_rms"]
        print(f"  WLF (T0 = {result['reference_temperature_C']:g} C): C1 = {result['C1']:.4g} +- {result['C1_std']:.2g}, "
              f"C2 = {result['C2']:.4g} +- {result['C2_std']:.2g} K; collapse rms {rms['storage']:.3g} (E), "
              f"{rms['loss']:.3g} (tan delta) decades; IET factor {result['iet_factor']:.4g}")
        sensitivity = result.get("degree_sensitivity") or {}
        if sensitivity.get("degrees"):
            print(f"  at degrees {', '.join(map(str, sensitivity['degrees']))}: C1 moves by {sensitivity['C1']:.3g}, "
                  f"C2 by {sensitivity['C2']:.3g} K (the master curve's shape; not in the standard errors)")
        for item in result.get("material_at", []):
            print(f"  at {item['f_Hz']:g} Hz: E = {item['E_Pa'] / 1e6:.4g} MPa, loss factor {item['loss_factor']:.4g}"
                  + (" (extrapolated)" if item["extrapolated"] else ""))
        print(f"  master curve: {result['master_file']} in the run folder (use as material: {{from: ..., at: actuation}})")
    for line in result.get("calibration", []):
        print(f"  calibration {line['group']}: y0a = {line['intercept_um']:.4g} um + {line['slope_um_per_V']:.4g} um/V x Vpp "
              f"({line['points']} points)")
    for name, stats in result.get("models", {}).items():
        if stats["rows"]:
            print(f"  {name}: |V_model / V_exp - 1| max {stats['max_rel_deviation']:.3f}, median "
                  f"{stats['median_rel_deviation']:.3f} over {stats['rows']} rows")
        else:
            print(f"  {name}: predictions only (no measured velocities)")
    for row in result.get("rows", []):
        models = ", ".join(f"{name} {value:.4g}" for name, value in row["V_model_um_s"].items())
        measured = "-" if row["V_exp_um_s"] is None else f"{row['V_exp_um_s']:.4g}"
        print(f"    {row['case']}: y0a = {row['y0a_um']:.4g} um ({row['y0a_source']}), V_exp = {measured} um/s; {models}")


def _print_steer(result: dict) -> None:
    print(f"  final heading {result['final_heading_deg']:.2f} deg, body angle {result['final_body_angle_deg']:.2f} deg, "
          f"path {result['path_length_um']:.1f} um over {result['periods']} periods")
    if "waypoints" in result:
        print(f"  waypoints reached: {result['waypoints_reached']} of {result['waypoints']} (periods "
              f"{result['periods_to_waypoints']}), largest cross-track error {result['max_cross_track_um']:.1f} um")


def _register_built(name: str) -> None:
    entry = SOLVERS[name]

    def command(
        case: Path = typer.Argument(..., help="Case file (YAML).", show_default=False),
        as_json: bool = typer.Option(False, "--json", help="Print one JSON object on stdout, nothing else."),
        force: bool = typer.Option(False, "--force", help="Recompute even if the run store has this case."),
        runs: Path = typer.Option(Path("runs"), "--runs", envvar="AFMS_RUNS", help="Root of the run store."),
        verbose: bool = typer.Option(False, "--verbose", "-v", help="Also print each solver step and library warnings."),
    ) -> None:
        raise typer.Exit(_run(name, case, as_json, force, runs, verbose=verbose))

    app.command(name, help=entry.summary)(command)


def _register_sweep(name: str) -> None:
    entry = SOLVERS[name]

    def command(
        sweep_file: Path = typer.Argument(..., help="Sweep file (YAML).", show_default=False),
        as_json: bool = typer.Option(False, "--json", help="Print one JSON object on stdout, nothing else."),
        force: bool = typer.Option(False, "--force", help="Recompute every point, even if stored."),
        runs: Path = typer.Option(Path("runs"), "--runs", envvar="AFMS_RUNS", help="Root of the run store."),
        verbose: bool = typer.Option(False, "--verbose", "-v", help="Also print each solver step and library warnings."),
        jobs: int = typer.Option(2, "--jobs", "-j", help="Worker processes (loky backend)."),
        backend: str = typer.Option("loky", "--backend", help="loky (this machine) or dask (a Dask cluster)."),
        scheduler: str = typer.Option(None, "--scheduler", help="Dask scheduler address, with --backend dask."),
    ) -> None:
        execution = {"jobs": jobs, "backend": backend, "scheduler": scheduler}
        raise typer.Exit(_run(name, sweep_file, as_json, force, runs, execution, verbose))

    app.command(name, help=entry.summary)(command)


def _register_pending(name: str) -> None:
    entry = SOLVERS[name]

    def command(ctx: typer.Context) -> None:
        _stderr(f"afms {name}: not built yet (issue #{entry.issue})")
        raise typer.Exit(EXIT_BAD_INPUT)

    app.command(name, help=f"{entry.summary} [not built yet]",
                context_settings={"allow_extra_args": True, "ignore_unknown_options": True})(command)


def build_app() -> typer.Typer:
    """Register every command of the registry on the app (idempotent)."""
    if not app.registered_commands:
        for name, entry in SOLVERS.items():
            if name in JOBS_COMMANDS:
                _register_with_jobs(name)
            elif name == "sweep":
                _register_sweep(name)
            else:
                (_register_built if entry.built else _register_pending)(name)
    return app


def main() -> None:
    """Console entry point `afms`."""
    build_app()()
