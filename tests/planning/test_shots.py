"""Shots as constraints of the time-optimal program: each shot type's
segment geometry, heading and pitch, pace limits and the total duration,
all checked on the 1 kHz samples of the planned flight."""

import math

import numpy as np
import pytest

from acdc_drake.core.errors import AcdcInputError
from acdc_drake.core.waypoints import Waypoint
from acdc_drake.planning.checks import evaluate_limits
from acdc_drake.planning.config import PlannerConfig, ShotEntry, ShotGeometryConfig
from acdc_drake.planning.shots import ShotPlan, place_subject
from acdc_drake.planning.tour import plan_tour

SUBJECT = np.array([6.0, 1.5, 1.0])  # the middle of the empty room b


def _flight(shot_type, pace="slow", hold=1.0, config=None):
    wps = [
        Waypoint([2.6, 1.5, 1.4], np.radians(150.0), "table view"),
        Waypoint([5.0, 1.5, 1.2], 0.0, "kitchen", shot=ShotPlan(shot_type, pace, hold, subject=SUBJECT.copy())),
    ]
    return wps


def _small_room_config(**kw):
    # Room b is 4 x 3 m: an orbit there needs a radius below the default minimum.
    return PlannerConfig(shot_geometry=ShotGeometryConfig(orbit_radius_min_m=0.9), **kw)


@pytest.fixture(scope="module")
def flights(tmap):
    return {t: plan_tour(_flight(t), tmap, _small_room_config())
            for t in ("establishing", "orbit", "reveal", "dolly_in", "pan", "rise", "top_down")}


def test_an_orbit_the_room_has_no_space_for_is_flown_as_a_pan_and_says_so(tmap):
    plan = plan_tour(_flight("orbit"), tmap, PlannerConfig())  # radius >= 1.2 m: 0.3 m from the walls
    assert plan.shots[1]["flown_type"] == "pan"
    assert "no clear orbit" in plan.status


def _shot_samples(plan, k=1):
    s = plan.samples(1000.0)
    sh = plan.shots[k]
    m = (s["t"] >= sh["t_start"] - 1e-9) & (s["t"] <= sh["t_end"] + 1e-9)
    return s, m, sh


@pytest.mark.parametrize("shot_type", ["establishing", "orbit", "reveal", "dolly_in", "pan", "rise", "top_down"])
def test_every_shot_keeps_the_hard_limits_clearance_and_corridor(flights, scene, shot_type):
    plan = flights[shot_type]
    s = plan.samples(1000.0)
    assert s["violation_ratio"] == 0.0, s["ratios"]
    assert scene.signed_distance(s["position"]).min() >= 0.25
    # Every sample lies in its piece's corridor box, or at a clear rest point.
    breaks = plan.position.breaks
    k = np.clip(np.searchsorted(breaks, s["t"], side="right") - 1, 0, len(breaks) - 2)
    for piece in np.unique(k):
        pts = s["position"][k == piece]
        b = plan.piece_box[piece]
        if b < 0:
            assert np.ptp(pts, axis=0).max() < 1e-9  # a hold or a turn on the spot does not move
        else:
            assert plan.boxes[b].contains(pts, 1e-7).all()
    assert plan.shots[1]["flown_type"] == shot_type


def test_orbit_is_an_arc_around_the_subject_with_the_heading_locked_on_it(flights):
    s, m, sh = _shot_samples(flights["orbit"])
    p = s["position"][m]
    rel = p[:, :2] - SUBJECT[:2]
    angle = np.unwrap(np.arctan2(rel[:, 1], rel[:, 0]))
    assert abs(angle[-1] - angle[0]) >= math.radians(120.0) - 1e-6
    r = np.linalg.norm(rel, axis=1)
    assert r.min() >= sh["radius_m"] - 0.15 - 1e-6 and r.max() <= sh["radius_m"] + 0.15 + 1e-6
    to_subject = np.arctan2(-rel[:, 1], -rel[:, 0])
    err = np.angle(np.exp(1j * (s["yaw"][m] - to_subject)))
    assert np.abs(err).max() < 1e-6  # no drift between knots
    pitch = flights["orbit"].pitch.evaluate(s["t"][m])
    expect = math.atan2(SUBJECT[2] - p[0, 2], sh["radius_m"])
    assert np.allclose(pitch, expect, atol=1e-9)


