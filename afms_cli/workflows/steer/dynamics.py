"""`afms steer`: acoustic and magneto-acoustic manoeuvres and closed-loop navigation (Sec 4.8).

The swimmer is a bar2d case, solved by models.bar2d in its Appendix C units (l, f, mu). What changes is
the actuation (Sec 4.8): the head force is (F_ac(t) d(t) + (F_x(t), F_y(t))) cos(omega t), with d(t) the
unit vector of the acoustic wave vector's angle; the head torque is a direct torque tau(t) plus, with a
magnet, m x b = m b(t) sin(phi_b(t) - theta_1 - axis) (physics.steering; the easy axis turns with the
head, which is fixed to bar 1, so this torque depends on the state and is added in the right-hand side,
its derivative in the analytic Jacobian: SteeringDynamics, through bar2d's extra_head_torque hook);
with `acoustic_fluid`, the fluid oscillates along d(t) too, u = dA/dt of A d cos(omega t + phase)
(infinite wavelength), on top of the swimmer case's own flow (a disturbance). Schedules are piecewise
linear in acoustic periods; the integration is split at their corners.

Navigation closes the loop once per period: from the head's position and the direction of its last
period's displacement (its heading), a line-of-sight guidance law points at the current waypoint (the
next one once the head is within the arrival radius). With a magnet (actuators acoustic+magnetic) the
field is turned, by at most max_turn_rate per period, towards the direction that aligns bar 1 with the
desired heading (the magnet pulls the easy axis onto b), and the wave vector is kept perpendicular to the
desired heading (Sec 4.8: the swimmer moves perpendicular to the head force). Acoustic only, the wave
vector is set perpendicular to the current heading and turned against the heading error by gain x the
error, rate limited: a swimmer turns opposite to a turn of the wave vector (Fig 4-20: the wave from 90 to
60 deg turns the swimmer from 0 to +5 deg and on towards 60). After the last waypoint the acoustic force
and the field are switched off. The controller assumes the swimmer is slow against one period (it acts on period averages) and
that it swims head first.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from afms_cli.models.bar2d.case import Bar2DCase
from afms_cli.workflows.steer.case import ZERO_BEFORE, SteerFile
from afms_cli.errors import SolverError
from afms_cli.physics import bar_joint, steering
from afms_cli.models.bar2d.dynamics import Dynamics, solve_spd
from afms_cli.models.bar2d.integrate import integrate
from afms_cli.models.bar2d.measure import measure
from afms_cli.models.bar2d.model import FlowField, Model, build_model
from afms_cli.models.bar2d.solve import case_label
from afms_cli.models.bar2d.validity import validity
from afms_cli.models.base import PointResult, ValidityWarning, naming_the_case, plausibility_warnings

#: An actuator without segments (acoustic_angle: 90 deg, the y axis; the rest 0).
DEFAULTS = {"acoustic_angle": math.pi / 2}
#: Actuators whose values are angles (in rad inside the solver; the case gives degrees).
ANGLES = ("acoustic_angle", "field_angle")


@dataclass
class Schedule:
    """One actuator's piecewise-linear schedule in periods; the last value holds after the last segment."""

    segments: list  # (start, stop, first, last), sorted, contiguous
    before: float  # value before the first segment
    pulse: bool = False  # 0 after the last segment (forces, torque, field strength) instead of holding

    def __call__(self, t: float) -> float:
        if not self.segments or t < self.segments[0][0]:
            return self.before
        for start, stop, first, last in self.segments:
            if t < stop:
                return first + (last - first) * (t - start) / (stop - start)
        return 0.0 if self.pulse else self.segments[-1][3]


def schedules(spec: SteerFile) -> dict[str, Schedule]:
    """Every actuator's schedule in SI (angles in rad)."""
    out = {}
    for name in ("acoustic_force", "acoustic_angle", "force_x", "force_y", "torque", "field_angle", "field_strength"):
        mine = sorted((s for s in spec.schedule if s.actuator == name), key=lambda s: s.periods[0])
        convert = math.radians if name in ANGLES else float
        segments = [(s.periods[0], s.periods[1], convert(s.ends()[0]), convert(s.ends()[1])) for s in mine]
        before = 0.0 if (name in ZERO_BEFORE or not segments) else segments[0][2]
        if not segments:
            before = DEFAULTS.get(name, 0.0)
        out[name] = Schedule(segments, before, pulse=name in ZERO_BEFORE)
    return out


