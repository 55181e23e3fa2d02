"""Camera poses for training views and benchmark scans, and their renders."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from acdc_drake.core.camera import CameraIntrinsics, camera_pose
from acdc_drake.scene.model import SceneModel
from acdc_drake.scene.traversability import TraversabilityMap


@dataclass
class ViewPose:
    x: float
    y: float
    z: float
    yaw: float
    pitch: float
    room: str  # name of the room the camera is in
    room_type: str

    def X_WC(self):
        return camera_pose(self.x, self.y, self.z, self.yaw, self.pitch)


def sample_view_poses(
    scene: SceneModel,
    tmap: TraversabilityMap,
    count: int,
    rng: np.random.Generator,
    height_min_m: float = 1.0,
    height_max_m: float = 1.8,
    min_clearance_m: float = 0.4,
    pitch_std_deg: float = 8.0,
    balance_rooms: bool = True,
) -> list[ViewPose]:
    """`count` random free camera poses: voxel centres with at least
    `min_clearance_m` clearance at a height in the range, inside a room,
    random yaw, small pitch.  With `balance_rooms` every room gets about the
    same number of views; otherwise views follow the free floor area."""
    free = np.argwhere(tmap.distance_m >= min_clearance_m)
    if len(free) == 0:
        raise ValueError(f"scene {scene.name!r} has no voxel with {min_clearance_m} m clearance")
    centres = tmap.center_of(free)
    by_room: dict[str, np.ndarray] = {}
    for room in scene.rooms:
        z = centres[:, 2] - room.floor_z
        inside = (
            (centres[:, 0] > room.xy_min[0])
            & (centres[:, 0] < room.xy_max[0])
            & (centres[:, 1] > room.xy_min[1])
            & (centres[:, 1] < room.xy_max[1])
            & (z >= height_min_m)
            & (z <= height_max_m)
        )
        if np.any(inside):
            by_room[room.name] = centres[inside]
    if not by_room:
        raise ValueError(f"scene {scene.name!r} has no free camera position between {height_min_m} and {height_max_m} m")
    names = sorted(by_room)
    if balance_rooms:
        room_choice = rng.integers(0, len(names), size=count)
    else:
        sizes = np.array([len(by_room[n]) for n in names], dtype=float)
        room_choice = rng.choice(len(names), size=count, p=sizes / sizes.sum())
    pitch_std = math.radians(pitch_std_deg)
    poses = []
    for r in room_choice:
        name = names[int(r)]
        pts = by_room[name]
        p = pts[rng.integers(0, len(pts))] + rng.uniform(-0.4, 0.4, 3) * tmap.resolution
        yaw = rng.uniform(-math.pi, math.pi)
        pitch = float(np.clip(rng.normal(0.0, pitch_std), -2 * pitch_std, 2 * pitch_std))
        room = scene.room(name)
        poses.append(ViewPose(float(p[0]), float(p[1]), float(p[2]), float(yaw), pitch, name, room.room_type))
    return poses


def render_views(scene: SceneModel, poses: list[ViewPose], width: int, height: int, renderer=None):
    """(colour images, label images, renderer) of the poses."""
    from acdc_drake.scene.renderer import SceneRenderer

    if renderer is None:
        renderer = SceneRenderer(scene, CameraIntrinsics(width, height))
    else:
        renderer.set_intrinsics(CameraIntrinsics(width, height))
    colors, labels = [], []
    for pose in poses:
        X_WC = pose.X_WC()
        colors.append(renderer.render_color(X_WC))
        labels.append(renderer.render_label(X_WC))
    return colors, labels, renderer


@dataclass
class Scan:
    """Frames of a scene with their poses and label images."""

    frames: list
    labels: list
    poses: list[ViewPose]
    renderer: object


def render_scan(
    scene: SceneModel,
    tmap: TraversabilityMap,
    count: int,
    seed: int,
    width: int = 640,
    height: int = 480,
    renderer=None,
) -> Scan:
    """An exploration-like scan: `count` free poses spread over the floor
    area (not balanced per room), rendered at full resolution."""
    rng = np.random.default_rng([seed, 7919])
    poses = sample_view_poses(scene, tmap, count, rng, balance_rooms=False)
    frames, labels, renderer = render_views(scene, poses, width, height, renderer)
    return Scan(frames, labels, poses, renderer)
