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
    # sure of a deterministic oracle's answers.  Shorter or longer
    # neighbours were less robust in the robustness study
    # (analysis/refinement_variants.md, "GP kernel").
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
    # height above the floor lies outside [eye_level_min_m,
    # eye_level_max_m]: above the waypoint's room's floor where the map
    # gives it (refinement/room.py), else above the lowest surface in view
    # (from the depth image and the camera's attitude).  A tour is
    # filmed from about chest height; the encoder score alone does not care
    # about height and lets wide views sink towards the floor.  0 disables
    # it.  2 per metre outweighs what a wide shot's floor term gains by
    # sinking in a small room (a level camera sees the floor nearer the
    # lower it is): at 0.5 a washroom view of the default run sank to
    # 0.88 m.
    height_weight: float = 2.0
    eye_level_min_m: float = 1.0
    eye_level_max_m: float = 1.7
    # Cinematic priors by shot type, computed from the rendered view and
    # its depth only (never the scene's labels).  A waypoint's shot type
    # comes from the director's shot list; a waypoint without one is an
    # establishing shot.  Types listed in wide_shot_types are scored as
    # wide views of the room, those in close_shot_types as close shots;
    # others count as establishing.  A top-down flies above its subject:
    # wide priors drew its start away from the subject to take in the
    # room, and the planner then found no top-down over what the view
    # showed (bench_shots, cottage), so it is scored as a close shot.
    default_shot_type: str = "establishing"
    wide_shot_types: list[str] = field(default_factory=lambda: ["establishing", "reveal", "pan", "orbit", "rise"])
    close_shot_types: list[str] = field(default_factory=lambda: ["close", "dolly_in", "top_down"])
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
    # back (refinement/embedding.py; analysis/refinement_variants.md, "Reference-view embedding").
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

    Off by default: it finishes sooner from starts that already face the
    target, but from starts facing away the local steps climb a view that
    merely resembles the target, off to one side, so fewer runs reach it
    than with the global draw alone (analysis/refinement_variants.md, "Local end game")."""

    # Which iterations are local: "lose_shift" (keep the kind of draw that
    # just won, switch after a lost duel) or "every" (every `every`-th).
    schedule: str = "lose_shift"
    # 0 turns the local iterations off (Algorithm 1's candidate rule).
    every: int = 0
    candidates: int = 64
    # Initial step: about the size of the basin around a target pose in
    # which the reference-view similarity stays near its peak (the
    # robustness bench's landscape probe measures it), the scale to end at.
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
    # The global draw's last step towards the target has long streaks of
    # lost duels before it wins again; 30 is longer than the streaks seen
    # in the robustness study's similarity curves, so stopping rarely cuts
    # a run that was still going to improve.
    stop_after_unchanged: int = 30
    # Shot types whose waypoint keeps the retrieved pose.  An orbit circles
    # the subject the planner finds at the view's centre, with its heading
    # locked on it; the retrieved frame was chosen for showing that subject,
    # while the image priors move the view's centre off it (wide priors
    # towards the room, the centre crop towards whatever fills it), and the
    # orbit then circles the wrong point (bench_shots, part 1).
    unrefined_shot_types: list[str] = field(default_factory=lambda: ["orbit"])
    # Shot types that move around their subject: after refinement the
    # encoder finds the subject in the refined view (the best of a 3 x 3
    # lattice of half-size windows against the description), and the
    # planner places the subject along that bearing instead of the view's
    # centre, where a table or a sofa seen from eye level rarely is.
    ground_subject_shot_types: list[str] = field(default_factory=lambda: ["orbit", "reveal", "dolly_in", "top_down"])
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
    # in between, which score lower.  +-90 deg lets such a search turn past
    # them in a duel or two; +-180 deg puts few candidates near the
    # incumbent's yaw and converges slowly (analysis/refinement_variants.md, "Trust region").
    trust_radius_m: float = 1.0
    trust_rot_deg: float = 90.0
    # Our addition, off by default: after each won duel the radius and the
    # yaw half-width are multiplied by trust_shrink_per_win (< 1), down to
    # trust_radius_min_m and trust_rot_min_deg (the 6-DoF tilt stays), so
    # the region narrows as the incumbent climbs.  Off by default: it
    # converges sooner, but wins while a start still faces away narrow the
    # window before the search has turned, so fewer runs reach the target
    # (analysis/refinement_variants.md, "Trust region").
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
    # wander metres off while it turns.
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
    # Views are rendered at this multiple of that size (need not be whole)
    # and averaged down (anti-aliasing; see RendererViews): without it the
    # similarity jumps under centimetre moves as edges alias, and the final
    # approach chases that noise.  A render costs about in proportion to
    # its pixels.
    render_supersample: float = 2.0
    seed: int = 0
    # Show a progress bar per waypoint on stderr.
    progress: bool = True
    # Keep each refined waypoint in the cache (.cache/refinement), keyed by
    # the waypoint, these settings, the scene and the oracle's judge: a
    # follow-up turn or a rerun refines only the shots that changed.
    cache: bool = True
