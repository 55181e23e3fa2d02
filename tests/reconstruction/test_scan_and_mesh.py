"""The simulated scan's walk, and the vertex-colour atlas of the mesh renderer."""

import numpy as np
import pytest
from pydrake.math import RigidTransform

from acdc_drake.core.camera import pose_from_transform
from acdc_drake.reconstruction.config import ScanConfig
from acdc_drake.reconstruction.mesh_renderer import _CELL, bake_vertex_colors
from acdc_drake.reconstruction.scan import astar_2d, scan_trajectory


def test_astar_goes_around_a_wall_and_reports_unreachable():
    free = np.ones((20, 20), dtype=bool)
    free[10, :15] = False
    path = astar_2d(free, (2, 2), (18, 2))
    assert path[0] == (2, 2) and path[-1] == (18, 2)
    assert all(free[c] for c in path)
    assert max(c[1] for c in path) >= 15  # around the end of the wall
    free[10, :] = False
    assert astar_2d(free, (2, 2), (18, 2)) == []


@pytest.fixture(scope="module")
def cottage_walk():
    pytest.importorskip("acdc_drake.scene.generator")
    from acdc_drake.scene import load_scene
    from acdc_drake.scene.traversability import load_or_compute_traversability

    scene = load_scene("cottage")
    tmap = load_or_compute_traversability(scene, 0.1)
    cfg = ScanConfig()
    return scene, tmap, cfg, scan_trajectory(scene, tmap, cfg)


def test_walk_visits_every_room_in_free_space(cottage_walk):
    scene, tmap, cfg, T = cottage_walk
    p = T[:, :3, 3]
    for room in scene.rooms:
        inside = [room.contains(q, margin=-0.2) for q in p]
        assert np.sum(inside) >= cfg.rate_hz * 2, f"scan spends under 2 s in {room.name}"
    assert tmap.is_free(p).all()
    assert tmap.clearance(p).min() > 0.15
    # Back to where it started (a loop for SfM).
    assert np.linalg.norm(p[-1, :2] - p[0, :2]) < 0.3


def test_walk_is_human_like(cottage_walk):
    scene, tmap, cfg, T = cottage_walk
    p = T[:, :3, 3]
    dt = 1.0 / cfg.rate_hz
    floor = np.array([scene.room_at(q).floor_z if scene.room_at(q) else 0.0 for q in p])
    head = p[:, 2] - floor
    assert head.min() >= cfg.head_height_min_m - 1e-6 and head.max() <= cfg.head_height_max_m + 1e-6
    assert head.max() - head.min() > 0.15  # the height wanders
    speed = np.linalg.norm(np.diff(p, axis=0), axis=1) / dt
    assert speed.max() < 2.0 * cfg.walking_speed_mps
    yaw = np.unwrap([pose_from_transform(RigidTransform(X))[3] for X in T])
    yaw_rate = np.abs(np.diff(yaw)) / dt
    assert np.degrees(yaw_rate.max()) < 120.0  # no snapping around
    assert np.degrees(yaw.max() - yaw.min()) > 360.0  # it looks all around
    pitch = np.array([pose_from_transform(RigidTransform(X))[4] for X in T])
    assert np.degrees(np.abs(pitch).max()) < 30.0


def test_atlas_cells_carry_each_triangle_colour():
    rng = np.random.default_rng(0)
    vertices = rng.normal(size=(30, 3))
    triangles = rng.integers(0, 30, size=(41, 3))
    colors = rng.uniform(size=(30, 3))
    mesh, atlas = bake_vertex_colors(vertices, triangles, colors)
    assert len(mesh.faces) == 41 and mesh.uvs.shape == (123, 2)
    H, W = atlas.shape[:2]
    for k in (0, 17, 40):
        u, v = mesh.uvs[3 * k : 3 * k + 3].mean(axis=0)
        px, py = int(u * W), int((1.0 - v) * H)
        expected = np.clip(colors[triangles[k]].mean(axis=0) * 255, 0, 255).astype(np.uint8)
        np.testing.assert_array_equal(atlas[py, px], expected)
        # All three UVs fall inside the same cell.
        cells = {(int(uu * W) // _CELL, int((1 - vv) * H) // _CELL) for uu, vv in mesh.uvs[3 * k : 3 * k + 3]}
        assert len(cells) == 1
    np.testing.assert_allclose(mesh.vertices[3:6], vertices[triangles[1]])


def test_turning_on_the_spot_circles_the_camera(cottage_walk):
    """In each room the person turns about their own axis with the rig held
    in front, so the camera moves on a circle (parallax for SfM) rather
    than spinning about its own centre, and keeps clear of obstacles."""
    scene, tmap, cfg, T = cottage_walk
    p = T[:, :2, 3]
    yaw = np.unwrap([pose_from_transform(RigidTransform(X))[3] for X in T])
    dt = 1.0 / cfg.rate_hz
    speed = np.linalg.norm(np.diff(p, axis=0), axis=1) / dt
    turning = np.abs(np.diff(yaw)) / dt > np.radians(30.0)
    assert turning.sum() > 9 * cfg.rate_hz  # the pans
    # While turning fast the camera still moves (a pure spin would not).
    assert np.median(speed[turning]) > 0.1
    assert tmap.clearance(T[:, :3, 3]).min() > 0.15


def test_scan_rendered_in_two_processes_equals_one(cottage_walk, tmp_path):
    """The scan's frames do not depend on how many processes render them."""
    from acdc_drake.core.camera import CameraIntrinsics
    from acdc_drake.reconstruction.scan import render_lidar_sweeps, render_scan

    scene, _, cfg, T = cottage_walk
    T = T[::150][:6]
    intrinsics = CameraIntrinsics(160, 120, 90.0)
    one = render_scan(scene, T, tmp_path / "one", intrinsics, progress=lambda i, n: None, processes=1)
    two = render_scan(scene, T, tmp_path / "two", intrinsics, progress=lambda i, n: None, processes=2)
    assert one[0] == two[0] == [f"{i:05d}.jpg" for i in range(len(T))]
    for name, d1, d2 in zip(one[0], one[1], two[1]):
        assert (tmp_path / "one" / "image" / name).read_bytes() == (tmp_path / "two" / "image" / name).read_bytes()
        assert d1.read_bytes() == d2.read_bytes()
    # Each depth image shows the room in front (not an empty render).
    import cv2

    assert all((cv2.imread(str(d), cv2.IMREAD_UNCHANGED) > 0).mean() > 0.5 for d in one[1])
    sweeps_one = render_lidar_sweeps(scene, T, cfg, tmp_path / "l1", processes=1)
    sweeps_two = render_lidar_sweeps(scene, T, cfg, tmp_path / "l2", processes=2)
    assert np.array_equal(sweeps_one[0], sweeps_two[0])
    files = sorted(p.name for p in (tmp_path / "l1").iterdir())
    assert files and files == sorted(p.name for p in (tmp_path / "l2").iterdir())
    assert all((tmp_path / "l1" / f).read_bytes() == (tmp_path / "l2" / f).read_bytes() for f in files)
