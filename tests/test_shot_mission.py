"""The mission's hand-over to the shot planner: the asked flight length
and each refined waypoint's shot."""

import pytest

from acdc_drake.planning.config import PlannerConfig


def test_asked_length_becomes_the_total_duration():
    pytest.importorskip("acdc_drake.director.parsing", reason="the director's prompt parser is not installed")
    from acdc_drake.mission import planning_with_asked_length

    assert planning_with_asked_length(PlannerConfig(), "show the kitchen in 30 seconds").total_duration_s == 30.0
    assert planning_with_asked_length(PlannerConfig(), "show the kitchen").total_duration_s == 0.0
    # A length set in the scenario wins over the prompt's.
    assert planning_with_asked_length(PlannerConfig(total_duration_s=45.0), "in 30 seconds").total_duration_s == 45.0


def test_refined_waypoint_shot():
    from acdc_drake.core.waypoints import InitialWaypoint
    from acdc_drake.planning.shots import shot_from_refined

    wp = InitialWaypoint("a close view of the sofa", 1.0, 2.0, 1.4, 0.3)
    assert shot_from_refined(wp) is None  # no shot type: a plain waypoint
    wp.shot_type = "orbit"
    shot = shot_from_refined(wp)
    assert (shot.shot_type, shot.pace, shot.hold_s) == ("orbit", "normal", 1.5)
    wp.pace, wp.hold_s = "slow", 4.0
    shot = shot_from_refined(wp)
    assert (shot.pace, shot.hold_s) == ("slow", 4.0)


def test_planner_waypoints_carry_the_directors_shots():
    from types import SimpleNamespace

    from acdc_drake.core.waypoints import InitialWaypoint
    from acdc_drake.mission import PlannerWaypoints

    refined = [InitialWaypoint("a wide view of the kitchen", 1.0, 1.0, 1.4, 0.0),
               InitialWaypoint("a close view of the sofa", 3.0, 1.0, 1.4, 1.0)]
    system = PlannerWaypoints()
    system.shot_source = lambda: [None, SimpleNamespace(shot_type="orbit", pace="slow", hold_s=2.0)]
    ctx = system.CreateDefaultContext()
    system.get_input_port().FixValue(ctx, refined)
    wps = system.get_output_port().Eval(ctx)
    assert wps[0].shot is None
    assert (wps[1].shot.shot_type, wps[1].shot.pace, wps[1].shot.hold_s) == ("orbit", "slow", 2.0)
    system.shot_source = lambda: [None]  # not one per waypoint: ignored
    ctx = system.CreateDefaultContext()
    system.get_input_port().FixValue(ctx, refined)
    assert all(w.shot is None for w in system.get_output_port().Eval(ctx))
