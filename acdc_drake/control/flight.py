"""Closed-loop flights: the ideal simulation and the hardware-in-the-loop
style rig (model errors, latency, estimation noise, gusts), the one
closed-loop builder that `fly`, the mission and the benches share, and the
metrics that compare a flight to the plan."""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder, LeafSystem, TriggerType, ValueProducer
from pydrake.systems.primitives import LogVectorOutput

from acdc_drake.control.config import ControllerConfig, FlightVariationConfig, HardwareConfig
from acdc_drake.control.controller import ControllerLog, MpccController, check_reference_feasible, controller_log
from acdc_drake.control.dynamics import NX, hover_state, quat_multiply
from acdc_drake.control.plant import MODEL_VARIATION_SIZE, QuadrotorPlant, varied_vehicle
from acdc_drake.control.reference import ReferencePath
from acdc_drake.core.errors import AcdcInputError
from acdc_drake.core.vehicle import VehicleParams


def hardware_vehicle(vehicle: VehicleParams, hw: HardwareConfig) -> VehicleParams:
    """The "real" vehicle: the model with the hardware config's errors."""
    if len(hw.inertia_scale) != 3 or len(hw.thrust_map_gain) != 4:
        raise AcdcInputError("hardware config: inertia_scale needs 3 entries and thrust_map_gain 4")
    return vehicle.scaled(
        name=f"{vehicle.name}_hardware",
        mass_kg=vehicle.mass_kg * hw.mass_scale,
        inertia_kgm2=[j * s for j, s in zip(vehicle.inertia_kgm2, hw.inertia_scale)],
        motor_time_constant_s=vehicle.motor_time_constant_s * hw.motor_time_constant_scale,
        linear_drag_n_s_m=[d * hw.drag_scale for d in vehicle.linear_drag_n_s_m],
    )


# -- gusts ---------------------------------------------------------------------


@dataclass
class Gust:
    start_s: float
    duration_s: float
    velocity_m_s: np.ndarray  # peak wind velocity (world)


def seeded_gusts(hw: HardwareConfig, duration_s: float, seed: int | None = None) -> list[Gust]:
    """Poisson-timed raised-cosine gusts, mostly horizontal, seeded (by
    `seed`, else hw.seed).  The gusts of a shorter duration are the first
    ones of a longer."""
    rng = np.random.default_rng(hw.seed if seed is None else seed)
    rate = hw.gusts_per_10_s / 10.0
    gusts, t = [], 0.0
    if rate <= 0 or hw.gust_peak_speed_m_s <= 0:
        return gusts
    while True:
        t += rng.exponential(1.0 / rate)
        if t >= duration_s:
            return gusts
        heading = rng.uniform(0, 2 * math.pi)
        speed = hw.gust_peak_speed_m_s * rng.uniform(0.5, 1.0)
        vz = rng.normal(0.0, 0.15) * speed
        gusts.append(Gust(t, hw.gust_duration_s * rng.uniform(0.6, 1.4), np.array([speed * math.cos(heading), speed * math.sin(heading), vz])))


def gust_wind(t: float, gusts: list[Gust]) -> np.ndarray:
    v = np.zeros(3)
    for g in gusts:
        s = (t - g.start_s) / g.duration_s
        if 0.0 <= s <= 1.0:
            v += g.velocity_m_s * 0.5 * (1 - math.cos(2 * math.pi * s))
    return v


class _GustTrain:
    """Gusts sorted by start, for a fast wind look-up at any time."""

    def __init__(self, gusts: list[Gust]):
        self.gusts = sorted(gusts, key=lambda g: g.start_s)
        self.starts = np.array([g.start_s for g in self.gusts])
        self.longest = max((g.duration_s for g in self.gusts), default=0.0)

    def wind(self, t: float) -> np.ndarray:
        lo = int(np.searchsorted(self.starts, t - self.longest, side="left"))
        hi = int(np.searchsorted(self.starts, t, side="right"))
        return gust_wind(t, self.gusts[lo:hi])


