"""A simulated human-like exploration scan of a scene.

The "person" walks (A* on the 2-D free space of the traversability map, kept
`path_clearance_m` from obstacles) from room to room, visiting every room
and pausing in its middle to turn around once (about their own axis, the
rig held in front, so the camera circles and SfM sees parallax), then walks
back to the start (which closes a loop for the SfM).  While walking, the head height wanders
smoothly in [1.2, 1.8] m, the gaze swings side to side around the walking
direction and tilts a little: coverage-oriented, not aesthetic, like the
paper's VR-rig recording.  Frames are rendered at `rate_hz` with ground-truth
poses; the odometry prior is simulated from those poses.
"""

from __future__ import annotations

import heapq
import math
import shutil
import sys
from pathlib import Path

import numpy as np
from scipy import ndimage

from acdc_drake.core.camera import CameraIntrinsics, camera_pose
from acdc_drake.core.errors import AcdcInputError
from acdc_drake.core.progress import CountedProgress
from acdc_drake.reconstruction.config import OdometryConfig, ScanConfig
from acdc_drake.reconstruction.odometry import simulate_odometry
from acdc_drake.reconstruction.sequence import ScanSequence
from acdc_drake.scene.model import SceneModel
from acdc_drake.scene.traversability import TraversabilityMap


# Bump when scan_trajectory changes the poses it makes from the same
# config (part of the scan cache key).
SCAN_TRAJECTORY_VERSION = "2"

# A person squeezes through doorways with this much clearance at least.
MIN_WALK_CLEARANCE_M = 0.2


def planar_clearance(tmap: TraversabilityMap, z_lo: float = 0.15, z_hi: float = 1.9) -> np.ndarray:
    """2-D (nx, ny) distance (m) to the nearest cell whose column from
    `z_lo` to `z_hi` is blocked somewhere."""
    k0 = max(int(math.floor((z_lo - tmap.origin[2]) / tmap.resolution)), 0)
    k1 = min(int(math.ceil((z_hi - tmap.origin[2]) / tmap.resolution)), tmap.shape[2])
    column_free = np.all(tmap.free[:, :, k0:k1], axis=2)
    return ndimage.distance_transform_edt(column_free) * tmap.resolution


def astar_2d(
    free: np.ndarray, start: tuple[int, int], goal: tuple[int, int], penalty: np.ndarray | None = None
) -> list[tuple[int, int]]:
    """8-connected A* on a boolean grid, each step costing its length times
    (1 + penalty of the cell entered); [] when the goal is unreachable."""
    if not (free[start] and free[goal]):
        return []
    moves = [(dx, dy, math.hypot(dx, dy)) for dx in (-1, 0, 1) for dy in (-1, 0, 1) if dx or dy]
    g = {start: 0.0}
    parent = {start: None}
    frontier = [(0.0, start)]
    while frontier:
        _, cell = heapq.heappop(frontier)
        if cell == goal:
            path = []
            while cell is not None:
                path.append(cell)
                cell = parent[cell]
            return path[::-1]
        for dx, dy, cost in moves:
            nb = (cell[0] + dx, cell[1] + dy)
            if not (0 <= nb[0] < free.shape[0] and 0 <= nb[1] < free.shape[1]) or not free[nb]:
                continue
            new_g = g[cell] + cost * (1.0 + (penalty[nb] if penalty is not None else 0.0))
            if new_g < g.get(nb, math.inf):
                g[nb] = new_g
                parent[nb] = cell
                heapq.heappush(frontier, (new_g + math.hypot(goal[0] - nb[0], goal[1] - nb[1]), nb))
    return []


