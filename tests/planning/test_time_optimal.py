import numpy as np
import pytest

from acdc_drake.core.errors import AcdcInputError, AcdcSolverError
from acdc_drake.core.vehicle import QuadrotorModel
from acdc_drake.planning.checks import evaluate_limits
from acdc_drake.planning.config import SolverConfig
from acdc_drake.planning.corridor import Box
from acdc_drake.planning.polynomial import PiecewiseHermite
from acdc_drake.planning.sets import Ball
from acdc_drake.planning.time_optimal import DynamicLimits, TimeOptimalPlanner, TraversalProblem, _time_scaled

LIMITS = DynamicLimits(thrust_min_N=0.1, thrust_max_N=4.0, body_rate_xy=6.0, body_rate_z=3.0,
                       speed_max=1.5, acc_max=2.0)


def l_shaped_problem():
    """Two boxes forming an L: (0,0,1) -> (3,0,1) -> (3,3,1)."""
    R1 = np.eye(3)
    R2 = np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])
    b1 = Box(np.array([0.0, 0.0, 1.0]), R1, np.array([-0.2, -0.4, -0.3]), np.array([3.4, 0.4, 0.3]))
    b2 = Box(np.array([3.0, 0.0, 1.0]), R2, np.array([-0.4, -0.4, -0.3]), np.array([3.2, 0.4, 0.3]))
    knots = np.array([[0, 0, 1.0], [3, 0, 1.0], [3, 3, 1.0]])
    problem = TraversalProblem(knots[0], knots[-1], [[], [], []], [b1.polytope(), b2.polytope()], knots)
    return problem, [b1, b2]


def test_l_corridor_is_feasible_inside_and_faster_than_the_warm_start():
    problem, boxes = l_shaped_problem()
    planner = TimeOptimalPlanner(QuadrotorModel(mass_kg=0.65), LIMITS, SolverConfig(smoothness_weight=0.0))
    result = planner.solve(problem)
    traj = result.trajectory
    s = evaluate_limits(traj, planner.model, LIMITS, 1000.0)
    assert s["violation_ratio"] == 0.0
    inside = boxes[0].contains(s["position"], 1e-9) | boxes[1].contains(s["position"], 1e-9)
    assert inside.all()
    assert np.allclose(s["velocity"][[0, -1]], 0, atol=1e-9)
    assert np.allclose(s["position"][[0, -1]], [[0, 0, 1], [3, 3, 1]], atol=1e-9)
    assert traj.duration < result.warm_start_duration
    # The speed limit (1.5 m/s) binds somewhere on a 6 m path: time-optimal.
    assert s["speed"].max() > 1.2


def test_constraint_check_catches_a_deliberately_infeasible_trajectory():
    problem, _ = l_shaped_problem()
    model = QuadrotorModel(mass_kg=0.65)
    planner = TimeOptimalPlanner(model, LIMITS, SolverConfig())
    ok = planner.feasible_warm_start(problem)
    assert evaluate_limits(ok, model, LIMITS)["violation_ratio"] == 0.0
    fast = _time_scaled(ok, 0.3)  # same path, 3.3x faster
    s = evaluate_limits(fast, model, LIMITS)
    assert s["violation_ratio"] > 0.5
    assert s["ratios"]["speed"] > 0 and s["ratios"]["acceleration"] > 0


def test_ball_crossing_is_respected():
    ball = Ball(np.array([2.0, 1.0, 1.5]), 0.3)
    knots = np.array([[0, 0, 1.0], [2, 1, 1.5], [4, 0, 1.0]])
    problem = TraversalProblem(knots[0], knots[-1], [[], [ball], []], [None, None], knots)
    model = QuadrotorModel()
    limits = DynamicLimits(0.0, 6.879, 15.0, 3.0)
    res = TimeOptimalPlanner(model, limits, SolverConfig(smoothness_weight=0.0, warm_start_speed_mps=4.0)).solve(problem)
    assert np.linalg.norm(res.trajectory.knots[1, 0] - ball.center) <= ball.radius + 1e-6
    assert res.max_violation_ratio == 0.0


def test_limits_that_cannot_hold_hover_are_an_input_error():
    with pytest.raises(AcdcInputError, match="hover"):
        TimeOptimalPlanner(QuadrotorModel(mass_kg=2.0), LIMITS, SolverConfig())


