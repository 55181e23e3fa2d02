"""Scenario files: one typed dataclass holding the config of every stage.

Follows Drake's `examples/hardware_sim`: a scenario file maps scenario names
to partial `Scenario` data; `load_scenario` starts from the dataclass
defaults, applies the named scenario from the file, then applies
`--scenario_text` overrides, all through `yaml_load_typed`.  Before Drake
parses anything we walk the YAML against the schema ourselves, so that an
unknown key or a wrong type is reported with its full dotted path; numbers
are read as YAML 1.2 and Drake read them (`1e-3` is a float) and a key
given twice is refused.  Then one pass checks every value (validation.py).
"""

import dataclasses
import re
import typing
from dataclasses import dataclass, field
from pathlib import Path

import yaml
from pydrake.common.yaml import yaml_load_typed

from acdc_drake.control.config import ControllerConfig, FlightVariationConfig, HardwareConfig
from acdc_drake.core.errors import AcdcInputError, is_secret_field, quote, register_secret
from acdc_drake.core.paths import REPO_ROOT
from acdc_drake.director.config import DirectorConfig
from acdc_drake.perception.config import PerceptionConfig
from acdc_drake.planning.config import PlannerConfig
from acdc_drake.reconstruction.config import ReconstructionConfig
from acdc_drake.refinement.config import RefinementConfig

DEFAULT_SCENARIO_FILE = REPO_ROOT / "scenarios" / "default.yaml"
DEFAULT_SCENARIO_NAME = "default"


@dataclass
class SceneConfig:
    """Which variation of the scene to build and how to grid it."""

    # Generator seed; None uses the scene's fixed default seed (0).  Seeds
    # >= 1000 are held out from encoder training.
    seed: typing.Optional[int] = None
    # Edge length (m) of the traversability voxels.
    voxel_size_m: float = 0.1


@dataclass
class RenderConfig:
    """Camera intrinsics for every rendered view (scan, refinement, footage)."""

    width: int = 640
    height: int = 480
    # Horizontal field of view (deg).
    fov_x_deg: float = 90.0


@dataclass
class VisualizationConfig:
    """Meshcat output."""

    # Serve the scene and flight in Meshcat while running.
    meshcat: bool = True
    # Write a static HTML copy of the Meshcat scene into the output dir.
    write_html: bool = True
    # Show the traversability map (occupied voxels) in Meshcat.
    show_traversability: bool = True


@dataclass
class ExecutionConfig:
    """How the planned flight is executed and filmed (paper Sec. IV)."""

    # Fly the "hardware" plant (mass, inertia, motor, thrust-map errors,
    # latency, estimation noise, gusts) rather than the controller's model.
    hardware_like: bool = True
    hardware: HardwareConfig = field(default_factory=HardwareConfig)
    # Onboard camera frame rate (the footage's fps) and gimbal pitch (deg,
    # positive looks up).
    footage_fps: float = 30.0
    camera_pitch_deg: float = 0.0
    # Cut the footage while the camera is inside a room the person excluded
    # ("everything except the kitchen"), which a flight may have to cross to
    # reach the next shot; the room is told from the scan (the map's places),
    # and metrics.json says when the footage cut (cut_s).
    cut_excluded_rooms: bool = True
    # Simulated time after the plan ends, to settle at the last waypoint.
    settle_s: float = 1.5
    # How a disturbance draw varies the hardware-like flight (mass, inertia,
    # latency, sensor noise, gusts; a weak rotor or a stall of the flight
    # computer only where their probabilities are raised).  Used only when
    # `disturbance_draw` is set.
    variation: FlightVariationConfig = field(default_factory=lambda: FlightVariationConfig(
        mass_spread=0.10, inertia_spread=0.15, latency_spread_s=0.010, noise_scale_range=[0.5, 2.0],
        random_seeds=True))
    # Which draw of `variation` the flight takes: the seed of the
    # RandomGenerator with which the mission's Context is drawn
    # (SetRandomContext), so a draw flies alike every time.  None: the
    # nominal flight, nothing drawn.
    disturbance_draw: typing.Optional[int] = None


