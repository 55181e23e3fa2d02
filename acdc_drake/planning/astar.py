"""Path extraction on the traversability map: A* and shortcutting.

A* runs on the 26-connected graph of voxels whose distance-transform
clearance is at least `min_clearance_m`; an edge costs its length times
(1 + clearance_weight * max(0, 1 - clearance / clearance_scale_m)) of the
voxel it enters, so the path prefers open space without detouring far.  The
heuristic is the straight-line distance, admissible because every cost
factor is >= 1, so the path is optimal for that cost.

Shortcutting then replaces runs of voxel steps by straight segments that
keep a given distance from every occupied voxel centre (an exact
point-to-segment test against a k-d tree of the map's surface voxels).
"""

from __future__ import annotations

import heapq

import numpy as np
from scipy import ndimage
from scipy.spatial import cKDTree

from acdc_drake.scene.traversability import TraversabilityMap


class PathNotFound(Exception):
    """No path exists between the two voxels under the clearance rule."""


_OFFSETS = np.array(
    [(i, j, k) for i in (-1, 0, 1) for j in (-1, 0, 1) for k in (-1, 0, 1) if (i, j, k) != (0, 0, 0)]
)
_STEP = np.linalg.norm(_OFFSETS, axis=1)


def astar(tmap: TraversabilityMap, start, goal, clearance_weight: float = 1.0,
          clearance_scale_m: float = 0.6, min_clearance_m: float = 0.0) -> np.ndarray:
    """Voxel indices (N, 3) of the cheapest path from the voxel of `start` to
    the voxel of `goal` (world points).  Raises PathNotFound."""
    shape = np.array(tmap.shape)
    blocked = tmap.occupied | (tmap.distance_m < min_clearance_m)
    blocked = blocked.copy()
    # A blocked rim removes every bounds check from the inner loop.
    blocked[[0, -1], :, :] = True
    blocked[:, [0, -1], :] = True
    blocked[:, :, [0, -1]] = True
    s = tmap.index_of(start)[0]
    g = tmap.index_of(goal)[0]
    for name, idx in (("start", s), ("goal", g)):
        if not (np.all(idx >= 0) and np.all(idx < shape)) or blocked[tuple(idx)]:
            raise PathNotFound(f"the {name} voxel {tuple(idx)} is occupied or too close to an obstacle")
    strides = np.array([shape[1] * shape[2], shape[2], 1])
    flat_blocked = blocked.reshape(-1)
    penalty = 1.0 + clearance_weight * np.clip(1.0 - tmap.distance_m / clearance_scale_m, 0.0, None)
    step_cost = tmap.resolution * penalty.reshape(-1)
    offsets = _OFFSETS @ strides
    steps = _STEP
    n = flat_blocked.size
    g_score = np.full(n, np.inf)
    parent = np.full(n, -1, dtype=np.int64)
    # One array for "blocked or already expanded": one lookup per neighbour.
    done = flat_blocked.copy()
    s_flat, g_flat = int(s @ strides), int(g @ strides)
    res = tmap.resolution
    # Straight-line distance to the goal of every voxel, computed once.
    ii, jj, kk = np.meshgrid(*(np.arange(n_) - g_ for n_, g_ in zip(shape, g)), indexing="ij", sparse=True)
    heuristic = (res * np.sqrt(ii**2 + jj**2 + kk**2)).reshape(-1)

    def coords(flat):
        return np.stack([flat // strides[0], (flat // strides[1]) % shape[1], flat % shape[2]], axis=-1)

    g_score[s_flat] = 0.0
    # Ties in f go to the deeper node (larger g): far fewer expansions on the
    # plateaus of open space, same optimal cost.
    heap = [(heuristic[s_flat], -0.0, s_flat)]
    push, pop = heapq.heappush, heapq.heappop
    reached = False
    while heap:
        _, neg_g, u = pop(heap)
        if done[u]:
            continue
        done[u] = True
        if u == g_flat:
            reached = True
            break
        nbr = u + offsets
        ok = ~done[nbr]
        nbr = nbr[ok]
        if nbr.size == 0:
            continue
        cand = step_cost[nbr] * steps[ok] - neg_g
        better = cand < g_score[nbr]
        nbr, cand = nbr[better], cand[better]
        if nbr.size == 0:
            continue
        g_score[nbr] = cand
        parent[nbr] = u
        for f_v, g_v, v in zip((cand + heuristic[nbr]).tolist(), (-cand).tolist(), nbr.tolist()):
            push(heap, (f_v, g_v, v))
    if not reached:
        raise PathNotFound("no connected free space links the two voxels")
    path = [g_flat]
    while path[-1] != s_flat:
        path.append(int(parent[path[-1]]))
    return coords(np.array(path[::-1]))


class ObstacleSurface:
    """Occupied voxel centres that touch free space, in a k-d tree: the exact
    set the corridor and shortcut tests keep their distance from."""

    def __init__(self, tmap: TraversabilityMap):
        occ = tmap.occupied
        surface = occ & ndimage.binary_dilation(~occ, structure=np.ones((3, 3, 3)))
        self.points = tmap.center_of(np.argwhere(surface))
        self.tree = cKDTree(self.points)

    def near(self, center, radius) -> np.ndarray:
        return self.points[self.tree.query_ball_point(center, radius)]


def segment_distance(points: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    ab = b - a
    L2 = float(ab @ ab)
    if L2 == 0.0:
        return np.linalg.norm(points - a, axis=1)
    s = np.clip((points - a) @ ab / L2, 0.0, 1.0)
    return np.linalg.norm(points - (a + s[:, None] * ab), axis=1)


def segment_is_clear(surface: ObstacleSurface, a, b, radius: float) -> bool:
    """True when every point of segment ab is at least `radius` from every
    occupied voxel centre."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    mid, half = 0.5 * (a + b), 0.5 * np.linalg.norm(b - a)
    pts = surface.near(mid, half + radius)
    return len(pts) == 0 or bool(segment_distance(pts, a, b).min() >= radius)


def shortcut(points: np.ndarray, surface: ObstacleSurface, radius: float) -> np.ndarray:
    """Greedy shortcut of a polyline: from each kept vertex, walk forward
    while the straight segment to the next vertex stays clear; keep the
    last vertex reached.  The first and last points are kept, and each
    consecutive pair of the input must itself be clear."""
    pts = np.asarray(points, dtype=float)
    out = [0]
    i = 0
    while i < len(pts) - 1:
        j = i + 1
        while j + 1 < len(pts) and segment_is_clear(surface, pts[i], pts[j + 1], radius):
            j += 1
        out.append(j)
        i = j
    return pts[out]
