"""Configuration of the exploration scan and reconstruction front end.

Every field has a default; all types load with pydrake's `yaml_load_typed`.
"""

from dataclasses import dataclass, field


@dataclass
class ScanConfig:
    """The simulated human-like handheld exploration scan (paper Sec. III:
    a person walks through every room with a VR rig, looking around)."""

    # Frame rate of the rendered video (Hz).
    rate_hz: float = 10.0
    # Mean walking speed (m/s); a person scanning walks slowly.
    walking_speed_mps: float = 0.5
    # Head (camera) height band (m above the floor); the height wanders
    # smoothly inside it.
    head_height_min_m: float = 1.2
    head_height_max_m: float = 1.8
    # Keep the walking path at least this far from obstacles (m).
    path_clearance_m: float = 0.35
    # Amplitude (deg) and period (s) of the side-to-side look-around that
    # is added to the walking heading (pulled toward open lines of sight).
    look_around_deg: float = 45.0
    look_around_period_s: float = 9.0
    # Pitch wander amplitude (deg), looking slightly down on average.
    pitch_amplitude_deg: float = 12.0
    pitch_mean_deg: float = -8.0
    # Seconds spent turning on the spot in the middle of each room.
    room_pan_s: float = 8.0
    # The person turns about their own vertical axis with the rig held
    # this far in front of it (m), so the camera circles rather than
    # spinning about its own centre: a pure rotation gives SfM no parallax
    # to triangulate from.  Shrunk per room where furniture is close.
    pan_radius_m: float = 0.3
    # Seed of the path's smooth random wander.
    seed: int = 0
    # LIDAR-like depth sweeps of the rig (the paper's map comes from a
    # LIDAR): every `lidar_every_s` seconds, depth views at these yaw
    # offsets (deg, about the rig's up axis) and pitches (deg), each
    # `lidar_width` x `lidar_height` px with a 90 deg field of view.
    # An empty yaw list disables them.
    lidar_every_s: float = 1.0
    lidar_yaw_offsets_deg: list[float] = field(default_factory=lambda: [0.0, 90.0, 180.0, 270.0])
    lidar_pitches_deg: list[float] = field(default_factory=lambda: [35.0, -35.0])
    lidar_width: int = 160
    lidar_height: int = 120


@dataclass
class OdometryConfig:
    """Simulated LIDAR/IMU-like onboard odometry: per-frame relative poses
    with white noise and slowly drifting biases, seeded."""

    # White translation noise: sigma = floor + fraction * step length (m).
    translation_noise_floor_m: float = 0.002
    translation_noise_fraction: float = 0.01
    # White rotation noise per frame (deg).
    rotation_noise_deg: float = 0.1
    # Random-walk yaw bias: rate drift density (deg/s per sqrt(s)).
    yaw_drift_deg_per_s_sqrt_s: float = 0.005
    # Scale error of the odometry (fraction, e.g. 0.01 = 1 % too long).
    scale_error: float = 0.01
    seed: int = 0


