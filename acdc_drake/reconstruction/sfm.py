"""pycolmap structure-from-motion on a scan (CPU).

SIFT features, matching of each frame with its next few frames plus
vocabulary-free loop pairs (keyframes that the odometry prior places near
each other), then incremental mapping with the known intrinsics.  The
result is one or more SfM models, each in its own arbitrary similarity
frame; the pose graph fixes scale and gauge with the odometry.
"""

from __future__ import annotations

import contextlib
import functools
import logging
import shutil
from dataclasses import dataclass
from typing import Any, Callable
from pathlib import Path

import numpy as np

from acdc_drake.reconstruction.config import SfmConfig
from acdc_drake.reconstruction.geometry import invert

log = logging.getLogger(__name__)


@dataclass
class SfmModel:
    """Poses T_MC (camera-to-model, 4x4) of the frames one SfM model registered."""

    frame_poses: dict[int, np.ndarray]
    num_points: int
    focal_px: float
    # The pycolmap Reconstruction the poses came from (its 3D points let
    # register_leftover_frames pose more frames); None in unit tests.
    reconstruction: Any = None


def select_keyframes(odometry: np.ndarray, config: SfmConfig) -> np.ndarray:
    """Indices of the frames to give SfM (see SfmConfig.frame_stride)."""
    from acdc_drake.reconstruction.geometry import rotation_angle

    n = len(odometry) + 1
    if config.keyframe_translation_m <= 0 and config.keyframe_rotation_deg <= 0:
        return np.arange(0, n, max(config.frame_stride, 1))
    keys = [0]
    T_since = np.eye(4)
    for i in range(1, n):
        T_since = T_since @ odometry[i - 1]
        moved = config.keyframe_translation_m > 0 and np.linalg.norm(T_since[:3, 3]) >= config.keyframe_translation_m
        turned = config.keyframe_rotation_deg > 0 and np.degrees(rotation_angle(T_since[:3, :3])) >= config.keyframe_rotation_deg
        if moved or turned or i - keys[-1] >= config.frame_stride or i == n - 1:
            keys.append(i)
            T_since = np.eye(4)
    return np.array(keys)


def candidate_pairs(num_frames: int, positions: np.ndarray | None, config: SfmConfig) -> list[tuple[int, int]]:
    """Frame pairs to match: sequential (each frame with its next
    `sequential_overlap`) plus keyframe loop pairs that the odometry
    positions place within `loop_max_distance_m`."""
    pairs = set()
    for i in range(num_frames):
        for d in range(1, config.sequential_overlap + 1):
            if i + d < num_frames:
                pairs.add((i, i + d))
    if config.loop_keyframe_stride > 0 and positions is not None:
        keys = np.arange(0, num_frames, config.loop_keyframe_stride)
        P = np.asarray(positions)[keys]
        dist = np.linalg.norm(P[:, None] - P[None], axis=-1)
        for a in range(len(keys)):
            for b in range(a + 1, len(keys)):
                if keys[b] - keys[a] >= config.loop_min_index_gap and dist[a, b] <= config.loop_max_distance_m:
                    pairs.add((int(keys[a]), int(keys[b])))
    return sorted(pairs)


def run_sfm(
    image_dir: Path,
    image_names: list[str],
    K: np.ndarray,
    workdir: Path,
    config: SfmConfig,
    odometry_positions: np.ndarray | None = None,
) -> list[SfmModel]:
    """Reconstruct the frames; returns the SfM models, largest first (empty
    when nothing could be registered).  `workdir` is scratch space."""
    import pycolmap

    workdir = Path(workdir)
    if workdir.exists():
        shutil.rmtree(workdir)
    workdir.mkdir(parents=True)
    database = workdir / "database.db"

    extract_features(database, image_dir, list(image_names), K, config)

    pairs = candidate_pairs(len(image_names), odometry_positions, config)
    pair_file = workdir / "pairs.txt"
    pair_file.write_text("".join(f"{image_names[a]} {image_names[b]}\n" for a, b in pairs))
    matching = pycolmap.FeatureMatchingOptions()
    matching.use_gpu = False
    matching.num_threads = config.num_threads
    pairing = pycolmap.ImportedPairingOptions()
    pairing.match_list_path = str(pair_file)
    verification = pycolmap.TwoViewGeometryOptions()
    if config.reproducible:
        verification.ransac.random_seed = config.random_seed
    pycolmap.match_image_pairs(
        database, matching_options=matching, pairing_options=pairing, verification_options=verification,
        device=pycolmap.Device.cpu,
    )

    reconstructions = pycolmap.incremental_mapping(database, image_dir, workdir / "sparse", options=mapping_options(config))

    index_of = {name: i for i, name in enumerate(image_names)}
    models = []
    for rec in reconstructions.values():
        poses = {}
        for image in rec.images.values():
            if image.has_pose and image.name in index_of:
                poses[index_of[image.name]] = invert(_as_4x4(image.cam_from_world().matrix()))
        if poses:
            focal = float(next(iter(rec.cameras.values())).params[0])
            models.append(SfmModel(frame_poses=poses, num_points=rec.num_points3D(), focal_px=focal, reconstruction=rec))
    models.sort(key=lambda m: -len(m.frame_poses))
    log.info("SfM: %d models, sizes %s", len(models), [len(m.frame_poses) for m in models])
    return models