def room_stand_cell(free: np.ndarray, tmap: TraversabilityMap, room) -> tuple[int, int] | None:
    """The walkable cell of a room closest to its centre (None if none)."""
    ix, iy = np.nonzero(free)
    cx = tmap.origin[0] + (ix + 0.5) * tmap.resolution
    cy = tmap.origin[1] + (iy + 0.5) * tmap.resolution
    inside = (cx > room.xy_min[0]) & (cx < room.xy_max[0]) & (cy > room.xy_min[1]) & (cy < room.xy_max[1])
    if not np.any(inside):
        return None
    c = room.center
    d = np.hypot(cx[inside] - c[0], cy[inside] - c[1])
    k = int(np.argmin(d))
    return int(ix[inside][k]), int(iy[inside][k])


def plan_walk(scene: SceneModel, tmap: TraversabilityMap, config: ScanConfig) -> tuple[np.ndarray, list[tuple[int, str]]]:
    """Waypoint polyline (M, 2) through every room and back to the start,
    and the polyline indices where the walker stands in a room."""
    clearance = planar_clearance(tmap)
    free = clearance >= MIN_WALK_CLEARANCE_M
    # Prefer `path_clearance_m` from obstacles; squeeze closer only where
    # a doorway demands it.
    penalty = 20.0 * np.clip(config.path_clearance_m - clearance, 0.0, None) / max(config.path_clearance_m, 1e-6)
    comfortable = clearance >= config.path_clearance_m
    labels, _ = ndimage.label(free)
    stands = {}
    for room in scene.rooms:
        cell = room_stand_cell(comfortable, tmap, room) or room_stand_cell(free, tmap, room)
        if cell is not None:
            stands[room.name] = cell
    if not stands:
        raise AcdcInputError(f"scene {scene.name!r} has no walkable floor for a scan")
    # Keep the connected component holding most rooms; rooms outside it
    # cannot be walked to.
    comp = max(set(labels[c] for c in stands.values()), key=lambda l: sum(labels[c] == l for c in stands.values()))
    unreachable = [r for r, c in stands.items() if labels[c] != comp]
    missing = [r.name for r in scene.rooms if r.name not in stands] + unreachable
    if missing:
        raise AcdcInputError(
            f"scan of {scene.name!r} cannot walk into rooms {missing} (no path with {MIN_WALK_CLEARANCE_M} m "
            "clearance): the scene's doorways are too narrow for a handheld scan"
        )
    # Greedy nearest-room tour from the first room, by walking distance.
    order = [scene.rooms[0].name]
    remaining = [r.name for r in scene.rooms[1:]]
    legs = []
    while remaining:
        here = stands[order[-1]]
        best = None
        for name in remaining:
            path = astar_2d(free, here, stands[name], penalty)
            if path and (best is None or len(path) < len(best[1])):
                best = (name, path)
        order.append(best[0])
        remaining.remove(best[0])
        legs.append(best[1])
    legs.append(astar_2d(free, stands[order[-1]], stands[order[0]], penalty))
    cells = [stands[order[0]]]
    stops = [(0, order[0])]
    for leg, name in zip(legs, order[1:] + [None]):
        cells.extend(leg[1:])
        if name is not None:
            stops.append((len(cells) - 1, name))
    xy = tmap.origin[:2] + (np.array(cells, dtype=float) + 0.5) * tmap.resolution
    return xy, stops


def _sight_distance(free2d: np.ndarray, tmap: TraversabilityMap, xy: np.ndarray, yaw: np.ndarray, max_m: float = 6.0) -> np.ndarray:
    """Free line-of-sight length (m) in the plane from each xy along yaw."""
    steps = np.arange(0.05, max_m, 0.05)
    px = xy[:, 0:1] + np.cos(yaw)[:, None] * steps[None, :]
    py = xy[:, 1:2] + np.sin(yaw)[:, None] * steps[None, :]
    ix = np.clip(((px - tmap.origin[0]) / tmap.resolution).astype(int), 0, free2d.shape[0] - 1)
    iy = np.clip(((py - tmap.origin[1]) / tmap.resolution).astype(int), 0, free2d.shape[1] - 1)
    blocked = ~free2d[ix, iy]
    first = np.where(blocked.any(axis=1), blocked.argmax(axis=1), len(steps) - 1)
    return steps[first]


