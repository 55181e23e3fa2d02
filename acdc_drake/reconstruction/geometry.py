"""Small pose utilities: homogeneous transforms, Sim(3) alignment, ATE."""

from __future__ import annotations

import numpy as np


def invert(T: np.ndarray) -> np.ndarray:
    """Inverse of a rigid 4x4 transform (or a stack of them)."""
    T = np.asarray(T, dtype=float)
    R = T[..., :3, :3]
    t = T[..., :3, 3]
    out = np.zeros_like(T)
    Rt = np.swapaxes(R, -1, -2)
    out[..., :3, :3] = Rt
    out[..., :3, 3] = -np.einsum("...ij,...j->...i", Rt, t)
    out[..., 3, 3] = 1.0
    return out


def relative(T_a: np.ndarray, T_b: np.ndarray) -> np.ndarray:
    """T_ab = T_a^-1 T_b (the pose of b seen from a)."""
    return invert(T_a) @ T_b


def rotation_exp(w: np.ndarray) -> np.ndarray:
    """Rotation matrix of an axis-angle vector (Rodrigues)."""
    w = np.asarray(w, dtype=float)
    theta = np.linalg.norm(w)
    if theta < 1e-12:
        return np.eye(3)
    k = w / theta
    K = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + np.sin(theta) * K + (1 - np.cos(theta)) * K @ K


def rotation_angle(R: np.ndarray) -> float:
    """Rotation angle (rad) of a rotation matrix."""
    return float(np.arccos(np.clip((np.trace(R) - 1.0) / 2.0, -1.0, 1.0)))


def umeyama_sim3(source: np.ndarray, target: np.ndarray) -> tuple[float, np.ndarray, np.ndarray]:
    """Similarity (s, R, t) minimising sum |s R source_i + t - target_i|^2
    (Umeyama 1991).  Points are (N, 3), N >= 3 and not collinear."""
    src = np.asarray(source, dtype=float)
    tgt = np.asarray(target, dtype=float)
    mu_s, mu_t = src.mean(0), tgt.mean(0)
    S, T = src - mu_s, tgt - mu_t
    cov = T.T @ S / len(src)
    U, D, Vt = np.linalg.svd(cov)
    E = np.eye(3)
    E[2, 2] = np.sign(np.linalg.det(U) * np.linalg.det(Vt)) or 1.0
    R = U @ E @ Vt
    var_s = (S**2).sum(1).mean()
    s = float(np.trace(np.diag(D) @ E) / var_s)
    t = mu_t - s * R @ mu_s
    return s, R, t


def ate_rmse(estimated_positions: np.ndarray, reference_positions: np.ndarray) -> float:
    """Absolute trajectory error: RMSE of positions after the Sim(3)
    alignment of the estimate onto the reference."""
    est = np.asarray(estimated_positions, dtype=float)
    ref = np.asarray(reference_positions, dtype=float)
    if est.shape != ref.shape or len(est) < 3:
        raise ValueError(f"ATE needs matching (N>=3, 3) arrays, got {est.shape} and {ref.shape}")
    s, R, t = umeyama_sim3(est, ref)
    aligned = s * est @ R.T + t
    return float(np.sqrt(((aligned - ref) ** 2).sum(1).mean()))