@dataclass
class Scenario:
    """Everything one run needs.  Every field has a documented default, so a
    scenario file names only what it changes."""

    # Seeds every random choice of the run (noise, sampling, training).
    random_seed: int = 0
    # One of the embedded scenes: "cottage", "restaurant", "luxury".
    scene: str = "cottage"
    # What the user wants to see, in their own words.
    prompt: str = "Create a drone tour that highlights the modern design of the cottage"
    # Where the run writes its outputs (relative paths are relative to the
    # current directory).
    output_dir: str = "outputs/default"
    scene_config: SceneConfig = field(default_factory=SceneConfig)
    render: RenderConfig = field(default_factory=RenderConfig)
    reconstruction: ReconstructionConfig = field(default_factory=ReconstructionConfig)
    perception: PerceptionConfig = field(default_factory=PerceptionConfig)
    director: DirectorConfig = field(default_factory=DirectorConfig)
    refinement: RefinementConfig = field(default_factory=RefinementConfig)
    planning: PlannerConfig = field(default_factory=PlannerConfig)
    control: ControllerConfig = field(default_factory=ControllerConfig)
    execution: ExecutionConfig = field(default_factory=ExecutionConfig)
    visualization: VisualizationConfig = field(default_factory=VisualizationConfig)


# ---- YAML as Drake reads it ----------------------------------------------------
class _ScenarioYamlLoader(yaml.SafeLoader):
    """PyYAML's safe loader with YAML 1.2 floats (`1e-3` is a number, as in
    Drake's loader; YAML 1.1 wants `1.0e-3`) and duplicate keys refused."""


_FLOAT_12 = re.compile(
    r"""^(?:[-+]?(?:\.[0-9]+|[0-9]+(?:\.[0-9]*)?)(?:[eE][-+]?[0-9]+)?
    |[-+]?\.(?:inf|Inf|INF)
    |\.(?:nan|NaN|NAN))$""",
    re.X,
)
_INT_12 = re.compile(r"^[-+]?[0-9]+$")
_ScenarioYamlLoader.yaml_implicit_resolvers = {
    k: [(tag, rx) for tag, rx in v if tag != "tag:yaml.org,2002:float"]
    for k, v in yaml.SafeLoader.yaml_implicit_resolvers.items()
}
_ScenarioYamlLoader.add_implicit_resolver("tag:yaml.org,2002:float", _FLOAT_12, list("-+0123456789."))


def _construct_float(loader, node):
    text = loader.construct_scalar(node)
    if _INT_12.match(text):
        return int(text)
    return yaml.SafeLoader.construct_yaml_float(loader, node)


def _construct_mapping(loader, node, deep=False):
    loader.flatten_mapping(node)
    seen = {}
    for key_node, _ in node.value:
        key = loader.construct_object(key_node, deep=deep)
        try:
            hash(key)
        except TypeError:
            raise yaml.constructor.ConstructorError(
                None, None, "a mapping key must be a plain value", key_node.start_mark) from None
        if key in seen:
            raise yaml.constructor.ConstructorError(
                None, None, f"duplicate key {quote(key)} (first at line {seen[key] + 1})", key_node.start_mark)
        seen[key] = key_node.start_mark.line
    return yaml.SafeLoader.construct_mapping(loader, node, deep=deep)


_ScenarioYamlLoader.add_constructor("tag:yaml.org,2002:float", _construct_float)
_ScenarioYamlLoader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, _construct_mapping)


def parse_yaml(text: str, where: str):
    """YAML text -> plain data, or one AcdcInputError naming `where`, the
    line and column.  Tags such as !!python/object are refused (safe
    loader)."""
    try:
        return yaml.load(text, Loader=_ScenarioYamlLoader)
    except yaml.YAMLError as e:
        mark = getattr(e, "problem_mark", None)
        at = f" at line {mark.line + 1}, column {mark.column + 1}" if mark else ""
        problem = getattr(e, "problem", None) or str(e)
        raise AcdcInputError(f"{where}: malformed YAML{at}: {quote(problem)[1:-1]}") from None
    except RecursionError:
        raise AcdcInputError(f"{where}: YAML nested too deeply") from None