class WindSource(LeafSystem):
    """Output `wind_velocity` (3, m/s, world): `gusts`, plus with `hardware`
    the hardware's seeded gusts over `horizon_s` (a flight's gusts do not
    depend on its length).  The optional input `gust_seed` (1) replaces
    hardware.seed (randomised flights draw it)."""

    def __init__(self, gusts: list[Gust] | None = None, hardware: HardwareConfig | None = None,
                 horizon_s: float = 3600.0):
        super().__init__()
        self.fixed_gusts, self.hardware, self.horizon_s = list(gusts or []), hardware, horizon_s
        self.seed_port = self.DeclareVectorInputPort("gust_seed", 1)
        self._train = self.DeclareCacheEntry(
            "gusts", ValueProducer(allocate=lambda: AbstractValue.Make(None), calc=self._calc_train),
            {self.seed_port.ticket()})
        self.DeclareVectorOutputPort("wind_velocity", 3, lambda c, o: o.SetFromVector(self._train.Eval(c).wind(c.get_time())))

    def gusts(self, context) -> list[Gust]:
        """The gusts blowing in `context` (the root Context)."""
        context = self.GetMyContextFromRoot(context)
        return list(self._train.Eval(context).gusts)

    def _calc_train(self, context, value):
        gusts = list(self.fixed_gusts)
        if self.hardware is not None:
            seed = int(self.seed_port.Eval(context)[0]) if self.seed_port.HasValue(context) else None
            gusts += seeded_gusts(self.hardware, self.horizon_s, seed)
        value.set_value(_GustTrain(gusts))


# -- estimation ----------------------------------------------------------------


def small_rotation_quaternion(rotvec: np.ndarray) -> np.ndarray:
    angle = np.linalg.norm(rotvec)
    if angle < 1e-12:
        return np.array([1.0, 0.0, 0.0, 0.0])
    axis = rotvec / angle
    return np.concatenate([[math.cos(angle / 2)], math.sin(angle / 2) * axis])


def gyro_bias(hw: HardwareConfig, noise_seed: int) -> np.ndarray:
    """The constant gyro bias of a flight whose sensor noise has this seed."""
    return np.random.default_rng(noise_seed).normal(0, 1, 3) * hw.gyro_bias_rad_s


# Layout of the estimator's `noise_variation` input: noise seed, noise
# scale (multiplies every standard deviation), gyro bias (3, rad/s).
NOISE_VARIATION_SIZE = 5


class MocapImuEstimator(LeafSystem):
    """What a motion-capture + IMU estimator reports: the true p, q, v, w_B
    plus noise drawn afresh every period, and a constant gyro bias.  With all
    noise zero it is a perfect state sensor (the ideal simulation).

    Input `true_state` (17), optional `noise_variation` (5: seed, scale,
    gyro bias; else hw.seed + 1, scale 1); output `estimated_state` (13).
    The noise of period k is drawn from the seed and k alone, so it is the
    same in every Context with that seed."""

    def __init__(self, period_s: float, hw: HardwareConfig | None = None):
        super().__init__()
        self.hw, self.period = hw, period_s
        self.true_port = self.DeclareVectorInputPort("true_state", NX)
        self.variation_port = self.DeclareVectorInputPort("noise_variation", NOISE_VARIATION_SIZE)
        self._noise = self.DeclareDiscreteState(np.zeros(12))
        if hw is not None:
            self._nominal = np.concatenate([[hw.seed + 1, 1.0], gyro_bias(hw, hw.seed + 1)])
            self.DeclarePeriodicDiscreteUpdateEvent(period_s, 0.0, self._draw)
        self.DeclareVectorOutputPort("estimated_state", 13, self._calc)

    def _draw(self, context, discrete_state):
        hw = self.hw
        v = np.asarray(self.variation_port.Eval(context), float) if self.variation_port.HasValue(context) else self._nominal
        step = int(round(context.get_time() / self.period))
        z = np.random.default_rng([int(v[0]), step]).normal(0, 1, 12)
        sigma = v[1] * np.repeat([hw.position_noise_m, hw.attitude_noise_rad, hw.velocity_noise_m_s,
                                  hw.body_rate_noise_rad_s], 3)
        n = sigma * z
        n[9:12] += v[2:5]
        discrete_state.get_mutable_vector(self._noise).SetFromVector(n)

    def _calc(self, context, output):
        x = self.true_port.Eval(context)
        n = context.get_discrete_state(self._noise).value()
        q = quat_multiply(x[3:7], small_rotation_quaternion(n[3:6]))
        out = np.concatenate([x[0:3] + n[0:3], q / np.linalg.norm(q), x[7:10] + n[6:9], x[10:13] + n[9:12]])
        output.SetFromVector(out)


