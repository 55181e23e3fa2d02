"""Indoor tours: waypoints -> A* -> shortcut polyline -> corridor boxes ->
time-optimal trajectory inside the boxes -> yaw spline (Sec. III-C)."""

from __future__ import annotations

import logging
import time
from dataclasses import dataclass, field

import numpy as np

from acdc_drake.core.errors import AcdcInputError, AcdcSolverError
from acdc_drake.planning.astar import ObstacleSurface, PathNotFound, astar, segment_is_clear, shortcut
from acdc_drake.planning.config import PlannerConfig
from acdc_drake.planning.corridor import build_corridor
from acdc_drake.planning.polynomial import PiecewiseHermite
from acdc_drake.planning.quadrotor import QuadrotorModel, model_from_vehicle
from acdc_drake.planning.sets import Ball, HPolytope
from acdc_drake.planning.time_optimal import DynamicLimits, TimeOptimalPlanner, TraversalProblem
from acdc_drake.planning.waypoint import Waypoint
from acdc_drake.planning.yaw import YawSpline, unwrap_yaws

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


def _describe(k: int, wp: Waypoint) -> str:
    name = f" ({wp.description!r})" if wp.description else ""
    p = ", ".join(f"{v:.2f}" for v in wp.position)
    return f"waypoint {k}{name} at ({p})"


