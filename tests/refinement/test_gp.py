"""Kernel positive definiteness, Laplace mode, duplicate merging, evidence."""

import numpy as np
import pytest
from scipy.optimize import minimize
from scipy.special import log_expit

from acdc_drake.refinement.gp import KernelParams, PreferenceGP, ProductKernel
from acdc_drake.refinement.spaces import EuclideanSpace, SixDofPoseSpace, YawPoseSpace, wrap_angle


def random_yaw_poses(rng, n):
    X = np.column_stack([rng.uniform(-2, 2, (n, 3)), rng.uniform(-np.pi, np.pi, n)])
    # Pairs that straddle the +-pi cut: the same heading seen from both sides.
    X[: n // 4, 3] = np.pi - rng.uniform(0, 1e-3, n // 4)
    X[n // 4 : n // 2, 3] = -np.pi + rng.uniform(0, 1e-3, n // 2 - n // 4)
    X[n // 4 : n // 2, :3] = X[: n // 4, :3][: n // 2 - n // 4]
    return X


@pytest.mark.parametrize("rot_ls", [0.1, 0.35, 1.0, 3.0])
def test_yaw_kernel_is_psd_including_wraparound(rot_ls):
    rng = np.random.default_rng(0)
    X = random_yaw_poses(rng, 120)
    K = ProductKernel(YawPoseSpace(), KernelParams(0.5, rot_ls, 2.0, eps=0.0)).matrix(X)
    assert np.allclose(K, K.T)
    assert np.linalg.eigvalsh(K).min() > -1e-9 * np.abs(K).max()


def test_yaw_kernel_treats_plus_and_minus_pi_as_the_same_heading():
    k = ProductKernel(YawPoseSpace(), KernelParams(0.5, 0.35, 1.0, eps=0.0))
    a = np.array([[0.0, 0.0, 1.0, np.pi - 0.01]])
    b = np.array([[0.0, 0.0, 1.0, -np.pi + 0.01]])
    c = np.array([[0.0, 0.0, 1.0, np.pi - 0.03]])
    # 0.02 rad apart across the cut, as close as 0.02 rad on one side of it
    assert k.matrix(a, b)[0, 0] == pytest.approx(k.matrix(a, c)[0, 0], rel=1e-9)
    assert k.matrix(a, b)[0, 0] > 0.99


def test_se_on_geodesic_distance_is_not_psd_but_ours_is():
    # Why the embedding: SE on the geodesic yaw distance fails on the circle.
    yaws = np.linspace(-np.pi, np.pi, 60, endpoint=False)
    d = np.abs(wrap_angle(yaws[:, None] - yaws[None, :]))
    ls = 2.0
    bad = np.exp(-(d**2) / (2 * ls**2))
    X = np.column_stack([np.zeros((60, 3)), yaws])
    good = ProductKernel(YawPoseSpace(), KernelParams(1.0, ls, 1.0, eps=0.0)).matrix(X)
    assert np.linalg.eigvalsh(bad).min() < -1e-6
    assert np.linalg.eigvalsh(good).min() > -1e-9


def test_so3_kernel_is_psd_and_sign_invariant():
    rng = np.random.default_rng(1)
    q = rng.standard_normal((80, 4))
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    X = np.column_stack([rng.uniform(-1, 1, (80, 3)), q])
    k = ProductKernel(SixDofPoseSpace(), KernelParams(0.5, 0.5, 1.0, eps=0.0))
    K = k.matrix(X)
    assert np.linalg.eigvalsh(K).min() > -1e-9
    Xneg = X.copy()
    Xneg[:, 3:] *= -1  # the same rotations
    assert np.allclose(k.matrix(X, Xneg), K)


def test_laplace_mode_matches_brute_force():
    rng = np.random.default_rng(2)
    space = YawPoseSpace()
    params = KernelParams(0.7, 0.5, 3.0, eps=1e-3)
    X = np.column_stack([rng.uniform(-1, 1, (4, 3)), rng.uniform(-np.pi, np.pi, 4)])
    comps = [(0, 1), (0, 2), (3, 0), (1, 2), (0, 1), (2, 3)]
    gp = PreferenceGP(ProductKernel(space, params))
    for w, l in comps:
        gp.add_comparison(X[w], X[l])
    f_ours = gp.mode

    K = ProductKernel(space, params).matrix(X)
    Kinv = np.linalg.inv(K)

    def neg_log_post(f):
        return 0.5 * f @ Kinv @ f - sum(log_expit(f[w] - f[l]) for w, l in comps)

    brute = minimize(neg_log_post, np.zeros(4), method="BFGS", options={"gtol": 1e-10})
    assert np.allclose(f_ours, brute.x, atol=1e-5)
    # Repeated pair (0, 1) was merged into one entry with count 2.
    assert gp.n_comparisons == 6 and len(gp.winners) == 5


def test_posterior_at_training_points_matches_laplace_formula():
    rng = np.random.default_rng(3)
    space = EuclideanSpace(2)
    gp = PreferenceGP(ProductKernel(space, KernelParams(0.5, 1.0, 2.0, eps=1e-3)))
    X = rng.uniform(0, 1, (6, 2))
    for i in range(5):
        gp.add_comparison(X[i], X[i + 1])
    mean, cov = gp.posterior(X)
    assert np.allclose(mean, gp.mode, atol=1e-8)
    # Laplace: cov = (K^-1 + W)^-1 at the mode.
    K = gp.kernel.matrix(X)
    f = gp.mode
    W = np.zeros((6, 6))
    for w, l in zip(gp.winners, gp.losers):
        s = 1 / (1 + np.exp(-(f[w] - f[l])))
        a = np.zeros(6)
        a[w], a[l] = 1, -1
        W += s * (1 - s) * np.outer(a, a)
    assert np.allclose(cov, np.linalg.inv(np.linalg.inv(K) + W), atol=1e-8)


def test_repeated_comparisons_against_one_incumbent_stay_stable():
    space = YawPoseSpace()
    gp = PreferenceGP(ProductKernel(space, KernelParams(0.4, 0.35, 4.0, eps=1e-6)))
    inc = np.array([0.0, 0.0, 1.0, 0.0])
    other = np.array([0.1, 0.0, 1.0, 0.1])
    for _ in range(500):
        gp.add_comparison(inc, other)
        gp.update()
    assert len(gp.X) == 2 and gp.n_comparisons == 500
    f = gp.mode
    assert np.all(np.isfinite(f)) and f[0] > f[1]
    mean, cov = gp.posterior(np.vstack([inc, other]))
    assert np.all(np.isfinite(cov)) and np.linalg.eigvalsh(cov).min() > -1e-9
    draw = gp.sample_joint(np.vstack([inc, other]), np.random.default_rng(0))
    assert np.all(np.isfinite(draw))


def test_evidence_gradient_matches_finite_differences_and_fit_improves_it():
    rng = np.random.default_rng(4)
    space = YawPoseSpace()
    gp = PreferenceGP(ProductKernel(space, KernelParams(0.4, 0.35, 4.0)))
    target = np.array([0.5, 0.2, 1.0, 0.3])

    def u(p):
        return -np.sum((p[:3] - target[:3]) ** 2) + np.cos(p[3] - target[3])

    X = np.column_stack([rng.uniform(-1, 1, (40, 3)), rng.uniform(-np.pi, np.pi, 40)])
    for i in range(60):
        a, b = X[rng.integers(40)], X[rng.integers(40)]
        if u(a) > u(b):
            gp.add_comparison(a, b)
        elif u(b) > u(a):
            gp.add_comparison(b, a)
    gp.update()
    p = KernelParams(0.6, 0.5, 2.0, gp.kernel.params.eps)
    val, grad = gp._evidence_and_grad(p)
    th = p.as_log_vector()
    for k in range(3):
        e = np.zeros(3)
        e[k] = 1e-5
        fd = (gp.log_evidence(p.with_log_vector(th + e)) - gp.log_evidence(p.with_log_vector(th - e))) / 2e-5
        assert grad[k] == pytest.approx(fd, rel=1e-3, abs=1e-5)
    before = gp.log_evidence()
    gp.fit_hyperparameters()
    assert gp.log_evidence() >= before - 1e-9


def test_a_point_compared_with_itself_adds_no_comparison():
    gp = PreferenceGP(ProductKernel(YawPoseSpace(), KernelParams(0.4, 0.35, 4.0)))
    a = np.array([0.0, 0.0, 1.0, 0.0])
    gp.add_comparison(a, a)
    gp.update()
    assert gp.n_comparisons == 0 and np.allclose(gp.mode, 0.0)
    mean, cov = gp.posterior(a[None])
    assert mean[0] == 0.0 and cov[0, 0] == pytest.approx(4.0 + 1e-4)
