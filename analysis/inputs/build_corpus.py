"""Writes the bad-input corpus that analysis/bench_inputs.py runs.

    .venv/bin/python analysis/inputs/build_corpus.py      # rewrites analysis/inputs/*.yaml

Each probe is one `acdc` command a new user might type, with the exit code
it must give: 2 for an input error, 3 for a planner that cannot meet its
constraints.  `{dir}` in an argument is the probe's own empty folder (its
working directory, where `files` are written first), `{repo}` the
repository and `{shared}` ../shared.  A file value starting with `hex:` is
written as those bytes.  `secret` names a key the command is given that
must appear in no output and no message; `stderr_has` a text the error
must name.

The probes cover the classes of bad input people hit: malformed YAML and
files, unknown keys, wrong types, values out of range, non-finite numbers,
unknown choices, rules between fields, odd strings and paths, and every
subcommand's own flags.
"""

from __future__ import annotations

import dataclasses
import sys
from pathlib import Path

import yaml

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parents[1]))

# Commands that load the scenario first; scenario probes rotate over them
# (each with the flags it needs to get past argparse).
SCENARIO_COMMANDS = [
    ["run", "--no_meshcat"],
    ["scan"],
    ["reconstruct"],
    ["render", "--pose", "2.0,2.0,1.5,0", "--out", "{dir}/view.png"],
    ["show", "--seconds", "0"],
    ["refine", "--pose", "2.0,2.0,1.5,0", "--description", "the sofa"],
    ["plan-tour", "--auto", "3", "--out_dir", "{dir}/plans"],
    ["fly", "--trajectory", "hover", "--out_dir", "{dir}/flight"],
    ["retrieval-heatmap", "--description", "a sofa", "--frames", "5", "--out", "{dir}/heat.png"],
]

_rotation = 0


def scenario_probe(pid: str, category: str, text: str, expect: int = 2, stderr_has: str | None = None,
                   extra: list[str] | None = None, command: list[str] | None = None, **kw) -> dict:
    global _rotation
    if command is None:
        command = SCENARIO_COMMANDS[_rotation % len(SCENARIO_COMMANDS)]
        _rotation += 1
    probe = {"id": pid, "category": category, "expect_exit": expect,
             "argv": list(command) + ["--scenario_text", text] + (extra or [])}
    if stderr_has:
        probe["stderr_has"] = stderr_has
    probe.update(kw)
    return probe


def flow(path: str, value: str) -> str:
    """'{a: {b: value}}' for the dotted path a.b."""
    parts = path.split(".")
    text = value
    for part in reversed(parts):
        text = "{%s: %s}" % (part, text)
    return text


def _bad_value(rule, default) -> str | None:
    """One value outside `rule` for a field whose default is `default`."""
    if getattr(rule, "off_at_zero", False):
        return "1e-6" if rule.lo else None
    if rule.lo is not None and rule.lo > -1e5:
        lo = rule.lo
        if isinstance(default, int) and not isinstance(default, bool):
            return str(int(lo) - 1) if lo == int(lo) and not rule.lo_open else str(int(lo))
        return repr(float(lo)) if rule.lo_open else repr(float(lo) - abs(float(lo)) * 0.5 - 1.0)
    if rule.hi is not None:
        return str(int(rule.hi * 10 + 10)) if isinstance(default, int) else "%g" % (rule.hi * 10 + 10)
    return None


def range_probes() -> list[dict]:
    """Every numeric field with a range: one value outside it."""
    from acdc_drake.scenario import Scenario
    from acdc_drake.validation import RULES, Range

    probes = []
    defaults = {}

    def walk(obj, path):
        for f in dataclasses.fields(obj):
            v = getattr(obj, f.name)
            p = f"{path}.{f.name}" if path else f.name
            if dataclasses.is_dataclass(v):
                walk(v, p)
            else:
                defaults[p] = v

    walk(Scenario(), "")
    for path, rule in RULES.items():
        if not isinstance(rule, Range) or path not in defaults:
            continue
        default = defaults[path]
        if isinstance(default, list):
            if rule.length:
                probes.append(scenario_probe(f"range.{path}.length", "list_length",
                                             flow(path, str([1.0] * (rule.length + 1))), stderr_has=path))
            continue
        bad = _bad_value(rule, default if default is not None else 0)
        if bad is None:
            continue
        probes.append(scenario_probe(f"range.{path}", "range", flow(path, bad), stderr_has=path))
    return probes


def nonfinite_probes() -> list[dict]:
    fields = [
        "reconstruction.scan.rate_hz", "reconstruction.scan.walking_speed_mps", "reconstruction.scan.room_pan_s",
        "reconstruction.odometry.scale_error", "reconstruction.sfm.peak_threshold", "reconstruction.map.max_depth_m",
        "refinement.trust_radius_m", "refinement.z_min_m", "refinement.kernel.eps", "refinement.oracle.text_weight",
        "refinement.oracle.noise_temperature", "planning.safety_margin_m", "planning.limits.acc_max_mps2",
        "planning.limits.speed_max_mps", "planning.solver.smoothness_weight", "planning.clearance_weight",
        "control.control_period_s", "control.weights.contour", "control.osqp_eps", "control.floor_z_m",
        "execution.footage_fps", "execution.settle_s", "execution.camera_pitch_deg",
        "execution.hardware.latency_s", "execution.hardware.gust_peak_speed_m_s", "render.fov_x_deg",
        "scene_config.voxel_size_m", "director.chat_timeout_s", "perception.top_k",
    ]
    values = [".nan", ".inf", "-.inf", ".NaN"]
    probes = []
    for i, path in enumerate(fields):
        value = values[i % len(values)]
        expect_type = path == "perception.top_k"  # an int field: refused as a type
        probes.append(scenario_probe(f"nonfinite.{path}", "nonfinite", flow(path, value),
                                     stderr_has=path if not expect_type else "top_k"))
    probes.append(scenario_probe("nonfinite.list_item", "nonfinite",
                                 "{execution: {hardware: {thrust_map_gain: [1.0, .nan, 1.0, 1.0]}}}",
                                 stderr_has="thrust_map_gain[1]"))
    probes.append(scenario_probe("nonfinite.lidar_pitch", "nonfinite",
                                 "{reconstruction: {scan: {lidar_pitches_deg: [.inf]}}}"))
    return probes


