"""The procedural scenes: determinism, programme, clean geometry, flyability."""

from __future__ import annotations

import numpy as np
import pytest
from scipy import ndimage

from acdc_drake.core.errors import AcdcInputError
from acdc_drake.scene import SCENE_KINDS, load_scene
from acdc_drake.scene.generator import generate_scene
from acdc_drake.scene.traversability import compute_traversability

SEEDS = range(21)

REQUIRED_ROOM_TYPES = {
    "cottage": {"entrance", "living_room", "dining_room", "kitchen", "breakfast_nook", "bedroom", "washroom", "hallway"},
    "restaurant": {"entrance", "dining_hall", "bar", "commercial_kitchen", "storage", "restroom"},
    "luxury": {"entrance", "open_living_area", "kitchen", "master_bedroom", "bathroom", "hallway"},
}

# Object classes each room type must contain.
REQUIRED_CLASSES = {
    "entrance": {"door", "ceiling_light"},
    "living_room": {"sofa", "tv", "coffee_table", "window"},
    "dining_room": {"dining_table", "chair"},
    "kitchen": {"fridge", "stove", "sink", "counter"},
    "breakfast_nook": {"dining_table", "chair"},
    "bedroom": {"bed", "wardrobe"},
    "washroom": {"toilet", "sink"},
    "hallway": {"ceiling_light"},
    "dining_hall": {"dining_table", "chair"},
    "bar": {"bar_counter", "bar_stool", "shelf"},
    "commercial_kitchen": {"steel_counter", "stove", "sink", "shelf", "fridge"},
    "storage": {"shelf"},
    "restroom": {"toilet", "sink"},
    "open_living_area": {"fireplace", "sofa", "coffee_table"},
    "master_bedroom": {"bed", "wardrobe"},
    "bathroom": {"bathtub", "toilet", "sink"},
}

STRUCTURE = {"wall", "floor", "ceiling"}
# Flat things that lie under furniture by design.
FLAT = {"rug", "bath_mat"}


def _scenes():
    return [(kind, seed) for kind in SCENE_KINDS for seed in SEEDS]


class _SceneCache(dict):
    """Generates each (kind, seed) once, when a test first asks for it."""

    def __missing__(self, key):
        self[key] = generate_scene(*key)
        return self[key]


@pytest.fixture(scope="module")
def scenes():
    return _SceneCache()


def test_same_seed_same_scene_and_seeds_differ():
    for kind in SCENE_KINDS:
        a, b = generate_scene(kind, 3), generate_scene(kind, 3)
        assert a.content_hash() == b.content_hash()
        assert [o.name for o in a.objects] == [o.name for o in b.objects]
        assert generate_scene(kind, 4).content_hash() != a.content_hash()
    assert load_scene("cottage").content_hash() == generate_scene("cottage", 0).content_hash()


def test_bad_kind_and_seed_are_input_errors():
    with pytest.raises(AcdcInputError, match="castle"):
        generate_scene("castle", 0)
    with pytest.raises(AcdcInputError, match="seed"):
        generate_scene("cottage", -1)


def test_generation_is_fast():
    import time

    for kind in SCENE_KINDS:
        t0 = time.perf_counter()
        generate_scene(kind, 7)
        assert time.perf_counter() - t0 < 1.0


@pytest.mark.parametrize("kind,seed", _scenes())
def test_programme_labels_and_materials(scenes, kind, seed):
    scene = scenes[(kind, seed)]
    types = {r.room_type for r in scene.rooms}
    assert REQUIRED_ROOM_TYPES[kind] <= types
    names = [o.name for o in scene.objects]
    assert len(names) == len(set(names))
    room_names = {r.name for r in scene.rooms}
    by_room: dict[str, set[str]] = {}
    for o in scene.objects:
        assert o.room in room_names
        assert o.name.startswith(o.room + "/") and len(o.name.split("/")) == 3
        assert o.material in scene.materials
        by_room.setdefault(o.room, set()).add(o.object_class)
    for r in scene.rooms:
        assert 2.5 <= r.height <= 3.0
        need = REQUIRED_CLASSES.get(r.room_type, set()) | STRUCTURE
        assert need <= by_room[r.name], (r.name, need - by_room[r.name])
        # A light in the upper part of every room (under its ceiling fixture).
        assert any(r.contains(l.position) and r.height / 2 < l.position[2] < r.height for l in scene.lights), r.name
        assert "ceiling_light" in by_room[r.name]
    # An entrance is furnished as one.
    assert by_room["entrance"] & {"console_table", "bench", "coat_rack", "host_stand"}
    # All parts of one instance share its class.
    classes: dict[str, str] = {}
    for o in scene.objects:
        assert classes.setdefault(o.instance, o.object_class) == o.object_class
    assert 15 <= len(scene.materials) <= 45
    assert scene.style


