"""The local end game, extra starts and early stop (refinement/dts.py,
trust_region.LocalStep): candidate statistics, the step's schedule, the
loop's modes and why it stops, and config errors."""

import math

import numpy as np
import pytest

from acdc_drake.core.errors import AcdcInputError
from acdc_drake.refinement.config import RefinementConfig
from acdc_drake.refinement.dts import STOP_ITERATIONS, STOP_UNCHANGED, iteration_mode
from acdc_drake.refinement.oracles import View
from acdc_drake.refinement.refiner import make_local_step, refine_pose, validate_config
from acdc_drake.refinement.spaces import YawPoseSpace, wrap_angle
from acdc_drake.refinement.trust_region import LocalStep, TrustRegionSampler

TARGET = np.array([2.5, 1.5, 1.3, 0.8])


def utility(p):
    # Narrow in yaw (about the reference-view similarity's basin) and in position.
    d2 = np.sum((p[:3] - TARGET[:3]) ** 2)
    return float(np.exp(-d2 / (2 * 0.4**2)) * np.exp(8.0 * (np.cos(p[3] - TARGET[3]) - 1)))


class PoseViews:
    def render(self, pose):
        return View(np.zeros((4, 4, 3), np.uint8), None, np.array(pose, dtype=float))


class UtilityOracle:
    def prefer(self, a, b, description):
        return int(utility(b.pose) > utility(a.pose))


class NeverOracle:
    """Always keeps the incumbent."""

    def prefer(self, a, b, description):
        return 0


def config(**kw):
    """The defaults with the local end game on (lose-shift, as measured)."""
    c = RefinementConfig(iterations=60, progress=False)
    c.local.every = 2
    for k, v in kw.items():
        setattr(c, k, v)
    return c


def step(**kw):
    args = dict(radius=0.2, rot_radius=math.radians(8), min_radius=0.05, min_rot_radius=math.radians(2),
                max_radius=0.5, max_rot_radius=math.radians(45), scales=(1.0, 0.5, 0.25))
    args.update(kw)
    return LocalStep(**args)


def test_local_candidates_turn_move_or_both_within_the_scale():
    space = YawPoseSpace()
    sampler = TrustRegionSampler(space, radius=1.0, rot_radius=math.radians(90))
    local = step()
    center = np.array([1.0, 2.0, 1.2, 3.1])  # near +pi: yaw offsets wrap
    rng = np.random.default_rng(0)
    for scale in (1.0, 0.5, 0.25, 1.0):  # successive draws cycle through the scales
        assert local.current_scale() == scale
        X = local.sample(sampler, center, 3000, rng)
        assert len(X) == 3000
        step_m = np.linalg.norm(X[:, :3] - center[:3], axis=1)
        turn = np.abs(wrap_angle(X[:, 3] - center[3]))
        assert step_m.max() <= scale * 0.2 + 1e-12
        assert turn.max() <= scale * math.radians(8) + 1e-12
        turn_only, move_only = X[:1000], X[1000:2000]
        assert np.all(step_m[:1000] == 0) and np.all(turn[1000:2000] == 0)
        assert np.all(step_m[2000:] > 0) and np.all(turn[2000:] > 0)
        # turns uniform in [-s rot, s rot], steps r u with r uniform in [0, s radius]
        assert np.var(wrap_angle(turn_only[:, 3] - center[3])) == pytest.approx((scale * math.radians(8)) ** 2 / 3, rel=0.1)
        assert np.mean(np.linalg.norm(move_only[:, :3] - center[:3], axis=1)) == pytest.approx(scale * 0.1, rel=0.05)
    assert sampler.radius == 1.0 and sampler.rot_radius == pytest.approx(math.radians(90))  # the global region is untouched