@dataclass
class Actuation:
    """What the actuators do at time t (periods): schedules, or the controller's commands per period."""

    schedules: dict
    commands: dict = field(default_factory=dict)  # name -> {period index: value}
    _last: tuple | None = None  # (t, head force, wave angle) of the latest call

    def value(self, name: str, t: float) -> float:
        """Actuator `name` at time t (periods), SI (angles in rad): the controller's command, else the schedule."""
        commanded = self.commands.get(name)
        if commanded:
            period = min(int(math.floor(t + 1e-12)), max(commanded))
            while period not in commanded and period > 0:
                period -= 1
            return commanded.get(period, self.schedules[name](t))
        return self.schedules[name](t)

    def command(self, name: str, period: int, value: float) -> None:
        """The controller sets an actuator from `period` on (the cached head force is dropped)."""
        self.commands.setdefault(name, {})[period] = value
        self._last = None

    def wave_angle(self, t: float) -> float:
        """The wave vector's angle (rad), from the cache of the latest head force when it is at t."""
        self.head_force(t)
        return self._last[2]

    def head_force(self, t: float) -> tuple[float, float]:
        """(F_x, F_y) amplitudes in N (before the carrier cos omega t); the last time's is reused."""
        if self._last is not None and self._last[0] == t:
            return self._last[1]
        angle = self.value("acoustic_angle", t)
        amplitude = self.value("acoustic_force", t)
        force = (amplitude * math.cos(angle) + self.value("force_x", t), amplitude * math.sin(angle) + self.value("force_y", t))
        self._last = (t, force, angle)
        return force


@dataclass(frozen=True)
class CarriedForce:
    """A bar2d actuation component: one axis of the steering head force, carried by cos(2 pi t~)."""

    actuation: Actuation
    axis: int
    scale: float  # N per solver unit

    def value(self, t: float, harmonic_scale: float = 1.0) -> float:
        """The head force's component at t (periods), solver units (harmonic_scale is not used)."""
        return self.actuation.head_force(t)[self.axis] * math.cos(2 * math.pi * t) / self.scale

    @property
    def harmonic_amplitude(self) -> float:
        """0: the steering force is not a harmonic part bar2d could scale."""
        return 0.0


@dataclass(frozen=True)
class DirectTorque:
    """The scheduled head torque (not carried)."""

    actuation: Actuation
    scale: float

    def value(self, t: float, harmonic_scale: float = 1.0) -> float:
        """The scheduled torque at t (periods), solver units (harmonic_scale is not used)."""
        return self.actuation.value("torque", t) / self.scale

    @property
    def harmonic_amplitude(self) -> float:
        """0: the torque has no harmonic part."""
        return 0.0


@dataclass(frozen=True)
class SteeringFlow:
    """The case's flow plus the fluid's oscillation along the wave vector (uniform: infinite wavelength)."""

    base: FlowField | None
    actuation: Actuation
    amplitude: float  # A_acou / l
    phase: float  # rad

    def at(self, q: np.ndarray, lever: np.ndarray, t: float) -> bar_joint.Flow:
        """The flow at the bars' midpoints and the root for state q at t (bar2d's FlowField.at, plus the wave's)."""
        angle = self.actuation.wave_angle(t)
        speed = -2 * math.pi * self.amplitude * math.sin(2 * math.pi * t + self.phase)  # dA/dt~
        u = np.array([speed * math.cos(angle), speed * math.sin(angle)])
        bars = q.shape[0] - 2
        if self.base is not None:
            flow = self.base.at(q, lever, t)
            return bar_joint.Flow(flow.bars + u, flow.bars_gradient, flow.head + u, flow.head_gradient)
        return bar_joint.Flow(np.broadcast_to(u, (bars, 2)), np.zeros((bars, 2, 2)), u, np.zeros((2, 2)))