def choice_probes() -> list[dict]:
    cases = [
        ("scene", "spaceship"), ("scene", "Cottage"), ("director.backend", "gpt5"), ("perception.encoder", "clip"),
        ("perception.lit_tower_dtype", "float16"), ("refinement.oracle.kind", "human"),
        ("planning.solver.solver", "gurobi"), ("planning.solver.linear_solver_scaling", "auto"),
        ("control.solver", "acados"), ("reconstruction.render_source", "nerf"),
        ("reconstruction.pose_graph.robust_kernel", "tukey"), ("planning.vehicle", "crazyflie"),
        ("control.vehicle.vehicle", "no_such_quad"), ("control.vehicle.vehicle", "'{repo}/README.md'"),
        ("refinement.oracle.reference_embedding_stages", "[stage9]"),
        ("refinement.oracle.reference_embedding_stages", "[]"),
        ("refinement.oracle.reference_embedding_grids", "[0]"),
        ("refinement.algorithm", "simulated_annealing"),
        ("perception.lit_heads_dir", "/nonexistent/heads"),
        ("director.chat_base_url", "'ftp://example.com'"),
    ]
    return [scenario_probe(f"choice.{p}.{i}", "choice", flow(p, v), stderr_has=p.split(".")[-1])
            for i, (p, v) in enumerate(cases)]


def cross_field_probes() -> list[dict]:
    cases = [
        ("{refinement: {z_min_m: 2.0, z_max_m: 1.0}}", "z_min_m"),
        ("{refinement: {z_min_m: 1.5, z_max_m: 1.5}}", "z_min_m"),
        ("{reconstruction: {scan: {head_height_min_m: 1.9, head_height_max_m: 1.2}}}", "head_height_min_m"),
        ("{refinement: {oracle: {eye_level_min_m: 2.0, eye_level_max_m: 1.0}}}", "eye_level_min_m"),
        ("{refinement: {trust_radius_m: 0.3, trust_radius_min_m: 0.6}}", "trust_radius_min_m"),
        ("{refinement: {trust_rot_deg: 20, trust_rot_min_deg: 40}}", "trust_rot_min_deg"),
        ("{planning: {safety_margin_m: 0.45}}", "doorway"),
        ("{planning: {safety_margin_m: 0.34}}", "doorway"),
        ("{planning: {safety_margin_m: 0.3}, scene_config: {voxel_size_m: 0.2}}", "doorway"),
        ("{planning: {safety_margin_m: 0.1}}", "collision radius"),
        ("{planning: {safety_margin_m: 0.0}}", "collision radius"),
        ("{planning: {solver: {min_piece_s: 5.0, max_piece_s: 1.0}}}", "min_piece_s"),
        ("{control: {control_period_s: 0.08, horizon_step_s: 0.05}}", "control_period_s"),
        ("{director: {num_waypoints: 12, max_waypoints: 5}}", "num_waypoints"),
        ("{refinement: {evidence_fit: {outputscale_bounds: [50.0, 0.1]}}}", "outputscale_bounds"),
        ("{refinement: {evidence_fit: {trans_lengthscale_bounds_m: [1.0, 1.0]}}}", "trans_lengthscale_bounds_m"),
        ("{reconstruction: {map: {tsdf_voxel_m: 0.2, tsdf_truncation_m: 0.1}}}", "tsdf_voxel_m"),
    ]
    return [scenario_probe(f"cross.{i}", "cross_field", t, stderr_has=h) for i, (t, h) in enumerate(cases)]


def type_probes() -> list[dict]:
    cases = [
        ("{refinement: {iterations: many}}", "refinement.iterations"),
        ("{refinement: {iterations: 10.5}}", "refinement.iterations"),
        ("{refinement: {iterations: true}}", "refinement.iterations"),
        ("{refinement: {iterations: [10]}}", "refinement.iterations"),
        ("{refinement: 5}", "refinement"),
        ("{render: {width: '640'}}", "render.width"),
        ("{prompt: 42}", "prompt"),
        ("{prompt: [a, b]}", "prompt"),
        ("{prompt: null}", "prompt"),
        ("{scene_config: {seed: 1.5}}", "scene_config.seed"),
        ("{scene_config: {seed: abc}}", "scene_config.seed"),
        ("{visualization: {meshcat: 2}}", "visualization.meshcat"),
        ("{execution: {hardware: {inertia_scale: 1.0}}}", "inertia_scale"),
        ("{execution: {hardware: {thrust_map_gain: [a, b, c, d]}}}", "thrust_map_gain[0]"),
        ("{reconstruction: {scan: {lidar_yaw_offsets_deg: {a: 1}}}}", "lidar_yaw_offsets_deg"),
        ("{output_dir: 5}", "output_dir"),
        ("{director: {chat_api_key: [sk-typo-key-123456]}}", "chat_api_key"),
        ("{planning: {limits: [1, 2]}}", "planning.limits"),
        ("{control: {weights: {contour: '300'}}}", "control.weights.contour"),
        ("{random_seed: -1}", "random_seed"),
        ("{random_seed: 99999999999}", "random_seed"),
    ]
    return [scenario_probe(f"type.{i}", "wrong_type", t, stderr_has=h) for i, (t, h) in enumerate(cases)]