@dataclass
class SfmConfig:
    """pycolmap structure-from-motion (CPU)."""

    # SfM keyframes: a frame is given to SfM once the odometry has moved
    # `keyframe_translation_m` or turned `keyframe_rotation_deg` since the
    # last keyframe, and at least every `frame_stride`-th frame; the pose
    # graph bridges the others with odometry.  Thresholds of 0 and a
    # stride of 1 give SfM every frame.  The defaults suit the simulated
    # 10 Hz walking scan; a slow 30 Hz handheld clip such as the ICL living
    # room wants about 0.04 m / 4 deg.
    frame_stride: int = 6
    keyframe_translation_m: float = 0.25
    keyframe_rotation_deg: float = 12.0
    # Camera model: the intrinsics are known (calibrated camera) and kept
    # fixed unless `refine_focal_length`.
    refine_focal_length: bool = False
    # SIFT: most features per image and the first octave (-1 upsamples the
    # image 2x: slower, more features; 0 is native resolution).  Indoor
    # scans are mostly plain painted walls: at native resolution with
    # pycolmap's default threshold too few features survive for SfM to
    # register most keyframes, hence -1 and the low threshold below.
    max_num_features: int = 2048
    first_octave: int = -1
    # SIFT detection threshold (pycolmap's default is 0.0067); lower finds
    # features on faint textures such as painted walls.
    peak_threshold: float = 0.002
    # Upright SIFT (no orientation estimate): for a camera that does not
    # roll; rotation-invariant descriptors also match a texture to its
    # rotated copies (a tiled floor), which registers frames 90 deg off.
    upright_features: bool = False
    # Sequential matching: each frame is matched with the next `overlap`.
    sequential_overlap: int = 6
    # Vocabulary-free loop closure: every `loop_keyframe_stride`-th frame is
    # a keyframe; keyframes whose odometry positions lie within
    # `loop_max_distance_m` (and are at least `loop_min_index_gap` frames
    # apart) are matched too.  0 disables loop pairs.
    loop_keyframe_stride: int = 10
    loop_max_distance_m: float = 2.5
    loop_min_index_gap: int = 30
    # Incremental mapper: fewest 2D-3D inliers to register a frame and
    # fewest two-view inliers of the initial pair (pycolmap: 30 / 100).
    abs_pose_min_num_inliers: int = 30
    init_min_num_inliers: int = 100
    # pycolmap 4's fallback that places a frame from two-view geometry
    # alone when 2D-3D registration fails (no triangulated points needed).
    structure_less_fallback: bool = True
    # After mapping, pose the keyframes that no odometry-consistent model
    # part holds by LO-RANSAC absolute pose against the parts' triangulated
    # 3D points (sfm.register_leftover_frames), with at least
    # `leftover_min_inliers` inliers and this inlier ratio, accepted only
    # where the part stays consistent with the odometry (the same check as
    # below).  Fewer inliers than the mapper's 30 are allowed because the
    # odometry check rejects a wrong pose, and the frames the mapper leaves
    # out are mostly of faint walls with few matches.
    register_leftover_frames: bool = True
    leftover_min_inliers: int = 15
    # A left-over frame's keypoint matched to keypoints the mapper did not
    # triangulate in two or more held frames (directly or along those
    # frames' own matches) is triangulated from their poses when the rays
    # meet at this angle (deg; 0 disables) and reproject within
    # `leftover_triangulate_max_error_px`.
    leftover_triangulate_min_angle_deg: float = 1.0
    leftover_triangulate_max_error_px: float = 2.0
    leftover_min_inlier_ratio: float = 0.25
    # Then RGB-D registration of the frames still left over
    # (sfm.register_leftover_frames_with_depth): their verified SIFT matches
    # with a part's frames, lifted to 3D with those frames' depth, give
    # LO-RANSAC absolute pose the same floor (`leftover_min_inliers`,
    # `leftover_min_inlier_ratio`) and the same odometry check.  Faint
    # walls give many two-view matches but few triangulated tracks, so depth
    # supplies the 3D points the step above lacks.  Needs depth; readings
    # beyond `leftover_depth_max_m` or
    # varying by more than `leftover_depth_max_relative_step` around a
    # keypoint (a depth edge) are not used.
    leftover_depth_registration: bool = True
    leftover_depth_max_m: float = 6.0
    leftover_depth_max_relative_step: float = 0.03
    # Depth-to-model scale: median over this many mapper-registered frames
    # of the part nearest the left-over frame in time.
    leftover_depth_scale_frames: int = 6
    # RGB-D registration also needs the part, with the frame added, to fit
    # the odometry near the frame (its frames within `leftover_fit_window_s`,
    # at least 4) to a Sim(3) RMSE of at most `leftover_max_fit_rmse_m`, at
    # a scale within a factor `leftover_max_scale_ratio` of the depth scale
    # (sfm.local_odometry_fit).  A part can agree with the odometry step by
    # step yet be bent, or its structure disagree in scale with its motion;
    # sound parts fit the odometry to about a centimetre with scales a few
    # per cent apart, bent ones are off by several centimetres or tens of
    # per cent, and the thresholds sit between the two.
    leftover_max_fit_rmse_m: float = 0.03
    leftover_max_scale_ratio: float = 1.1
    leftover_fit_window_s: float = 5.0
    # Odometry consistency check of the SfM models (see
    # sfm.split_at_odometry_disagreements): a model is split where a step
    # between consecutive registered frames turns more than this (deg)
    # differently from the odometry, or, on steps of at least
    # `scale_check_min_step_m`, its length ratio departs from the model's
    # running median by more than this factor (a block registered on
    # repeated structure, such as a tiled floor, jumps in scale by far more;
    # short steps are too noisy to judge).
    max_rotation_disagreement_deg: float = 5.0
    max_scale_disagreement: float = 2.0
    scale_check_min_step_m: float = 0.1
    # Bundle adjustment iteration caps (speed vs. accuracy).
    ba_local_max_iterations: int = 10
    ba_global_max_iterations: int = 20
    # Run a global bundle adjustment when the model grew by this ratio.
    ba_global_frames_ratio: float = 1.4
    # CPU threads for feature extraction, matching and mapping.
    num_threads: int = 2
    # Reproducible SfM: with more than one thread pycolmap numbers the
    # images in the order their features finish, now and then gives an
    # image another keypoint, seeds geometric verification's RANSAC at
    # random and maps nondeterministically, so two runs of one scan register
    # different frames.  True extracts features in `num_threads` processes
    # of one thread each, over contiguous runs of frames appended in order
    # (the database one thread gives), fixes the verification seed and maps
    # single-threaded; matching keeps `num_threads`.  It costs the mapper's
    # wall time, not CPU time.
    reproducible: bool = True
    # Seed of the mapper and of geometric verification's RANSAC (with
    # `reproducible`).  Which frames register still depends on it, by a few
    # per cent of the keyframes; a fixed seed makes a scan's reconstruction
    # (and its cache entry) repeatable.
    random_seed: int = 0
    # pycolmap's own INFO log (several thousand lines per cottage scan) on
    # stderr; off, only its warnings and the stage's progress lines show.
    colmap_info_log: bool = False