def read_text_file(path: Path, what: str) -> str:
    """A UTF-8 text file's contents, or an AcdcInputError naming `what`."""
    path = Path(path)
    if not path.is_file():
        raise AcdcInputError(f"{what}: {quote(str(path))} does not exist or is not a file")
    try:
        data = path.read_bytes()
    except OSError as e:
        raise AcdcInputError(f"{what}: cannot read {path}: {e.strerror}") from None
    if len(data) > 10_000_000:
        raise AcdcInputError(f"{what}: {path} is {len(data)} bytes; a text input this large is not one of ours")
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as e:
        raise AcdcInputError(f"{what}: {path} is not UTF-8 text (byte {e.start}); save it as UTF-8") from None


def load_yaml_file(path: Path, what: str):
    return parse_yaml(read_text_file(path, what), f"{what} {path}")


# ---- schema check ------------------------------------------------------------
def _type_name(tp) -> str:
    return getattr(tp, "__name__", None) or str(tp).replace("typing.", "")


def _check(value, tp, path: str) -> None:
    """Raise AcdcInputError if YAML data `value` does not fit type `tp`."""
    origin = typing.get_origin(tp)
    args = typing.get_args(tp)
    if dataclasses.is_dataclass(tp):
        if not isinstance(value, dict):
            raise AcdcInputError(f"{path or 'scenario'}: expected a mapping of {tp.__name__} fields, got {quote(value)}")
        hints = typing.get_type_hints(tp)
        known = [f.name for f in dataclasses.fields(tp)]
        for key, sub in value.items():
            sub_path = f"{path}.{key}" if path else str(key)
            if key not in known:
                hint = " (YAML needs a space after the colon: 'key: value')" if ":" in str(key) else ""
                raise AcdcInputError(f"unknown key {quote(sub_path)}{hint}; known keys here: {', '.join(known)}")
            _check(sub, hints[key], sub_path)
        return
    if origin is typing.Union:
        if value is None and type(None) in args:
            return
        options = [a for a in args if a is not type(None)]
        errors = []
        for option in options:
            try:
                _check(value, option, path)
                return
            except AcdcInputError as e:
                errors.append(e)
        if len(errors) == 1:
            raise errors[0]
        raise AcdcInputError(f"{path}: {quote(value)} fits none of {_type_name(tp)}")
    if origin in (list, typing.List):
        if not isinstance(value, list):
            raise AcdcInputError(f"{path}: expected a list, got {quote(value)}")
        for i, item in enumerate(value):
            _check(item, args[0] if args else typing.Any, f"{path}[{i}]")
        return
    if origin in (dict, typing.Dict):
        if not isinstance(value, dict):
            raise AcdcInputError(f"{path}: expected a mapping, got {quote(value)}")
        for k, item in value.items():
            _check(item, args[1] if args else typing.Any, f"{path}.{k}")
        return
    if tp is typing.Any:
        return
    if tp is float:
        ok = isinstance(value, (int, float)) and not isinstance(value, bool)
    elif tp is int:
        ok = isinstance(value, int) and not isinstance(value, bool)
    elif tp is bool:
        ok = isinstance(value, bool)
    elif tp is str:
        ok = isinstance(value, str)
    else:
        ok = True  # types Drake checks itself
    if not ok:
        shown = "a value (not shown: it is a key)" if is_secret_field(path) else quote(value)
        raise AcdcInputError(f"{path}: expected {_type_name(tp)}, got {shown} ({type(value).__name__})")


def _too_big(data, limit: int = 100_000) -> bool:
    """True when YAML data holds more than `limit` nodes once its aliases
    are expanded (a few anchors can stand for billions of nodes)."""
    count, stack = 0, [data]
    while stack:
        node = stack.pop()
        count += 1
        if count > limit:
            return True
        if isinstance(node, dict):
            stack.extend(node.values())
        elif isinstance(node, list):
            stack.extend(node)
    return False


def _apply(data, defaults: Scenario, where: str) -> Scenario:
    if data is None:
        return defaults
    if _too_big(data):
        raise AcdcInputError(f"{where}: more than 100000 YAML nodes (after expanding aliases); a scenario is small")
    try:
        _check(data, Scenario, "")
    except AcdcInputError as e:
        raise AcdcInputError(f"{where}: {e}") from None
    try:
        return yaml_load_typed(schema=Scenario, data=yaml.safe_dump(data), defaults=defaults)
    except Exception as e:  # Drake's own checks, should our walk miss one
        raise AcdcInputError(f"{where}: {quote(str(e))[1:-1]}") from None


