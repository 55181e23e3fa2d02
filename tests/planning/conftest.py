import numpy as np
import pytest

from acdc_drake.scene.model import Material, Room, SceneModel, SceneObject
from acdc_drake.scene.traversability import compute_traversability

REPO = __import__("pathlib").Path(__file__).resolve().parents[2]
TOGT_DIR = REPO / ".." / "shared" / "benchmarks" / "togt"


def _box(name, cls, room, size, center):
    return SceneObject(name=name, object_class=cls, room=room, shape="box", size=np.array(size, float),
                       p_WO=np.array(center, float), material="m")


def two_room_scene(door_open: bool = True) -> SceneModel:
    """Two 4 x 3 m rooms side by side (x in [0, 8]), 2.5 m high, joined by a
    1.1 m doorway in the dividing wall at x = 4, a table in room A."""
    objs = [
        _box("floor", "floor", "", [8.4, 3.4, 0.1], [4.0, 1.5, -0.05]),
        _box("ceiling", "ceiling", "", [8.4, 3.4, 0.1], [4.0, 1.5, 2.55]),
        _box("wall_s", "wall", "", [8.4, 0.1, 2.5], [4.0, -0.05, 1.25]),
        _box("wall_n", "wall", "", [8.4, 0.1, 2.5], [4.0, 3.05, 1.25]),
        _box("wall_w", "wall", "", [0.1, 3.2, 2.5], [-0.05, 1.5, 1.25]),
        _box("wall_e", "wall", "", [0.1, 3.2, 2.5], [8.05, 1.5, 1.25]),
        _box("a/table_0/top", "table", "a", [1.0, 0.8, 0.75], [1.2, 2.2, 0.375]),
    ]
    if door_open:
        objs += [_box("wall_mid_s", "wall", "", [0.1, 0.95, 2.5], [4.0, 0.475, 1.25]),
                 _box("wall_mid_n", "wall", "", [0.1, 0.95, 2.5], [4.0, 2.525, 1.25])]
    else:
        objs += [_box("wall_mid", "wall", "", [0.1, 3.0, 2.5], [4.0, 1.5, 1.25])]
    rooms = [Room("a", "living_room", (0.0, 0.0), (4.0, 3.0), 2.5), Room("b", "kitchen", (4.0, 0.0), (8.0, 3.0), 2.5)]
    return SceneModel("two_rooms", "test", 0, rooms, objs, {"m": Material("m")})


@pytest.fixture(scope="session")
def scene():
    return two_room_scene()


@pytest.fixture(scope="session")
def tmap(scene):
    return compute_traversability(scene, 0.1)


@pytest.fixture
def togt_dir():
    if not TOGT_DIR.exists():
        pytest.skip(f"TOGT benchmark files not found at {TOGT_DIR} (../shared is absent)")
    return TOGT_DIR