# -- actuation -----------------------------------------------------------------


class CommandLatency(LeafSystem):
    """A pure delay of the rotor commands by a whole number of `step_s`
    steps, at most `max_steps` (as Drake's DiscreteTimeDelay: from the
    update at t on, the output is the command sampled n steps before t):
    input `command` (4), output `delayed_command` (4), optional input
    `delay_steps` (1, else `default_steps`).  Starts with `initial` in
    every slot (hover)."""

    def __init__(self, step_s: float, max_steps: int, initial: np.ndarray, default_steps: int | None = None):
        super().__init__()
        self.max_steps = int(max_steps)
        self.default_steps = self.max_steps if default_steps is None else int(default_steps)
        self.command_port = self.DeclareVectorInputPort("command", 4)
        self.steps_port = self.DeclareVectorInputPort("delay_steps", 1)
        # Samples of the last max_steps + 1 updates, oldest first.
        self._buffer = self.DeclareDiscreteState(np.tile(np.asarray(initial, float), self.max_steps + 1))
        self.DeclarePeriodicDiscreteUpdateEvent(step_s, 0.0, self._shift)
        self.DeclareVectorOutputPort("delayed_command", 4, self._calc, {self.xd_ticket(), self.steps_port.ticket()})

    def _shift(self, context, discrete_state):
        buf = context.get_discrete_state(self._buffer).value()
        discrete_state.get_mutable_vector(self._buffer).SetFromVector(
            np.concatenate([buf[4:], self.command_port.Eval(context)]))

    def _calc(self, context, output):
        n = int(self.steps_port.Eval(context)[0]) if self.steps_port.HasValue(context) else self.default_steps
        k = self.max_steps - min(max(n, 0), self.max_steps)  # slot of the sample n steps back
        output.SetFromVector(context.get_discrete_state(self._buffer).value()[4 * k:4 * k + 4])


LATENCY_STEP_S = 0.005


def latency_steps(latency_s: float) -> int:
    return max(1, int(round(latency_s / LATENCY_STEP_S))) if latency_s > 0 else 0


# -- randomised flights --------------------------------------------------------

# Uniform draws per flight: mass, inertia (3), latency, gust seed, noise
# seed, noise scale, degraded-rotor chance, which rotor, its thrust.
_DRAWS = ("mass", "inertia_x", "inertia_y", "inertia_z", "latency", "gust_seed", "noise_seed", "noise_scale",
          "degraded", "rotor", "rotor_thrust", "stall", "stall_time")
_D = {name: i for i, name in enumerate(_DRAWS)}
# Layout of FlightVariation's state (and outputs).
_MODEL, _LATENCY, _GUST, _NOISE, _ROTOR, _STALL = slice(0, 8), 8, 9, slice(10, 15), slice(15, 17), slice(17, 19)
_N_VALUES = 19