def plan_tour(waypoints: list[Waypoint], tmap, config: PlannerConfig | None = None, vehicle=None) -> PlannedTrajectory:
    """Plan a rest-to-rest flight through `waypoints` in order.

    Raises AcdcInputError for a waypoint outside the map, inside or too
    close to an obstacle, or unreachable; AcdcSolverError when no
    trajectory meets the limits.
    """
    from acdc_drake.control.vehicle import load_vehicle

    config = config or PlannerConfig()
    if config.shots or config.total_duration_s > 0 or any(getattr(w, "shot", None) is not None for w in waypoints):
        from acdc_drake.planning.shot_tour import plan_shot_tour

        return plan_shot_tour(waypoints, tmap, config, vehicle)
    t_begin = time.perf_counter()
    if len(waypoints) < 2:
        raise AcdcInputError(f"the planner needs at least 2 waypoints, got {len(waypoints)}")
    if config.safety_margin_m < 0:
        raise AcdcInputError(f"planning.safety_margin_m must be >= 0, got {config.safety_margin_m}")
    vehicle = vehicle or load_vehicle(config.vehicle)
    model = model_from_vehicle(vehicle)
    limits = dynamic_limits(config, vehicle)
    res = tmap.resolution
    half_diag = 0.5 * np.sqrt(3.0) * res
    box_radius = config.safety_margin_m + half_diag  # from occupied voxel centres
    astar_radius = box_radius + half_diag  # voxel-to-voxel steps stay clear
    surface = ObstacleSurface(tmap)

    waypoints, nudges = check_waypoints(waypoints, tmap, surface, config, box_radius)

    # --- A* + shortcut, leg by leg ----------------------------------------
    polyline = [waypoints[0].position]
    waypoint_vertex = [0]
    # Each waypoint joins the A* graph at its own voxel or, when that voxel
    # lacks the graph's clearance, at the nearest one that has it and that
    # a clear straight segment reaches.
    anchors = []
    for k, wp in enumerate(waypoints):
        anchors.append(graph_anchor_or_fail(tmap, surface, wp.position, box_radius, astar_radius, config,
                                            _describe(k, wp)))
    for k in range(len(waypoints) - 1):
        leg = leg_polyline(tmap, surface, waypoints[k].position, waypoints[k + 1].position, anchors[k],
                           anchors[k + 1], config, box_radius, astar_radius,
                           _describe(k, waypoints[k]), _describe(k + 1, waypoints[k + 1]))
        polyline.extend(leg[1:])
        waypoint_vertex.append(len(polyline) - 1)
    polyline = np.array(polyline)
    _check_polyline(polyline, surface, box_radius)
    boxes = build_corridor(polyline, surface, box_radius, 0.5 * res, config.max_box_half_width_m,
                           config.box_end_extension_m)
    return _solve_tour(waypoints, nudges, polyline, waypoint_vertex, boxes, model, limits, config, t_begin)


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
            raise AcdcInputError(f"{_describe(k, wp)} has a non-finite coordinate")
        if not tmap.is_free(wp.position)[0]:
            raise AcdcInputError(
                f"{_describe(k, wp)} is inside an obstacle or outside the map: move it into free space"
            )
        d = _surface_distance(surface, wp.position, box_radius + res)
        if d < box_radius:
            moved = _nudge(tmap, surface, wp.position, box_radius, config.waypoint_nudge_m)
            if moved is None:
                raise AcdcInputError(
                    f"{_describe(k, wp)} is {max(d - half_diag, 0):.2f} m from the nearest obstacle, closer than "
                    f"planning.safety_margin_m = {config.safety_margin_m} m, and no point within "
                    f"planning.waypoint_nudge_m = {config.waypoint_nudge_m} m is clear: move it into open space "
                    "or lower the margin"
                )
            shift = float(np.linalg.norm(moved - wp.position))
            log.warning("%s is too close to an obstacle; moved %.3f m into open space", _describe(k, wp), shift)
            nudges.append((k, shift))
            wp.extra["nudged_from"] = wp.position.copy()
            wp.position = moved

    for k in range(len(waypoints) - 1):
        if np.linalg.norm(waypoints[k + 1].position - waypoints[k].position) < 2.0 * res:
            raise AcdcInputError(
                f"{_describe(k + 1, waypoints[k + 1])} is within {2 * res:.2f} m of the previous waypoint: "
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


def _check_polyline(polyline, surface, box_radius):
    for i in range(len(polyline) - 1):
        if not segment_is_clear(surface, polyline[i], polyline[i + 1], box_radius):
            raise AcdcSolverError(
                f"the path near ({', '.join(f'{v:.2f}' for v in polyline[i])}) passes too close to an obstacle "
                "between a waypoint and its voxel; move the waypoint a little into open space"
            )


def _solve_tour(waypoints, nudges, polyline, waypoint_vertex, boxes, model, limits, config, t_begin):
    res_pp = max(1, int(config.pieces_per_box))
    # --- the traversal problem -------------------------------------------
    pp = res_pp
    knot_sets, regions, guess, piece_box = [[]], [], [polyline[0]], []
    knot_of_vertex = {0: 0}
    for i, box in enumerate(boxes):
        for q in range(1, pp + 1):
            guess.append(polyline[i] + (polyline[i + 1] - polyline[i]) * q / pp)
            knot_sets.append([])
            regions.append(box.polytope())
            piece_box.append(i)
        knot_of_vertex[i + 1] = len(guess) - 1
    for k, wp in enumerate(waypoints):
        tol = wp.tolerance_m if wp.tolerance_m is not None else config.default_waypoint_tolerance_m
        knot = knot_of_vertex[waypoint_vertex[k]]
        if 0 < knot < len(guess) - 1:
            if tol > 0:
                knot_sets[knot].append(Ball(wp.position, tol))
            else:
                knot_sets[knot].append(HPolytope(np.zeros((0, 3)), np.zeros(0), np.eye(3), wp.position.copy(),
                                                 wp.position.copy()))
    waypoint_knots = [knot_of_vertex[v] for v in waypoint_vertex]
    problem = TraversalProblem(polyline[0], polyline[-1], knot_sets, regions, np.array(guess), yaw=0.0,
                               chart="zxy")
    planner = TimeOptimalPlanner(model, limits, config.solver)
    yaws = unwrap_yaws([wp.yaw for wp in waypoints])
    yaw_rate_max = np.deg2rad(config.limits.yaw_rate_max_deg_s)
    result = None
    yaw = None
    # Each leg gets the time its yaw turn needs at the limit, with head room
    # for the spline's overshoot, before the first solve (a re-plan below
    # costs a whole second solve).
    legs = [list(range(waypoint_knots[k], waypoint_knots[k + 1])) for k in range(len(waypoints) - 1)]
    if yaw_rate_max > 0:
        problem.leg_min_durations = [(pieces, 1.5 * abs(yaws[k + 1] - yaws[k]) / yaw_rate_max)
                                     for k, pieces in enumerate(legs) if pieces and yaws[k + 1] != yaws[k]]
    solve_s = solve_cpu_s = 0.0
    for _ in range(4):
        result = planner.solve(problem)
        solve_s += result.solve_s
        solve_cpu_s += result.solve_cpu_s
        pass_times = result.trajectory.breaks[waypoint_knots]
        yaw = YawSpline(pass_times, yaws)
        if yaw_rate_max <= 0 or yaw.peak_rate() <= yaw_rate_max * (1 - 1e-3):
            break
        # Give each leg at least the time its yaw turn needs, with head room
        # for the spline's overshoot, and plan again.
        factor = 1.25 * yaw.peak_rate() / yaw_rate_max
        problem.leg_min_durations = []
        for k in range(len(waypoints) - 1):
            pieces = list(range(waypoint_knots[k], waypoint_knots[k + 1]))
            leg_T = result.trajectory.durations[pieces].sum()
            need = abs(yaws[k + 1] - yaws[k]) / yaw_rate_max
            problem.leg_min_durations.append((pieces, max(need * 1.5, leg_T * min(factor, 2.0))
                                              if need > 0 else 0.0))
    else:
        raise AcdcSolverError(
            f"the yaw rate stays above planning.limits.yaw_rate_max_deg_s = {config.limits.yaw_rate_max_deg_s}"
            " after re-planning: raise the limit or smooth the waypoint yaws"
        )
    traj = result.trajectory
    plan = PlannedTrajectory(
        position=traj, yaw=yaw, model=model, limits=limits, chart="zxy", pass_times=pass_times,
        solve_s=solve_s, plan_s=0.0, optimal=result.optimal, status=result.status,
        warm_start_duration=result.warm_start_duration, yaw_rate_max=yaw_rate_max, waypoints=list(waypoints),
        polyline=polyline, boxes=boxes, piece_box=piece_box, attempts=result.attempts,
        solve_cpu_s=solve_cpu_s,
    )
    # The optimisation held yaw fixed; the final check flies the real yaw.
    if plan.samples(config.solver.check_rate_hz)["violation_ratio"] > 0:
        plan = _slow_down_with_yaw(plan, yaws, config.solver.check_rate_hz)
    if nudges:
        plan.status += "; moved waypoints " + ", ".join(f"{k} by {d:.3f} m" for k, d in nudges) + " into open space"
    plan.plan_s = time.perf_counter() - t_begin
    return plan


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


def _slow_down_with_yaw(plan: PlannedTrajectory, yaws, rate_hz) -> PlannedTrajectory:
    base, base_times = plan.position, plan.pass_times
    lam = 1.0
    for _ in range(40):
        lam *= 1.03
        plan.position = PiecewiseHermite(base.knots * (1.0 / lam) ** np.arange(4)[None, :, None],
                                         base.durations * lam)
        plan.pass_times = base_times * lam
        plan.yaw = YawSpline(plan.pass_times, yaws)
        if plan.samples(rate_hz)["violation_ratio"] == 0:
            plan.status += f"; slowed down x{lam:.3f} for the yaw motion"
            plan.optimal = False
            return plan
    raise AcdcSolverError("the trajectory breaks a limit once the yaw motion is added, even 3x slower: "
                          "raise the limits or smooth the waypoint yaws")
