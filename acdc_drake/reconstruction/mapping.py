"""Maps from fused poses and depth: a voxel traversability map and a
coloured TSDF mesh.

Traversability by voxel fusion: a voxel is *free* when some depth image saw
through it (its centre projects onto a valid depth reading that lies more
than `free_margin_m` behind it) and it is not a surface voxel.  A surface
voxel holds at least `min_surface_hits` depth points (within
`surface_hit_radius_voxels` of its centre, or, away from the scanner's
path, within `surface_hit_tolerance_m` of its cube), unless, near the path the
scanner walked, at least `free_to_hit_ratio` times as many views saw
clearly through its centre (the surface `free_overrule_margin_m` or more
behind it) as put a point in it: free observations overrule a few noisy
hits, such as a door jamb's points that pose error moved into the opening.
Every other voxel (surface, solid interior, never observed) is occupied,
the conservative choice for a flying vehicle.  The space the scanner itself
moved through is carved free.  The grid can be given (to compare with a
ground-truth map cell by cell) or is fitted to the observed points.
"""

from __future__ import annotations

import numpy as np
from scipy import ndimage

from acdc_drake.reconstruction.config import MapConfig
from acdc_drake.reconstruction.sequence import ScanSequence
from acdc_drake.scene.traversability import TraversabilityMap


def backproject(depth: np.ndarray, K: np.ndarray, T_WC: np.ndarray, stride: int, max_depth: float) -> np.ndarray:
    """World points (M, 3) of the valid pixels of a depth image on a
    `stride` lattice."""
    d = depth[::stride, ::stride]
    v, u = np.mgrid[0 : depth.shape[0] : stride, 0 : depth.shape[1] : stride]
    ok = np.isfinite(d) & (d > 0) & (d < max_depth)
    z = d[ok]
    x = (u[ok] - K[0, 2]) / K[0, 0] * z
    y = (v[ok] - K[1, 2]) / K[1, 1] * z
    p_C = np.stack([x, y, z], axis=1)
    return p_C @ T_WC[:3, :3].T + T_WC[:3, 3]


def grid_for_points(points: np.ndarray, resolution: float, pad_voxels: int = 2) -> tuple[np.ndarray, tuple[int, int, int]]:
    lo = np.floor(points.min(0) / resolution) * resolution - pad_voxels * resolution
    hi = points.max(0) + pad_voxels * resolution
    shape = tuple(int(v) for v in np.ceil((hi - lo) / resolution).astype(int) + 1)
    return lo, shape


def depth_views(sequence: ScanSequence, T_WC: np.ndarray, frames: list[int], use_lidar: bool = True):
    """(depth, K, T_W_view) of the scan's camera frames and, when the scan
    has them and `use_lidar`, of its LIDAR-like sweeps (rigidly mounted on
    the rig, so their poses follow the fused camera poses)."""
    views = [(sequence.read_depth(i), sequence.K, T_WC[i]) for i in frames]
    lidar = sequence.lidar
    if use_lidar and lidar is not None:
        for s, i in enumerate(lidar.frames):
            for k in range(lidar.T_C_view.shape[1]):
                views.append((lidar.read_depth(s, k), lidar.K, T_WC[i] @ lidar.T_C_view[s, k]))
    return views


def fuse_traversability(
    sequence: ScanSequence,
    T_WC: np.ndarray,
    config: MapConfig,
    origin: np.ndarray | None = None,
    shape: tuple[int, int, int] | None = None,
    frames: list[int] | None = None,
) -> TraversabilityMap:
    """Voxel traversability map from the scan's depth at the fused poses."""
    frames = list(range(sequence.num_frames)) if frames is None else list(frames)
    views = depth_views(sequence, T_WC, frames, config.use_lidar)
    return fuse_depth_views(views, T_WC[frames, :3, 3], config, origin, shape)