@dataclass
class ScanMatchingConfig:
    """ICP between the rig's depth scans (consecutive and revisits)."""

    enabled: bool = True
    # Without LIDAR sweeps, a camera depth frame every this many seconds.
    every_s: float = 1.0
    # Point cloud: depth pixel stride, range cap (m), voxel filter (m).
    pixel_stride: int = 4
    max_depth_m: float = 6.0
    voxel_m: float = 0.08
    # Revisits: scans whose odometry positions are this close (m) and at
    # least `loop_min_scan_gap` scans apart.
    loop_max_distance_m: float = 1.5
    loop_min_scan_gap: int = 10
    # Look for a revisit from every n-th scan (its nearest later scan).
    loop_scan_stride: int = 3
    # Accept an alignment with at least this inlier fraction and at most
    # this inlier RMSE (m): good alignments sit near the voxel filter's
    # quantisation (about 0.4 voxel), wrong ones well above it.
    min_fitness: float = 0.5
    max_rmse_m: float = 0.06
    # Factor noise: rotation (deg) and translation (m).
    rotation_sigma_deg: float = 0.3
    translation_sigma_m: float = 0.01


@dataclass
class PoseGraphConfig:
    """GTSAM pose graph fusing odometry with the SfM poses."""

    # SfM relative-pose factor noise: rotation (deg) and translation (m,
    # plus a fraction of the edge length).  SfM model parts bend by a few
    # per cent of their extent, so factors tighter than that impose the bend
    # on the fused trajectory; much looser (about 1 deg) ones let the
    # odometry's yaw drift through where one model spans the whole walk
    # (the pose-graph unit test).  bench_reconstruction measures the
    # resulting trajectory error.
    sfm_rotation_sigma_deg: float = 0.5
    sfm_translation_sigma_m: float = 0.005
    sfm_translation_sigma_fraction: float = 0.04
    # SfM factors link frame i with frames i + 2**k (in the part's frame
    # order) for k < this, so the part's shape beyond neighbours enters the
    # graph; loop closures between far-apart times come from the parts
    # that span them and the depth-scan revisits.
    sfm_edge_levels: int = 4
    # Robust kernel of the SfM factors ("huber" or "cauchy") and its
    # threshold in whitened units.  Cauchy, because a wrongly registered
    # block that survives the odometry check keeps pulling under Huber's
    # linear tail, while Cauchy's influence fades with the residual.
    robust_kernel: str = "cauchy"
    robust_threshold: float = 1.345
    # Inflate the odometry noise model by this factor (model mismatch).
    odometry_sigma_scale: float = 1.0


