"""The MPCC as a Drake LeafSystem, with its state observer and the
safe hover-and-land fallback."""

from __future__ import annotations

import dataclasses
import logging
import math
from dataclasses import dataclass, field

import numpy as np
from pydrake.systems.framework import LeafSystem

from acdc_drake.control.config import ControllerConfig
from acdc_drake.control.dynamics import QuadrotorDynamics, quat_yaw
from acdc_drake.control.fallback import HoverAndLand, landing_spot
from acdc_drake.control.mpcc import MpccSolver
from acdc_drake.control.mpcc_nlp import make_mpcc_solver
from acdc_drake.control.reference import ReferencePath
from acdc_drake.core.errors import AcdcInputError
from acdc_drake.core.vehicle import VehicleParams

MODES = ("tracking", "hover", "landing", "landed")
log = logging.getLogger(__name__)


def check_reference_feasible(reference: ReferencePath, vehicle: VehicleParams, thrust_fraction: float = 0.9,
                             name: str = "reference") -> dict:
    """Reject a reference the vehicle cannot fly before take-off.

    Needs at most `thrust_fraction` of the total rotor thrust (gravity plus
    acceleration plus drag at the plan speed) and body rates within the
    limits (tilt rate from the jerk, yaw rate from the yaw plan).  Returns the
    peak ratios when feasible; raises AcdcInputError naming what to change
    otherwise."""
    m, g = vehicle.mass_kg, vehicle.gravity_m_s2
    drag = np.asarray(vehicle.linear_drag_n_s_m, float)
    thrust_vec = m * (reference.a + np.array([0.0, 0.0, g])) + drag.max() * reference.v
    need = np.linalg.norm(thrust_vec, axis=1)
    limit = 4 * vehicle.rotor_thrust_max_n
    ratio = float(need.max() / limit)
    i = int(need.argmax())
    if ratio > thrust_fraction:
        slow = math.sqrt(max((need.max() - m * g) / max(thrust_fraction * limit - m * g, 1e-6), 1.0))
        raise AcdcInputError(
            f"{name}: needs {need.max():.1f} N of total thrust at t={reference.times[i]:.2f} s but vehicle "
            f"{vehicle.name!r} gives at most {thrust_fraction:.0%} of {limit:.1f} N; slow the trajectory down "
            f"(time-scale by at least {slow:.2f}) or lower its accelerations"
        )
    # Tilt rate ~ |jerk orthogonal to thrust| / |thrust acceleration|.
    dt = reference._dt
    jerk = np.gradient(reference.a, dt, axis=0)
    acc_dir = thrust_vec / need[:, None]
    j_perp = jerk - np.sum(jerk * acc_dir, axis=1, keepdims=True) * acc_dir
    tilt_rate = np.linalg.norm(j_perp, axis=1) / (need / m)
    w_max = np.asarray(vehicle.body_rate_max_rad_s, float)
    yaw_ratio = float(np.max(np.abs(reference.yaw_rate)) / w_max[2])
    tilt_ratio = float(tilt_rate.max() / w_max[0])
    if yaw_ratio > 1.0:
        raise AcdcInputError(
            f"{name}: needs a yaw rate of {np.max(np.abs(reference.yaw_rate)):.2f} rad/s but vehicle "
            f"{vehicle.name!r} allows {w_max[2]:.2f} rad/s; slow the yaw plan or the trajectory down"
        )
    if tilt_ratio > 1.0:
        raise AcdcInputError(
            f"{name}: needs a tilt rate of {tilt_rate.max():.2f} rad/s at t={reference.times[int(tilt_rate.argmax())]:.2f} s "
            f"but vehicle {vehicle.name!r} allows {w_max[0]:.2f} rad/s; smooth or slow the trajectory down"
        )
    return {"thrust_ratio": ratio, "yaw_rate_ratio": yaw_ratio, "tilt_rate_ratio": tilt_ratio}


@dataclass
class ControllerLog:
    times: list = field(default_factory=list)
    solve_ms: list = field(default_factory=list)
    step_ms: list = field(default_factory=list)
    solve_cpu_ms: list = field(default_factory=list)
    step_cpu_ms: list = field(default_factory=list)
    theta: list = field(default_factory=list)
    success: list = field(default_factory=list)
    mode: list = field(default_factory=list)
    disturbance: list = field(default_factory=list)
    commands: list = field(default_factory=list)
    solver_iterations: list = field(default_factory=list)  # IPOPT only (see MpccStep)
    fallback_reason: str | None = None  # why the hover-and-land fallback took over


