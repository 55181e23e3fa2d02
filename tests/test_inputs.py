"""Every bad value is refused when the scenario loads, with its dotted path;
numbers read as YAML 1.2 / Drake read them; keys never printed."""

import dataclasses
import math
import subprocess
import sys
import time
from pathlib import Path

import pytest

from acdc_drake.core.errors import AcdcInputError, quote, redact, register_secret
from acdc_drake.scenario import DEFAULT_SCENARIO_FILE, Scenario, load_scenario, parse_yaml

REPO = Path(__file__).resolve().parents[1]


def _fields(obj, path=""):
    for f in dataclasses.fields(obj):
        v = getattr(obj, f.name)
        p = f"{path}.{f.name}" if path else f.name
        if dataclasses.is_dataclass(v):
            yield from _fields(v, p)
        else:
            yield p, f, v


def _flow(path: str, value: str) -> str:
    text = value
    for part in reversed(path.split(".")):
        text = "{%s: %s}" % (part, text)
    return text


def _refused(text: str) -> str:
    with pytest.raises(AcdcInputError) as info:
        load_scenario(None, None, text)
    return str(info.value)


@pytest.mark.parametrize("text, path", [
    ("{reconstruction: {scan: {walking_speed_mps: 0}}}", "reconstruction.scan.walking_speed_mps"),
    ("{reconstruction: {scan: {walking_speed_mps: -1}}}", "reconstruction.scan.walking_speed_mps"),
    ("{reconstruction: {scan: {rate_hz: -5}}}", "reconstruction.scan.rate_hz"),
    ("{reconstruction: {scan: {rate_hz: 0}}}", "reconstruction.scan.rate_hz"),
])
def test_values_that_hung_the_scan_are_refused_at_load(text, path):
    t0 = time.monotonic()
    assert path in _refused(text)
    assert time.monotonic() - t0 < 5.0


def test_scan_command_with_a_zero_walking_speed_exits_2_at_once(tmp_path):
    t0 = time.monotonic()
    proc = subprocess.run(
        [sys.executable, "-m", "acdc_drake", "scan", "--scenario_text",
         "{reconstruction: {scan: {walking_speed_mps: 0}}}"],
        capture_output=True, text=True, cwd=tmp_path, timeout=60,
        env={**__import__("os").environ, "ACDC_CACHE_DIR": str(tmp_path / "cache")},
    )
    assert proc.returncode == 2, proc.stderr
    assert "walking_speed_mps" in proc.stderr and "Traceback" not in proc.stderr
    assert time.monotonic() - t0 < 30.0
    assert not (tmp_path / "cache").exists() or not list((tmp_path / "cache").rglob(".tmp_*"))


def test_every_shipped_scenario_validates():
    import yaml

    for name in yaml.safe_load(DEFAULT_SCENARIO_FILE.read_text()):
        load_scenario(DEFAULT_SCENARIO_FILE, name)


def test_nan_and_inf_refused_in_every_float_field():
    """Derived from the dataclasses: no float field of any stage takes a
    non-finite value."""
    floats = [(p, f) for p, f, v in _fields(Scenario()) if isinstance(v, float)]
    assert len(floats) > 100
    for i, (path, _) in enumerate(floats):
        message = _refused(_flow(path, [".nan", ".inf", "-.inf"][i % 3]))
        assert path in message and "finite" in message, (path, message)


def test_negative_counts_refused_in_every_int_field():
    ints = [p for p, f, v in _fields(Scenario()) if isinstance(v, int) and not isinstance(v, bool) and v >= 0]
    assert len(ints) > 40
    for path in ints:
        message = _refused(_flow(path, "-7"))
        assert path in message, (path, message)


