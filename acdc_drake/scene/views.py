"""Canonical viewpoints: an overview pose per room, free-pose checks."""

from __future__ import annotations

import math

import numpy as np

from acdc_drake.core.camera import camera_pose
from acdc_drake.core.errors import AcdcInputError
from acdc_drake.scene.model import Room, SceneModel, nearest_obstacle
from acdc_drake.scene.traversability import TraversabilityMap


def room_overview_pose(
    room: Room, tmap: TraversabilityMap, height_m: float = 1.6, min_clearance_m: float = 0.35
):
    """A camera in the room, as far from the room centre as clearance allows
    (a corner), looking at the centre and slightly down: the view a person
    would take to show the room."""
    k = int(np.clip(np.floor((room.floor_z + height_m - tmap.origin[2]) / tmap.resolution), 0, tmap.shape[2] - 1))
    idx = np.argwhere(tmap.distance_m[:, :, k] >= min_clearance_m)
    if len(idx) == 0:
        raise AcdcInputError(f"room {room.name!r} has no free space at {height_m} m")
    pts = tmap.center_of(np.column_stack([idx, np.full(len(idx), k)]))
    margin = 0.15
    inside = (
        (pts[:, 0] > room.xy_min[0] + margin)
        & (pts[:, 0] < room.xy_max[0] - margin)
        & (pts[:, 1] > room.xy_min[1] + margin)
        & (pts[:, 1] < room.xy_max[1] - margin)
    )
    pts = pts[inside]
    if len(pts) == 0:
        raise AcdcInputError(f"room {room.name!r} has no free space with {min_clearance_m} m clearance")
    c = room.center
    d = np.linalg.norm(pts[:, :2] - c[:2], axis=1)
    p = pts[int(np.argmax(d))]
    yaw = math.atan2(c[1] - p[1], c[0] - p[0])
    return camera_pose(p[0], p[1], p[2], yaw, pitch=math.radians(-12.0))


def check_free_position(
    scene: SceneModel, tmap: TraversabilityMap, position, min_clearance_m: float = 0.1, what: str = "pose"
) -> None:
    """Raise a clear error if `position` is inside or too close to an obstacle
    or outside the building."""
    p = np.asarray(position, dtype=float).reshape(3)
    where = f"({p[0]:.2f}, {p[1]:.2f}, {p[2]:.2f})"
    obj, d = nearest_obstacle(scene, p)
    if obj is not None and d < min_clearance_m:
        state = "inside" if d < 0 else f"{d:.2f} m from"
        raise AcdcInputError(
            f"{what} {where} is {state} obstacle {obj.name!r} ({obj.object_class}); "
            f"choose a position at least {min_clearance_m:.2f} m from obstacles"
        )
    if not tmap.is_free(p[None])[0] or scene.room_at(p) is None:
        raise AcdcInputError(
            f"{what} {where} is outside the flyable space of scene {scene.name!r}; "
            f"rooms: {', '.join(f'{r.name} x[{r.xy_min[0]:.1f},{r.xy_max[0]:.1f}] y[{r.xy_min[1]:.1f},{r.xy_max[1]:.1f}]' for r in scene.rooms)}"
        )
