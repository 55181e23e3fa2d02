"""Pure parts of the mission diagram."""

import numpy as np

from acdc_drake.mission import reachable_subset
from acdc_drake.scene.traversability import TraversabilityMap
from scipy import ndimage


def _two_rooms_map():
    """Two 2 m boxes of free space separated by a wall with no door."""
    occ = np.ones((50, 22, 22), bool)
    occ[1:21, 1:21, 1:21] = False
    occ[29:49, 1:21, 1:21] = False
    dist = ndimage.distance_transform_edt(~occ).astype(np.float32) * 0.1
    return TraversabilityMap(np.zeros(3), 0.1, occ, dist)


def test_waypoints_cut_off_from_the_rest_are_dropped():
    tmap = _two_rooms_map()
    left = [[1.0, 1.0, 1.0], [1.5, 1.2, 1.0], [0.6, 0.8, 1.1]]
    right = [[3.9, 1.0, 1.0]]
    keep = reachable_subset(np.array(left[:2] + right + left[2:]), tmap, clearance_m=0.3)
    assert keep == [0, 1, 3]
    # One waypoint per side: the tie goes to the first waypoint's side.
    assert reachable_subset(np.array([left[0], right[0]]), tmap, 0.3) == [0]
    # With a clearance no voxel has, nothing is reachable.
    assert reachable_subset(np.array(left), tmap, 5.0) == []