@pytest.mark.parametrize("text, path", [
    ("{director: {backend: gpt}}", "director.backend"),
    ("{perception: {encoder: clip}}", "perception.encoder"),
    ("{refinement: {oracle: {kind: human}}}", "refinement.oracle.kind"),
    ("{planning: {solver: {solver: gurobi}}}", "planning.solver.solver"),
    ("{control: {solver: acados}}", "control.solver"),
    ("{planning: {vehicle: crazyflie}}", "planning.vehicle"),
    ("{control: {vehicle: {vehicle: crazyflie}}}", "control.vehicle.vehicle"),
    ("{refinement: {iterations: 0}}", "refinement.iterations"),
    ("{refinement: {candidates: 0}}", "refinement.candidates"),
    ("{perception: {top_k: 0}}", "perception.top_k"),
    ("{refinement: {z_min_m: 2.0, z_max_m: 1.0}}", "refinement.z_min_m"),
    ("{planning: {safety_margin_m: 0.45}}", "doorway"),
    ("{planning: {safety_margin_m: 0.05}}", "collision radius"),
    ("{execution: {footage_fps: 0}}", "execution.footage_fps"),
    ("{execution: {settle_s: -100}}", "execution.settle_s"),
    ("{control: {control_period_s: 0}}", "control.control_period_s"),
    ("{director: {chat_max_retries: -4}}", "director.chat_max_retries"),
    ("{director: {num_waypoints: -1}}", "director.num_waypoints"),
    ("{planning: {limits: {speed_max_mps: 0.0001}}}", "planning.limits.speed_max_mps"),
    ("{output_dir: ''}", "output_dir"),
    ("{output_dir: '.'}", "output_dir"),
])
def test_late_refused_values_are_refused_before_any_work(text, path):
    assert path in _refused(text)


def test_limits_may_still_be_switched_off():
    s = load_scenario(None, None, "{planning: {limits: {speed_max_mps: 0, tilt_max_deg: -1}}}")
    assert s.planning.limits.speed_max_mps == 0


def test_yaml_12_numbers_are_floats_as_in_drake():
    assert parse_yaml("{a: 1e-3, b: 1E-6, c: -2e5, d: 10, e: .inf}", "t") == {
        "a": 1e-3, "b": 1e-6, "c": -2e5, "d": 10, "e": math.inf}
    s = load_scenario(None, None, "{planning: {solver: {smoothness_weight: 1e-3, tolerance: 1e-6}}}")
    assert s.planning.solver.smoothness_weight == 1e-3 and s.planning.solver.tolerance == 1e-6


def test_duplicate_keys_refused_at_any_depth():
    assert "duplicate key 'iterations'" in _refused("{refinement: {iterations: 5, iterations: 6}}")
    assert "duplicate key 'refinement'" in _refused("{refinement: {iterations: 5}, refinement: {candidates: 6}}")


def test_repeated_scenario_text_applies_in_order():
    s = load_scenario(None, None, ["{refinement: {iterations: 5}}", "{refinement: {candidates: 9}}"])
    assert s.refinement.iterations == 5 and s.refinement.candidates == 9
    s = load_scenario(None, None, ["{refinement: {iterations: 5}}", "{refinement: {iterations: 7}}"])
    assert s.refinement.iterations == 7
    with pytest.raises(AcdcInputError, match="refinement.iterations"):
        load_scenario(None, None, ["{refinement: {iterations: 5}}", "{refinement: {iterations: -7}}"])


def test_non_utf8_scenario_file_is_one_line(tmp_path):
    path = tmp_path / "s.yaml"
    path.write_bytes("x:\n  prompt: caf\xe9\n".encode("latin-1"))
    with pytest.raises(AcdcInputError, match="UTF-8"):
        load_scenario(path)


def test_wrongly_typed_optional_field_is_an_input_error():
    assert "scene_config.seed" in _refused("{scene_config: {seed: abc}}")


def test_alias_bomb_refused():
    text = ("{a: &a [1,1,1,1,1,1,1,1,1,1], b: &b [*a,*a,*a,*a,*a,*a,*a,*a,*a,*a], "
            "c: &c [*b,*b,*b,*b,*b,*b,*b,*b,*b,*b], d: &d [*c,*c,*c,*c,*c,*c,*c,*c,*c,*c], "
            "e: &e [*d,*d,*d,*d,*d,*d,*d,*d,*d,*d], f: [*e,*e,*e,*e,*e,*e,*e,*e,*e,*e]}")
    assert "nodes" in _refused(text)