@pytest.mark.parametrize("shot_type,toward", [("reveal", False), ("dolly_in", True)])
def test_reveal_and_dolly_move_straight_along_the_view_axis(flights, shot_type, toward):
    s, m, sh = _shot_samples(flights[shot_type])
    p = s["position"][m]
    a, b = p[0], p[-1]
    axis = (b - a) / np.linalg.norm(b - a)
    assert np.linalg.norm(b - a) >= 0.3 - 1e-6
    assert abs(axis[2]) < 1e-6 and abs(abs(axis[0]) - 1.0) < 1e-6  # along the heading (yaw 0: world x)
    off = (p - a) - np.outer((p - a) @ axis, axis)
    assert np.linalg.norm(off, axis=1).max() <= 0.15 + 1e-6
    assert np.allclose(s["yaw"][m], 0.0, atol=1e-9)
    d0, d1 = np.linalg.norm(a - SUBJECT), np.linalg.norm(b - SUBJECT)
    assert (d1 < d0) == toward


def test_pan_sweeps_yaw_in_place(flights):
    s, m, sh = _shot_samples(flights["pan"])
    assert np.ptp(s["position"][m], axis=0).max() < 1e-9
    assert np.ptp(s["yaw"][m]) >= math.radians(90.0) - 1e-6
    assert np.abs(s["yaw_rate"][m]).max() <= math.radians(30.0) + 1e-9


def test_rise_is_vertical(flights):
    s, m, sh = _shot_samples(flights["rise"])
    p = s["position"][m]
    assert np.ptp(p[:, 2]) >= 0.3 - 1e-6
    assert np.linalg.norm(p[:, :2] - p[0, :2], axis=1).max() <= 0.15 + 1e-6


def test_top_down_pitches_the_camera_straight_down_over_the_subject(flights):
    plan = flights["top_down"]
    s, m, sh = _shot_samples(plan)
    assert np.allclose(plan.pitch.evaluate(s["t"][m]), -math.pi / 2)
    assert np.allclose(s["position"][m][:, :2], SUBJECT[:2], atol=1e-6)
    assert s["position"][m][:, 2].min() > SUBJECT[2]
    # The gimbal tilts smoothly on the way there, within [-90, 0] deg.
    pitch = plan.pitch.evaluate(s["t"])
    assert pitch.min() >= -math.pi / 2 - 1e-12 and pitch.max() <= 1e-12


def test_hold_hovers_at_rest_for_the_hold_time(flights):
    s, m, sh = _shot_samples(flights["establishing"])
    assert sh["t_end"] - sh["t_start"] >= 1.0 - 1e-9
    assert np.abs(s["velocity"][m]).max() < 1e-9
    assert np.allclose(s["position"][m], [5.0, 1.5, 1.2], atol=1e-6)


def test_slow_pace_is_a_hard_limit_on_the_shot_and_the_flight_into_it(flights):
    for plan in flights.values():
        s, m, sh = _shot_samples(plan)
        into = s["t"] <= sh["t_end"]
        assert s["speed"][into].max() <= 0.6 + 1e-9
        assert np.abs(s["yaw_rate"][into]).max() <= math.radians(30.0) + 1e-9


def test_quick_pace_flies_faster_than_slow(tmap):
    slow = plan_tour(_flight("establishing", "slow"), tmap, PlannerConfig())
    quick = plan_tour(_flight("establishing", "quick"), tmap, PlannerConfig())
    assert quick.samples(1000.0)["speed"].max() > 0.9
    assert quick.duration < slow.duration


def test_pace_limits_are_in_the_1khz_check(flights):
    plan = flights["establishing"]
    tight = plan.piece_speed_max * 0.5
    s = evaluate_limits(plan.position, plan.model, plan.limits, 1000.0, yaw=plan.yaw,
                        piece_speed_max=tight, piece_acc_max=plan.piece_acc_max)
    assert s["ratios"]["speed"] > 0.5
    fast_yaw = evaluate_limits(plan.position, plan.model, plan.limits, 1000.0, yaw=plan.yaw,
                               piece_yaw_rate_max=np.full(len(plan.position.durations), 1e-3))
    assert fast_yaw["ratios"]["yaw_rate"] > 0


def test_total_duration_is_met_or_refused_with_the_shortest(tmap):
    free = plan_tour(_flight("pan"), tmap, PlannerConfig())
    target = math.ceil(free.duration) + 5.0
    timed = plan_tour(_flight("pan"), tmap, PlannerConfig(total_duration_s=target))
    assert timed.duration == pytest.approx(target, abs=1e-6)
    assert timed.samples(1000.0)["violation_ratio"] == 0.0
    with pytest.raises(AcdcInputError, match=r"shortest flight.*%.1f s" % free.duration):
        plan_tour(_flight("pan"), tmap, PlannerConfig(total_duration_s=free.duration * 0.5))