class FlightVariation(LeafSystem):
    """One flight's hardware: the HardwareConfig varied as a
    FlightVariationConfig says, from a uniform draw.

    Input `uniform_draw` (len(_DRAWS), from a RandomSource: the Context's
    random draw, redrawn by SetRandomContext).  At initialisation it maps
    the draw to the flight's parameters and holds them for the flight
    (discrete state); before that, and with a config that varies nothing,
    they are the hardware's own.  Outputs `model_variation` (8, to the
    plant), `latency_steps` (1), `gust_seed` (1), `noise_variation` (5, to
    the estimator), `degraded_rotor` (2: rotor index or -1, its thrust
    fraction), `solver_stall` (2: start time, s, or inf, and duration, to
    the controller)."""

    def __init__(self, hardware: HardwareConfig, config: FlightVariationConfig):
        super().__init__()
        self.hardware, self.config = hardware, config
        self.draw_port = self.DeclareVectorInputPort("uniform_draw", len(_DRAWS))
        self._values = self.DeclareDiscreteState(self.parameters(None))
        self.DeclareInitializationDiscreteUpdateEvent(self._latch)
        for name, index in (("model_variation", _MODEL), ("latency_steps", _LATENCY), ("gust_seed", _GUST),
                            ("noise_variation", _NOISE), ("degraded_rotor", _ROTOR), ("solver_stall", _STALL)):
            size = len(range(_N_VALUES)[index]) if isinstance(index, slice) else 1
            self.DeclareVectorOutputPort(name, size, self._output(index), {self.xd_ticket()})

    def _output(self, index):
        def calc(context, output):
            output.SetFromVector(np.atleast_1d(context.get_discrete_state(self._values).value()[index]))
        return calc

    def max_latency_steps(self) -> int:
        return latency_steps(self.hardware.latency_s + self.config.latency_spread_s)

    def parameters(self, u: np.ndarray | None) -> np.ndarray:
        """The flight's parameters from a uniform draw (None: the hardware's own)."""
        hw, cfg = self.hardware, self.config
        mid = np.full(len(_DRAWS), 0.5) if u is None else np.asarray(u, float)

        def spread(name, width):  # 1 +- width, uniformly
            return 1.0 + width * (2.0 * mid[_D[name]] - 1.0)

        gains = np.asarray(hw.thrust_map_gain, float).copy()
        rotor = np.array([-1.0, 1.0])
        if u is not None and mid[_D["degraded"]] < cfg.degraded_rotor_probability:
            lo, hi = cfg.degraded_rotor_thrust
            rotor = np.array([min(int(mid[_D["rotor"]] * 4), 3), lo + (hi - lo) * mid[_D["rotor_thrust"]]])
            gains[int(rotor[0])] *= rotor[1]
        model = np.concatenate([[spread("mass", cfg.mass_spread)],
                                [spread(f"inertia_{a}", cfg.inertia_spread) for a in "xyz"], gains])
        latency = max(hw.latency_s + cfg.latency_spread_s * (2.0 * mid[_D["latency"]] - 1.0), 0.0)
        random_seeds = u is not None and cfg.random_seeds
        gust_seed = int(mid[_D["gust_seed"]] * 2**31) if random_seeds else hw.seed
        noise_seed = int(mid[_D["noise_seed"]] * 2**31) if random_seeds else hw.seed + 1
        lo, hi = cfg.noise_scale_range
        noise_scale = lo + (hi - lo) * mid[_D["noise_scale"]]
        stall = np.array([np.inf, 0.0])
        if u is not None and mid[_D["stall"]] < cfg.solver_stall_probability:
            lo, hi = cfg.solver_stall_window_s
            stall = np.array([lo + (hi - lo) * mid[_D["stall_time"]], cfg.solver_stall_s])
        return np.concatenate([model, [latency_steps(latency), gust_seed, noise_seed, noise_scale],
                               gyro_bias(hw, noise_seed), rotor, stall])

    def _latch(self, context, discrete_state):
        u = self.draw_port.Eval(context) if self.draw_port.HasValue(context) else None
        discrete_state.get_mutable_vector(self._values).SetFromVector(self.parameters(u))


# -- the closed loop -----------------------------------------------------------


@dataclass
class ClosedLoop:
    """The systems of one closed loop in a builder: plant, state estimator,
    MPCC, and with hardware the command latency, wind and the flight's
    variation; loggers of the plant state and the controller's steps."""

    plant: QuadrotorPlant
    controller: MpccController
    estimator: MocapImuEstimator
    vehicle: VehicleParams  # the controller's model
    true_vehicle: VehicleParams  # the hardware's nominal vehicle
    hardware: HardwareConfig | None
    state_logger: object
    record_logger: object
    latency: CommandLatency | None = None
    wind: WindSource | None = None
    variation: FlightVariation | None = None

    def set_initial_state(self, context, x0: np.ndarray) -> None:
        """Start the plant (in the diagram's `context`) at x0 (17)."""
        self.plant.set_initial_state(self.plant.GetMyMutableContextFromRoot(context), x0)

    def hover_at(self, position, yaw: float) -> np.ndarray:
        """The state at rest at `position`, rotors at the hardware's hover thrust."""
        return hover_state(self.true_vehicle, np.asarray(position, float), float(yaw))