def _smooth_noise(rng, n: int, sigma_samples: float) -> np.ndarray:
    """Zero-mean, unit-std smooth random signal."""
    x = ndimage.gaussian_filter1d(rng.normal(size=n + 8 * int(sigma_samples)), sigma_samples, mode="wrap")
    x = x[: n]
    return (x - x.mean()) / (x.std() + 1e-12)


def _pan_circle_offsets(
    P: np.ndarray,
    heading: np.ndarray,
    turn: np.ndarray,
    pan_stop: np.ndarray,
    clearance: np.ndarray,
    tmap: TraversabilityMap,
    radius_m: float,
) -> np.ndarray:
    """(N, 2) camera offsets while turning on the spot: the person stands
    `radius` behind the stop point and turns about their own axis, so the
    rig circles it, starting and ending at the stop point (offset 0 at
    turn 0 and 2 pi).  Each stop's radius shrinks (to 0 at worst) until the
    whole circle keeps MIN_WALK_CLEARANCE_M from obstacles."""
    offsets = np.zeros_like(P)
    for stop in np.unique(pan_stop[pan_stop >= 0]):
        idx = np.nonzero(pan_stop == stop)[0]
        h, th = heading[idx], turn[idx]
        unit = np.stack([np.cos(h + th) - np.cos(h), np.sin(h + th) - np.sin(h)], axis=1)
        for r in np.linspace(radius_m, 0.0, 7):
            q = P[idx] + r * unit
            ij = np.floor((q - tmap.origin[:2]) / tmap.resolution).astype(int)
            ij = np.clip(ij, 0, np.array(clearance.shape) - 1)
            if np.all(clearance[ij[:, 0], ij[:, 1]] >= MIN_WALK_CLEARANCE_M):
                offsets[idx] = r * unit
                break
    return offsets


