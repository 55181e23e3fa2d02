"""A flight of shots: one time-optimal, hard-constrained program.

Each waypoint's shot (planning/shots.py) becomes pieces of the same
TraversalProblem as the transitions between shots:

- a shot's pieces start and end at rest (rest knots); its moving pieces
  pass exact knots (orbit points on the circle, the ends of a straight
  move) and stay inside thin boxes grown around their chords with the
  planner's clearance, so a straight move stays straight and an orbit
  keeps its radius; holds and pans are pieces whose ends coincide at rest,
  lasting at least their hold (or sweep) time;
- transitions are A* + shortcut + corridor boxes as in a plain tour;
- every piece has the pace limits of its shot (transitions: of the shot
  they lead into) as hard speed and acceleration constraints at the
  samples, and the 1 kHz check covers pace, yaw rate, rotor thrusts and
  body rates with the real heading (POI-locked on orbits).

The cost is total time plus the jerk penalty (SolverConfig.smoothness_weight).
A total duration the person asked for is met by lengthening the holds
(which changes no limit), or refused with the shortest feasible length.
"""

from __future__ import annotations

import logging
import math
import time
from dataclasses import dataclass

import numpy as np

from acdc_drake.core.errors import AcdcInputError, AcdcSolverError
from acdc_drake.core.vehicle import load_vehicle, model_from_vehicle
from acdc_drake.planning.astar import ObstacleSurface, segment_is_clear
from acdc_drake.planning.config import PlannerConfig
from acdc_drake.planning.corridor import build_corridor, grow_box
from acdc_drake.planning.exclusion import look_away_knots
from acdc_drake.planning.heading import HeadingProfile, PitchProfile, _wrap
from acdc_drake.planning.polynomial import PiecewiseHermite
from acdc_drake.planning.sets import HPolytope
from acdc_drake.planning.shots import (
    SMOOTHSTEP_PEAK,
    ShotBuilder,
    ShotPlan,
    pace_limits,
    place_subject,
    poi_yaw,
    shot_from_entry,
)
from acdc_drake.planning.time_optimal import TimeOptimalPlanner, TraversalProblem
from acdc_drake.planning.legs import (
    PlannedTrajectory,
    check_waypoints,
    describe_waypoint,
    dynamic_limits,
    graph_anchor_or_fail,
    leg_polyline,
    slow_down,
    stretched,
)

log = logging.getLogger(__name__)
# Longest transition piece (m); see the leg loop.
MAX_LEG_PIECE_M = 1.5
MAX_MOVE_PIECE_M = 0.6


@dataclass
class _Piece:
    region: object  # HPolytope or None
    end: np.ndarray
    fixed_end: bool  # the knot at its end is pinned to `end`
    rest_end: bool
    min_duration: float
    pace: str
    yaw: tuple
    pitch: float | None  # None: a transition (the gimbal tilts across it)
    shot: int | None  # index of the shot it belongs to (None: a transition)
    speed_cap: float = 0.0  # extra cap (orbits: the locked heading's yaw rate)
    box: object = None  # the corridor Box whose polytope is `region`


def _point(p) -> HPolytope:
    p = np.asarray(p, float)
    return HPolytope(np.zeros((0, 3)), np.zeros(0), np.eye(3), p.copy(), p.copy())


def _end_yaw(piece: _Piece) -> float:
    mode = piece.yaw
    if mode[0] == "const":
        return float(mode[1])
    if mode[0] == "ramp":
        return float(mode[2])
    return poi_yaw(piece.end, mode[1])


def resolve_shots(waypoints, config: PlannerConfig) -> list:
    """The shot of each waypoint: planning.shots (hand-written, one per
    waypoint) wins over the waypoints' own; None where there is none."""
    if config.shots:
        if len(config.shots) != len(waypoints):
            raise AcdcInputError(
                f"planning.shots lists {len(config.shots)} shots for {len(waypoints)} waypoints: give one shot "
                "per waypoint, in the waypoints' order"
            )
        return [shot_from_entry(e, f"planning.shots[{k}]") for k, e in enumerate(config.shots)]
    return [getattr(w, "shot", None) for w in waypoints]


