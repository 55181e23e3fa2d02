"""The reconstruction front end as one function: SfM -> pose graph ->
traversability map (+ optional TSDF mesh), cached on disk.

`reconstruct(sequence, config)` is the pure core the `ReconstructionFrontEnd`
system calls; it can be called from a test or a script without a diagram.
"""

from __future__ import annotations

import dataclasses
import json
import logging
import os
import sys
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from acdc_drake.core.errors import AcdcInputError
from acdc_drake.core.progress import heartbeat
from acdc_drake.reconstruction.cache import computed_entry, config_hash, is_complete, reconstruction_cache_root
from acdc_drake.reconstruction.config import ReconstructionConfig
from acdc_drake.reconstruction.mapping import fuse_traversability, tsdf_mesh
from acdc_drake.reconstruction.odometry import integrate_odometry
from acdc_drake.reconstruction.pose_graph import fuse_poses
from acdc_drake.reconstruction.sequence import ScanSequence
from acdc_drake.reconstruction.sfm import (
    colmap_log,
    register_leftover_frames,
    register_leftover_frames_with_depth,
    run_sfm,
    select_keyframes,
    split_at_odometry_disagreements,
)
from acdc_drake.scene.traversability import TraversabilityMap

log = logging.getLogger(__name__)


@dataclass
class GridSpec:
    """The voxel grid to build the map on (e.g. the ground-truth map's)."""

    origin: list[float]
    shape: list[int]


@dataclass
class ReconstructionResult:
    sequence: ScanSequence
    T_WC: np.ndarray  # fused metric trajectory (N, 4, 4)
    registered: np.ndarray  # bool (N,): SfM registered this frame
    sfm_frames: np.ndarray  # indices of the frames given to SfM
    traversability: TraversabilityMap | None  # None for a trajectory with no map yet
    mesh_path: Path | None = None  # coloured TSDF mesh (PLY), if built
    stats: dict = field(default_factory=dict)
    cache_entry: Path | None = None  # the cache folder it was loaded from

    @property
    def registered_fraction(self) -> float:
        """Fraction of the frames given to SfM (the keyframes) that SfM
        posed from image features (2D-3D registration in pycolmap's
        incremental mapper) inside a model part whose motion agrees with the
        odometry (sfm.split_at_odometry_disagreements)."""
        return float(self.registered[self.sfm_frames].mean())


def _validate(sequence: ScanSequence, config: ReconstructionConfig) -> None:
    n = sequence.num_frames
    if n < config.min_frames:
        raise AcdcInputError(
            f"scan {sequence.name!r} has {n} frames; at least reconstruction.min_frames = {config.min_frames} are needed"
        )
    if sequence.odometry.shape != (n - 1, 4, 4):
        raise AcdcInputError(
            f"scan {sequence.name!r}: {n} frames need {n - 1} odometry steps, got {len(sequence.odometry)}"
        )
    if sequence.reference_T_WC is not None and len(sequence.reference_T_WC) != n:
        raise AcdcInputError(
            f"scan {sequence.name!r}: {n} frames but {len(sequence.reference_T_WC)} reference poses"
        )
    if sequence.depth_paths is None or len(sequence.depth_paths) != n:
        raise AcdcInputError(f"scan {sequence.name!r}: the traversability map needs one depth image per frame")
    if config.sfm.frame_stride < 1:
        raise AcdcInputError("reconstruction.sfm.frame_stride must be >= 1")


def poses_cache_key(sequence: ScanSequence, config: ReconstructionConfig) -> str:
    """Key of the fused trajectory: the scan's content and every setting of
    SfM, scan matching and the pose graph (not the map's)."""
    # How much pycolmap logs does not change the result.
    sfm = {k: v for k, v in dataclasses.asdict(config.sfm).items() if k != "colmap_info_log"}
    return f"{sequence.name}_{sequence.content_hash()}_" + config_hash(
        sfm, config.scan_matching, config.pose_graph, config.odometry, config.min_registered_fraction,
    )


# Bump when the map fusion (mapping.py) makes different maps from the same
# settings (part of the map cache key).
MAP_FUSION_VERSION = "4"


def cache_key(sequence: ScanSequence, config: ReconstructionConfig, grid: GridSpec | None, build_mesh: bool) -> str:
    """Key of the maps built on a fused trajectory: its key plus the map
    settings, the fusion version, the grid and whether a mesh is built."""
    return poses_cache_key(sequence, config) + "_map_" + config_hash(config.map, grid, build_mesh, MAP_FUSION_VERSION)


