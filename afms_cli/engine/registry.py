"""The command registry: every subcommand of afms, what it reads, computes, draws and prints.

Two kinds of command exist:
- a **ModelCommand** (head, beam1d, bar2d): a case file gives one or more points, each solved by the
  model's `solve_point` into a PointResult; a sweep can vary it;
- a **Workflow** (sweep, fitk, steer, compare-exp): a file that leads to many model solves.

Both run through the one pipeline (engine.pipeline.execute), which calls the entry's `load_input`,
keys the run, answers it from the run store or calls `compute`, and writes the run folder; the CLI
builds each command's options and its printed lines from the entry (`options`, `describe`). Entries
name their functions as 'module:attribute' strings, so looking a command up (for `afms --help`, or for
a cached answer) imports neither numpy nor scipy. A new model is one folder under afms_cli/models/
plus one entry here; tests/test_contract.py then checks it at once.
"""

from __future__ import annotations

import importlib
from dataclasses import dataclass
from typing import Any


@dataclass(frozen=True)
class Option:
    """A command-line option some commands take beside the common ones (--json, --force, --runs, -v).

    Attributes
    ----------
    name : str
        Keyword under which execute() receives it.
    flags : tuple of str
    kind : type
    default : object
    help : str
        May hold '{workers}', replaced by the command's `workers` text.
    """

    name: str
    flags: tuple[str, ...]
    kind: type
    default: Any
    help: str


#: The options a command can list in its `options`.
OPTIONS: dict[str, Option] = {
    option.name: option for option in (
        Option("jobs", ("--jobs", "-j"), int, 2, "Worker processes for {workers} (joblib loky)."),
        Option("backend", ("--backend",), str, "loky", "loky (this machine) or dask (a Dask cluster)."),
        Option("scheduler", ("--scheduler",), str, None, "Dask scheduler address, with --backend dask."),
    )
}


@dataclass(frozen=True, kw_only=True)
class Command:
    """What every subcommand has.

    Attributes
    ----------
    name : str
        Subcommand name.
    summary : str
        One line for `afms --help`.
    input_help : str
        What the command's file argument is.
    load_input : str
        'module:function' (source, RunContext) -> a loaded input with identity(), normalised() and case_file;
        raises CaseError. Nothing is solved or written.
    compute : str
        'module:function' (loaded, RunContext) -> pipeline.Outcome.
    plot : str
        'module:function' (run folder, summary) -> list of file names; reads tables only (`afms plot`).
    describe : str
        'module:function' (result, Command) -> list of lines the CLI prints under its first line.
    options : tuple of str
        Names in OPTIONS this command takes.
    workers : str
        What its --jobs workers do (for the option's help).
    kept_when_interrupted : str or None
        What an interrupted run keeps, for the CLI's message ('the finished chunks are stored'); None: nothing
        is kept (and nothing was written).
    present : str or None
        'module:function' (RunResult, reported dict or None for a cached answer) -> RunResult: adds to the
        returned result what describes this call rather than the run (a sweep's points computed now).
    """

    name: str
    summary: str
    input_help: str
    load_input: str
    compute: str
    plot: str
    describe: str
    options: tuple[str, ...] = ()
    workers: str = ""
    kept_when_interrupted: str | None = None
    present: str | None = None

    def resolve(self, attribute: str):
        """Import and return the object named by one of the 'module:name' attributes."""
        module_name, _, name = getattr(self, attribute).partition(":")
        return getattr(importlib.import_module(module_name), name)