def test_local_step_grows_after_wins_and_shrinks_after_losses_within_bounds():
    local = step(wins_to_grow=2, losses_to_shrink=3)
    local.record(True)
    assert local.radius == 0.2
    local.record(True)
    assert local.radius == pytest.approx(0.4) and local.rot_radius == pytest.approx(math.radians(16))
    for _ in range(4):
        local.record(True)
    assert local.radius == 0.5 and local.rot_radius == pytest.approx(math.radians(45))  # clamped at the maxima
    local.record(True)
    for _ in range(2):
        local.record(False)  # a loss resets the win streak; two losses change nothing yet
    assert local.radius == 0.5
    for _ in range(30):
        local.record(False)
    assert local.radius == 0.05 and local.rot_radius == pytest.approx(math.radians(2))  # never below the minima


def test_iteration_modes_starts_then_every_kth_local():
    modes = [iteration_mode(i, 2, 3) for i in range(8)]
    assert modes == ["start", "start", "global", "global", "local", "global", "global", "local"]
    assert {iteration_mode(i, 0, 0) for i in range(10)} == {"global"}


def test_lose_shift_keeps_the_winning_draw_and_switches_after_a_loss():
    assert iteration_mode(0, 0, 2, None, "lose_shift") == "global"
    assert iteration_mode(3, 1, 2, ("start", True), "lose_shift") == "global"
    assert iteration_mode(3, 0, 2, ("global", True), "lose_shift") == "global"
    assert iteration_mode(3, 0, 2, ("global", False), "lose_shift") == "local"
    assert iteration_mode(3, 0, 2, ("local", True), "lose_shift") == "local"
    assert iteration_mode(3, 0, 2, ("local", False), "lose_shift") == "global"
    assert iteration_mode(3, 0, 0, ("global", False), "lose_shift") == "global"  # local off
    res = refine_pose(np.array([1.8, 1.0, 1.1, -1.0]), "v", PoseViews(), UtilityOracle(),
                      config(seed=0, iterations=40, stop_after_unchanged=0))
    for (m0, d0), m1 in zip(zip(res.trace.modes, res.trace.duels), res.trace.modes[1:]):
        assert m1 == (m0 if d0.challenger_won else {"global": "local", "local": "global"}[m0])
    assert {"global", "local"} <= set(res.trace.modes)


def test_refinement_alternates_global_and_local_challengers():
    c = config(seed=0, iterations=30, stop_after_unchanged=0)
    c.local.schedule = "every"
    res = refine_pose(np.array([1.8, 1.0, 1.1, -1.0]), "v", PoseViews(), UtilityOracle(), c)
    assert res.trace.modes == ["global", "local"] * 15
    c = RefinementConfig().local
    for d, mode in zip(res.trace.duels, res.trace.modes):
        if mode == "local":
            assert np.linalg.norm(d.challenger[:3] - d.incumbent[:3]) <= c.max_radius_m + 1e-9
            assert abs(wrap_angle(d.challenger[3] - d.incumbent[3])) <= math.radians(c.max_rot_deg) + 1e-9


def test_local_end_game_reaches_the_top_sooner_than_algorithm1():
    # Over 6 seeds from a start 0.9 m and 110 deg off a narrow peak: the
    # iterations until the incumbent's utility first exceeds 0.9.
    def iters(algorithm, seed):
        c = config(seed=seed, iterations=80, stop_after_unchanged=0, algorithm=algorithm, max_offset_m=0.0)
        if algorithm == "algorithm1":
            c.trust_rot_deg = 30.0
        res = refine_pose(np.array([1.9, 2.1, 1.1, 2.7]), "v", PoseViews(), UtilityOracle(), c)
        u = [utility(p) for p in res.trace.incumbents]
        return next((i for i, v in enumerate(u) if v > 0.9), 10**6)

    ours = [iters("local_global", s) for s in range(6)]
    paper = [iters("algorithm1", s) for s in range(6)]
    assert max(ours) < 10**6, ours  # every run gets there
    assert np.median(ours) < np.median(paper), (ours, paper)