def fuse_depth_views(
    views: list[tuple[np.ndarray, np.ndarray, np.ndarray]],
    path_points: np.ndarray,
    config: MapConfig,
    origin: np.ndarray | None = None,
    shape: tuple[int, int, int] | None = None,
) -> TraversabilityMap:
    """Voxel fusion of depth images (depth (m), K, T_W_view); `path_points`
    are the scanner's positions (carved free)."""
    res = config.voxel_size_m
    if origin is None or shape is None:
        pts = np.concatenate([backproject(d, K, T, 4 * config.pixel_stride, config.max_depth_m) for d, K, T in views])
        # The scanner's own positions belong in the map too.
        origin, shape = grid_for_points(np.concatenate([pts, path_points]), res)
    origin = np.asarray(origin, dtype=float)
    shape = tuple(int(s) for s in shape)
    hits = np.zeros(shape, dtype=np.int32)  # depth points near the voxel centre
    hit_views = np.zeros(shape, dtype=np.int32)  # views with such a point
    free_count = np.zeros(shape, dtype=np.int32)  # views that saw through the centre
    # ... with the surface at least `free_overrule_margin_m` behind it: a
    # ray that grazes a surface voxel's centre rarely goes on that far.
    clear_count = np.zeros(shape, dtype=np.int32)
    hit_radius = config.surface_hit_radius_voxels
    # Where free observations may overrule hits (near the scanner's path,
    # where doorways are passed through) a point counts for its own voxel
    # only: its neighbours' extra hits would outnumber the views through a
    # doorway's edge voxels and narrow it by a voxel a side.
    near_path = None
    if config.free_overrule_path_radius_m > 0:
        near_path = _near_path_columns(path_points, origin, res, shape, config.free_overrule_path_radius_m)
    tolerance_where = None if near_path is None else ~near_path
    for depth, K, T in views:
        H, W = depth.shape
        # Surface points -> hit counts (see _hit_voxels).
        pts = backproject(depth, K, T, config.pixel_stride, config.max_depth_m)
        flat = _hit_voxels(pts, origin, res, shape, hit_radius, config.surface_hit_tolerance_m, tolerance_where)
        np.add.at(hits.reshape(-1), flat, 1)
        hit_views.reshape(-1)[np.unique(flat)] += 1
        # Free space: voxel centres in front of the measured surface.  Only
        # the voxels inside the view's frustum box up to its farthest
        # reading can qualify, so only those are projected (same result as
        # projecting the whole grid, far less work).
        block = _frustum_block(depth, K, T, config.max_depth_m, origin, res, shape)
        if block is None:
            continue
        lo, hi = block
        idx = np.stack(np.meshgrid(*(np.arange(a, b) for a, b in zip(lo, hi)), indexing="ij"), axis=-1).reshape(-1, 3)
        p_C = (origin + (idx + 0.5) * res - T[:3, 3]) @ T[:3, :3]
        z = p_C[:, 2]
        sel = np.nonzero((z > 0.1) & (z < config.max_depth_m))[0]
        u = np.round(K[0, 0] * p_C[sel, 0] / z[sel] + K[0, 2]).astype(int)
        v = np.round(K[1, 1] * p_C[sel, 1] / z[sel] + K[1, 2]).astype(int)
        inside = (u >= 0) & (u < W) & (v >= 0) & (v < H)
        sel, u, v = sel[inside], u[inside], v[inside]
        measured = depth[v, u]
        seen_through = np.isfinite(measured) & (measured > 0) & (z[sel] < measured - config.free_margin_m)
        seen = idx[sel[seen_through]]
        free_count[seen[:, 0], seen[:, 1], seen[:, 2]] += 1
        if config.free_to_hit_ratio > 0:
            clear = idx[sel[seen_through & (z[sel] < measured - config.free_overrule_margin_m)]]
            clear_count[clear[:, 0], clear[:, 1], clear[:, 2]] += 1
    surface = hits >= config.min_surface_hits
    if config.free_to_hit_ratio > 0:
        # Free observations overrule a few noisy hits, near the path the
        # scanner walked (where doorways are passed through).
        overruled = clear_count >= config.free_to_hit_ratio * hit_views
        if near_path is not None:
            overruled &= near_path
        surface &= ~overruled
    free = (free_count >= config.min_free_observations) & ~surface
    # The space the scanner itself moved through is free.
    if config.trajectory_free_radius_m > 0:
        near_path = np.zeros(shape, dtype=bool)
        vox = np.floor((np.asarray(path_points) - origin) / res).astype(int)
        ok = np.all((vox >= 0) & (vox < np.array(shape)), axis=1)
        near_path[tuple(vox[ok].T)] = True
        r = int(np.ceil(config.trajectory_free_radius_m / res))
        ball = np.linalg.norm(np.mgrid[-r : r + 1, -r : r + 1, -r : r + 1], axis=0) * res <= config.trajectory_free_radius_m
        free |= ndimage.binary_dilation(near_path, structure=ball) & ~surface
    occupied = ~free
    occupied[[0, -1], :, :] = True
    occupied[:, [0, -1], :] = True
    occupied[:, :, [0, -1]] = True
    distance = ndimage.distance_transform_edt(~occupied).astype(np.float32) * res
    return TraversabilityMap(origin=origin, resolution=float(res), occupied=occupied, distance_m=distance)