def plan_shot_tour(waypoints, tmap, config: PlannerConfig | None = None, vehicle=None,
                   fov_x_deg: float = 90.0, aspect: float = 0.75, keep_out_of_view=None) -> PlannedTrajectory:
    """`keep_out_of_view`: points inside places the shot list excludes; the
    transitions turn the camera away from them (planning/exclusion.py)."""
    config = config or PlannerConfig()
    t_begin = time.perf_counter()
    if len(waypoints) < 1:
        raise AcdcInputError("the planner needs at least 1 waypoint with a shot, got none")
    vehicle = vehicle or load_vehicle(config.vehicle)
    model = model_from_vehicle(vehicle)
    limits = dynamic_limits(config, vehicle)
    res = tmap.resolution
    half_diag = 0.5 * np.sqrt(3.0) * res
    box_radius = config.safety_margin_m + half_diag
    astar_radius = box_radius + half_diag
    surface = ObstacleSurface(tmap)
    shots = resolve_shots(waypoints, config)
    waypoints, nudges = check_waypoints(waypoints, tmap, surface, config, box_radius)
    g = config.shot_geometry
    if g.orbit_arc_deg < 120:
        raise AcdcInputError(f"planning.shot_geometry.orbit_arc_deg = {g.orbit_arc_deg}: an orbit needs >= 120 deg")
    builder = ShotBuilder(tmap, surface, box_radius, g, config.paces, config.limits.yaw_rate_max_deg_s)

    # --- each shot's geometry ----------------------------------------------
    geos = []
    for k, (wp, shot) in enumerate(zip(waypoints, shots)):
        shot = shot or ShotPlan("establishing", "normal", 0.0)
        pitch = float(wp.extra.get("pitch", 0.0))
        if shot.pitch_rad == 0.0 and pitch:
            shot = ShotPlan(shot.shot_type, shot.pace, shot.hold_s, shot.subject, float(np.clip(pitch, -np.pi / 2, 0)),
                            shot.label)
        subject = shot.subject if shot.subject is not None else place_subject(
            tmap, wp.position, wp.yaw, shot.pitch_rad, fov_x_deg, aspect, bearing=wp.extra.get("subject_bearing"))
        geo = builder.build(wp.position, wp.yaw, shot, subject)
        for note in geo.notes:
            log.warning("%s: %s", describe_waypoint(k, wp), note)
        geos.append(geo)

    # --- pieces: transitions and shots -------------------------------------
    pieces: list[_Piece] = []
    yaw_knots = {0: waypoints[0].yaw}
    turn_needs = []  # (piece indices, seconds) for yaw turns and gimbal tilts
    shot_pieces = []  # per shot: (first piece, end piece) indices
    cursor, cursor_yaw, cursor_pitch = waypoints[0].position.copy(), waypoints[0].yaw, 0.0
    gimbal_rate = math.radians(g.gimbal_rate_deg_s)

    def add_turn(yaw_to, pitch_to, pace, shot_index):
        d_yaw = abs(float(_wrap(yaw_to - cursor_yaw)))
        d_pitch = abs(pitch_to - cursor_pitch)
        if d_yaw < 1e-6 and d_pitch < 1e-6:
            return
        T = max(SMOOTHSTEP_PEAK * d_yaw / builder.yaw_rate(pace), SMOOTHSTEP_PEAK * d_pitch / gimbal_rate, 0.2)
        pieces.append(_Piece(None, cursor.copy(), True, True, T, pace, ("ramp", cursor_yaw, cursor_yaw + float(
            _wrap(yaw_to - cursor_yaw))), None, shot_index))

    for k, geo in enumerate(geos):
        pace = geo.shot.pace
        gap = float(np.linalg.norm(geo.start - cursor))
        first_leg_piece = len(pieces)
        if gap > 1e-6:
            a, b = cursor, geo.start
            if gap < 2 * res and segment_is_clear(surface, a, b, box_radius):
                poly = np.vstack([a, b])
            else:
                what_a = "the flight's start" if k == 0 else f"the end of shot {k - 1}"
                anchor_a = graph_anchor_or_fail(tmap, surface, a, box_radius, astar_radius, config, what_a)
                anchor_b = graph_anchor_or_fail(tmap, surface, b, box_radius, astar_radius, config,
                                                f"the start of shot {k} ({geo.flown_type})")
                poly = leg_polyline(tmap, surface, a, b, anchor_a, anchor_b, config, box_radius, astar_radius,
                                    what_a, f"{describe_waypoint(k, waypoints[k])} ({geo.flown_type})")
            boxes = build_corridor(poly, surface, box_radius, 0.5 * res, config.max_box_half_width_m,
                                   config.box_end_extension_m)
            for i, box in enumerate(boxes):
                # Long boxes get more pieces: a cruise at the pace's speed over
                # one long piece overshoots it between the program's samples.
                seg = float(np.linalg.norm(poly[i + 1] - poly[i]))
                pp = max(1, int(config.pieces_per_box), int(math.ceil(seg / MAX_LEG_PIECE_M)))
                for q in range(1, pp + 1):
                    last = i == len(boxes) - 1 and q == pp
                    end = poly[i] + (poly[i + 1] - poly[i]) * q / pp
                    pieces.append(_Piece(box.polytope(), end, last, last and not geo.pass_through, 0.0, pace,
                                         ("spline",), None, None, box=box))
            leg = list(range(first_leg_piece, len(pieces)))
            target_yaw = geo.start_yaw
            need = max(1.5 * abs(float(_wrap(target_yaw - cursor_yaw))) / builder.yaw_rate(pace),
                       SMOOTHSTEP_PEAK * abs(geo.start_pitch - cursor_pitch) / gimbal_rate)
            if need > 0:
                turn_needs.append((leg, need))
            cursor, cursor_yaw, cursor_pitch = geo.start.copy(), target_yaw, geo.start_pitch
        elif not geo.pass_through:
            add_turn(geo.start_yaw, geo.start_pitch, pace, k)
            cursor_yaw, cursor_pitch = geo.start_yaw, geo.start_pitch
        if geo.pass_through:
            yaw_knots[len(pieces)] = geo.start_yaw
            shot_pieces.append((len(pieces), len(pieces)))
            continue
        first = len(pieces)
        prev = cursor.copy()
        for sp in geo.pieces:
            box = (grow_box(prev, sp.end, surface, box_radius, 0.5 * res, g.shot_half_width_m, 0.05)
                   if sp.kind == "move" else None)
            cap = builder.orbit_speed_cap(geo) if geo.flown_type == "orbit" else 0.0
            # A straight move gets a free knot halfway for the same reason as
            # long transition pieces.
            n_sub = 1 if box is None else max(1, int(math.ceil(np.linalg.norm(sp.end - prev) / MAX_MOVE_PIECE_M)))
            for q in range(1, n_sub + 1):
                last = q == n_sub
                end = prev + (sp.end - prev) * q / n_sub
                pieces.append(_Piece(None if box is None else box.polytope(), end, last, sp.rest_end and last,
                                     sp.min_duration, pace, sp.yaw, sp.pitch, k, cap, box=box))
            prev = sp.end.copy()
        shot_pieces.append((first, len(pieces)))
        cursor, cursor_yaw, cursor_pitch = prev, _end_yaw(pieces[-1]), pieces[-1].pitch
    if not pieces:
        raise AcdcInputError("the shots ask for no motion at all: give two waypoints or a shot that moves or holds")

    # --- the program ---------------------------------------------------------
    K = len(pieces)
    start = waypoints[0].position.copy()
    knot_sets = [[] for _ in range(K + 1)]
    for i, p in enumerate(pieces[:-1]):
        if p.fixed_end:
            knot_sets[i + 1].append(_point(p.end))
    guess = np.vstack([start] + [p.end for p in pieces])
    rest = [i + 1 for i, p in enumerate(pieces[:-1]) if p.rest_end]
    speed = np.zeros(K)
    acc = np.zeros(K)
    yaw_cap = np.zeros(K)
    for i, p in enumerate(pieces):
        lim = pace_limits(p.pace, config.paces)
        speed[i] = lim.speed_max_mps if p.speed_cap <= 0 else min(lim.speed_max_mps, p.speed_cap)
        acc[i] = lim.acc_max_mps2
        yaw_cap[i] = builder.yaw_rate(p.pace)
    problem = TraversalProblem(start, pieces[-1].end.copy(), knot_sets, [p.region for p in pieces], guess, yaw=0.0,
                               chart="zxy", min_durations=np.array([p.min_duration for p in pieces]),
                               rest_knots=rest, piece_speed_max=speed, piece_acc_max=acc)
    problem.leg_min_durations = list(turn_needs)
    planner = TimeOptimalPlanner(model, limits, config.solver)
    modes = [p.yaw for p in pieces]
    piece_pitch = [p.pitch for p in pieces]
    solve_s = solve_cpu_s = 0.0
    for _ in range(4):
        result = planner.solve(problem)
        solve_s += result.solve_s
        solve_cpu_s += result.solve_cpu_s
        knots_now, pinned = look_away_knots(result.trajectory, modes, yaw_knots, tmap, keep_out_of_view,
                                            PitchProfile(result.trajectory, piece_pitch).evaluate, fov_x_deg, aspect)
        heading = HeadingProfile(result.trajectory, modes, knots_now)
        over = heading.piece_peak_rates() / yaw_cap
        if over.max() <= 1 - 1e-3:
            break
        # A transition turned faster than its pace allows: give the legs
        # that did more time, with head room for the spline's overshoot.
        T = result.trajectory.durations
        new = []
        for pieces_, seconds in problem.leg_min_durations:
            ratio = over[pieces_].max()
            new.append((pieces_, max(seconds, T[pieces_].sum() * min(1.25 * ratio, 2.0)) if ratio > 1 else seconds))
        if all(a[1] == b[1] for a, b in zip(new, problem.leg_min_durations)):
            break  # not a transition: the final check slows the flight down
        problem.leg_min_durations = new
    traj = result.trajectory
    yaw_knots = knots_now
    # Holds and turns on the spot are at rest at a clear point: no box (-1).
    boxes, piece_box = [], []
    for p in pieces:
        if p.box is None:
            piece_box.append(-1)
            continue
        if not boxes or boxes[-1] is not p.box:
            boxes.append(p.box)
        piece_box.append(len(boxes) - 1)
    plan = PlannedTrajectory(
        position=traj, yaw=heading, model=model, limits=limits, chart="zxy", pass_times=traj.breaks[[0]],
        solve_s=solve_s, plan_s=0.0, optimal=result.optimal, status=result.status,
        warm_start_duration=result.warm_start_duration, yaw_rate_max=math.radians(config.limits.yaw_rate_max_deg_s),
        waypoints=list(waypoints), polyline=guess, boxes=boxes, piece_box=piece_box, attempts=result.attempts,
        solve_cpu_s=solve_cpu_s, pitch=PitchProfile(traj, piece_pitch), piece_speed_max=speed, piece_acc_max=acc,
        piece_yaw_rate_max=yaw_cap,
    )
    plan.polyline = np.vstack([start] + [p.end for p in pieces])
    rate = config.solver.check_rate_hz
    if plan.samples(rate)["violation_ratio"] > 0:
        plan = _slow_down(plan, modes, yaw_knots, piece_pitch, rate)
    if config.total_duration_s > 0:
        plan = _meet_duration(plan, pieces, config.total_duration_s, modes, yaw_knots, piece_pitch, rate)
    plan.pass_times = np.array([plan.position.breaks[a] for a, _ in shot_pieces])
    plan.shots = _shot_records(geos, shot_pieces, plan, waypoints)
    if nudges:
        plan.status += "; moved waypoints " + ", ".join(f"{k} by {d:.3f} m" for k, d in nudges) + " into open space"
    if pinned:
        plan.status += f"; the camera turned away from the excluded places at {pinned} points between shots"
    notes = [f"shot {k}: {n}" for k, geo in enumerate(geos) for n in geo.notes]
    if notes:
        plan.status += "; " + "; ".join(notes)
    plan.plan_s = time.perf_counter() - t_begin
    return plan


