"""Dueling Thompson sampling: determinism, progress on a known utility, errors."""

import numpy as np
import pytest

from acdc_drake.core.errors import AcdcInputError
from acdc_drake.refinement.config import RefinementConfig
from acdc_drake.refinement.oracles import View
from acdc_drake.refinement.refiner import refine_pose, validate_config
from acdc_drake.refinement.spaces import wrap_angle

TARGET = np.array([2.5, 1.5, 1.3, 0.8])


def utility(p):
    d2 = np.sum((p[:3] - TARGET[:3]) ** 2)
    return np.exp(-d2 / (2 * 0.5**2)) * np.exp(3.0 * (np.cos(p[3] - TARGET[3]) - 1))


class PoseViews:
    """Stands in for the renderer: the 'image' carries the pose."""

    def __init__(self):
        self.renders = 0

    def render(self, pose):
        self.renders += 1
        return View(np.zeros((4, 4, 3), np.uint8), None, np.array(pose, dtype=float))


class UtilityOracle:
    def score(self, view, description):
        return utility(view.pose)

    def prefer(self, a, b, description):
        return int(self.score(b, description) > self.score(a, description))


def config(**kw):
    c = RefinementConfig(iterations=40, progress=False)
    for k, v in kw.items():
        setattr(c, k, v)
    return c


def run(seed, tmap=None, initial=(1.4, 2.7, 1.0, -2.0), **kw):
    return refine_pose(np.array(initial), "a view", PoseViews(), UtilityOracle(), config(seed=seed, **kw), tmap)


def test_deterministic_by_seed(box_map):
    a, b, c = run(3, box_map), run(3, box_map), run(4, box_map)
    assert np.array_equal(a.refined, b.refined)
    assert [d.challenger_won for d in a.trace.duels] == [d.challenger_won for d in b.trace.duels]
    assert not np.array_equal(a.refined, c.refined)


def test_improves_a_known_utility_and_stays_safe(box_map):
    # The start is 1.65 m and 160 deg from the peak, where the utility is
    # 1e-5: over five seeds every run must climb most of the way and the
    # typical run nearly to the top (one seed alone says little).  The peak
    # lies beyond the default max_offset_m, so the bound is off here.
    gains = []
    for seed in range(5):
        res = run(seed, box_map, iterations=60, max_offset_m=0.0)
        gains.append(utility(res.refined) - utility(res.initial))
        path = np.array(res.trace.incumbents)
        assert np.all(box_map.clearance(path[:, :3]) >= 0.25)
        # the incumbent is rendered once while it is kept, the challenger every time
        assert res.renders <= 60 + 1 + sum(d.challenger_won for d in res.trace.duels)
    assert min(gains) > 0.4, gains
    assert np.median(gains) > 0.8, gains


def test_incumbent_utility_never_drops_with_a_noise_free_oracle():
    res = run(1, iterations=30)
    u = [utility(p) for p in res.trace.incumbents]
    assert all(b >= a for a, b in zip(u, u[1:]))


def test_initial_pose_in_collision_is_a_clear_error(box_map):
    with pytest.raises(AcdcInputError, match="in collision"):
        run(0, box_map, initial=(2.0, 2.0, 1.0, 0.0))  # inside the pillar
    with pytest.raises(AcdcInputError, match="finite"):
        run(0, box_map, initial=(np.nan, 2.0, 1.0, 0.0))


def test_six_dof_mode_runs():
    from acdc_drake.refinement.spaces import SixDofPoseSpace

    init = SixDofPoseSpace.from_xyz_ypr(2.0, 1.0, 1.2, 0.0)

    class YawOracle(UtilityOracle):
        def score(self, view, description):
            from acdc_drake.core.camera import pose_from_transform

            x, y, z, yaw, pitch, roll = pose_from_transform(SixDofPoseSpace.to_transform(view.pose))
            return utility(np.array([x, y, z, yaw])) - abs(roll)

    res = refine_pose(init, "a view", PoseViews(), YawOracle(), config(six_dof=True, iterations=25, seed=0))
    assert YawOracle().score(View(None, None, res.refined), "") > YawOracle().score(View(None, None, init), "")
    assert np.linalg.norm(res.refined[3:]) == pytest.approx(1.0)


@pytest.mark.parametrize(
    "field,value,match",
    [("iterations", 0, "iterations"), ("trust_radius_m", -1.0, "trust_radius_m"), ("z_min_m", 5.0, "z_min_m")],
)
def test_bad_config_names_the_field(field, value, match):
    with pytest.raises(AcdcInputError, match=match):
        validate_config(config(**{field: value}))


