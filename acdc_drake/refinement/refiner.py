"""Refining one waypoint: config -> space, GP, sampler, oracle; the loop.

`refine_pose` is the pure entry point (no diagram): give it an initial pose
row, a description, something that renders views, an oracle and the
config.  `PoseRefiner` (system.py) calls it for every waypoint.
"""

from __future__ import annotations

import math
import sys
import time
from dataclasses import dataclass, field
from typing import Protocol

import numpy as np

from acdc_drake.core.errors import AcdcInputError
from acdc_drake.refinement.config import RefinementConfig
from acdc_drake.refinement.dts import STOP_NOT_REFINED, RefinementTrace, dueling_thompson_refine
from acdc_drake.refinement.gp import KernelParams, PreferenceGP, ProductKernel
from acdc_drake.refinement.oracles import (
    DescriptionOracle,
    NoisyOracle,
    ReferenceViewOracle,
    ShotPriors,
    View,
    VlmOracle,
)
from acdc_drake.refinement.room import room_floor_at
from acdc_drake.refinement.spaces import SixDofPoseSpace, YawPoseSpace
from acdc_drake.refinement.trust_region import LocalStep, TrustRegionSampler, clearance_feasibility, within_offset

ORACLE_KINDS = ("description", "reference_view", "vlm")
ALGORITHMS = ("local_global", "algorithm1")
LOCAL_SCHEDULES = ("lose_shift", "every")