def scan_trajectory(scene: SceneModel, tmap: TraversabilityMap, config: ScanConfig) -> np.ndarray:
    """Camera poses T_WC (N, 4, 4) of the scan at `config.rate_hz`."""
    rng = np.random.default_rng(config.seed)
    xy, stops = plan_walk(scene, tmap, config)
    dt = 1.0 / config.rate_hz
    # Resample the polyline at walking speed, inserting a turn on the spot
    # at every room stop.
    seg = np.linalg.norm(np.diff(xy, axis=0), axis=1)
    s_cum = np.concatenate([[0.0], np.cumsum(seg)])
    stop_s = {float(s_cum[i]): name for i, name in stops}
    step = config.walking_speed_mps * dt
    positions, pan, pan_stop = [], [], []
    s = 0.0
    pan_frames = int(round(config.room_pan_s * config.rate_hz))
    pending = sorted(stop_s)
    while s <= s_cum[-1]:
        while pending and pending[0] <= s:
            p = np.array([np.interp(pending[0], s_cum, xy[:, 0]), np.interp(pending[0], s_cum, xy[:, 1])])
            for k in range(pan_frames):
                positions.append(p)
                pan.append((k + 1) / pan_frames)
                pan_stop.append(len(stop_s) - len(pending))
            pending.pop(0)
        positions.append(np.array([np.interp(s, s_cum, xy[:, 0]), np.interp(s, s_cum, xy[:, 1])]))
        pan.append(0.0)
        pan_stop.append(-1)
        s += step
    P = np.array(positions)
    pan = np.array(pan)
    pan_stop = np.array(pan_stop)
    n = len(P)
    # Smooth the walk (corners of the grid path become curves).
    P = ndimage.gaussian_filter1d(P, sigma=0.6 * config.rate_hz, axis=0, mode="nearest")
    # Heading: walking direction, smoothed; held during pans.
    vel = np.gradient(P, axis=0)
    heading = np.zeros(n)
    last = 0.0
    for i in range(n):
        if np.linalg.norm(vel[i]) > 0.2 * step:
            last = math.atan2(vel[i, 1], vel[i, 0])
        heading[i] = last
    heading = ndimage.gaussian_filter1d(np.unwrap(heading), sigma=1.0 * config.rate_hz, mode="nearest")
    # The pan: one full turn, eased in and out, accumulated across stops.
    pan_angle = np.zeros(n)
    turn = np.zeros(n)  # this pan's own angle, 0 -> 2 pi
    turns = 0.0
    for i in range(n):
        if pan[i] > 0:
            turn[i] = 2 * math.pi * (0.5 - 0.5 * math.cos(math.pi * pan[i]))
            pan_angle[i] = turns + turn[i]
            if pan[i] == 1.0:
                turns += 2 * math.pi
        else:
            pan_angle[i] = turns
    P = P + _pan_circle_offsets(P, heading, turn, pan_stop, planar_clearance(tmap), tmap, config.pan_radius_m)
    t = np.arange(n) * dt
    phase = rng.uniform(0, 2 * math.pi)
    look = np.radians(config.look_around_deg) * np.sin(2 * math.pi * t / config.look_around_period_s + phase)
    # A person scanning looks into the room rather than at a wall a step
    # away: among gaze offsets near the look-around target, prefer those
    # with a long free line of sight.
    column_free = planar_clearance(tmap) > 0
    offsets = np.radians(np.arange(-80.0, 81.0, 10.0))
    sight = np.stack([_sight_distance(column_free, tmap, P, heading + o) for o in offsets], axis=1)
    score = np.minimum(sight, 4.0) - 2.0 * np.abs(offsets[None, :] - look[:, None])
    look = offsets[np.argmax(score, axis=1)]
    look *= pan == 0  # no look-around while turning on the spot
    look = ndimage.gaussian_filter1d(look, sigma=0.7 * config.rate_hz, mode="nearest")
    yaw = heading + pan_angle + look
    mid = 0.5 * (config.head_height_min_m + config.head_height_max_m)
    half = 0.5 * (config.head_height_max_m - config.head_height_min_m)
    z = mid + 0.8 * half * np.tanh(_smooth_noise(rng, n, 3.0 * config.rate_hz))
    pitch = np.radians(config.pitch_mean_deg) + np.radians(config.pitch_amplitude_deg) * np.tanh(
        _smooth_noise(rng, n, 1.5 * config.rate_hz)
    )
    floor = np.array([(scene.room_at(p).floor_z if scene.room_at(p) else 0.0) for p in P])
    T = np.stack(
        [camera_pose(P[i, 0], P[i, 1], floor[i] + z[i], yaw[i], pitch[i]).GetAsMatrix4() for i in range(n)]
    )
    return T


def _write_scan_frame(renderer, job) -> None:
    """Render one scan frame and save its colour (JPEG, quality 95) and
    depth (16-bit PNG, mm)."""
    import cv2
    from pydrake.math import RigidTransform

    T, image_path, depth_path = job
    X = RigidTransform(T)
    cv2.imwrite(str(image_path), renderer.render_color(X)[:, :, ::-1], [cv2.IMWRITE_JPEG_QUALITY, 95])
    cv2.imwrite(str(depth_path), _depth_mm(renderer.render_depth(X)))


def _depth_mm(depth: np.ndarray) -> np.ndarray:
    return np.where(np.isfinite(depth), np.clip(depth * 1000.0, 0, 65535), 0).astype(np.uint16)


