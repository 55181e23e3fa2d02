"""Sweep files: axes crossed into full, validated scenarios; a bad field
fails the whole sweep before anything runs, naming the point and field."""

from pathlib import Path

import pytest

from acdc_drake.cli import main
from acdc_drake.core.errors import AcdcInputError
from acdc_drake.sweep.config import expand, load_sweep_file


def _write(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "sweep.yaml"
    path.write_text(text)
    return path


def _expand(tmp_path, text):
    path = _write(tmp_path, text)
    return expand(load_sweep_file(path), tmp_path, tmp_path / "out")


CROSSED = """
base: {refinement: {iterations: 2}}
axes:
  prompts: ["Show the kitchen and the bedroom", "Film the living room"]
  disturbance_draws: [0, 3]
  fields: {execution.footage_fps: [2, 4]}
"""


def test_axes_cross_in_order_into_full_scenarios(tmp_path):
    points = _expand(tmp_path, CROSSED)
    assert [p.id for p in points] == [f"p{i:04d}" for i in range(8)]
    assert points[1].axes == {"prompt": "Show the kitchen and the bedroom", "disturbance_draw": 0,
                              "execution.footage_fps": 4}
    last = points[-1].scenario
    assert (last.prompt, last.execution.disturbance_draw, last.execution.footage_fps) == ("Film the living room", 3, 4)
    assert last.refinement.iterations == 2 and last.output_dir == str(tmp_path / "out" / "points" / "p0007")
    # A sweep runs no Meshcat server per point; keys tell points apart.
    assert not last.visualization.meshcat
    assert len({p.key for p in points}) == 8
    # The same file gives the same keys (the manifest relies on it); another
    # base gives other keys.
    assert [p.key for p in _expand(tmp_path, CROSSED)] == [p.key for p in points]
    other = _expand(tmp_path, CROSSED.replace("iterations: 2", "iterations: 3"))
    assert not {p.key for p in other} & {p.key for p in points}


@pytest.mark.parametrize("text, message", [
    ("axes: {promts: [a]}", r"unknown key 'axes.promts'"),
    ("axes: {disturbance_draws: [0, x]}", r"axes.disturbance_draws\[1\]: expected int"),
    ("axes: {prompts: [Show the kitchen]}\nmax_retries: -1", r"max_retries -1"),
    ("axes: {fields: {execution.footage_fps: [2, 500]}}", r"point p0001 \(execution.footage_fps=500\): "
                                                          r"execution.footage_fps: 500(\.0)? is out of range"),
    ("axes: {fields: {execution.disturbance_draw: [0]}, disturbance_draws: [1]}", r"both set execution.disturbance_draw"),
    ("axes: {fields: {output_dir: [a]}}", r"output_dir is the sweep's"),
    ("axes: {disturbance_draws: [1, 1]}", r"a value is given twice"),
    ("axes: {fields: {refinement.iteratons: [2]}}", r"point p0000 .*unknown key 'refinement.iteratons'"),
    ("base: {execution: {hardware_like: false}}\naxes: {disturbance_draws: [0]}",
     r"point p0000 .*execution.disturbance_draw: draws vary the hardware-like flight"),
    ("axes: {prompt_suite_ids: [fg01]}", r"name the suite file"),
])
def test_a_bad_sweep_file_is_refused_naming_the_point_and_field(tmp_path, text, message):
    with pytest.raises(AcdcInputError, match=message):
        _expand(tmp_path, text)


def test_prompt_suite_sets_scene_and_prompt_together(tmp_path):
    suite = Path(__file__).resolve().parents[2] / "analysis" / "prompts" / "suite.yaml"
    points = _expand(tmp_path, f"axes: {{prompt_suite: {suite}, prompt_suite_ids: [fg01, fg04]}}")
    assert [(p.axes["prompt_id"], p.scenario.scene) for p in points] == [("fg01", "cottage"), ("fg04", "restaurant")]


def test_the_command_exits_2_with_one_line_and_writes_nothing(tmp_path, capsys):
    path = _write(tmp_path, "axes: {fields: {execution.footage_fps: [2, 500]}}")
    out = tmp_path / "out"
    assert main(["sweep", "--sweep_file", str(path), "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "point p0001" in err[0] and "execution.footage_fps" in err[0]
    assert not out.exists()