def unknown_key_probes() -> list[dict]:
    cases = [
        "{scenes: cottage}", "{refinement: {iteration: 10}}", "{refinement: {kernel: {lengthscale: 1}}}",
        "{planning: {limits: {speed_max: 1}}}", "{control: {weights: {contouring: 1}}}",
        "{reconstruction: {scan: {speed: 1}}}", "{execution: {hardware: {mass: 1}}}",
        "{director: {model: x}}", "{1: 2}", "{refinement: {iterations:5}}",
    ]
    return [scenario_probe(f"unknown_key.{i}", "unknown_key", t, stderr_has="unknown key") for i, t in enumerate(cases)]


def yaml_probes() -> list[dict]:
    cases = [
        ("{refinement: {iterations: 5}", "malformed"),
        ("{a: [1, 2}", "malformed"),
        ("refinement:\n\titerations: 5", "malformed"),
        ("{refinement: {iterations: 5, iterations: 6}}", "duplicate"),
        ("{scene: cottage, scene: restaurant}", "duplicate"),
        ("{planning: {limits: {acc_max_mps2: 1.0}, limits: {speed_max_mps: 1.0}}}", "duplicate"),
        ("!!python/object/apply:os.system ['touch {dir}/pwned']", "malformed YAML"),
        ("{scene: !!python/name:os.system}", "malformed YAML"),
        ("[1, 2, 3]", "mapping"),
        ("just words", "mapping"),
        ("42", "mapping"),
        ("{a: &a [1,1,1,1,1,1,1,1,1,1], b: &b [*a,*a,*a,*a,*a,*a,*a,*a,*a,*a], c: &c [*b,*b,*b,*b,*b,*b,*b,*b,*b,*b],"
         " d: &d [*c,*c,*c,*c,*c,*c,*c,*c,*c,*c], e: &e [*d,*d,*d,*d,*d,*d,*d,*d,*d,*d],"
         " f: [*e,*e,*e,*e,*e,*e,*e,*e,*e,*e]}", "nodes"),
        ("{prompt: \"unterminated}", "malformed"),
        ("{? [a, b] : c}", "scenario"),
    ]
    probes = [scenario_probe(f"yaml.{i}", "yaml", t, stderr_has=h) for i, (t, h) in enumerate(cases)]
    # Numbers as YAML 1.2 and Drake read them are accepted: the error must be
    # about the later bad field, not about 1e-3.
    for i, (text, name) in enumerate([
        ("{planning: {solver: {smoothness_weight: 1e-3}}, refinement: {iterations: -1}}", "refinement.iterations"),
        ("{refinement: {kernel: {eps: 1e-6}}, render: {width: 1}}", "render.width"),
        ("{control: {osqp_eps: 1E-4, horizon_steps: 0}}", "control.horizon_steps"),
        ("{planning: {solver: {tolerance: 1e-6, retries: -2}}}", "planning.solver.retries"),
        ("{reconstruction: {sfm: {peak_threshold: 2e-3}, min_frames: 1}}", "reconstruction.min_frames"),
    ]):
        probes.append(scenario_probe(f"yaml12.{i}", "yaml12_numbers", text, stderr_has=name))
    probes.append(scenario_probe("repeated_scenario_text", "repeated_flag", "{refinement: {iterations: 5}}",
                                 extra=["--scenario_text", "{refinement: {iterations: -5}}"],
                                 stderr_has="refinement.iterations"))
    probes.append(scenario_probe("repeated_scenario_text_first_bad", "repeated_flag", "{render: {height: 0}}",
                                 extra=["--scenario_text", "{refinement: {iterations: 5}}"], stderr_has="render.height"))
    return probes


def string_probes() -> list[dict]:
    long_prompt = "show the kitchen " * 1200
    cases = [
        ("{prompt: ''}", "prompt"),
        ("{prompt: '   '}", "prompt"),
        ("{prompt: '%s'}" % long_prompt, "prompt"),
        ("{prompt: \"the kitchen\\0and more\"}", "prompt"),
        ("{prompt: 'asdkjh qwpoeiru zxmcnb'}", "prompt"),
        ("{prompt: '我想看厨房'}", "prompt"),
        ("{output_dir: ''}", "output_dir"),
        ("{output_dir: '.'}", "output_dir"),
        ("{output_dir: '/'}", "output_dir"),
        ("{output_dir: '..'}", "output_dir"),
        ("{output_dir: '{dir}/afile.txt'}", "output_dir"),
        ("{output_dir: '{dir}/afile.txt/sub'}", "output_dir"),
        ("{output_dir: '{dir}/mine'}", "output_dir"),
        ("{output_dir: '/proc/acdc_out'}", "output_dir"),
        ("{director: {chat_model: \"%s\"}}" % ("m" * 5000), "chat_model"),
    ]
    files = {"afile.txt": "not a folder\n", "mine/notes.txt": "my own notes\n"}
    # Output folders are refused by every command; one holding someone
    # else's files only by `run`, which replaces its folder as a whole.
    return [scenario_probe(f"string.{i}", "string_path", t, stderr_has=h, files=files,
                           command=["run", "--no_meshcat"] if "mine" in t or "/proc" in t else None)
            for i, (t, h) in enumerate(cases)]