def add_closed_loop(builder: DiagramBuilder, vehicle: VehicleParams, config: ControllerConfig,
                    hardware: HardwareConfig | None = None, reference: ReferencePath | None = None, solver=None,
                    extra_gusts: list | None = None, variation: FlightVariationConfig | None = None,
                    log_period_s: float = 0.01, start_at_rest: tuple | None = None) -> ClosedLoop:
    """Add the closed loop to `builder`.

    hardware=None is the ideal simulation: the plant is the controller's own
    model, the estimator is perfect and there is no latency or wind.  With a
    HardwareConfig the plant, the sensing and the actuation differ as it
    says, and `variation` (default: none) says how randomised flights
    differ: a RandomSource draws each flight's variation, so
    `SetRandomContext` gives a new flight.  With `reference` None the
    controller takes its plan from its trajectory input ports.
    `start_at_rest` (position, yaw) makes rest there the plant's default
    state (else set it with `ClosedLoop.set_initial_state`)."""
    from pydrake.common import RandomDistribution
    from pydrake.systems.primitives import RandomSource

    true_vehicle = vehicle if hardware is None else hardware_vehicle(vehicle, hardware)
    gain = None if hardware is None else hardware.thrust_map_gain
    x0 = None if start_at_rest is None else hover_state(true_vehicle, np.asarray(start_at_rest[0], float),
                                                         float(start_at_rest[1]))
    plant = builder.AddNamedSystem("quadrotor_plant", QuadrotorPlant(true_vehicle, thrust_map_gain=gain, initial_state=x0))
    estimator = builder.AddNamedSystem("state_estimator", MocapImuEstimator(config.control_period_s, hardware))
    if config.latency_compensation_s is None:
        config = dataclasses.replace(config, latency_compensation_s=0.0 if hardware is None else hardware.latency_s)
    controller = builder.AddNamedSystem("mpcc_controller", MpccController(vehicle, config, reference, solver=solver))
    builder.Connect(plant.GetOutputPort("state"), estimator.GetInputPort("true_state"))
    builder.Connect(estimator.GetOutputPort("estimated_state"), controller.GetInputPort("estimated_state"))
    loop_variation = latency = wind = None
    command = controller.GetOutputPort("rotor_thrust_command")
    if hardware is not None:
        loop_variation = builder.AddNamedSystem("flight_variation",
                                                FlightVariation(hardware, variation or FlightVariationConfig()))
        draw = builder.AddNamedSystem("flight_draw", RandomSource(RandomDistribution.kUniform, len(_DRAWS), 1e9))
        builder.Connect(draw.get_output_port(), loop_variation.GetInputPort("uniform_draw"))
        builder.Connect(loop_variation.GetOutputPort("model_variation"), plant.GetInputPort("model_variation"))
        builder.Connect(loop_variation.GetOutputPort("noise_variation"), estimator.GetInputPort("noise_variation"))
        builder.Connect(loop_variation.GetOutputPort("solver_stall"), controller.GetInputPort("solver_stall"))
        max_steps = loop_variation.max_latency_steps()
        if max_steps > 0:
            latency = builder.AddNamedSystem("command_latency", CommandLatency(
                LATENCY_STEP_S, max_steps, np.full(4, vehicle.hover_thrust_n())))
            builder.Connect(command, latency.GetInputPort("command"))
            builder.Connect(loop_variation.GetOutputPort("latency_steps"), latency.GetInputPort("delay_steps"))
            command = latency.GetOutputPort("delayed_command")
    builder.Connect(command, plant.GetInputPort("rotor_thrust_command"))
    if hardware is not None or extra_gusts:
        wind = builder.AddNamedSystem("wind", WindSource(extra_gusts, hardware))
        builder.Connect(wind.get_output_port(), plant.GetInputPort("wind_velocity"))
        if loop_variation is not None:
            builder.Connect(loop_variation.GetOutputPort("gust_seed"), wind.GetInputPort("gust_seed"))
    state_logger = LogVectorOutput(plant.GetOutputPort("state"), builder, log_period_s)
    state_logger.set_name("state_logger")
    # Logged at the end of every simulator step: each control step's record
    # is seen (several times; controller_log keeps one), also the last one.
    record_logger = LogVectorOutput(controller.GetOutputPort("step_record"), builder, {TriggerType.kPerStep})
    record_logger.set_name("controller_logger")
    return ClosedLoop(plant, controller, estimator, vehicle, true_vehicle, hardware, state_logger, record_logger,
                      latency, wind, loop_variation)


