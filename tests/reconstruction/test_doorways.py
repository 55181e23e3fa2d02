"""Doorways in the fused map: a synthetic two-room scan through a 0.85 m
door, fused from poses with reconstruction-like error, keeps the door open
at the planner's clearance; the same rooms with the door closed stay apart;
the front end's connectivity check names a visited room the planner cannot
reach."""

import math

import numpy as np
import pytest

from acdc_drake.core.camera import CameraIntrinsics, camera_pose
from acdc_drake.mission import reachable_subset
from acdc_drake.reconstruction.config import MapConfig, OdometryConfig, ScanConfig
from acdc_drake.reconstruction.doorways import Doorway, band_free_width, passable, scene_doorways, walked_through
from acdc_drake.reconstruction.mapping import fuse_traversability
from acdc_drake.reconstruction.odometry import simulate_odometry
from acdc_drake.reconstruction.scan import render_lidar_sweeps, render_scan
from acdc_drake.reconstruction.sequence import LidarSweeps, ScanSequence
from acdc_drake.scene.model import Light, Material, Room, SceneModel, SceneObject
from acdc_drake.scene.traversability import compute_traversability

DOOR_WIDTH = 0.85
HEIGHT = 2.5


def _two_rooms(door_width: float, closed: bool) -> SceneModel:
    """Rooms a (x < 0) and b (x > 0), 3 x 4 m each, joined by a door in the
    0.12 m wall at x = 0, centred at y = 0, 2.1 m high."""
    H = HEIGHT
    lo, hi = -door_width / 2, door_width / 2
    objs = [
        SceneObject("a/floor_0/slab", "floor", "a", "box", [3, 4, 0.1], [-1.5, 0, -0.05], material="floor"),
        SceneObject("b/floor_0/slab", "floor", "b", "box", [3, 4, 0.1], [1.5, 0, -0.05], material="floor"),
        SceneObject("a/ceiling_0/slab", "ceiling", "a", "box", [6, 4, 0.1], [0, 0, H + 0.05], material="m"),
        SceneObject("a/wall_0/w", "wall", "a", "box", [0.1, 4.2, H], [-3.05, 0, H / 2], material="m"),
        SceneObject("b/wall_0/e", "wall", "b", "box", [0.1, 4.2, H], [3.05, 0, H / 2], material="m"),
        SceneObject("a/wall_0/s", "wall", "a", "box", [6.2, 0.1, H], [0, -2.05, H / 2], material="m"),
        SceneObject("a/wall_0/n", "wall", "a", "box", [6.2, 0.1, H], [0, 2.05, H / 2], material="m"),
        SceneObject("a/wall_1/s", "wall", "a", "box", [0.12, lo + 2.0, H], [0, (lo - 2.0) / 2, H / 2], material="w"),
        SceneObject("a/wall_1/n", "wall", "a", "box", [0.12, 2.0 - hi, H], [0, (hi + 2.0) / 2, H / 2], material="w"),
        SceneObject("a/wall_1/lintel", "wall", "a", "box", [0.12, door_width, H - 2.1], [0, 0, (H + 2.1) / 2],
                    material="w"),
        SceneObject("a/cabinet_0/body", "cabinet", "a", "box", [0.5, 1.0, 1.0], [-2.5, 1.2, 0.5], material="w"),
        SceneObject("b/table_0/top", "table", "b", "box", [0.8, 0.8, 0.75], [1.8, -1.0, 0.375], material="w"),
    ]
    if closed:
        objs.append(SceneObject("a/door_0/leaf", "door", "a", "box", [0.04, door_width, 2.1], [0, 0, 1.05],
                                material="leaf"))
    materials = {
        "m": Material("m", (0.8, 0.8, 0.75, 1), texture="painted_wall"),
        "floor": Material("floor", (0.8, 0.7, 0.6, 1), texture="wood_planks_oak"),
        "w": Material("w", (0.8, 0.6, 0.5, 1), texture="brick"),
        "leaf": Material("leaf", (0.6, 0.4, 0.3, 1), texture="wood_grain_dark"),
    }
    rooms = [Room("a", "living_room", (-3.0, -2.0), (0.0, 2.0), H), Room("b", "bedroom", (0.0, -2.0), (3.0, 2.0), H)]
    return SceneModel("two_rooms", "test", 0, rooms, objs, materials, [Light((-1.5, 0, 2.3), 1.0),
                                                                      Light((1.5, 0, 2.3), 1.0)])