def test_long_inputs_are_quoted_at_most_200_characters():
    message = _refused("{prompt: '%s'}" % ("kitchen " * 2500))
    assert "prompt" in message and len(message) < 400
    assert len(quote("x" * 20000)) < 260


def test_keys_never_appear_in_messages():
    key = "sk-test-abcdef0123456789"
    message = _refused("{director: {chat_api_key: [%s]}}" % key)
    assert key not in message and "chat_api_key" in message
    message = _refused("[director: {chat_api_key: %s}]" % key)
    assert key not in message
    register_secret(key)
    assert key not in redact(f"server said: bad key {key}")
    assert key not in redact(f"Authorization: Bearer {key}")


def test_summary_scenario_redacts_every_key():
    from dataclasses import asdict

    from acdc_drake.pipeline import redacted_dict

    s = load_scenario(None, None, "{director: {chat_api_key: sk-aaaa1111bbbb}, "
                                  "refinement: {oracle: {vlm_api_key: sk-cccc2222dddd}}}")
    text = str(redacted_dict(asdict(s)))
    assert "sk-aaaa1111bbbb" not in text and "sk-cccc2222dddd" not in text
    assert "<redacted>" in text


def test_stage_flags_refused_with_their_names(tmp_path, capsys):
    from acdc_drake.cli import main

    cases = [
        (["render", "--pose", "1,2,3,nan", "--out", str(tmp_path / "v.png")], "--pose"),
        (["render", "--pose", "2,2,1.5,0", "--pitch_deg", "nan", "--out", str(tmp_path / "v.png")], "--pitch_deg"),
        (["show", "--port", "99999", "--seconds", "0"], "--port"),
        (["show", "--seconds", "-1"], "--seconds"),
        (["plan-tour", "--auto", "500", "--out_dir", str(tmp_path / "o")], "--auto"),
        (["refine", "--pose", "2,2,1.5,0", "--description", "sofa", "--name", "a/b"], "--name"),
        (["refine", "--pose", "2,2,1.5,0", "--oracle", "reference_view", "--target_pose", "1,2"], "--target_pose"),
        (["reconstruct", "--focal_px", "nan"], "--focal_px"),
        (["retrieval-heatmap", "--description", "a sofa", "--frames", "0", "--out", str(tmp_path / "h.png")],
         "--frames"),
        (["train-encoder", "--out_dir", str(tmp_path / "e"), "--config_text", "{epochs: -1}"], "epochs"),
    ]
    for argv, name in cases:
        assert main(argv) == 2, argv
        err = capsys.readouterr().err
        assert name in err and "Traceback" not in err, (argv, err)


def test_output_path_under_a_file_is_refused(tmp_path, capsys):
    from acdc_drake.cli import main

    blocker = tmp_path / "afile"
    blocker.write_text("x")
    assert main(["render", "--pose", "2,2,1.5,0", "--out", str(blocker / "v.png")]) == 2
    assert "is a file" in capsys.readouterr().err
    assert main(["run", "--scenario_text", "{output_dir: '%s'}" % (blocker / "out")]) == 2
    assert main(["run", "--scenario_text", "{output_dir: '%s'}" % blocker]) == 2


def test_a_folder_of_someone_elses_files_is_not_replaced(tmp_path, capsys):
    from acdc_drake.cli import main

    mine = tmp_path / "mine"
    mine.mkdir()
    (mine / "notes.txt").write_text("keep me")
    assert main(["run", "--scenario_text", "{output_dir: '%s'}" % mine]) == 2
    assert "did not write" in capsys.readouterr().err
    assert (mine / "notes.txt").read_text() == "keep me"


def test_bug_gives_exit_1_without_traceback(monkeypatch, capsys):
    from acdc_drake import cli

    def broken(args):
        raise ZeroDivisionError("boom")

    parser = cli.build_parser()
    args = parser.parse_args(["show", "--seconds", "0"])
    monkeypatch.setattr(cli, "build_parser", lambda: _FixedParser(args, broken))
    assert cli.main([]) == 1
    err = capsys.readouterr().err
    assert "internal error" in err and "--debug" in err and "Traceback" not in err


class _FixedParser:
    def __init__(self, args, handler):
        self.args = args
        args.handler = handler

    def parse_args(self, argv):
        return self.args