class SteeringDynamics(Dynamics):
    """bar2d's dynamics with the magnet's torque m x b, which depends on bar 1's angle."""

    def __init__(self, model: Model, actuation: Actuation, magnet):
        super().__init__(model)
        self.actuation, self.magnet = actuation, magnet

    def magnetic_torque(self, t: float, q: np.ndarray) -> float:
        """m x b in N m at (t, q)."""
        if self.magnet is None:
            return 0.0
        return float(steering.magnetic_torque(self.magnet.moment, q[2] + math.radians(self.magnet.axis),
                                              self.actuation.value("field_strength", t),
                                              self.actuation.value("field_angle", t)))

    def extra_head_torque(self, t: float, q: np.ndarray) -> float | None:
        """The magnet's m x b in solver units (bar2d's hook: it enters the right-hand side); None without a magnet."""
        if self.magnet is None:
            return None
        return self.magnetic_torque(t, q) / self.model.scales.torque

    def jacobian(self, t: float, y: np.ndarray) -> np.ndarray:
        """bar2d's analytic Jacobian plus the magnet's term A^-1 e_theta1 d(m x b)/d theta_1."""
        J = super().jacobian(t, y)
        if self.magnet is None:
            return J
        system, _ = self.assemble(t, y)
        angle = math.radians(self.magnet.axis)
        d_torque = -self.magnet.moment * self.actuation.value("field_strength", t) * math.cos(
            self.actuation.value("field_angle", t) - y[2] - angle)  # d/d theta_1 of m b sin(phi_b - theta_1 - axis)
        unit = np.zeros(y.size)
        unit[2] = d_torque / self.model.scales.torque
        J[:, 2] += solve_spd(system.matrix, unit)
        return J


@dataclass
class Controller:
    """Line-of-sight heading control through waypoints, once per period (see the module docstring)."""

    spec: object  # cases.steer.Navigation
    magnet: object
    actuation: Actuation
    length_scale: float  # l, m
    index: int = 0
    reached: list = field(default_factory=list)  # period at which each waypoint was reached
    last_position: np.ndarray | None = None
    field_angle: float | None = None
    wave_angle: float | None = None

    def arrivals(self, t: float, q: np.ndarray) -> None:
        """Count the waypoints the head is within reach of at time t (also called at the run's end)."""
        position = q[:2] * self.length_scale
        waypoints = self.spec.waypoints
        while self.index < len(waypoints) and np.hypot(*(position - np.array(waypoints[self.index]))) < self.spec.arrival_radius:
            self.reached.append(int(round(t)))
            self.index += 1

    def __call__(self, t: float, q: np.ndarray) -> None:
        if abs(t - round(t)) > 1e-9:  # a schedule's corner inside a period: the controller acts once per period
            return
        period = int(round(t))
        position = q[:2] * self.length_scale
        waypoints = [np.array(w) for w in self.spec.waypoints]
        self.arrivals(t, q)
        body = q[2] + math.pi  # head first: the swimmer moves against bar 1's direction
        heading = body
        if self.last_position is not None and np.hypot(*(position - self.last_position)) > 1e-3 * self.spec.arrival_radius:
            heading = math.atan2(*(position - self.last_position)[::-1])
        self.last_position = position
        rate = math.radians(self.spec.max_turn_rate)
        command = self.actuation.command
        if self.index >= len(waypoints):  # arrived: stop propelling and steering
            command("acoustic_force", period, 0.0)
            if self.spec.actuators == "acoustic+magnetic":
                command("field_strength", period, 0.0)
            return
        desired = steering.bearing(position, waypoints[self.index])
        error = float(steering.wrap_angle(desired - heading))
        command("acoustic_force", period, self.spec.acoustic_force)
        if self.spec.actuators == "acoustic+magnetic":
            target_field = desired + math.pi + math.radians(self.magnet.axis)  # aligns bar 1 against the desired heading
            self.field_angle = _turn_towards(self.field_angle, target_field, rate, start=q[2] + math.radians(self.magnet.axis))
            command("field_angle", period, self.field_angle)
            command("field_strength", period, self.spec.field_strength)
            target_wave = desired + math.pi / 2
        else:  # perpendicular to the current heading, turned against the error (the swimmer turns against the wave, Fig 4-20)
            target_wave = heading + math.pi / 2 - self.spec.gain * error
        self.wave_angle = _turn_towards(self.wave_angle, target_wave, rate, start=body + math.pi / 2)
        command("acoustic_angle", period, self.wave_angle)


def _turn_towards(current: float | None, target: float, rate: float, start: float) -> float:
    """current moved towards target (the short way) by at most rate; from start when there is no current."""
    current = start if current is None else current
    step = float(steering.wrap_angle(target - current))
    return current + max(-rate, min(rate, step))


def swimmer_case(spec: SteerFile, swimmer: Bar2DCase) -> Bar2DCase:
    """The swimmer with the steering's length of run (its own head force replaced by the steering's)."""
    numerics = swimmer.numerics.model_copy(update={"periods": spec.periods,
                                                  "velocity_periods": min(swimmer.numerics.velocity_periods, spec.periods)})
    return swimmer.model_copy(update={"numerics": numerics})