def test_disjoint_regions_are_a_solver_error():
    problem, boxes = l_shaped_problem()
    far = Box(np.array([10.0, 10.0, 1.0]), np.eye(3), -0.2 * np.ones(3), 0.2 * np.ones(3))
    problem.piece_regions[1] = far.polytope()
    planner = TimeOptimalPlanner(QuadrotorModel(mass_kg=0.65), LIMITS, SolverConfig())
    with pytest.raises(AcdcSolverError):
        planner.solve(problem)


def test_hermite_pieces_are_c3():
    rng = np.random.default_rng(0)
    traj = PiecewiseHermite(rng.normal(size=(4, 4, 3)), np.array([0.7, 1.1, 0.4]))
    from math import factorial

    c = traj.coefficients()
    for k in range(2):
        T = traj.durations[k]
        for order in range(4):
            # End of piece k and start of piece k+1, from the coefficients.
            left = sum(factorial(i) / factorial(i - order) * c[k, i] * T ** (i - order) for i in range(order, 8))
            right = factorial(order) * c[k + 1, order]
            assert np.allclose(left, traj.knots[k + 1, order], atol=1e-9)
            assert np.allclose(right, traj.knots[k + 1, order], atol=1e-9)
    # Bezier control points bound the curve (convex hull property).
    cps = traj.control_points()
    for k in range(3):
        t = np.linspace(traj.breaks[k], traj.breaks[k + 1], 200)
        p = traj.evaluate(t)
        assert np.all(p.min(axis=0) >= cps[k].min(axis=0) - 1e-9)
        assert np.all(p.max(axis=0) <= cps[k].max(axis=0) + 1e-9)


def test_samples_cover_both_sides_of_every_knot():
    from acdc_drake.planning.time_optimal import piece_sample_points

    sigma = piece_sample_points(12)
    assert sigma[0] == 0.0 and sigma[-1] == 1.0 and len(sigma) == 12
    # Snap jumps at a knot of a C3 chain, so its two sides differ: the
    # start-of-piece sample is a constraint of its own.
    rng = np.random.default_rng(1)
    traj = PiecewiseHermite(rng.normal(size=(3, 4, 3)), np.array([0.8, 0.5]))
    c = traj.coefficients()
    snap_left = sum(np.prod(range(i - 3, i + 1)) * c[0, i] * 0.8 ** (i - 4) for i in range(4, 8))
    snap_right = 24.0 * c[1, 4]
    assert np.linalg.norm(snap_left - snap_right) > 1e-3


def test_feasible_iterate_tracker_keeps_the_fastest_feasible_point_only():
    from acdc_drake.planning.time_optimal import DynamicsEvaluator, FeasibleIterateTracker, RegionEvaluator

    problem, _ = l_shaped_problem()
    model = QuadrotorModel(mass_kg=0.65)
    planner = TimeOptimalPlanner(model, LIMITS, SolverConfig(smoothness_weight=0.0))
    feasible = planner.feasible_warm_start(problem)
    K = problem.num_pieces
    dyn = DynamicsEvaluator(model, LIMITS, K, 8, 0.0, 0.0, "zxy")
    regions = RegionEvaluator(problem.piece_regions)
    scale = np.ones(12 * (K + 1))
    tracker = FeasibleIterateTracker(planner, problem, dyn, regions, K, scale, np.full(K, 0.02), 60.0, 1e-7)

    def point(traj):
        return np.concatenate([traj.knots.reshape(-1), traj.durations])

    slow = _time_scaled(feasible, 1.5)
    tracker(point(slow))
    assert tracker.best is not None and tracker.best.duration == pytest.approx(slow.duration)
    tracker(point(_time_scaled(feasible, 0.4)))  # faster but breaks the speed limit at the samples
    assert tracker.best.duration == pytest.approx(slow.duration)
    moved = PiecewiseHermite(feasible.knots.copy(), feasible.durations.copy())
    moved.knots[1, 0] += [0.0, 2.0, 0.0]  # the middle knot leaves both boxes
    tracker(point(_time_scaled(moved, 1.2)))
    assert tracker.best.duration == pytest.approx(slow.duration)
    tracker(point(feasible))
    assert tracker.best.duration == pytest.approx(feasible.duration)


def test_evaluate_orders_matches_evaluate():
    rng = np.random.default_rng(2)
    traj = PiecewiseHermite(rng.normal(size=(6, 4, 3)), rng.uniform(0.2, 2.0, size=5))
    t = rng.permutation(np.linspace(-0.5, traj.duration + 0.5, 997))  # unsorted, outside the range too
    for m, value in zip(range(5), traj.evaluate_orders(t, range(5))):
        assert np.allclose(value, traj.evaluate(t, m), rtol=1e-12, atol=1e-9)
