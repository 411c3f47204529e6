"""What each subcommand does, as one importable function (for notebooks and scripts).

Example
-------
>>> from afms_cli import api
>>> run = api.beam1d("configs/table3-3-initial.yaml")
>>> run.result["v_max_um_s"], run.run_dir
>>> run.table("response").plot(x="f_Hz", y="v_um_s")

Each function validates the case, answers it from the run store if it is there (run.cached is then
True) or solves it and writes its run folder, and returns an engine.pipeline.RunResult. Errors are raised as
afms_cli.errors.CaseError (bad input) and SolverError (a failed solve); nothing is written then.
Every function is engine.pipeline.execute with the command's name.
"""

from __future__ import annotations

from pathlib import Path
from typing import Callable

from afms_cli.engine.pipeline import RunResult, execute


def head(case: str | Path | dict, *, runs_root: str | Path = "runs", force: bool = False,
         progress: Callable[[str], None] | None = None) -> RunResult:
    """Head heave and pitch amplitudes from the acoustic drive (Sec 3.2, Eq 3.1-3.3)."""
    return execute("head", case, runs_root=runs_root, force=force, progress=progress)


def beam1d(case: str | Path | dict, *, runs_root: str | Path = "runs", force: bool = False,
           progress: Callable[[str], None] | None = None) -> RunResult:
    """The 1D beam swimmer of Chapter 3: velocity, motility, resonances, profile, transient."""
    return execute("beam1d", case, runs_root=runs_root, force=force, progress=progress)


def bar2d(case: str | Path | dict, *, runs_root: str | Path = "runs", force: bool = False,
          progress: Callable[[str], None] | None = None) -> RunResult:
    """The 2D bar-joint swimmer of Chapter 4 (corrected RFT): trajectory, V_ave, y0a, F_a, heading.

    run.result holds 'V_ave_um_s', 'y0a_um', 'F_a_N', 'heading_deg', 'periods', 'nfev', ...; run.table
    reads 'trajectory', 'periods', 'centreline' and 'bars'.
    """
    return execute("bar2d", case, runs_root=runs_root, force=force, progress=progress)


def fitk(fit_file: str | Path | dict, *, runs_root: str | Path = "runs", force: bool = False, jobs: int = 2,
         backend: str = "loky", scheduler: str | None = None,
         progress: Callable[[str], None] | None = None) -> RunResult:
    """Calibrate the CRFT factor K against FSI results (Sec 4.6-4.7) and regress it (Table 4-1).

    run.result holds 'fits' (one {case, K, V_fsi_um_s, V_model_um_s, rel_error, solves, ...} per FSI row),
    'regression' and, for mode shared, 'shared'; run.table reads 'fits', 'evaluations', 'trajectories',
    'regression'; run.run_dir / 'regression.yaml' is a K-formula file for `drag.K: {from: ...}`. With
    `fsi.model` the FSI rows are solved by afms first (`backend` 'dask' with `scheduler` sends them to a cluster).
    """
    return execute("fitk", fit_file, runs_root=runs_root, force=force, jobs=jobs, backend=backend,
                   scheduler=scheduler, progress=progress)


def compare_exp(compare_file: str | Path | dict, *, runs_root: str | Path = "runs", force: bool = False, jobs: int = 2,
                progress: Callable[[str], None] | None = None) -> RunResult:
    """Fit DMA master curves (Sec 5.2, Eq 5.3) and/or compare experiments with beam1d and bar2d (Sec 3.9, 5.5).

    run.result holds 'C1', 'C2' (their standard errors, the collapse residual) for a materials fit, and
    'rows', 'max_rel_deviation', 'median_rel_deviation', 'models', 'calibration' for experiments;
    run.table reads 'predictions', 'curves', 'calibration', 'master_curve', 'dma_points', 'shift_factors';
    run.run_dir / 'master.yaml' is a master-curve file for `material: {from: ..., at: actuation}`.
    """
    return execute("compare-exp", compare_file, runs_root=runs_root, force=force, jobs=jobs, progress=progress)


def steer(steer_file: str | Path | dict, *, runs_root: str | Path = "runs", force: bool = False,
          progress: Callable[[str], None] | None = None) -> RunResult:
    """Steer a bar2d swimmer by scheduled or closed-loop acoustic and magnetic actuation (Sec 4.8).

    run.result holds 'final_heading_deg', 'path_length_um' and, for navigation, 'waypoints_reached',
    'max_cross_track_um'; run.table reads 'trajectory', 'periods', 'frames', 'waypoints'.
    """
    return execute("steer", steer_file, runs_root=runs_root, force=force, progress=progress)


def sweep(sweep_file: str | Path | dict, *, runs_root: str | Path = "runs", force: bool = False, jobs: int = 2,
          backend: str = "loky", scheduler: str | None = None,
          progress: Callable[[str], None] | None = None) -> RunResult:
    """A sweep or an optimisation over any built solver; resumes an interrupted one (see afms_cli.workflows.sweep).

    run.result holds 'points', 'points_computed', 'points_cached', 'points_failed', 'table' (the Parquet
    file, a row per point) and, for an optimisation, 'optimum'; run.table('sweep') reads the table.
    """
    return execute("sweep", sweep_file, runs_root=runs_root, force=force, jobs=jobs, backend=backend,
                   scheduler=scheduler, progress=progress)


def plot(run_dir: str | Path) -> RunResult:
    """Redraw a finished run's plots from its stored tables, without solving (`afms plot RUN_DIR`)."""
    from afms_cli.engine.pipeline import redraw

    return redraw(run_dir)