def test_hand_written_shot_list_in_the_config(tmap):
    wps = [Waypoint([2.6, 1.5, 1.4], np.radians(150.0)), Waypoint([6.5, 1.5, 1.4], 0.0)]
    plan = plan_tour(wps, tmap, PlannerConfig(shots=[ShotEntry("pan", "slow"), ShotEntry("close", "quick", 2.0)]))
    assert [s["flown_type"] for s in plan.shots] == ["pan", "close"]
    # At least the hold (a uniform slow-down to meet the limits between samples lengthens it a little).
    assert 2.0 - 1e-9 <= plan.shots[1]["t_end"] - plan.shots[1]["t_start"] <= 2.0 * 1.2
    with pytest.raises(AcdcInputError, match="planning.shots lists 1 shots for 2 waypoints"):
        plan_tour(wps, tmap, PlannerConfig(shots=[ShotEntry("pan")]))
    with pytest.raises(AcdcInputError, match=r"planning.shots\[0\].*spin"):
        plan_tour(wps, tmap, PlannerConfig(shots=[ShotEntry("spin"), ShotEntry("close")]))


def test_subject_is_placed_from_the_map_along_the_view(tmap):
    # Looking at the table of room a (centre (1.2, 2.2), top at 0.75 m) from above and behind it.
    p = np.array([2.6, 1.5, 1.2])
    yaw = math.atan2(2.2 - 1.5, 1.2 - 2.6)
    s = place_subject(tmap, p, yaw, pitch=-0.5)
    # The middle of the table, not the near edge the rays meet.
    assert np.linalg.norm(s[:2] - [1.2, 2.2]) < 0.15
    assert s[2] < 0.75
    # Seen from the side, off-centre in the view: still its middle.
    side = place_subject(tmap, np.array([1.2, 0.6, 1.3]), math.radians(80.0), pitch=-0.4)
    assert np.linalg.norm(side[:2] - [1.2, 2.2]) < 0.15


def test_heading_exports_as_the_controller_sees_it(flights, tmp_path):
    import json

    from acdc_drake.planning.export import write_json

    plan = flights["orbit"]
    pp = plan.yaw_trajectory()
    t = np.linspace(0, plan.duration, 301)
    assert np.allclose([pp.value(x)[0, 0] for x in t], plan.yaw.evaluate(t), atol=2e-3)
    data = json.loads(write_json(tmp_path / "t.json", plan.position, plan.yaw, plan.model).read_text())
    c = np.array(data["yaw"]["coefficients"])
    breaks = np.array(data["yaw"]["breaks"])
    k = np.clip(np.searchsorted(breaks, t, side="right") - 1, 0, len(c) - 1)
    tau = t - breaks[k]
    y = c[k, 0] + c[k, 1] * tau + c[k, 2] * tau**2 + c[k, 3] * tau**3
    assert np.allclose(y, [pp.value(x)[0, 0] for x in t], atol=1e-9)


def test_a_subject_off_the_view_centre_is_placed_along_the_bearing_refinement_found(tmap):
    # The table of room a lies far to one side of the view, outside the rays
    # around the centre; along the bearing where the refinement's encoder
    # saw it, it is found.
    from acdc_drake.core.camera import camera_rotation

    p, table = np.array([3.0, 1.0, 1.3]), np.array([1.2, 2.2, 0.5])
    to_table = math.atan2(table[1] - p[1], table[0] - p[0])
    for turn in (0.7,):  # 40 deg: the whole table beyond the rays around the centre
        yaw = to_table + turn
        d_C = camera_rotation(yaw, 0.0).T @ (table - p)
        assert d_C[2] > 0
        bearing = [0.5 + 0.5 * d_C[0] / d_C[2], 0.5 + 0.5 * d_C[1] / (0.75 * d_C[2])]  # 90 deg wide, 4:3
        assert 0.0 < bearing[0] < 0.2 or 0.8 < bearing[0] < 1.0, bearing
        centred = place_subject(tmap, p, yaw)
        found = place_subject(tmap, p, yaw, bearing=bearing)
        assert np.linalg.norm(found[:2] - [1.2, 2.2]) < 0.15, found
        assert np.linalg.norm(centred[:2] - [1.2, 2.2]) > 0.5, centred
