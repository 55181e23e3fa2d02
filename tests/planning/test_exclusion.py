"""Transitions keep an excluded room out of the camera: judged by rendering
the planned camera path against the scene, not by the map the planner used."""

import numpy as np
import pytest

from acdc_drake.control.footage_metrics import planned_camera_poses
from acdc_drake.core.camera import CameraIntrinsics
from acdc_drake.core.waypoints import Waypoint
from acdc_drake.planning.config import PlannerConfig
from acdc_drake.planning.exclusion import heading_out_of_view, seen_at
from acdc_drake.planning.shots import ShotPlan
from acdc_drake.planning.tour import plan_tour

# Room b (x in [4, 8]) seen through the doorway at x = 4, y in [0.95, 2.05].
ROOM_B = np.array([[x, y, z] for x in (4.5, 5.5, 6.5, 7.5) for y in (0.5, 1.5, 2.5) for z in (0.5, 1.4)])


def _tour():
    # From the south-west corner facing south-east to a shot in the north of
    # room a facing north-east: the plain heading spline turns through east,
    # towards the doorway, on the way.
    shot = ShotPlan("establishing", "normal", 0.5)
    return [Waypoint([1.0, 0.5, 1.4], np.radians(-60.0), "start"),
            Waypoint([3.0, 2.6, 1.4], np.radians(60.0), "north wall", shot=shot)]


def _frames_seeing(plan, scene, points, transit_end_s):
    from acdc_drake.scene.renderer import SceneRenderer

    intr = CameraIntrinsics(160, 120, 90.0)
    renderer = SceneRenderer(scene, intr)
    times, poses = planned_camera_poses(plan, 10.0)
    seeing = []
    for t, X_WC in zip(times, poses):
        if t > transit_end_s:
            break
        depth = renderer.render_depth(X_WC)
        p_C = (points - X_WC.translation()) @ X_WC.rotation().matrix()
        z = p_C[:, 2]
        with np.errstate(divide="ignore", invalid="ignore"):
            u = np.round(intr.focal_px * p_C[:, 0] / z + (intr.width - 1) / 2).astype(int)
            v = np.round(intr.focal_px * p_C[:, 1] / z + (intr.height - 1) / 2).astype(int)
        inside = (z > 0) & (u >= 0) & (u < intr.width) & (v >= 0) & (v < intr.height)
        shown = [depth[v[i], u[i]] >= z[i] - 0.1 for i in np.flatnonzero(inside)]
        if any(shown):
            seeing.append(round(float(t), 2))
    return seeing


def test_transitions_turn_the_camera_away_from_an_excluded_room(scene, tmap):
    plain = plan_tour(_tour(), tmap, PlannerConfig())
    t_shot = float(plain.pass_times[1])
    assert _frames_seeing(plain, scene, ROOM_B, t_shot), "the plain heading should film room b (test premise)"

    kept = plan_tour(_tour(), tmap, PlannerConfig(), keep_out_of_view=ROOM_B)
    assert "turned away from the excluded places" in kept.status
    assert _frames_seeing(kept, scene, ROOM_B, float(kept.pass_times[1])) == []
    # The shot keeps its heading, and the flight its limits.
    shot_yaw = kept.yaw.evaluate(np.array([kept.pass_times[1]]))[0]
    assert np.cos(shot_yaw - np.radians(60.0)) == pytest.approx(1.0, abs=1e-9)
    assert kept.samples(1000.0)["violation_ratio"] == 0


def test_the_nearest_heading_that_sees_nothing_excluded():
    bearings = np.radians([10.0, -10.0])
    assert seen_at(bearings, 0.0, 90.0) == 2
    # The field of view (90 deg) and its margin must clear both bearings.
    away = heading_out_of_view(bearings, np.radians(20.0), 90.0)
    assert seen_at(bearings, away, 90.0) == 0
    assert np.degrees(away) == pytest.approx(10.0 + 45.0 + 6.0, abs=3.0)
