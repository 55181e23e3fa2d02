"""Voxel fusion of rendered depth into a traversability map, on a small
hand-made room: with the true poses the map only calls free what is free,
and the LIDAR-like sweeps fill in what the camera alone misses."""

import numpy as np
import pytest

from acdc_drake.core.camera import CameraIntrinsics, camera_pose
from acdc_drake.reconstruction.config import MapConfig, OdometryConfig, ScanConfig
from acdc_drake.reconstruction.mapping import fuse_traversability, map_iou
from acdc_drake.reconstruction.odometry import simulate_odometry
from acdc_drake.reconstruction.scan import render_lidar_sweeps, render_scan
from acdc_drake.reconstruction.sequence import LidarSweeps, ScanSequence
from acdc_drake.scene.model import Light, Material, Room, SceneModel, SceneObject
from acdc_drake.scene.traversability import compute_traversability


def _room() -> SceneModel:
    objs = [
        SceneObject("r/floor_0/slab", "floor", "r", "box", [5.4, 4.4, 0.1], [0, 0, -0.05], material="m"),
        SceneObject("r/ceiling_0/slab", "ceiling", "r", "box", [5.4, 4.4, 0.1], [0, 0, 2.55], material="m"),
        SceneObject("r/wall_0/a", "wall", "r", "box", [0.1, 4.4, 2.5], [2.65, 0, 1.25], material="m"),
        SceneObject("r/wall_1/a", "wall", "r", "box", [0.1, 4.4, 2.5], [-2.65, 0, 1.25], material="m"),
        SceneObject("r/wall_2/a", "wall", "r", "box", [5.4, 0.1, 2.5], [0, 2.15, 1.25], material="m"),
        SceneObject("r/wall_3/a", "wall", "r", "box", [5.4, 0.1, 2.5], [0, -2.15, 1.25], material="m"),
        SceneObject("r/cabinet_0/body", "cabinet", "r", "box", [0.6, 1.0, 1.2], [1.8, 1.2, 0.6], material="m"),
        SceneObject("r/table_0/top", "table", "r", "box", [1.0, 1.0, 0.06], [-1.2, -0.8, 0.75], material="m"),
    ]
    return SceneModel("fusionroom", "test", 0, [Room("r", "living_room", (-2.6, -2.1), (2.6, 2.1), 2.5)], objs,
                      {"m": Material("m", (0.7, 0.7, 0.7, 1))}, [Light((0, 0, 2.3), 1.0)])


@pytest.fixture(scope="module")
def setup(tmp_path_factory):
    from acdc_drake.scene.renderer import SceneRenderer

    scene = _room()
    gt = compute_traversability(scene, 0.1)
    intr = CameraIntrinsics(160, 120, 90.0)
    # Turn on the spot in the middle of the room, looking slightly down.
    T = np.stack([camera_pose(0.2, 0.1, 1.5, a, -0.2).GetAsMatrix4() for a in np.linspace(0, 2 * np.pi, 24)])
    out = tmp_path_factory.mktemp("fusion")
    names, depth_paths = render_scan(scene, T, out, intr, SceneRenderer(scene, intr))
    cfg = ScanConfig(rate_hz=10.0, lidar_every_s=0.6)
    frames, offsets, K = render_lidar_sweeps(scene, T, cfg, out / "lidar")
    seq = ScanSequence(
        name="fusionroom", image_dir=out / "image", image_names=names, K=intr.K(), width=160, height=120,
        rate_hz=10.0, odometry=simulate_odometry(T, 10.0, OdometryConfig()), T_W0=T[0], reference_T_WC=T,
        depth_paths=depth_paths, lidar=LidarSweeps(frames, offsets, K, out / "lidar"),
    )
    return scene, gt, seq