def reconstruct(
    sequence: ScanSequence,
    config: ReconstructionConfig,
    grid: GridSpec | None = None,
    build_mesh: bool = False,
    use_cache: bool = True,
    before_sfm=None,
) -> ReconstructionResult:
    """Fused trajectory and traversability map (and mesh) of a scan.

    Two cache levels under cache_dir()/reconstruction/: the fused
    trajectory (SfM + pose graph, the slow part) by `poses_cache_key`, and
    the maps built on it by `cache_key`, so that a change of map settings
    re-fuses the maps without rerunning SfM.  `before_sfm(sequence)` is
    called when SfM is about to run (not when its result is cached), to
    start work that can share the machine with it."""
    _validate(sequence, config)
    root = reconstruction_cache_root()
    entry = root / cache_key(sequence, config, grid, build_mesh)
    if use_cache and is_complete(entry):
        return _load(entry, sequence)
    poses_entry = root / "poses" / poses_cache_key(sequence, config)
    if before_sfm is not None and not (use_cache and is_complete(poses_entry)):
        before_sfm(sequence)
    computed_entry(poses_entry, lambda tmp: _save_poses(_compute_poses(sequence, config), tmp), use_cache)
    poses = _load_poses(poses_entry, sequence)
    computed_entry(entry, lambda tmp: _save(_compute_maps(poses, config, grid, build_mesh, tmp), tmp), use_cache)
    return _load(entry, sequence)


