"""Doorways of a simulated scene and how a traversability map keeps them
(evaluation only: the ground-truth door geometry comes from the scene
model's cased door and doorway objects, never used by the pipeline).

A doorway's *free width* in a map, at one voxel layer, is the distance
between the first occupied voxel centres on either side of the opening's
middle, along the opening, on the voxel rows across the wall's depth
(the narrowest row counts).  For a map that occupies a voxel when an
obstacle lies within half a voxel of its centre (the reference rule), those
centres lie within half a voxel of the jambs' faces, so the figure is the
true width to within a voxel, without bias.  It is *passable* when the free
space that keeps the planner's A* clearance connects the two sides of the
doorway inside a window around it.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import ndimage

from acdc_drake.scene.model import SceneModel
from acdc_drake.scene.traversability import TraversabilityMap

# Flight heights (m above the floor) at which free widths are measured.
FLIGHT_BAND_M = (1.0, 1.6)


@dataclass
class Doorway:
    name: str  # the scene's door object instance, e.g. "corridor/door_0"
    center: np.ndarray  # (x, y) of the middle of the opening on the wall's centre line
    axis: int  # world axis the opening runs along (0: x, 1: y)
    width: float  # clear width between the jambs (m)
    height: float  # clear height (m)
    depth: float  # depth of the casing across the wall (m)
    rooms: tuple[str, str]
    floor_z: float = 0.0

    def side_points(self, offset: float, z: float) -> np.ndarray:
        """The two points `offset` m in front of and behind the opening's
        middle at height z."""
        n = np.zeros(2)
        n[1 - self.axis] = offset
        return np.array([[*(self.center - n), z], [*(self.center + n), z]])


def scene_doorways(scene: SceneModel) -> list[Doorway]:
    """The cased openings between two rooms (doors with their leaves open,
    and doorways); the front door and plain wall gaps are not included."""
    parts: dict[str, list] = {}
    for o in scene.objects:
        if o.object_class in ("door", "doorway"):
            parts.setdefault(o.instance, []).append(o)
    out = []
    for name, objs in sorted(parts.items()):
        jambs = [o for o in objs if o.name.rsplit("/", 1)[-1].startswith("jamb")]
        heads = [o for o in objs if o.name.rsplit("/", 1)[-1].startswith("head")]
        if len(jambs) != 2 or not heads:
            continue
        a, b = jambs[0].p_WO, jambs[1].p_WO
        d = b - a
        axis = int(np.argmax(np.abs(d[:2])))
        if abs(d[1 - axis]) > 1e-6:
            continue  # only axis-aligned walls
        jamb_w = float(jambs[0].size[0])
        center = 0.5 * (a + b)[:2]
        height = float(heads[0].p_WO[2] - heads[0].size[2] / 2)
        depth = float(jambs[0].size[1])
        door = Doorway(name, center, axis, float(abs(d[axis]) - jamb_w), height, depth, ("", ""),
                       0.0)
        sides = door.side_points(0.4, 1.0)
        rooms = [scene.room_at(p) for p in sides]
        if rooms[0] is None or rooms[1] is None or rooms[0].name == rooms[1].name:
            continue
        door.rooms = (rooms[0].name, rooms[1].name)
        door.floor_z = float(rooms[0].floor_z)
        out.append(door)
    return out


def walked_through(door: Doorway, positions: np.ndarray, max_step_m: float = 0.5) -> bool:
    """True when the path `positions` (N, 3; the scan's true camera path)
    crosses the wall plane inside the opening (steps longer than
    `max_step_m` are gaps in the recording, not walks)."""
    n = 1 - door.axis
    s = positions[:, n] - door.center[n]
    step = np.linalg.norm(np.diff(positions, axis=0), axis=1)
    cross = np.nonzero((np.sign(s[:-1]) * np.sign(s[1:]) < 0) & (step <= max_step_m))[0]
    for i in cross:
        t = s[i] / (s[i] - s[i + 1])
        along = positions[i, door.axis] + t * (positions[i + 1, door.axis] - positions[i, door.axis])
        if abs(along - door.center[door.axis]) < door.width / 2:
            return True
    return False


def free_width(tmap: TraversabilityMap, door: Doorway, z: float) -> float:
    """Free width (m) of the doorway in the map at height z (0 when the
    middle of the opening is occupied)."""
    res = tmap.resolution
    a, n = door.axis, 1 - door.axis
    k = int(np.floor((z - tmap.origin[2]) / res))
    i_mid = int(np.floor((door.center[a] - tmap.origin[a]) / res))
    # Voxel rows whose centres lie within the casing's depth (at least the nearest one).
    centres = tmap.origin[n] + (np.arange(tmap.shape[n]) + 0.5) * res
    rows = np.nonzero(np.abs(centres - door.center[n]) <= door.depth / 2)[0]
    if len(rows) == 0:
        rows = [int(np.argmin(np.abs(centres - door.center[n])))]
    reach = int(np.ceil((door.width + 1.0) / res))
    widths = []
    for j in rows:
        line = np.take(tmap.occupied[:, :, k], j, axis=n)
        if line[i_mid]:
            return 0.0
        lo = i_mid
        while lo > 0 and not line[lo - 1] and i_mid - lo < reach:
            lo -= 1
        hi = i_mid
        while hi < len(line) - 1 and not line[hi + 1] and hi - i_mid < reach:
            hi += 1
        widths.append((hi - lo + 2) * res)  # first occupied centre to first occupied centre
    return float(min(widths))


def band_free_width(tmap: TraversabilityMap, door: Doorway, band=FLIGHT_BAND_M) -> float:
    """Median free width over the voxel layers whose centres lie in the
    flight band."""
    res = tmap.resolution
    zs = tmap.origin[2] + (np.arange(tmap.shape[2]) + 0.5) * res
    zs = zs[(zs >= door.floor_z + band[0]) & (zs <= door.floor_z + band[1])]
    return float(np.median([free_width(tmap, door, z) for z in zs]))


def passable(tmap: TraversabilityMap, door: Doorway, clearance_m: float, reach_m: float = 1.0) -> bool:
    """True when the voxels with at least `clearance_m` of clearance connect
    the two sides of the doorway inside a window `reach_m` deep on each
    side and half a metre wider than the opening on each end (so that
    another doorway does not count)."""
    res = tmap.resolution
    a, n = door.axis, 1 - door.axis
    lo = np.zeros(3, int)
    hi = np.array(tmap.shape)
    for ax, half in ((a, door.width / 2 + 0.5), (n, reach_m)):
        lo[ax] = max(int(np.floor((door.center[ax] - half - tmap.origin[ax]) / res)), 0)
        hi[ax] = min(int(np.ceil((door.center[ax] + half - tmap.origin[ax]) / res)) + 1, tmap.shape[ax])
    window = tmap.distance_m[lo[0]:hi[0], lo[1]:hi[1], lo[2]:hi[2]] >= clearance_m
    labels, _ = ndimage.label(window, structure=np.ones((3, 3, 3)))
    # Each side: the clearance voxels of the window's far slab on that side.
    idx = np.indices(labels.shape).reshape(3, -1).T + lo
    centre_n = tmap.origin[n] + (idx[:, n] + 0.5) * res - door.center[n]
    flat = labels.reshape(-1)
    far = np.abs(centre_n) >= reach_m / 2
    left = set(flat[far & (centre_n < 0) & (flat > 0)].tolist())
    right = set(flat[far & (centre_n > 0) & (flat > 0)].tolist())
    return bool(left & right)
