"""GTSAM pose graph: odometry between-factors fused with SfM poses.

The SfM models are each in their own similarity frame (arbitrary scale and
gauge).  Their relative poses enter the graph as between-factors whose
translations are scaled to metres by the odometry; a prior on frame 0 fixes
the gauge to the odometry's start pose.  SfM factors carry a robust kernel
(Huber or Cauchy) so that one bad registration is down-weighted rather than
bending the trajectory; frames SfM did not register are bridged by odometry.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from acdc_drake.reconstruction.config import OdometryConfig, PoseGraphConfig
from acdc_drake.reconstruction.geometry import invert, relative, umeyama_sim3
from acdc_drake.reconstruction.odometry import integrate_odometry
from acdc_drake.reconstruction.sfm import SfmModel


@dataclass
class FusionResult:
    T_WC: np.ndarray  # fused metric trajectory (N, 4, 4)
    registered: np.ndarray  # bool (N,): frame has an SfM pose in the graph
    model_scales: list[float]  # metres per SfM unit, one per model used
    num_sfm_factors: int
    num_sfm_outliers: int  # SfM factors whose whitened error exceeds the kernel threshold


def estimate_scale(sfm_poses: dict[int, np.ndarray], odometry_poses: np.ndarray, gap: int = 10) -> float:
    """Metres per SfM unit: the median ratio of odometry to SfM distance
    between registered frames `gap` apart (robust to bad registrations and
    insensitive to the slow odometry drift)."""
    frames = sorted(sfm_poses)
    ratios = []
    for a, b in zip(frames, frames[min(gap, len(frames) - 1):]):
        d_sfm = np.linalg.norm(sfm_poses[b][:3, 3] - sfm_poses[a][:3, 3])
        d_odo = np.linalg.norm(odometry_poses[b][:3, 3] - odometry_poses[a][:3, 3])
        if d_sfm > 1e-9 and d_odo > 0.05:
            ratios.append(d_odo / d_sfm)
    if not ratios:
        # Hardly any motion: fall back to a similarity fit.
        s, _, _ = umeyama_sim3(
            np.array([sfm_poses[f][:3, 3] for f in frames]), np.array([odometry_poses[f][:3, 3] for f in frames])
        )
        return s
    return float(np.median(ratios))


def _scaled(T: np.ndarray, s: float) -> np.ndarray:
    out = T.copy()
    out[:3, 3] *= s
    return out


def _robust(noise, config: PoseGraphConfig):
    import gtsam

    kernels = {"huber": gtsam.noiseModel.mEstimator.Huber, "cauchy": gtsam.noiseModel.mEstimator.Cauchy}
    if config.robust_kernel not in kernels:
        from acdc_drake.core.errors import AcdcInputError

        raise AcdcInputError(
            f"reconstruction.pose_graph.robust_kernel {config.robust_kernel!r} is unknown: use 'huber' or 'cauchy'"
        )
    return gtsam.noiseModel.Robust.Create(kernels[config.robust_kernel].Create(config.robust_threshold), noise)


def fuse_poses(
    odometry: np.ndarray,
    T_W0: np.ndarray,
    models: list[SfmModel],
    rate_hz: float,
    odometry_config: OdometryConfig,
    config: PoseGraphConfig,
    scan_matches: list | None = None,
    scan_sigmas: tuple[float, float] = (0.3, 0.01),
) -> FusionResult:
    """Fused trajectory from odometry, SfM models and (optionally) depth
    scan matches (`ScanMatch`es with sigmas (rotation deg, translation m))."""
    import gtsam

    n = len(odometry) + 1
    T_odo = integrate_odometry(T_W0, odometry)

    # Initial guess: each SfM model aligned (Sim(3)) onto the dead-reckoned
    # trajectory; unregistered frames chained by odometry.
    initial = [None] * n
    scales = []
    for model in models:
        frames = sorted(model.frame_poses)
        if len(frames) < 3:
            continue
        s = estimate_scale(model.frame_poses, T_odo)
        _, R, t = umeyama_sim3(
            np.array([model.frame_poses[f][:3, 3] for f in frames]), np.array([T_odo[f][:3, 3] for f in frames])
        )
        scales.append(s)
        A = np.eye(4)
        A[:3, :3], A[:3, 3] = R, t
        for f in frames:
            if initial[f] is None:
                initial[f] = A @ _scaled(model.frame_poses[f], s)
    for i in range(n):
        if initial[i] is None:
            initial[i] = T_odo[0] if i == 0 else initial[i - 1] @ odometry[i - 1]

    graph = gtsam.NonlinearFactorGraph()
    values = gtsam.Values()
    for i in range(n):
        values.insert(i, gtsam.Pose3(initial[i]))
    # The gauge: frame 0 sits at the odometry's start pose.  Shift the
    # initial guess so it starts there too.
    shift = T_W0 @ invert(initial[0])
    for i in range(n):
        values.update(i, gtsam.Pose3(shift @ initial[i]))
    graph.add(gtsam.PriorFactorPose3(0, gtsam.Pose3(T_W0), gtsam.noiseModel.Isotropic.Sigma(6, 1e-6)))

    oc = odometry_config
    dt = 1.0 / rate_hz
    for i in range(n - 1):
        step = np.linalg.norm(odometry[i][:3, 3])
        sigma_t = (oc.translation_noise_floor_m + (oc.translation_noise_fraction + abs(oc.scale_error)) * step)
        sigma_r = np.radians(oc.rotation_noise_deg) + np.radians(oc.yaw_drift_deg_per_s_sqrt_s) * dt
        sig = config.odometry_sigma_scale * np.array([sigma_r] * 3 + [sigma_t] * 3)
        graph.add(gtsam.BetweenFactorPose3(i, i + 1, gtsam.Pose3(odometry[i]), gtsam.noiseModel.Diagonal.Sigmas(sig)))

    num_sfm = 0
    sfm_factors = []
    registered = np.zeros(n, dtype=bool)
    for model, s in zip([m for m in models if len(m.frame_poses) >= 3], scales):
        frames = sorted(model.frame_poses)
        registered[frames] = True
        for a_pos, a in enumerate(frames):
            for level in range(config.sfm_edge_levels):
                b_pos = a_pos + 2**level
                if b_pos >= len(frames):
                    break
                b = frames[b_pos]
                T_ab = _scaled(relative(model.frame_poses[a], model.frame_poses[b]), s)
                dist = np.linalg.norm(T_ab[:3, 3])
                sig = np.array(
                    [np.radians(config.sfm_rotation_sigma_deg)] * 3
                    + [config.sfm_translation_sigma_m + config.sfm_translation_sigma_fraction * dist] * 3
                )
                factor = gtsam.BetweenFactorPose3(
                    a, b, gtsam.Pose3(T_ab), _robust(gtsam.noiseModel.Diagonal.Sigmas(sig), config)
                )
                graph.add(factor)
                sfm_factors.append((a, b, T_ab, sig))
                num_sfm += 1

    for m in scan_matches or []:
        sig = np.array([np.radians(scan_sigmas[0])] * 3 + [scan_sigmas[1]] * 3)
        graph.add(
            gtsam.BetweenFactorPose3(m.i, m.j, gtsam.Pose3(m.T_ij), _robust(gtsam.noiseModel.Diagonal.Sigmas(sig), config))
        )

    params = gtsam.LevenbergMarquardtParams()
    params.setMaxIterations(100)
    result = gtsam.LevenbergMarquardtOptimizer(graph, values, params).optimize()
    fused = np.stack([result.atPose3(i).matrix() for i in range(n)])

    outliers = 0
    for a, b, T_ab, sig in sfm_factors:
        err = gtsam.Pose3(T_ab).localCoordinates(gtsam.Pose3(relative(fused[a], fused[b])))
        if np.linalg.norm(err / sig) > config.robust_threshold * np.sqrt(6):
            outliers += 1
    return FusionResult(
        T_WC=fused, registered=registered, model_scales=scales, num_sfm_factors=num_sfm, num_sfm_outliers=outliers
    )
