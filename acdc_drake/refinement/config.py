from dataclasses import dataclass, field


@dataclass
class KernelConfig:
    """GP prior k = outputscale * k_rot * k_trans + eps * delta (Sec. III-B).

    k_trans is squared-exponential on positions; k_rot is squared-exponential
    on an embedding of the rotation (yaw -> (cos, sin); 6-DoF: quaternion q ->
    q q^T), which depends only on the geodesic angle and is positive definite,
    unlike SE on the geodesic distance itself.  For small angles it behaves
    like exp(-angle^2 / (2 rot_lengthscale^2)).
    """

    # Long lengthscales (1 m, the trust region's radius; 45 deg, half its
    # yaw half-width) and a large prior variance: each won duel then tilts
    # the posterior over much of the region, so the Thompson draw keeps
    # moving along the direction that has been winning, and the GP can be
    # sure of a deterministic oracle's answers.  In the reference-view
    # robustness study (bench_refinement part 1, 7 starts x 3 seeds) 1.0 m /
    # 45 deg / 16 reached cos 0.95 in 8/21 runs against 6/21 for the earlier
    # 0.6 m / 30 deg / 4 (with the paper's +-30 deg trust region); with the
    # +-90 deg region, yaw lengthscales of 30 and 60 deg reached 17/21 and
    # 16/21 against 20/21 for 45 deg (analysis/bench_refinement_variants/).
    trans_lengthscale_m: float = 1.0
    rot_lengthscale_rad: float = 0.7854  # 45 deg
    # Prior variance of the latent utility; with the unit-scale Bradley-Terry
    # likelihood it also sets how many comparisons make the GP confident.
    outputscale: float = 16.0
    # White-noise term eps*delta; keeps K positive definite.
    eps: float = 1e-4


@dataclass
class EvidenceFitConfig:
    """Fitting the kernel hyperparameters to the Laplace evidence."""

    # Refit every `every` comparisons (0: never, keep the configured values).
    every: int = 0
    # Bounds on the fitted values (same units as KernelConfig).
    trans_lengthscale_bounds_m: list[float] = field(default_factory=lambda: [0.05, 3.0])
    rot_lengthscale_bounds_rad: list[float] = field(default_factory=lambda: [0.05, 3.0])
    outputscale_bounds: list[float] = field(default_factory=lambda: [0.1, 50.0])
    max_iterations: int = 30