@pytest.mark.parametrize(
    "field,value,match",
    [("height_weight", -0.1, "oracle.height_weight"), ("eye_level_min_m", 2.0, "oracle.eye_level_min_m")],
)
def test_bad_oracle_height_config_names_the_field(field, value, match):
    c = config()
    setattr(c.oracle, field, value)
    with pytest.raises(AcdcInputError, match=match):
        validate_config(c)


def test_candidates_stay_within_max_offset_of_the_start(box_map):
    # The peak is 1.65 m away; with a 0.6 m bound the search must stop at the bound.
    res = run(0, box_map, iterations=40, max_offset_m=0.6)
    path = np.array(res.trace.incumbents)
    start = np.array((1.4, 2.7, 1.0))
    assert np.all(np.linalg.norm(path[:, :3] - start, axis=1) <= 0.6 + 1e-9)
    assert np.all(np.linalg.norm(np.array([d.challenger[:3] for d in res.trace.duels]) - start, axis=1) <= 0.6 + 1e-9)
    assert utility(res.refined) > utility(res.initial)
    unbounded = run(0, box_map, iterations=40, max_offset_m=0.0)
    assert np.max(np.linalg.norm(np.array(unbounded.trace.incumbents)[:, :3] - start, axis=1)) > 0.6


def test_bad_offset_and_supersample_name_the_field():
    with pytest.raises(AcdcInputError, match="max_offset_m"):
        validate_config(config(max_offset_m=-1.0))
    with pytest.raises(AcdcInputError, match="render_supersample"):
        validate_config(config(render_supersample=0))


def test_trust_region_contraction_narrows_the_challengers(box_map):
    # With contraction, challengers after the first few wins lie within the
    # floor sizes of the incumbent; the fixed region keeps drawing far ones.
    res = run(0, box_map, iterations=40, trust_shrink_per_win=0.5, trust_radius_min_m=0.2, trust_rot_min_deg=10.0,
              algorithm="algorithm1")
    wins = np.cumsum([d.challenger_won for d in res.trace.duels])
    late = [d for d, w in zip(res.trace.duels, np.concatenate([[0], wins[:-1]])) if w >= 4]
    assert late, "the search won fewer than 4 duels"
    steps = [np.linalg.norm(d.challenger[:3] - d.incumbent[:3]) for d in late]
    turns = [abs(np.degrees(wrap_angle(d.challenger[3] - d.incumbent[3]))) for d in late]
    assert max(steps) <= 0.2 + 1e-9 and max(turns) <= 10.0 + 1e-9
    fixed = run(0, box_map, iterations=40, algorithm="algorithm1")
    assert max(np.linalg.norm(d.challenger[:3] - d.incumbent[:3]) for d in fixed.trace.duels[20:]) > 0.2


@pytest.mark.parametrize(
    "kw,match",
    [(dict(trust_shrink_per_win=0.0), "trust_shrink_per_win"), (dict(trust_shrink_per_win=1.5), "trust_shrink_per_win"),
     (dict(trust_shrink_per_win=0.8, trust_radius_min_m=2.0), "trust_radius_min_m"),
     (dict(trust_shrink_per_win=0.8, trust_rot_min_deg=120.0), "trust_rot_min_deg")],
)
def test_bad_contraction_config_names_the_field(kw, match):
    with pytest.raises(AcdcInputError, match=match):
        validate_config(config(**kw))
    validate_config(config(**{k: v for k, v in kw.items() if k != "trust_shrink_per_win"}))  # fixed region: mins unused


def test_orbit_waypoints_keep_the_retrieved_pose_unless_asked(box_map):
    from acdc_drake.refinement.dts import STOP_NOT_REFINED

    views = PoseViews()
    start = np.array([1.4, 2.7, 1.0, -2.0])
    res = refine_pose(start, "a view", views, UtilityOracle(), config(seed=0), box_map, shot_type="orbit")
    assert np.array_equal(res.refined, start) and res.trace.stop_reason == STOP_NOT_REFINED
    assert res.renders == 0 and views.renders == 0 and not res.trace.duels
    # Other shot types, or an empty list, refine as usual.
    moved = refine_pose(start, "a view", PoseViews(), UtilityOracle(), config(seed=0, unrefined_shot_types=[]),
                        box_map, shot_type="orbit")
    assert len(moved.trace.duels) > 0 and not np.array_equal(moved.refined, start)
    with pytest.raises(AcdcInputError, match="unrefined_shot_types"):
        validate_config(config(unrefined_shot_types=["orbit", ""]))
