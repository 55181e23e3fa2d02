"""Scenario loading and the CLI's handling of bad input."""

import subprocess
import sys
from pathlib import Path

import pytest

from acdc_drake.cli import main
from acdc_drake.core.errors import AcdcInputError
from acdc_drake.scenario import DEFAULT_SCENARIO_FILE, Scenario, load_scenario

REPO = Path(__file__).resolve().parents[1]


def test_defaults_and_named_scenarios():
    s = load_scenario(DEFAULT_SCENARIO_FILE, "default")
    assert isinstance(s, Scenario)
    assert s.scene == "cottage" and "cottage" in s.prompt
    r = load_scenario(DEFAULT_SCENARIO_FILE, "restaurant")
    assert r.scene == "restaurant" and r.output_dir == "outputs/restaurant"
    # Fields not named keep their dataclass defaults.
    assert r.render.width == 640 and r.scene_config.voxel_size_m == 0.1


def test_scenario_text_overrides_file(tmp_path):
    f = tmp_path / "s.yaml"
    f.write_text("mine:\n  scene: luxury\n  render: {width: 320}\n")
    s = load_scenario(f, "mine", "{render: {height: 240}, random_seed: 7}")
    assert (s.scene, s.render.width, s.render.height, s.random_seed) == ("luxury", 320, 240, 7)
    assert load_scenario(f).scene == "luxury"  # the only scenario is chosen


@pytest.mark.parametrize(
    "text, expected",
    [
        ("{refinement: {no_such_field: 1}}", "unknown key 'refinement.no_such_field'"),
        ("{bogus: 1}", "unknown key 'bogus'"),
        ("{render: {width: wide}}", "render.width: expected int"),
        ("{scene_config: {voxel_size_m: [1]}}", "scene_config.voxel_size_m: expected float"),
        ("{visualization: {meshcat: 3}}", "visualization.meshcat: expected bool"),
        ("{scene: spaceship}", "unknown scene 'spaceship'"),
        ("{render: {fov_x_deg: 200}}", "render.fov_x_deg"),
        ("{prompt: '  '}", "prompt: is empty"),
        ("{prompt: 'qwxz zzvv'}", "names no room, object or part of this building"),
        ("{scene: [unclosed", "malformed YAML"),
        ("[1, 2]", "expected a YAML mapping"),
    ],
)
def test_bad_scenario_text_names_the_field(text, expected):
    with pytest.raises(AcdcInputError, match=None) as info:
        load_scenario(DEFAULT_SCENARIO_FILE, "default", text)
    assert expected in str(info.value)


def test_bad_files(tmp_path):
    with pytest.raises(AcdcInputError, match="does not exist"):
        load_scenario(tmp_path / "missing.yaml")
    f = tmp_path / "two.yaml"
    f.write_text("a: {scene: cottage}\nb: {scene: luxury}\n")
    with pytest.raises(AcdcInputError, match="choose one with --scenario_name"):
        load_scenario(f)
    with pytest.raises(AcdcInputError, match="has no scenario 'c'; it has a, b"):
        load_scenario(f, "c")
    bad = tmp_path / "bad.yaml"
    bad.write_text("a:\n  scene: cottage\n   prompt: x\n")
    with pytest.raises(AcdcInputError, match=r"bad.yaml: malformed YAML at line"):
        load_scenario(bad, "a")


def test_cli_reports_one_line_and_exit_2(tmp_path, capsys):
    rc = main(["render", "--scenario_text", "{scene: attic}", "--pose", "0,0,1,0", "--out", str(tmp_path / "x.png")])
    err = capsys.readouterr().err
    assert rc == 2
    assert err.count("\n") == 1 and "unknown scene 'attic'" in err and "Traceback" not in err
    assert not (tmp_path / "x.png").exists()
    rc = main(["render", "--pose", "1,2,three,4", "--out", str(tmp_path / "y.png")])
    assert rc == 2 and "--pose" in capsys.readouterr().err


def test_console_entry_point_runs_as_module():
    proc = subprocess.run(
        [sys.executable, "-m", "acdc_drake", "run", "--scenario_text", "{render: {width: -5}}"],
        capture_output=True, text=True, cwd=REPO, timeout=120,
    )
    assert proc.returncode == 2
    assert "render.width: -5" in proc.stderr and "Traceback" not in proc.stderr