def _extract_with_pycolmap(database: Path, image_dir: Path, image_names: list[str], K: np.ndarray,
                           config: SfmConfig, threads: int) -> None:
    import pycolmap

    reader = pycolmap.ImageReaderOptions()
    if config.refine_focal_length:
        reader.camera_model = "SIMPLE_PINHOLE"
        reader.camera_params = f"{K[0, 0]},{K[0, 2]},{K[1, 2]}"
    else:
        reader.camera_model = "PINHOLE"
        reader.camera_params = f"{K[0, 0]},{K[1, 1]},{K[0, 2]},{K[1, 2]}"
    extraction = pycolmap.FeatureExtractionOptions()
    extraction.use_gpu = False
    extraction.num_threads = threads
    extraction.sift.max_num_features = config.max_num_features
    extraction.sift.first_octave = config.first_octave
    extraction.sift.peak_threshold = config.peak_threshold
    extraction.sift.upright = config.upright_features
    pycolmap.extract_features(
        database,
        image_dir,
        image_names=list(image_names),
        camera_mode=pycolmap.CameraMode.SINGLE,
        reader_options=reader,
        extraction_options=extraction,
        device=pycolmap.Device.cpu,
    )


def _extract_chunk(database: str, image_dir: str, image_names: list[str], K: np.ndarray, config: SfmConfig,
                   info_log: bool) -> None:
    """A worker process: one thread's features of a run of frames."""
    import signal

    signal.signal(signal.SIGINT, signal.SIG_IGN)  # the parent stops the workers
    with colmap_log(info_log):
        _extract_with_pycolmap(Path(database), Path(image_dir), image_names, K, config, threads=1)