def check_yaml_data(value, schema, path: str = "") -> None:
    """Raise AcdcInputError naming the dotted path where YAML data `value`
    does not fit `schema` (a dataclass or a typing type)."""
    _check(value, schema, path)


def override_scenario(scenario: Scenario, overrides: dict, where: str) -> Scenario:
    """`scenario` with YAML data `overrides` applied as --scenario_text is,
    then validated; every message names `where`."""
    import copy

    result = _apply(overrides, copy.deepcopy(scenario), where)
    try:
        return validate_scenario(result)
    except AcdcInputError as e:
        raise AcdcInputError(f"{where}: {e}") from None


def _register_secrets(scenario: Scenario) -> None:
    """Every key the scenario holds is redacted from what the run prints."""

    def walk(obj):
        for f in dataclasses.fields(obj):
            v = getattr(obj, f.name)
            if dataclasses.is_dataclass(v):
                walk(v)
            elif is_secret_field(f.name):
                register_secret(v)

    walk(scenario)


def validate_scenario(scenario: Scenario) -> Scenario:
    """Every field's range, finiteness and choices, and the rules between
    fields (acdc_drake/validation.py), before any work."""
    from acdc_drake.validation import validate_scenario_values

    _register_secrets(scenario)
    validate_scenario_values(scenario)
    if scenario.director.backend == "offline":
        # Before hours of scanning and reconstruction, not after.
        from acdc_drake.director.director import check_prompt_is_understood

        check_prompt_is_understood(scenario.prompt)
    return scenario


def load_scenario(
    filename=None,
    scenario_name=None,
    scenario_text="{}",
) -> Scenario:
    """Defaults, then `scenario_name` from `filename`, then `scenario_text`
    (a string, or a list of strings applied in the order given)."""
    result = Scenario()
    if filename is not None:
        path = Path(filename)
        data = load_yaml_file(path, "--scenario_file")
        if not isinstance(data, dict) or not data:
            raise AcdcInputError(f"--scenario_file {path}: expected a mapping from scenario names to scenarios")
        if scenario_name is None:
            if len(data) != 1:
                raise AcdcInputError(
                    f"{path} holds several scenarios ({quote(', '.join(map(str, data)))[1:-1]}); "
                    "choose one with --scenario_name"
                )
            scenario_name = next(iter(data))
        if scenario_name not in data:
            raise AcdcInputError(
                f"--scenario_name: {path} has no scenario {quote(scenario_name)}; "
                f"it has {quote(', '.join(map(str, data)))[1:-1]}"
            )
        result = _apply(data[scenario_name], result, f"{path} [{scenario_name}]")
    texts = [scenario_text] if isinstance(scenario_text, str) or scenario_text is None else list(scenario_text)
    for i, text in enumerate(texts):
        where = "--scenario_text" if len(texts) == 1 else f"--scenario_text #{i + 1}"
        overrides = parse_yaml(text or "{}", where)
        if overrides is not None and not isinstance(overrides, dict):
            raise AcdcInputError(f"{where}: expected a YAML mapping such as '{{scene: restaurant}}', got {quote(text)}")
        result = _apply(overrides, result, where)
    return validate_scenario(result)


def add_scenario_arguments(parser) -> None:
    """The scenario flags every subcommand shares (as in hardware_sim.py)."""
    parser.add_argument(
        "--scenario_file",
        default=str(DEFAULT_SCENARIO_FILE),
        help="YAML file of named scenarios (default: the embedded scenarios/default.yaml)",
    )
    parser.add_argument(
        "--scenario_name", default=None, help="scenario to use from the file (default: 'default' or the only one)"
    )
    parser.add_argument(
        "--scenario_text", action="append", default=None,
        help="YAML overrides applied last, e.g. '{scene: restaurant}'; may be given more than once, "
        "applied in order (a later value of the same field wins)",
    )


def scenario_from_args(args) -> Scenario:
    name = args.scenario_name
    if name is None and Path(args.scenario_file).resolve() == DEFAULT_SCENARIO_FILE.resolve():
        name = DEFAULT_SCENARIO_NAME
    return load_scenario(args.scenario_file, name, args.scenario_text or ["{}"])
