"""Keeping what a person excluded out of the camera between shots.

"Everything except the bathrooms" leaves the bathrooms out of the shot
list, but a transition that passes an open bathroom door with the camera
turned towards it still films the bathroom.  The planner is given points
inside the excluded places (where the scan camera stood in them, and the
floor below), and the heading of every transition is bent where the
camera would see one of them: at the transition's knots, the heading
nearest the one planned that sees none is pinned, and the spline is
rebuilt.  Visibility is judged on the traversability map (the scan's
reconstruction): a point is seen when it lies inside the field of view
(with a margin) and no occupied voxel lies on the ray to it.  Shots keep
their headings: what a shot frames is the refinement's choice.
"""

from __future__ import annotations

import math

import numpy as np

from acdc_drake.planning.heading import HeadingProfile, _wrap
from acdc_drake.planning.shots import ray_depths

# Degrees added to the field of view on every side: the spline between
# pinned knots, and the tracker, wander a little off the planned heading.
VIEW_MARGIN_DEG = 6.0
# Farther than this an excluded room is too small in the frame to matter.
MAX_RANGE_M = 8.0
SAMPLE_PERIOD_S = 0.1
CANDIDATE_STEP_DEG = 6.0


def visible_bearings(tmap, position, points, pitch: float, fov_x_deg: float, aspect: float,
                     margin_deg: float = VIEW_MARGIN_DEG) -> np.ndarray:
    """Bearings (world yaw, rad) of the points a camera at `position` with
    this pitch could see at some heading: inside the vertical field of view
    and range, with a clear line of sight through the map."""
    p = np.asarray(position, float)
    d = np.asarray(points, float) - p[None, :]
    dist = np.linalg.norm(d, axis=1)
    horiz = np.linalg.norm(d[:, :2], axis=1)
    half_v = math.atan(math.tan(math.radians(fov_x_deg) / 2) * aspect) + math.radians(margin_deg)
    elevation = np.arctan2(d[:, 2], np.maximum(horiz, 1e-9))
    near = (dist > 0.05) & (dist < MAX_RANGE_M) & (np.abs(elevation - pitch) <= half_v)
    if not near.any():
        return np.zeros(0)
    dirs = d[near] / dist[near, None]
    depth = ray_depths(tmap, p, dirs, MAX_RANGE_M)
    clear = depth >= dist[near] - tmap.resolution
    return np.arctan2(d[near][clear, 1], d[near][clear, 0])


def seen_at(bearings: np.ndarray, yaw: float, fov_x_deg: float, margin_deg: float = VIEW_MARGIN_DEG) -> int:
    """How many of the bearings fall inside the horizontal field of view."""
    if len(bearings) == 0:
        return 0
    half = math.radians(fov_x_deg / 2 + margin_deg)
    return int(np.sum(np.abs(_wrap(bearings - yaw)) <= half))


def heading_out_of_view(bearings: np.ndarray, yaw: float, fov_x_deg: float) -> float:
    """The heading nearest `yaw` that sees none of the bearings (the one
    seeing fewest when every heading sees some)."""
    steps = np.radians(np.arange(0.0, 180.0 + 1e-9, CANDIDATE_STEP_DEG))
    best, best_count = yaw, seen_at(bearings, yaw, fov_x_deg)
    for s in steps[1:]:
        if best_count == 0:
            break
        for cand in (yaw + s, yaw - s):
            c = seen_at(bearings, cand, fov_x_deg)
            if c < best_count:
                best, best_count = cand, c
    return float(best)


def look_away_knots(traj, modes: list, yaw_knots: dict, tmap, points, pitch_of_time=None, fov_x_deg: float = 90.0,
                    aspect: float = 0.75, max_knots: int = 12) -> tuple[dict, int]:
    """Yaw knots for HeadingProfile that keep `points` out of view on the
    transitions (pieces in "spline" mode), and how many knots were pinned.

    Knots go at the boundaries inside runs of transition pieces, nearest in
    time to a sample that sees an excluded point; the run's ends stay as
    the neighbouring shots need them."""
    knots = dict(yaw_knots)
    if points is None or len(points) == 0:
        return knots, 0
    breaks = traj.breaks
    K = len(modes)
    free = np.array([i for i in range(1, K) if modes[i - 1][0] == "spline" and modes[i][0] == "spline"
                     and i not in yaw_knots], int)
    spline_spans = [(breaks[i], breaks[i + 1]) for i in range(K) if modes[i][0] == "spline"]
    if not len(free) or not spline_spans:
        return knots, 0
    times = np.unique(np.concatenate([np.arange(a, b, SAMPLE_PERIOD_S) for a, b in spline_spans]))
    positions = traj.evaluate(times, 0)
    pitch = pitch_of_time(times) if pitch_of_time is not None else np.zeros(len(times))
    bearings = [visible_bearings(tmap, p, points, float(th), fov_x_deg, aspect) for p, th in zip(positions, pitch)]
    if not any(len(b) for b in bearings):
        return knots, 0

    def bad_samples(trial: dict, span=(-np.inf, np.inf)) -> list[int]:
        inside = np.flatnonzero((times >= span[0]) & (times <= span[1]))
        heading = HeadingProfile(traj, modes, trial).evaluate(times[inside])
        return [int(j) for j, y in zip(inside, heading) if seen_at(bearings[j], y, fov_x_deg)]

    def run_span(i: int) -> tuple[float, float]:
        """The times of the run of transition pieces around boundary i."""
        a, b = i - 1, i
        while a > 0 and modes[a - 1][0] == "spline":
            a -= 1
        while b < K - 1 and modes[b + 1][0] == "spline":
            b += 1
        return breaks[a], breaks[b + 1]

    candidates = np.radians(np.arange(-180.0, 180.0, CANDIDATE_STEP_DEG))
    pinned, tried = 0, set()
    bad = bad_samples(knots)
    while bad and pinned < max_knots:
        # The transition knot nearest a bad sample, not yet tried.
        pick = None
        for j in bad:
            near = [int(i) for i in free[np.argsort(np.abs(breaks[free] - times[j]))]
                    if int(i) not in knots and int(i) not in tried and abs(breaks[i] - times[j]) <= 4.0]
            if near:
                pick = near[0]
                break
        if pick is None:
            break
        tried.add(pick)
        span = run_span(pick)
        before = len(bad_samples(knots, span))
        y_now = float(HeadingProfile(traj, modes, knots).evaluate(np.array([breaks[pick]]))[0])
        # Every heading at the knot, judged by the samples of its whole
        # transition: the way round matters as much as the knot (turning
        # back past the doorway to reach the next shot films it again).
        best = None
        for c in candidates:
            trial = dict(knots)
            trial[pick] = float(y_now + _wrap(c - y_now))
            score = (len(bad_samples(trial, span)), abs(float(_wrap(c - y_now))))
            if best is None or score < best[0]:
                best = (score, trial)
        if best[0][0] < before:
            knots = best[1]
            pinned += 1
            bad = bad_samples(knots)
    return knots, pinned