@dataclass(frozen=True, kw_only=True)
class ModelCommand(Command):
    """A point model (what a sweep can vary).

    Attributes
    ----------
    case_model : str
        'module:Class' of its pydantic case model.
    solve_point : str
        'module:function' (validated case, detail progress) -> PointResult.
    result_keys : tuple of str
        The numeric headline results a point can have (columns of a sweep table; what a sweep may optimise or
        report). Which of them a given case has depends on the case (e.g. a band).
    ranking_keys : tuple of str
        Summary keys tried in turn to rank the points of a scan (the best point's figures head the summary).
    shown_keys : tuple of str
        Headline keys the CLI prints, in this order, when present.
    velocity_key, amplitude_key : str
        The swimming velocity (um/s) and the head amplitude a comparison with experiments reads.
    amplitude_to_um : float
        Factor from `amplitude_key`'s unit to um.
    best_point_tables : tuple of str
        Detail tables kept only for the best point of a scan (all series keep theirs).
    ignored_sections : tuple of str
        Case sections of other commands that this one drops without error.
    plan_block, solve_block : str or None
        'module:function' pair evaluating many points of one base case at once (used by sweeps):
        plan_block(base_case, probe_columns) -> plan or None (None: this sweep goes point by point);
        solve_block(plan, columns) -> (results, errors, warnings).
    prepare : str or None
        'module:function' (cases, runs_root, execution, progress) -> cases: what must be computed, and cached in
        the run store, before a case can be solved (bar2d: a K calibrated against a reference model,
        `K: {from: stokes2d}`). Every command that solves this model's cases calls it first.
    """

    load_input: str = "afms_cli.engine.points:load_points"
    compute: str = "afms_cli.engine.points:solve_points"
    describe: str = "afms_cli.engine.points:describe_points"
    input_help: str = "Case file (YAML)."
    case_model: str
    solve_point: str
    result_keys: tuple[str, ...] = ()
    ranking_keys: tuple[str, ...] = ()
    shown_keys: tuple[str, ...] = ()
    velocity_key: str | None = None
    amplitude_key: str | None = None
    amplitude_to_um: float = 1.0
    best_point_tables: tuple[str, ...] = ()
    ignored_sections: tuple[str, ...] = ()
    plan_block: str | None = None
    solve_block: str | None = None
    prepare: str | None = None


@dataclass(frozen=True, kw_only=True)
class Workflow(Command):
    """A command that runs many model solves from one file."""


