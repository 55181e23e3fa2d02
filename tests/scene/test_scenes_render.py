"""The three embedded scenes render as what they are, and their maps are right."""

import math

import numpy as np
import pytest

from acdc_drake.core.camera import CameraIntrinsics, camera_pose
from acdc_drake.scene import SCENE_KINDS, load_scene
from acdc_drake.scene.traversability import load_or_compute_traversability

# Classes that must be visible from inside each room type.
EXPECTED = {
    "dining_room": {"dining_table", "chair"},
    "breakfast_nook": {"dining_table", "chair"},
    "kitchen": {"fridge", "stove", "sink"},
    "bedroom": {"bed"},
    "master_bedroom": {"bed"},
    "washroom": {"toilet", "sink"},
    "restroom": {"toilet", "sink"},
    "bathroom": {"bathtub", "toilet", "sink"},
    "living_room": {"sofa", "tv"},
    "open_living_area": {"fireplace", "sofa"},
    "dining_hall": {"dining_table", "chair"},
    "bar": {"bar_counter"},
    "commercial_kitchen": {"steel_counter", "stove", "sink", "shelf"},
    "storage": {"shelf"},
}


def _most_open_point(room, tmap, height=1.4):
    k = int((height - tmap.origin[2]) / tmap.resolution)
    idx = np.argwhere(tmap.free[:, :, k])
    pts = tmap.center_of(np.column_stack([idx, np.full(len(idx), k)]))
    inside = np.array([room.contains(p, margin=-0.1) for p in pts])
    pts, idx = pts[inside], idx[inside]
    d = tmap.distance_m[idx[:, 0], idx[:, 1], k]
    return pts[int(np.argmax(d))], float(d.max())


@pytest.fixture(scope="module", params=SCENE_KINDS)
def scene_and_renderer(request):
    from acdc_drake.scene.renderer import SceneRenderer

    scene = load_scene(request.param)
    tmap = load_or_compute_traversability(scene)
    return scene, tmap, SceneRenderer(scene, CameraIntrinsics(200, 150, 90.0))


def test_each_room_shows_its_objects(scene_and_renderer):
    scene, tmap, renderer = scene_and_renderer
    for room in scene.rooms:
        p, clearance = _most_open_point(room, tmap)
        assert clearance >= 0.3, f"{scene.name}/{room.name} has no flyable spot"
        seen = {}
        for yaw in np.linspace(0, 2 * math.pi, 8, endpoint=False):
            X = camera_pose(*p, yaw, pitch=math.radians(-15))
            label = renderer.render_label(X)
            ids, counts = np.unique(label[label >= 0], return_counts=True)
            for i, c in zip(ids, counts):
                # Count only objects of this room (doors show the next one).
                if renderer.instance_room(i) == room.name:
                    cls = renderer.instance_class(i)
                    seen[cls] = seen.get(cls, 0) + c
        missing = EXPECTED.get(room.room_type, set()) - set(seen)
        assert not missing, f"{scene.name}/{room.name} ({room.room_type}): {missing} not visible; saw {sorted(seen)}"


def test_overview_images_are_not_blank(scene_and_renderer):
    from acdc_drake.scene.views import room_overview_pose

    scene, tmap, renderer = scene_and_renderer
    for room in scene.rooms:
        X = room_overview_pose(room, tmap)
        color = renderer.render_color(X)
        depth = renderer.render_depth(X)
        assert color.std() > 15, f"{scene.name}/{room.name}: overview is nearly uniform"
        assert 0.05 < color.mean() < 250
        # Inside a closed building every pixel hits something.
        assert np.isfinite(depth).mean() > 0.99 and np.nanmax(depth[np.isfinite(depth)]) < 30


def test_map_marks_furniture_occupied_and_rooms_free(scene_and_renderer):
    scene, tmap, _ = scene_and_renderer
    furniture = [o for o in scene.obstacles() if o.object_class not in ("wall", "floor", "ceiling", "doorway")]
    # The centre of every sizeable piece of furniture is occupied.
    big = [o for o in furniture if o.shape == "box" and np.min(o.size) >= 0.15]
    assert len(big) > 20
    occupied = ~tmap.is_free(np.array([o.p_WO for o in big]))
    assert occupied.all(), [o.name for o, occ in zip(big, occupied) if not occ]
    # Every room (corridors and hallways included) has free space at 1.4 m.
    for room in scene.rooms:
        _, clearance = _most_open_point(room, tmap)
        assert clearance >= 0.3, room.name
