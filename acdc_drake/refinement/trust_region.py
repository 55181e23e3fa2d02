"""Trust-region candidate sampling around the incumbent (Algorithm 1).

Translation offsets are r * u with u uniform on the unit sphere and r uniform
in [0, radius] (the paper's sampling, denser near the incumbent than a
volume-uniform ball); rotation offsets come from the space (yaw uniform in
[-rot, rot]).  Coordinates are clamped to the box bounds (z for camera
poses).  Candidates rejected by the feasibility test (collision or closer
than the safety margin to an obstacle) are resampled.
"""

from __future__ import annotations

from typing import Callable

import numpy as np

from acdc_drake.core.errors import AcdcInputError


def clearance_feasibility(tmap, safety_margin_m: float) -> Callable[[np.ndarray], np.ndarray]:
    """Feasibility test from a traversability map: in a free voxel and at
    least `safety_margin_m` from the nearest obstacle."""

    def feasible(positions: np.ndarray) -> np.ndarray:
        return tmap.is_free(positions) & (tmap.clearance(positions) >= safety_margin_m)

    return feasible


def within_offset(
    feasible: Callable[[np.ndarray], np.ndarray] | None, anchor: np.ndarray, max_offset_m: float
) -> Callable[[np.ndarray], np.ndarray]:
    """`feasible` (or everything) and at most `max_offset_m` from `anchor`
    (a position, or several as rows: from the nearest)."""
    anchors = np.atleast_2d(np.asarray(anchor, dtype=float))

    def test(positions: np.ndarray) -> np.ndarray:
        gap = np.linalg.norm(positions[:, None, :] - anchors[None, :, :], axis=2).min(axis=1)
        near = gap <= max_offset_m
        return near if feasible is None else feasible(positions) & near

    return test


class TrustRegionSampler:
    def __init__(
        self,
        space,
        radius: float,
        rot_radius: float,
        lower: np.ndarray | None = None,
        upper: np.ndarray | None = None,
        feasible: Callable[[np.ndarray], np.ndarray] | None = None,
        tilt_radius: float = 0.0,
        max_rounds: int = 50,
        shrink_per_win: float = 1.0,
        min_radius: float | None = None,
        min_rot_radius: float | None = None,
    ):
        self.space = space
        self.radius = float(radius)
        self.rot_radius = float(rot_radius)
        self.tilt_radius = float(tilt_radius)
        d = space.trans_dims
        self.lower = np.full(d, -np.inf) if lower is None else np.asarray(lower, dtype=float)
        self.upper = np.full(d, np.inf) if upper is None else np.asarray(upper, dtype=float)
        self.feasible = feasible
        self.max_rounds = int(max_rounds)
        self.rejected = 0  # running count, for diagnostics
        # Contraction after won duels (1.0: the fixed region of Algorithm 1).
        self.shrink_per_win = float(shrink_per_win)
        self.min_radius = self.radius if min_radius is None else min(float(min_radius), self.radius)
        self.min_rot_radius = self.rot_radius if min_rot_radius is None else min(float(min_rot_radius), self.rot_radius)

    def record_duel(self, challenger_won: bool) -> None:
        """After a won duel, shrink the radius and the rotation half-width by
        `shrink_per_win`, not below their minimums; a lost duel changes nothing."""
        if challenger_won and self.shrink_per_win < 1.0:
            self.radius = max(self.min_radius, self.radius * self.shrink_per_win)
            self.rot_radius = max(self.min_rot_radius, self.rot_radius * self.shrink_per_win)

    def _draw(self, center: np.ndarray, count: int, rng: np.random.Generator, radius: float, rot_radius: float,
              tilt_radius: float) -> np.ndarray:
        d = self.space.trans_dims
        u = rng.standard_normal((count, d))
        u /= np.linalg.norm(u, axis=1, keepdims=True)
        r = rng.uniform(0.0, radius, size=(count, 1))
        X = np.repeat(center[None, :], count, axis=0)
        X[:, :d] = np.clip(center[:d] + r * u, self.lower, self.upper)
        return self.space.perturb_rotation(X, rot_radius, tilt_radius, rng)

    def sample(self, center: np.ndarray, count: int, rng: np.random.Generator, scale: tuple | None = None) -> np.ndarray:
        """`count` feasible candidates around `center` (fewer only when the
        trust region is almost entirely blocked; none raises).  `scale`
        (radius, rotation half-width, tilt half-width) overrides the trust
        region's own for this draw (the local candidates)."""
        center = np.asarray(center, dtype=float)
        radius, rot, tilt = (self.radius, self.rot_radius, self.tilt_radius) if scale is None else scale
        kept: list[np.ndarray] = []
        have = 0
        for _ in range(self.max_rounds):
            X = self._draw(center, count - have, rng, radius, rot, tilt)
            if self.feasible is not None:
                ok = self.feasible(self.space.trans(X)[:, :3])
                self.rejected += int((~ok).sum())
                X = X[ok]
            kept.append(X)
            have += len(X)
            if have >= count:
                break
        if have == 0:
            raise AcdcInputError(
                f"no collision-free candidate within {radius:.2f} m of pose "
                f"{np.round(center, 3).tolist()}: move the waypoint away from obstacles "
                "or lower refinement.safety_margin_m"
            )
        return np.vstack(kept)[:count]


