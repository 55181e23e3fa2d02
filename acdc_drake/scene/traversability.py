"""Voxel traversability map with a Euclidean distance transform.

A voxel is *occupied* when its centre lies within half a voxel of an
obstacle, or outside every room (the outside of the building is never
flyable).  `distance_m` holds, for every voxel, the distance from its centre
to the nearest occupied voxel centre (0 for occupied voxels), which the
planner and the refiner use as clearance.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
from scipy import ndimage

from acdc_drake.core.paths import cache_dir
from acdc_drake.scene.model import SceneModel


@dataclass
class TraversabilityMap:
    origin: np.ndarray  # world position of the corner of voxel (0, 0, 0)
    resolution: float  # voxel edge length (m)
    occupied: np.ndarray  # bool (nx, ny, nz)
    distance_m: np.ndarray  # float32 (nx, ny, nz), 0 where occupied

    @property
    def shape(self) -> tuple[int, int, int]:
        return tuple(self.occupied.shape)

    @property
    def free(self) -> np.ndarray:
        return ~self.occupied

    def index_of(self, points_W) -> np.ndarray:
        """Integer voxel indices (N, 3) of world points (may be out of range)."""
        p = np.asarray(points_W, dtype=float).reshape(-1, 3)
        return np.floor((p - self.origin) / self.resolution).astype(int)

    def center_of(self, index) -> np.ndarray:
        """World positions (N, 3) of voxel centres."""
        idx = np.asarray(index, dtype=float).reshape(-1, 3)
        return self.origin + (idx + 0.5) * self.resolution

    def in_bounds(self, index) -> np.ndarray:
        idx = np.asarray(index).reshape(-1, 3)
        return np.all((idx >= 0) & (idx < np.array(self.shape)), axis=1)

    def is_free(self, points_W) -> np.ndarray:
        """True for points inside the map in a free voxel."""
        idx = self.index_of(points_W)
        ok = self.in_bounds(idx)
        out = np.zeros(len(idx), dtype=bool)
        i = idx[ok]
        out[ok] = ~self.occupied[i[:, 0], i[:, 1], i[:, 2]]
        return out

    def clearance(self, points_W) -> np.ndarray:
        """Distance-transform clearance (m) at points, trilinearly
        interpolated between voxel centres; 0 outside the map."""
        p = np.asarray(points_W, dtype=float).reshape(-1, 3)
        coords = ((p - self.origin) / self.resolution - 0.5).T
        return ndimage.map_coordinates(
            self.distance_m, coords, order=1, mode="constant", cval=0.0
        )

    def save(self, path: Path) -> None:
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        from acdc_drake.core.outputs import write_atomically

        # Never a half-written cache entry (np.savez wants the .npz suffix).
        write_atomically(path, lambda tmp: np.savez_compressed(
            tmp, origin=self.origin, resolution=self.resolution, occupied=self.occupied,
            distance_m=self.distance_m), suffix=".npz")

    @staticmethod
    def load(path: Path) -> "TraversabilityMap":
        with np.load(path) as data:
            return TraversabilityMap(
                origin=data["origin"],
                resolution=float(data["resolution"]),
                occupied=data["occupied"],
                distance_m=data["distance_m"],
            )


def compute_traversability(scene: SceneModel, resolution: float = 0.1) -> TraversabilityMap:
    """Rasterise the scene's obstacles into a voxel map."""
    if resolution <= 0:
        raise ValueError(f"traversability resolution must be positive, got {resolution}")
    lo, hi = scene.bounds()
    origin = np.floor(lo / resolution) * resolution
    shape = np.ceil((hi - origin) / resolution).astype(int) + 1
    occupied = rasterise(scene.obstacles(), origin, shape, resolution)
    # Outside every room (plus the wall thickness, so doorways stay open) is
    # not flyable.
    ix, iy = np.meshgrid(np.arange(shape[0]), np.arange(shape[1]), indexing="ij")
    cx = origin[0] + (ix + 0.5) * resolution
    cy = origin[1] + (iy + 0.5) * resolution
    inside = np.zeros(ix.shape, dtype=bool)
    for room in scene.rooms:
        m = 0.3
        inside |= (
            (cx >= room.xy_min[0] - m)
            & (cx <= room.xy_max[0] + m)
            & (cy >= room.xy_min[1] - m)
            & (cy <= room.xy_max[1] + m)
        )
    occupied |= ~inside[:, :, None]
    # Keep the boundary of the grid occupied so that nothing leaves the map.
    occupied[[0, -1], :, :] = True
    occupied[:, [0, -1], :] = True
    occupied[:, :, [0, -1]] = True
    distance = ndimage.distance_transform_edt(~occupied).astype(np.float32) * resolution
    return TraversabilityMap(
        origin=origin.astype(float),
        resolution=float(resolution),
        occupied=occupied,
        distance_m=distance,
    )


