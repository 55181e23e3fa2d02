"""Sweep files: a base scenario and the axes to cross, as typed dataclasses.

    scenario_file: ../scenarios/default.yaml   # relative to the sweep file
    scenario_name: default
    base: {refinement: {iterations: 3}, execution: {footage_fps: 2}}
    axes:
      prompts: ["Show the kitchen and the bedroom", "Film the living room, then the dining room"]
      disturbance_draws: [0, 1, 2, 3]
      fields: {planning.safety_margin_m: [0.25, 0.3]}
    max_retries: 2

`expand` crosses the axes in the order written in `SweepAxes` (later axes
vary fastest) into `Point`s, each a full `Scenario` validated before
anything runs: a bad value fails the whole sweep at once, naming the point
and the field.
"""

from __future__ import annotations

import dataclasses
import hashlib
import itertools
import json
import typing
from dataclasses import dataclass, field
from pathlib import Path

from acdc_drake.core.errors import AcdcInputError, quote
from acdc_drake.scenario import (DEFAULT_SCENARIO_FILE, DEFAULT_SCENARIO_NAME, Scenario, check_yaml_data,
                                 load_scenario, load_yaml_file, override_scenario)


@dataclass
class SweepAxes:
    """Values to cross; an empty list is no axis (the base's value holds)."""

    # Embedded scenes (`scene`).
    scenes: typing.List[str] = field(default_factory=list)
    # Prompts (`prompt`).
    prompts: typing.List[str] = field(default_factory=list)
    # A prompt suite file (analysis/prompts/suite.yaml): each entry is one
    # value of a joint (scene, prompt) axis; `prompt_suite_ids` picks some.
    prompt_suite: str = ""
    prompt_suite_ids: typing.List[str] = field(default_factory=list)
    # Scene generator seeds (`scene_config.seed`).
    scene_seeds: typing.List[int] = field(default_factory=list)
    # Refinement seeds (`refinement.seed`).
    refinement_seeds: typing.List[int] = field(default_factory=list)
    # Disturbance draws of the hardware-like flight (`execution.disturbance_draw`).
    disturbance_draws: typing.List[int] = field(default_factory=list)
    # Any scenario field by dotted path, e.g. {planning.safety_margin_m: [0.25, 0.3]}.
    fields: typing.Dict[str, typing.List[typing.Any]] = field(default_factory=dict)


@dataclass
class SweepFile:
    # The base scenario: a scenario file (relative paths are relative to the
    # sweep file's folder) and the name in it, then `base` overrides.
    scenario_file: str = ""
    scenario_name: typing.Optional[str] = None
    base: typing.Dict[str, typing.Any] = field(default_factory=dict)
    axes: SweepAxes = field(default_factory=SweepAxes)
    # Times Ray runs a point again whose worker died (SIGKILL, a lost node).
    # A point that fails by itself (bad input, solver failure) is recorded,
    # not retried.
    max_retries: int = 2


# Axis name -> the scenario field it sets and the column it gets.
AXIS_FIELDS = {"scenes": ("scene", "scene"), "prompts": ("prompt", "prompt"),
               "scene_seeds": ("scene_config.seed", "scene_seed"),
               "refinement_seeds": ("refinement.seed", "refinement_seed"),
               "disturbance_draws": ("execution.disturbance_draw", "disturbance_draw")}
# What a sweep changes from `acdc run`'s defaults before the base scenario:
# one Meshcat server per point would only cost ports and time.
SWEEP_DEFAULTS = {"visualization": {"meshcat": False}}


@dataclass
class Point:
    """One run of the sweep."""

    id: str  # p0000, p0001, ... in the order the axes cross
    axes: dict  # column -> value: what this point changes
    overrides: dict  # the nested YAML data applied to the base scenario
    key: str  # hash of the overrides: a manifest entry counts only for the same point
    scenario: Scenario = None


def nested(path: str, value) -> dict:
    """{a: {b: value}} from 'a.b'."""
    out = value
    for part in reversed(path.split(".")):
        out = {part: out}
    return out


def merge(into: dict, data: dict) -> dict:
    for k, v in data.items():
        if isinstance(v, dict) and isinstance(into.get(k), dict):
            merge(into[k], v)
        else:
            into[k] = v
    return into


def load_sweep_file(path: Path) -> SweepFile:
    """The sweep file, checked against `SweepFile` (unknown keys and wrong
    types named by their dotted path)."""
    path = Path(path)
    data = load_yaml_file(path, "--sweep_file")
    if not isinstance(data, dict):
        raise AcdcInputError(f"--sweep_file {path}: expected a mapping with 'axes' (and 'scenario_file', 'base')")
    try:
        check_yaml_data(data, SweepFile)
    except AcdcInputError as e:
        raise AcdcInputError(f"--sweep_file {path}: {e}") from None
    axes = SweepAxes(**data.pop("axes", None) or {})
    sweep = SweepFile(**data, axes=axes)
    if sweep.max_retries < 0 or sweep.max_retries > 100:
        raise AcdcInputError(f"--sweep_file {path}: max_retries {sweep.max_retries} must lie in [0, 100]")
    return sweep


