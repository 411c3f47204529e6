"""The one run pipeline every command goes through: load, key, store hit, compute, write.

`execute(command, source)` reads and validates the input with the registry entry's `load_input`,
keys the run (engine.store.case_key), answers it from the run store when it is there, else calls the
entry's `compute` and writes the run folder atomically with `write_run`: the normalised input, the
tables as Parquet (the input in their metadata), extra text files, the plots and summary.json. The
CLI and afms_cli.api call nothing else. `redraw(run_dir)` draws a finished run's plots again from its
stored tables (`afms plot`), without solving.
"""

from __future__ import annotations

import datetime as _dt
import json
import shutil
from contextlib import ExitStack
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any, Callable, Protocol

from afms_cli import MODEL_VERSION, __version__
from afms_cli.engine.progress import Progress, quiet
from afms_cli.engine.provenance import code_digest
from afms_cli.engine.registry import COMMANDS, OPTIONS, Command
from afms_cli.engine.store import (
    SCHEMA_VERSION,
    SUMMARY_FILE,
    RunStore,
    atomic_write_text,
    case_key,
    read_table,
    run_metadata,
    write_table,
)
from afms_cli.engine.tables import check_finite
from afms_cli.errors import CaseError, SolverError


@dataclass(frozen=True)
class RunResult:
    """A finished run, computed now or answered from the run store.

    Attributes
    ----------
    command : str
    run_dir : Path
    cached : bool
        True when the run store already held this input.
    case_hash : str
    summary : dict
        Contents of summary.json.
    """

    command: str
    run_dir: Path
    cached: bool
    case_hash: str
    summary: dict

    @property
    def result(self) -> dict:
        """The headline figures (summary.json's 'result')."""
        return self.summary["result"]

    @property
    def warnings(self) -> list[dict]:
        """The validity warnings, each once, with how many points raised it."""
        return self.summary.get("warnings", [])

    def payload(self) -> dict:
        """The JSON object `--json` prints."""
        return {"command": self.command, "run_dir": str(self.run_dir), "cached": self.cached,
                "case_hash": self.case_hash, "warnings": self.warnings, **self.result}

    def table(self, name: str):
        """One of the run's tables as a pandas DataFrame."""
        return read_table(self.run_dir / f"{name}.parquet")


class LoadedInput(Protocol):
    """What a command's `load_input` returns: a validated input, nothing solved yet."""

    case_file: str  # the name the normalised input is written under in the run folder

    def identity(self) -> dict:
        """What keys the run: the normalised input without what changes no result (its title)."""

    def normalised(self) -> dict:
        """The normalised input, itself a valid input file (written as `case_file`)."""


@dataclass
class Outcome:
    """What a command's `compute` returns, before it is written as a run folder.

    Attributes
    ----------
    result : dict
        summary.json's 'result' (checked finite before anything is written).
    tables : dict
        name -> columns (name -> 1D array or list) or a pyarrow.Table.
    warnings : list of dict
        Validity warnings, each once (engine.tables.merge_warnings).
    texts : dict of file name -> text
        Further files of the run (fitk's regression.yaml, compare-exp's master.yaml).
    answered_by : Path or None
        A finished run folder of this key that another process wrote while this one waited (sweep's lock):
        it is returned as a cached run, and nothing is written.
    reported : dict
        What this call did rather than what the run is (a sweep's points computed now): passed to the entry's
        `present`, never stored.
    """

    result: dict
    tables: dict = field(default_factory=dict)
    warnings: list = field(default_factory=list)
    texts: dict = field(default_factory=dict)
    answered_by: Path | None = None
    reported: dict = field(default_factory=dict)