def validate_config(config: RefinementConfig) -> None:
    """Raise AcdcInputError naming the first bad refinement field."""
    checks = [
        (config.algorithm in ALGORITHMS, "algorithm", f"one of {', '.join(ALGORITHMS)}"),
        (config.iterations >= 1, "iterations", "at least 1"),
        (config.stop_after_unchanged >= 0, "stop_after_unchanged", "0 (never stop early) or a positive count"),
        (config.local.every >= 0, "local.every", "0 (no local iterations) or a positive period"),
        (config.local.schedule in LOCAL_SCHEDULES, "local.schedule", f"one of {', '.join(LOCAL_SCHEDULES)}"),
        (config.local.candidates >= 1, "local.candidates", "at least 1"),
        (0 < config.local.min_radius_m <= config.local.radius_m <= config.local.max_radius_m, "local.radius_m",
         "positive, between local.min_radius_m and local.max_radius_m"),
        (0 < config.local.min_rot_deg <= config.local.rot_deg <= config.local.max_rot_deg <= 180, "local.rot_deg",
         "positive, between local.min_rot_deg and local.max_rot_deg (at most 180)"),
        (len(config.local.scales) >= 1 and all(0 < v <= 1 for v in config.local.scales), "local.scales",
         "a non-empty list of factors in (0, 1]"),
        (config.local.wins_to_grow >= 1, "local.wins_to_grow", "at least 1"),
        (config.local.losses_to_shrink >= 1, "local.losses_to_shrink", "at least 1"),
        (config.candidates >= 1, "candidates", "at least 1"),
        (config.trust_radius_m > 0, "trust_radius_m", "positive"),
        (0 < config.trust_rot_deg <= 180, "trust_rot_deg", "in (0, 180]"),
        (0 < config.trust_shrink_per_win <= 1, "trust_shrink_per_win", "in (0, 1] (1: a fixed trust region)"),
        (config.trust_shrink_per_win == 1 or 0 < config.trust_radius_min_m <= config.trust_radius_m,
         "trust_radius_min_m", "positive and at most trust_radius_m"),
        (config.trust_shrink_per_win == 1 or 0 < config.trust_rot_min_deg <= config.trust_rot_deg,
         "trust_rot_min_deg", "positive and at most trust_rot_deg"),
        (config.z_min_m < config.z_max_m, "z_min_m", "below z_max_m"),
        (config.safety_margin_m >= 0, "safety_margin_m", "non-negative"),
        (config.max_resample_rounds >= 1, "max_resample_rounds", "at least 1"),
        (config.max_offset_m >= 0, "max_offset_m", "0 (unbounded) or a positive distance"),
        (config.render_supersample >= 1, "render_supersample", "at least 1"),
        (isinstance(config.unrefined_shot_types, list) and all(isinstance(t, str) and t.strip()
                                                                for t in config.unrefined_shot_types),
         "unrefined_shot_types", "a list of shot type names"),
        (isinstance(config.ground_subject_shot_types, list) and all(isinstance(t, str) and t.strip()
                                                                     for t in config.ground_subject_shot_types),
         "ground_subject_shot_types", "a list of shot type names"),
        (config.kernel.trans_lengthscale_m > 0, "kernel.trans_lengthscale_m", "positive"),
        (config.kernel.rot_lengthscale_rad > 0, "kernel.rot_lengthscale_rad", "positive"),
        (config.kernel.outputscale > 0, "kernel.outputscale", "positive"),
        (config.kernel.eps > 0, "kernel.eps", "positive (it keeps K positive definite)"),
        (config.evidence_fit.every >= 0, "evidence_fit.every", "0 (off) or a positive count"),
        (config.oracle.kind in ORACLE_KINDS, "oracle.kind", f"one of {', '.join(ORACLE_KINDS)}"),
        (config.oracle.noise_temperature >= 0, "oracle.noise_temperature", "non-negative"),
        (config.oracle.height_weight >= 0, "oracle.height_weight", "non-negative"),
        (0 <= config.oracle.eye_level_min_m < config.oracle.eye_level_max_m, "oracle.eye_level_min_m",
         "non-negative and below oracle.eye_level_max_m"),
        (config.oracle.floor_weight >= 0, "oracle.floor_weight", "non-negative"),
        (config.oracle.floor_area_ref_m2 > 0, "oracle.floor_area_ref_m2", "positive"),
        (config.oracle.depth_weight >= 0, "oracle.depth_weight", "non-negative"),
        (config.oracle.depth_ref_m > 0, "oracle.depth_ref_m", "positive"),
        (config.oracle.level_weight >= 0, "oracle.level_weight", "non-negative"),
        (bool(str(config.oracle.default_shot_type).strip()), "oracle.default_shot_type",
         "a shot type name, e.g. establishing"),
        (not set(config.oracle.wide_shot_types) & set(config.oracle.close_shot_types), "oracle.close_shot_types",
         "disjoint from oracle.wide_shot_types (a shot is either wide or close)"),
    ]
    for t, band in dict(config.oracle.shot_height_bands_m).items():
        ok = isinstance(band, (list, tuple)) and len(band) == 2 and all(
            isinstance(v, (int, float)) and not isinstance(v, bool) for v in band) and 0 <= band[0] < band[1]
        checks.append((ok, f"oracle.shot_height_bands_m.{t}", "[low, high] metres with 0 <= low < high"))
    for b in ("trans_lengthscale_bounds_m", "rot_lengthscale_bounds_rad", "outputscale_bounds"):
        v = getattr(config.evidence_fit, b)
        checks.append((len(v) == 2 and 0 < v[0] < v[1], f"evidence_fit.{b}", "[low, high] with 0 < low < high"))
    for ok, name, what in checks:
        if not ok:
            raise AcdcInputError(f"refinement.{name} must be {what}")


def make_space(config: RefinementConfig):
    return SixDofPoseSpace() if config.six_dof else YawPoseSpace()


def make_gp(config: RefinementConfig, space) -> PreferenceGP:
    k = config.kernel
    return PreferenceGP(
        ProductKernel(space, KernelParams(k.trans_lengthscale_m, k.rot_lengthscale_rad, k.outputscale, k.eps))
    )


def make_sampler(config: RefinementConfig, space, tmap=None, anchor: np.ndarray | None = None) -> TrustRegionSampler:
    """The trust-region sampler; with `anchor` (the waypoint's initial
    position, or the rows of several starts) and `config.max_offset_m` > 0,
    candidates farther than that from every anchor are rejected like those
    in collision."""
    feasible = None if tmap is None else clearance_feasibility(tmap, config.safety_margin_m)
    if anchor is not None and config.max_offset_m > 0:
        feasible = within_offset(feasible, np.atleast_2d(np.asarray(anchor, dtype=float))[:, :3], config.max_offset_m)
    return TrustRegionSampler(
        space,
        radius=config.trust_radius_m,
        rot_radius=math.radians(config.trust_rot_deg),
        lower=[-np.inf, -np.inf, config.z_min_m],
        upper=[np.inf, np.inf, config.z_max_m],
        feasible=feasible,
        tilt_radius=math.radians(config.trust_tilt_deg),
        max_rounds=config.max_resample_rounds,
        shrink_per_win=config.trust_shrink_per_win,
        min_radius=config.trust_radius_min_m,
        min_rot_radius=math.radians(config.trust_rot_min_deg),
    )


