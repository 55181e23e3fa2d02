"""Which places the scan visited can the planner not reach?

After fusion, every scan camera position joins the connected part of the
map's free space that keeps the planner's A* clearance (the nearest such
voxel within `search_m`); the part holding the scan's start is where the
planner can fly.  Stretches of the scan spent elsewhere for at least
`min_seconds` are places a person walked into that the map has cut off
(usually a doorway fused too narrow).  Only the poses and the map decide
this; a scene's room labels, when there is a scene, only name the places
in the report.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass
from typing import Callable

import numpy as np
from scipy import ndimage

from acdc_drake.scene.traversability import TraversabilityMap


@dataclass
class UnreachableRegion:
    """A place the scan spent time in that the planner cannot reach."""

    name: str  # the scene's room there, or "around (x, y)"
    first_frame: int
    last_frame: int
    num_frames: int
    center: list[float]  # mean camera position there (m)

    def as_dict(self) -> dict:
        return asdict(self)


def component_of_positions(tmap: TraversabilityMap, positions: np.ndarray, clearance_m: float,
                           search_m: float = 0.5) -> np.ndarray:
    """Label (> 0) of the connected clearance region each position joins
    (26-connected voxels with distance_m >= clearance_m; the nearest within
    `search_m`), 0 where none is that close."""
    labels, _ = ndimage.label(tmap.distance_m >= clearance_m, structure=np.ones((3, 3, 3)))
    r = int(np.ceil(search_m / tmap.resolution))
    shape = np.array(tmap.shape)
    out = np.zeros(len(positions), dtype=int)
    for k, p in enumerate(np.asarray(positions, float)):
        i = tmap.index_of(p[None])[0]
        lo, hi = np.clip(i - r, 0, shape), np.clip(i + r + 1, 0, shape)
        window = labels[lo[0]:hi[0], lo[1]:hi[1], lo[2]:hi[2]]
        idx = np.argwhere(window > 0)
        if len(idx) == 0:
            continue
        d = np.linalg.norm(tmap.center_of(idx + lo) - p, axis=1)
        if d.min() <= search_m:
            out[k] = int(window[tuple(idx[int(np.argmin(d))])])
    return out


def unreachable_visited_regions(
    tmap: TraversabilityMap,
    positions: np.ndarray,
    clearance_m: float,
    rate_hz: float,
    room_of: Callable[[np.ndarray], str | None] | None = None,
    search_m: float = 0.5,
    min_seconds: float = 2.0,
) -> list[UnreachableRegion]:
    """Places along the scan's camera path (`positions`, one per frame, in
    time order) that lie in a clearance region other than the start's."""
    comp = component_of_positions(tmap, positions, clearance_m, search_m)
    known = np.nonzero(comp > 0)[0]
    if len(known) == 0:
        return []
    start = comp[known[0]]
    regions = []
    for label in sorted(set(comp[known]) - {start}):
        frames = np.nonzero(comp == label)[0]
        if len(frames) < min_seconds * rate_hz:
            continue
        center = positions[frames].mean(axis=0)
        name = room_of(center) if room_of is not None else None
        regions.append(UnreachableRegion(
            name=name or f"around ({center[0]:.1f}, {center[1]:.1f})",
            first_frame=int(frames[0]), last_frame=int(frames[-1]), num_frames=int(len(frames)),
            center=[round(float(v), 3) for v in center],
        ))
    return regions


def unreachable_warning(regions: list[UnreachableRegion], clearance_m: float) -> str:
    names = ", ".join(dict.fromkeys(r.name for r in regions))
    return (f"the planner cannot reach {names} from the scan's start at {clearance_m:.2f} m clearance, although "
            "the scan walked there: the map closes a doorway on the way; rescan that doorway slowly, or lower "
            "planning.safety_margin_m")
