"""What the planners of tours share: the planned trajectory, the checks that
put each waypoint in open space, the A* legs between waypoints, and slowing
a plan down until it keeps every limit."""

from __future__ import annotations

import logging
from dataclasses import dataclass, field

import numpy as np

from acdc_drake.core.errors import AcdcInputError, AcdcSolverError
from acdc_drake.core.vehicle import QuadrotorModel
from acdc_drake.core.waypoints import Waypoint
from acdc_drake.planning.astar import ObstacleSurface, PathNotFound, astar, segment_is_clear, shortcut
from acdc_drake.planning.config import PlannerConfig
from acdc_drake.planning.polynomial import PiecewiseHermite
from acdc_drake.planning.time_optimal import DynamicLimits

log = logging.getLogger(__name__)


@dataclass
class PlannedTrajectory:
    """A planned flight: position pieces, yaw, and how they were made."""

    position: PiecewiseHermite
    yaw: object  # YawSpline, or None where the attitude chart fixes yaw
    model: QuadrotorModel
    limits: DynamicLimits
    chart: str  # attitude chart of the rotor-thrust check (see quadrotor.py)
    pass_times: np.ndarray  # when each waypoint / gate crossing is passed
    solve_s: float  # wall time of the time-optimal solve (warm start + NLP + checks)
    plan_s: float  # everything (A*, corridor, solve, yaw)
    optimal: bool
    status: str
    warm_start_duration: float
    yaw_rate_max: float = 0.0  # rad/s, 0 = unchecked
    waypoints: list = field(default_factory=list)
    polyline: np.ndarray | None = None
    boxes: list = field(default_factory=list)
    piece_box: list = field(default_factory=list)  # box index of each piece
    gates: list = field(default_factory=list)
    attempts: list = field(default_factory=list)  # per-round record of the nonlinear solve
    solve_cpu_s: float = 0.0  # CPU time of the solve (the machine may be shared)
    # Shots (planning/shot_tour.py): camera pitch (PitchProfile, None = level),
    # one record per shot with its time span, and the pace limits per piece.
    pitch: object = None
    shots: list = field(default_factory=list)
    piece_speed_max: np.ndarray | None = None
    piece_acc_max: np.ndarray | None = None
    piece_yaw_rate_max: np.ndarray | None = None

    @property
    def duration(self) -> float:
        return self.position.duration

    def position_trajectory(self):
        from acdc_drake.planning.export import to_piecewise_polynomial

        return to_piecewise_polynomial(self.position)

    def yaw_trajectory(self):
        if self.yaw is None:
            from pydrake.trajectories import PiecewisePolynomial

            return PiecewisePolynomial.ZeroOrderHold([0.0, self.duration], np.zeros((1, 2)))
        return self.yaw.to_piecewise_polynomial()

    def pitch_trajectory(self):
        """Camera (gimbal) pitch, rad, as a 1x1 PiecewisePolynomial."""
        if self.pitch is None:
            from pydrake.trajectories import PiecewisePolynomial

            return PiecewisePolynomial.ZeroOrderHold([0.0, self.duration], np.zeros((1, 2)))
        return self.pitch.to_piecewise_polynomial()

    def samples(self, rate_hz: float = 1000.0) -> dict:
        from acdc_drake.planning.checks import evaluate_limits

        return evaluate_limits(self.position, self.model, self.limits, rate_hz, yaw=self.yaw,
                               yaw_rate_max=self.yaw_rate_max, chart=self.chart,
                               piece_speed_max=self.piece_speed_max, piece_acc_max=self.piece_acc_max,
                               piece_yaw_rate_max=self.piece_yaw_rate_max)


def dynamic_limits(config: PlannerConfig, vehicle) -> DynamicLimits:
    lim = config.limits
    return DynamicLimits(
        thrust_min_N=vehicle.rotor_thrust_min_n,
        thrust_max_N=vehicle.rotor_thrust_max_n,
        body_rate_xy=min(vehicle.body_rate_max_rad_s[0], vehicle.body_rate_max_rad_s[1]),
        body_rate_z=vehicle.body_rate_max_rad_s[2],
        speed_max=lim.speed_max_mps,
        acc_max=lim.acc_max_mps2,
        tilt_max_deg=lim.tilt_max_deg,
    )


def describe_waypoint(k: int, wp: Waypoint) -> str:
    """How messages name waypoint k."""
    name = f" ({wp.description!r})" if wp.description else ""
    p = ", ".join(f"{v:.2f}" for v in wp.position)
    return f"waypoint {k}{name} at ({p})"


def check_waypoints(waypoints, tmap, surface, config: PlannerConfig, box_radius: float):
    """Copies of the waypoints, each finite, in free space and keeping the
    corridor's clearance (moved into open space by at most
    planning.waypoint_nudge_m, listed in the returned nudges), consecutive
    ones at least two voxels apart."""
    res = tmap.resolution
    half_diag = 0.5 * np.sqrt(3.0) * res
    waypoints = [Waypoint(w.position.copy(), w.yaw, w.description, w.tolerance_m, dict(w.extra),
                          getattr(w, "shot", None)) for w in waypoints]
    nudges = []
    for k, wp in enumerate(waypoints):
        if not np.all(np.isfinite(wp.position)):
            raise AcdcInputError(f"{describe_waypoint(k, wp)} has a non-finite coordinate")
        if not tmap.is_free(wp.position)[0]:
            raise AcdcInputError(
                f"{describe_waypoint(k, wp)} is inside an obstacle or outside the map: move it into free space"
            )
        d = _surface_distance(surface, wp.position, box_radius + res)
        if d < box_radius:
            moved = _nudge(tmap, surface, wp.position, box_radius, config.waypoint_nudge_m)
            if moved is None:
                raise AcdcInputError(
                    f"{describe_waypoint(k, wp)} is {max(d - half_diag, 0):.2f} m from the nearest obstacle, closer than "
                    f"planning.safety_margin_m = {config.safety_margin_m} m, and no point within "
                    f"planning.waypoint_nudge_m = {config.waypoint_nudge_m} m is clear: move it into open space "
                    "or lower the margin"
                )
            shift = float(np.linalg.norm(moved - wp.position))
            log.warning("%s is too close to an obstacle; moved %.3f m into open space", describe_waypoint(k, wp), shift)
            nudges.append((k, shift))
            wp.extra["nudged_from"] = wp.position.copy()
            wp.position = moved

    for k in range(len(waypoints) - 1):
        if np.linalg.norm(waypoints[k + 1].position - waypoints[k].position) < 2.0 * res:
            raise AcdcInputError(
                f"{describe_waypoint(k + 1, waypoints[k + 1])} is within {2 * res:.2f} m of the previous waypoint: "
                "merge the two or move one apart"
            )
    return waypoints, nudges


