"""Depth scan matching: ICP between the rig's depth scans.

The scanning rig carries a depth sensor (LIDAR-like sweeps in simulation,
the depth camera on real RGB-D data).  Scans taken one after the other and
scans of the same place revisited later (loop closures, found by the
odometry positions) are aligned with point-to-plane ICP (open3d), starting
from the odometry guess; an alignment that fits well becomes a relative-pose
factor in the pose graph.  This is what a LIDAR-based localiser does, and it
carries the graph where the images are too textureless for SfM.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from acdc_drake.reconstruction.config import ScanMatchingConfig
from acdc_drake.reconstruction.geometry import relative
from acdc_drake.reconstruction.mapping import backproject
from acdc_drake.reconstruction.sequence import ScanSequence


@dataclass
class ScanMatch:
    i: int  # frame indices
    j: int
    T_ij: np.ndarray  # pose of frame j in frame i (4x4)
    fitness: float
    rmse_m: float


def scan_frames(sequence: ScanSequence, config: ScanMatchingConfig) -> np.ndarray:
    """Frames that carry a full scan: the LIDAR sweep frames when the scan
    has them, else one camera frame every `every_s` seconds."""
    if sequence.lidar is not None:
        return np.asarray(sequence.lidar.frames)
    step = max(int(round(config.every_s * sequence.rate_hz)), 1)
    return np.arange(0, sequence.num_frames, step)


def scan_cloud(sequence: ScanSequence, frame: int, config: ScanMatchingConfig):
    """The rig's scan at `frame` as an open3d cloud in that camera's frame."""
    import open3d as o3d

    eye = np.eye(4)
    pts = [backproject(sequence.read_depth(frame), sequence.K, eye, config.pixel_stride, config.max_depth_m)]
    lidar = sequence.lidar
    if lidar is not None:
        s = int(np.nonzero(np.asarray(lidar.frames) == frame)[0][0])
        for k in range(lidar.T_C_view.shape[1]):
            pts.append(backproject(lidar.read_depth(s, k), lidar.K, lidar.T_C_view[s, k], 1, config.max_depth_m))
    cloud = o3d.geometry.PointCloud(o3d.utility.Vector3dVector(np.concatenate(pts)))
    cloud = cloud.voxel_down_sample(config.voxel_m)
    cloud.estimate_normals(o3d.geometry.KDTreeSearchParamHybrid(radius=3 * config.voxel_m, max_nn=20))
    return cloud


def match_scans(sequence: ScanSequence, T_odo: np.ndarray, config: ScanMatchingConfig) -> list[ScanMatch]:
    """ICP between consecutive scans and between revisits."""
    import open3d as o3d

    frames = scan_frames(sequence, config)
    pos = T_odo[frames, :3, 3]
    pairs = [(a, a + 1) for a in range(len(frames) - 1)]
    if config.loop_max_distance_m > 0:
        # Revisits: every `loop_scan_stride`-th scan with its nearest scan
        # at least `loop_min_scan_gap` scans later, if close enough.
        d = np.linalg.norm(pos[:, None] - pos[None], axis=-1)
        for a in range(0, len(frames), max(config.loop_scan_stride, 1)):
            later = np.arange(a + config.loop_min_scan_gap, len(frames))
            if len(later):
                b = int(later[np.argmin(d[a, later])])
                if d[a, b] <= config.loop_max_distance_m:
                    pairs.append((a, b))
    clouds = {}

    def cloud(a):
        if a not in clouds:
            clouds[a] = scan_cloud(sequence, int(frames[a]), config)
        return clouds[a]

    estimation = o3d.pipelines.registration.TransformationEstimationPointToPlane()
    matches = []
    for a, b in pairs:
        i, j = int(frames[a]), int(frames[b])
        guess = relative(T_odo[i], T_odo[j])
        T = guess
        result = None
        for dist in (4 * config.voxel_m, 1.5 * config.voxel_m):
            result = o3d.pipelines.registration.registration_icp(
                cloud(b), cloud(a), dist, T, estimation,
                o3d.pipelines.registration.ICPConvergenceCriteria(max_iteration=30),
            )
            T = np.asarray(result.transformation)
        if result.fitness >= config.min_fitness and result.inlier_rmse <= config.max_rmse_m:
            matches.append(ScanMatch(i, j, T.copy(), float(result.fitness), float(result.inlier_rmse)))
    return matches