def solve(spec: SteerFile, swimmer: Bar2DCase, progress: Callable[[str], None] = lambda m: None) -> PointResult:
    """Run a steering file's manoeuvre or navigation.

    Returns
    -------
    PointResult
        summary: final_heading_deg, final_body_angle_deg, path_length_um, waypoints_reached,
        max_cross_track_um, ...; tables: trajectory, periods, frames, waypoints (navigation).
    """
    case = swimmer_case(spec, swimmer)
    with naming_the_case("steer", case_label(case), case):
        return _solve(spec, case, progress)


def _solve(spec: SteerFile, case: Bar2DCase, progress) -> PointResult:
    base = build_model(case)
    actuation = Actuation(schedules(spec))
    scales = base.scales
    flow = base.flow
    if spec.acoustic_fluid is not None and spec.acoustic_fluid.amplitude > 0:
        flow = SteeringFlow(base.flow, actuation, spec.acoustic_fluid.amplitude / scales.length,
                            math.radians(spec.acoustic_fluid.phase))
    corners = sorted({t for s in spec.schedule for t in s.periods if 0 < t < spec.periods})
    if spec.navigation is not None:
        corners = sorted(set(corners) | set(range(1, spec.periods)))
    model = dataclasses.replace(
        base, force_x=CarriedForce(actuation, 0, scales.force), force_y=CarriedForce(actuation, 1, scales.force),
        torque=DirectTorque(actuation, scales.torque), flow=flow, prescribed=None, breakpoints=tuple(float(t) for t in corners))
    dynamics = SteeringDynamics(model, actuation, spec.magnet)
    controller = None
    if spec.navigation is not None:
        controller = Controller(spec.navigation, spec.magnet, actuation, scales.length)
    run = integrate(model, case, dynamics=dynamics, on_edge=controller)
    if not np.all(np.isfinite(run.q)):
        raise SolverError("steer: the state is not finite")
    if controller is not None:
        controller.arrivals(run.t[-1], run.q[-1])  # a waypoint reached in the last period counts
    return _results(spec, case, model, dynamics, actuation, controller, run)