def _suite_values(sweep: SweepFile, folder: Path) -> list[dict]:
    """(scene, prompt) pairs of the prompt suite, `prompt_suite_ids` only if given."""
    path = _resolve(sweep.axes.prompt_suite, folder)
    data = load_yaml_file(path, "axes.prompt_suite")
    entries = data.get("prompts") if isinstance(data, dict) else None
    if not isinstance(entries, list) or not all(isinstance(e, dict) and "prompt" in e for e in entries):
        raise AcdcInputError(f"axes.prompt_suite {path}: expected 'prompts:', a list of {{id, scene, prompt}}")
    wanted = sweep.axes.prompt_suite_ids
    unknown = sorted(set(wanted) - {str(e.get("id")) for e in entries})
    if unknown:
        raise AcdcInputError(f"axes.prompt_suite_ids: {quote(', '.join(unknown))} not in {path}")
    return [{"prompt_id": str(e.get("id")), "scene": e.get("scene", "cottage"), "prompt": e["prompt"]}
            for e in entries if not wanted or str(e.get("id")) in wanted]


def _resolve(text: str, folder: Path) -> Path:
    p = Path(text).expanduser()
    return p if p.is_absolute() else folder / p


def _axes(sweep: SweepFile, folder: Path) -> list[tuple[str, list[dict]]]:
    """Each axis as (name, [{column: value} per value]), in crossing order;
    a scenario field is set by at most one axis."""
    a = sweep.axes
    out: list[tuple[str, list[dict]]] = []
    if a.prompt_suite:
        if a.scenes or a.prompts:
            raise AcdcInputError("axes: prompt_suite sets both the scene and the prompt of each point; "
                                 "leave out scenes and prompts, or the suite")
        out.append(("prompt_suite", _suite_values(sweep, folder)))
    elif a.prompt_suite_ids:
        raise AcdcInputError("axes.prompt_suite_ids: name the suite file in axes.prompt_suite")
    for name, (_, column) in AXIS_FIELDS.items():
        values = getattr(a, name)
        if values:
            out.append((name, [{column: v} for v in values]))
    for path, values in a.fields.items():
        if not isinstance(values, list) or not values:
            raise AcdcInputError(f"axes.fields.{path}: give a non-empty list of values")
        out.append((f"fields.{path}", [{path: v} for v in values]))
    seen: dict[str, str] = {}
    for name, values in out:
        for column in values[0]:
            target = _field_of(column)
            if target == "output_dir":
                raise AcdcInputError(f"axes.{name}: output_dir is the sweep's (DIR/points/<id>); leave it out")
            if target in seen:
                raise AcdcInputError(f"axes.{name} and axes.{seen[target]} both set {target}; keep one")
            seen[target] = name
        if len({json.dumps(v, sort_keys=True, default=str) for v in values}) != len(values):
            raise AcdcInputError(f"axes.{name}: a value is given twice; each point would run twice")
    return out


def _field_of(column: str) -> str:
    """The scenario field (dotted path) an axis column sets."""
    by_column = {c: f for f, c in AXIS_FIELDS.values()}
    return by_column.get(column, "prompt_id" if column == "prompt_id" else column)


def _overrides(axes: dict) -> dict:
    data: dict = {}
    for column, value in axes.items():
        if column == "prompt_id":
            continue  # a label of the suite entry, no field
        merge(data, nested(_field_of(column), value))
    return data


def point_key(overrides: dict, base_key: str) -> str:
    text = json.dumps({"base": base_key, "point": overrides}, sort_keys=True, default=str)
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def base_scenario(sweep: SweepFile, folder: Path) -> Scenario:
    """The base scenario: the scenario file's named scenario, then the
    sweep's defaults (no Meshcat server per point), then `base` (which may
    turn Meshcat back on)."""
    import yaml

    if sweep.scenario_file:
        filename, name = _resolve(sweep.scenario_file, folder), sweep.scenario_name
    else:
        filename, name = DEFAULT_SCENARIO_FILE, sweep.scenario_name or DEFAULT_SCENARIO_NAME
    scenario = load_scenario(filename, name, [yaml.safe_dump(SWEEP_DEFAULTS)])
    return override_scenario(scenario, sweep.base, "base") if sweep.base else scenario


def expand(sweep: SweepFile, folder: Path, out_dir: Path) -> list[Point]:
    """Every point of the sweep, each a validated Scenario writing into
    out_dir/points/<id>.  Raises one AcdcInputError naming the first bad
    point and field."""
    base = base_scenario(sweep, folder)
    base_key = hashlib.sha256(json.dumps(dataclasses.asdict(base), sort_keys=True, default=str).encode()).hexdigest()
    axes = _axes(sweep, folder)
    combos = itertools.product(*[values for _, values in axes]) if axes else [()]
    points = []
    for i, combo in enumerate(combos):
        if i >= 100_000:
            raise AcdcInputError("axes: more than 100000 points; split the sweep")
        values: dict = {}
        for part in combo:
            values.update(part)
        pid = f"p{i:04d}"
        overrides = _overrides(values)
        label = ", ".join(f"{k}={_short(v)}" for k, v in values.items()) or "the base scenario"
        scenario = override_scenario(
            base, merge(overrides, {"output_dir": str(Path(out_dir) / "points" / pid)}), f"point {pid} ({label})")
        overrides.pop("output_dir")
        points.append(Point(pid, values, overrides, point_key(overrides, base_key), scenario))
    return points


def _short(value) -> str:
    if not isinstance(value, str):
        return json.dumps(value, default=str)
    return quote(value if len(value) <= 40 else value[:37] + "...")