@dataclass
class OracleConfig:
    """Which preference oracle judges the two views."""

    # "description" (encoder score + composition terms), "reference_view"
    # (cosine similarity to a target view) or "vlm" (OpenAI-compatible API).
    kind: str = "description"
    # Description oracle weights: score = text * cos(view, text)
    #   + center * cos(centre crop, text) - near * near_fraction - flat * flatness
    #   (the centre term for close shots only, see below).
    text_weight: float = 1.0
    center_weight: float = 0.5
    near_weight: float = 1.0
    flat_weight: float = 0.5
    # Depth below which a pixel counts as "facing an obstacle" (m).
    near_distance_m: float = 0.5
    # Share of the image (per side) kept in the centre crop.
    center_crop_fraction: float = 0.6
    # Camera height: score -= height_weight * metres by which the camera's
    # height above the visible floor (from the depth image and the camera's
    # attitude) lies outside [eye_level_min_m, eye_level_max_m].  A tour is
    # filmed from about chest height; without this term the encoder score
    # alone drew wide views down to 0.45-0.75 m (`bash dev.sh run`,
    # third session).  0 disables it.
    height_weight: float = 0.5
    eye_level_min_m: float = 1.0
    eye_level_max_m: float = 1.7
    # Cinematic priors by shot type, computed from the rendered view and
    # its depth only (never the scene's labels).  A waypoint's shot type
    # comes from the director's shot list; a waypoint without one is an
    # establishing shot.  Types listed in wide_shot_types are scored as
    # wide views of the room, those in close_shot_types as close shots;
    # others count as establishing.
    default_shot_type: str = "establishing"
    wide_shot_types: list[str] = field(default_factory=lambda: ["establishing", "reveal", "pan", "orbit", "rise"])
    close_shot_types: list[str] = field(default_factory=lambda: ["close", "dolly_in"])
    # Height bands [low, high] (m above the visible floor) that replace the
    # eye-level band for a shot type: a top-down view is taken from under
    # the ceiling, a low-angle one from near the floor.
    shot_height_bands_m: dict[str, list[float]] = field(
        default_factory=lambda: {"top_down": [1.8, 2.3], "low_angle": [0.4, 0.9]}
    )
    # Wide shots show much of their room: score += floor_weight *
    # min(floor area in view / floor_area_ref_m2, 1) + depth_weight *
    # min(median depth / depth_ref_m, 1).  The floor area counts the 0.25 m
    # cells that pixels at the floor's height (from the depth and the
    # camera's attitude) fall in; 12 m^2 is about half a living room's floor
    # and 4 m a view across it, so the terms saturate once a view takes in
    # the room.  Their weights match the text score's spread between views
    # of one room (a few tenths), so they decide between views that show
    # the described room equally well.  Wide shots skip the centre crop.
    floor_weight: float = 0.3
    floor_area_ref_m2: float = 12.0
    depth_weight: float = 0.2
    depth_ref_m: float = 4.0
    # Close shots keep the centre-crop term (center_weight,
    # center_crop_fraction above), so the subject sits in the middle of the
    # frame; wide shots drop it.
    # A level horizon: score -= level_weight * |roll| (rad).  The 4-DoF
    # search keeps pitch and roll at 0, so this matters in the 6-DoF mode.
    level_weight: float = 1.0
    # Reference-view oracle embedding: the frozen EfficientNet-Lite0 feature
    # map average-pooled to each g x g grid listed, every cell unit-normalised
    # (refinement/embedding.py).  [1] is the globally pooled 1280-d vector,
    # which says what is in view but hardly where; the default [1, 2, 4] adds
    # spatial cells, so the similarity is near 1 only near the target pose.
    reference_embedding_grids: list[int] = field(default_factory=lambda: [1, 2, 4])
    # Which feature maps are pooled: "stage1".."stage7" (the MBConv stages'
    # outputs) and "head" (the last convolution).  The head alone says what
    # is where; early stages ("stage1", "stage2": colours and textures at
    # stride 2 and 4) add a similarity that keeps falling as the view turns
    # away from the target, so a search that starts facing away can climb
    # back.  In bench_refinement part 1 (7 starts x 3 seeds) stage1 + stage2
    # + head reached cos 0.95 in 16/21 runs against 11/21 for stage2 + head
    # (see refinement/embedding.py and analysis/bench_refinement_variants/).
    reference_embedding_stages: list[str] = field(default_factory=lambda: ["stage1", "stage2", "head"])
    # VLM oracle (empty strings fall back to the environment variables
    # ACDC_VLM_BASE_URL, ACDC_VLM_MODEL, ACDC_VLM_API_KEY).
    vlm_base_url: str = ""
    vlm_model: str = ""
    vlm_api_key: str = ""
    vlm_timeout_s: float = 60.0
    vlm_max_retries: int = 3
    # Bradley-Terry label noise for testing: 0 disables it; otherwise
    # P(prefer a) = sigmoid((score_a - score_b) / noise_temperature).
    noise_temperature: float = 0.0
    noise_seed: int = 0


@dataclass
class LocalSearchConfig:
    """The local end game (our addition to Algorithm 1, off by default;
    refinement/dts.py).

    Some iterations draw the challenger near the incumbent instead of over
    the whole trust region, at `scales` times a step that adapts like
    TuRBO's trust region: doubled after `wins_to_grow` local wins in a row,
    halved after `losses_to_shrink` local losses in a row, within [min,
    max].  The global trust region itself stays fixed, so a start that
    still faces away keeps its wide draw.

    Off by default: in bench_refinement part 1 (lose_shift, every 2) it
    reaches cos 0.95 within 9-20 iterations from the easier starts, but
    from starts facing 100-180 deg away the local steps climb a view that
    resembles the target from 0.5-1.7 m off it, and fewer runs reach 0.95
    than with the global draw alone (analysis/bench_refinement_variants/,
    local_*.json)."""

    # Which iterations are local: "lose_shift" (keep the kind of draw that
    # just won, switch after a lost duel) or "every" (every `every`-th).
    schedule: str = "lose_shift"
    # 0 turns the local iterations off (Algorithm 1's candidate rule); 2
    # with "lose_shift" is the setting measured.
    every: int = 0
    candidates: int = 64
    # Initial step: the size of the basin where the reference-view
    # similarity stays above 0.95 (about 0.25 m and 5 deg around T* in
    # bench_refinement part 1's landscape probe) is the scale to end at.
    radius_m: float = 0.25
    rot_deg: float = 10.0
    min_radius_m: float = 0.05
    min_rot_deg: float = 2.0
    max_radius_m: float = 0.5
    max_rot_deg: float = 45.0
    scales: list[float] = field(default_factory=lambda: [1.0, 0.5, 0.25])
    wins_to_grow: int = 2
    losses_to_shrink: int = 3