@dataclass(frozen=True)
class RunContext:
    """What a command's `load_input` and `compute` are given.

    Attributes
    ----------
    command : Command
        The registry entry.
    store : RunStore
    force : bool
        Recompute even if stored (partial answers are discarded too).
    progress : callable
        Receives progress messages (the CLI prints them on stderr).
    detail : callable or None
        Receives a single solve's step-by-step messages (--verbose).
    options : dict
        The entry's options (jobs, backend, scheduler), checked.
    key : str or None
        The run's key (set once the input is loaded).
    resources : contextlib.ExitStack
        Held from `compute` until the run is written (a sweep's lock and its Dask client).
    """

    command: Command
    store: RunStore
    force: bool = False
    progress: Progress = quiet
    detail: Progress | None = None
    options: dict = field(default_factory=dict)
    key: str | None = None
    partials: list = field(default_factory=list)  # [(folder, keep_on_failure)], cleaned by execute()
    after_commit: list = field(default_factory=list)  # callables(final run folder), called by execute()
    resources: ExitStack = field(default_factory=ExitStack)

    def partial(self, key: str | None = None, keep_on_failure: bool = False) -> Path:
        """The folder where answers are kept across an interrupted run: `runs/<command>/.partial-<key>`.

        The folder is not created here. execute() removes it once the run is committed, and when the run fails
        with a CaseError or SolverError unless `keep_on_failure`; an interrupt (Ctrl-C) keeps it, so the same
        command resumes. With `force` it is emptied first.
        """
        folder = self.store.root / self.command.name / f".partial-{key or self.key}"
        if self.force:
            shutil.rmtree(folder, ignore_errors=True)
        self.partials.append((folder, keep_on_failure))
        return folder


def command_entry(command: str) -> Command:
    """The registry entry of `command` (CaseError naming the commands there are)."""
    entry = COMMANDS.get(command)
    if entry is None:
        raise CaseError(f"unknown command {command!r}; afms has {', '.join(COMMANDS)}")
    return entry


def checked_options(entry: Command, options: dict) -> dict:
    """The entry's options with their defaults; CaseError for an option it does not take or a bad value."""
    unknown = sorted(set(options) - set(entry.options))
    if unknown:
        raise CaseError(f"afms {entry.name} takes no option {', '.join(unknown)}")
    values = {name: options.get(name, OPTIONS[name].default) for name in entry.options}
    if "jobs" in values and (not isinstance(values["jobs"], int) or values["jobs"] < 1):
        raise CaseError(f"jobs (--jobs): must be >= 1, got {values['jobs']}")
    return values


def execute(command: str, source: str | Path | dict, *, runs_root: str | Path = "runs", force: bool = False,
            progress: Progress | None = None, detail: Progress | None = None, **options: Any) -> RunResult:
    """Run `command` on an input file (or mapping), or answer it from the run store.

    Parameters
    ----------
    command : str
        A subcommand of afms ('head', 'beam1d', 'sweep', ...).
    source : path or dict
        The input file, or its mapping.
    runs_root : path
        Root of the run store.
    force : bool
        Recompute even if the run store has this input.
    progress : callable, optional
        Receives progress messages (the CLI prints them on stderr).
    detail : callable, optional
        Receives a single point's step-by-step solver messages (the modes tried, each F_a iterate); the CLI
        passes them on with --verbose only.
    **options
        The command's options (registry OPTIONS: jobs, backend, scheduler).

    Raises
    ------
    CaseError
        The input cannot be run (nothing is written).
    SolverError
        A solver failed (nothing is written).
    """
    entry = command_entry(command)
    context = RunContext(entry, RunStore(runs_root), force, progress or quiet, detail, checked_options(entry, options))
    loaded = entry.resolve("load_input")(source, context)
    key = case_key(command, loaded.identity())
    if (stored := stored_run(context.store, command, key, force)) is not None:
        return _presented(entry, stored, None)
    context.store.require_writable(command)
    context = replace(context, key=key)
    try:
        with context.resources:
            outcome = entry.resolve("compute")(loaded, context)
            if outcome.answered_by is not None:
                folder = outcome.answered_by
                written = RunResult(command, folder, True, key, RunStore.read_summary(folder))
            else:
                summary = {**summary_header(command, key, source), "warnings": outcome.warnings,
                           "tables": sorted(outcome.tables), "result": outcome.result}
                written = write_run(context.store, command, key, loaded.normalised(), outcome.tables, summary,
                                    context.progress, force, case_file=loaded.case_file, texts=outcome.texts)
            for callback in context.after_commit:
                callback(written.run_dir)
    except (CaseError, SolverError):  # a run that cannot succeed leaves nothing behind (an interrupt keeps it)
        for folder, keep in context.partials:
            if not keep:
                shutil.rmtree(folder, ignore_errors=True)
        raise
    for folder, _ in context.partials:
        shutil.rmtree(folder, ignore_errors=True)
    return _presented(entry, written, None if written.cached else outcome.reported)


def _presented(entry: Command, result: RunResult, reported: dict | None) -> RunResult:
    """The run as the command gives it back (its registry `present` hook, if any)."""
    return result if entry.present is None else entry.resolve("present")(result, reported)


