"""Indoor tours: waypoints -> A* -> shortcut polyline -> corridor boxes ->
time-optimal trajectory inside the boxes -> yaw spline (Sec. III-C)."""

from __future__ import annotations

import logging
import time

import numpy as np

from acdc_drake.core.errors import AcdcInputError, AcdcSolverError
from acdc_drake.core.vehicle import load_vehicle, model_from_vehicle
from acdc_drake.core.waypoints import Waypoint
from acdc_drake.planning.astar import ObstacleSurface, segment_is_clear
from acdc_drake.planning.config import PlannerConfig
from acdc_drake.planning.corridor import build_corridor
from acdc_drake.planning.legs import PlannedTrajectory, check_waypoints, describe_waypoint, dynamic_limits
from acdc_drake.planning.legs import graph_anchor_or_fail, leg_polyline, slow_down, stretched
from acdc_drake.planning.sets import Ball, HPolytope
from acdc_drake.planning.shot_tour import plan_shot_tour
from acdc_drake.planning.time_optimal import TimeOptimalPlanner, TraversalProblem
from acdc_drake.planning.yaw import YawSpline, unwrap_yaws

log = logging.getLogger(__name__)


def plan_tour(waypoints: list[Waypoint], tmap, config: PlannerConfig | None = None, vehicle=None,
              keep_out_of_view=None) -> PlannedTrajectory:
    """Plan a rest-to-rest flight through `waypoints` in order.  With
    `keep_out_of_view` (points inside excluded places) the flight is a
    flight of shots whose transitions keep those points out of the camera.

    Raises AcdcInputError for a waypoint outside the map, inside or too
    close to an obstacle, or unreachable; AcdcSolverError when no
    trajectory meets the limits.
    """
    config = config or PlannerConfig()
    if (config.shots or config.total_duration_s > 0 or keep_out_of_view is not None and len(keep_out_of_view)
            or any(getattr(w, "shot", None) is not None for w in waypoints)):
        return plan_shot_tour(waypoints, tmap, config, vehicle, keep_out_of_view=keep_out_of_view)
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
                                            describe_waypoint(k, wp)))
    for k in range(len(waypoints) - 1):
        leg = leg_polyline(tmap, surface, waypoints[k].position, waypoints[k + 1].position, anchors[k],
                           anchors[k + 1], config, box_radius, astar_radius,
                           describe_waypoint(k, waypoints[k]), describe_waypoint(k + 1, waypoints[k + 1]))
        polyline.extend(leg[1:])
        waypoint_vertex.append(len(polyline) - 1)
    polyline = np.array(polyline)
    _check_polyline(polyline, surface, box_radius)
    boxes = build_corridor(polyline, surface, box_radius, 0.5 * res, config.max_box_half_width_m,
                           config.box_end_extension_m)
    return _solve_tour(waypoints, nudges, polyline, waypoint_vertex, boxes, model, limits, config, t_begin)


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


def _slow_down_with_yaw(plan: PlannedTrajectory, yaws, rate_hz) -> PlannedTrajectory:
    base, base_times = plan.position, plan.pass_times

    def retime(lam: float) -> None:
        plan.position = stretched(base, lam)
        plan.pass_times = base_times * lam
        plan.yaw = YawSpline(plan.pass_times, yaws)

    return slow_down(plan, retime, rate_hz, "the yaw motion",
                     "the trajectory breaks a limit once the yaw motion is added, even 3x slower: "
                     "raise the limits or smooth the waypoint yaws")
