"""Convex sets the planner constrains the trajectory to.

`HPolytope` is {p : A p <= b, A_eq p = b_eq}: gate polygons (a plane plus
edge half-planes), tunnel prisms and corridor boxes.  `Ball` is a
tolerance ball (a "SingleBall" gate, a waypoint tolerance).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np


@dataclass
class HPolytope:
    A: np.ndarray  # (F, 3)
    b: np.ndarray  # (F,)
    A_eq: np.ndarray = field(default_factory=lambda: np.zeros((0, 3)))
    b_eq: np.ndarray = field(default_factory=lambda: np.zeros(0))
    center: np.ndarray = field(default_factory=lambda: np.zeros(3))  # a point inside

    def contains(self, p, tol: float = 1e-9) -> np.ndarray:
        p = np.atleast_2d(p)
        ok = np.all(p @ self.A.T <= self.b + tol, axis=1)
        if len(self.b_eq):
            ok &= np.all(np.abs(p @ self.A_eq.T - self.b_eq) <= max(tol, 1e-6), axis=1)
        return ok


@dataclass
class Ball:
    center: np.ndarray
    radius: float

    def contains(self, p, tol: float = 1e-9) -> np.ndarray:
        p = np.atleast_2d(p)
        return np.linalg.norm(p - self.center, axis=1) <= self.radius + tol


def polygon_in_plane(vertices: np.ndarray) -> HPolytope:
    """The planar convex polygon with these (ordered or not) 3-D vertices,
    as a plane equality plus one inequality per edge."""
    v = np.asarray(vertices, dtype=float)
    center = v.mean(axis=0)
    normal = np.cross(v[1] - v[0], v[2] - v[0])
    normal /= np.linalg.norm(normal)
    # Order the vertices by angle around the centre in the plane.
    e1 = (v[0] - center) / np.linalg.norm(v[0] - center)
    e2 = np.cross(normal, e1)
    ang = np.arctan2((v - center) @ e2, (v - center) @ e1)
    v = v[np.argsort(ang)]
    rows, rhs = [], []
    for i in range(len(v)):
        edge = v[(i + 1) % len(v)] - v[i]
        out = np.cross(edge, normal)
        out /= np.linalg.norm(out)
        if out @ (center - v[i]) > 0:
            out = -out
        rows.append(out)
        rhs.append(out @ v[i])
    return HPolytope(
        A=np.array(rows), b=np.array(rhs), A_eq=normal[None, :], b_eq=np.array([normal @ center]),
        center=center,
    )


def convex_hull_polytope(points: np.ndarray) -> HPolytope:
    """H-representation of the convex hull of 3-D points."""
    from scipy.spatial import ConvexHull

    pts = np.asarray(points, dtype=float)
    hull = ConvexHull(pts)
    A = hull.equations[:, :3]
    b = -hull.equations[:, 3]
    # Merge duplicate facets (triangulated faces of one plane).
    key = np.round(np.hstack([A, b[:, None]]), 9)
    _, keep = np.unique(key, axis=0, return_index=True)
    keep = np.sort(keep)
    return HPolytope(A=A[keep], b=b[keep], center=pts.mean(axis=0))
