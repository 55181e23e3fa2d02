import numpy as np
import pytest

from acdc_drake.core.errors import AcdcInputError
from acdc_drake.core.waypoints import Waypoint
from acdc_drake.planning.config import PlannerConfig
from acdc_drake.planning.tour import plan_tour
from acdc_drake.scene.traversability import compute_traversability

from .conftest import two_room_scene


def _waypoints():
    return [
        Waypoint([1.0, 0.8, 1.4], 0.0, "start by the window"),
        Waypoint([3.0, 1.0, 1.2], np.radians(170.0), "look back at the table"),
        Waypoint([6.5, 2.0, 1.5], np.radians(-170.0), "kitchen corner"),  # wraps: a 20 deg turn
    ]


@pytest.fixture(scope="module")
def plan(tmap):
    return plan_tour(_waypoints(), tmap, PlannerConfig())


def test_tour_is_safe_inside_its_corridor_and_within_limits(plan, scene):
    s = plan.samples(1000.0)
    assert s["violation_ratio"] == 0.0, s["ratios"]
    assert scene.signed_distance(s["position"]).min() >= 0.25
    inside = np.zeros(len(s["t"]), dtype=bool)
    for box in plan.boxes:
        inside |= box.contains(s["position"], 1e-9)
    assert inside.all()
    for tp, wp in zip(plan.pass_times, plan.waypoints):
        assert np.allclose(plan.position.evaluate(np.array([tp]))[0], wp.position, atol=1e-6)
    assert np.allclose(s["velocity"][[0, -1]], 0.0, atol=1e-9)
    assert s["speed"].max() <= 1.5 + 1e-9


def test_tour_yaw_passes_the_waypoint_yaws_short_way(plan):
    yaw = plan.yaw.evaluate(plan.pass_times)
    wrapped = np.angle(np.exp(1j * (yaw - np.array([w.yaw for w in plan.waypoints]))))
    assert np.allclose(wrapped, 0.0, atol=1e-9)
    assert abs(yaw[2] - yaw[1]) == pytest.approx(np.radians(20.0))
    assert plan.yaw.peak_rate() <= np.radians(60.0)


def test_waypoint_inside_an_obstacle_is_an_input_error(tmap):
    wps = _waypoints()
    wps[1] = Waypoint([1.2, 2.2, 0.5], 0.0, "inside the table")
    with pytest.raises(AcdcInputError, match=r"waypoint 1 \('inside the table'\).*inside an obstacle"):
        plan_tour(wps, tmap, PlannerConfig())


def test_waypoint_too_close_to_a_wall_is_an_input_error_without_nudging(tmap):
    wps = _waypoints()
    wps[2] = Waypoint([7.85, 2.0, 1.5], 0.0, "against the wall")
    with pytest.raises(AcdcInputError, match="waypoint 2.*closer than planning.safety_margin_m"):
        plan_tour(wps, tmap, PlannerConfig(waypoint_nudge_m=0.0))


def test_waypoint_a_little_too_close_is_moved_into_open_space_and_reported(tmap, scene):
    wps = _waypoints()
    wps[2] = Waypoint([7.75, 2.0, 1.5], 0.0, "near the wall")
    plan = plan_tour(wps, tmap, PlannerConfig())
    moved = plan.waypoints[2]
    shift = np.linalg.norm(moved.position - wps[2].position)
    assert 0 < shift <= 0.3
    assert np.allclose(moved.extra["nudged_from"], wps[2].position)
    assert "moved waypoints 2 by" in plan.status
    s = plan.samples(1000.0)
    assert s["violation_ratio"] == 0.0
    assert scene.signed_distance(s["position"]).min() >= 0.25
    assert np.allclose(plan.position.evaluate(plan.pass_times[2:3])[0], moved.position, atol=1e-6)


def test_unreachable_waypoint_is_an_input_error():
    closed = compute_traversability(two_room_scene(door_open=False), 0.1)
    with pytest.raises(AcdcInputError, match="waypoint 2.*cannot be reached from waypoint 1"):
        plan_tour(_waypoints(), closed, PlannerConfig())


def test_vehicle_that_cannot_hover_is_an_input_error(tmap):
    from acdc_drake.core.vehicle import load_vehicle

    heavy = load_vehicle("indoor_quad")
    heavy.mass_kg = 0.7  # hover needs 0.7 kg x 9.81 / 4 = 1.72 N per rotor ...
    heavy.rotor_thrust_max_n = 1.7  # ... more than a rotor gives
    with pytest.raises(AcdcInputError, match="hover"):
        plan_tour(_waypoints(), tmap, PlannerConfig(), vehicle=heavy)


def test_waypoint_outside_the_astar_graph_is_joined_by_a_clear_segment(tmap, scene):
    # 0.37 m from the wall's occupied voxels: enough for the corridor, not
    # for the A* graph (which keeps an extra voxel half-diagonal).
    wps = _waypoints()
    wps[2] = Waypoint([7.68, 2.0, 1.5], 0.0, "fairly near the wall")
    plan = plan_tour(wps, tmap, PlannerConfig())
    assert "moved" not in plan.status
    assert np.allclose(plan.position.evaluate(plan.pass_times[2:3])[0], wps[2].position, atol=1e-6)
    s = plan.samples(1000.0)
    assert s["violation_ratio"] == 0.0 and scene.signed_distance(s["position"]).min() >= 0.25


def test_yaw_turns_get_their_time_before_the_first_solve(tmap, monkeypatch):
    from acdc_drake.planning import tour
    from acdc_drake.planning.yaw import unwrap_yaws

    solves = []
    original = tour.TimeOptimalPlanner.solve

    def counting_solve(self, problem):
        result = original(self, problem)
        solves.append(result.solve_s)
        return result

    monkeypatch.setattr(tour.TimeOptimalPlanner, "solve", counting_solve)
    plan = plan_tour(_waypoints(), tmap, PlannerConfig())
    # The 170 deg turn on the 2 m first leg binds; no re-plan was needed.
    assert len(solves) == 1
    assert plan.solve_s == pytest.approx(sum(solves))
    yaws = unwrap_yaws([w.yaw for w in plan.waypoints])
    legs = np.diff(plan.pass_times)
    assert np.all(legs >= 1.5 * np.abs(np.diff(yaws)) / np.radians(60.0) - 1e-6)
    assert plan.yaw.peak_rate() <= np.radians(60.0)
