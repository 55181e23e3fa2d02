"""Rectangular-tunnel corridor: one oriented box per polyline segment.

Each box has axes (t, n, b): t along the segment, n horizontal and normal
to it, b = t x n.  It starts as the segment itself and grows face by face,
in steps of half a voxel, while every point of the box stays at least
`radius` from every occupied voxel centre (an exact point-to-box distance
against the map's surface voxels).  With radius = delta_safe + the
half-diagonal of a voxel, every point of the box is at least delta_safe
from the obstacles the map rasterised (an obstacle surface point lies
within a voxel half-diagonal of an occupied centre).  Boxes may extend past
their segment's ends, so consecutive boxes share a volume around their
common vertex, and any curve inside the union of boxes is collision-free.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from acdc_drake.planning.astar import ObstacleSurface
from acdc_drake.planning.sets import HPolytope


@dataclass
class Box:
    """Oriented box: origin + R @ u for u in [lo, hi] (local t, n, b)."""

    origin: np.ndarray
    R: np.ndarray  # columns t, n, b
    lo: np.ndarray
    hi: np.ndarray

    @property
    def center(self) -> np.ndarray:
        return self.origin + self.R @ (0.5 * (self.lo + self.hi))

    @property
    def half_extents(self) -> np.ndarray:
        return 0.5 * (self.hi - self.lo)

    def to_local(self, points) -> np.ndarray:
        return (np.atleast_2d(points) - self.origin) @ self.R

    def distance(self, points) -> np.ndarray:
        """Distance (m) from points to the box (0 inside)."""
        u = self.to_local(points)
        d = np.maximum(np.maximum(self.lo - u, u - self.hi), 0.0)
        return np.linalg.norm(d, axis=1)

    def contains(self, points, tol: float = 1e-9) -> np.ndarray:
        u = self.to_local(points)
        return np.all((u >= self.lo - tol) & (u <= self.hi + tol), axis=1)

    def polytope(self) -> HPolytope:
        A = np.vstack([self.R.T, -self.R.T])
        b = np.concatenate([self.hi + self.R.T @ self.origin, -(self.lo + self.R.T @ self.origin)])
        return HPolytope(A=A, b=b, center=self.center)

    def corners(self) -> np.ndarray:
        c = np.array([[x, y, z] for x in (0, 1) for y in (0, 1) for z in (0, 1)], dtype=float)
        u = self.lo + c * (self.hi - self.lo)
        return self.origin + u @ self.R.T


def segment_frame(a, b) -> np.ndarray:
    t = np.asarray(b, float) - np.asarray(a, float)
    t /= np.linalg.norm(t)
    n = np.cross([0.0, 0.0, 1.0], t)
    if np.linalg.norm(n) < 1e-3:  # vertical segment
        n = np.cross([1.0, 0.0, 0.0], t)
    n /= np.linalg.norm(n)
    return np.column_stack([t, n, np.cross(t, n)])


def grow_box(a, b, surface: ObstacleSurface, radius: float, step: float, max_half_width: float,
             max_end_extension: float) -> Box:
    """The box around segment ab grown face by face while it keeps `radius`
    from the surface voxels.  The segment itself must be clear."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    R = segment_frame(a, b)
    L = float(np.linalg.norm(b - a))
    box = Box(origin=a, R=R, lo=np.zeros(3), hi=np.array([L, 0.0, 0.0]))
    reach = 0.5 * L + max_end_extension + np.sqrt(2.0) * max_half_width + radius + step
    pts = surface.near(0.5 * (a + b), reach)
    if len(pts) and box.distance(pts).min() < radius:
        raise ValueError("segment is not clear of obstacles")
    limits_lo = np.array([-max_end_extension, -max_half_width, -max_half_width])
    limits_hi = np.array([L + max_end_extension, max_half_width, max_half_width])
    # Cross-section faces first (they make the corridor wide), then the ends.
    faces = [(1, +1), (1, -1), (2, +1), (2, -1), (0, +1), (0, -1)]
    active = set(faces)
    while active:
        for axis, sign in faces:
            if (axis, sign) not in active:
                continue
            trial = Box(box.origin, R, box.lo.copy(), box.hi.copy())
            if sign > 0:
                trial.hi[axis] = min(trial.hi[axis] + step, limits_hi[axis])
                at_limit = trial.hi[axis] >= limits_hi[axis]
            else:
                trial.lo[axis] = max(trial.lo[axis] - step, limits_lo[axis])
                at_limit = trial.lo[axis] <= limits_lo[axis]
            if len(pts) == 0 or trial.distance(pts).min() >= radius:
                box = trial
                if at_limit:
                    active.discard((axis, sign))
            else:
                active.discard((axis, sign))
    return box


def build_corridor(polyline: np.ndarray, surface: ObstacleSurface, radius: float, step: float,
                   max_half_width: float = 1.0, max_end_extension: float = 0.3) -> list[Box]:
    """One grown box per segment of `polyline` (N, 3)."""
    pts = np.asarray(polyline, dtype=float)
    return [grow_box(pts[i], pts[i + 1], surface, radius, step, max_half_width, max_end_extension)
            for i in range(len(pts) - 1)]