def hang_probes() -> list[dict]:
    """The values that made the scan or planner run forever."""
    cases = [
        ("{reconstruction: {scan: {walking_speed_mps: 0}}}", "walking_speed_mps"),
        ("{reconstruction: {scan: {walking_speed_mps: -0.5}}}", "walking_speed_mps"),
        ("{reconstruction: {scan: {rate_hz: -10}}}", "rate_hz"),
        ("{reconstruction: {scan: {rate_hz: 0}}}", "rate_hz"),
        ("{reconstruction: {scan: {rate_hz: 100000}}}", "rate_hz"),
        ("{reconstruction: {scan: {lidar_every_s: 0}}}", "lidar_every_s"),
        ("{planning: {limits: {speed_max_mps: 0.0001}}}", "speed_max_mps"),
        ("{planning: {limits: {acc_max_mps2: 1e-9}}}", "acc_max_mps2"),
        ("{planning: {limits: {yaw_rate_max_deg_s: 0.01}}}", "yaw_rate_max_deg_s"),
        ("{refinement: {iterations: 100000000}}", "iterations"),
        ("{refinement: {candidates: 10000000}}", "candidates"),
        ("{render: {width: 100000, height: 100000}}", "render.width"),
        ("{execution: {footage_fps: 0}}", "footage_fps"),
        ("{execution: {footage_fps: -30}}", "footage_fps"),
        ("{control: {control_period_s: 0}}", "control_period_s"),
        ("{execution: {settle_s: -100}}", "settle_s"),
        ("{execution: {settle_s: 1e9}}", "settle_s"),
        ("{director: {chat_max_retries: -4}}", "chat_max_retries"),
        ("{director: {num_waypoints: -2}}", "num_waypoints"),
        ("{planning: {solver: {retries: -1}}}", "retries"),
        ("{planning: {safety_margin_m: 100}}", "safety_margin_m"),
        ("{planning: {safety_margin_m: .nan}}", "safety_margin_m"),
    ]
    return [scenario_probe(f"hang.{i}", "hang_or_late_crash", t, stderr_has=h, command=c)
            for i, ((t, h), c) in enumerate(zip(cases, [["scan"], ["run", "--no_meshcat"]] * 20))]


def secret_probes() -> list[dict]:
    key = "sk-acdc-test-9f8e7d6c5b4a"
    cases = [
        "{director: {backend: chat, chat_api_key: %s, chat_timeout_s: -1}}" % key,
        "{refinement: {oracle: {kind: vlm, vlm_api_key: %s, vlm_max_retries: -1}}}" % key,
        "{director: {chat_api_key: %s}, refinement: {iterations: 0}}" % key,
        "[director: {chat_api_key: %s}]" % key,
        "{director: {chat_api_key: %s, chat_api_key: %s}}" % (key, key),
        "{director: {chat_api_key: %s, backend: chat, chat_base_url: 'not a url %s'}}" % (key, key),
    ]
    return [scenario_probe(f"secret.{i}", "secret", t, secret=key) for i, t in enumerate(cases)]


def file_probes() -> list[dict]:
    bad_utf8 = "hex:" + "default:\n  prompt: caf\xe9\n".encode("latin-1").hex()
    p = []

    def add(pid, argv, files=None, expect=2, has=None, **kw):
        probe = {"id": pid, "category": kw.pop("category", "file"), "expect_exit": expect, "argv": argv}
        if files:
            probe["files"] = files
        if has:
            probe["stderr_has"] = has
        probe.update(kw)
        p.append(probe)

    add("file.scenario_missing", ["run", "--scenario_file", "{dir}/nope.yaml"], has="--scenario_file")
    add("file.scenario_is_dir", ["scan", "--scenario_file", "{dir}"], has="--scenario_file")
    add("file.scenario_not_utf8", ["render", "--scenario_file", "{dir}/s.yaml", "--pose", "2,2,1.5,0",
                                   "--out", "{dir}/v.png"], {"s.yaml": bad_utf8}, has="UTF-8")
    add("file.scenario_empty", ["run", "--scenario_file", "{dir}/s.yaml"], {"s.yaml": ""}, has="mapping")
    add("file.scenario_list", ["run", "--scenario_file", "{dir}/s.yaml"], {"s.yaml": "- a\n- b\n"}, has="mapping")
    add("file.scenario_binary", ["scan", "--scenario_file", "{dir}/s.yaml"], {"s.yaml": "hex:00ff10fe7f80"})
    add("file.scenario_name_missing", ["run", "--scenario_file", "{repo}/scenarios/default.yaml",
                                       "--scenario_name", "kitchen"], has="--scenario_name")
    add("file.scenario_several_no_name", ["run", "--scenario_file", "{dir}/s.yaml"],
        {"s.yaml": "a: {scene: cottage}\nb: {scene: luxury}\n"}, has="--scenario_name")
    add("file.scenario_nested_unknown", ["run", "--scenario_file", "{dir}/s.yaml"],
        {"s.yaml": "x:\n  refinement:\n    kernel:\n      eps2: 1\n"}, has="refinement.kernel.eps2")
    add("file.scenario_duplicate_key", ["run", "--scenario_file", "{dir}/s.yaml"],
        {"s.yaml": "x:\n  scene: cottage\n  scene: luxury\n"}, has="duplicate")
    add("file.scenario_tabs", ["run", "--scenario_file", "{dir}/s.yaml"],
        {"s.yaml": "x:\n\tscene: cottage\n"}, has="malformed")
    add("file.scenario_python_tag", ["run", "--scenario_file", "{dir}/s.yaml"],
        {"s.yaml": "x: !!python/object/apply:os.system ['touch pwned']\n"}, has="malformed")
    add("file.scenario_value_bad", ["run", "--scenario_file", "{dir}/s.yaml"],
        {"s.yaml": "x:\n  reconstruction:\n    scan:\n      walking_speed_mps: 0\n"}, has="walking_speed_mps")
    add("file.vehicle_malformed", ["fly", "--trajectory", "hover", "--vehicle", "{dir}/v.yaml",
                                   "--out_dir", "{dir}/f"], {"v.yaml": "mass_kg: [1,\n"})
    add("file.vehicle_nan", ["fly", "--trajectory", "hover", "--vehicle", "{dir}/v.yaml", "--out_dir", "{dir}/f"],
        {"v.yaml": "mass_kg: .nan\n"})
    add("file.vehicle_weak", ["run", "--scenario_text", "{planning: {vehicle: '{dir}/v.yaml'}}"],
        {"v.yaml": "rotor_thrust_max_n: 1.65\n"}, has="planning.vehicle")
    add("file.vehicle_slow_turn", ["plan-tour", "--scenario_text", "{planning: {vehicle: '{dir}/v.yaml'}}",
                                   "--out_dir", "{dir}/o"], {"v.yaml": "body_rate_max_rad_s: [0.01, 0.01, 0.01]\n"},
        has="body_rate")
    add("file.vehicle_inertia_nan", ["fly", "--scenario_text", "{control: {vehicle: {vehicle: '{dir}/v.yaml'}}}",
                                     "--trajectory", "hover", "--out_dir", "{dir}/f"],
        {"v.yaml": "inertia_kgm2: [.nan, 0.002, 0.003]\n"}, has="inertia")
    add("file.vehicle_unknown_key", ["fly", "--vehicle", "{dir}/v.yaml", "--trajectory", "hover",
                                     "--out_dir", "{dir}/f"], {"v.yaml": "masss_kg: 1.0\n"})
    return p