def graph_anchor_or_fail(tmap, surface, p, box_radius, astar_radius, config, what: str):
    anchor = _graph_anchor(tmap, surface, p, box_radius, astar_radius)
    if anchor is None:
        raise AcdcInputError(
            f"{what} has no free space around it that keeps {config.safety_margin_m} m from "
            "obstacles along a path: move it into open space or lower planning.safety_margin_m"
        )
    return anchor


def leg_polyline(tmap, surface, a, b, anchor_a, anchor_b, config, box_radius, astar_radius, what_a: str,
                 what_b: str) -> np.ndarray:
    """A* between the anchors, then the greedy shortcut: a clear polyline a -> b."""
    try:
        voxels = astar(tmap, anchor_a, anchor_b, config.clearance_weight, config.clearance_scale_m, astar_radius)
    except PathNotFound:
        voxels = None
    if voxels is None:
        raise AcdcInputError(
            f"{what_b} cannot be reached from {what_a}: no free path keeps "
            f"{config.safety_margin_m} m from obstacles; move the waypoint or lower planning.safety_margin_m"
        )
    pts = np.vstack([a, tmap.center_of(voxels), b])
    return shortcut(pts, surface, box_radius)


def _surface_distance(surface: ObstacleSurface, p, reach: float) -> float:
    near = surface.near(p, reach)
    return float(np.min(np.linalg.norm(near - p, axis=1))) if len(near) else np.inf


def _nudge(tmap, surface, p, radius: float, max_shift: float):
    """The nearest voxel centre within max_shift of p that keeps `radius`
    from the surface voxels (and has the A* graph's clearance), or None."""
    if max_shift <= 0:
        return None
    res = tmap.resolution
    lo = tmap.index_of(p - max_shift)[0]
    hi = tmap.index_of(p + max_shift)[0] + 1
    lo, hi = np.maximum(lo, 0), np.minimum(hi, np.array(tmap.shape))
    grid = np.stack(np.meshgrid(*(np.arange(lo[i], hi[i]) for i in range(3)), indexing="ij"), -1).reshape(-1, 3)
    if not len(grid):
        return None
    need = radius + 0.5 * np.sqrt(3.0) * res
    ok = tmap.distance_m[grid[:, 0], grid[:, 1], grid[:, 2]] >= need
    cand = tmap.center_of(grid[ok])
    dist = np.linalg.norm(cand - p, axis=1)
    cand, dist = cand[dist <= max_shift], dist[dist <= max_shift]
    for i in np.argsort(dist):
        if _surface_distance(surface, cand[i], radius + res) >= radius:
            return cand[i]
    return None


def _graph_anchor(tmap, surface, p, radius: float, graph_radius: float):
    """Where the waypoint p joins the A* graph: its voxel centre if that has
    the graph's clearance, else the nearest voxel centre (within 0.5 m) that
    has it and that a clear segment from p reaches."""
    own = tmap.index_of(p)[0]
    if tmap.distance_m[tuple(own)] >= graph_radius and segment_is_clear(surface, p, tmap.center_of(own)[0], radius):
        return tmap.center_of(own)[0]
    reach = 0.5
    lo = np.maximum(tmap.index_of(p - reach)[0], 0)
    hi = np.minimum(tmap.index_of(p + reach)[0] + 1, np.array(tmap.shape))
    grid = np.stack(np.meshgrid(*(np.arange(lo[i], hi[i]) for i in range(3)), indexing="ij"), -1).reshape(-1, 3)
    grid = grid[tmap.distance_m[grid[:, 0], grid[:, 1], grid[:, 2]] >= graph_radius]
    cand = tmap.center_of(grid)
    for i in np.argsort(np.linalg.norm(cand - p, axis=1)):
        if segment_is_clear(surface, p, cand[i], radius):
            return cand[i]
    return None


def stretched(traj: PiecewiseHermite, lam: float) -> PiecewiseHermite:
    """`traj` flown `lam` times slower: the k-th derivative knots scale by lam^-k."""
    return PiecewiseHermite(traj.knots * (1.0 / lam) ** np.arange(4)[None, :, None], traj.durations * lam)


def slow_down(plan, retime, rate_hz: float, what: str, failure: str):
    """Uniformly slower, 3 % a step up to about 3x, until the dense check at
    `rate_hz` passes; `retime(lam)` rebuilds the plan `lam` times slower
    than it was.  AcdcSolverError(`failure`) when even 3x slower fails."""
    lam = 1.0
    for _ in range(40):
        lam *= 1.03
        retime(lam)
        if plan.samples(rate_hz)["violation_ratio"] == 0:
            plan.status += f"; slowed down x{lam:.3f} for {what}"
            plan.optimal = False
            return plan
    raise AcdcSolverError(failure)