def _compute_poses(sequence: ScanSequence, config: ReconstructionConfig) -> ReconstructionResult:
    """SfM, scan matching and the pose graph: the fused trajectory, with no
    map yet (`traversability` is None)."""
    stats = {}
    t0 = time.perf_counter()
    n = sequence.num_frames
    T_odo = integrate_odometry(sequence.T_W0, sequence.odometry)
    sfm_frames = select_keyframes(sequence.odometry, config.sfm)
    _progress(f"SfM on {len(sfm_frames)} keyframes of {n} frames (features, matching, mapping)")
    with tempfile.TemporaryDirectory(prefix="acdc_sfm_") as work, colmap_log(config.sfm.colmap_info_log), \
            heartbeat("reconstruction", "SfM"):
        models = run_sfm(
            sequence.image_dir,
            [sequence.image_names[i] for i in sfm_frames],
            sequence.K,
            Path(work),
            config.sfm,
            T_odo[sfm_frames, :3, 3],
        )
        # Back from SfM input indices to frame indices.
        for m in models:
            m.frame_poses = {int(sfm_frames[k]): T for k, T in m.frame_poses.items()}
        stats["sfm_mapper_model_sizes"] = [len(m.frame_poses) for m in models]
        # Keep only the parts of the models whose motion agrees with the
        # odometry; a frame counts as registered only inside such a part.
        models = _odometry_consistent_parts(models, T_odo, config)
        stats["sfm_consistent_mapper_frames"] = len(set().union(*(m.frame_poses for m in models))) if models else 0
        # Both left-over steps: frame -> SfM image name, and the check a
        # part with a new frame must pass.
        name_of_frame = {int(f): sequence.image_names[f] for f in sfm_frames}

        def stays_one_part(part, q):
            return _stays_one_part(part, T_odo, config)

        if config.sfm.register_leftover_frames:
            # Frames the mapper left out (or posed inconsistently): absolute
            # pose against the parts' 3D points, then the same check again.
            models, added = register_leftover_frames(
                models,
                Path(work) / "database.db",
                name_of_frame,
                config.sfm.leftover_min_inliers,
                config.sfm.leftover_min_inlier_ratio,
                is_consistent=stays_one_part,
                triangulate_min_angle_deg=config.sfm.leftover_triangulate_min_angle_deg,
                triangulate_max_error_px=config.sfm.leftover_triangulate_max_error_px,
            )
            stats["sfm_leftover_frames_posed"] = added
            models = _odometry_consistent_parts(models, T_odo, config)
        if config.sfm.leftover_depth_registration and sequence.depth_paths is not None:
            # Still left over: RGB-D registration against the parts' frames'
            # depth, then the same check again.
            models, added = register_leftover_frames_with_depth(
                models,
                Path(work) / "database.db",
                name_of_frame,
                sequence.read_depth,
                config.sfm.leftover_min_inliers,
                config.sfm.leftover_min_inlier_ratio,
                is_consistent=stays_one_part,
                max_depth_m=config.sfm.leftover_depth_max_m,
                max_relative_depth_step=config.sfm.leftover_depth_max_relative_step,
                scale_frames=config.sfm.leftover_depth_scale_frames,
                T_odometry=T_odo,
                fit_window=int(round(config.sfm.leftover_fit_window_s * sequence.rate_hz)),
                max_fit_rmse_m=config.sfm.leftover_max_fit_rmse_m,
                max_scale_ratio=config.sfm.leftover_max_scale_ratio,
            )
            stats["sfm_leftover_frames_posed_with_depth"] = added
            models = _odometry_consistent_parts(models, T_odo, config)
    for m in models:
        m.reconstruction = None  # pycolmap objects are not needed downstream
    t1 = time.perf_counter()
    stats["sfm_seconds"] = t1 - t0
    stats["sfm_model_sizes"] = [len(m.frame_poses) for m in models]
    num_registered = len(set().union(*(m.frame_poses for m in models))) if models else 0
    _progress(f"SfM registered {num_registered} of {len(sfm_frames)} keyframes in {len(models)} part(s), {t1 - t0:.0f} s")
    matches = []
    num_scans = 0
    if config.scan_matching.enabled:
        from acdc_drake.reconstruction.scan_matching import match_scans, scan_frames

        _progress("aligning the depth scans")
        with heartbeat("reconstruction", "aligning the depth scans"):
            matches = match_scans(sequence, T_odo, config.scan_matching)
        num_scans = len(scan_frames(sequence, config.scan_matching))
        stats["scan_matching_seconds"] = time.perf_counter() - t1
        stats["num_scans"] = num_scans
        stats["num_scan_matches"] = len(matches)
        stats["num_scan_loop_matches"] = sum(1 for m in matches if m.j - m.i > sequence.rate_hz * 5)
    sfm_ok = num_registered >= config.min_registered_fraction * len(sfm_frames)
    consecutive = sum(1 for m in matches if m.j - m.i <= sequence.rate_hz * 5)
    scans_ok = num_scans > 1 and consecutive >= config.min_registered_fraction * (num_scans - 1)
    if not (sfm_ok or scans_ok):
        raise AcdcInputError(
            f"SfM registered only {num_registered} of {len(sfm_frames)} frames of scan {sequence.name!r} "
            f"(reconstruction.min_registered_fraction = {config.min_registered_fraction})"
            + (f" and only {consecutive} of {max(num_scans - 1, 0)} consecutive depth scans aligned" if config.scan_matching.enabled else "")
            + ": the frames do not overlap or are too textureless; record a slower, denser scan"
        )
    if sequence.reference_T_WC is not None and models:
        # Evaluation only: the largest SfM model alone, Sim(3)-aligned.
        from acdc_drake.reconstruction.geometry import ate_rmse

        frames = sorted(models[0].frame_poses)
        stats["sfm_only_ate_rmse_m"] = ate_rmse(
            np.array([models[0].frame_poses[f][:3, 3] for f in frames]), sequence.reference_T_WC[frames, :3, 3]
        )
    sm = config.scan_matching
    _progress("pose graph (odometry, SfM and scan factors)")
    t_graph = time.perf_counter()
    with heartbeat("reconstruction", "pose graph"):
        fusion = fuse_poses(
            sequence.odometry, sequence.T_W0, models, sequence.rate_hz, config.odometry, config.pose_graph,
            scan_matches=matches, scan_sigmas=(sm.rotation_sigma_deg, sm.translation_sigma_m),
        )
    t2 = time.perf_counter()
    stats.update(
        pose_graph_seconds=t2 - t_graph,
        model_scales=fusion.model_scales,
        num_sfm_factors=fusion.num_sfm_factors,
        num_sfm_outliers=fusion.num_sfm_outliers,
    )
    stats["poses_seconds"] = t2 - t0
    return ReconstructionResult(
        sequence=sequence,
        T_WC=fusion.T_WC,
        registered=fusion.registered,
        sfm_frames=sfm_frames,
        traversability=None,
        stats=stats,
    )


