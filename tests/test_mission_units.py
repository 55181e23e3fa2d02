"""Pure parts of the mission diagram."""

import numpy as np
import pytest

from acdc_drake.mission import reachable_subset
from acdc_drake.scene.traversability import TraversabilityMap
from scipy import ndimage


def _two_rooms_map():
    """Two 2 m boxes of free space separated by a wall with no door."""
    occ = np.ones((50, 22, 22), bool)
    occ[1:21, 1:21, 1:21] = False
    occ[29:49, 1:21, 1:21] = False
    dist = ndimage.distance_transform_edt(~occ).astype(np.float32) * 0.1
    return TraversabilityMap(np.zeros(3), 0.1, occ, dist)


def test_waypoints_cut_off_from_the_rest_are_dropped():
    tmap = _two_rooms_map()
    left = [[1.0, 1.0, 1.0], [1.5, 1.2, 1.0], [0.6, 0.8, 1.1]]
    right = [[3.9, 1.0, 1.0]]
    keep = reachable_subset(np.array(left[:2] + right + left[2:]), tmap, clearance_m=0.3)
    assert keep == [0, 1, 3]
    # One waypoint per side: the tie goes to the first waypoint's side.
    assert reachable_subset(np.array([left[0], right[0]]), tmap, 0.3) == [0]
    # With a clearance no voxel has, nothing is reachable.
    assert reachable_subset(np.array(left), tmap, 5.0) == []


def _planner_waypoints(refined, tmap):
    from pydrake.common.value import AbstractValue

    from acdc_drake.mission import PlannerWaypoints

    system = PlannerWaypoints(tmap, clearance_m=0.2)
    context = system.CreateDefaultContext()
    system.get_input_port(0).FixValue(context, AbstractValue.Make(refined))
    return [d["description"] for d in system.dropped(context)], system.get_output_port(0).Eval(context)


def test_a_waypoint_refined_onto_the_one_before_it_is_dropped_loudly(capsys):
    from acdc_drake.core.errors import AcdcInputError
    from acdc_drake.core.waypoints import RefinedWaypoint

    tmap = _two_rooms_map()
    refined = [
        RefinedWaypoint("the sofa", 1.0, 1.0, 1.0, 0.0),
        RefinedWaypoint("the sofa again", 1.05, 1.02, 1.0, 0.3),  # 0.05 m away: the same shot
        RefinedWaypoint("the window", 1.6, 1.4, 1.1, 1.0),
    ]
    dropped, out = _planner_waypoints(refined, tmap)
    assert [w.description for w in out] == ["the sofa", "the window"]
    assert dropped == ["the sofa again"]
    assert "the sofa again" in capsys.readouterr().err
    # Waypoints far enough apart all stay.
    dropped, out = _planner_waypoints([refined[0], refined[2]], tmap)
    assert len(out) == 2 and dropped == []
    # All in one spot: no tour left, a clear error.
    with pytest.raises(AcdcInputError, match="fewer than two distinct spots"):
        _planner_waypoints(refined[:2], tmap)


def test_a_follow_ups_camera_offsets_move_the_planners_waypoint():
    from acdc_drake.core.waypoints import RefinedWaypoint
    from acdc_drake.director.shots import Shot, Subject
    from acdc_drake.mission import PlannerWaypoints

    tmap = _two_rooms_map()
    refined = [RefinedWaypoint("the sofa", 0.5, 1.0, 1.0, 0.0), RefinedWaypoint("the window", 1.0, 1.0, 1.0, np.pi / 2)]
    shots = [Shot([Subject("living room", "sofa")], "close", raise_m=0.4, approach_m=0.5),
             Shot([Subject("living room")], "establishing")]
    system = PlannerWaypoints(tmap, 0.2, director_shots_port=True)
    context = system.CreateDefaultContext()
    system.GetInputPort("refined_waypoints").FixValue(context, refined)
    system.GetInputPort("director_shots").FixValue(context, shots)
    out = system.GetOutputPort("waypoints").Eval(context)
    assert np.allclose(out[0].position, [1.0, 1.0, 1.4]) and out[0].yaw == 0.0  # 0.5 m along its view, 0.4 m up
    assert np.allclose(out[1].position, [1.0, 1.0, 1.0])