def _hit_voxels(pts, origin, res, shape, hit_radius, tolerance_m, tolerance_where=None) -> np.ndarray:
    """Flat indices of the voxels each point counts as a hit for: the voxel
    it falls in (when within `hit_radius` voxel edges of its centre) and,
    with `tolerance_m` > 0, every neighbour whose cube grown by that much
    holds it (only where the bool grid `tolerance_where` is True, if
    given), so that a face on a voxel boundary marks both voxels, as the
    reference rule does, whichever side the pose error puts its points."""
    rel = (pts - origin) / res
    vox = np.floor(rel).astype(int)
    keep = np.linalg.norm(rel - vox - 0.5, axis=1) < hit_radius
    cells = [vox[keep]]
    if tolerance_m > 0:
        t = tolerance_m / res
        frac = rel - vox
        # Per axis: -1 / +1 where the point lies within t of the lower /
        # upper face, 0 elsewhere; every combination of those shifts.
        step = np.where(frac < t, -1, np.where(frac > 1 - t, 1, 0))
        for shift in np.ndindex(2, 2, 2):
            if shift == (0, 0, 0):
                continue
            use = np.all((np.array(shift) == 0) | (step != 0), axis=1)
            if np.any(use):
                cells.append(vox[use] + step[use] * np.array(shift))
    own = len(cells[0])
    cells = np.concatenate(cells)
    ok = np.all((cells >= 0) & (cells < np.array(shape)), axis=1)
    if tolerance_where is not None:
        extra = ok.copy()
        extra[:own] = False
        ok[extra] = tolerance_where[tuple(cells[extra].T)]
    return np.ravel_multi_index(tuple(cells[ok].T), shape)


def _near_path_columns(path_points, origin, res, shape, radius) -> np.ndarray:
    """Bool grid: voxels whose column lies within `radius` (horizontal) of
    a path point."""
    cols = np.zeros(shape[:2], dtype=bool)
    ij = np.floor((np.asarray(path_points)[:, :2] - origin[:2]) / res).astype(int)
    ok = np.all((ij >= 0) & (ij < np.array(shape[:2])), axis=1)
    cols[tuple(ij[ok].T)] = True
    r = int(np.ceil(radius / res))
    disc = np.linalg.norm(np.mgrid[-r : r + 1, -r : r + 1], axis=0) * res <= radius
    cols = ndimage.binary_dilation(cols, structure=disc)
    return np.broadcast_to(cols[:, :, None], shape)


