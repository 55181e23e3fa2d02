"""Renderer, traversability map and Meshcat view on a small hand-made room."""

import math

import numpy as np
import pytest

from acdc_drake.core.camera import CameraIntrinsics, camera_pose, pose_from_transform
from acdc_drake.core.errors import AcdcInputError
from acdc_drake.scene.model import Light, Material, Room, SceneModel, SceneObject
from acdc_drake.scene.traversability import compute_traversability, load_or_compute_traversability
from acdc_drake.scene.views import check_free_position


def _box_room() -> SceneModel:
    """A 6 x 4 m room, 2.6 m high, with a table at x = 1.5 and a red box
    against the +x wall."""
    objs = [
        SceneObject("room/floor_0/slab", "floor", "room", "box", [6.4, 4.4, 0.1], [0, 0, -0.05], material="floor"),
        SceneObject("room/ceiling_0/slab", "ceiling", "room", "box", [6.4, 4.4, 0.1], [0, 0, 2.65], material="white"),
        SceneObject("room/wall_0/a", "wall", "room", "box", [0.1, 4.4, 2.6], [3.15, 0, 1.3], material="white"),
        SceneObject("room/wall_1/a", "wall", "room", "box", [0.1, 4.4, 2.6], [-3.15, 0, 1.3], material="white"),
        SceneObject("room/wall_2/a", "wall", "room", "box", [6.4, 0.1, 2.6], [0, 2.15, 1.3], material="white"),
        SceneObject("room/wall_3/a", "wall", "room", "box", [6.4, 0.1, 2.6], [0, -2.15, 1.3], material="white"),
        SceneObject("room/table_0/top", "table", "room", "box", [1.0, 1.0, 0.05], [1.5, 0, 0.75], material="wood"),
        SceneObject("room/table_0/leg", "table", "room", "cylinder", [0.1, 0.1, 0.72], [1.5, 0, 0.36], material="wood"),
        SceneObject("room/cabinet_0/body", "cabinet", "room", "box", [0.4, 1.0, 1.2], [2.8, 1.2, 0.6], material="red"),
        SceneObject("room/lamp_0/shade", "lamp", "room", "sphere", [0.3, 0.3, 0.3], [-2.0, 1.5, 1.8], material="wood"),
    ]
    mats = {
        "floor": Material("floor", (0.55, 0.4, 0.25, 1)),
        "white": Material("white", (0.9, 0.9, 0.88, 1)),
        "wood": Material("wood", (0.45, 0.3, 0.15, 1)),
        "red": Material("red", (0.85, 0.1, 0.1, 1)),
    }
    return SceneModel("boxroom", "test", 0, [Room("room", "living_room", (-3.1, -2.1), (3.1, 2.1), 2.6)], objs, mats,
                      [Light((0, 0, 2.5), 1.0)])


@pytest.fixture(scope="module")
def scene():
    return _box_room()


@pytest.fixture(scope="module")
def renderer(scene):
    from acdc_drake.scene.renderer import SceneRenderer

    return SceneRenderer(scene, CameraIntrinsics(320, 240, 90.0))


def test_camera_pose_round_trip():
    for yaw, pitch, roll in [(0, 0, 0), (1.0, -0.2, 0.1), (-2.9, 0.4, -0.3)]:
        X = camera_pose(1, 2, 3, yaw, pitch, roll)
        x, y, z, yw, pt, rl = pose_from_transform(X)
        assert np.allclose([x, y, z, yw, pt, rl], [1, 2, 3, yaw, pitch, roll], atol=1e-9)
    # yaw = 0 looks along +x, image right is -y, image down is -z.
    R = camera_pose(0, 0, 0, 0).rotation().matrix()
    assert np.allclose(R[:, 2], [1, 0, 0]) and np.allclose(R[:, 0], [0, -1, 0]) and np.allclose(R[:, 1], [0, 0, -1])


def test_color_depth_label_agree_with_geometry(scene, renderer):
    # Looking along +x from x = -1 at 1.0 m height: the +x wall is 4.1 m away
    # at the image centre, above the table.
    X = camera_pose(-1.0, 0.0, 1.3, 0.0)
    color = renderer.render_color(X)
    depth = renderer.render_depth(X)
    label = renderer.render_label(X)
    assert color.shape == (240, 320, 3) and color.dtype == np.uint8
    assert color.std() > 10, "image is blank"
    assert depth[120, 160] == pytest.approx(4.1, abs=0.03)
    centre = renderer.instances[label[120, 160]]
    assert centre == "room/wall_0"
    classes = renderer.visible_classes(label, 0.001)
    assert {"table", "wall", "floor", "cabinet"} <= set(classes)
    # The red cabinet renders red where it is labelled.
    cab = renderer.instances.index("room/cabinet_0")
    px = color[label == cab].astype(float)
    assert len(px) > 50 and px[:, 0].mean() > 1.8 * px[:, 1].mean()


def test_depth_is_distance_along_optical_axis(renderer):
    X = camera_pose(0.0, 0.0, 1.3, math.pi / 2)  # facing the +y wall at 2.1 m
    depth = renderer.render_depth(X)
    assert np.nanmedian(depth[100:140, 140:180]) == pytest.approx(2.1, abs=0.03)


def test_traversability_marks_furniture_and_keeps_room_free(scene, tmp_path, monkeypatch):
    tmap = compute_traversability(scene, 0.1)
    assert not tmap.is_free([[1.5, 0.0, 0.74]])[0], "table top must be occupied"
    assert not tmap.is_free([[2.8, 1.2, 0.5]])[0], "cabinet must be occupied"
    assert tmap.is_free([[-1.0, -1.0, 1.3]])[0], "open room must be free"
    assert not tmap.is_free([[5.0, 0.0, 1.3]])[0], "outside the building is not free"
    # Distance transform: 1.3 m above the floor the ceiling is 1.3 m away.
    assert tmap.clearance([[-1.0, 0.0, 1.3]])[0] == pytest.approx(1.3, abs=0.12)
    monkeypatch.setenv("ACDC_CACHE_DIR", str(tmp_path))
    a = load_or_compute_traversability(scene, 0.1)
    b = load_or_compute_traversability(scene, 0.1)  # from the cache
    assert np.array_equal(a.occupied, b.occupied) and np.allclose(a.distance_m, b.distance_m)


def test_free_position_check(scene):
    tmap = compute_traversability(scene, 0.1)
    check_free_position(scene, tmap, (-1.0, 0.0, 1.3))
    with pytest.raises(AcdcInputError, match="inside obstacle 'room/cabinet_0/body'"):
        check_free_position(scene, tmap, (2.8, 1.2, 0.6))
    with pytest.raises(AcdcInputError, match="outside the flyable space"):
        check_free_position(scene, tmap, (8.0, 0.0, 1.3))


def test_meshcat_view_and_static_html(scene, tmp_path):
    from acdc_drake.scene.meshcat_view import (
        draw_camera_frustum, publish_scene, publish_traversability, start_meshcat, write_static_html)

    meshcat = start_meshcat()
    publish_scene(meshcat, scene)
    publish_traversability(meshcat, compute_traversability(scene, 0.2))
    draw_camera_frustum(meshcat, "/cameras/test", camera_pose(0, 0, 1.3, 0.0))
    assert meshcat.HasPath("/scene/wood") and meshcat.HasPath("/traversability/occupied_border")
    html = write_static_html(meshcat, tmp_path / "scene.html").read_text()
    assert "<html" in html.lower() and len(html) > 10000
    assert meshcat.web_url().startswith("http://localhost")
