"""Search spaces for pose refinement.

A point of a space is a row of floats:

* `YawPoseSpace` (the paper's 4-DoF camera pose): (x, y, z, yaw), roll =
  pitch = 0, yaw in (-pi, pi].
* `SixDofPoseSpace`: (x, y, z, qw, qx, qy, qz), the unit quaternion of R_WC in
  the camera convention of `acdc_drake.core.camera`.
* `EuclideanSpace`: a box in R^d (synthetic benchmarks such as Hartmann-6).

Each space splits a point into a translation part (squared-exponential in
the kernel) and a rotation part, for which it returns squared chordal
distances of a rotation embedding: yaw -> (cos, sin) gives 4 sin^2(d/2), and
quaternion q -> sqrt(2) q q^T gives 4 sin^2(theta/2) with theta the SO(3)
geodesic angle (invariant to the q/-q double cover).  Both are ~angle^2 for
small angles, and a Gaussian of a squared embedding distance is positive
definite.
"""

from __future__ import annotations

import math

import numpy as np
from pydrake.common.eigen_geometry import Quaternion
from pydrake.math import RigidTransform, RotationMatrix

from acdc_drake.core.camera import camera_pose, camera_rotation, pose_from_transform


def wrap_angle(a):
    """Angles wrapped to (-pi, pi]."""
    return np.pi - np.mod(np.pi - np.asarray(a, dtype=float), 2.0 * np.pi)


class EuclideanSpace:
    """A box in R^d; every coordinate is a translation coordinate."""

    def __init__(self, dim: int):
        self.dim = int(dim)
        self.trans_dims = self.dim

    def trans(self, X: np.ndarray) -> np.ndarray:
        return X

    def rot_sqdist(self, A: np.ndarray, B: np.ndarray) -> np.ndarray | None:
        return None

    def perturb_rotation(self, X: np.ndarray, max_angle: float, max_tilt: float, rng) -> np.ndarray:
        return X

    def rotation_error(self, a: np.ndarray, b: np.ndarray) -> float:
        return 0.0


class _CameraPoseSpace:
    """A camera pose row: the position (x, y, z), then its rotation."""

    trans_dims = 3

    def trans(self, X: np.ndarray) -> np.ndarray:
        return X[:, :3]


class YawPoseSpace(_CameraPoseSpace):
    """(x, y, z, yaw): the paper's 4-DoF waypoint pose."""

    dim = 4

    def rot_sqdist(self, A: np.ndarray, B: np.ndarray) -> np.ndarray:
        # |(cos a, sin a) - (cos b, sin b)|^2 = 2 - 2 cos(a - b)
        return 2.0 - 2.0 * np.cos(A[:, 3:4] - B[:, 3][None, :])

    def perturb_rotation(self, X: np.ndarray, max_angle: float, max_tilt: float, rng) -> np.ndarray:
        out = X.copy()
        out[:, 3] = wrap_angle(X[:, 3] + rng.uniform(-max_angle, max_angle, size=len(X)))
        return out

    def rotation_error(self, a: np.ndarray, b: np.ndarray) -> float:
        """Geodesic yaw difference (rad)."""
        return float(abs(wrap_angle(a[3] - b[3])))

    @staticmethod
    def from_xyz_yaw(x, y, z, yaw) -> np.ndarray:
        return np.array([x, y, z, float(wrap_angle(yaw))])

    @staticmethod
    def to_transform(p: np.ndarray) -> RigidTransform:
        return camera_pose(float(p[0]), float(p[1]), float(p[2]), float(p[3]))

    @staticmethod
    def from_transform(X_WC: RigidTransform) -> np.ndarray:
        x, y, z, yaw, _, _ = pose_from_transform(X_WC)
        return np.array([x, y, z, yaw])


class SixDofPoseSpace(_CameraPoseSpace):
    """(x, y, z, qw, qx, qy, qz): full camera pose (config flag `six_dof`)."""

    dim = 7

    def rot_sqdist(self, A: np.ndarray, B: np.ndarray) -> np.ndarray:
        # |sqrt(2) (q q^T - p p^T)|_F^2 = 4 (1 - <q, p>^2) = 4 sin^2(theta/2)
        dots = A[:, 3:7] @ B[:, 3:7].T
        return np.maximum(4.0 * (1.0 - dots**2), 0.0)

    def perturb_rotation(self, X: np.ndarray, max_angle: float, max_tilt: float, rng) -> np.ndarray:
        out = X.copy()
        for k in range(len(X)):
            _, _, _, yaw, pitch, roll = pose_from_transform(self.to_transform(X[k]))
            yaw += rng.uniform(-max_angle, max_angle)
            pitch = float(np.clip(pitch + rng.uniform(-max_tilt, max_tilt), -1.4, 1.4))
            roll += rng.uniform(-max_tilt, max_tilt)
            out[k, 3:7] = self._quat(camera_rotation(yaw, pitch, roll))
        return out

    def rotation_error(self, a: np.ndarray, b: np.ndarray) -> float:
        """SO(3) geodesic angle (rad)."""
        return float(2.0 * math.acos(min(1.0, abs(float(a[3:7] @ b[3:7])))))

    @staticmethod
    def _quat(R: np.ndarray) -> np.ndarray:
        q = RotationMatrix(R).ToQuaternion()
        v = np.array([q.w(), q.x(), q.y(), q.z()])
        return v if v[0] >= 0 else -v

    @classmethod
    def from_xyz_ypr(cls, x, y, z, yaw, pitch=0.0, roll=0.0) -> np.ndarray:
        return np.concatenate([[x, y, z], cls._quat(camera_rotation(yaw, pitch, roll))])

    @staticmethod
    def to_transform(p: np.ndarray) -> RigidTransform:
        q = np.asarray(p[3:7], dtype=float)
        q = q / np.linalg.norm(q)
        return RigidTransform(Quaternion(q[0], q[1], q[2], q[3]), np.asarray(p[:3], dtype=float))

    @classmethod
    def from_transform(cls, X_WC: RigidTransform) -> np.ndarray:
        return np.concatenate([X_WC.translation(), cls._quat(X_WC.rotation().matrix())])