def rasterise(objects, origin: np.ndarray, shape, resolution: float) -> np.ndarray:
    """Bool grid: True where a voxel centre lies within half a voxel of one
    of `objects` (or inside it)."""
    shape = np.asarray(shape, dtype=int)
    occupied = np.zeros(shape, dtype=bool)
    half = 0.5 * resolution
    for obj in objects:
        a, b = obj.aabb()
        i0 = np.clip(np.floor((a - half - origin) / resolution).astype(int), 0, shape - 1)
        i1 = np.clip(np.ceil((b + half - origin) / resolution).astype(int), 0, shape - 1)
        grid = np.stack(
            np.meshgrid(*(np.arange(i0[k], i1[k] + 1) for k in range(3)), indexing="ij"), axis=-1
        ).reshape(-1, 3)
        centers = origin + (grid + 0.5) * resolution
        hit = obj.signed_distance(centers) < half
        g = grid[hit]
        occupied[g[:, 0], g[:, 1], g[:, 2]] = True
    return occupied


def interior_mask(scene: SceneModel, origin: np.ndarray, shape, resolution: float) -> np.ndarray:
    """Bool grid: the voxels inside the building, between a floor and the
    ceiling above it in the same column. Only these can an indoor scan
    observe; the grid around the building (above the ceilings, where a tall
    object such as a stair rail stretches the scene's bounds, or outside
    the outer walls) cannot be, and is left out of map comparisons."""
    def layer_mask(object_class: str) -> np.ndarray:
        return rasterise([o for o in scene.obstacles() if o.object_class == object_class], origin, shape, resolution)

    floors, ceilings = layer_mask("floor"), layer_mask("ceiling")
    k = np.arange(int(shape[2]))[None, None, :]
    has_floor, has_ceiling = floors.any(axis=2), ceilings.any(axis=2)
    top_of_floor = np.where(has_floor, floors.shape[2] - 1 - np.argmax(floors[:, :, ::-1], axis=2), -1)
    underside = np.where(has_ceiling, np.argmax(ceilings, axis=2), -1)
    return ((k > top_of_floor[..., None]) & (k < underside[..., None])
            & (has_floor & has_ceiling)[..., None])


def load_or_compute_traversability(scene: SceneModel, resolution: float = 0.1) -> TraversabilityMap:
    """The scene's map, from the on-disk cache keyed by scene content hash."""
    path = cache_dir() / "traversability" / f"{scene.name}_{scene.content_hash()}_{resolution:.3f}.npz"
    from acdc_drake.core.outputs import loaded_or_computed

    def load():
        try:
            return TraversabilityMap.load(path) if path.exists() else None
        except Exception:
            return None  # unreadable entry: recompute

    def compute():
        from acdc_drake.core.progress import heartbeat

        with heartbeat("scene", f"traversability map of {scene.name}"):
            tmap = compute_traversability(scene, resolution)
        tmap.save(path)
        return tmap

    # One process computes a scene's map; others wait and read it.
    return loaded_or_computed(path, load, compute)
