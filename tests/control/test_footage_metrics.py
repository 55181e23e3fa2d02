"""Footage metrics on a hand-built flight through the two-room test scene
whose answers are known by construction."""

import math

import numpy as np
import pytest

from acdc_drake.control.footage_metrics import ShotTruth, TruthSubject, footage_metrics, render_frames, time_intervals
from acdc_drake.core.camera import CameraIntrinsics, camera_pose

from ..planning.conftest import two_room_scene

TABLE = np.array([1.2, 2.2, 0.375])  # the table of room a (1.0 x 0.8 x 0.75 m)
DT = 0.1


def _look_at(p, target):
    d = np.asarray(target, float) - np.asarray(p, float)
    return camera_pose(*p, math.atan2(d[1], d[0]), math.atan2(d[2], np.linalg.norm(d[:2])))


@pytest.fixture(scope="module")
def frames():
    from acdc_drake.scene.renderer import SceneRenderer

    scene = two_room_scene()
    renderer = SceneRenderer(scene, CameraIntrinsics(160, 120, 90.0))
    at_table = [2.6, 1.5, 1.2]
    poses = (
        [_look_at(at_table, TABLE)] * 10  # 0.0-0.9 s: the table fills the middle of the view
        + [camera_pose(*at_table, 0.0)] * 10  # 1.0-1.9 s: facing the doorway, the table behind
        + [camera_pose(6.0, 1.5, 1.2, 0.0)] * 10  # 2.0-2.9 s: room b, its east wall 2 m away
        + [camera_pose(7.7, 1.5, 1.2, 0.0)] * 5  # 3.0-3.4 s: 0.3 m from that wall: blocked
    )
    times = np.arange(len(poses)) * DT
    return render_frames(renderer, scene, times, poses, DT)


def _shots():
    table = TruthSubject("a", "table", TABLE)
    room_b = TruthSubject("b")
    return [ShotTruth(0.0, 1.95, table, "orbit"), ShotTruth(2.0, 3.45, room_b, "establishing")]


def test_metrics_of_a_hand_built_flight(frames):
    m = footage_metrics(frames, _shots(), excluded=[TruthSubject("a", "table")])
    orbit, room = m["shots"]
    assert orbit["frames"] == 20 and room["frames"] == 15
    assert orbit["subject_screen_time"] == pytest.approx(0.5)  # seen in the first 10 of 20 frames
    assert orbit["in_frame_fraction"] == pytest.approx(0.5)  # centred, then behind the camera
    assert room["subject_screen_time"] == pytest.approx(1.0)  # the camera is in room b throughout
    assert m["subject_screen_time"] == pytest.approx(0.75)
    assert m["order_ok"] is True
    assert m["excluded_time_s"] == pytest.approx(1.0)  # the 10 frames that show the table
    assert m["excluded_shown_s"] == [[0.0, pytest.approx(10 * DT)]]
    assert m["blocked_view_time_s"] == pytest.approx(0.5)  # the 5 frames against the wall
    assert m["orbit_in_frame_fraction"] == pytest.approx(0.5)


def test_time_intervals_are_the_runs_of_a_mask():
    times = np.arange(8) * 0.5
    mask = np.array([0, 1, 1, 0, 0, 1, 0, 1], bool)
    assert time_intervals(times, mask, 0.5) == [[0.5, 1.5], [2.5, 3.0], [3.5, 4.0]]
    assert time_intervals(times, np.zeros(8, bool), 0.5) == []


def test_order_is_judged_against_the_planned_order(frames):
    shots = _shots()[::-1]  # planned: room b first, then the table, but the table was filmed first
    assert footage_metrics(frames, shots)["order_ok"] is False


def test_nothing_excluded_and_a_subject_never_seen(frames):
    shots = [ShotTruth(0.0, 3.45, TruthSubject("b", "fridge"), "close")]
    m = footage_metrics(frames, shots)
    assert m["excluded_time_s"] == 0.0
    assert m["shots"][0]["subject_screen_time"] == 0.0
    assert m["order_ok"] is False  # a subject that never appears cannot be in order