# -- flights -------------------------------------------------------------------


@dataclass
class FlightResult:
    label: str
    times: np.ndarray  # (n,)
    states: np.ndarray  # (n, 17) true plant state
    vehicle: VehicleParams  # the flown ("true") vehicle
    thrust_map_gain: np.ndarray
    reference: ReferencePath
    log: ControllerLog
    gusts: list = field(default_factory=list)
    # The flight's drawn variation (FlightVariation's outputs), None for an
    # ideal flight.
    variation: dict | None = None

    @property
    def rotor_thrusts(self) -> np.ndarray:
        """Actual rotor thrusts (N), including the thrust-map error."""
        return self.states[:, 13:17] * self.thrust_map_gain

    @property
    def positions(self) -> np.ndarray:
        return self.states[:, 0:3]


def flight_result(loop: ClosedLoop, context, label: str | None = None) -> FlightResult:
    """What the closed loop flew in the diagram's `context`."""
    log = loop.state_logger.FindLog(context)
    records = loop.record_logger.FindLog(context).data().T
    memory = loop.controller.memory(context)
    plant_context = loop.plant.GetMyContextFromRoot(context)
    _, gain = loop.plant.flown(plant_context)
    true_vehicle = loop.true_vehicle
    variation = None
    if loop.variation is not None:
        values = loop.variation.GetMyContextFromRoot(context).get_discrete_state(loop.variation._values).value()
        true_vehicle = varied_vehicle(loop.true_vehicle, values[_MODEL])
        variation = {"mass_factor": float(values[0]), "inertia_factors": values[1:4].tolist(),
                     "thrust_map_gain": values[4:8].tolist(), "latency_s": float(values[_LATENCY] * LATENCY_STEP_S),
                     "gust_seed": int(values[_GUST]), "noise_seed": int(values[_NOISE][0]),
                     "noise_scale": float(values[_NOISE][1]), "degraded_rotor": int(values[_ROTOR][0]),
                     "degraded_rotor_thrust": float(values[_ROTOR][1]),
                     "solver_stall_at_s": float(values[_STALL][0]) if np.isfinite(values[_STALL][0]) else None,
                     "solver_stall_s": float(values[_STALL][1])}
    return FlightResult(
        label=label or ("ideal" if loop.hardware is None else "hardware"),
        times=log.sample_times().copy(),
        states=log.data().T.copy(),
        vehicle=true_vehicle,
        thrust_map_gain=np.asarray(gain, float).copy(),
        reference=loop.controller.reference(context),
        log=controller_log(records, memory.fallback_reason),
        gusts=loop.wind.gusts(context) if loop.wind is not None else [],
        variation=variation,
    )


def fly(reference: ReferencePath, vehicle: VehicleParams, config: ControllerConfig,
        hardware: HardwareConfig | None = None, duration_s: float | None = None, x0: np.ndarray | None = None,
        label: str | None = None, log_period_s: float = 0.01, solver=None, check_feasible: bool = True,
        extra_gusts: list | None = None) -> FlightResult:
    """Fly `reference` from rest at its start (or from `x0`) in the closed
    loop of `add_closed_loop` (the mission's).  `extra_gusts` adds
    deterministic gusts (for tests)."""
    if check_feasible:
        check_reference_feasible(reference, vehicle, config.feasibility_thrust_fraction)
    duration_s = reference.duration + 1.0 if duration_s is None else duration_s
    builder = DiagramBuilder()
    loop = add_closed_loop(builder, vehicle, config, hardware, reference, solver, extra_gusts, log_period_s=log_period_s)
    diagram = builder.Build()
    simulator = Simulator(diagram)
    context = simulator.get_mutable_context()
    loop.set_initial_state(context, loop.hover_at(reference.position(reference.t_start), reference.yaw[0])
                           if x0 is None else x0)
    simulator.get_mutable_integrator().set_maximum_step_size(MAX_STEP_S)
    simulator.Initialize()
    simulator.AdvanceTo(duration_s)
    return flight_result(loop, context, label)


