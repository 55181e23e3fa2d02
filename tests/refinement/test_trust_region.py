"""Trust-region sampling statistics, clamping, collision rejection."""

import numpy as np
import pytest

from acdc_drake.core.errors import AcdcInputError
from acdc_drake.refinement.spaces import EuclideanSpace, YawPoseSpace, wrap_angle
from acdc_drake.refinement.trust_region import TrustRegionSampler, clearance_feasibility


def test_sampling_statistics():
    rng = np.random.default_rng(0)
    s = TrustRegionSampler(YawPoseSpace(), radius=1.0, rot_radius=np.radians(30))
    center = np.array([1.0, 2.0, 1.2, 3.0])  # near +pi: offsets wrap
    X = s.sample(center, 20000, rng)
    d = X[:, :3] - center[:3]
    r = np.linalg.norm(d, axis=1)
    dyaw = wrap_angle(X[:, 3] - center[3])
    assert r.max() <= 1.0 + 1e-12
    assert np.mean(r) == pytest.approx(0.5, abs=0.01)  # r uniform in [0, 1]
    assert np.mean(r < 0.25) == pytest.approx(0.25, abs=0.01)
    u = d / r[:, None]
    assert np.allclose(u.mean(axis=0), 0.0, atol=0.02)  # isotropic directions
    assert np.allclose(np.cov(u.T), np.eye(3) / 3, atol=0.02)
    assert np.abs(dyaw).max() <= np.radians(30) + 1e-12
    assert np.mean(dyaw) == pytest.approx(0.0, abs=0.01)
    assert np.var(dyaw) == pytest.approx(np.radians(30) ** 2 / 3, rel=0.05)  # uniform
    assert np.all(X[:, 3] <= np.pi) and np.all(X[:, 3] > -np.pi)


def test_z_is_clamped():
    rng = np.random.default_rng(1)
    s = TrustRegionSampler(YawPoseSpace(), 1.0, 0.5, lower=[-np.inf, -np.inf, 0.8], upper=[np.inf, np.inf, 1.5])
    X = s.sample(np.array([0, 0, 1.4, 0.0]), 2000, rng)
    assert X[:, 2].min() >= 0.8 and X[:, 2].max() <= 1.5
    assert np.mean(X[:, 2] == 1.5) > 0.2  # many offsets pushed above the ceiling


def test_collision_and_margin_rejection(box_map):
    tmap = box_map  # 4 x 4 x 2.5 m room with a pillar at (2, 2)
    feasible = clearance_feasibility(tmap, 0.3)
    s = TrustRegionSampler(YawPoseSpace(), 1.0, 0.5, feasible=feasible)
    rng = np.random.default_rng(2)
    X = s.sample(np.array([1.2, 2.0, 1.2, 0.0]), 500, rng)
    assert len(X) == 500
    assert np.all(tmap.is_free(X[:, :3]))
    assert np.all(tmap.clearance(X[:, :3]) >= 0.3)
    assert s.rejected > 0  # the pillar and the walls were in reach


def test_blocked_trust_region_raises(box_map):
    tmap = box_map
    s = TrustRegionSampler(YawPoseSpace(), 0.05, 0.5, feasible=clearance_feasibility(tmap, 5.0), max_rounds=3)
    with pytest.raises(AcdcInputError, match="no collision-free candidate"):
        s.sample(np.array([1.0, 1.0, 1.2, 0.0]), 10, np.random.default_rng(0))


def test_euclidean_box_bounds():
    s = TrustRegionSampler(EuclideanSpace(6), 0.3, 0.0, lower=np.zeros(6), upper=np.ones(6))
    X = s.sample(np.full(6, 0.05), 1000, np.random.default_rng(3))
    assert X.min() >= 0.0 and X.max() <= 1.0


def test_contraction_after_wins_only_and_not_below_the_minimums():
    rng = np.random.default_rng(2)
    s = TrustRegionSampler(YawPoseSpace(), radius=1.0, rot_radius=np.radians(90), shrink_per_win=0.5,
                           min_radius=0.3, min_rot_radius=np.radians(30))
    center = np.array([0.0, 0.0, 1.2, 0.0])
    s.record_duel(False)
    assert (s.radius, s.rot_radius) == (1.0, np.radians(90))  # a lost duel changes nothing
    s.record_duel(True)
    assert s.radius == pytest.approx(0.5) and s.rot_radius == pytest.approx(np.radians(45))
    X = s.sample(center, 5000, rng)
    assert np.linalg.norm(X[:, :3] - center[:3], axis=1).max() <= 0.5 + 1e-12
    assert np.abs(wrap_angle(X[:, 3])).max() <= np.radians(45) + 1e-12
    assert np.abs(wrap_angle(X[:, 3])).max() > np.radians(40)  # the new window is used in full
    for _ in range(5):
        s.record_duel(True)
    assert s.radius == pytest.approx(0.3) and s.rot_radius == pytest.approx(np.radians(30))


def test_no_contraction_by_default():
    s = TrustRegionSampler(YawPoseSpace(), radius=1.0, rot_radius=np.radians(30))
    for _ in range(10):
        s.record_duel(True)
    assert (s.radius, s.rot_radius) == (1.0, np.radians(30))
