"""The command registry: one entry per subcommand of the design card (cases, solver, plots).

Entries name their modules as strings so that looking a command up (for `afms --help`, or for a
cached answer) imports neither numpy nor scipy. Adding a model means adding one entry here.
"""

from __future__ import annotations

import importlib
from dataclasses import dataclass


@dataclass(frozen=True)
class SolverEntry:
    """How a subcommand is run.

    Attributes
    ----------
    name : str
        Subcommand name.
    summary : str
        One line for `afms --help`.
    case_model : str or None
        'module:Class' of its pydantic case model (None: not built yet).
    solve_point : str or None
        'module:function' solving one validated case point -> PointResult.
    plot : str or None
        'module:function' drawing a finished run folder.
    ignored_sections : tuple of str
        Case sections of other commands that this one drops without error.
    best_point_tables : tuple of str
        Detail tables kept only for the best point of a scan (all series keep theirs).
    issue : int or None
        The issue that builds it, for commands not built yet.
    plan_block, solve_block : str or None
        'module:function' pair evaluating many points of one base case at once (used by sweeps):
        plan_block(base_case, probe_columns) -> plan or None (None: this sweep goes point by point);
        solve_block(plan, columns) -> (results, errors, warnings).
    runner : str or None
        'module:function' running the whole command itself (sweep), instead of runs.run.
    result_keys : tuple of str
        The numeric headline results a point can have (columns of a sweep table; what a sweep may
        optimise or report). Which of them a given case has depends on the case (e.g. a band).
    """

    name: str
    summary: str
    case_model: str | None = None
    solve_point: str | None = None
    plot: str | None = None
    ignored_sections: tuple[str, ...] = ()
    best_point_tables: tuple[str, ...] = ()
    issue: int | None = None
    plan_block: str | None = None
    solve_block: str | None = None
    runner: str | None = None
    result_keys: tuple[str, ...] = ()

    @property
    def built(self) -> bool:
        return self.solve_point is not None or self.runner is not None

    def load(self, attribute: str):
        """Import and return the object named by one of the 'module:name' attributes."""
        module_name, _, name = getattr(self, attribute).partition(":")
        return getattr(importlib.import_module(module_name), name)


SOLVERS: dict[str, SolverEntry] = {
    entry.name: entry
    for entry in (
        SolverEntry("head", "Head heave and pitch amplitudes from the acoustic drive (Sec 3.2, Eq 3.1-3.3).",
                    case_model="afms_cli.schema.common:HeadCase", solve_point="afms_cli.models.head.solve:solve_point",
                    plot="afms_cli.models.head.plot:plot_run",
                    result_keys=("p_Pa", "f_Hz", "y0a_m", "theta0a_rad", "phi_h_deg", "A_acou_m", "y0a_over_A_acou",
                                 "K_u_particle_m_per_Pa_s"),
                    ignored_sections=("flagellum", "material", "drag", "numerics", "outputs", "groups")),
        SolverEntry("beam1d", "1D beam swimmer: velocity, motility, resonances, profile (Chapter 3, App. A).",
                    case_model="afms_cli.schema.common:Beam1DCase", solve_point="afms_cli.models.beam1d.solve:solve_point",
                    plot="afms_cli.models.beam1d.plot:plot_run", best_point_tables=("profile", "transient"),
                    plan_block="afms_cli.models.beam1d.block:plan_block",
                    solve_block="afms_cli.models.beam1d.block:solve_block",
                    result_keys=("V_cs", "V_cs_1e6", "Sp", "omega_ns", "gamma", "max_slope_rad", "f_Hz", "v_um_s", "c_bar",
                                 "efficiency", "y0a_m", "theta0a_rad", "tip_amplitude_m", "v_max_um_s",
                                 "f_at_max_Hz")),
        SolverEntry("sweep", "Parameter sweeps, maps and design optimisation over any solver (Chapter 3 maps).",
                    runner="afms_cli.workflows.sweep.run:run_sweep", plot="afms_cli.workflows.sweep.plot:plot_run"),
        SolverEntry("bar2d", "2D bar-joint swimmer with corrected RFT: trajectory, V_ave, y0a, F_a (Chapter 4.3-4.5).",
                    case_model="afms_cli.models.bar2d.case:Bar2DCommandCase", solve_point="afms_cli.models.bar2d.solve:solve_point",
                    plot="afms_cli.models.bar2d.plot:plot_run", best_point_tables=("trajectory", "centreline"),
                    result_keys=("V_ave_um_s", "V_x_um_s", "V_y_um_s", "y0a_um", "F_a_N", "thrust_N", "heading_deg",
                                 "body_angle_deg", "Sp", "omega_ns", "periods", "nfev", "njev", "bars",
                                 "period_spread", "beta"),
                    ),
        SolverEntry("fitk", "Calibrate the CRFT factor K against FSI results; K regressions (Chapter 4.6-4.7, Table 4-1).",
                    runner="afms_cli.workflows.fitk.run:run_fitk", plot="afms_cli.workflows.fitk.plot:plot_run"),
        SolverEntry("steer", "Acoustic and magneto-acoustic steering, closed-loop navigation (Sec 4.8).",
                    runner="afms_cli.workflows.steer.run:run_steer", plot="afms_cli.workflows.steer.plot:plot_run"),
        SolverEntry("compare-exp", "Materials (DMA/WLF master curves) and experiments against the models (Sec 3.9, Chapter 5).",
                    runner="afms_cli.workflows.compare_exp.run:run_compare_exp", plot="afms_cli.workflows.compare_exp.plot:plot_run"),
    )
}


def case_models() -> dict:
    """{command: case model class} of every command validated by runs.run (imports the case modules)."""
    return {name: entry.load("case_model") for name, entry in SOLVERS.items() if entry.case_model is not None}
