"""The footage cuts while the camera is inside a room the person excluded,
the cuts are merged into intervals, and the metrics judge the footage as
delivered."""

import numpy as np
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantValueSource, ConstantVectorSource
from pydrake.common.value import AbstractValue

from acdc_drake.control.footage import FootageRenderProcess, cut_intervals
from acdc_drake.director.environment import EnvironmentDescription, SeenRoom
from acdc_drake.director.system import ExcludedRooms
from acdc_drake.mission import OnboardCamera


def _two_rooms():
    """A 4 m x 2 m map: x < 2 m is place 1 (the kitchen), beyond place 2 (the hall)."""
    labels = np.zeros((40, 20), int)
    labels[:20] = 1
    labels[20:] = 2
    rooms = [SeenRoom("kitchen", "kitchen", [0], []), SeenRoom("hall", "corridor", [1], [])]
    env = EnvironmentDescription(rooms, ["kitchen", "hall"], place_labels=labels,
                                 place_rooms={1: "kitchen", 2: "hall"}, grid_origin=np.zeros(3), grid_resolution=0.1)
    return env


def test_rooms_at_and_excluded_rooms():
    env = _two_rooms()
    assert env.rooms_at([[0.5, 1.0, 1.2], [3.0, 1.0, 1.2], [9.0, 9.0, 1.0]]) == ["kitchen", "hall", ""]
    region = ExcludedRooms(env, ["kitchen"], margin_m=0.5)
    assert region.rooms == ["kitchen"]
    # Inside, within the margin of its doorway side (x = 2 m), and beyond it.
    assert region.inside([[0.5, 1.0, 1.2], [2.3, 1.0, 1.2], [2.8, 1.0, 1.2]]).tolist() == [True, True, False]
    assert ExcludedRooms(env, ["kitchen"], margin_m=0.0).inside([[2.3, 1.0, 1.2]]).tolist() == [False]
    # Excluded by kind, and nothing excluded.
    assert ExcludedRooms(env, ["corridor"]).inside([[3.0, 1.0, 1.2]]).tolist() == [True]
    assert not ExcludedRooms(env, []).inside([[0.5, 1.0, 1.2]]).any()
    assert not ExcludedRooms(EnvironmentDescription(env.rooms, env.frame_room), ["kitchen"]).inside([[0.5, 1, 1]]).any()
    # Without a map, no room is known: nothing is cut.
    bare = EnvironmentDescription(env.rooms, env.frame_room)
    assert bare.rooms_at([[0.5, 1.0, 1.2]]) == [""]


def test_cut_intervals_merge_consecutive_frames():
    assert cut_intervals([], 10.0) == []
    assert cut_intervals([1.0, 1.1, 1.2, 2.0], 10.0) == [[1.0, 1.3], [2.0, 2.1]]


class _Writer:
    def __init__(self):
        self.frames, self.cut_times = [], []

    def append_pose(self, scene_handle, intrinsics, X_WC):
        self.frames.append(X_WC.translation().copy())

    def cut(self, t):
        self.cut_times.append(t)


def _film(x_position, region):
    builder = DiagramBuilder()
    writer = _Writer()
    camera = builder.AddSystem(OnboardCamera(writer, 10.0, intrinsics=None))
    state = np.zeros(17)
    state[:3] = [x_position, 1.0, 1.2]
    state[3] = 1.0  # level, facing +x
    builder.Connect(builder.AddSystem(ConstantVectorSource(state)).get_output_port(), camera.GetInputPort("state"))
    builder.Connect(builder.AddSystem(ConstantVectorSource([0.0])).get_output_port(),
                    camera.GetInputPort("camera_pitch"))
    builder.Connect(builder.AddSystem(ConstantValueSource(AbstractValue.Make(object()))).get_output_port(),
                    camera.GetInputPort("scene"))
    builder.Connect(builder.AddSystem(ConstantValueSource(AbstractValue.Make(region))).get_output_port(),
                    camera.GetInputPort("cut_region"))
    simulator = Simulator(builder.Build())
    simulator.AdvanceTo(0.45)
    return writer


def test_camera_cuts_inside_an_excluded_room_only():
    region = ExcludedRooms(_two_rooms(), ["kitchen"], margin_m=0.0)
    inside, outside = _film(0.5, region), _film(3.0, region)
    assert len(inside.frames) == 0 and len(inside.cut_times) == 5
    assert len(outside.frames) == 5 and outside.cut_times == []
    # With nothing to cut (None), every frame is filmed.
    assert len(_film(0.5, None).frames) == 5


def test_render_process_records_cuts_without_a_worker(tmp_path):
    writer = FootageRenderProcess(tmp_path / "f.mp4", 10.0)
    for t in (0.0, 0.1, 0.5):
        writer.cut(t)
    assert writer.cut_intervals() == [[0.0, 0.2], [0.5, 0.6]]
    assert writer.frames == 0
