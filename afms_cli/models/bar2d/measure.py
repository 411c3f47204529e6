"""What a bar2d trajectory measures (Sec 4.5): V_ave, heading, y0a, settling, thrust, body angle, head force.

Measured: the head's displacement over each period times f; V_ave is the displacement over the last
`velocity_periods` periods times f / n, its direction `heading_deg`; V_x, V_y are the signed components
of the window's mean velocity (V_ave is their magnitude). The head amplitude y0a is the semi-major axis
of the first-harmonic ellipse of the head's motion over the last period, after removing the period's
drift (a line through its two ends; physics.signals.oscillation_amplitude): the amplitude along the line
the head oscillates on, whatever the swimming direction. With head_motion prescribed, F_a is the
first-harmonic amplitude of the y-force the head needs (`head_force_needed`).

Tethered (head_motion.tethered): the root's x is held too (x_0 = R_H (cos theta_1(0) - cos theta_1)), so
the free coordinates are theta_2..theta_N. thrust_N is the period-mean of the x-force the fluid exerts on
the swimmer over the last period (physics.bar_joint.fluid_force, the trapezoid rule over the period's
samples), signed along the initial body axis from tip to head, -(cos a, sin a) with a = initial.angle: a
swimmer that would swim head-first has thrust_N > 0. It is reported for tethered runs only: a free
swimmer is overdamped, so its fluid force is minus the applied force at every instant (thrust_N would
only repeat -force_x); its stall force is found from V_x against a constant force_x. A run is settled
when the per-period speeds (tethered: thrusts) of the window agree within settle_rtol.

This module owns `measure` and its result `Motion`, and the measurements that need the dynamics again
(`period_thrusts`, `head_force_needed`) or the shape (`body_angle`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from afms_cli.models.bar2d.case import Bar2DCase
from afms_cli.models.bar2d.dynamics import Dynamics
from afms_cli.models.bar2d.integrate import Integration
from afms_cli.models.bar2d.model import Model
from afms_cli.physics import bar_joint
from afms_cli.physics.signals import first_harmonic, oscillation_amplitude


@dataclass(frozen=True)
class Motion:
    """What a trajectory measures (Sec 4.5).

    Attributes
    ----------
    V_ave : float, m/s
    heading : float, rad
        Direction of the head's displacement over the window.
    y0a : float, m
    per_period : dict of str to ndarray, shape (periods,)
        The 'periods' table: period, V_um_s, dx_um, dy_um, heading_deg (and thrust_N, tethered).
    settled : bool
    spread : float
        (max - min) / |mean| of the window's per-period speeds (tethered: thrusts); inf if not judged.
    velocity : tuple of float, m/s
        (V_x, V_y): the window's mean velocity, signed.
    thrust : float or None, N
        Tethered runs: the last period's mean fluid force along tip -> head.
    """

    V_ave: float
    heading: float
    y0a: float
    per_period: dict
    settled: bool
    spread: float
    velocity: tuple = (0.0, 0.0)
    thrust: float | None = None


def period_thrusts(model: Model, run: Integration, samples: int) -> np.ndarray:
    """Mean fluid force (N) along the initial tip -> head axis over each period, shape (periods,).

    The fluid force (physics.bar_joint.fluid_force; with drag models stokes2d and sbt3d, the bodies'
    resistance times their motion relative to the flow) at every sample, averaged over each period by the trapezoid rule (exact for a
    settled periodic force's harmonics below samples / 2).
    """
    dynamics = Dynamics(model)
    backwards = -np.array([math.cos(model.initial_angle), math.sin(model.initial_angle)])  # tip -> head
    along = np.empty(len(run.t))
    for i, (t, q) in enumerate(zip(run.t, run.q)):
        q_dot, _, flow = dynamics.solve_rates(t, q)
        if dynamics.hydrodynamics is not None:
            relative = None if flow is None else dynamics.body_flow(flow)
            force = dynamics.hydrodynamics.fluid_force(q, q_dot, relative)
        else:
            force = bar_joint.fluid_force(dynamics.prepared, q, q_dot, flow)
        along[i] = force @ backwards
    per_period = along[:-1].reshape(-1, samples)
    means = (per_period[:, 1:].sum(axis=1) + 0.5 * (per_period[:, 0] + along[samples::samples])) / samples
    return means * model.scales.force


def _spread(values: np.ndarray) -> float:
    """(max - min) / |mean| of the settling window's values (inf if it cannot be judged; 0 at rest)."""
    if values.size > 1 and not np.any(values):
        return 0.0  # an unforced point of a scan: at rest, and settled
    mean = abs(values.mean()) if values.size else 0.0
    return float((values.max() - values.min()) / mean) if values.size > 1 and mean > 0 else math.inf


def measure(model: Model, case: Bar2DCase, run: Integration) -> Motion:
    """V_ave, V_x, V_y, heading, y0a, the per-period speeds and, tethered, the thrust (module docstring)."""
    samples, periods, window = case.numerics.samples_per_period, case.numerics.periods, case.numerics.velocity_periods
    l, f = model.scales.length, model.scales.frequency
    head = run.q[:, :2] * l
    at_periods = head[::samples]
    steps = np.diff(at_periods, axis=0)
    speeds = np.hypot(steps[:, 0], steps[:, 1]) * f
    displacement = at_periods[-1] - at_periods[-1 - window]
    velocity = (float(displacement[0] * f / window), float(displacement[1] * f / window))
    V_ave = float(np.hypot(*displacement) * f / window)
    heading = float(math.atan2(displacement[1], displacement[0]))
    last = slice(len(run.t) - samples - 1, len(run.t))
    y0a = oscillation_amplitude(head[last], run.t[last])
    tethered = model.prescribed is not None and model.prescribed.tethered
    thrusts = period_thrusts(model, run, samples) if tethered else None
    # settled: the window's periods (at least the last two) agree, in speed (or, tethered, in thrust)
    spread = _spread((thrusts if tethered else speeds)[-max(window, 2):])
    settled = spread <= case.numerics.settle_rtol
    per_period = {
        "period": np.arange(1, periods + 1),
        "V_um_s": speeds * 1e6,
        "dx_um": steps[:, 0] * 1e6,
        "dy_um": steps[:, 1] * 1e6,
        "heading_deg": np.degrees(np.arctan2(steps[:, 1], steps[:, 0])),
    }
    if tethered:
        per_period["thrust_N"] = thrusts
    return Motion(V_ave, heading, float(y0a), per_period, bool(settled), spread, velocity,
                  float(thrusts[-1]) if tethered else None)


def head_force_needed(model: Model, case: Bar2DCase, run: Integration) -> float:
    """First-harmonic amplitude (N) of the y-force a prescribed head motion needs, over the last period."""
    dynamics = Dynamics(model)
    samples = case.numerics.samples_per_period
    rows = range(len(run.t) - samples - 1, len(run.t))
    force = []
    for i in rows:
        t, q = run.t[i], run.q[i]
        q_dot, system, _ = dynamics.solve_rates(t, q)
        residual = system.rhs - system.matrix @ q_dot  # the generalised force the prescribed coordinates lack
        force.append(-residual[1])
    amplitude = first_harmonic(np.asarray(force), run.t[list(rows)])
    return amplitude * model.scales.force




def body_angle(model: Model, case: Bar2DCase, run: Integration) -> float:
    """Direction (rad) of the body over the last period: from its mean tip to its mean head centre."""
    samples = case.numerics.samples_per_period
    last = run.q[-samples - 1:]
    tip = np.array([bar_joint.nodes(q, 1.0, model.chain.head_radius)[-1] for q in last])
    body = tip.mean(axis=0) - last[:, :2].mean(axis=0)
    return math.atan2(-body[1], -body[0])  # tip -> head