@dataclass
class RefinementConfig:
    """Preference-based Bayesian optimisation of each waypoint (Sec. III-B)."""

    # "local_global" (ours: Algorithm 1's global draw alternating with the
    # local end game of `local`, extra starts, early stop) or "algorithm1"
    # (the paper's loop: every challenger drawn uniformly in the trust
    # region, a fixed number of iterations; `local`, `use_alternatives` and
    # `stop_after_unchanged` are ignored; the paper's yaw half-width is
    # trust_rot_deg: 30).
    algorithm: str = "local_global"
    # Comparisons (iterations) per waypoint, at most.
    iterations: int = 100
    # Stop once the incumbent has survived this many duels in a row
    # (0: always run all iterations).  The trace records why it stopped.
    # The global draw's last step from cos 0.9 to 0.95 in bench_refinement
    # part 1 has streaks of up to 28 lost duels: replayed on the committed
    # runs' similarity curves, 20 would have cut 3 of the 7 seed-0 runs
    # short of 0.95, 25 one and 30 none.
    stop_after_unchanged: int = 30
    # Duel the retrieval's other candidates for the waypoint (when the
    # director passes them) against the retrieved pose first, one
    # comparison each, and refine the winner.
    use_alternatives: bool = True
    # Candidates sampled in the trust region per iteration.
    candidates: int = 64
    # Trust region around the incumbent: translation radius and yaw offset.
    # The paper's defaults are 1 m and 30 deg.  With a deterministic oracle
    # the incumbent only moves uphill, and a +-30 deg window cannot carry a
    # search that starts facing away from what it looks for past the views
    # in between, which score lower.  In bench_refinement part 1 (reference-
    # view robustness study, 7 starts x 3 seeds, two sets of starts) +-90
    # deg reached cos 0.95 in 20/21 and 19/21 runs against 16/21 for +-30
    # deg (analysis/bench_refinement_variants/); +-180 deg and smaller
    # translation radii (0.5-0.7 m) were less robust.
    trust_radius_m: float = 1.0
    trust_rot_deg: float = 90.0
    # Our addition, off by default: after each won duel the radius and the
    # yaw half-width are multiplied by trust_shrink_per_win (< 1), down to
    # trust_radius_min_m and trust_rot_min_deg (the 6-DoF tilt stays), so
    # the region narrows as the incumbent climbs.  In bench_refinement part 1
    # 0.8 down to 0.5 m / 30 deg reached cos 0.95 sooner (median 39 and 42
    # iterations over all runs on the two sets of starts, against 52 and 50)
    # but in fewer runs (18/21 and 15/21 against 20/21 and 19/21): wins
    # while a start still faces away narrow the window before the search
    # has turned (analysis/bench_refinement_variants/, shrink08*.json).
    trust_shrink_per_win: float = 1.0
    trust_radius_min_m: float = 0.5
    trust_rot_min_deg: float = 30.0
    # Candidate heights are clamped to [z_min_m, z_max_m].
    z_min_m: float = 0.4
    z_max_m: float = 2.3
    # Candidates closer than this to an obstacle (traversability map
    # clearance) are rejected and resampled.
    safety_margin_m: float = 0.25
    # Attempts to fill the candidate set before giving up on a waypoint.
    max_resample_rounds: int = 50
    # Candidates farther than this from the waypoint's initial position are
    # rejected like those in collision (0: unbounded).  Refinement polishes
    # the shot that retrieval picked rather than moving it elsewhere; it is
    # our addition to Algorithm 1, whose trust region moves with the
    # incumbent and so lets a search that faces away from what it looks for
    # wander metres off while it turns (measured in bench_refinement part 1).
    max_offset_m: float = 1.0
    # 4-DoF (x, y, z, yaw) unless true: 6-DoF with a quaternion rotation.
    six_dof: bool = False
    # Trust-region tilt (pitch/roll) offset in the 6-DoF mode.
    trust_tilt_deg: float = 15.0
    local: LocalSearchConfig = field(default_factory=LocalSearchConfig)
    kernel: KernelConfig = field(default_factory=KernelConfig)
    evidence_fit: EvidenceFitConfig = field(default_factory=EvidenceFitConfig)
    oracle: OracleConfig = field(default_factory=OracleConfig)
    # Render size for the views the oracle compares (0: the camera's):
    # the description encoder's input (the LiT image tower sees 288 x 224;
    # the reference-view embedder resizes to 224 x 224), so no pixel is
    # rendered only to be averaged away by the encoder's resize.
    render_width: int = 288
    render_height: int = 224
    # Views are rendered at this multiple of that size and averaged down
    # (anti-aliasing; see RendererViews).  A render costs about in
    # proportion to its pixels (640 x 480: 0.26 s, 576 x 448: 0.24 s,
    # 288 x 224: 0.08 s on one loaded core).
    render_supersample: int = 2
    seed: int = 0
    # Show a progress bar per waypoint on stderr.
    progress: bool = True