def test_stops_once_the_incumbent_survives_the_set_number_of_duels():
    res = refine_pose(np.array([1.8, 1.0, 1.1, -1.0]), "v", PoseViews(), NeverOracle(), config(stop_after_unchanged=7))
    assert len(res.trace.duels) == 7 and res.trace.stop_reason == STOP_UNCHANGED
    res = refine_pose(np.array([1.8, 1.0, 1.1, -1.0]), "v", PoseViews(), NeverOracle(),
                      config(stop_after_unchanged=0, iterations=20))
    assert len(res.trace.duels) == 20 and res.trace.stop_reason == STOP_ITERATIONS
    # Algorithm 1 always runs its iterations.
    res = refine_pose(np.array([1.8, 1.0, 1.1, -1.0]), "v", PoseViews(), NeverOracle(),
                      config(stop_after_unchanged=5, iterations=20, algorithm="algorithm1"))
    assert len(res.trace.duels) == 20 and set(res.trace.modes) == {"global"}


def test_stop_counts_consecutive_losses_only():
    class WinEvery5th:
        n = 0

        def prefer(self, a, b, description):
            self.n += 1
            return int(self.n % 5 == 0)

    res = refine_pose(np.array([1.8, 1.0, 1.1, -1.0]), "v", PoseViews(), WinEvery5th(),
                      config(stop_after_unchanged=5, iterations=40))
    assert len(res.trace.duels) == 40 and res.trace.stop_reason == STOP_ITERATIONS


def test_alternatives_are_dueled_first_and_the_better_one_is_refined(box_map):
    initial = np.array([0.8, 0.8, 1.2, -2.5])
    better = np.array([2.6, 1.4, 1.3, 0.7])  # near the peak, 1.9 m away
    blocked = np.array([2.0, 2.0, 1.0, 0.0])  # inside the pillar: skipped
    res = refine_pose(initial, "v", PoseViews(), UtilityOracle(), config(seed=0, iterations=20), box_map,
                      alternatives=[blocked, better])
    assert res.trace.modes[0] == "start" and res.trace.modes[1] != "start"
    assert np.array_equal(res.trace.duels[0].challenger, better) and res.trace.duels[0].challenger_won
    # The search bound now also holds around the winning start.
    assert utility(res.refined) >= utility(better)
    assert all(np.linalg.norm(d.challenger[:3] - better[:3]) <= 1.0 + 1e-9 for d in res.trace.duels[1:])
    off = refine_pose(initial, "v", PoseViews(), UtilityOracle(), config(seed=0, iterations=5, use_alternatives=False),
                      box_map, alternatives=[better])
    assert "start" not in off.trace.modes


def test_make_local_step_follows_the_config():
    assert make_local_step(RefinementConfig()) is None  # off by default
    assert make_local_step(config(algorithm="algorithm1")) is None
    c = config()
    c.local.every = 0
    assert make_local_step(c) is None
    loc = make_local_step(config())
    d = RefinementConfig().local
    assert loc.radius == d.radius_m and loc.rot_radius == pytest.approx(math.radians(d.rot_deg))


@pytest.mark.parametrize(
    "path,value,match",
    [
        ("algorithm", "turbo", "refinement.algorithm"),
        ("stop_after_unchanged", -1, "refinement.stop_after_unchanged"),
        ("local.every", -2, "refinement.local.every"),
        ("local.schedule", "sometimes", "refinement.local.schedule"),
        ("local.candidates", 0, "refinement.local.candidates"),
        ("local.radius_m", 0.8, "refinement.local.radius_m"),
        ("local.min_radius_m", 0.0, "refinement.local.radius_m"),
        ("local.rot_deg", 60.0, "refinement.local.rot_deg"),
        ("local.scales", [], "refinement.local.scales"),
        ("local.scales", [1.0, 2.0], "refinement.local.scales"),
        ("local.wins_to_grow", 0, "refinement.local.wins_to_grow"),
        ("local.losses_to_shrink", 0, "refinement.local.losses_to_shrink"),
    ],
)
def test_bad_local_search_config_names_the_field(path, value, match):
    c = config()
    obj = c
    *parents, leaf = path.split(".")
    for p in parents:
        obj = getattr(obj, p)
    setattr(obj, leaf, value)
    with pytest.raises(AcdcInputError, match=match):
        validate_config(c)
