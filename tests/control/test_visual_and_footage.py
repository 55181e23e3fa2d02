"""Shipped quadrotor model, Meshcat replay export and onboard footage."""

import numpy as np
import pytest

from acdc_drake.control.controller import ControllerLog
from acdc_drake.control.dynamics import hover_state
from acdc_drake.control.flight import FlightResult
from acdc_drake.control.reference import ReferencePath, circle
from acdc_drake.control.visual import SHIPPED_URDF, quadrotor_urdf
from acdc_drake.core.vehicle import load_vehicle


def _logged_flight(seconds=1.0):
    """A flight log without simulating: the vehicle moves along a circle arc
    with a constant yaw rate (enough for replay and rendering)."""
    vehicle = load_vehicle("indoor_quad")
    named = circle(radius=0.5, center=(0.0, 0.0, 1.2))
    path = ReferencePath(named.position, named.yaw)
    times = np.arange(0.0, seconds + 1e-9, 0.01)
    states = np.array([hover_state(vehicle, path.position(t), 0.8 * t) for t in times])
    return FlightResult("hardware", times, states, vehicle, np.ones(4), path, ControllerLog())


def test_shipped_urdf_is_what_our_generator_writes_and_loads_offline():
    assert SHIPPED_URDF.read_text() == quadrotor_urdf(load_vehicle("indoor_quad"))
    from pydrake.multibody.parsing import Parser
    from pydrake.multibody.plant import MultibodyPlant

    plant = MultibodyPlant(0.0)
    Parser(plant).AddModels(str(SHIPPED_URDF))
    plant.Finalize()
    body = plant.GetBodyByName("base_link")
    assert abs(body.default_mass() - load_vehicle("indoor_quad").mass_kg) < 1e-12


def test_geometry_follows_the_state_port():
    from pydrake.geometry import SceneGraph
    from pydrake.systems.framework import DiagramBuilder
    from pydrake.systems.primitives import ConstantVectorSource

    from acdc_drake.control.visual import add_quadrotor_geometry

    vehicle = load_vehicle("indoor_quad")
    builder = DiagramBuilder()
    scene_graph = builder.AddSystem(SceneGraph())
    x = hover_state(vehicle, (1.0, 2.0, 1.5), yaw=0.5)
    source = builder.AddSystem(ConstantVectorSource(x))
    add_quadrotor_geometry(builder, scene_graph, source.get_output_port())
    diagram = builder.Build()
    context = diagram.CreateDefaultContext()
    query = scene_graph.get_query_output_port().Eval(scene_graph.GetMyContextFromRoot(context))
    inspector = query.inspector()
    names = {inspector.GetName(g) for g in inspector.GetAllGeometryIds()}
    assert sum("rotor_" in n for n in names) == 4 and sum("arm_" in n for n in names) == 4
    some = inspector.GetAllGeometryIds()[0]
    X_WF = query.GetPoseInWorld(inspector.GetFrameId(some))
    np.testing.assert_allclose(X_WF.translation(), [1.0, 2.0, 1.5], atol=1e-12)


def test_meshcat_replay_exports_static_html(tmp_path):
    from acdc_drake.control.visual import record_flight_html

    path = record_flight_html(_logged_flight(0.5), tmp_path / "flight.html")
    text = path.read_text()
    assert len(text) > 10000 and "<html" in text.lower()
    assert "animation" in text.lower()  # the recording is embedded


def _tiny_scene():
    from acdc_drake.scene.model import Light, Material, Room, SceneModel, SceneObject

    objs = [
        SceneObject("room/floor_0/slab", "floor", "room", "box", [6, 6, 0.1], [0, 0, -0.05], material="floor"),
        SceneObject("room/wall_0/a", "wall", "room", "box", [0.1, 6, 2.6], [2.5, 0, 1.3], material="red"),
        SceneObject("room/wall_1/a", "wall", "room", "box", [6, 0.1, 2.6], [0, 2.5, 1.3], material="green"),
    ]
    mats = {"floor": Material("floor", (0.5, 0.4, 0.3, 1)), "red": Material("red", (0.9, 0.1, 0.1, 1)),
            "green": Material("green", (0.1, 0.8, 0.2, 1))}
    return SceneModel("tiny", "test", 0, [Room("room", "living_room", (-3, -3), (3, 3), 2.6)], objs, mats,
                      [Light((0, 0, 2.4))])


def test_onboard_video_is_rendered_at_30_fps(tmp_path):
    pytest.importorskip("imageio_ffmpeg")
    import imageio.v2 as imageio

    from acdc_drake.control.footage import onboard_camera_poses, write_onboard_video
    from acdc_drake.core.camera import CameraIntrinsics

    scene = _tiny_scene()
    flight = _logged_flight(1.0)
    times, poses = onboard_camera_poses(flight, 30.0)
    assert len(times) == 31 and np.allclose(np.diff(times), 1 / 30)
    # Gimbal: level camera whose optical axis follows the body yaw (0.8 rad/s).
    axis = poses[15].rotation().matrix()[:, 2]
    assert abs(axis[2]) < 1e-9 and abs(np.arctan2(axis[1], axis[0]) - 0.8 * times[15]) < 1e-6
    info = write_onboard_video(flight, scene, tmp_path / "onboard.mp4", 30.0, CameraIntrinsics(160, 120, 90.0))
    frames = imageio.mimread(info["path"], memtest=False)
    assert len(frames) == info["frames"] == 31
    assert frames[0].shape == (120, 160, 3)
    assert frames[0].std() > 5  # not blank
    assert np.abs(frames[0].astype(float) - frames[-1].astype(float)).mean() > 1  # the view moved
    from pathlib import Path

    assert Path(info["contact_sheet"]).stat().st_size > 5000


def test_footage_rendered_in_a_second_process_matches_the_in_process_render(tmp_path):
    pytest.importorskip("imageio_ffmpeg")
    import imageio.v2 as imageio

    from acdc_drake.control.footage import FootageRenderProcess, onboard_camera_poses
    from acdc_drake.core.camera import CameraIntrinsics
    from acdc_drake.reconstruction.system import SceneHandle
    from acdc_drake.scene.renderer import SceneRenderer

    scene, intrinsics = _tiny_scene(), CameraIntrinsics(160, 120, 90.0)
    _, poses = onboard_camera_poses(_logged_flight(0.5), 30.0)
    writer = FootageRenderProcess(tmp_path / "footage.mp4", 30.0)
    for X in poses:
        writer.append_pose(SceneHandle("ground_truth", scene), intrinsics, X)
    writer.close()
    frames = imageio.mimread(tmp_path / "footage.mp4", memtest=False)
    assert len(frames) == writer.frames == len(poses) == 16
    here = SceneRenderer(scene, intrinsics)
    for k in (0, 15):  # the same views, up to the video codec's loss
        assert np.abs(frames[k].astype(float) - here.render_color(poses[k]).astype(float)).mean() < 6

    # A worker that cannot render is reported, not hung on.
    broken = FootageRenderProcess(tmp_path / "broken.mp4", 30.0)
    broken.append_pose(SceneHandle("ground_truth", None), intrinsics, poses[0])
    with pytest.raises(RuntimeError, match="footage: .*simulated scene"):
        broken.close()
    # Aborting stops the worker at once.
    stopped = FootageRenderProcess(tmp_path / "stopped.mp4", 30.0)
    stopped.append_pose(SceneHandle("ground_truth", scene), intrinsics, poses[0])
    stopped.abort()
    assert not stopped._process.is_alive()