def _results(spec, case, model, dynamics, actuation, controller, run) -> PointResult:
    l, f = model.scales.length, model.scales.frequency
    samples = case.numerics.samples_per_period
    head = run.q[:, :2] * l
    theta = run.q[:, 2:]  # the tip: root + 2l sum of the bar tangents (physics.bar_joint.nodes, all samples at once)
    tips = (run.q[:, :2] + model.chain.head_radius * np.column_stack([np.cos(theta[:, 0]), np.sin(theta[:, 0])])
            + 2.0 * np.column_stack([np.cos(theta).sum(axis=1), np.sin(theta).sum(axis=1)])) * l
    body = np.arctan2(head[:, 1] - tips[:, 1], head[:, 0] - tips[:, 0])  # tip to head
    t = run.t
    force = np.array([actuation.head_force(ti) for ti in t], float)
    magnetic = (np.array([dynamics.magnetic_torque(ti, qi) for ti, qi in zip(t, run.q)]) if spec.magnet is not None
                else np.zeros(t.size))
    direct = np.array([actuation.value("torque", ti) for ti in t])
    trajectory = {
        "t_s": t / f, "period": t, "x_um": head[:, 0] * 1e6, "y_um": head[:, 1] * 1e6,
        "body_angle_deg": np.degrees(body),
        "acoustic_angle_deg": np.degrees([actuation.value("acoustic_angle", ti) for ti in t]),
        "acoustic_force_N": np.array([actuation.value("acoustic_force", ti) for ti in t]),
        "force_x_N": force[:, 0], "force_y_N": force[:, 1],
        "torque_Nm": direct + magnetic, "magnetic_torque_Nm": magnetic,
    }
    if spec.magnet is not None:
        trajectory["field_angle_deg"] = np.degrees([actuation.value("field_angle", ti) for ti in t])
    at_periods = head[::samples]
    steps = np.diff(at_periods, axis=0)
    headings = np.degrees(np.arctan2(steps[:, 1], steps[:, 0]))
    periods = {
        "period": np.arange(1, spec.periods + 1), "x_um": at_periods[1:, 0] * 1e6, "y_um": at_periods[1:, 1] * 1e6,
        "heading_deg": headings, "body_angle_deg": np.degrees(body[::samples][1:]),
        "V_um_s": np.hypot(steps[:, 0], steps[:, 1]) * f * 1e6,
        "acoustic_angle_deg": trajectory["acoustic_angle_deg"][::samples][:-1],
    }
    # work of the head force and torque on the head (trapezoidal in the samples: ~1 % low at 32 per period)
    velocity = np.gradient(head, run.t / f, axis=0)
    omega = np.gradient(run.q[:, 2], run.t / f)
    carrier = np.cos(2 * np.pi * t)
    power = np.sum(force * carrier[:, None] * velocity, axis=1) + (direct + magnetic) * omega
    work = float(np.trapezoid(power, run.t / f))
    summary = {
        "periods": spec.periods,
        "final_heading_deg": float(headings[-1]),
        "final_body_angle_deg": float(np.degrees(body[-1])),
        "path_length_um": steering.path_length(at_periods) * 1e6,
        "displacement_um": float(np.hypot(*(head[-1] - head[0])) * 1e6),
        "final_x_um": float(head[-1, 0] * 1e6), "final_y_um": float(head[-1, 1] * 1e6),
        "work_J": work,
        "bars": model.bars, "nfev": run.nfev, "njev": run.njev,
        "animation": spec.outputs.animation,
    }
    if case.drag.K_source is not None:  # K calibrated against a reference model (K: {from: stokes2d})
        summary["drag"] = {"model": case.drag.model, "K": case.drag.K, "K_source": case.drag.K_source}
    tables = {"trajectory": trajectory, "periods": periods, "frames": _frames(spec, model, run)}
    warnings = []
    if controller is not None:
        waypoints = np.array(spec.navigation.waypoints)
        vertices = np.vstack([head[:1], waypoints])
        summary["waypoints"] = len(waypoints)
        summary["arrival_radius_um"] = spec.navigation.arrival_radius * 1e6
        summary["waypoints_reached"] = len(controller.reached)
        summary["arrived"] = len(controller.reached) == len(waypoints)
        summary["periods_to_waypoints"] = list(controller.reached)
        last = controller.reached[-1] * samples + 1 if summary["arrived"] else len(t)
        summary["max_cross_track_um"] = float(steering.polyline_distance(head[:last], vertices).max() * 1e6)
        tables["waypoints"] = {"waypoint": np.arange(1, len(waypoints) + 1), "x_um": waypoints[:, 0] * 1e6,
                               "y_um": waypoints[:, 1] * 1e6,
                               "period_reached": [controller.reached[i] if i < len(controller.reached) else None
                                                  for i in range(len(waypoints))]}
        if not summary["arrived"]:
            warnings.append(ValidityWarning("not_arrived", f"{len(controller.reached)} of {len(waypoints)} waypoints "
                                            f"reached in {spec.periods} periods: run longer or turn faster"))
    for key, value in summary.items():
        if isinstance(value, float) and not math.isfinite(value):
            raise SolverError(f"steer produced a non-finite {key}")
    warnings += [w for w in validity(case, model, run, measure(model, case, run)) if w.bound != "unsettled"]
    warnings += [ValidityWarning(w.bound, f"steering file: {w.message}") for w in plausibility_warnings(spec)]
    return PointResult(summary=summary, tables=tables, warnings=warnings)


def _frames(spec, model, run) -> dict:
    """Node positions of the swimmer at `outputs.frames` instants spread over the run (for the animation)."""
    count = min(spec.outputs.frames, len(run.t))
    rows = np.unique(np.round(np.linspace(0, len(run.t) - 1, count)).astype(int))
    columns: dict[str, list] = {"frame": [], "t_s": [], "period": [], "node": [], "x_um": [], "y_um": [],
                                "head_x_um": [], "head_y_um": []}
    l, f = model.scales.length, model.scales.frequency
    for k, row in enumerate(rows):
        points = bar_joint.nodes(run.q[row], 1.0, model.chain.head_radius) * l * 1e6
        n = points.shape[0]
        columns["frame"].extend([k] * n)
        columns["t_s"].extend([run.t[row] / f] * n)
        columns["period"].extend([run.t[row]] * n)
        columns["node"].extend(range(n))
        columns["x_um"].extend(points[:, 0])
        columns["y_um"].extend(points[:, 1])
        columns["head_x_um"].extend([run.q[row, 0] * l * 1e6] * n)
        columns["head_y_um"].extend([run.q[row, 1] * l * 1e6] * n)
    return {key: np.asarray(value) for key, value in columns.items()}