def _frustum_block(depth, K, T, max_depth, origin, res, shape):
    """Index bounds [lo, hi) of the grid block holding the view's frustum
    out to its farthest valid reading (capped at `max_depth`); None when
    the view has no valid reading or misses the grid."""
    valid = np.isfinite(depth) & (depth > 0)
    if not np.any(valid):
        return None
    far = min(float(depth[valid].max()), max_depth)
    H, W = depth.shape
    corners = np.array([[0.0, 0.0], [W, 0.0], [0.0, H], [W, H]])
    rays = np.column_stack([(corners[:, 0] - K[0, 2]) / K[0, 0], (corners[:, 1] - K[1, 2]) / K[1, 1], np.ones(4)])
    pts = np.vstack([np.zeros(3), far * rays]) @ T[:3, :3].T + T[:3, 3]
    # Pad by a voxel and a half: a centre rounds to a pixel inside the image.
    lo = np.floor((pts.min(0) - origin) / res - 1.5).astype(int)
    hi = np.ceil((pts.max(0) - origin) / res + 1.5).astype(int)
    lo = np.clip(lo, 0, shape)
    hi = np.clip(hi, 0, shape)
    if np.any(hi <= lo):
        return None
    return lo, hi


def map_iou(estimate: TraversabilityMap, reference: TraversabilityMap, within: np.ndarray | None = None) -> float:
    """Intersection over union of the *free* (traversable) voxels of two
    maps on the same grid, counted inside the bool grid `within` where
    given (for a scene: `scene.traversability.interior_mask`)."""
    if estimate.shape != reference.shape or not np.allclose(estimate.origin, reference.origin):
        raise ValueError("map_iou needs maps on the same grid")
    a, b = estimate.free, reference.free
    if within is not None:
        a, b = a & within, b & within
    union = np.count_nonzero(a | b)
    return float(np.count_nonzero(a & b) / union) if union else 1.0


def tsdf_mesh(
    sequence: ScanSequence,
    T_WC: np.ndarray,
    config: MapConfig,
    bounds: tuple[np.ndarray, np.ndarray],
    frames: list[int] | None = None,
):
    """Coloured triangle mesh (open3d) from a TSDF of the scan's RGB-D
    frames at the fused poses, inside the box `bounds` = (lo, hi).

    A uniform (dense) volume: open3d 0.19/0.20's hashed volumes
    (ScalableTSDFVolume, VoxelBlockGrid) extract empty meshes on this CPU
    build."""
    import open3d as o3d

    frames = list(range(0, sequence.num_frames, config.tsdf_frame_stride)) if frames is None else frames
    lo, hi = (np.asarray(b, dtype=float) for b in bounds)
    length = float(np.max(hi - lo))
    volume = o3d.pipelines.integration.UniformTSDFVolume(
        length=length,
        resolution=int(np.ceil(length / config.tsdf_voxel_m)),
        sdf_trunc=config.tsdf_truncation_m,
        color_type=o3d.pipelines.integration.TSDFVolumeColorType.RGB8,
        origin=lo.reshape(3, 1),
    )
    K = sequence.K
    intr = o3d.camera.PinholeCameraIntrinsic(sequence.width, sequence.height, K[0, 0], K[1, 1], K[0, 2], K[1, 2])
    for i in frames:
        color = o3d.geometry.Image(np.ascontiguousarray(sequence.read_color(i)))
        depth = sequence.read_depth(i)
        depth[~np.isfinite(depth)] = 0.0
        rgbd = o3d.geometry.RGBDImage.create_from_color_and_depth(
            color,
            o3d.geometry.Image(np.ascontiguousarray(depth.astype(np.float32))),
            depth_scale=1.0,
            depth_trunc=config.max_depth_m,
            convert_rgb_to_intensity=False,
        )
        volume.integrate(rgbd, intr, np.linalg.inv(T_WC[i]))
    mesh = volume.extract_triangle_mesh()
    mesh = mesh.crop(o3d.geometry.AxisAlignedBoundingBox(lo, hi))
    mesh.remove_unreferenced_vertices()
    mesh.compute_vertex_normals()
    return mesh