def flag_probes() -> list[dict]:
    p = []

    def add(pid, argv, expect=2, has=None, files=None, category="flag"):
        probe = {"id": pid, "category": category, "expect_exit": expect, "argv": argv}
        if has:
            probe["stderr_has"] = has
        if files:
            probe["files"] = files
        p.append(probe)

    out = ["--out", "{dir}/v.png"]
    # render
    for i, pose in enumerate(["1,2,3", "a,b,c,d", "1,2,3,4,5", "nan,1,1.5,0", "1,inf,1.5,0", "", "1e400,1,1,0",
                              "1;2;3;4", "5000,1,1.5,0"]):
        add(f"render.pose.{i}", ["render", "--pose", pose] + out, has="--pose")
    add("render.pitch_nan", ["render", "--pose", "2,2,1.5,0", "--pitch_deg", "nan"] + out, has="--pitch_deg")
    add("render.pitch_huge", ["render", "--pose", "2,2,1.5,0", "--pitch_deg", "400"] + out, has="--pitch_deg")
    add("render.out_suffix", ["render", "--pose", "2,2,1.5,0", "--out", "{dir}/v.bmp"], has="--out")
    add("render.out_under_file", ["render", "--pose", "2,2,1.5,0", "--out", "{dir}/afile/v.png"],
        has="--out", files={"afile": "x\n"})
    add("render.out_is_dir", ["render", "--pose", "2,2,1.5,0", "--out", "{dir}/d.png"], has="--out",
        files={"d.png/keep": "x\n"})
    add("render.kind_bad", ["render", "--pose", "2,2,1.5,0", "--kind", "normal"] + out)
    add("render.pose_in_wall", ["render", "--pose", "0.0,2.0,1.5,0"] + out, has="--pose", category="scene_check")
    add("render.pose_outside", ["render", "--pose", "-20,-20,1.5,0"] + out, has="--pose", category="scene_check")
    add("render.pose_underground", ["render", "--pose", "2,2,-3,0"] + out, has="--pose", category="scene_check")
    # show
    add("show.port_huge", ["show", "--port", "99999", "--seconds", "0"], has="--port")
    add("show.port_zero", ["show", "--port", "0", "--seconds", "0"], has="--port")
    add("show.port_negative", ["show", "--port", "-5", "--seconds", "0"], has="--port")
    add("show.port_text", ["show", "--port", "http", "--seconds", "0"])
    add("show.seconds_negative", ["show", "--seconds", "-3"], has="--seconds")
    add("show.seconds_nan", ["show", "--seconds", "nan"], has="--seconds")
    add("show.html_under_file", ["show", "--seconds", "0", "--html", "{dir}/afile/s.html"], has="--html",
        files={"afile": "x\n"})
    add("show.html_suffix", ["show", "--seconds", "0", "--html", "{dir}/s.png"], has="--html")
    # refine
    base = ["refine", "--pose", "2.0,2.0,1.5,0", "--description", "the sofa"]
    add("refine.name_slash", base + ["--name", "a/b"], has="--name")
    add("refine.name_dotdot", base + ["--name", "../../etc"], has="--name")
    add("refine.name_empty", base + ["--name", ""], has="--name")
    add("refine.iterations_zero", base + ["--iterations", "0"], has="--iterations")
    add("refine.iterations_negative", base + ["--iterations", "-4"], has="--iterations")
    add("refine.iterations_huge", base + ["--iterations", "100000000"], has="--iterations")
    add("refine.target_missing", ["refine", "--pose", "2,2,1.5,0", "--oracle", "reference_view"],
        has="--target_pose")
    add("refine.target_bad", ["refine", "--pose", "2,2,1.5,0", "--oracle", "reference_view",
                              "--target_pose", "1,2"], has="--target_pose")
    add("refine.target_nan", ["refine", "--pose", "2,2,1.5,0", "--oracle", "reference_view",
                              "--target_pose", "1,2,nan,0"], has="--target_pose")
    add("refine.target_in_wall", ["refine", "--pose", "2,2,1.5,0", "--oracle", "reference_view",
                                  "--target_pose", "0.0,2.0,1.5,0"], has="--target_pose", category="scene_check")
    add("refine.pose_in_wall", ["refine", "--pose", "0.0,2.0,1.5,0", "--description", "the sofa"], has="--pose",
        category="scene_check")
    add("refine.description_missing", ["refine", "--pose", "2,2,1.5,0"], has="--description")
    add("refine.description_long", ["refine", "--pose", "2,2,1.5,0", "--description", "sofa " * 400],
        has="--description")
    add("refine.oracle_bad", ["refine", "--pose", "2,2,1.5,0", "--oracle", "human"])
    add("refine.six_dof", ["refine", "--pose", "2,2,1.5,0", "--description", "sofa",
                           "--scenario_text", "{refinement: {six_dof: true}}"], has="six_dof")
    # plan-tour
    add("plan_tour.auto_zero", ["plan-tour", "--auto", "0", "--out_dir", "{dir}/o"], has="--auto")
    add("plan_tour.auto_one", ["plan-tour", "--auto", "1", "--out_dir", "{dir}/o"], has="--auto")
    add("plan_tour.auto_huge", ["plan-tour", "--auto", "500", "--out_dir", "{dir}/o"], has="--auto")
    add("plan_tour.auto_negative", ["plan-tour", "--auto", "-3", "--out_dir", "{dir}/o"], has="--auto")
    add("plan_tour.auto_text", ["plan-tour", "--auto", "eight", "--out_dir", "{dir}/o"])
    add("plan_tour.out_under_file", ["plan-tour", "--auto", "3", "--out_dir", "{dir}/afile/o"], has="--out_dir",
        files={"afile": "x\n"})
    wp = ["plan-tour", "--waypoints", "{dir}/w.yaml", "--out_dir", "{dir}/o"]
    two = "- {position: [1.5, 1.5, 1.5], yaw_deg: 0}\n- {position: [3.5, 2.5, 1.5], yaw_deg: 90}\n"
    for i, (text, has) in enumerate([
        ("- {position: [1, 2}\n", "malformed"),
        ("hex:ff00fe" + "00" * 4, "UTF-8"),
        ("", "list"),
        ("- {position: [1, 2], yaw_deg: 0}\n- {position: [3, 2, 1.5]}\n", "entry 0"),
        ("- {position: [1.5, 1.5, 1.5], tolerance_m: wide}\n- {position: [3.5, 2.5, 1.5]}\n", "tolerance_m"),
        ("- {position: [1.5, 1.5, 1.5], tolerance_m: -0.2}\n- {position: [3.5, 2.5, 1.5]}\n", "tolerance_m"),
        ("- {position: [1.5, .nan, 1.5]}\n- {position: [3.5, 2.5, 1.5]}\n", "finite"),
        ("- {position: [1.5, 1.5, 1.5], yaw_deg: .inf}\n- {position: [3.5, 2.5, 1.5]}\n", "yaw_deg"),
        ("- {position: [1.5, 1.5, 1.5], yaw: 90}\n- {position: [3.5, 2.5, 1.5]}\n", "unknown key"),
        ("- [1.5, 1.5, 1.5]\n- [3.5, 2.5, 1.5]\n", "mapping"),
        ("- {position: [1.5, 1.5, 1.5]}\n", "2 waypoints"),
        ("- {position: [0.0, 2.0, 1.5]}\n- {position: [3.5, 2.5, 1.5]}\n", "waypoint"),
        ("- {position: [1.5, 1.5, 1.5], position: [2, 2, 2]}\n- {position: [3.5, 2.5, 1.5]}\n", "duplicate"),
        ("- {position: [true, 1.5, 1.5]}\n- {position: [3.5, 2.5, 1.5]}\n", "number"),
    ]):
        add(f"plan_tour.waypoints.{i}", wp, has=has, files={"w.yaml": text})
    add("plan_tour.waypoints_missing", ["plan-tour", "--waypoints", "{dir}/none.yaml", "--out_dir", "{dir}/o"],
        has="--waypoints")
    # plan-race
    quad = "{shared}/benchmarks/togt/cpc_quad.yaml"
    track = "{shared}/benchmarks/togt/race_uzh_7g_multiprisma.yaml"
    add("plan_race.solver_bad", ["plan-race", "--solver", "cplex", "--out_dir", "{dir}/o"], has="--solver")
    add("plan_race.track_missing", ["plan-race", "--track", "{dir}/t.yaml", "--out_dir", "{dir}/o"], has="--track")
    add("plan_race.track_malformed", ["plan-race", "--track", "{dir}/t.yaml", "--out_dir", "{dir}/o"],
        has="--track", files={"t.yaml": "initState: {pos: [1, 2\n"})
    add("plan_race.track_not_utf8", ["plan-race", "--track", "{dir}/t.yaml", "--out_dir", "{dir}/o"],
        has="UTF-8", files={"t.yaml": "hex:" + "orders: ['G\xe91']\n".encode("latin-1").hex()})
    add("plan_race.track_fields_missing", ["plan-race", "--track", "{dir}/t.yaml", "--out_dir", "{dir}/o"],
        files={"t.yaml": "orders: [G1]\n"})
    add("plan_race.track_gate_not_mapping", ["plan-race", "--track", "{dir}/t.yaml", "--out_dir", "{dir}/o"],
        files={"t.yaml": "initState: {pos: [0, 0, 1]}\nendState: {pos: [5, 0, 1]}\norders: [G1]\nG1: 5\n"})
    add("plan_race.track_gate_nan", ["plan-race", "--track", "{dir}/t.yaml", "--out_dir", "{dir}/o"],
        files={"t.yaml": "initState: {pos: [0, 0, 1]}\nendState: {pos: [5, 0, 1]}\norders: [G1]\n"
                         "G1: {type: SingleBall, position: [.nan, 0, 1], radius: 1.0}\n"})
    add("plan_race.track_start_nan", ["plan-race", "--track", "{dir}/t.yaml", "--out_dir", "{dir}/o"],
        files={"t.yaml": "initState: {pos: [.inf, 0, 1]}\nendState: {pos: [5, 0, 1]}\norders: [G1]\n"
                         "G1: {type: SingleBall, position: [2, 0, 1], radius: 1.0}\n"})
    add("plan_race.quad_malformed", ["plan-race", "--quad", "{dir}/q.yaml", "--out_dir", "{dir}/o"],
        has="--quad", files={"q.yaml": "mass: [1\n"})
    add("plan_race.quad_nan_mass", ["plan-race", "--quad", "{dir}/q.yaml", "--out_dir", "{dir}/o"],
        has="--quad", files={"q.yaml": "mass: .nan\ninertia: [0.003, 0.003, 0.005]\narmLength: 0.15\n"
                                        "torCoeff: 0.01\nthrust_max: 8.5\nomega_max: [10, 10, 3]\n"})
    add("plan_race.quad_weak", ["plan-race", "--quad", "{dir}/q.yaml", "--out_dir", "{dir}/o"],
        has="--quad", files={"q.yaml": "mass: 0.85\ninertia: [0.003, 0.003, 0.005]\narmLength: 0.15\n"
                                        "torCoeff: 0.01\nthrust_max: 2.1\nomega_max: [10, 10, 3]\n"})
    add("plan_race.quad_no_turn", ["plan-race", "--quad", "{dir}/q.yaml", "--out_dir", "{dir}/o"],
        has="--quad", files={"q.yaml": "mass: 0.85\ninertia: [0.003, 0.003, 0.005]\narmLength: 0.15\n"
                                        "torCoeff: 0.01\nthrust_max: 8.5\nomega_max: [0.001, 0.001, 0.001]\n"})
    add("plan_race.quad_missing_field", ["plan-race", "--quad", "{dir}/q.yaml", "--out_dir", "{dir}/o"],
        files={"q.yaml": "mass: 0.85\n"})
    add("plan_race.out_under_file", ["plan-race", "--track", track, "--quad", quad, "--out_dir", "{dir}/afile/o"],
        has="--out_dir", files={"afile": "x\n"})
    # fly
    add("fly.trajectory_bad", ["fly", "--trajectory", "loop_the_loop"])
    add("fly.vehicle_missing", ["fly", "--vehicle", "nope", "--trajectory", "hover", "--out_dir", "{dir}/f"],
        has="vehicle")
    add("fly.out_under_file", ["fly", "--trajectory", "hover", "--out_dir", "{dir}/afile/f"], has="--out_dir",
        files={"afile": "x\n"})
    # scan / reconstruct
    add("reconstruct.focal_zero", ["reconstruct", "--focal_px", "0", "--out_dir", "{dir}/r"], has="--focal_px")
    add("reconstruct.focal_nan", ["reconstruct", "--focal_px", "nan", "--out_dir", "{dir}/r"], has="--focal_px")
    add("reconstruct.rate_negative", ["reconstruct", "--rate_hz", "-30", "--out_dir", "{dir}/r"], has="--rate_hz")
    add("reconstruct.images_no_trajectory", ["reconstruct", "--images", "{dir}", "--out_dir", "{dir}/r"],
        has="--trajectory")
    add("reconstruct.images_missing", ["reconstruct", "--images", "{dir}/none", "--trajectory", "{dir}/t.log",
                                       "--out_dir", "{dir}/r"], has="--images", files={"t.log": "x\n"})
    add("reconstruct.trajectory_not_utf8", ["reconstruct", "--images", "{dir}/img", "--trajectory", "{dir}/t.log",
                                            "--out_dir", "{dir}/r"],
        has="UTF-8", files={"t.log": "hex:fffe0041", "img/keep.txt": "x\n"})
    add("reconstruct.trajectory_malformed", ["reconstruct", "--images", "{dir}/img", "--trajectory", "{dir}/t.log",
                                             "--out_dir", "{dir}/r"],
        has="trajectory", files={"t.log": "0 0 1\n1 0 0\n", "img/keep.txt": "x\n"})
    add("reconstruct.trajectory_nan", ["reconstruct", "--images", "{dir}/img", "--trajectory", "{dir}/t.log",
                                       "--out_dir", "{dir}/r"],
        has="trajectory", files={"t.log": "0 0 1\nnan 0 0 0\n0 1 0 0\n0 0 1 0\n0 0 0 1\n", "img/keep.txt": "x\n"})
    add("reconstruct.out_under_file", ["reconstruct", "--out_dir", "{dir}/afile/r"], has="--out_dir",
        files={"afile": "x\n"})
    add("scan.render_source_bad", ["scan", "--scenario_text", "{reconstruction: {render_source: photogrammetry}}"],
        has="render_source")
    # train-encoder
    te = ["train-encoder", "--out_dir", "{dir}/enc"]
    for i, (text, has) in enumerate([
        ("{epochs: -1}", "epochs"), ("{epochs: 0}", "epochs"), ("{learning_rate: .nan}", "learning_rate"),
        ("{learning_rate: 1e-3, epochs: many}", "epochs"), ("{scene_seeds: [1000]}", "held-out"),
        ("{scene_kinds: [castle]}", "scene_kinds"), ("{scene_kinds: []}", "scene_kinds"),
        ("{validation_fraction: 1.5}", "validation_fraction"), ("{batch_size: 0}", "batch_size"),
        ("{height_min_m: 2.0, height_max_m: 1.0}", "height_min_m"), ("{epoch: 3}", "unknown key"),
        ("{epochs: 3, epochs: 4}", "duplicate"), ("{render_width: 5}", "render_width"),
    ]):
        add(f"train_encoder.config_text.{i}", te + ["--config_text", text], has=has)
    add("train_encoder.config_missing", te + ["--config", "{dir}/c.yaml"], has="--config")
    add("train_encoder.config_malformed", te + ["--config", "{dir}/c.yaml"], has="malformed",
        files={"c.yaml": "epochs: [3\n"})
    add("train_encoder.config_not_utf8", te + ["--config", "{dir}/c.yaml"], has="UTF-8",
        files={"c.yaml": "hex:" + "epochs: 3 # caf\xe9\n".encode("latin-1").hex()})
    add("train_encoder.threads_zero", te + ["--threads", "0"], has="--threads")
    add("train_encoder.dtype_bad", te + ["--tower_dtype", "int8"])
    add("train_encoder.out_under_file", ["train-encoder", "--out_dir", "{dir}/afile/enc"], has="--out_dir",
        files={"afile": "x\n"})
    # retrieval-heatmap
    hm = ["retrieval-heatmap", "--out", "{dir}/h.png"]
    add("heatmap.description_empty", hm + ["--description", " "], has="--description")
    add("heatmap.description_long", hm + ["--description", "x" * 20000], has="--description")
    add("heatmap.frames_zero", hm + ["--description", "a sofa", "--frames", "0"], has="--frames")
    add("heatmap.frames_huge", hm + ["--description", "a sofa", "--frames", "1000000"], has="--frames")
    add("heatmap.out_suffix", ["retrieval-heatmap", "--description", "a sofa", "--out", "{dir}/h.jpg"], has="--out")
    add("heatmap.out_under_file", ["retrieval-heatmap", "--description", "a sofa", "--out", "{dir}/afile/h.png"],
        has="--out", files={"afile": "x\n"})
    # argparse-level mistakes
    add("argparse.unknown_command", ["fly-away"])
    add("argparse.unknown_flag", ["run", "--iterations", "5"])
    add("argparse.missing_required", ["render", "--out", "{dir}/v.png"])
    return p