# Layout of the controller's `step_record` output: one row per control
# step, logged by a VectorLogSink and read back as a ControllerLog.  NaN
# marks what a step did not produce (no solve while the fallback flies).
RECORD_FIELDS = ("time", "theta", "success", "mode", "solve_ms", "step_ms", "solve_cpu_ms", "step_cpu_ms",
                 "solver_iterations") + tuple(f"disturbance_{i}" for i in range(6)) + tuple(
                 f"command_{i}" for i in range(4))
RECORD_SIZE = len(RECORD_FIELDS)
_R = {name: i for i, name in enumerate(RECORD_FIELDS)}


def controller_log(records: np.ndarray, fallback_reason: str | None = None) -> ControllerLog:
    """A ControllerLog from logged `step_record` rows (n, RECORD_SIZE),
    one per control step (a row logged twice counts once)."""
    rows = np.asarray(records, float).reshape(-1, RECORD_SIZE)
    rows = rows[np.isfinite(rows[:, _R["time"]])]
    if len(rows):
        _, first = np.unique(rows[:, _R["time"]], return_index=True)
        rows = rows[np.sort(first)]

    def present(name):
        col = rows[:, _R[name]]
        return col[np.isfinite(col)].tolist()

    return ControllerLog(
        times=rows[:, _R["time"]].tolist(),
        solve_ms=present("solve_ms"), step_ms=present("step_ms"),
        solve_cpu_ms=present("solve_cpu_ms"), step_cpu_ms=present("step_cpu_ms"),
        theta=rows[:, _R["theta"]].tolist(),
        success=[bool(v) for v in present("success")],
        mode=[MODES[int(m)] for m in rows[:, _R["mode"]]],
        disturbance=[r for r in rows[:, _R["disturbance_0"]:_R["disturbance_0"] + 6].copy()],
        commands=[r for r in rows[:, _R["command_0"]:_R["command_0"] + 4].copy()],
        solver_iterations=[int(v) for v in present("solver_iterations")],
        fallback_reason=fallback_reason,
    )


@dataclass(frozen=True)
class ObserverState:
    """What the observer carries from one control step to the next."""

    thrusts: np.ndarray  # rotor thrusts run through the motor model (4)
    accel: np.ndarray  # force disturbance estimate (world acceleration, 3)
    ang_accel: np.ndarray  # torque disturbance estimate (body angular acceleration, 3)
    previous: tuple | None  # (x17 at the last step, command applied over the period)
    in_flight: np.ndarray | None  # (n, 4) commands sent but not yet at the motors, oldest first


class StateObserver:
    """What the controller knows beyond the measured pose, velocity and
    rates: the rotor thrusts (run through the motor model from the commands
    that reached the motors) and a force/torque disturbance estimate (from
    the model's one-period prediction error, low-pass filtered).  Pure: each
    method takes an `ObserverState` and returns the next."""

    def __init__(self, vehicle: VehicleParams, config: ControllerConfig):
        self.model = QuadrotorDynamics(vehicle)
        self.config = config
        self.period = config.control_period_s
        self.vehicle = vehicle
        self.n_delay = int(round(config.latency_compensation_s / self.period))

    def initial(self) -> ObserverState:
        hover = np.full(4, self.vehicle.hover_thrust_n())
        in_flight = np.tile(hover, (self.n_delay, 1)) if self.n_delay else None
        return ObserverState(hover, np.zeros(3), np.zeros(3), None, in_flight)

    def update(self, s: ObserverState, measured13: np.ndarray) -> tuple[np.ndarray, ObserverState]:
        """(full 17-state estimate at the measurement time, next state)."""
        x = np.concatenate([measured13, s.thrusts])
        accel, ang_accel = s.accel, s.ang_accel
        tau_d = self.config.disturbance_observer_time_constant_s
        if s.previous is not None and tau_d > 0:
            x_prev, u_applied = s.previous
            pred = self.model.step(x_prev, u_applied, self.period, 2, accel_W=accel, ang_accel_B=ang_accel)
            gain = self.period / tau_d
            lim = self.config.disturbance_accel_max
            accel = np.clip(accel + gain * (x[7:10] - pred[7:10]) / self.period, -lim, lim)
            ang_accel = np.clip(ang_accel + gain * (x[10:13] - pred[10:13]) / self.period, -10 * lim, 10 * lim)
        return x, ObserverState(s.thrusts, accel, ang_accel, s.previous, s.in_flight)

    def predict_through_latency(self, s: ObserverState, x: np.ndarray) -> np.ndarray:
        """The state when the next command reaches the motors."""
        if s.in_flight is None:
            return x
        for u in s.in_flight:
            x = self.model.step(x, u, self.period, 1, accel_W=s.accel, ang_accel_B=s.ang_accel)
        return x

    def commit(self, s: ObserverState, x_measured17: np.ndarray, command: np.ndarray) -> ObserverState:
        """The state after sending `command` now: the motor model advanced by a period."""
        command = np.asarray(command, float).copy()
        in_flight = s.in_flight
        if in_flight is not None:
            applied = in_flight[0].copy()
            in_flight = np.vstack([in_flight[1:], command[None]])
        else:
            applied = command.copy()
        applied = np.clip(applied, self.vehicle.rotor_thrust_min_n, self.vehicle.rotor_thrust_max_n)
        alpha = 1.0 - math.exp(-self.period / self.model.tau_motor)
        thrusts = s.thrusts + alpha * (applied - s.thrusts)
        return ObserverState(thrusts, s.accel, s.ang_accel, (x_measured17.copy(), applied), in_flight)


