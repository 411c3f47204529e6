"""The `afms` command line: parses arguments, calls engine.pipeline, turns exceptions into exit codes.

Every subcommand is built from its registry entry (engine.registry.COMMANDS): its help, its file argument,
its options and the lines it prints. There is no per-command code here. `afms plot RUN_DIR` redraws a
finished run's plots from its tables.

Exit codes: 0 done (warnings allowed); 1 a solver failed; 2 bad input; 3 a sweep finished but some of its
points failed; 130 interrupted. With --json, stdout carries one JSON object and nothing else; messages go
to stderr.
"""

from __future__ import annotations

import inspect
import json
import os
import sys
import time
import warnings
from pathlib import Path
from typing import Callable, Optional

import typer

from afms_cli.engine.registry import COMMANDS, OPTIONS, Command
from afms_cli.errors import EXIT_BAD_INPUT, EXIT_INTERRUPTED, EXIT_OK, EXIT_POINTS_FAILED, EXIT_SOLVER_FAILED, shorten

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


def _guarded(what: str, work: Callable[[], int], interrupted: str) -> int:
    """work() with afms's exceptions turned into messages and exit codes."""
    from afms_cli.errors import CaseError, SolverError

    try:
        return work()
    except CaseError as error:
        for line in error.lines():
            _stderr(f"error: {line}")
        return EXIT_BAD_INPUT
    except SolverError as error:
        _stderr(f"error: {error}")
        return EXIT_SOLVER_FAILED
    except KeyboardInterrupt:
        _stderr(f"interrupted; {interrupted}")
        return EXIT_INTERRUPTED
    except Exception as error:  # noqa: BLE001 - last line of defence: a message, not a traceback
        if os.environ.get("AFMS_DEBUG"):
            raise
        _stderr(f"error: internal error in afms {what}: {type(error).__name__}: {shorten(str(error))} "
                "(set AFMS_DEBUG=1 for the traceback)")
        return EXIT_SOLVER_FAILED


def _library_warnings(verbose: bool, work: Callable[[], int]) -> int:
    """work(), with numpy's, scipy's and joblib's own warnings shown with --verbose only (afms's validity
    warnings always are), in this process and in its worker processes."""
    saved = os.environ.get("PYTHONWARNINGS")
    if not verbose:
        os.environ["PYTHONWARNINGS"] = "ignore"  # inherited by the worker processes started during the run
    try:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always" if verbose else "ignore")
            code = work()
    finally:
        if saved is None:
            os.environ.pop("PYTHONWARNINGS", None)
        else:
            os.environ["PYTHONWARNINGS"] = saved
    if verbose:
        for item in caught:
            _stderr(f"python warning: {item.category.__name__}: {item.message} ({Path(item.filename).name}:{item.lineno})")
    return code


def run_command(entry: Command, input_file: Path, as_json: bool, force: bool, runs: Path, verbose: bool,
                **options) -> int:
    """Run one command through the pipeline and print its outcome; returns the exit code."""
    kept = entry.kept_when_interrupted
    interrupted = f"{kept}: run the same command again to resume" if kept else "nothing was written"

    def work() -> int:
        from afms_cli.engine.pipeline import execute

        started = time.perf_counter()
        result = execute(entry.name, input_file, runs_root=runs, force=force, progress=_stderr,
                         detail=_stderr if verbose else None, **options)
        return _report(entry, result, as_json, time.perf_counter() - started)

    return _library_warnings(verbose, lambda: _guarded(entry.name, work, interrupted))


def _report(entry: Command, result, as_json: bool, elapsed: float) -> int:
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
    how = "answered from the run store" if result.cached else f"computed in {elapsed:.2f} s"
    print(f"afms {entry.name}: {how}: {result.run_dir}")
    for line in entry.resolve("describe")(result.result, entry):
        print(line)
    if result.summary.get("plots"):
        print(f"  plots: {', '.join(result.summary['plots'])}")
    return code


def _common_parameters(entry: Command) -> list[inspect.Parameter]:
    keyword = inspect.Parameter.KEYWORD_ONLY

    def param(name, default, annotation):
        return inspect.Parameter(name, keyword, default=default, annotation=annotation)

    parameters = [
        inspect.Parameter("input_file", inspect.Parameter.POSITIONAL_OR_KEYWORD, annotation=Path,
                          default=typer.Argument(..., help=entry.input_help, show_default=False)),
        param("as_json", typer.Option(False, "--json", help="Print one JSON object on stdout, nothing else."), bool),
        param("force", typer.Option(False, "--force", help="Recompute even if the run store has this input."), bool),
        param("runs", typer.Option(Path("runs"), "--runs", envvar="AFMS_RUNS", help="Root of the run store."), Path),
        param("verbose", typer.Option(False, "--verbose", "-v", help="Also print each solver step and library warnings."),
              bool),
    ]
    for name in entry.options:
        option = OPTIONS[name]
        parameters.append(param(name, typer.Option(option.default, *option.flags,
                                                   help=option.help.format(workers=entry.workers)),
                                option.kind if option.default is not None else Optional[option.kind]))
    return parameters


def _register(entry: Command) -> None:
    def command(**arguments) -> None:
        raise typer.Exit(run_command(entry, **arguments))

    command.__signature__ = inspect.Signature(_common_parameters(entry))
    command.__name__ = entry.name.replace("-", "_")
    app.command(entry.name, help=entry.summary)(command)


def plot(
    run_dir: Path = typer.Argument(..., help="A finished run folder (runs/<command>/<key>).", show_default=False),
    verbose: bool = typer.Option(False, "--verbose", "-v", help="Also print library warnings."),
) -> None:
    """Redraw a finished run's plots from its stored tables, without solving (any command's run)."""

    def work() -> int:
        from afms_cli.engine.pipeline import redraw

        started = time.perf_counter()
        result = redraw(run_dir)
        print(f"afms plot: {result.command} run redrawn in {time.perf_counter() - started:.2f} s: {result.run_dir}")
        print(f"  plots: {', '.join(result.summary['plots']) or 'none'}")
        return EXIT_OK

    raise typer.Exit(_library_warnings(verbose, lambda: _guarded("plot", work, "the run folder is unchanged")))


def build_app() -> typer.Typer:
    """Register every command of the registry, and `plot`, on the app (idempotent)."""
    if not app.registered_commands:
        for entry in COMMANDS.values():
            _register(entry)
        app.command("plot")(plot)
    return app


def main() -> None:
    """Console entry point `afms`."""
    build_app()()