def test_fused_free_space_is_truly_free(setup):
    scene, gt, seq = setup
    cfg = MapConfig(pixel_stride=2, frame_stride=1, use_lidar=False)
    tmap = fuse_traversability(seq, seq.reference_T_WC, cfg, origin=gt.origin, shape=gt.shape)
    free = tmap.free
    assert free.sum() > 2000
    # Every free voxel centre is at least (about) half a voxel from every
    # obstacle: the reference rasteriser's own criterion.
    clearance = scene.signed_distance(tmap.center_of(np.argwhere(free)))
    assert np.mean(clearance > 0.049) > 0.995, np.mean(clearance > 0.049)
    # Obstacle surfaces were seen: the cabinet's voxels are occupied.
    assert not tmap.is_free([[1.8, 1.2, 0.6]])[0]


def test_lidar_sweeps_fill_in_the_map(setup):
    scene, gt, seq = setup
    cam_only = fuse_traversability(seq, seq.reference_T_WC, MapConfig(pixel_stride=2, use_lidar=False),
                                   origin=gt.origin, shape=gt.shape)
    with_lidar = fuse_traversability(seq, seq.reference_T_WC, MapConfig(pixel_stride=2, use_lidar=True),
                                     origin=gt.origin, shape=gt.shape)
    iou_cam, iou_lidar = map_iou(cam_only, gt), map_iou(with_lidar, gt)
    assert iou_lidar > iou_cam + 0.05, (iou_cam, iou_lidar)
    assert iou_lidar > 0.8, iou_lidar
    clearance = scene.signed_distance(with_lidar.center_of(np.argwhere(with_lidar.free)))
    assert np.mean(clearance > 0.049) > 0.995
    # High up, above the forward camera's view, is free now.
    assert with_lidar.is_free([[-1.0, 0.1, 2.2]])[0] and not cam_only.is_free([[-1.0, 0.1, 2.2]])[0]


def test_frustum_culling_changes_nothing(setup):
    """Projecting only the voxels in each view's frustum box gives exactly
    the map that projecting the whole grid gives."""
    from acdc_drake.reconstruction import mapping

    scene, gt, seq = setup
    cfg = MapConfig(pixel_stride=2, use_lidar=True)
    culled = fuse_traversability(seq, seq.reference_T_WC, cfg, origin=gt.origin, shape=gt.shape)
    whole_grid = (np.zeros(3, dtype=int), np.array(gt.shape))
    original = mapping._frustum_block
    try:
        mapping._frustum_block = lambda depth, *args: whole_grid if np.any(np.isfinite(depth) & (depth > 0)) else None
        full = fuse_traversability(seq, seq.reference_T_WC, cfg, origin=gt.origin, shape=gt.shape)
    finally:
        mapping._frustum_block = original
    np.testing.assert_array_equal(culled.occupied, full.occupied)


def test_points_near_a_voxel_face_hit_both_voxels():
    """A surface point within the tolerance of a voxel face counts for the
    voxel on each side (a wall face on a voxel boundary occupies both, as
    the reference map's rule does); one well inside a voxel counts once."""
    from acdc_drake.reconstruction.mapping import _hit_voxels

    shape = (4, 4, 4)
    origin = np.zeros(3)
    on_face = np.array([[0.2004, 0.15, 0.15]])  # x just past the face between voxels 1 and 2
    inside = np.array([[0.15, 0.15, 0.15]])
    corner = np.array([[0.199, 0.201, 0.15]])  # near an edge: four voxels
    cells = lambda p, tol: sorted(np.unravel_index(_hit_voxels(p, origin, 0.1, shape, 0.87, tol), shape)[0].tolist())
    assert cells(on_face, 0.0) == [2]
    assert cells(on_face, 0.015) == [1, 2]
    assert cells(inside, 0.015) == [1]
    assert len(_hit_voxels(corner, origin, 0.1, shape, 0.87, 0.015)) == 4
    assert len(_hit_voxels(corner, origin, 0.1, shape, 0.87, 0.0)) == 1
    # Where the tolerance is switched off (near the scanner's path), the
    # point counts for its own voxel alone.
    off = np.ones(shape, dtype=bool)
    off[1] = False
    assert sorted(np.unravel_index(_hit_voxels(on_face, origin, 0.1, shape, 0.87, 0.015, off), shape)[0].tolist()) == [2]