class LocalStep:
    """Step size of the local candidates, adapted to the duels they win and
    lose (TuRBO's success / failure counters, Eriksson et al. 2019, applied
    to the local draw only): after `wins_to_grow` consecutive local wins the
    step doubles, after `losses_to_shrink` consecutive local losses it
    halves, within [min, max].  The global trust region never shrinks, so a
    search that still faces away keeps its wide draw however the local one
    goes.

    Successive local iterations cycle through `scales` (factors of the
    step): a Thompson draw over a smooth posterior nearly always picks the
    farthest candidate along its sampled slope, so one draw over mixed
    scales would behave like the largest scale alone.  Within an iteration,
    a third of the candidates turn only, a third move only and a third do
    both: near the top, turning the right way a few degrees improves the
    view while the same turn plus a random step rarely does."""

    def __init__(self, radius: float, rot_radius: float, min_radius: float, min_rot_radius: float,
                 max_radius: float, max_rot_radius: float, scales=(1.0, 0.5, 0.25),
                 wins_to_grow: int = 2, losses_to_shrink: int = 3, tilt_ratio: float = 0.0):
        self.radius, self.rot_radius = float(radius), float(rot_radius)
        self.min_radius, self.min_rot_radius = float(min_radius), float(min_rot_radius)
        self.max_radius, self.max_rot_radius = float(max_radius), float(max_rot_radius)
        self.scales = tuple(float(s) for s in scales)
        self.wins_to_grow, self.losses_to_shrink = int(wins_to_grow), int(losses_to_shrink)
        self.tilt_ratio = float(tilt_ratio)
        self.wins = self.losses = 0
        self.draws = 0  # local iterations so far (selects the scale)

    def record(self, won: bool) -> None:
        if won:
            self.wins, self.losses = self.wins + 1, 0
            if self.wins >= self.wins_to_grow:
                self._resize(2.0)
                self.wins = 0
        else:
            self.wins, self.losses = 0, self.losses + 1
            if self.losses >= self.losses_to_shrink:
                self._resize(0.5)
                self.losses = 0

    def _resize(self, factor: float) -> None:
        self.radius = float(np.clip(self.radius * factor, self.min_radius, self.max_radius))
        self.rot_radius = float(np.clip(self.rot_radius * factor, self.min_rot_radius, self.max_rot_radius))

    def current_scale(self) -> float:
        return self.scales[self.draws % len(self.scales)]

    def sample(self, sampler: TrustRegionSampler, center: np.ndarray, count: int, rng: np.random.Generator) -> np.ndarray:
        """`count` feasible candidates around `center` at this iteration's
        scale: turning only, moving only, both (the sampler's bounds and
        feasibility test apply)."""
        s = self.current_scale()
        self.draws += 1
        r, rot = s * self.radius, s * self.rot_radius
        kinds = ((0.0, rot), (r, 0.0), (r, rot))
        share = np.diff(np.round(np.linspace(0, count, len(kinds) + 1)).astype(int))
        parts = [sampler.sample(center, int(n), rng, scale=(kr, krot, self.tilt_ratio * krot))
                 for (kr, krot), n in zip(kinds, share) if n > 0]
        return np.vstack(parts)
