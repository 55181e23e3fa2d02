"""One validation pass over a whole `Scenario`, before any work.

Every field of every config dataclass is visited (the walk follows the
dataclasses, so a field added later is covered too): numbers must be finite
and inside their range, strings inside their choices, lists of the right
length; then the rules that tie fields together.  Ranges not written out in
`RULES` come from the field itself: a number is non-negative unless its
default is negative, rates, speeds, periods and image sizes are positive,
fractions lie in [0, 1], angles in [-360, 360] degrees, seeds are 32-bit.
Each message names the dotted path of the field, its value and what to
change.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from pathlib import Path

from acdc_drake.core.errors import AcdcInputError, is_secret_field, quote
from acdc_drake.core.paths import REPO_ROOT

# The embedded scenes' narrowest doors are 1.0 m wide (scene/generator.py),
# so a path through every room keeps at most 0.5 m from both jambs.
NARROWEST_DOORWAY_M = 1.0
# Longest prompt accepted: a paragraph; more is a paste gone wrong.
MAX_PROMPT_CHARS = 2000
MAX_STRING_CHARS = 4096
# Any count or magnitude with no range of its own stays below this.
GENERIC_MAX = 1e6


def _num(v: float) -> str:
    return str(int(v)) if float(v).is_integer() and abs(v) < 1e12 else f"{v:g}"


@dataclass(frozen=True)
class Range:
    """lo <= value <= hi (strict where `*_open`); None: unbounded."""

    lo: float | None = None
    hi: float | None = None
    lo_open: bool = False
    hi_open: bool = False
    unit: str = ""
    why: str = ""
    # Lists: exact length (None: any) and whether an empty list is allowed.
    length: int | None = None
    nonempty: bool = False
    # A value <= 0 switches the thing off and is accepted as such.
    off_at_zero: bool = False

    def describe(self) -> str:
        lo = "" if self.lo is None else f"{'(' if self.lo_open else '['}{_num(self.lo)}"
        hi = "" if self.hi is None else f"{_num(self.hi)}{')' if self.hi_open else ']'}"
        if self.lo is not None and self.hi is not None:
            text = f"in {lo}, {hi}"
        elif self.lo is not None:
            text = f"{'>' if self.lo_open else '>='} {_num(self.lo)}"
        elif self.hi is not None:
            text = f"{'<' if self.hi_open else '<='} {_num(self.hi)}"
        else:
            text = "finite"
        text += f" {self.unit}" if self.unit else ""
        return f"<= 0 (off) or {text}" if self.off_at_zero else text

    def holds(self, v: float) -> bool:
        if self.off_at_zero and v <= 0:
            return True
        if self.lo is not None and (v < self.lo or (self.lo_open and v == self.lo)):
            return False
        if self.hi is not None and (v > self.hi or (self.hi_open and v == self.hi)):
            return False
        return True


@dataclass(frozen=True)
class Choice:
    options: tuple[str, ...]
    # Lists: at least one item.
    nonempty: bool = False


def gt(lo, hi=None, **kw) -> Range:
    return Range(lo, hi, lo_open=True, **kw)


def between(lo, hi, **kw) -> Range:
    return Range(lo, hi, **kw)


POSITIVE = gt(0, GENERIC_MAX)
SEED = between(0, 2**32 - 1, why="seeds are 32-bit unsigned")
FRACTION = between(0, 1)
COUNT = between(1, GENERIC_MAX)
PIXELS = between(16, 4096, unit="pixels")
THREADS = between(1, 256)


def _scene_kinds() -> tuple[str, ...]:
    from acdc_drake.scene import SCENE_KINDS

    return tuple(SCENE_KINDS)


# Dotted path -> rule.  Paths not listed get the generic rule for their name.
RULES: dict[str, object] = {
    "random_seed": SEED,
    "scene_config.seed": SEED,
    "scene_config.voxel_size_m": between(0.02, 0.5, unit="m"),
    "render.width": PIXELS,
    "render.height": PIXELS,
    "render.fov_x_deg": between(10, 170, unit="deg"),
    # reconstruction
    "reconstruction.render_source": Choice(("ground_truth", "reconstructed_mesh")),
    "reconstruction.scan.rate_hz": gt(0, 60, unit="Hz", why="frames are rendered at this rate"),
    "reconstruction.scan.walking_speed_mps": between(0.05, 3.0, unit="m/s"),
    "reconstruction.scan.head_height_min_m": between(0.3, 3.0, unit="m"),
    "reconstruction.scan.head_height_max_m": between(0.3, 3.0, unit="m"),
    "reconstruction.scan.path_clearance_m": Range(0, NARROWEST_DOORWAY_M / 2, hi_open=True, unit="m",
                                                   why="the walk must pass the narrowest doorway"),
    "reconstruction.scan.look_around_deg": between(0, 180, unit="deg"),
    "reconstruction.scan.look_around_period_s": gt(0, 600, unit="s"),
    "reconstruction.scan.pitch_amplitude_deg": between(0, 60, unit="deg"),
    "reconstruction.scan.pitch_mean_deg": between(-60, 60, unit="deg"),
    "reconstruction.scan.room_pan_s": between(0, 120, unit="s"),
    "reconstruction.scan.pan_radius_m": between(0, 1.0, unit="m"),
    "reconstruction.scan.lidar_every_s": gt(0, 60, unit="s"),
    "reconstruction.scan.lidar_yaw_offsets_deg": between(-360, 360, unit="deg"),
    "reconstruction.scan.lidar_pitches_deg": between(-90, 90, unit="deg"),
    "reconstruction.scan.lidar_width": between(8, 1024, unit="pixels"),
    "reconstruction.scan.lidar_height": between(8, 1024, unit="pixels"),
    "reconstruction.odometry.scale_error": between(-0.5, 0.5),
    "reconstruction.sfm.frame_stride": between(1, 1000),
    "reconstruction.sfm.max_num_features": between(64, 65536),
    "reconstruction.sfm.first_octave": between(-1, 4),
    "reconstruction.sfm.peak_threshold": gt(0, 1),
    "reconstruction.sfm.sequential_overlap": between(1, 200),
    "reconstruction.sfm.abs_pose_min_num_inliers": between(3, 10000),
    "reconstruction.sfm.init_min_num_inliers": between(3, 100000),
    "reconstruction.sfm.leftover_min_inliers": between(3, 10000),
    "reconstruction.sfm.leftover_max_scale_ratio": between(1, 100),
    "reconstruction.sfm.max_scale_disagreement": between(1, 100),
    "reconstruction.sfm.ba_local_max_iterations": COUNT,
    "reconstruction.sfm.ba_global_max_iterations": COUNT,
    "reconstruction.sfm.ba_global_frames_ratio": gt(1, 100),
    "reconstruction.sfm.num_threads": THREADS,
    "reconstruction.sfm.leftover_depth_scale_frames": COUNT,
    "reconstruction.scan_matching.pixel_stride": between(1, 64),
    "reconstruction.scan_matching.every_s": POSITIVE,
    "reconstruction.scan_matching.max_depth_m": POSITIVE,
    "reconstruction.scan_matching.voxel_m": POSITIVE,
    "reconstruction.scan_matching.loop_scan_stride": COUNT,
    "reconstruction.scan_matching.rotation_sigma_deg": gt(0, 360, unit="deg"),
    "reconstruction.scan_matching.translation_sigma_m": POSITIVE,
    "reconstruction.scan_matching.max_rmse_m": POSITIVE,
    "reconstruction.pose_graph.sfm_rotation_sigma_deg": gt(0, 360, unit="deg"),
    "reconstruction.pose_graph.sfm_translation_sigma_m": POSITIVE,
    "reconstruction.pose_graph.sfm_edge_levels": between(1, 16),
    "reconstruction.pose_graph.robust_kernel": Choice(("huber", "cauchy")),
    "reconstruction.pose_graph.robust_threshold": POSITIVE,
    "reconstruction.pose_graph.odometry_sigma_scale": POSITIVE,
    "reconstruction.map.voxel_size_m": between(0.02, 0.5, unit="m"),
    "reconstruction.map.frame_stride": between(1, 1000),
    "reconstruction.map.pixel_stride": between(1, 64),
    "reconstruction.map.max_depth_m": POSITIVE,
    "reconstruction.map.min_free_observations": COUNT,
    "reconstruction.map.min_surface_hits": COUNT,
    "reconstruction.map.tsdf_voxel_m": between(0.005, 0.5, unit="m"),
    "reconstruction.map.tsdf_truncation_m": POSITIVE,
    "reconstruction.map.tsdf_frame_stride": between(1, 1000),
    "reconstruction.min_frames": between(2, GENERIC_MAX),
    "reconstruction.render_processes": between(1, 64, why="processes that render the scan"),
    # perception
    "perception.encoder": Choice(("lit", "open_clip", "hf")),
    "perception.top_k": between(1, 50),
    "perception.lit_tower_dtype": Choice(("auto", "bfloat16", "float32")),
    "perception.batch_size": between(1, 4096),
    "perception.num_threads": between(0, 256, why="0 leaves torch's default"),
    # director
    "director.backend": Choice(("offline", "chat")),
    "director.num_waypoints": between(0, 50, why="0 lets the director choose"),
    "director.max_waypoints": between(1, 50),
    "director.min_room_frames": COUNT,
    "director.cut_margin_m": between(0, 3, unit="m", why="the footage cuts this far around an excluded room"),
    "director.chat_timeout_s": gt(0, 3600, unit="s"),
    "director.chat_max_retries": between(0, 20),
    # refinement
    "refinement.algorithm": Choice(("local_global", "algorithm1")),
    "refinement.iterations": between(1, 10000),
    "refinement.stop_after_unchanged": between(0, 10000, why="0 never stops early"),
    "refinement.local.every": between(0, 10000, why="0: no local iterations"),
    "refinement.local.candidates": between(1, 4096),
    # The local step and the bounds it grows and shrinks within.
    **dict.fromkeys([f"refinement.local.{k}" for k in ("radius_m", "min_radius_m", "max_radius_m")], gt(0, 10, unit="m")),
    **dict.fromkeys([f"refinement.local.{k}" for k in ("rot_deg", "min_rot_deg", "max_rot_deg")], gt(0, 180, unit="deg")),
    "refinement.local.scales": gt(0, 1, nonempty=True),
    "refinement.local.wins_to_grow": between(1, 10000),
    "refinement.local.losses_to_shrink": between(1, 10000),
    "refinement.candidates": between(1, 4096),
    "refinement.trust_radius_m": gt(0, 10, unit="m"),
    "refinement.trust_rot_deg": gt(0, 180, unit="deg"),
    "refinement.trust_shrink_per_win": gt(0, 1),
    "refinement.trust_radius_min_m": gt(0, 10, unit="m"),
    "refinement.trust_rot_min_deg": gt(0, 180, unit="deg"),
    "refinement.z_min_m": between(0, 10, unit="m"),
    "refinement.z_max_m": between(0, 10, unit="m"),
    "refinement.safety_margin_m": between(0, 2, unit="m"),
    "refinement.max_resample_rounds": between(1, 10000),
    "refinement.max_offset_m": between(0, 50, unit="m", why="0 means unbounded"),
    "refinement.trust_tilt_deg": between(0, 90, unit="deg"),
    "refinement.kernel.trans_lengthscale_m": POSITIVE,
    "refinement.kernel.rot_lengthscale_rad": gt(0, 2 * math.pi, unit="rad"),
    "refinement.kernel.outputscale": POSITIVE,
    "refinement.kernel.eps": gt(0, 1e3),
    "refinement.evidence_fit.trans_lengthscale_bounds_m": gt(0, GENERIC_MAX, length=2),
    "refinement.evidence_fit.rot_lengthscale_bounds_rad": gt(0, GENERIC_MAX, length=2),
    "refinement.evidence_fit.outputscale_bounds": gt(0, GENERIC_MAX, length=2),
    "refinement.evidence_fit.max_iterations": COUNT,
    "refinement.oracle.kind": Choice(("description", "reference_view", "vlm")),
    "refinement.oracle.center_crop_fraction": gt(0, 1),
    "refinement.oracle.eye_level_min_m": between(0, 10, unit="m"),
    "refinement.oracle.eye_level_max_m": between(0, 10, unit="m"),
    "refinement.oracle.reference_embedding_grids": between(1, 16, nonempty=True),
    "refinement.oracle.reference_embedding_stages": Choice(
        ("stage1", "stage2", "stage3", "stage4", "stage5", "stage6", "stage7", "head"), nonempty=True),
    "refinement.oracle.vlm_timeout_s": gt(0, 3600, unit="s"),
    "refinement.oracle.vlm_max_retries": between(0, 20),
    "refinement.oracle.noise_seed": SEED,
    "refinement.render_width": Range(0, 4096, unit="pixels", why="0 uses the camera's"),
    "refinement.render_height": Range(0, 4096, unit="pixels", why="0 uses the camera's"),
    "refinement.render_supersample": between(1, 8),
    "refinement.seed": SEED,
    # planning
    "planning.safety_margin_m": between(0, 2, unit="m"),
    "planning.clearance_scale_m": POSITIVE,
    "planning.max_box_half_width_m": between(0.05, 10, unit="m"),
    "planning.box_end_extension_m": between(0, 10, unit="m"),
    "planning.pieces_per_box": between(1, 8),
    "planning.waypoint_nudge_m": between(0, 2, unit="m"),
    "planning.default_waypoint_tolerance_m": between(0, 2, unit="m"),
    # A limit <= 0 disables it; a positive one must leave the drone able to
    # move (a near-zero limit stretches the plan to days of 1 kHz samples).
    "planning.limits.speed_max_mps": between(0.1, 30, unit="m/s", off_at_zero=True),
    "planning.limits.acc_max_mps2": between(0.1, 100, unit="m/s^2", off_at_zero=True),
    "planning.limits.yaw_rate_max_deg_s": between(5, 3600, unit="deg/s", off_at_zero=True),
    "planning.limits.tilt_max_deg": between(5, 90, unit="deg", off_at_zero=True),
    "planning.solver.solver": Choice(("ipopt", "snopt")),
    "planning.solver.samples_per_piece": between(1, 100),
    "planning.solver.constraint_margin": Range(0, 0.5, hi_open=True),
    "planning.solver.max_iterations": between(1, 100000),
    "planning.solver.nlp_rounds": between(1, 20),
    "planning.solver.tolerance": gt(0, 1),
    "planning.solver.constraint_tolerance": gt(0, 1),
    "planning.solver.lbfgs_history": between(1, 200),
    "planning.solver.linear_solver_scaling": Choice(("none", "mc64", "auction", "matching", "ruiz")),
    "planning.solver.min_piece_s": gt(0, 3600, unit="s"),
    "planning.solver.max_piece_s": gt(0, 3600, unit="s"),
    "planning.solver.warm_start_speed_mps": between(0.1, 30, unit="m/s"),
    "planning.solver.retries": between(0, 20),
    "planning.solver.check_rate_hz": between(10, 100000, unit="Hz"),
    # control
    "control.solver": Choice(("rti_osqp", "ipopt_nlp")),
    "control.control_period_s": between(0.001, 0.1, unit="s"),
    "control.horizon_steps": between(2, 500),
    "control.horizon_step_s": gt(0, 1, unit="s"),
    "control.integration_substeps": between(1, 50),
    "control.progress_speed_max": gt(0, 10),
    "control.thrust_slew_n_per_s": POSITIVE,
    "control.latency_compensation_s": between(0, 0.5, unit="s"),
    "control.osqp_eps": gt(0, 1),
    "control.osqp_max_iter": COUNT,
    "control.ipopt_max_iter": COUNT,
    "control.ipopt_tol": gt(0, 1),
    "control.ipopt_accept_defect": POSITIVE,
    "control.ipopt_lbfgs_history": between(1, 200),
    "control.max_consecutive_solver_failures": between(1, 100000),
    "control.land_speed_m_s": gt(0, 10, unit="m/s"),
    "control.floor_z_m": between(-10, 10, unit="m"),
    "control.feasibility_thrust_fraction": gt(0, 1),
    # execution
    "execution.hardware.mass_scale": gt(0, 10),
    "execution.hardware.inertia_scale": gt(0, 10, length=3),
    "execution.hardware.motor_time_constant_scale": gt(0, 10),
    "execution.hardware.thrust_map_gain": gt(0, 10, length=4),
    "execution.hardware.drag_scale": between(0, 100),
    "execution.hardware.latency_s": between(0, 0.5, unit="s"),
    "execution.hardware.gust_peak_speed_m_s": between(0, 20, unit="m/s"),
    "execution.hardware.gust_duration_s": gt(0, 60, unit="s"),
    "execution.hardware.gusts_per_10_s": between(0, 100),
    "execution.hardware.seed": SEED,
    "execution.footage_fps": between(1, 120, unit="fps"),
    "execution.camera_pitch_deg": between(-90, 90, unit="deg"),
    "execution.settle_s": between(0, 60, unit="s"),
    "execution.disturbance_draw": SEED,
    "execution.variation.mass_spread": between(0, 0.5),
    "execution.variation.inertia_spread": between(0, 0.5),
    "execution.variation.latency_spread_s": between(0, 0.1, unit="s"),
    "execution.variation.noise_scale_range": between(0, 10, length=2),
    "execution.variation.degraded_rotor_probability": FRACTION,
    "execution.variation.degraded_rotor_thrust": between(0, 1, length=2),
    "execution.variation.solver_stall_probability": FRACTION,
    "execution.variation.solver_stall_window_s": between(0, 3600, unit="s", length=2),
    "execution.variation.solver_stall_s": between(0, 10, unit="s"),
}

_POSITIVE_SUFFIXES = ("_hz", "_fps", "fps", "_mps", "_period_s", "width", "height", "_voxel_m", "voxel_size_m")


def generic_rule(name: str, default) -> Range:
    """The range of a number with no entry in RULES, from its name and default."""
    signed = isinstance(default, (int, float)) and not isinstance(default, bool) and default < 0
    if "seed" in name:
        return SEED
    if name.endswith("_fraction"):
        return FRACTION
    if name.endswith("_deg"):
        return between(-360 if signed else 0, 360, unit="deg")
    if name.endswith(_POSITIVE_SUFFIXES):
        return POSITIVE
    if name.startswith("num_") or name.endswith(("_threads", "_stride")):
        return between(1 if "stride" in name else 0, GENERIC_MAX)
    return between(-GENERIC_MAX if signed else 0, GENERIC_MAX)


def _fail(path: str, value, what: str) -> None:
    shown = "the value (not shown: it is a key)" if is_secret_field(path) else quote(value)
    raise AcdcInputError(f"{path}: {shown} {what}")


def _check_number(path: str, value, rule: Range) -> None:
    if isinstance(value, bool):
        _fail(path, value, "is a boolean; give a number")
    if not math.isfinite(float(value)):
        _fail(path, value, f"is not a finite number; give one {rule.describe()}")
    if not rule.holds(float(value)):
        why = f" ({rule.why})" if rule.why else ""
        _fail(path, value, f"is out of range; give a value {rule.describe()}{why}")


def _check_string(path: str, value: str, rule) -> None:
    limit = MAX_PROMPT_CHARS if path == "prompt" else MAX_STRING_CHARS
    if len(value) > limit:
        shown = "" if is_secret_field(path) else f": {quote(value)}"
        raise AcdcInputError(f"{path}: {len(value)} characters is too long (at most {limit}){shown}")
    if any(ord(c) < 32 and c not in "\t\n\r" for c in value):
        _fail(path, value, "holds control characters; write plain text")
    if isinstance(rule, Choice) and value not in rule.options:
        name = path.rsplit(".", 1)[-1].split("[")[0].replace("_", " ")
        raise AcdcInputError(f"{path}: unknown {name} {quote(value)}; choose one of {', '.join(rule.options)}")


def check_fields(obj, path: str = "", rules: dict | None = None) -> None:
    """Check every field of dataclass `obj` (recursively) against `rules`
    (dotted path -> Range or Choice; RULES by default) or the generic rule
    of its name."""
    _walk(obj, path, RULES if rules is None else rules)


def _walk(obj, path: str, rules: dict) -> None:
    for f in dataclasses.fields(obj):
        value = getattr(obj, f.name)
        sub = f"{path}.{f.name}" if path else f.name
        if dataclasses.is_dataclass(value):
            _walk(value, sub, rules)
            continue
        default = f.default if f.default is not dataclasses.MISSING else (
            f.default_factory() if f.default_factory is not dataclasses.MISSING else None)
        rule = rules.get(sub)
        if value is None:
            continue  # Optional fields; their type was checked when loading
        if isinstance(value, bool):
            continue
        if isinstance(value, str):
            _check_string(sub, value, rule)
        elif isinstance(value, (int, float)):
            _check_number(sub, value, rule if isinstance(rule, Range) else generic_rule(f.name, default))
        elif isinstance(value, list):
            nonempty = getattr(rule, "nonempty", False)
            if nonempty and not value:
                _fail(sub, value, "is empty; give at least one item")
            if isinstance(rule, Range) and rule.length is not None and len(value) != rule.length:
                _fail(sub, value, f"needs exactly {rule.length} numbers, got {len(value)}")
            if len(value) > 10000:
                _fail(sub, value, f"has {len(value)} items; at most 10000")
            sample = default[0] if isinstance(default, list) and default else None
            for i, item in enumerate(value):
                if isinstance(item, str):
                    _check_string(f"{sub}[{i}]", item, rule)
                elif isinstance(item, (int, float)):
                    r = rule if isinstance(rule, Range) else generic_rule(f.name, sample)
                    _check_number(f"{sub}[{i}]", item, r)


def _less(scenario, lo_path: str, hi_path: str, strict: bool = True) -> None:
    def get(p):
        v = scenario
        for part in p.split("."):
            v = getattr(v, part, None)
        return v

    lo, hi = get(lo_path), get(hi_path)
    if not isinstance(lo, (int, float)) or not isinstance(hi, (int, float)):
        return  # a field this rule names is not in the config (renamed)
    if lo > hi or (strict and lo == hi):
        raise AcdcInputError(
            f"{lo_path} ({lo:g}) must be {'below' if strict else 'at most'} {hi_path} ({hi:g}); "
            f"lower the first or raise the second"
        )


def _check_bounds_list(path: str, values: list) -> None:
    if values[0] >= values[1]:
        raise AcdcInputError(f"{path}: {values} must be [lower, upper] with lower < upper")


def _check_output_dir(path_text: str) -> None:
    if not path_text.strip():
        raise AcdcInputError("output_dir: is empty; name the folder the run writes, e.g. outputs/default")
    from acdc_drake.core.outputs import check_output_dir

    check_output_dir(Path(path_text), "output_dir")


def check_vehicle_params(params, where: str) -> None:
    """Numbers of a vehicle file: finite, and enough thrust and body rate to
    fly (the planner slows a plan until it meets them; a vehicle that can
    barely hover or turn would need a plan days long)."""
    for f in dataclasses.fields(params):
        value = getattr(params, f.name)
        flat = value if isinstance(value, list) else [value]
        flat = [v for item in flat for v in (item if isinstance(item, list) else [item])]
        for v in flat:
            if isinstance(v, (int, float)) and not isinstance(v, bool) and not math.isfinite(v):
                raise AcdcInputError(f"{where}: {f.name} holds {quote(v)}; every number must be finite")
    lift = 4 * params.rotor_thrust_max_n / (params.mass_kg * params.gravity_m_s2)
    if lift < 1.2:
        raise AcdcInputError(f"{where}: four rotors at {params.rotor_thrust_max_n:g} N give {lift:.2f} times the "
                             "weight; at least 1.2 is needed to manoeuvre: raise rotor_thrust_max_n")
    if min(params.body_rate_max_rad_s) < 0.5:
        raise AcdcInputError(f"{where}: body_rate_max_rad_s {params.body_rate_max_rad_s} has a limit below 0.5 "
                             "rad/s; the vehicle could hardly turn")
    if not 0.01 <= params.collision_radius_m <= 2.0:
        raise AcdcInputError(f"{where}: collision_radius_m {params.collision_radius_m:g} is outside [0.01, 2] m")


def _check_vehicle(path: str, name: str):
    from acdc_drake.core.vehicle import load_vehicle

    try:
        params = load_vehicle(name)
        check_vehicle_params(params, f"vehicle {name!r}")
    except AcdcInputError as e:
        raise AcdcInputError(f"{path}: {e}") from None
    return params


def validate_scenario_values(scenario) -> None:
    """Raise AcdcInputError naming the first field whose value is refused."""
    scene_rule = Choice(_scene_kinds())
    _check_string("scene", scenario.scene, scene_rule)
    if not scenario.prompt.strip():
        raise AcdcInputError("prompt: is empty; describe the video you want, e.g. 'a tour of the kitchen'")
    check_fields(scenario)
    _check_output_dir(scenario.output_dir)

    # Cross-field rules.
    _less(scenario, "reconstruction.scan.head_height_min_m", "reconstruction.scan.head_height_max_m", strict=False)
    _less(scenario, "refinement.z_min_m", "refinement.z_max_m")
    _less(scenario, "refinement.oracle.eye_level_min_m", "refinement.oracle.eye_level_max_m", strict=False)
    _less(scenario, "refinement.trust_radius_min_m", "refinement.trust_radius_m", strict=False)
    _less(scenario, "refinement.trust_rot_min_deg", "refinement.trust_rot_deg", strict=False)
    _less(scenario, "planning.solver.min_piece_s", "planning.solver.max_piece_s")
    _less(scenario, "control.control_period_s", "control.horizon_step_s", strict=False)
    _less(scenario, "reconstruction.map.tsdf_voxel_m", "reconstruction.map.tsdf_truncation_m", strict=False)
    ef = scenario.refinement.evidence_fit
    for name in ("trans_lengthscale_bounds_m", "rot_lengthscale_bounds_rad", "outputscale_bounds"):
        _check_bounds_list(f"refinement.evidence_fit.{name}", getattr(ef, name))
    variation = scenario.execution.variation
    for name in ("noise_scale_range", "degraded_rotor_thrust", "solver_stall_window_s"):
        values = getattr(variation, name)
        if values[0] > values[1]:
            raise AcdcInputError(f"execution.variation.{name}: {values} must be [lower, upper] with lower <= upper")
    if scenario.execution.disturbance_draw is not None and not scenario.execution.hardware_like:
        raise AcdcInputError("execution.disturbance_draw: draws vary the hardware-like flight; set "
                             "execution.hardware_like: true or leave the draw out")
    d = scenario.director
    if d.num_waypoints > d.max_waypoints:
        raise AcdcInputError(
            f"director.num_waypoints ({d.num_waypoints}) is above director.max_waypoints ({d.max_waypoints}); "
            "lower the first or raise the second"
        )
    oracle = scenario.refinement.oracle
    for path, url in (("director.chat_base_url", d.chat_base_url), ("refinement.oracle.vlm_base_url", oracle.vlm_base_url)):
        if url and (not url.lower().startswith(("http://", "https://")) or any(c.isspace() for c in url)):
            _fail(path, url, "is not an http:// or https:// URL")
    # The online backends are made after the scan; what they need is known now.
    import os

    if d.backend == "chat" and not ((d.chat_base_url or os.environ.get("ACDC_LLM_BASE_URL"))
                                    and (d.chat_model or os.environ.get("ACDC_LLM_MODEL"))):
        raise AcdcInputError("director.backend 'chat' needs director.chat_base_url and director.chat_model "
                             "(or ACDC_LLM_BASE_URL / ACDC_LLM_MODEL), e.g. http://127.0.0.1:11434/v1 and llava")
    if oracle.kind == "vlm" and not ((oracle.vlm_base_url or os.environ.get("ACDC_VLM_BASE_URL"))
                                     and (oracle.vlm_model or os.environ.get("ACDC_VLM_MODEL"))):
        raise AcdcInputError("refinement.oracle.kind 'vlm' needs refinement.oracle.vlm_base_url and vlm_model "
                             "(or ACDC_VLM_BASE_URL / ACDC_VLM_MODEL), e.g. http://127.0.0.1:11434/v1")

    # The planner's A* keeps safety_margin_m plus a voxel diagonal from
    # occupied voxel centres (planning/tour.py); that has to fit through a door.
    voxel = scenario.scene_config.voxel_size_m
    margin = scenario.planning.safety_margin_m
    clearance = margin + math.sqrt(3.0) * voxel
    half_door = NARROWEST_DOORWAY_M / 2
    if clearance >= half_door:
        raise AcdcInputError(
            f"planning.safety_margin_m: {margin:g} m plus the A* voxel diagonal ({math.sqrt(3.0) * voxel:.3f} m at "
            f"scene_config.voxel_size_m {voxel:g}) is not below half the narrowest doorway ({half_door:g} m), so "
            f"no path could pass a door; use less than {half_door - math.sqrt(3.0) * voxel:.3f} m"
        )
    vehicle = _check_vehicle("planning.vehicle", scenario.planning.vehicle)
    if margin < vehicle.collision_radius_m:
        raise AcdcInputError(
            f"planning.safety_margin_m: {margin:g} m is below the vehicle's collision radius "
            f"({vehicle.collision_radius_m:g} m, planning.vehicle {scenario.planning.vehicle!r}): the drone would "
            "touch obstacles; raise it"
        )
    _check_vehicle("control.vehicle.vehicle", scenario.control.vehicle.vehicle)
    if scenario.perception.encoder == "lit":
        from acdc_drake.perception.config import PerceptionConfig  # noqa: F401 (documents the field)

        heads = Path(scenario.perception.lit_heads_dir)
        if not heads.is_absolute():
            heads = REPO_ROOT / heads
        if not heads.is_dir():
            _fail("perception.lit_heads_dir", scenario.perception.lit_heads_dir,
                  f"is not a folder ({heads}); point it at the trained LiT heads, e.g. models/encoder")