def _walk(closed: bool) -> np.ndarray:
    """A person turns on the spot in room a, walks through the door (up to
    it, when it is closed, and back from it on the other side) and turns in
    room b."""
    poses = []

    def turn(x, y):
        for a in np.linspace(0, 2 * np.pi, 16, endpoint=False):
            poses.append(camera_pose(x + 0.3 * np.cos(a), y + 0.3 * np.sin(a), 1.5, a, -0.15).GetAsMatrix4())

    turn(-1.6, 0.3)
    if closed:
        for t in np.linspace(0, 1, 8):
            poses.append(camera_pose(-1.6 + t, 0.3 * (1 - t), 1.4, 0.3 * np.sin(6 * t), -0.1).GetAsMatrix4())
    else:
        for t in np.linspace(0, 1, 20):
            y = 0.3 * abs(1 - 2 * t)
            poses.append(camera_pose(-1.6 + 3.2 * t, y, 1.4, 0.5 * np.sin(6 * t), -0.1).GetAsMatrix4())
    turn(1.6, 0.3)
    if closed:
        for t in np.linspace(0, 1, 8):
            poses.append(camera_pose(1.6 - t, 0.3 * (1 - t), 1.4, np.pi + 0.3 * np.sin(6 * t), -0.1).GetAsMatrix4())
    return np.stack(poses)


def _perturbed(T: np.ndarray, sigma_m: float, sigma_deg: float, seed: int = 0) -> np.ndarray:
    """Poses with independent errors per frame, about the size the fused
    trajectories of the simulated scans have (a few centimetres)."""
    from scipy.spatial.transform import Rotation

    rng = np.random.default_rng(seed)
    out = T.copy()
    out[:, :3, 3] += rng.normal(0.0, sigma_m, (len(T), 3))
    R = Rotation.from_rotvec(np.radians(rng.normal(0.0, sigma_deg, (len(T), 3)))).as_matrix()
    out[:, :3, :3] = R @ T[:, :3, :3]
    return out


def _scan(scene: SceneModel, T: np.ndarray, out) -> ScanSequence:
    from acdc_drake.scene.renderer import SceneRenderer

    intr = CameraIntrinsics(320, 240, 90.0)
    names, depth_paths = render_scan(scene, T, out, intr, SceneRenderer(scene, intr))
    frames, offsets, K = render_lidar_sweeps(scene, T, ScanConfig(rate_hz=10.0, lidar_every_s=0.4), out / "lidar")
    return ScanSequence(
        name=scene.name, image_dir=out / "image", image_names=names, K=intr.K(), width=320, height=240,
        rate_hz=10.0, odometry=simulate_odometry(T, 10.0, OdometryConfig()), T_W0=T[0], reference_T_WC=T,
        depth_paths=depth_paths, lidar=LidarSweeps(frames, offsets, K, out / "lidar"),
    )


def _fused(scene, seq, res):
    gt = compute_traversability(scene, res)
    T = _perturbed(seq.reference_T_WC, 0.015, 0.15)
    # Every depth pixel: at half the scenes' voxel size, the scenes' scan
    # (640 x 480, every 4th pixel) samples surfaces about as densely.
    tmap = fuse_traversability(seq, T, MapConfig(voxel_size_m=res, pixel_stride=1), origin=gt.origin, shape=gt.shape)
    return tmap, T


# The planner's A* clearance (planning/tour.py).  At 0.05 m voxels it is
# 0.337 m: a 0.85 m door leaves 0.088 m on each side, about two voxels.
RES = 0.05
CLEARANCE = 0.25 + math.sqrt(3.0) * RES
DOOR = Doorway("a/door_0", np.array([0.0, 0.0]), axis=1, width=DOOR_WIDTH, height=2.1, depth=0.12, rooms=("a", "b"))
ROOM_CENTRES = np.array([[-1.5, 0.0, 1.3], [1.5, 0.0, 1.3]])


