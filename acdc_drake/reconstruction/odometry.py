"""Simulated onboard odometry (a LIDAR/IMU-like localisation prior).

Relative poses between consecutive frames with white noise on every step
and slowly drifting biases (a yaw-rate random walk, a constant scale error),
so that dead reckoning drifts the way a real odometry does: small locally,
growing with distance travelled.  Seeded, hence reproducible.
"""

from __future__ import annotations

import numpy as np

from acdc_drake.reconstruction.config import OdometryConfig
from acdc_drake.reconstruction.geometry import relative, rotation_exp


def simulate_odometry(T_WC: np.ndarray, rate_hz: float, config: OdometryConfig) -> np.ndarray:
    """Noisy relative poses (N-1, 4, 4) T_{i,i+1} in the camera frame from
    true poses T_WC (N, 4, 4).

    The yaw drift acts about the world vertical (gravity is observable by
    an IMU, heading is not), expressed in the camera frame of each step.
    """
    T_WC = np.asarray(T_WC, dtype=float)
    rng = np.random.default_rng(config.seed)
    dt = 1.0 / rate_hz
    yaw_rate_bias = 0.0
    out = np.empty((len(T_WC) - 1, 4, 4))
    for i in range(len(T_WC) - 1):
        T_rel = relative(T_WC[i], T_WC[i + 1])
        step = np.linalg.norm(T_rel[:3, 3])
        sigma_t = config.translation_noise_floor_m + config.translation_noise_fraction * step
        t_noisy = (1.0 + config.scale_error) * T_rel[:3, 3] + rng.normal(0.0, sigma_t, 3)
        yaw_rate_bias += np.radians(config.yaw_drift_deg_per_s_sqrt_s) * np.sqrt(dt) * rng.normal()
        up_C = T_WC[i][:3, :3].T @ np.array([0.0, 0.0, 1.0])
        R_drift = rotation_exp(up_C * yaw_rate_bias * dt)
        R_noise = rotation_exp(rng.normal(0.0, np.radians(config.rotation_noise_deg), 3))
        out[i] = np.eye(4)
        out[i][:3, :3] = R_drift @ R_noise @ T_rel[:3, :3]
        out[i][:3, 3] = t_noisy
    return out


def integrate_odometry(T_W0: np.ndarray, relative_poses: np.ndarray) -> np.ndarray:
    """Dead-reckoned poses (N, 4, 4) from a start pose and N-1 steps."""
    poses = [np.asarray(T_W0, dtype=float)]
    for T_rel in relative_poses:
        poses.append(poses[-1] @ T_rel)
    return np.stack(poses)