def make_local_step(config: RefinementConfig) -> LocalStep | None:
    """The local end game's adaptive step (None for Algorithm 1 or local.every 0)."""
    c = config.local
    if config.algorithm == "algorithm1" or c.every == 0:
        return None
    tilt_ratio = config.trust_tilt_deg / config.trust_rot_deg if config.six_dof else 0.0
    return LocalStep(
        c.radius_m, math.radians(c.rot_deg), c.min_radius_m, math.radians(c.min_rot_deg), c.max_radius_m,
        math.radians(c.max_rot_deg), c.scales, c.wins_to_grow, c.losses_to_shrink, tilt_ratio,
    )


def make_shot_priors(o) -> dict[str, ShotPriors]:
    """Shot type -> priors from `OracleConfig`: close types keep the centre
    crop, all others (wide types, those with only a height band, and the
    default) score the room in view; a height band overrides eye level."""
    eye = (o.eye_level_min_m, o.eye_level_max_m)
    types = set(o.wide_shot_types) | set(o.close_shot_types) | set(o.shot_height_bands_m) | {o.default_shot_type}
    out = {}
    for t in sorted(types):
        band = tuple(float(v) for v in o.shot_height_bands_m.get(t, eye))
        if t in o.close_shot_types:
            out[t] = ShotPriors("close", band, o.center_weight, o.center_crop_fraction)
        else:
            out[t] = ShotPriors("wide", band, 0.0, o.center_crop_fraction, o.floor_weight, o.floor_area_ref_m2,
                                o.depth_weight, o.depth_ref_m)
    return out


def make_oracle(config: RefinementConfig, encoder=None, reference_image=None, embedder=None):
    """The oracle named by `config.oracle.kind`, noise-wrapped if asked."""
    o = config.oracle
    if o.kind == "description":
        if encoder is None:
            raise AcdcInputError("refinement.oracle.kind 'description' needs an image-text encoder (perception)")
        oracle = DescriptionOracle(
            encoder, o.text_weight, o.center_weight, o.near_weight, o.flat_weight, o.near_distance_m,
            o.center_crop_fraction, o.height_weight, (o.eye_level_min_m, o.eye_level_max_m),
            level_weight=o.level_weight, shot_priors=make_shot_priors(o), default_shot=o.default_shot_type,
        )
    elif o.kind == "reference_view":
        if reference_image is None:
            raise AcdcInputError("refinement.oracle.kind 'reference_view' needs a target view image")
        oracle = ReferenceViewOracle(embedder if embedder is not None else encoder, reference_image)
    elif o.kind == "vlm":
        oracle = VlmOracle(o.vlm_base_url, o.vlm_model, o.vlm_api_key, o.vlm_timeout_s, o.vlm_max_retries)
    else:
        raise AcdcInputError(f"refinement.oracle.kind must be one of {', '.join(ORACLE_KINDS)}, got {o.kind!r}")
    if o.noise_temperature > 0:
        oracle = NoisyOracle(oracle, o.noise_temperature, o.noise_seed)
    return oracle


class ViewSource(Protocol):
    def render(self, pose: np.ndarray) -> View: ...


def make_views(config: RefinementConfig, make_renderer, width: int, height: int, fov_x_deg: float, space,
               with_depth: bool = True) -> "RendererViews":
    """The views the oracle compares, `width` x `height`: `make_renderer`
    (intrinsics -> SceneRenderer) is given `config.render_supersample`
    times that size, and RendererViews averages it down."""
    from acdc_drake.core.camera import CameraIntrinsics

    k = float(config.render_supersample)
    renderer = make_renderer(CameraIntrinsics(int(round(width * k)), int(round(height * k)), float(fov_x_deg)))
    return RendererViews(renderer, space, with_depth=with_depth, supersample=k, view_size=(int(width), int(height)))