@dataclass(frozen=True)
class ControllerMemory:
    """Everything the controller carries between control steps; it lives in
    the Context (abstract state), so every fresh Context flies afresh."""

    observer: ObserverState
    warm_start: tuple | None = None  # the MPCC's nominal trajectory (X, U)
    # HoverAndLand arguments after the vehicle (start time, position, yaw,
    # hover time, land speed, floor height, landing xy or None), or None
    # while tracking.
    fallback: tuple | None = None
    waiting: bool = False  # hovering until a plan arrives on the ports
    failures: int = 0  # consecutive solver failures
    plan_signature: tuple | None = None  # the plan being flown
    start_time: float = 0.0  # simulation time of the plan's start
    fallback_reason: str | None = None


@dataclass(frozen=True)
class _Plan:
    signature: tuple
    reference: ReferencePath
    core: object  # the MPCC solver: a workspace, its warm start comes from the memory


def plan_signature(position) -> tuple:
    end = position.value(position.end_time()).ravel()
    return (position.start_time(), position.end_time(), position.get_number_of_segments(), tuple(np.round(end, 9)))


class MpccController(LeafSystem):
    """MPCC with an update every control period.

    Input `estimated_state` (13: p, q, v, w_B from the state estimator);
    optional input `solver_stall` (2: start time, s, and duration of an
    injected flight-computer stall, during which no step completes; from
    FlightVariation).  Outputs `rotor_thrust_command` (4, N), `flight_mode` (1: index into
    MODES), `progress` (1: plan time the controller is at), `step_record`
    (RECORD_SIZE: what the last step did, for a logger) and
    `fallback_reason` (abstract str, empty while tracking).

    The observer, the warm start, the fallback and the failure count are
    abstract state in the Context; the solver holds only the program it
    refills every step.  Two Contexts of one controller fly independently
    and alike."""

    def __init__(self, vehicle: VehicleParams, config: ControllerConfig, reference: ReferencePath | None = None,
                 start_time: float = 0.0, solver: MpccSolver | None = None):
        """With `reference` None the system declares abstract input ports
        `position_trajectory` (3x1 PiecewisePolynomial) and `yaw_trajectory`
        (1x1) — e.g. from the TrajectoryPlanner — and starts flying the
        plan the first time it reads one (plan time 0 = that moment); a new
        plan on the ports restarts it.  Until then it hovers in place."""
        super().__init__()
        from pydrake.common.value import AbstractValue
        from pydrake.systems.framework import ValueProducer

        if config.latency_compensation_s is None:  # no rig to take it from (add_closed_loop resolves it)
            config = dataclasses.replace(config, latency_compensation_s=0.0)
        self.vehicle = vehicle
        self.config = config
        self.observer = StateObserver(vehicle, config)
        self.input_port = self.DeclareVectorInputPort("estimated_state", 13)
        self.stall_port = self.DeclareVectorInputPort("solver_stall", 2)
        # The map the fallback searches for a clear way down (optional:
        # unconnected, it lands straight down).
        self.landing_map_port = self.DeclareAbstractInputPort("landing_map", AbstractValue.Make(object()))
        self._fixed_plan = None
        if reference is None:
            from pydrake.trajectories import PiecewisePolynomial

            self.position_port = self.DeclareAbstractInputPort("position_trajectory", AbstractValue.Make(PiecewisePolynomial()))
            self.yaw_port = self.DeclareAbstractInputPort("yaw_trajectory", AbstractValue.Make(PiecewisePolynomial()))
            # The plan read from the ports and its solver, rebuilt only when
            # the trajectories change.
            self._plan_cache = self.DeclareCacheEntry(
                "plan", ValueProducer(allocate=lambda: AbstractValue.Make(None), calc=self._calc_plan),
                {self.position_port.ticket(), self.yaw_port.ticket()})
        else:
            core = solver if solver is not None else make_mpcc_solver(vehicle, config, reference)
            self._fixed_plan = _Plan(("fixed",), reference, core)
        hover = vehicle.hover_thrust_n()
        # discrete state: [command (4), mode, progress]
        t0 = 0.0 if reference is None else reference.t_start
        self._state = self.DeclareDiscreteState(np.concatenate([np.full(4, hover), [0.0, t0]]))
        self._record = self.DeclareDiscreteState(np.full(RECORD_SIZE, np.nan))
        initial = ControllerMemory(self.observer.initial(), start_time=start_time,
                                   plan_signature=None if reference is None else ("fixed",))
        self._memory = self.DeclareAbstractState(AbstractValue.Make(initial))
        self.DeclarePeriodicUnrestrictedUpdateEvent(config.control_period_s, 0.0, self._update)
        self.DeclareStateOutputPort("controller_state", self._state)
        self.DeclareStateOutputPort("step_record", self._record)
        self.DeclareVectorOutputPort("rotor_thrust_command", 4, self._calc_command, {self.xd_ticket()})
        self.DeclareVectorOutputPort("flight_mode", 1, lambda c, o: o.SetAtIndex(0, c.get_discrete_state(self._state).GetAtIndex(4)), {self.xd_ticket()})
        self.DeclareVectorOutputPort("progress", 1, lambda c, o: o.SetAtIndex(0, c.get_discrete_state(self._state).GetAtIndex(5)), {self.xd_ticket()})
        self.DeclareAbstractOutputPort(
            "fallback_reason", lambda: AbstractValue.Make(""),
            lambda c, o: o.set_value(c.get_abstract_state(self._memory).get_value().fallback_reason or ""),
            {self.abstract_state_ticket(self._memory)})

    def memory(self, context) -> ControllerMemory:
        """The controller's memory in `context` (the root Context)."""
        context = self.GetMyContextFromRoot(context)
        return context.get_abstract_state(self._memory).get_value()

    def reference(self, context) -> ReferencePath | None:
        """The plan the controller flies in `context`."""
        context = self.GetMyContextFromRoot(context)
        plan = self._plan(context)
        return None if plan is None else plan.reference

    def _calc_command(self, context, output):
        output.SetFromVector(context.get_discrete_state(self._state).value()[:4])

    def _calc_plan(self, context, value):
        position = self.position_port.Eval(context)
        if position.get_number_of_segments() == 0:
            value.set_value(None)
            return
        yaw = self.yaw_port.Eval(context)
        reference = ReferencePath(position, yaw if yaw.get_number_of_segments() else None)
        check_reference_feasible(reference, self.vehicle, self.config.feasibility_thrust_fraction, "planned trajectory")
        value.set_value(_Plan(plan_signature(position), reference, make_mpcc_solver(self.vehicle, self.config, reference)))

    def _landing_spot(self, context, position):
        """Where the fallback lands: (xy or None for straight down, words)."""
        tmap = self.landing_map_port.Eval(context) if self.landing_map_port.HasValue(context) else None
        if tmap is None or not hasattr(tmap, "clearance"):
            return None, "straight down (no map)"
        radius = self.vehicle.collision_radius_m + self.config.landing_clearance_m
        spot = landing_spot(tmap, position, radius, self.config.floor_z_m, self.config.landing_search_m)
        if spot is None:
            return None, f"straight down (no clear way down within {self.config.landing_search_m:.1f} m)"
        moved = float(np.linalg.norm(spot[:2] - np.asarray(position)[:2]))
        if moved < 1e-9:
            return None, "straight down"
        return spot, f"at ({spot[0]:.2f}, {spot[1]:.2f}), {moved:.2f} m away, where the way down is clear"

    def _plan(self, context) -> _Plan | None:
        return self._fixed_plan if self._fixed_plan is not None else self._plan_cache.Eval(context)

    def _update(self, context, state):
        t = context.get_time()
        mem = context.get_abstract_state(self._memory).get_value()
        prev = context.get_discrete_state(self._state).value()
        u_prev = prev[:4].copy()
        x, obs = self.observer.update(mem.observer, np.asarray(self.input_port.Eval(context), float))
        plan = self._plan(context)
        warm, start_time, signature = mem.warm_start, mem.start_time, mem.plan_signature
        fallback, waiting, failures, reason = mem.fallback, mem.waiting, mem.failures, mem.fallback_reason
        if plan is not None and plan.signature != signature:
            # A new plan: fly it from now, from a fresh start.
            signature, start_time, warm = plan.signature, t, None
        record = np.full(RECORD_SIZE, np.nan)
        if plan is None and fallback is None:
            # No plan yet: hold the current position with the geometric controller.
            fallback, waiting = (t, x[:3].copy(), float(quat_yaw(x[3:7])), np.inf, 0.3, 0.0), True
        elif plan is not None and waiting:
            fallback, waiting = None, False
        if fallback is None:
            core, reference = plan.core, plan.reference
            x_pred = self.observer.predict_through_latency(obs, x)
            plan_time = reference.t_start + (t - start_time) + self.config.latency_compensation_s
            core.set_warm_start(warm)
            stall = self.stall_port.Eval(context) if self.stall_port.HasValue(context) else (np.inf, 0.0)
            if stall[0] <= t < stall[0] + stall[1]:
                step, ok, status = None, False, "flight computer stalled (injected fault)"
            else:
                try:
                    step = core.solve(x_pred, u_prev, accel_W=obs.accel, ang_accel_B=obs.ang_accel,
                                      plan_time=plan_time)
                    ok = step.success and np.all(np.isfinite(step.command))
                    status = step.status
                except (RuntimeError, ValueError, np.linalg.LinAlgError) as exc:
                    step, ok, status = None, False, f"{type(exc).__name__}: {exc}"
            warm = core.warm_start()
            failures = 0 if ok else failures + 1
            command = step.command if ok else u_prev
            if failures >= self.config.max_consecutive_solver_failures:
                spot, where = self._landing_spot(context, x[:3])
                reason = (
                    f"MPCC solver {self.config.solver!r} failed {failures} consecutive control steps at "
                    f"t={t:.2f} s (last: {status}); hovering at ({x[0]:.2f}, {x[1]:.2f}, {x[2]:.2f}) m for "
                    f"{self.config.hover_before_land_s:.1f} s, then landing {where}")
                log.warning(reason)
                fallback = (t, x[:3].copy(), float(quat_yaw(x[3:7])), self.config.hover_before_land_s,
                            self.config.land_speed_m_s, self.config.floor_z_m,
                            None if spot is None else spot[:2].copy())
            if step is not None:
                record[[_R["solve_ms"], _R["step_ms"], _R["solve_cpu_ms"], _R["step_cpu_ms"]]] = (
                    step.solve_ms, step.step_ms, step.solve_cpu_ms, step.step_cpu_ms)
                if step.solver_iterations is not None:
                    record[_R["solver_iterations"]] = step.solver_iterations
                # progress at the measurement time (the solve ran on the
                # latency-predicted state, a compensation interval ahead)
                theta = step.theta - self.config.latency_compensation_s
            else:
                theta = prev[5]
            record[_R["success"]] = float(bool(ok))
        else:
            theta = prev[5]
        if fallback is not None:
            # The geometric controller acts on the state its command will
            # meet, as the MPCC does: on the state as measured, the command
            # latency drives its attitude loop unstable.
            landing = HoverAndLand(self.vehicle, *fallback)
            command = landing.thrusts(t, self.observer.predict_through_latency(obs, x))
            mode = MODES.index(landing.phase(t))
        else:
            mode = 0
        obs = self.observer.commit(obs, x, command)
        record[_R["time"]], record[_R["theta"]], record[_R["mode"]] = t, theta, mode
        record[_R["disturbance_0"]:_R["disturbance_0"] + 6] = np.concatenate([obs.accel, obs.ang_accel])
        record[_R["command_0"]:_R["command_0"] + 4] = command
        state.get_mutable_discrete_state(self._state).SetFromVector(np.concatenate([command, [mode, theta]]))
        state.get_mutable_discrete_state(self._record).SetFromVector(record)
        state.get_mutable_abstract_state(self._memory).set_value(ControllerMemory(
            obs, warm, fallback, waiting, failures, signature, start_time, reason))
