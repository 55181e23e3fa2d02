from dataclasses import dataclass, field


@dataclass
class VehicleConfig:
    """The quadrotor the planner respects (defaults: the CPC quadrotor of the
    TOGT benchmark, `cpc_quad.yaml`)."""

    mass_kg: float = 0.85
    gravity: float = 9.8066
    # Principal moments of inertia (kg m^2).
    inertia: list[float] = field(default_factory=lambda: [0.001, 0.001, 0.0017])
    arm_length_m: float = 0.15
    arm_angle_deg: float = 45.0
    # Yaw torque per newton of rotor thrust (m).
    torque_coefficient: float = 0.05
    rotor_thrust_min_N: float = 0.0
    rotor_thrust_max_N: float = 6.879
    # Body-rate limits (rad/s): |w_x| and |w_y| each, and |w_z|.
    body_rate_xy_max: float = 15.0
    body_rate_z_max: float = 3.0


@dataclass
class MotionLimits:
    """Limits for filming (not racing).  A value <= 0 disables a limit."""

    speed_max_mps: float = 1.5
    acc_max_mps2: float = 2.0
    yaw_rate_max_deg_s: float = 60.0
    tilt_max_deg: float = 0.0


@dataclass
class SolverConfig:
    """The time-optimal program (Drake MathematicalProgram)."""

    # "ipopt" (default) or "snopt".
    solver: str = "ipopt"
    # Dense samples per piece at which the dynamic limits are hard constraints.
    samples_per_piece: int = 12
    # Fraction of each limit kept back at the samples, so that the limits
    # also hold between samples (checked at 1 kHz afterwards).
    constraint_margin: float = 0.01
    # Weight of the jerk integral (s per (m/s^3)^2 s) added to the total time.
    smoothness_weight: float = 0.0
    max_iterations: int = 600
    tolerance: float = 1e-6
    min_piece_s: float = 0.02
    max_piece_s: float = 60.0
    # Cruise speed of the first time allocation of the warm start (m/s).
    warm_start_speed_mps: float = 1.0
    # Rounds of (tighten the margin, densify the samples, solve again) when
    # the 1 kHz check finds a violation; and retries from a slower start
    # when the solver fails.
    refine_rounds: int = 3
    retries: int = 2
    check_rate_hz: float = 1000.0


@dataclass
class PlannerConfig:
    """A*, corridor and time-optimal gate traversal (Sec. III-C)."""

    # delta_safe: the smallest distance (m) between the drone's centre and any
    # obstacle anywhere on the trajectory.  It must cover the drone's own
    # radius (about 0.15 m arm + rotor for the default vehicle) plus a buffer.
    safety_margin_m: float = 0.25
    # A* edge cost = length * (1 + clearance_weight * max(0, 1 - clearance / clearance_scale_m)).
    clearance_weight: float = 2.0
    clearance_scale_m: float = 1.0
    # Largest half-width of a corridor box across its segment (m).
    max_box_half_width_m: float = 1.0
    # How far a box may extend past its segment's ends (m); gives consecutive
    # boxes a common volume.
    box_end_extension_m: float = 0.3
    # Polynomial pieces per corridor box.
    pieces_per_box: int = 1
    # Waypoint position tolerance (m) used when a Waypoint gives none.
    default_waypoint_tolerance_m: float = 0.0
    limits: MotionLimits = field(default_factory=MotionLimits)
    vehicle: VehicleConfig = field(default_factory=VehicleConfig)
    solver: SolverConfig = field(default_factory=lambda: SolverConfig(smoothness_weight=1e-3))