def _rebuild(plan, traj, modes, yaw_knots, piece_pitch):
    plan.position = traj
    plan.yaw = HeadingProfile(traj, modes, yaw_knots)
    plan.pitch = PitchProfile(traj, piece_pitch)
    return plan


def _slow_down(plan, modes, yaw_knots, piece_pitch, rate_hz):
    """Uniformly slower until the 1 kHz check with the real heading passes."""
    base = plan.position
    return slow_down(plan, lambda lam: _rebuild(plan, stretched(base, lam), modes, yaw_knots, piece_pitch), rate_hz,
                     "the heading", "the shot flight breaks a limit once its heading is added, even 3x slower: "
                     "raise the limits or choose a calmer shot")


def _meet_duration(plan, pieces, target_s, modes, yaw_knots, piece_pitch, rate_hz):
    """The flight lasts `target_s`: the holds (rest to rest, so any length
    keeps every limit) share the extra time; without holds it is flown
    uniformly slower.  Shorter than the fastest flight is refused."""
    T = plan.duration
    if T > target_s * (1 + 1e-9):
        raise AcdcInputError(
            f"planning.total_duration_s = {target_s:g} s is shorter than the shortest flight these shots allow at "
            f"their pace: {T:.1f} s. Ask for at least {math.ceil(T)} s, a quicker pace, or fewer shots"
        )
    extra = target_s - T
    if extra <= 1e-9:
        return plan
    holds = [i for i, p in enumerate(pieces) if p.region is None and p.yaw[0] != "ramp"]
    traj = plan.position
    if holds:
        durations = traj.durations.copy()
        durations[holds] += extra / len(holds)
        new = PiecewiseHermite(traj.knots.copy(), durations)
    else:
        new = stretched(traj, target_s / T)
    _rebuild(plan, new, modes, yaw_knots, piece_pitch)
    if plan.samples(rate_hz)["violation_ratio"] > 0:
        raise AcdcSolverError(f"stretching the flight to {target_s:g} s broke a limit; this is a planner bug")
    plan.status += f"; stretched to the asked {target_s:g} s"
    return plan


def _shot_records(geos, shot_pieces, plan, waypoints) -> list[dict]:
    breaks = plan.position.breaks
    out = []
    for k, (geo, (a, b)) in enumerate(zip(geos, shot_pieces)):
        t0, t1 = float(breaks[a]), float(breaks[b])
        out.append({
            "index": k,
            "shot_type": geo.shot.shot_type,
            "flown_type": geo.flown_type,
            "pace": geo.shot.pace,
            "hold_s": geo.shot.hold_s,
            "label": geo.shot.label or waypoints[k].description,
            "subject": [float(v) for v in geo.subject],
            "t_start": t0,
            "t_end": t1,
            "pieces": [int(a), int(b)],
            "arc_deg": geo.arc_deg,
            "radius_m": geo.radius_m,
            "move_m": geo.move_m,
            "notes": list(geo.notes),
        })
    return out
