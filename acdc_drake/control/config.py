"""Configuration of the execution stage (paper Sec. IV): vehicle, MPCC
controller and the hardware-in-the-loop-style test rig.

All fields have defaults and load with `pydrake.common.yaml.yaml_load_typed`.
"""

import typing
from dataclasses import dataclass, field


@dataclass
class VehicleConfig:
    """Which vehicle flies.  `vehicle` is a file name under `models/vehicle/`
    without `.yaml` ("indoor_quad", "cpc_quad") or a path to a YAML file with
    the fields of `acdc_drake.core.vehicle.VehicleParams`."""

    vehicle: str = "indoor_quad"


@dataclass
class MpccWeights:
    """Cost weights of the contouring controller (SI units, squared errors)."""

    contour: float = 300.0  # 1/m^2, error orthogonal to the path tangent
    lag: float = 300.0  # 1/m^2, error along the tangent (keeps progress = projection)
    velocity: float = 4.0  # (s/m)^2, velocity minus plan velocity at the progress point
    yaw: float = 8.0  # 1/rad^2, heading minus plan yaw at the progress point
    body_rate: float = 0.05  # (s/rad)^2
    thrust_rate: float = 2.0  # 1/N^2 per horizon step, smooths rotor commands
    thrust_hover: float = 0.02  # 1/N^2, keeps commands near hover when nothing else matters
    progress_speed: float = 20.0  # weight on (progress speed - 1)^2: follow the plan's timing
    progress_reward: float = 0.5  # linear reward on progress speed (MPCC progress term)
    schedule: float = 300.0  # 1/s^2, progress minus the clock: keep to the plan's timing
    quaternion_norm: float = 100.0  # keeps the linearised quaternion on the unit sphere
    terminal_scale: float = 3.0  # multiplies the position/yaw weights at the last node


@dataclass
class ControllerConfig:
    """Quadrotor plant and MPCC controller (Sec. IV).

    `solver` picks how the MPCC problem is solved every control period:

    - "rti_osqp" (default): a real-time-iteration scheme; it linearises the
      quadrotor model about the previous solution shifted by one period and
      solves one sparse QP (built once, coefficients updated in place) with
      OSQP.  Real time at 100 Hz.
    - "ipopt_nlp": the same problem (same costs, same constraints) as a full
      nonlinear program in one MathematicalProgram solved by IPOPT: the
      nonlinear RK4 model as direct multiple-shooting constraints on the
      same horizon grid, warm-started from the shifted previous solution,
      with IPOPT's iterations and wall time bounded per control period
      (`ipopt_*` below).  Slower than real time on one core.
    """

    solver: str = "rti_osqp"  # "rti_osqp" | "ipopt_nlp"
    control_period_s: float = 0.01  # 100 Hz
    horizon_steps: int = 20  # N nodes ...
    horizon_step_s: float = 0.05  # ... of this length: 1.0 s horizon
    integration_substeps: int = 2  # RK4 substeps per horizon step of the prediction model
    weights: MpccWeights = field(default_factory=MpccWeights)
    progress_speed_max: float = 1.3  # progress speed bound (plan seconds per second)
    thrust_slew_n_per_s: float = 80.0  # rotor-command rate limit
    # Compensate a known actuation latency by predicting the state forward
    # with the model and the commands already sent (0: no compensation).
    # None: the rig's nominal command latency (hardware.latency_s) on the
    # hardware-like plant, as a real rig knows its own, and 0 on the ideal
    # plant; uncompensated, flights at the top of the latency spread drift
    # off the plan.
    latency_compensation_s: typing.Optional[float] = None
    # Time constant of the force/torque disturbance observer (integral
    # action against mass or thrust-map errors and wind); 0 disables it.
    disturbance_observer_time_constant_s: float = 0.25
    disturbance_accel_max: float = 4.0  # m/s^2, observer saturation
    osqp_eps: float = 1e-4  # OSQP absolute and relative tolerance
    osqp_max_iter: int = 2000
    # OSQP's solution polishing (one extra factorisation on the guessed active
    # set): ~1.4 ms more per step; pays off on fast (racing) references.
    osqp_polish: bool = False
    # IPOPT ("ipopt_nlp"): per control period at most this many iterations
    # and this much wall time (0: no time limit) ...
    ipopt_max_iter: int = 20
    ipopt_max_wall_time_s: float = 1.0
    ipopt_tol: float = 1e-4  # IPOPT's convergence tolerance (scaled NLP error)
    # ... and when a limit stops it, its last iterate is still used if no
    # shooting defect exceeds this (state units: m, m/s, rad/s, N); else the
    # step counts as a solver failure.
    ipopt_accept_defect: float = 1e-3
    ipopt_lbfgs_history: int = 6  # IPOPT approximates the Hessian by L-BFGS (Drake passes none)
    # After this many consecutive solver failures the controller gives up and
    # hovers, then lands, with a geometric fallback controller.
    max_consecutive_solver_failures: int = 3
    hover_before_land_s: float = 1.0
    land_speed_m_s: float = 0.3
    floor_z_m: float = 0.0  # where the fallback lands (no ground contact is modelled)
    # With a map on the controller's `landing_map` port, the fallback first
    # moves level to the nearest spot within this distance whose way down is
    # clear by the vehicle's collision radius plus `landing_clearance_m`.
    landing_search_m: float = 2.0
    landing_clearance_m: float = 0.05
    # Reject a reference before flight if it needs more than this fraction of
    # the vehicle's total thrust, or more body rate than the limits.
    feasibility_thrust_fraction: float = 0.9
    vehicle: VehicleConfig = field(default_factory=VehicleConfig)


