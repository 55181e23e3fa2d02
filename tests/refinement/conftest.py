"""Small hand-made fixtures for the refinement tests."""

import numpy as np
import pytest
from scipy import ndimage

from acdc_drake.scene.traversability import TraversabilityMap


def box_room_map(resolution: float = 0.1) -> TraversabilityMap:
    """A 4 x 4 x 2.5 m room (walls, floor, ceiling occupied) with a
    0.4 x 0.4 m pillar at (2, 2)."""
    n = (int(4.0 / resolution) + 2, int(4.0 / resolution) + 2, int(2.5 / resolution) + 2)
    occ = np.zeros(n, dtype=bool)
    occ[[0, -1], :, :] = occ[:, [0, -1], :] = occ[:, :, [0, -1]] = True
    origin = np.array([-resolution, -resolution, -resolution])
    c = ((np.array([2.0, 2.0]) - origin[:2]) / resolution).astype(int)
    h = int(0.2 / resolution)
    occ[c[0] - h : c[0] + h, c[1] - h : c[1] + h, :] = True
    dist = ndimage.distance_transform_edt(~occ).astype(np.float32) * resolution
    return TraversabilityMap(origin=origin, resolution=resolution, occupied=occ, distance_m=dist)


@pytest.fixture
def box_map() -> TraversabilityMap:
    return box_room_map()