@dataclass
class MapConfig:
    """Traversability map from fused poses and depth."""

    # Voxel edge length (m); the simulated scene uses the scene's grid.
    voxel_size_m: float = 0.1
    # Also fuse the scan's LIDAR-like depth sweeps, where it has them.
    use_lidar: bool = True
    # Fuse every n-th frame's depth into the map.
    frame_stride: int = 2
    # Use every n-th depth pixel in each direction for the map.
    pixel_stride: int = 4
    # Depth readings beyond this are ignored (m).
    max_depth_m: float = 6.0
    # A voxel is free when observed in front of a surface by more than
    # this margin (m) in at least `min_free_observations` frames.
    free_margin_m: float = 0.05
    min_free_observations: int = 1
    # Voxels within this radius (m) of the scanner's path are free (it
    # moved through them).
    trajectory_free_radius_m: float = 0.2
    # A depth point occupies the voxel it falls in only when it lies within
    # this many voxel edges of the voxel's centre.  0.87 (more than
    # sqrt(3)/2) counts the whole cube; 0.5 would be the reference map's own
    # rule (an obstacle within half a voxel of the centre) and keeps
    # doorways their width with exact poses, but with the fused poses'
    # few-centimetre error it loses thin furniture; doorways keep their
    # width through `free_to_hit_ratio` below instead.
    surface_hit_radius_voxels: float = 0.87
    # A depth point also counts for a neighbouring voxel when it lies within
    # this distance (m) of that voxel's cube, except within
    # `free_overrule_path_radius_m` of the scanner's path.  A face on or
    # near a voxel boundary then occupies the voxels on both sides, as the
    # reference rule does, whichever way the fused poses' error (about as
    # large as this) moves its points.  Near the path, where doorways are,
    # the extra hits would outnumber the free views through a doorway's
    # edge voxels and narrow a 1 m door by a voxel a side.  0 counts the
    # voxel a point falls in only.
    surface_hit_tolerance_m: float = 0.015
    # A voxel is occupied when it holds at least this many such points.
    min_surface_hits: int = 2
    # ... unless at least this many times as many views saw clearly through
    # its centre as put a point in it: free observations overrule a few
    # noisy hits, such as a door jamb's points that pose error moved a few
    # centimetres into the opening, which would narrow a 1 m doorway by a
    # voxel per side and close it to the planner.  A jamb voxel that pose
    # error pushed into the opening is seen clearly through by one and a
    # half to two times as many views as put a point in it; the face of a
    # closed door or a wall by far fewer, since rays seldom go on past it.
    # 0 disables.
    free_to_hit_ratio: float = 1.5
    # A view sees clearly through a voxel's centre when the surface it
    # measures lies at least this far (m) behind the centre: a ray that
    # grazes a surface voxel rarely goes on that far, a ray through a
    # doorway does.
    free_overrule_margin_m: float = 0.3
    # Free observations overrule hits only within this horizontal distance
    # (m) of the scanner's path, where a person walked and so passed the
    # doorways (a path through a 1 m door's middle passes its jambs at about
    # 0.5 m); elsewhere, thin furniture that rays graze keeps its voxels.
    # 0: everywhere.
    free_overrule_path_radius_m: float = 0.6
    # TSDF mesh for rendering: voxel size (m) and truncation (m).
    tsdf_voxel_m: float = 0.03
    tsdf_truncation_m: float = 0.12
    # Integrate every n-th frame into the TSDF mesh.
    tsdf_frame_stride: int = 2


@dataclass
class ReconstructionConfig:
    """Exploration scan and reconstruction front end (paper Sec. III inputs)."""

    # Render from the ground-truth scene ("ground_truth") or from the mesh
    # reconstructed from the scan ("reconstructed_mesh").
    render_source: str = "ground_truth"
    scan: ScanConfig = field(default_factory=ScanConfig)
    odometry: OdometryConfig = field(default_factory=OdometryConfig)
    sfm: SfmConfig = field(default_factory=SfmConfig)
    scan_matching: ScanMatchingConfig = field(default_factory=ScanMatchingConfig)
    pose_graph: PoseGraphConfig = field(default_factory=PoseGraphConfig)
    map: MapConfig = field(default_factory=MapConfig)
    # Processes that render the exploration scan's frames (each with its
    # own renderer; the frames are the same whatever the count).  Two uses
    # both cores of a small machine; rendering is the scan's only work.
    render_processes: int = 2
    # Fewer frames than this cannot be reconstructed.
    min_frames: int = 10
    # Fewer SfM-registered frames than this fraction is an error (the
    # scan does not overlap enough to reconstruct).
    min_registered_fraction: float = 0.5