@pytest.mark.parametrize("kind,seed", _scenes())
def test_no_heavy_interpenetration(scenes, kind, seed):
    """Parts of different pieces may touch but not sink into each other:
    the overlap of their boxes must stay under 2 cm in some axis or under
    5 % of the smaller part's volume."""
    scene = scenes[(kind, seed)]
    objs = [o for o in scene.objects if o.object_class not in STRUCTURE | FLAT]
    lo, hi = map(np.array, zip(*(o.aabb() for o in objs)))
    inst = np.array([o.instance for o in objs])
    vol = np.prod(hi - lo, axis=1)
    for i in range(len(objs)):
        ov = np.minimum(hi[i], hi[i + 1 :]) - np.maximum(lo[i], lo[i + 1 :])
        other = inst[i + 1 :] != inst[i]
        deep = np.all(ov > 0.02, axis=1) & other
        if not np.any(deep):
            continue
        frac = np.prod(np.clip(ov, 0, None), axis=1) / np.minimum(vol[i], vol[i + 1 :])
        bad = np.nonzero(deep & (frac > 0.05))[0]
        assert len(bad) == 0, [(objs[i].name, objs[i + 1 + j].name, round(float(frac[j]), 2)) for j in bad]


# Flying a 0.5 m drone with 0.25 m margin needs 0.35 m clearance at voxel
# centres (0.1 m voxels).
CLEARANCE_M = 0.35


@pytest.mark.parametrize("kind,seed", _scenes())
def test_every_room_reachable_from_the_entrance(scenes, kind, seed):
    scene = scenes[(kind, seed)]
    tmap = compute_traversability(scene, 0.1)
    z = tmap.origin[2] + (np.arange(tmap.shape[2]) + 0.5) * tmap.resolution
    band = (z >= 1.0) & (z <= 1.6)
    free = (tmap.distance_m >= CLEARANCE_M) & band[None, None, :]
    labels, _ = ndimage.label(free, structure=np.ones((3, 3, 3), bool))
    entrance = scene.room("entrance")

    def room_labels(room):
        idx = np.argwhere(free)
        pts = tmap.center_of(idx)
        inside = (
            (pts[:, 0] > room.xy_min[0]) & (pts[:, 0] < room.xy_max[0])
            & (pts[:, 1] > room.xy_min[1]) & (pts[:, 1] < room.xy_max[1])
        )
        i = idx[inside]
        return set(labels[i[:, 0], i[:, 1], i[:, 2]].tolist())

    start = room_labels(entrance)
    assert start, "no flyable space in the entrance"
    # The entrance's free space is one piece.
    assert len(start) == 1
    for room in scene.rooms:
        assert start & room_labels(room), f"{room.name} is not reachable from the entrance with {CLEARANCE_M} m clearance"
    # Every inner door and doorway can be flown through: the middle of its
    # opening, at 1.2-1.5 m, is in the entrance's free space.
    for o in scene.objects:
        if o.object_class in ("door", "doorway") and o.name.endswith("/head"):
            p = o.p_WO.copy()
            ok = False
            for z in (1.2, 1.3, 1.4, 1.5):
                p[2] = z
                i = tmap.index_of(p[None])[0]
                ok |= bool(free[tuple(i)]) and labels[tuple(i)] in start
            outside = scene.room_at(o.p_WO + 0.3 * o.R_WO[:, 1]) is None or scene.room_at(o.p_WO - 0.3 * o.R_WO[:, 1]) is None
            assert ok or outside, f"cannot fly through {o.instance}"


def test_doorways_wide_and_high_enough(scenes):
    """Every cased opening leaves at least 1.0 m x 2.1 m clear."""
    for kind in SCENE_KINDS:
        scene = scenes[(kind, 0)]
        for o in scene.objects:
            if o.object_class in ("door", "doorway") and o.name.endswith("/head"):
                lo, hi = o.aabb()
                assert lo[2] >= 2.1 - 1e-6, o.name
                assert max(hi[0] - lo[0], hi[1] - lo[1]) >= 1.0 + 2 * 0.06 - 1e-6, o.name


def test_training_and_held_out_seeds_all_generate():
    """Later stages train on many seeds and evaluate on seeds >= 1000: every
    one must produce a complete scene (programme checked, geometry spot-checked
    above)."""
    from acdc_drake.scene import HELD_OUT_SEED_START

    for kind in SCENE_KINDS:
        for seed in list(range(21, 61)) + list(range(HELD_OUT_SEED_START, HELD_OUT_SEED_START + 10)):
            scene = generate_scene(kind, seed)
            assert REQUIRED_ROOM_TYPES[kind] <= {r.room_type for r in scene.rooms}, (kind, seed)
