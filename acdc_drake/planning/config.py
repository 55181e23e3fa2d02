from dataclasses import dataclass, field


@dataclass
class MotionLimits:
    """Limits for filming (not racing), on top of the vehicle's own rotor
    thrust and body-rate limits.  A value <= 0 disables a limit."""

    speed_max_mps: float = 1.5
    acc_max_mps2: float = 2.0
    yaw_rate_max_deg_s: float = 60.0
    tilt_max_deg: float = 0.0


@dataclass
class SolverConfig:
    """The time-optimal program (one Drake MathematicalProgram)."""

    # "ipopt" (default) or "snopt".
    solver: str = "ipopt"
    # Samples per polynomial piece at which the dynamic limits are hard
    # constraints.  Between samples the 1 kHz check decides; if it finds a
    # violation the trajectory is slowed down uniformly until none is left.
    samples_per_piece: int = 8
    # Fraction of each limit kept back at the samples.
    constraint_margin: float = 0.01
    # Weight of the jerk integral (s per (m/s^3)^2 s) added to the total
    # time: small values give smoother, more cinematic motion.
    smoothness_weight: float = 1e-3
    # Iteration cap of the nonlinear solver.  Its last iterate is accepted
    # when it satisfies every set constraint and, after the slow-down, every
    # limit; it is reported as not converged.
    max_iterations: int = 40
    # Rounds of the nonlinear solve, each restarted from the previous
    # round's result made feasible; stops early without improvement.  On
    # the five indoor bench tours a second round changed the lap by < 0.5 %
    # for twice the solve time, hence 1.
    nlp_rounds: int = 1
    tolerance: float = 1e-6
    # IPOPT: absolute constraint violation accepted at convergence (the
    # crossing sets are checked to 1e-6 m afterwards).
    constraint_tolerance: float = 1e-7
    # IPOPT: L-BFGS memory (Drake supplies no exact Hessian, so IPOPT runs
    # quasi-Newton).  30 lets race_uzh_19wp converge in ~80 iterations (6:
    # not in 200); indoor tours keep 6, cheaper per iteration at their cap.
    lbfgs_history: int = 6
    # IPOPT: scaling of its sparse linear solver (SPRAL): "none", "mc64",
    # "auction", "matching" (IPOPT's default) or "ruiz".  Measured on
    # race_uzh_19wp: "matching" spends about 1.3 s of CPU per solve on
    # rescaling and gives the same iterates as "none".
    linear_solver_scaling: str = "none"
    min_piece_s: float = 0.02
    max_piece_s: float = 60.0
    # Rotor-thrust and body-rate constraints are left out of the program when
    # the warm start uses less than this fraction of those limits (filming);
    # they come back (a second solve) if a solution breaks one of them.  The
    # 1 kHz check always covers every limit.
    flatness_screen_fraction: float = 0.5
    # Cruise speed of the first time allocation of the warm start (m/s).
    warm_start_speed_mps: float = 1.0
    # Retries from a slower start when the solver fails.
    retries: int = 2
    check_rate_hz: float = 1000.0


@dataclass
class PaceLimits:
    """Speed, acceleration and yaw-rate limits of one pace (each also
    capped by MotionLimits)."""

    speed_max_mps: float = 1.0
    acc_max_mps2: float = 1.2
    yaw_rate_max_deg_s: float = 45.0


@dataclass
class PaceConfig:
    """What "slow", "normal" and "quick" mean for a shot and the flight
    into it.  Slow is a calm dolly (<= 0.6 m/s, <= 30 deg/s, as slow
    consumer cinematic modes fly indoors); quick is the filming limits."""

    slow: PaceLimits = field(default_factory=lambda: PaceLimits(0.6, 0.8, 30.0))
    normal: PaceLimits = field(default_factory=lambda: PaceLimits(1.0, 1.2, 45.0))
    quick: PaceLimits = field(default_factory=lambda: PaceLimits(1.5, 2.0, 60.0))