def _compute_maps(poses: ReconstructionResult, config, grid, build_mesh, out_dir: Path) -> ReconstructionResult:
    """Traversability map (and mesh) from the fused trajectory and depth."""
    sequence = poses.sequence
    n = sequence.num_frames
    stats = dict(poses.stats)
    t2 = time.perf_counter()
    _progress("fusing the traversability map from the fused poses and depth")
    with heartbeat("reconstruction", "traversability map"):
        tmap = fuse_traversability(
            sequence,
            poses.T_WC,
            config.map,
            origin=None if grid is None else np.array(grid.origin),
            shape=None if grid is None else tuple(grid.shape),
            frames=list(range(0, n, max(config.map.frame_stride, 1))),
        )
    t3 = time.perf_counter()
    stats["map_seconds"] = t3 - t2
    mesh_path = None
    if build_mesh:
        import open3d as o3d

        lo = tmap.origin
        hi = tmap.origin + np.array(tmap.shape) * tmap.resolution
        _progress("TSDF mesh")
        with heartbeat("reconstruction", "TSDF mesh"):
            mesh = tsdf_mesh(sequence, poses.T_WC, config.map, (lo, hi))
        mesh_path = out_dir / "mesh.ply"
        o3d.io.write_triangle_mesh(str(mesh_path), mesh)
        stats["mesh_seconds"] = time.perf_counter() - t3
        stats["mesh_triangles"] = len(mesh.triangles)
    stats["seconds"] = stats.get("poses_seconds", 0.0) + time.perf_counter() - t2
    return ReconstructionResult(
        sequence=sequence,
        T_WC=poses.T_WC,
        registered=poses.registered,
        sfm_frames=poses.sfm_frames,
        traversability=tmap,
        mesh_path=mesh_path,
        stats=stats,
    )


def _progress(message: str) -> None:
    print(f"[reconstruction] {message}", file=sys.stderr, flush=True)


def _odometry_consistent_parts(models, T_odo, config: ReconstructionConfig):
    return split_at_odometry_disagreements(
        models,
        T_odo,
        config.sfm.max_rotation_disagreement_deg,
        config.sfm.max_scale_disagreement,
        config.sfm.scale_check_min_step_m,
    )


def _stays_one_part(model, T_odo, config: ReconstructionConfig) -> bool:
    parts = _odometry_consistent_parts([model], T_odo, config)
    return len(parts) == 1 and len(parts[0].frame_poses) == len(model.frame_poses)


def _save(result: ReconstructionResult, out_dir: Path) -> None:
    np.savez_compressed(
        out_dir / "trajectory.npz", T_WC=result.T_WC, registered=result.registered, sfm_frames=result.sfm_frames
    )
    result.traversability.save(out_dir / "traversability.npz")
    (out_dir / "stats.json").write_text(json.dumps(result.stats, indent=1))


def _save_poses(poses: ReconstructionResult, out_dir: Path) -> None:
    np.savez_compressed(
        out_dir / "trajectory.npz", T_WC=poses.T_WC, registered=poses.registered, sfm_frames=poses.sfm_frames
    )
    (out_dir / "stats.json").write_text(json.dumps(poses.stats, indent=1))


def _load_poses(entry: Path, sequence: ScanSequence) -> ReconstructionResult:
    with np.load(entry / "trajectory.npz") as data:
        T_WC, registered, sfm_frames = data["T_WC"], data["registered"], data["sfm_frames"]
    return ReconstructionResult(
        sequence=sequence, T_WC=T_WC, registered=registered, sfm_frames=sfm_frames, traversability=None,
        stats=json.loads((entry / "stats.json").read_text()),
    )


def _load(entry: Path, sequence: ScanSequence) -> ReconstructionResult:
    with np.load(entry / "trajectory.npz") as data:
        T_WC, registered, sfm_frames = data["T_WC"], data["registered"], data["sfm_frames"]
    mesh = entry / "mesh.ply"
    return ReconstructionResult(
        sequence=sequence,
        T_WC=T_WC,
        registered=registered,
        sfm_frames=sfm_frames,
        traversability=TraversabilityMap.load(entry / "traversability.npz"),
        mesh_path=mesh if mesh.exists() else None,
        stats=json.loads((entry / "stats.json").read_text()),
        cache_entry=entry,
    )


def update_stats(result: ReconstructionResult, **entries) -> None:
    """Add `entries` to the result's stats and to its cache entry's
    stats.json (replaced atomically: other runs may be reading it)."""
    result.stats.update(entries)
    if result.cache_entry is None:
        return
    path = result.cache_entry / "stats.json"
    stats = json.loads(path.read_text())
    stats.update(entries)
    tmp = path.with_name(f"stats.{os.getpid()}.tmp")
    tmp.write_text(json.dumps(stats, indent=1))
    os.replace(tmp, path)