def render_scan(
    scene: SceneModel,
    T_WC: np.ndarray,
    out_dir: Path,
    intrinsics: CameraIntrinsics,
    renderer=None,
    progress=None,
    processes: int = 1,
) -> tuple[list[str], list[Path]]:
    """Render colour (JPEG, quality 95) and depth (16-bit PNG, mm) of every
    pose into out_dir/image and out_dir/depth; returns the names and depth
    paths.  Without a `renderer`, `processes` processes share the frames
    (the same images as one process renders)."""
    img_dir, depth_dir = Path(out_dir) / "image", Path(out_dir) / "depth"
    for d in (img_dir, depth_dir):
        if d.exists():
            shutil.rmtree(d)
        d.mkdir(parents=True)
    names = [f"{i:05d}.jpg" for i in range(len(T_WC))]
    depth_paths = [depth_dir / f"{i:05d}.png" for i in range(len(T_WC))]
    jobs = [(T, img_dir / name, dpath) for T, name, dpath in zip(T_WC, names, depth_paths)]
    counter = None
    if progress is None:
        print(f"[reconstruction] rendering {len(T_WC)} scan frames", file=sys.stderr, flush=True)
        counter = CountedProgress("reconstruction", "rendering scan", len(T_WC))
        progress = lambda i, n: counter.update(i + 1)  # noqa: E731
    if renderer is not None:
        for i, job in enumerate(jobs):
            _write_scan_frame(renderer, job)
            progress(i, len(jobs))
    else:
        from acdc_drake.scene.render_pool import render_in_processes

        render_in_processes(scene, intrinsics, jobs, _write_scan_frame, processes,
                            lambda done: progress(done - 1, len(jobs)))
    if counter is not None:
        counter.close()
    return names, depth_paths


def simulate_scan(
    scene: SceneModel,
    tmap: TraversabilityMap,
    out_dir: Path,
    scan_config: ScanConfig,
    odometry_config: OdometryConfig,
    intrinsics: CameraIntrinsics | None = None,
    renderer=None,
    max_frames: int | None = None,
    processes: int = 1,
) -> ScanSequence:
    """Plan, render and package a simulated scan (ground-truth poses kept
    as the reference; odometry simulated from them)."""
    intrinsics = intrinsics or CameraIntrinsics()
    T_WC = scan_trajectory(scene, tmap, scan_config)
    if max_frames is not None:
        T_WC = T_WC[:max_frames]
    names, depth_paths = render_scan(scene, T_WC, out_dir, intrinsics, renderer, processes=processes)
    return _simulated_sequence(scene, T_WC, Path(out_dir) / "image", names, depth_paths, intrinsics, scan_config,
                               odometry_config)


def _simulated_sequence(scene, T_WC, image_dir, names, depth_paths, intrinsics, scan_config, odometry_config,
                        lidar=None) -> ScanSequence:
    """The rendered frames of a simulated scan, ground-truth poses kept as
    the reference and odometry simulated from them."""
    return ScanSequence(
        name=f"{scene.name}_scan",
        image_dir=image_dir,
        image_names=names,
        K=intrinsics.K(),
        width=intrinsics.width,
        height=intrinsics.height,
        rate_hz=scan_config.rate_hz,
        odometry=simulate_odometry(T_WC, scan_config.rate_hz, odometry_config),
        T_W0=T_WC[0].copy(),
        reference_T_WC=T_WC,
        depth_paths=depth_paths,
        depth_scale=1000.0,
        lidar=lidar,
    )


def lidar_view_offsets(T_WC: np.ndarray, config: ScanConfig) -> np.ndarray:
    """(V, 4, 4) poses of the LIDAR-like views in the camera frame of a
    rig pose: yaw offsets about the world vertical and absolute pitches,
    from the camera's position.  Fixed to the rig, so reused with the fused
    poses."""
    from acdc_drake.core.camera import pose_from_transform
    from pydrake.math import RigidTransform

    x, y, z, yaw, _, _ = pose_from_transform(RigidTransform(T_WC))
    out = []
    for off in config.lidar_yaw_offsets_deg:
        for pitch in config.lidar_pitches_deg:
            T_view = camera_pose(x, y, z, yaw + math.radians(off), math.radians(pitch)).GetAsMatrix4()
            out.append(np.linalg.solve(T_WC, T_view))
    return np.array(out)


def _write_lidar_view(renderer, job) -> None:
    import cv2
    from pydrake.math import RigidTransform

    T, path = job
    cv2.imwrite(str(path), _depth_mm(renderer.render_depth(RigidTransform(T))))