# The integrator's largest step: the latency's step, a fraction of the motors' time constant.
MAX_STEP_S = 0.005


# -- metrics -------------------------------------------------------------------


def count_collisions(positions: np.ndarray, scene, radius: float) -> tuple[int, float]:
    """Number of separate contacts (runs of samples closer than `radius` to an
    obstacle) and the minimum clearance along the flown path."""
    d = scene.signed_distance(positions)
    hit = d < radius
    episodes = int(np.sum(hit[1:] & ~hit[:-1]) + (1 if hit.size and hit[0] else 0))
    return episodes, float(d.min())


def tracking_metrics(flight: FlightResult, scene=None, plan_only: bool = True) -> dict:
    """Error of the flown path to the plan (time-indexed: flown p(t) against
    the plan's p(t)), the contour error (distance to the plan at the
    controller's progress), rotor use, solver timing and collisions."""
    ref = flight.reference
    t = flight.times
    mask = t <= ref.duration if plan_only else np.ones_like(t, bool)
    p = flight.positions[mask]
    err = np.linalg.norm(p - ref.position(ref.t_start + t[mask]), axis=1)
    log = flight.log
    theta = np.interp(t[mask], np.asarray(log.times), np.asarray(log.theta))
    contour = np.linalg.norm(p - ref.position(theta), axis=1)
    thrust_ratio = float(np.max(flight.rotor_thrusts / flight.vehicle.rotor_thrust_max_n))
    cmds = np.asarray(log.commands)
    out = {
        "rmse_m": float(np.sqrt(np.mean(err**2))),
        "max_err_m": float(err.max()),
        "contour_rmse_m": float(np.sqrt(np.mean(contour**2))),
        "final_err_m": float(np.linalg.norm(flight.positions[-1] - ref.position(ref.t_end))),
        "max_rotor_thrust_ratio": thrust_ratio,
        "max_command_ratio": float(cmds.max() / flight.vehicle.rotor_thrust_max_n) if len(cmds) else 0.0,
        "solve_ms_median": float(np.median(log.solve_ms)) if log.solve_ms else float("nan"),
        "solve_ms_p99": float(np.percentile(log.solve_ms, 99)) if log.solve_ms else float("nan"),
        "step_ms_median": float(np.median(log.step_ms)) if log.step_ms else float("nan"),
        "step_ms_p99": float(np.percentile(log.step_ms, 99)) if log.step_ms else float("nan"),
        "solve_cpu_ms_median": float(np.median(log.solve_cpu_ms)) if log.solve_cpu_ms else float("nan"),
        "solve_cpu_ms_p99": float(np.percentile(log.solve_cpu_ms, 99)) if log.solve_cpu_ms else float("nan"),
        "step_cpu_ms_median": float(np.median(log.step_cpu_ms)) if log.step_cpu_ms else float("nan"),
        "step_cpu_ms_p99": float(np.percentile(log.step_cpu_ms, 99)) if log.step_cpu_ms else float("nan"),
        "solver_failures": int(len(log.success) - int(np.sum(log.success))),
        "fallback_engaged": any(m != "tracking" for m in log.mode),
        "fallback_reason": log.fallback_reason,
        "max_speed_m_s": float(np.max(np.linalg.norm(flight.states[:, 7:10], axis=1))),
    }
    if log.solver_iterations:  # IPOPT: constraint-Jacobian evaluations per solve
        out["solver_iterations_median"] = float(np.median(log.solver_iterations))
        out["solver_iterations_max"] = int(np.max(log.solver_iterations))
    if scene is not None:
        n, clearance = count_collisions(flight.positions, scene, flight.vehicle.collision_radius_m)
        out["collisions"] = n
        out["min_clearance_m"] = clearance
        out["collision_check"] = (
            f"scene {scene.name!r}: SceneModel.signed_distance at every logged position "
            f"({log_period_label(flight)}) against the vehicle radius {flight.vehicle.collision_radius_m} m"
        )
    else:
        out["collisions"] = 0
        out["collision_check"] = "no scene: analytic curve in free space, no obstacles to hit (not a collision test)"
    return out


def log_period_label(flight: FlightResult) -> str:
    if len(flight.times) > 1:
        return f"every {flight.times[1] - flight.times[0]:.3f} s"
    return "one sample"
