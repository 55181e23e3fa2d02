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

from acdc_drake.errors import AcdcInputError


def clearance_feasibility(tmap, safety_margin_m: float) -> Callable[[np.ndarray], np.ndarray]:
    """Feasibility test from a traversability map: in a free voxel and at
    least `safety_margin_m` from the nearest obstacle."""

    def feasible(positions: np.ndarray) -> np.ndarray:
        return tmap.is_free(positions) & (tmap.clearance(positions) >= safety_margin_m)

    return feasible


def within_offset(
    feasible: Callable[[np.ndarray], np.ndarray] | None, anchor: np.ndarray, max_offset_m: float
) -> Callable[[np.ndarray], np.ndarray]:
    """`feasible` (or everything) and at most `max_offset_m` from `anchor`."""

    def test(positions: np.ndarray) -> np.ndarray:
        near = np.linalg.norm(positions - anchor, axis=1) <= max_offset_m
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

    def _draw(self, center: np.ndarray, count: int, rng: np.random.Generator) -> np.ndarray:
        d = self.space.trans_dims
        u = rng.standard_normal((count, d))
        u /= np.linalg.norm(u, axis=1, keepdims=True)
        r = rng.uniform(0.0, self.radius, size=(count, 1))
        X = np.repeat(center[None, :], count, axis=0)
        X[:, :d] = np.clip(center[:d] + r * u, self.lower, self.upper)
        return self.space.perturb_rotation(X, self.rot_radius, self.tilt_radius, rng)

    def sample(self, center: np.ndarray, count: int, rng: np.random.Generator) -> np.ndarray:
        """`count` feasible candidates around `center` (fewer only when the
        trust region is almost entirely blocked; none raises)."""
        center = np.asarray(center, dtype=float)
        kept: list[np.ndarray] = []
        have = 0
        for _ in range(self.max_rounds):
            X = self._draw(center, count - have, rng)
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
                f"no collision-free candidate within {self.radius:.2f} m of pose "
                f"{np.round(center, 3).tolist()}: move the waypoint away from obstacles "
                "or lower refinement.safety_margin_m"
            )
        return np.vstack(kept)[:count]
