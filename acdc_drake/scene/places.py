"""Places of a traversability map: the rooms its free space falls into,
and the floor under each column, from the map alone (no scene labels).

Walls reach the ceiling and doorways have lintels, so just under the
ceiling every room is its own pocket of free space; a place is such a
pocket, grown down over the flyable slice below it.
"""

from __future__ import annotations

import numpy as np


def segment_places(tmap, min_area_m2: float = 1.0, z_from: float = 1.9) -> np.ndarray:
    """(nx, ny) int labels of places (0 = none): the free-space pockets of
    the horizontal slice above `z_from` that splits the map into the most
    places of at least `min_area_m2`, grown over the flyable slice below."""
    from scipy import ndimage

    res = tmap.resolution
    min_cells = int(np.ceil(min_area_m2 / res ** 2))
    k_from = max(int(np.floor((z_from - tmap.origin[2]) / res)), 0)
    best, best_n = None, 0
    for k in range(k_from, tmap.shape[2]):
        lab, n = ndimage.label(tmap.free[:, :, k])
        if n == 0:
            continue
        sizes = ndimage.sum(np.ones_like(lab), lab, range(1, n + 1))
        big = np.flatnonzero(sizes >= min_cells) + 1
        if len(big) > best_n:
            best_n = len(big)
            keep = np.isin(lab, big)
            best = np.where(keep, lab, 0)
    flyable = np.all(tmap.free[:, :, max(int((0.9 - tmap.origin[2]) / res), 0):max(int((1.7 - tmap.origin[2]) / res), 1)], axis=2)
    if best is None:
        return flyable.astype(int)
    labels = np.where(flyable, best, 0)
    # Grow each place over the flyable cells it reaches first.
    for _ in range(int(4.0 / res)):
        grown = ndimage.grey_dilation(labels, size=(3, 3))
        add = (labels == 0) & flyable & (grown > 0)
        if not add.any():
            break
        labels = np.where(add, grown, labels)
    return labels


def places_of_positions(labels: np.ndarray, tmap, positions: np.ndarray, search_m: float = 0.6) -> np.ndarray:
    """Place label of each camera position (0 where none within search_m)."""
    idx = np.floor((positions[:, :2] - tmap.origin[:2]) / tmap.resolution).astype(int)
    r = int(np.ceil(search_m / tmap.resolution))
    out = np.zeros(len(positions), dtype=int)
    for n, (i, j) in enumerate(idx):
        lo_i, hi_i = max(i - r, 0), min(i + r + 1, labels.shape[0])
        lo_j, hi_j = max(j - r, 0), min(j + r + 1, labels.shape[1])
        if lo_i >= hi_i or lo_j >= hi_j:
            continue
        win = labels[lo_i:hi_i, lo_j:hi_j]
        if 0 <= i < labels.shape[0] and 0 <= j < labels.shape[1] and labels[i, j] > 0:
            out[n] = labels[i, j]
            continue
        cand = np.argwhere(win > 0)
        if len(cand):
            d = np.sum((cand + [lo_i, lo_j] - [i, j]) ** 2, axis=1)
            out[n] = win[tuple(cand[int(np.argmin(d))])]
    return out


def floor_heights(tmap) -> np.ndarray:
    """(nx, ny) height (m) of the floor under each map column: the bottom
    of the first free voxel above the column's lowest occupied run, less
    half a voxel (a voxel is occupied when its centre lies within half a
    voxel of a surface).  NaN for columns with no free voxel."""
    free = tmap.free
    has_free = free.any(axis=2)
    first_free = np.argmax(free, axis=2)
    z = tmap.origin[2] + tmap.resolution * (first_free - 0.5)
    return np.where(has_free, z, np.nan)