def extract_features(database: Path, image_dir: Path, image_names: list[str], K: np.ndarray,
                     config: SfmConfig) -> None:
    """SIFT features of the frames into a new database, images numbered
    1..N in frame order.

    Reproducibly: pycolmap's extraction threads number the images in the
    order they finish and, with more than one thread, sometimes give an
    image a different keypoint, so `num_threads` processes each extract a
    contiguous run of frames on one thread and the runs are appended in
    order, which gives the database one thread gives."""
    if not config.reproducible:
        _extract_with_pycolmap(database, image_dir, image_names, K, config, config.num_threads)
        return
    processes = max(1, min(int(config.num_threads), len(image_names) // 8))
    if processes == 1:
        _extract_with_pycolmap(database, image_dir, image_names, K, config, threads=1)
        return
    import pycolmap

    from acdc_drake.core.processes import spawned_pool

    bounds = np.linspace(0, len(image_names), processes + 1).round().astype(int)
    chunks = [image_names[a:b] for a, b in zip(bounds[:-1], bounds[1:])]
    parts = [database] + [database.with_name(f"{database.stem}_part{k}.db") for k in range(1, processes)]
    info_log = pycolmap.logging.minloglevel == 0
    with spawned_pool(processes) as pool:
        pool.starmap(_extract_chunk, [(str(db), str(image_dir), names, K, config, info_log)
                                      for db, names in zip(parts, chunks)])
    for part in parts[1:]:
        append_database(database, part)
        part.unlink()


def append_database(database: Path, part: Path) -> None:
    """Append the images, features and frames of `part` (extracted on its
    own, with the same single camera) after those of `database`: their ids
    continue from the last."""
    import sqlite3

    con = sqlite3.connect(str(database))
    try:
        with con:
            con.execute("ATTACH DATABASE ? AS part", (str(part),))
            cameras = [con.execute(f"SELECT model, width, height, params, prior_focal_length FROM {db}.cameras").fetchall()
                       for db in ("main", "part")]
            if cameras[0] != cameras[1] or len(cameras[0]) != 1:
                raise RuntimeError(f"SfM feature databases {database.name} and {part.name} have different cameras")
            images = con.execute("SELECT COALESCE(MAX(image_id), 0) FROM main.images").fetchone()[0]
            frames = con.execute("SELECT COALESCE(MAX(frame_id), 0) FROM main.frames").fetchone()[0]
            con.execute("INSERT INTO main.images SELECT image_id + ?, name, camera_id FROM part.images", (images,))
            con.execute("INSERT INTO main.keypoints SELECT image_id + ?, rows, cols, data FROM part.keypoints",
                        (images,))
            con.execute("INSERT INTO main.descriptors SELECT image_id + ?, type, rows, cols, data FROM part.descriptors",
                        (images,))
            con.execute("INSERT INTO main.frames SELECT frame_id + ?, rig_id FROM part.frames", (frames,))
            con.execute("INSERT INTO main.frame_data SELECT frame_id + ?, data_id + ?, sensor_id, sensor_type "
                        "FROM part.frame_data", (frames, images))
        con.execute("DETACH DATABASE part")
    finally:
        con.close()


@contextlib.contextmanager
def colmap_log(info: bool):
    """pycolmap's glog threshold inside the block: INFO (0) when `info`,
    else WARNING (1)."""
    import pycolmap

    before = pycolmap.logging.minloglevel
    pycolmap.logging.minloglevel = 0 if info else 1
    try:
        yield
    finally:
        pycolmap.logging.minloglevel = before


def mapping_options(config: SfmConfig):
    """pycolmap incremental-mapper options for the known, fixed intrinsics."""
    import pycolmap

    mapping = pycolmap.IncrementalPipelineOptions()
    mapping.num_threads = 1 if config.reproducible else config.num_threads
    mapping.extract_colors = False
    mapping.random_seed = config.random_seed
    mapping.ba_refine_focal_length = config.refine_focal_length
    mapping.ba_refine_extra_params = False
    mapping.mapper.abs_pose_refine_focal_length = config.refine_focal_length
    mapping.mapper.abs_pose_refine_extra_params = False
    mapping.ba_local_max_num_iterations = config.ba_local_max_iterations
    mapping.ba_global_max_num_iterations = config.ba_global_max_iterations
    mapping.ba_global_frames_ratio = config.ba_global_frames_ratio
    mapping.ba_local_max_refinements = 1
    mapping.ba_global_max_refinements = 1
    mapping.min_model_size = 5
    mapping.mapper.abs_pose_min_num_inliers = config.abs_pose_min_num_inliers
    mapping.mapper.init_min_num_inliers = config.init_min_num_inliers
    mapping.structure_less_registration_fallback = config.structure_less_fallback
    return mapping


def _as_4x4(M: np.ndarray) -> np.ndarray:
    T = np.eye(4)
    T[:3, :4] = M
    return T


def split_at_odometry_disagreements(
    models: list[SfmModel],
    T_odometry: np.ndarray,
    max_rotation_deg: float,
    max_scale_ratio: float,
    min_step_m: float = 0.03,
    min_size: int = 3,
) -> list[SfmModel]:
    """Split each SfM model where its relative motion between consecutive
    registered frames disagrees with the odometry prior.

    Repeated structure (identical windows and doors on perpendicular walls,
    tiled floors) can make the incremental mapper continue a model with a
    block of frames turned by 90 or 180 deg or shifted: each block is
    self-consistent, the jump between blocks is not.  A step from frame a to
    the next registered frame b breaks the model when its rotation differs
    from the odometry's by more than `max_rotation_deg`, or, where the
    odometry moved at least `min_step_m`, when its length ratio (SfM units
    per metre) differs from the part's running median by more than a factor
    `max_scale_ratio`.  Parts with fewer than `min_size` frames are dropped
    (their frames count as unregistered).  `T_odometry` holds the
    odometry-integrated poses (N, 4, 4) indexed by frame."""
    from acdc_drake.reconstruction.geometry import relative, rotation_angle

    limit = np.radians(max_rotation_deg)
    out = []
    for model in models:
        frames = sorted(model.frame_poses)
        parts: list[list[int]] = []
        ratios: list[float] = []
        for a, b in zip([None] + frames[:-1], frames):
            if a is not None:
                sfm = relative(model.frame_poses[a], model.frame_poses[b])
                odo = relative(T_odometry[a], T_odometry[b])
                agrees = rotation_angle(sfm[:3, :3].T @ odo[:3, :3]) <= limit
                step = np.linalg.norm(odo[:3, 3])
                if agrees and step >= min_step_m:
                    ratio = np.linalg.norm(sfm[:3, 3]) / step
                    if ratios:
                        typical = float(np.median(ratios))
                        agrees = typical / max_scale_ratio <= ratio <= typical * max_scale_ratio
                    if agrees:
                        ratios.append(ratio)
                if agrees:
                    parts[-1].append(b)
                    continue
            parts.append([b])
            ratios = []
        for part in parts:
            if len(part) >= min_size:
                poses = {f: model.frame_poses[f] for f in part}
                out.append(
                    SfmModel(
                        frame_poses=poses, num_points=model.num_points, focal_px=model.focal_px,
                        reconstruction=model.reconstruction,
                    )
                )
    out.sort(key=lambda m: -len(m.frame_poses))
    return out


def register_leftover_frames(
    models: list[SfmModel],
    database_path: Path,
    name_of_frame: dict[int, str],
    min_inliers: int,
    min_inlier_ratio: float,
    is_consistent: Callable[[SfmModel, int], bool] | None = None,
    triangulate_min_angle_deg: float = 0.0,
    triangulate_max_error_px: float = 2.0,
) -> tuple[list[SfmModel], int]:
    """Pose the SfM frames that no (odometry-consistent) model part holds
    against the 3D points of the mapper's reconstructions.

    For a left-over frame q and a reconstruction, the 2D-3D correspondences
    are q's keypoints that two-view-verified matches link to keypoints of
    the reconstruction's posed images which observe one of its 3D points.
    Where a matched keypoint of a held frame (one in a part) has no 3D
    point, the track through it (q's match plus that frame's own matches
    with other held frames) is triangulated from the held frames' poses
    (`triangulate`, when `triangulate_min_angle_deg` > 0) and used too.
    pycolmap's LO-RANSAC absolute pose with refinement estimates q's pose
    from them: still a pose from image features.  An estimate needs at
    least `min_inliers` inliers and `min_inlier_ratio`; the one with most
    inliers goes to the part of its reconstruction, nearest in time first,
    for which `is_consistent(part with q added, q)` holds (the pipeline passes
    the odometry agreement check of split_at_odometry_disagreements: the
    part must stay one unbroken part, so a wrong pose is rejected rather
    than cutting it).  Frames are indexed as in `name_of_frame` (frame ->
    image name).  Returns the parts (augmented in place, same order) and
    the number of frames added."""
    import pycolmap

    held = set().union(*(m.frame_poses for m in models)) if models else set()
    leftovers = [f for f in sorted(name_of_frame) if f not in held]
    usable = [m for m in models if m.reconstruction is not None]
    if not leftovers or not usable:
        return models, 0
    db = pycolmap.Database.open(str(database_path))
    try:
        image_id = {image.name: image.image_id for image in db.read_all_images()}
        held_names = {name_of_frame[f] for f in held}

        def reconstruction_context(rec):
            """Per reconstruction, shared by all left-over frames: its camera,
            cached projection matrices of its posed images and, per held
            image, its verified matches with the other held images."""
            camera = rec.cameras[next(iter(rec.images.values())).camera_id]
            held_ids = [i for i, im in rec.images.items() if im.has_pose and im.name in held_names]
            projection = functools.cache(lambda i: camera.calibration_matrix() @ rec.images[i].cam_from_world().matrix())
            partner_matches = functools.cache(
                lambda r_id: [
                    (s_id, dict(np.asarray(db.read_two_view_geometry(r_id, s_id).inlier_matches, dtype=np.int64).reshape(-1, 2).tolist()))
                    for s_id in held_ids
                    if s_id != r_id and db.exists_two_view_geometry(r_id, s_id)
                ]
            )
            return rec, camera, projection, partner_matches

        contexts = [reconstruction_context(rec) for rec in {id(m.reconstruction): m.reconstruction for m in usable}.values()]
        added = 0
        for q in leftovers:
            q_id = image_id.get(name_of_frame[q])
            if q_id is None:
                continue
            keypoints = db.read_keypoints(q_id)
            candidates = []
            for rec, camera, projection, partner_matches in contexts:
                points2d, points3d, seen = [], [], set()
                # q's keypoints matched to untriangulated keypoints of the
                # held frames: (3x4 projection, pixel) per observation.
                untriangulated: dict[int, list] = {}

                def track_partners(r_id, kr):
                    return [(s_id, m[kr]) for s_id, m in partner_matches(r_id) if kr in m]

                for r_id, image in rec.images.items():
                    if r_id == q_id or not image.has_pose or not db.exists_two_view_geometry(q_id, r_id):
                        continue
                    matches = db.read_two_view_geometry(q_id, r_id).inlier_matches
                    observations = image.points2D
                    r_held = image.name in held_names
                    for kq, kr in np.asarray(matches, dtype=np.int64).reshape(-1, 2):
                        if kq in seen:
                            continue
                        if not observations[kr].has_point3D():
                            if r_held and triangulate_min_angle_deg > 0:
                                views = untriangulated.setdefault(int(kq), [])
                                views.append((projection(r_id), observations[kr].xy))
                                # The track goes on through r's own matches
                                # with other held frames.
                                for s_id, ks in track_partners(r_id, int(kr)):
                                    if s_id != q_id:
                                        views.append((projection(s_id), rec.images[s_id].points2D[ks].xy))
                            continue
                        seen.add(int(kq))
                        points2d.append(keypoints[kq, :2])
                        points3d.append(rec.points3D[observations[kr].point3D_id].xyz)
                for kq, views in untriangulated.items():
                    if kq in seen or len(views) < 2:
                        continue
                    X = triangulate(views, triangulate_max_error_px, triangulate_min_angle_deg)
                    if X is not None:
                        points2d.append(keypoints[kq, :2])
                        points3d.append(X)
                if len(points2d) < min_inliers:
                    continue
                estimate = pycolmap.estimate_and_refine_absolute_pose(
                    np.array(points2d, dtype=np.float64), np.array(points3d, dtype=np.float64), camera,
                    estimation_options=_seeded_absolute_pose_options(),
                )
                if estimate is None:
                    continue
                inliers = int(estimate["num_inliers"])
                if inliers < min_inliers or inliers < min_inlier_ratio * len(points2d):
                    continue
                candidates.append((inliers, id(rec), rec, invert(_as_4x4(estimate["cam_from_world"].matrix()))))
            if _insert_into_a_part(q, candidates, usable, is_consistent):
                added += 1
    finally:
        db.close()
    log.info("SfM: %d of %d leftover frames posed against the models' 3D points", added, len(leftovers))
    return models, added


def local_odometry_fit(
    frame_poses: dict[int, np.ndarray], T_odometry: np.ndarray, q: int, window: int
) -> tuple[float, float] | None:
    """Sim(3) fit of a part's camera positions onto the odometry's over the
    part's frames within `window` frames of q (where the odometry's drift is
    small): (model units per metre, RMSE in metres); None with fewer than 4
    such frames or no motion."""
    from acdc_drake.reconstruction.geometry import umeyama_sim3

    frames = [f for f in sorted(frame_poses) if abs(f - q) <= window]
    if len(frames) < 4:
        return None
    source = np.array([frame_poses[f][:3, 3] for f in frames])
    target = np.asarray(T_odometry)[frames, :3, 3]
    if np.ptp(source, axis=0).max() < 1e-12 or np.ptp(target, axis=0).max() < 1e-9:
        return None
    s, R, t = umeyama_sim3(source, target)
    return 1.0 / s, float(np.sqrt(((s * source @ R.T + t - target) ** 2).sum(1).mean()))


def _seeded_absolute_pose_options():
    """pycolmap's absolute pose options (12 px RANSAC threshold, as the
    mapper's) with a fixed seed, so a rerun poses the same frames."""
    import pycolmap

    options = pycolmap.AbsolutePoseEstimationOptions()
    options.ransac.random_seed = 0
    return options


def _insert_into_a_part(q, candidates, parts: list[SfmModel], is_consistent) -> bool:
    """Give frame q (pose estimates in the frames of their reconstructions,
    most inliers first) to the first part of that reconstruction, nearest
    in time first, that stays consistent with it."""
    for _, _, rec, T_MC in sorted(candidates, key=lambda c: -c[0]):
        same_model = [m for m in parts if m.reconstruction is rec]
        for model in sorted(same_model, key=lambda m: min(abs(f - q) for f in m.frame_poses)):
            trial = SfmModel({**model.frame_poses, q: T_MC}, model.num_points, model.focal_px, rec)
            if is_consistent is None or is_consistent(trial, q):
                model.frame_poses[q] = T_MC
                return True
    return False


def triangulate(views: list, max_error_px: float, min_angle_deg: float) -> np.ndarray | None:
    """Linear (DLT) triangulation of one point from (3x4 projection P = K
    [R|t], pixel) views; None unless it lies in front of every view,
    reprojects within `max_error_px` in each and the widest angle between
    two viewing rays is at least `min_angle_deg` (parallax)."""
    A = []
    for P, (u, v) in views:
        A.append(u * P[2] - P[0])
        A.append(v * P[2] - P[1])
    _, _, Vt = np.linalg.svd(np.array(A))
    if abs(Vt[-1, 3]) < 1e-12:
        return None
    X = Vt[-1, :3] / Vt[-1, 3]
    centres = []
    for P, uv in views:
        x = P @ np.append(X, 1.0)
        if x[2] <= 0 or np.linalg.norm(x[:2] / x[2] - np.asarray(uv)) > max_error_px:
            return None
        M = P[:, :3]
        centres.append(-np.linalg.solve(M, P[:, 3]))
    rays = [(X - c) / np.linalg.norm(X - c) for c in centres]
    widest = max(np.degrees(np.arccos(np.clip(a @ b, -1.0, 1.0))) for i, a in enumerate(rays) for b in rays[i + 1:])
    return X if widest >= min_angle_deg else None


def lift_keypoints(depth: np.ndarray, pixels: np.ndarray, K: np.ndarray, max_depth_m: float, max_relative_step: float):
    """Camera-frame points (M, 3, metres) of keypoints (M, 2; COLMAP pixel
    convention, centre of the top-left pixel at (0.5, 0.5)) from a depth
    image (m, z along the optical axis), and a validity mask.  A keypoint is
    valid where its pixel and its 3x3 neighbours hold depth in (0,
    max_depth_m) that varies by at most `max_relative_step` of it: SIFT
    keypoints sit on edges, and at a depth edge the reading may belong to
    the surface behind the feature."""
    pixels = np.asarray(pixels, dtype=float).reshape(-1, 2)
    H, W = depth.shape
    col = np.floor(pixels[:, 0]).astype(int)
    row = np.floor(pixels[:, 1]).astype(int)
    inside = (col >= 1) & (col < W - 1) & (row >= 1) & (row < H - 1)
    col, row = np.where(inside, col, 1), np.where(inside, row, 1)
    patch = np.stack([depth[row + dv, col + du] for dv in (-1, 0, 1) for du in (-1, 0, 1)], axis=1)
    finite = np.isfinite(patch).all(1)
    patch = np.where(np.isfinite(patch), patch, 0.0)
    z = patch[:, 4]
    valid = inside & finite & (patch.min(1) > 0) & (patch.max(1) < max_depth_m)
    valid &= (patch.max(1) - patch.min(1)) <= max_relative_step * np.maximum(z, 1e-9)
    rays = np.linalg.solve(K, np.column_stack([pixels, np.ones(len(pixels))]).T).T
    return rays * z[:, None], valid


def model_units_per_metre(rec, image_id: int, depth: np.ndarray, max_depth_m: float) -> float | None:
    """Scale of an SfM reconstruction at one posed image: the median ratio
    of its triangulated points' depth in that camera (model units) to the
    measured depth at their keypoints (m); None with fewer than 10 usable
    points."""
    image = rec.images[image_id]
    K = rec.cameras[image.camera_id].calibration_matrix()
    cam_from_world = image.cam_from_world().matrix()
    observed = [(p.xy, rec.points3D[p.point3D_id].xyz) for p in image.points2D if p.has_point3D()]
    if len(observed) < 10:
        return None
    pixels = np.array([xy for xy, _ in observed])
    X = np.array([xyz for _, xyz in observed])
    z_model = (X @ cam_from_world[:3, :3].T + cam_from_world[:3, 3])[:, 2]
    points, valid = lift_keypoints(depth, pixels, K, max_depth_m, 0.05)
    valid &= z_model > 0
    if valid.sum() < 10:
        return None
    return float(np.median(z_model[valid] / points[valid, 2]))


def register_leftover_frames_with_depth(
    models: list[SfmModel],
    database_path: Path,
    name_of_frame: dict[int, str],
    read_depth: Callable[[int], np.ndarray],
    min_inliers: int,
    min_inlier_ratio: float,
    is_consistent: Callable[[SfmModel, int], bool] | None = None,
    max_depth_m: float = 6.0,
    max_relative_depth_step: float = 0.03,
    scale_frames: int = 6,
    T_odometry: np.ndarray | None = None,
    fit_window: int = 50,
    max_fit_rmse_m: float = 0.03,
    max_scale_ratio: float = 1.1,
) -> tuple[list[SfmModel], int]:
    """RGB-D registration of the SfM frames no model part holds: pose a
    left-over frame q from its verified SIFT matches with the frames of a
    part, each matched keypoint of a part frame r lifted to 3D with r's
    depth image and r's pose in the part.

    Faint walls give frames whose features rarely form tracks the mapper
    triangulated in two or more views (register_leftover_frames finds < 15
    2D-3D matches there), yet hundreds of two-view-verified matches with
    their neighbours; a depth reading turns each such match into a 2D-3D
    correspondence.  Depth (m) is converted to the part's model units with
    the reconstruction's scale measured at the part's mapper-registered
    frames nearest q in time (model_units_per_metre, median over up to
    `scale_frames` frames).  Each of q's keypoints is used once (its match
    in the part frame nearest in time).  pycolmap's LO-RANSAC absolute pose
    with refinement needs at least `min_inliers` inliers and
    `min_inlier_ratio`; the estimate goes to its part only if
    `is_consistent(part with q added, q)` holds (the pipeline passes the
    odometry agreement check) and, given the odometry-integrated poses
    `T_odometry` (N, 4, 4), the part with q added fits them near q
    (local_odometry_fit over `fit_window` frames; at least 4 part frames)
    to a Sim(3) RMSE of at most `max_fit_rmse_m` at a scale within a factor
    `max_scale_ratio` of the depth scale used: a part can agree with the
    odometry step by step yet be bent, or its structure disagree in scale
    with its motion, and frames added to it would pull the fused
    trajectory.  Otherwise the next best part is tried.  Frames so posed
    join their part and lend their own depth to later left-over frames;
    sweeps repeat until one adds nothing.  `read_depth(frame)` returns the
    frame's depth (m).  Returns the parts (augmented in place) and the
    number of frames added."""
    import pycolmap

    usable = [m for m in models if m.reconstruction is not None]
    if not usable:
        return models, 0
    db = pycolmap.Database.open(str(database_path))
    try:
        image_id = {image.name: image.image_id for image in db.read_all_images()}
        depth = functools.cache(read_depth)

        def mapper_registered(part: SfmModel, f: int) -> bool:
            i = image_id.get(name_of_frame[f])
            if i is None or i not in part.reconstruction.images or not part.reconstruction.images[i].has_pose:
                return False
            image = part.reconstruction.images[i]
            return np.allclose(invert(_as_4x4(image.cam_from_world().matrix())), part.frame_poses[f], atol=1e-6)

        # Frames posed here never hold their reconstruction's own pose, so
        # which frames the mapper registered is fixed on entry.
        mapper_frames = [[f for f in part.frame_poses if mapper_registered(part, f)] for part in usable]

        @functools.cache
        def scale_at(part_index: int, f: int) -> float | None:
            part = usable[part_index]
            return model_units_per_metre(part.reconstruction, image_id[name_of_frame[f]], depth(f), max_depth_m)

        def part_scale(part_index: int, q: int) -> float | None:
            near = sorted(mapper_frames[part_index], key=lambda f: abs(f - q))
            scales = [s for s in (scale_at(part_index, f) for f in near[:scale_frames]) if s is not None]
            return float(np.median(scales)) if scales else None

        def correspondences(q_id: int, part: SfmModel, partners: list[int], scale: float, K: np.ndarray):
            """q's keypoint pixels and the model-frame points of their
            matches in the partner frames (nearest in time first), lifted
            with the partners' depth."""
            keypoints = db.read_keypoints(q_id)
            points2d, points3d, seen = [], [], set()
            for r in partners:
                r_id = image_id[name_of_frame[r]]
                matches = np.asarray(db.read_two_view_geometry(q_id, r_id).inlier_matches, dtype=np.int64).reshape(-1, 2)
                matches = matches[[int(kq) not in seen for kq in matches[:, 0]]] if len(matches) else matches
                if not len(matches):
                    continue
                X_C, valid = lift_keypoints(
                    depth(r), db.read_keypoints(r_id)[matches[:, 1], :2], K, max_depth_m, max_relative_depth_step
                )
                T_MC = part.frame_poses[r]
                X_M = (scale * X_C) @ T_MC[:3, :3].T + T_MC[:3, 3]
                for kq, X in zip(matches[valid, 0], X_M[valid]):
                    seen.add(int(kq))
                    points2d.append(keypoints[kq, :2])
                    points3d.append(X)
            return np.array(points2d, dtype=np.float64).reshape(-1, 2), np.array(points3d, dtype=np.float64).reshape(-1, 3)

        def agrees_with_odometry(trial: SfmModel, q: int, scale: float) -> bool:
            if T_odometry is not None:
                fit = local_odometry_fit(trial.frame_poses, T_odometry, q, fit_window)
                if fit is None or fit[1] > max_fit_rmse_m or max(fit[0] / scale, scale / fit[0]) > max_scale_ratio:
                    return False
            return is_consistent is None or is_consistent(trial, q)

        added_total = 0
        while True:
            held = set().union(*(m.frame_poses for m in usable))
            leftovers = [f for f in sorted(name_of_frame) if f not in held and name_of_frame[f] in image_id]
            added = 0
            for q in leftovers:
                q_id = image_id[name_of_frame[q]]
                candidates = []
                for part_index, part in enumerate(usable):
                    partners = sorted(
                        (f for f in part.frame_poses if f != q and db.exists_two_view_geometry(q_id, image_id[name_of_frame[f]])),
                        key=lambda f: abs(f - q),
                    )
                    scale = part_scale(part_index, q) if partners else None
                    if scale is None:
                        continue
                    camera = part.reconstruction.cameras[next(iter(part.reconstruction.images.values())).camera_id]
                    points2d, points3d = correspondences(q_id, part, partners, scale, camera.calibration_matrix())
                    if len(points2d) < min_inliers:
                        continue
                    estimate = pycolmap.estimate_and_refine_absolute_pose(
                        points2d, points3d, camera, estimation_options=_seeded_absolute_pose_options()
                    )
                    if estimate is None:
                        continue
                    inliers = int(estimate["num_inliers"])
                    if inliers < min_inliers or inliers < min_inlier_ratio * len(points2d):
                        continue
                    T_MC = invert(_as_4x4(estimate["cam_from_world"].matrix()))
                    candidates.append((inliers, len(points2d), part_index, T_MC, scale))
                for inliers, num_correspondences, part_index, T_MC, scale in sorted(candidates, key=lambda c: -c[0]):
                    part = usable[part_index]
                    trial = SfmModel({**part.frame_poses, q: T_MC}, part.num_points, part.focal_px, part.reconstruction)
                    if agrees_with_odometry(trial, q, scale):
                        part.frame_poses[q] = T_MC
                        added += 1
                        log.debug("RGB-D registration: frame %d, %d of %d inliers", q, inliers, num_correspondences)
                        break
            added_total += added
            if added == 0:
                break
    finally:
        db.close()
    log.info("SfM: %d left-over frames posed by RGB-D registration against the parts' depth", added_total)
    return models, added_total