def area_downsample(image: np.ndarray, width: int, height: int) -> np.ndarray:
    """`image` averaged down to width x height: each output pixel is the
    mean of the input area it covers (for an integer factor k, of its k x k
    block), rounded to uint8 (OpenCV's area resize)."""
    if image.shape[1] == width and image.shape[0] == height:
        return image
    import cv2

    return cv2.resize(np.ascontiguousarray(image), (int(width), int(height)), interpolation=cv2.INTER_AREA)


class RendererViews:
    """Views of a pose row from one long-lived `SceneRenderer`.

    With `supersample` k > 1 the renderer renders k times the view's size
    (k need not be whole) and the colour is averaged down by area: the
    renderer does no anti-aliasing, and without it a camera moved by 1 cm
    or turned by half a degree changes the image embedding about as much
    as a turn of a few degrees (aliased edges and textures), which the
    search then chases.  Depth is rendered at the view's own size: it
    feeds the composition terms, which do not alias that way, and costs
    fewer pixels.  A renderer without intrinsics gives its depth at the
    colour's size, sampled at the view's pixel centres."""

    def __init__(self, renderer, space, with_depth: bool = True, supersample: float = 1, view_size=None):
        if not float(supersample) >= 1:
            raise AcdcInputError(f"refinement.render_supersample must be at least 1, got {supersample}")
        self.renderer, self.space, self.with_depth = renderer, space, with_depth
        self.supersample = float(supersample)
        self.renders = 0
        self.K = None
        self.view_intrinsics = None
        self.view_size = tuple(view_size) if view_size is not None else None
        intrinsics = getattr(renderer, "intrinsics", None)
        if intrinsics is not None:
            from acdc_drake.core.camera import CameraIntrinsics

            if self.view_size is None:
                k = self.supersample
                self.view_size = (int(round(intrinsics.width / k)), int(round(intrinsics.height / k)))
            self.view_intrinsics = CameraIntrinsics(*self.view_size, intrinsics.fov_x_deg)
            self.K = self.view_intrinsics.K()

    def render(self, pose: np.ndarray) -> View:
        X_WC = self.space.to_transform(pose)
        self.renders += 1
        full = self.renderer.render_color(X_WC)
        w, h = self.view_size or (int(round(full.shape[1] / self.supersample)), int(round(full.shape[0] / self.supersample)))
        color = area_downsample(full, w, h)
        depth = None
        if self.with_depth and self.view_intrinsics is not None and self.supersample > 1:
            depth = self.renderer.render_depth(X_WC, self.view_intrinsics)
        elif self.with_depth:
            d = self.renderer.render_depth(X_WC)
            rows = np.minimum(((np.arange(h) + 0.5) * d.shape[0] / h).astype(int), d.shape[0] - 1)
            cols = np.minimum(((np.arange(w) + 0.5) * d.shape[1] / w).astype(int), d.shape[1] - 1)
            depth = d[np.ix_(rows, cols)]
        return View(color, depth, np.asarray(pose, dtype=float).copy(), K=self.K, R_WC=X_WC.rotation().matrix())


def check_initial_pose(pose: np.ndarray, space, tmap, what: str = "initial pose") -> None:
    """Errors for a non-finite pose or one in collision / outside the map."""
    pose = np.asarray(pose, dtype=float)
    if pose.shape != (space.dim,) or not np.all(np.isfinite(pose)):
        raise AcdcInputError(f"{what} must be {space.dim} finite numbers, got {pose.tolist()}")
    if tmap is None:
        return
    p = pose[:3]
    if not tmap.is_free(p[None])[0]:
        raise AcdcInputError(
            f"{what} at ({p[0]:.2f}, {p[1]:.2f}, {p[2]:.2f}) is in collision or outside the flyable map; "
            "move the waypoint into free space"
        )


@dataclass
class RefinementResult:
    initial: np.ndarray
    refined: np.ndarray
    trace: RefinementTrace
    renders: int
    wall_s: float = 0.0  # refinement of this waypoint, renders and oracle included
    # The refined pose's view, as the last duel rendered it (None when no
    # duel was fought); spares a later stage rendering it again.
    final_view: View | None = field(default=None, repr=False)


