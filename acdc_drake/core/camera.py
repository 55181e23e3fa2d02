"""Camera poses and intrinsics.

Poses follow Drake's camera convention: the camera frame C has +z along the
optical axis, +x to the right of the image and +y down.  `yaw` is the heading
of the optical axis in the world x-y plane (0 looks along +x, pi/2 along +y),
`pitch` tilts the optical axis up (positive) or down, `roll` turns the image
about the optical axis.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from pydrake.math import RigidTransform, RotationMatrix


@dataclass
class CameraIntrinsics:
    width: int = 640
    height: int = 480
    fov_x_deg: float = 90.0  # horizontal field of view

    @property
    def focal_px(self) -> float:
        return 0.5 * self.width / math.tan(math.radians(self.fov_x_deg) / 2.0)

    @property
    def fov_y_rad(self) -> float:
        return 2.0 * math.atan(0.5 * self.height / self.focal_px)

    def K(self) -> np.ndarray:
        f = self.focal_px
        return np.array([[f, 0, (self.width - 1) / 2], [0, f, (self.height - 1) / 2], [0, 0, 1.0]])


def camera_rotation(yaw: float, pitch: float = 0.0, roll: float = 0.0) -> np.ndarray:
    """R_WC for a camera looking along heading `yaw`, tilted by `pitch`."""
    # Level camera looking along world +x: C_z = W_x, C_x = -W_y, C_y = -W_z.
    R_level = np.array([[0.0, 0.0, 1.0], [-1.0, 0.0, 0.0], [0.0, -1.0, 0.0]])
    R_yaw = RotationMatrix.MakeZRotation(yaw).matrix()
    # With C_y pointing down, a positive rotation about C_x (image right)
    # tilts the optical axis up.
    R_pitch = RotationMatrix.MakeXRotation(pitch).matrix()
    R_roll = RotationMatrix.MakeZRotation(roll).matrix()
    return R_yaw @ R_level @ R_pitch @ R_roll


def camera_pose(x: float, y: float, z: float, yaw: float, pitch: float = 0.0, roll: float = 0.0) -> RigidTransform:
    """X_WC for a camera at (x, y, z) with the given heading (radians)."""
    return RigidTransform(RotationMatrix(camera_rotation(yaw, pitch, roll)), [x, y, z])


def pose_from_transform(X_WC: RigidTransform) -> tuple[float, float, float, float, float, float]:
    """(x, y, z, yaw, pitch, roll) of a camera pose, inverse of `camera_pose`."""
    R = X_WC.rotation().matrix()
    axis = R[:, 2]  # optical axis in world
    yaw = math.atan2(axis[1], axis[0])
    pitch = math.asin(max(-1.0, min(1.0, axis[2])))
    R_rest = np.linalg.solve(camera_rotation(yaw, pitch, 0.0), R)
    roll = math.atan2(R_rest[1, 0], R_rest[0, 0])
    p = X_WC.translation()
    return float(p[0]), float(p[1]), float(p[2]), yaw, pitch, roll