@dataclass
class ShotEntry:
    """One hand-written shot for the waypoint at the same place in the
    order: its type, pace and hold (see planning/shots.py)."""

    # establishing, close, orbit, reveal, dolly_in, pan, rise or top_down.
    shot_type: str = "establishing"
    # slow, normal or quick.
    pace: str = "normal"
    # Seconds the shot holds still; < 0 takes the pace's hold (3 / 1.5 / 0.5 s).
    hold_s: float = -1.0


@dataclass
class ShotGeometryConfig:
    """How shot types become geometry around their subject."""

    # Orbit arc (deg): at least 120 so that an orbit reads as one; tried
    # first, then 120 when the room has no space for it.
    orbit_arc_deg: float = 150.0
    # Orbit radius range (m): close enough to fill the frame, far enough
    # that a 90 deg lens keeps a piece of furniture whole and an error of
    # half a metre in the subject point (placed from the map) keeps its
    # centre in the middle of the frame.
    orbit_radius_min_m: float = 1.2
    orbit_radius_max_m: float = 2.2
    # Largest arc between two orbit knots on the circle (deg).
    orbit_step_deg: float = 30.0
    # Length of a reveal, dolly-in or rise move (m), and the shortest one
    # worth flying; shorter when the room has no space for it.
    move_length_m: float = 1.0
    move_min_length_m: float = 0.3
    # Yaw sweep of a pan (deg), centred on the refined heading.
    pan_sweep_deg: float = 90.0
    # Half-width (m) of the tube a shot's moving pieces stay in: straight
    # moves stay straight and orbits keep their radius.
    shot_half_width_m: float = 0.15
    # Closest the camera comes to the subject point (m).
    subject_min_distance_m: float = 0.7
    # Gimbal pitch rate (deg/s) for tilting between shots.
    gimbal_rate_deg_s: float = 60.0
    # Height of a top-down view above the subject point (m), capped by
    # the free space under the ceiling.
    top_down_height_m: float = 1.2


@dataclass
class PlannerConfig:
    """A*, corridor and time-optimal gate traversal (Sec. III-C)."""

    # delta_safe: the smallest distance (m) between the drone's centre and
    # any obstacle anywhere on the trajectory; it must cover the drone's own
    # collision radius (0.2 m for indoor_quad) plus a buffer.
    safety_margin_m: float = 0.25
    # Vehicle file under models/vehicle/ (shared with the controller).
    vehicle: str = "indoor_quad"
    # A* edge cost = length * (1 + clearance_weight * max(0, 1 - clearance / clearance_scale_m)).
    clearance_weight: float = 1.0
    clearance_scale_m: float = 0.6
    # Largest half-width of a corridor box across its segment (m).
    max_box_half_width_m: float = 1.0
    # How far a box may extend past its segment's ends (m).
    box_end_extension_m: float = 0.3
    # Polynomial pieces per corridor box.
    pieces_per_box: int = 1
    # A free waypoint closer to an obstacle than the corridor allows is moved
    # to the nearest clear point at most this far away (m) and the plan's
    # status says so; 0 makes it an error instead.  (Waypoints inside an
    # obstacle are always an error.)
    waypoint_nudge_m: float = 0.3
    # Waypoint position tolerance (m) used when a Waypoint gives none.
    default_waypoint_tolerance_m: float = 0.0
    limits: MotionLimits = field(default_factory=MotionLimits)
    solver: SolverConfig = field(default_factory=SolverConfig)
    # A hand-written shot list, one entry per waypoint in order; empty: the
    # shots the waypoints carry (from the director), if any.
    shots: list[ShotEntry] = field(default_factory=list)
    # Length of the whole flight (s) the person asked for ("in 30 seconds");
    # 0 = as short as the pace limits allow.  Shorter than feasible is an
    # input error naming the shortest feasible length.
    total_duration_s: float = 0.0
    paces: PaceConfig = field(default_factory=PaceConfig)
    shot_geometry: ShotGeometryConfig = field(default_factory=ShotGeometryConfig)