def refine_pose(
    initial: np.ndarray,
    description: str,
    views: ViewSource,
    oracle,
    config: RefinementConfig,
    tmap=None,
    rng: np.random.Generator | None = None,
    label: str = "waypoint",
    on_iteration=None,
    alternatives: list[np.ndarray] | None = None,
    shot_type: str = "",
) -> RefinementResult:
    """Refine one waypoint (`config.algorithm`); returns the final incumbent.
    `alternatives`: other start poses (the retrieval's other candidates),
    dueled against `initial` first when `config.use_alternatives`; those in
    collision or outside the map are skipped.  `shot_type` selects the
    oracle's shot-specific priors (oracles without them ignore it)."""
    t_start = time.perf_counter()
    validate_config(config)
    space = make_space(config)
    initial = np.asarray(initial, dtype=float)
    check_initial_pose(initial, space, tmap, f"{label} initial pose")
    if shot_type and shot_type in config.unrefined_shot_types:
        trace = RefinementTrace(incumbents=[initial.copy()], stop_reason=STOP_NOT_REFINED)
        return RefinementResult(initial.copy(), initial.copy(), trace, 0, time.perf_counter() - t_start)
    rng = np.random.default_rng(config.seed) if rng is None else rng
    gp = make_gp(config, space)
    ours = config.algorithm != "algorithm1"
    starts = []
    if ours and config.use_alternatives:
        for alt in alternatives or []:
            alt = np.asarray(alt, dtype=float)
            if alt.shape == initial.shape and np.all(np.isfinite(alt)) and not np.allclose(alt, initial) and (
                tmap is None or bool(tmap.is_free(alt[None, :3])[0])
            ):
                starts.append(alt)
    anchors = np.vstack([space.trans(initial[None])] + [space.trans(a[None]) for a in starts])[:, :3]
    sampler = make_sampler(config, space, tmap, anchor=anchors)
    if hasattr(oracle, "for_shot"):
        oracle = oracle.for_shot(shot_type)
    if hasattr(oracle, "for_room"):
        # The room the waypoint films, from the map: the wide-shot priors
        # count its floor only, and the height band holds above its floor.
        oracle = oracle.for_room(room_floor_at(tmap, initial[:3]))
    held: dict[bytes, View] = {}  # the incumbent's view is rendered once
    renders = [0]

    def view_of(pose: np.ndarray) -> View:
        key = pose.tobytes()
        if key not in held:
            held[key] = views.render(pose)
            renders[0] += 1
        return held[key]

    def judge(incumbent: np.ndarray, challenger: np.ndarray) -> bool:
        a, b = view_of(incumbent), view_of(challenger)
        won = oracle.prefer(a, b, description) == 1
        keep = challenger if won else incumbent
        for k in [k for k in held if k != keep.tobytes()]:
            del held[k]
        return won

    bar = None
    if config.progress:
        from tqdm import tqdm

        # In a log file (no terminal) each redraw is a new line: redraw every
        # 10 s there instead of ten times a second.
        interactive = sys.stderr.isatty()
        bar = tqdm(
            total=config.iterations, desc=f"refining {label}", file=sys.stderr, leave=False,
            mininterval=0.1 if interactive else 10.0,
        )

    def step(it, trace):
        if bar is not None:
            bar.update(1)
        if on_iteration is not None:
            on_iteration(it, trace)

    fit = config.evidence_fit
    try:
        trace = dueling_thompson_refine(
            initial, judge, gp, sampler, config.iterations, config.candidates, rng,
            fit_every=fit.every,
            fit_kwargs=dict(
                trans_bounds=tuple(fit.trans_lengthscale_bounds_m),
                rot_bounds=tuple(fit.rot_lengthscale_bounds_rad),
                outputscale_bounds=tuple(fit.outputscale_bounds),
                max_iterations=fit.max_iterations,
            ),
            on_iteration=step,
            local=make_local_step(config),
            local_candidates=config.local.candidates,
            local_every=config.local.every if ours else 0,
            local_schedule=config.local.schedule,
            starts=starts,
            stop_after_unchanged=config.stop_after_unchanged if ours else 0,
        )
    finally:
        if bar is not None:
            bar.close()
    return RefinementResult(initial.copy(), trace.final.copy(), trace, renders[0], time.perf_counter() - t_start,
                            held.get(trace.final.tobytes()))