def stored_run(store: RunStore, command: str, key: str, force: bool) -> RunResult | None:
    """The run the store already holds for this key (None if none, or with `force`)."""
    existing = store.find(command, key)
    if existing is None or force:
        return None
    return RunResult(command, existing, True, key, store.read_summary(existing))


def write_run(store: RunStore, command: str, key: str, normalised: dict, tables: dict, summary: dict,
              progress: Callable[[str], None], force: bool, case_file: str = "case.yaml",
              texts: dict[str, str] | None = None) -> RunResult:
    """Write a finished run as one folder, atomically: the normalised input, the tables, extra text files,
    the plots and summary.json (checked finite first). Every command's run is written here.

    Parameters
    ----------
    normalised : dict
        The normalised input (written as `case_file`, and embedded in every table's metadata).
    tables : dict of name -> columns or pyarrow.Table
    summary : dict
        summary.json without 'plots' (added here).
    texts : dict of file name -> text, optional
        Further files of the run.
    """
    import yaml

    check_finite(summary["result"], command)
    metadata = run_metadata(command, key, normalised)
    with store.staging(command, key) as staged:
        atomic_write_text(staged / case_file, yaml.safe_dump(normalised, sort_keys=False, allow_unicode=True))
        for name, columns in tables.items():
            write_table(staged / f"{name}.parquet", columns, metadata)
        for name, text in (texts or {}).items():
            atomic_write_text(staged / name, text)
        summary["plots"] = draw_plots(COMMANDS[command], staged, summary, progress)
        atomic_write_text(staged / SUMMARY_FILE, json.dumps(summary, indent=1, allow_nan=False))
        final = store.commit(staged, command, key, replace=force)
    return RunResult(command, final, False, key, store.read_summary(final))


def summary_header(command: str, key: str, source) -> dict:
    """What every summary.json starts with: the command, the key, the versions, when, from which file."""
    return {
        "command": command,
        "case_hash": key,
        "afms_version": __version__,
        "model_version": MODEL_VERSION,
        "code_digest": code_digest(),
        "schema_version": SCHEMA_VERSION,
        "created_utc": _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds"),
        "source": None if isinstance(source, dict) else str(source),
    }


def draw_plots(entry: Command, folder: Path, summary: dict, progress) -> list[str]:
    """Draw the run's plots from its files; a plotting failure is reported, never loses the results."""
    try:
        return entry.resolve("plot")(folder, summary)
    except Exception as error:  # noqa: BLE001 - plots are secondary to results
        progress(f"warning: plots could not be drawn ({type(error).__name__}: {error})")
        return []


def redraw(run_dir: str | Path) -> RunResult:
    """Draw a finished run's plots again from its stored tables (`afms plot RUN_DIR`), without solving.

    Only the image files and summary.json's 'plots' list change; every table and every result stays as it is.
    A plot that used to exist and is no longer drawn is removed.

    Raises
    ------
    CaseError
        `run_dir` is not a finished afms run folder (no summary.json, or an unknown command).
    SolverError
        A plot could not be drawn (the run folder is left as it was).
    """
    folder = Path(run_dir)
    if not (folder / SUMMARY_FILE).is_file():
        raise CaseError(f"{folder}: not a finished afms run folder (no {SUMMARY_FILE})")
    try:
        summary = RunStore.read_summary(folder)
        command = summary["command"]
    except (ValueError, KeyError, TypeError):
        raise CaseError(f"{folder}: {SUMMARY_FILE} is not an afms run summary") from None
    entry = command_entry(command)
    old_plots = list(summary.get("plots") or [])
    try:  # each image is replaced atomically (plotting.save), so the folder never holds half a file
        drawn = entry.resolve("plot")(folder, summary)
    except Exception as error:  # noqa: BLE001 - named; the tables and results are untouched
        raise SolverError(f"afms plot {folder}: the {command} plots could not be drawn: "
                          f"{type(error).__name__}: {error}") from error
    for name in set(old_plots) - set(drawn):
        (folder / name).unlink(missing_ok=True)
    summary["plots"] = drawn
    atomic_write_text(folder / SUMMARY_FILE, json.dumps(summary, indent=1, allow_nan=False))
    return RunResult(command, folder, True, summary.get("case_hash", folder.name), summary)