@dataclass
class HardwareConfig:
    """How the "hardware" of the hardware-in-the-loop-style flight differs
    from the controller's model, and what the controller sees of it."""

    mass_scale: float = 1.10  # +10 % mass (battery, camera)
    inertia_scale: list[float] = field(default_factory=lambda: [1.15, 0.85, 1.15])
    motor_time_constant_scale: float = 1.5  # slower motors than modelled
    thrust_map_gain: list[float] = field(default_factory=lambda: [1.04, 0.96, 1.03, 0.95])
    drag_scale: float = 1.5
    latency_s: float = 0.015  # command latency (estimation + radio + ESC)
    # Motion capture fused with an IMU: white noise on the estimate plus a
    # constant gyro bias.
    position_noise_m: float = 0.002
    velocity_noise_m_s: float = 0.01
    attitude_noise_rad: float = 0.004
    body_rate_noise_rad_s: float = 0.02
    gyro_bias_rad_s: float = 0.01
    # Seeded indoor gusts (a draft through a door, a fan): raised-cosine
    # wind-velocity pulses entering through the drag.
    gust_peak_speed_m_s: float = 1.5
    gust_duration_s: float = 1.0
    gusts_per_10_s: float = 2.0
    seed: int = 0


@dataclass
class FlightVariationConfig:
    """How randomised flights of the hardware-like rig differ from one
    another.  Each flight draws these once, from the Context's random
    source (`System.SetRandomContext`), around the `HardwareConfig` it
    varies; the defaults vary nothing."""

    mass_spread: float = 0.0  # mass factor drawn uniformly in 1 +- this
    inertia_spread: float = 0.0  # each principal inertia's factor in 1 +- this
    latency_spread_s: float = 0.0  # latency drawn uniformly in hardware.latency_s +- this (clipped at 0)
    # Sensor-noise standard deviations are multiplied by a factor drawn
    # uniformly in this range.
    noise_scale_range: list[float] = field(default_factory=lambda: [1.0, 1.0])
    # Gust and sensor-noise seeds drawn per flight (else hardware.seed and
    # hardware.seed + 1).
    random_seeds: bool = False
    # With this probability one rotor (drawn uniformly) gives only a
    # fraction, drawn in `degraded_rotor_thrust`, of its thrust.
    degraded_rotor_probability: float = 0.0
    degraded_rotor_thrust: list[float] = field(default_factory=lambda: [0.8, 0.9])
    # With this probability the flight computer stalls once, at a time drawn
    # uniformly in `solver_stall_window_s` (s from the start), for
    # `solver_stall_s`: no control step completes, so the MPCC counts
    # failures and the hover-and-land fallback takes over.  A fault to
    # exercise that fallback under the other variations.
    solver_stall_probability: float = 0.0
    solver_stall_window_s: list[float] = field(default_factory=lambda: [2.0, 10.0])
    solver_stall_s: float = 0.5