COMMANDS: dict[str, Command] = {
    entry.name: entry
    for entry in (
        ModelCommand(
            name="head", summary="Head heave and pitch amplitudes from the acoustic drive (Sec 3.2, Eq 3.1-3.3).",
            case_model="afms_cli.models.head.case:HeadCase", solve_point="afms_cli.models.head.solve:solve_point",
            plot="afms_cli.models.head.plot:plot_run",
            result_keys=("p_Pa", "f_Hz", "y0a_m", "theta0a_rad", "phi_h_deg", "A_acou_m", "y0a_over_A_acou",
                         "K_u_particle_m_per_Pa_s"),
            ranking_keys=("y0a_m",), shown_keys=("p_Pa", "y0a_m", "theta0a_rad", "A_acou_m", "f_Hz"),
            ignored_sections=("flagellum", "material", "drag", "numerics", "outputs", "groups")),
        ModelCommand(
            name="beam1d", summary="1D beam swimmer: velocity, motility, resonances, profile (Chapter 3, App. A).",
            case_model="afms_cli.models.beam1d.case:Beam1DCase", solve_point="afms_cli.models.beam1d.solve:solve_point",
            plot="afms_cli.models.beam1d.plot:plot_run", describe="afms_cli.models.beam1d.describe:describe",
            best_point_tables=("profile", "transient"),
            plan_block="afms_cli.models.beam1d.block:plan_block", solve_block="afms_cli.models.beam1d.block:solve_block",
            result_keys=("V_cs", "V_cs_1e6", "Sp", "omega_ns", "gamma", "max_slope_rad", "f_Hz", "v_um_s", "c_bar",
                         "efficiency", "y0a_m", "theta0a_rad", "tip_amplitude_m", "v_max_um_s", "f_at_max_Hz"),
            ranking_keys=("v_max_um_s", "v_um_s", "V_cs", "y0a_m"),
            shown_keys=("y0a_m", "theta0a_rad", "f_Hz", "v_um_s", "V_cs_1e6", "c_bar", "efficiency", "Sp", "omega_ns",
                        "v_max_um_s", "f_at_max_Hz"),
            velocity_key="v_um_s", amplitude_key="y0a_m", amplitude_to_um=1e6),
        Workflow(
            name="sweep", summary="Parameter sweeps, maps and design optimisation over any solver (Chapter 3 maps).",
            input_help="Sweep file (YAML).", load_input="afms_cli.workflows.sweep.run:load_input",
            compute="afms_cli.workflows.sweep.run:compute", plot="afms_cli.workflows.sweep.plot:plot_run",
            describe="afms_cli.workflows.sweep.describe:describe", options=("jobs", "backend", "scheduler"),
            workers="the points", kept_when_interrupted="the finished chunks are stored", present="afms_cli.workflows.sweep.run:present"),
        ModelCommand(
            name="bar2d",
            summary="2D bar-joint swimmer with corrected RFT: trajectory, V_ave, y0a, F_a (Chapter 4.3-4.5).",
            case_model="afms_cli.models.bar2d.case:Bar2DCommandCase", solve_point="afms_cli.models.bar2d.solve:solve_point",
            plot="afms_cli.models.bar2d.plot:plot_run", describe="afms_cli.models.bar2d.describe:describe",
            best_point_tables=("trajectory", "centreline"),
            result_keys=("V_ave_um_s", "V_x_um_s", "V_y_um_s", "y0a_um", "F_a_N", "thrust_N", "heading_deg",
                         "body_angle_deg", "Sp", "omega_ns", "periods", "nfev", "njev", "bars", "period_spread", "beta"),
            shown_keys=("V_ave_um_s", "V_x_um_s", "V_y_um_s", "heading_deg", "y0a_um", "F_a_N", "thrust_N", "Sp",
                        "omega_ns"),
            velocity_key="V_ave_um_s", amplitude_key="y0a_um",
            prepare="afms_cli.workflows.fitk.reference:calibrate_cases"),
        Workflow(
            name="fitk",
            summary="Calibrate the CRFT factor K against FSI results; K regressions (Chapter 4.6-4.7, Table 4-1).",
            input_help="Fit file (YAML).", load_input="afms_cli.workflows.fitk.run:load_input",
            compute="afms_cli.workflows.fitk.run:compute", plot="afms_cli.workflows.fitk.plot:plot_run",
            describe="afms_cli.workflows.fitk.describe:describe", options=("jobs", "backend", "scheduler"),
            workers="the FSI rows",
            kept_when_interrupted="the solves finished so far are kept"),
        Workflow(
            name="steer", summary="Acoustic and magneto-acoustic steering, closed-loop navigation (Sec 4.8).",
            input_help="Steering file (YAML).", load_input="afms_cli.workflows.steer.run:load_input",
            compute="afms_cli.workflows.steer.run:compute", plot="afms_cli.workflows.steer.plot:plot_run",
            describe="afms_cli.workflows.steer.describe:describe"),
        Workflow(
            name="compare-exp",
            summary="Materials (DMA/WLF master curves) and experiments against the models (Sec 3.9, Chapter 5).",
            input_help="Compare-exp file (YAML): a materials fit and/or experiments.",
            load_input="afms_cli.workflows.compare_exp.run:load_input",
            compute="afms_cli.workflows.compare_exp.run:compute", plot="afms_cli.workflows.compare_exp.plot:plot_run",
            describe="afms_cli.workflows.compare_exp.describe:describe", options=("jobs",), workers="the model solves",
            kept_when_interrupted="the solves finished so far are kept"),
    )
}


def model_commands() -> dict[str, ModelCommand]:
    """The point models, by name (what a sweep can vary and compare-exp can predict with)."""
    return {name: entry for name, entry in COMMANDS.items() if isinstance(entry, ModelCommand)}


def case_models() -> dict:
    """{command: case model class} of every point model (imports the case modules)."""
    return {name: entry.resolve("case_model") for name, entry in model_commands().items()}
