"""Race tracks (TOGT format): start -> gates -> end, at rest at both ends,
with the CPC quadrotor's physical limits.

Racing uses the non-spinning attitude chart (`quadrotor.transport_bounds`):
the vehicle never rotates about its thrust axis, which has no singularity
except free fall, so flips and split-S manoeuvres are fine; the rotor-thrust
and body-rate limits are enforced through sufficient bounds that hold for
every heading, and checked exactly at 1 kHz afterwards.
"""

from __future__ import annotations

import time

import numpy as np

from acdc_drake.core.vehicle import QuadrotorModel
from acdc_drake.planning.config import SolverConfig
from acdc_drake.planning.legs import PlannedTrajectory
from acdc_drake.planning.racetrack import RaceTrack
from acdc_drake.planning.time_optimal import DynamicLimits, TimeOptimalPlanner, TraversalProblem


def racing_solver_config(**overrides) -> SolverConfig:
    """The solver settings for race tracks (CPC limits, no smoothness term).

    Denser samples and a thinner margin than filming (the 1 kHz check and the
    slow-down guard the limits between samples).  IPOPT: a long L-BFGS memory
    and a cap of 50 iterations; the best feasible point the solver passed
    is kept, so the cap costs little: on race_uzh_19wp caps of 50, 60 and 70
    return the same trajectory."""
    settings = dict(smoothness_weight=0.0, warm_start_speed_mps=8.0, samples_per_piece=12,
                    constraint_margin=0.003, max_iterations=50, lbfgs_history=30, nlp_rounds=1)
    settings.update(overrides)
    return SolverConfig(**settings)


def race_problem(track: RaceTrack, pieces_per_segment: int = 1,
                 rest_segment_pieces: int = 2) -> tuple[TraversalProblem, list[int]]:
    """The traversal problem of a track and the knot index of every crossing.

    Every segment between crossings is `pieces_per_segment` pieces (tunnel
    interiors one); the first and the last segment, which start or end at
    rest (zero velocity, acceleration and jerk), get at least
    `rest_segment_pieces`: a short piece lets the thrust ramp up (or down)
    without tying the whole segment to the rest conditions (on
    race_uzh_19wp 2 instead of 1 cut the lap from 18.26 s to 18.00 s)."""
    first_n = max(pieces_per_segment, rest_segment_pieces)
    last_n = max(pieces_per_segment, rest_segment_pieces)
    sets, regions, guess, crossing_knots = [[]], [], [track.start], []
    for gi, gate in enumerate(track.gates):
        for ci, crossing in enumerate(gate.crossings):
            in_tunnel = gate.tunnel is not None and ci > 0
            n = 1 if in_tunnel else (first_n if gi == 0 and ci == 0 else pieces_per_segment)
            p0, p1 = guess[-1], crossing.center
            for q in range(1, n):
                sets.append([])
                regions.append(None)
                guess.append(p0 + (p1 - p0) * q / n)
            regions.append(gate.tunnel if in_tunnel else None)
            sets.append([crossing])
            guess.append(np.asarray(p1, dtype=float))
            crossing_knots.append(len(guess) - 1)
    p0 = guess[-1]
    for q in range(1, last_n):
        sets.append([])
        regions.append(None)
        guess.append(p0 + (track.end - p0) * q / last_n)
    regions.append(None)
    sets.append([])
    guess.append(track.end)
    problem = TraversalProblem(track.start, track.end, sets, regions, np.array(guess), chart="transport")
    return problem, crossing_knots


def plan_race(track: RaceTrack, model: QuadrotorModel, limits: DynamicLimits, solver: SolverConfig | None = None,
              pieces_per_segment: int = 1, rest_segment_pieces: int = 2) -> PlannedTrajectory:
    t0 = time.perf_counter()
    solver = solver or racing_solver_config()
    problem, crossing_knots = race_problem(track, pieces_per_segment, rest_segment_pieces)
    result = TimeOptimalPlanner(model, limits, solver).solve(problem)
    traj = result.trajectory
    plan = PlannedTrajectory(
        position=traj, yaw=None, model=model, limits=limits, chart="transport",
        pass_times=traj.breaks[crossing_knots], solve_s=result.solve_s, plan_s=0.0, optimal=result.optimal,
        status=result.status, warm_start_duration=result.warm_start_duration, gates=track.gates,
        piece_box=[-1] * problem.num_pieces, attempts=result.attempts, solve_cpu_s=result.solve_cpu_s,
    )
    plan.plan_s = time.perf_counter() - t0
    return plan
