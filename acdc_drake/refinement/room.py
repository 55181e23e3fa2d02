"""The room a waypoint films, as the reconstruction's map shows it.

The wide-shot priors score how much of *its* room a view shows, and the
height band the camera's height above *its* floor.  Measured on the view
alone (the lowest surface in view as the floor, any floor pixel as the
room's), a camera in a small washroom that looks out through the door
scores the next room's floor as its own, and one that sees only a counter
top takes the counter for the floor.  The map knows better: its places
(`scene.places`) are the rooms of the free space, and the columns under a
place give its floor height.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import ndimage

from acdc_drake.scene.places import floor_heights, places_of_positions, segment_places


@dataclass
class RoomFloor:
    """A room's floor: its height and the x-y cells of the map it covers."""

    floor_z: float
    cells: np.ndarray  # (nx, ny) bool
    origin_xy: np.ndarray
    resolution: float

    def contains(self, xy: np.ndarray) -> np.ndarray:
        """True for the x-y points (N, 2) over the room's floor."""
        xy = np.asarray(xy, dtype=float).reshape(-1, 2)
        idx = np.floor((xy - self.origin_xy) / self.resolution).astype(int)
        ok = np.all((idx >= 0) & (idx < np.array(self.cells.shape)), axis=1)
        out = np.zeros(len(xy), dtype=bool)
        out[ok] = self.cells[idx[ok, 0], idx[ok, 1]]
        return out

    @property
    def area_m2(self) -> float:
        return float(self.cells.sum()) * self.resolution ** 2


def room_floor_at(tmap, position, margin_cells: int = 2) -> RoomFloor | None:
    """The room (map place) around `position`, grown by `margin_cells` so
    that the floor along its walls and under low furniture counts; None
    when the map puts the position in no place or has no floor there."""
    if tmap is None:
        return None
    labels = segment_places(tmap)
    p = np.asarray(position, dtype=float).reshape(1, -1)[:, :3]
    place = int(places_of_positions(labels, tmap, p)[0])
    if place <= 0:
        return None
    cells = labels == place
    heights = floor_heights(tmap)[cells]
    heights = heights[np.isfinite(heights)]
    if heights.size == 0:
        return None
    if margin_cells > 0:
        cells = ndimage.binary_dilation(cells, iterations=int(margin_cells))
    return RoomFloor(float(np.median(heights)), cells, np.asarray(tmap.origin[:2], dtype=float), float(tmap.resolution))