def render_lidar_sweeps(
    scene: SceneModel, T_WC: np.ndarray, config: ScanConfig, out_dir: Path, processes: int = 1
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Depth sweeps every `lidar_every_s`: returns (frames, T_C_view, K)
    and writes out_dir/<sweep>_<view>.png (mm), in `processes` processes."""
    from acdc_drake.scene.render_pool import render_in_processes

    intrinsics = CameraIntrinsics(config.lidar_width, config.lidar_height, 90.0)
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    step = max(int(round(config.lidar_every_s * config.rate_hz)), 1)
    frames = np.arange(0, len(T_WC), step)
    offsets = np.stack([lidar_view_offsets(T_WC[i], config) for i in frames])
    jobs = [(T_WC[i] @ T_CV, out_dir / f"{s:05d}_{k}.png")
            for s, i in enumerate(frames) for k, T_CV in enumerate(offsets[s])]
    render_in_processes(scene, intrinsics, jobs, _write_lidar_view, processes)
    return frames, offsets, intrinsics.K()


def _camera_fields(config: ScanConfig) -> dict:
    """The fields that change the camera frames (not the LIDAR sweeps)."""
    import dataclasses

    return {k: v for k, v in dataclasses.asdict(config).items() if not k.startswith("lidar_")}


def load_or_simulate_scan(
    scene: SceneModel,
    tmap: TraversabilityMap,
    scan_config: ScanConfig,
    odometry_config: OdometryConfig,
    intrinsics: CameraIntrinsics | None = None,
    renderer=None,
    processes: int = 1,
) -> ScanSequence:
    """The scene's simulated scan, rendered once (in `processes` processes
    without a `renderer`) and cached under
    cache_dir()/reconstruction/scans/<scene hash>_<config hash>/ (the
    LIDAR-like sweeps in a sibling entry)."""
    from acdc_drake.reconstruction.cache import computed_entry, config_hash, reconstruction_cache_root
    from acdc_drake.reconstruction.sequence import LidarSweeps

    from acdc_drake.scene import renderer as renderer_module

    intrinsics = intrinsics or CameraIntrinsics()
    # A renderer whose images change, or a new scan trajectory, re-renders.
    appearance = getattr(renderer_module, "RENDER_APPEARANCE_VERSION", "1")
    versions = {"render_appearance": appearance, "scan_trajectory": SCAN_TRAJECTORY_VERSION}
    key = f"{scene.name}_{scene.content_hash()}_{config_hash(_camera_fields(scan_config), intrinsics, versions)}"
    entry = reconstruction_cache_root() / "scans" / key
    def render_scan(tmp):
        seq = simulate_scan(scene, tmap, tmp, scan_config, odometry_config, intrinsics, renderer,
                            processes=processes)
        np.save(tmp / "T_WC.npy", seq.reference_T_WC)

    computed_entry(entry, render_scan)
    T_WC = np.load(entry / "T_WC.npy")
    lidar = None
    if scan_config.lidar_yaw_offsets_deg and scan_config.lidar_pitches_deg:
        lidar_entry = entry.parent / f"{key}_lidar_{config_hash(scan_config)}"

        def render_sweeps(tmp):
            frames, offsets, K = render_lidar_sweeps(scene, T_WC, scan_config, tmp / "depth", processes)
            np.savez(tmp / "sweeps.npz", frames=frames, T_C_view=offsets, K=K)

        computed_entry(lidar_entry, render_sweeps)
        with np.load(lidar_entry / "sweeps.npz") as data:
            lidar = LidarSweeps(
                frames=data["frames"], T_C_view=data["T_C_view"], K=data["K"], depth_dir=lidar_entry / "depth"
            )
    names = sorted(p.name for p in (entry / "image").iterdir())
    return _simulated_sequence(scene, T_WC, entry / "image", names,
                               [entry / "depth" / n.replace(".jpg", ".png") for n in names], intrinsics, scan_config,
                               odometry_config, lidar)
