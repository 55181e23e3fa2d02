import numpy as np
import pytest
from scipy.sparse import lil_matrix
from scipy.sparse.csgraph import dijkstra

from acdc_drake.planning.astar import ObstacleSurface, PathNotFound, astar, segment_is_clear, shortcut
from acdc_drake.scene.traversability import TraversabilityMap
from scipy import ndimage


def grid_map(occupied: np.ndarray, res=0.1) -> TraversabilityMap:
    occ = occupied.copy()
    occ[[0, -1], :, :] = True
    occ[:, [0, -1], :] = True
    occ[:, :, [0, -1]] = True
    dist = ndimage.distance_transform_edt(~occ).astype(np.float32) * res
    return TraversabilityMap(np.zeros(3), res, occ, dist)


def dijkstra_cost(tmap, w, scale, s, g):
    """Reference: Dijkstra on the same 26-connected graph and edge costs."""
    shape = tmap.shape
    free = ~tmap.occupied
    n = np.prod(shape)
    A = lil_matrix((n, n))
    pen = 1 + w * np.clip(1 - tmap.distance_m / scale, 0, None)
    idx = lambda i, j, k: (i * shape[1] + j) * shape[2] + k  # noqa: E731
    for i, j, k in np.argwhere(free):
        for d in np.array(np.meshgrid([-1, 0, 1], [-1, 0, 1], [-1, 0, 1])).reshape(3, -1).T:
            if not d.any():
                continue
            v = np.array([i, j, k]) + d
            if free[tuple(v)]:
                A[idx(i, j, k), idx(*v)] = np.linalg.norm(d) * tmap.resolution * pen[tuple(v)]
    dist = dijkstra(A.tocsr(), indices=idx(*s))
    return dist[idx(*g)]


def path_cost(tmap, path, w, scale):
    pen = 1 + w * np.clip(1 - tmap.distance_m / scale, 0, None)
    steps = np.diff(path, axis=0)
    assert np.all(np.abs(steps) <= 1) and np.all(np.any(steps != 0, axis=1)), "not a 26-connected path"
    return float(sum(np.linalg.norm(d) * tmap.resolution * pen[tuple(v)] for d, v in zip(steps, path[1:])))


@pytest.mark.parametrize("seed", [0, 1, 2])
@pytest.mark.parametrize("w", [0.0, 2.0])
def test_astar_is_optimal_on_small_random_grids(seed, w):
    rng = np.random.default_rng(seed)
    occ = rng.random((12, 10, 5)) < 0.25
    s, g = np.array([1, 1, 2]), np.array([10, 8, 2])
    occ[tuple(s)] = occ[tuple(g)] = False
    tmap = grid_map(occ)
    ref = dijkstra_cost(tmap, w, 0.3, s, g)
    if not np.isfinite(ref):
        with pytest.raises(PathNotFound):
            astar(tmap, tmap.center_of(s)[0], tmap.center_of(g)[0], w, 0.3)
        return
    path = astar(tmap, tmap.center_of(s)[0], tmap.center_of(g)[0], w, 0.3)
    assert np.array_equal(path[0], s) and np.array_equal(path[-1], g)
    assert path_cost(tmap, path, w, 0.3) == pytest.approx(ref, rel=1e-9)


def test_astar_raises_when_goal_is_walled_off():
    occ = np.zeros((12, 10, 5), dtype=bool)
    occ[6, :, :] = True  # a full wall
    tmap = grid_map(occ)
    with pytest.raises(PathNotFound):
        astar(tmap, tmap.center_of([2, 5, 2])[0], tmap.center_of([9, 5, 2])[0])


def test_shortcut_keeps_clearance_and_endpoints():
    occ = np.zeros((30, 20, 8), dtype=bool)
    occ[14:16, 0:13, :] = True  # a wall with a gap at the top (y >= 1.3 m)
    tmap = grid_map(occ)
    s, g = tmap.center_of([5, 5, 4])[0], tmap.center_of([25, 5, 4])[0]
    path = tmap.center_of(astar(tmap, s, g, min_clearance_m=0.3))
    surface = ObstacleSurface(tmap)
    short = shortcut(path, surface, 0.25)
    assert np.allclose(short[0], s) and np.allclose(short[-1], g)
    assert 2 < len(short) < len(path)
    for a, b in zip(short[:-1], short[1:]):
        assert segment_is_clear(surface, a, b, 0.25)
    # The straight line through the wall is not clear.
    assert not segment_is_clear(surface, s, g, 0.25)