@pytest.fixture(scope="module")
def open_door(tmp_path_factory):
    scene = _two_rooms(DOOR_WIDTH, closed=False)
    seq = _scan(scene, _walk(closed=False), tmp_path_factory.mktemp("open_door"))
    tmap, T = _fused(scene, seq, RES)
    return scene, seq, tmap, T


@pytest.fixture(scope="module")
def closed_door(tmp_path_factory):
    scene = _two_rooms(DOOR_WIDTH, closed=True)
    seq = _scan(scene, _walk(closed=True), tmp_path_factory.mktemp("closed_door"))
    tmap, T = _fused(scene, seq, RES)
    return scene, seq, tmap, T


def test_open_door_passes_at_the_planners_clearance(open_door):
    scene, seq, tmap, _ = open_door
    assert walked_through(DOOR, seq.reference_T_WC[:, :3, 3])
    assert passable(tmap, DOOR, CLEARANCE)
    assert reachable_subset(ROOM_CENTRES, tmap, CLEARANCE) == [0, 1]
    assert abs(band_free_width(tmap, DOOR) - DOOR_WIDTH) <= 0.05
    # Carving the doorway open did not open the wall beside it.
    assert not tmap.is_free([[0.0, -0.8, 1.3], [0.0, 0.8, 1.3]]).any()


def test_closed_door_does_not_pass(closed_door):
    scene, seq, tmap, _ = closed_door
    assert not walked_through(DOOR, seq.reference_T_WC[:, :3, 3])
    assert band_free_width(tmap, DOOR) == 0.0
    assert not passable(tmap, DOOR, CLEARANCE)
    assert not passable(tmap, DOOR, RES)  # no free voxels through it at all
    assert len(reachable_subset(ROOM_CENTRES, tmap, CLEARANCE)) == 1


def test_front_end_warns_of_a_visited_room_it_cannot_reach(closed_door, open_door, capsys):
    from acdc_drake.reconstruction.pipeline import ReconstructionResult
    from acdc_drake.reconstruction.system import check_connectivity

    def result(case):
        scene, seq, tmap, T = case
        n = seq.num_frames
        return scene, ReconstructionResult(seq, T, np.ones(n, bool), np.arange(n), tmap)

    scene, closed = result(closed_door)
    room_of = lambda p: getattr(scene.room_at(p), "name", None)  # noqa: E731
    regions = check_connectivity(closed, CLEARANCE, room_of=room_of)
    assert [r.name for r in regions] == ["b"]
    assert closed.stats["connectivity"]["unreachable_visited_rooms"] == ["b"]
    assert regions[0].first_frame > 16  # after the turn in room a, where the scan starts
    err = capsys.readouterr().err
    assert "warning" in err and "cannot reach b " in err and "safety_margin_m" in err
    # Without a scene to name it, the place is named by its position.
    regions = check_connectivity(closed, CLEARANCE)
    assert regions[0].name.startswith("around (1.")
    assert "cannot reach around (1." in capsys.readouterr().err

    scene, opened = result(open_door)
    assert check_connectivity(opened, CLEARANCE, room_of=room_of) == []
    assert opened.stats["connectivity"]["unreachable_visited_rooms"] == []
    assert "warning" not in capsys.readouterr().err


def test_scene_doorways_match_the_ground_truth_map():
    """The cottage's cased doorways, read from the scene's door objects:
    the reference map keeps each at its width (to a voxel) and passable at
    the planner's clearance."""
    from acdc_drake.scene import load_scene
    from acdc_drake.scene.traversability import load_or_compute_traversability

    scene = load_scene("cottage")
    gt = load_or_compute_traversability(scene, 0.1)
    doors = scene_doorways(scene)
    assert len(doors) >= 6
    assert {"washroom", "ensuite_washroom"} <= {r for d in doors for r in d.rooms}
    for d in doors:
        assert 0.95 <= d.width <= 1.5, d
        assert abs(band_free_width(gt, d) - d.width) <= 0.1 + 1e-9, d
        assert passable(gt, d, 0.25 + math.sqrt(3.0) * 0.1), d