def infeasible_probes() -> list[dict]:
    """Valid-looking values a planner cannot meet: exit 3."""
    wp = "- {position: [1.5, 1.5, 1.5], yaw_deg: 0}\n- {position: [3.5, 2.5, 1.5], yaw_deg: 180}\n"
    return [
        {"id": "infeasible.piece_too_short", "category": "infeasible", "expect_exit": 3,
         "argv": ["plan-tour", "--waypoints", "{dir}/w.yaml", "--out_dir", "{dir}/o",
                  "--scenario_text", "{planning: {solver: {max_piece_s: 0.5}}}"],
         "files": {"w.yaml": wp}, "stderr_has": "planner"},
        {"id": "infeasible.piece_too_short_auto", "category": "infeasible", "expect_exit": 3,
         "argv": ["plan-tour", "--auto", "3", "--out_dir", "{dir}/o",
                  "--scenario_text", "{planning: {solver: {max_piece_s: 0.3}}}"], "stderr_has": "planner"},
    ]


def needs_scan_probes() -> list[dict]:
    """Prompts whose subjects the building lacks: refused after direction
    (the scan's description is needed) and before refinement."""
    cases = ["Film the swimming pool and the sauna", "Show me the garage and the wine cellar",
             "A close look at the grand piano in the ballroom"]
    return [{"id": f"needs_scan.prompt.{i}", "category": "prompt_subjects", "expect_exit": 2, "needs_scan": True,
             "argv": ["run", "--no_meshcat", "--scenario_text",
                      "{prompt: '%s', visualization: {meshcat: false}}" % prompt], "stderr_has": "prompt"}
            for i, prompt in enumerate(cases)]


def main() -> None:
    groups = {
        "scenario_ranges.yaml": range_probes(),
        "scenario_nonfinite.yaml": nonfinite_probes(),
        "scenario_choices.yaml": choice_probes(),
        "scenario_cross_field.yaml": cross_field_probes(),
        "scenario_types.yaml": type_probes() + unknown_key_probes(),
        "scenario_yaml.yaml": yaml_probes(),
        "scenario_strings.yaml": string_probes(),
        "hangs_and_late_crashes.yaml": hang_probes(),
        "secrets.yaml": secret_probes(),
        "files.yaml": file_probes(),
        "flags.yaml": flag_probes(),
        "infeasible.yaml": infeasible_probes(),
        "needs_scan.yaml": needs_scan_probes(),
    }
    total = 0
    for name, probes in groups.items():
        ids = [p["id"] for p in probes]
        assert len(ids) == len(set(ids)), name
        text = yaml.safe_dump(probes, sort_keys=False, allow_unicode=True, width=120)
        (HERE / name).write_text(f"# Written by build_corpus.py; see its docstring.\n{text}")
        total += len(probes)
        print(f"{name}: {len(probes)} probes")
    print(f"total {total}")


if __name__ == "__main__":
    main()
