"""`acdc run --follow_up ... --from DIR`: the turn's scenario from the
earlier run's outputs, and the refusals that need no scan."""

import json
import subprocess
import sys
from dataclasses import asdict

import pytest

from acdc_drake.core.errors import AcdcInputError
from acdc_drake.pipeline import follow_up_scenario
from acdc_drake.scenario import load_scenario


def _earlier_run(folder, history=None):
    folder.mkdir(parents=True)
    scenario = load_scenario(scenario_text="{scene: restaurant, prompt: 'Show me the bar and the dining hall'}")
    summary = {"scenario": asdict(scenario)}
    summary["scenario"]["director"]["chat_api_key"] = "<redacted>"
    (folder / "summary.json").write_text(json.dumps(summary))
    plan = {"prompt": scenario.prompt, "order": "free", "excluded": [], "warnings": [],
            "shots": [{"subjects": [{"room": "bar", "object": ""}], "shot_type": "establishing", "pace": "normal",
                       "hold_s": 1.5},
                      {"subjects": [{"room": "dining hall", "object": ""}], "shot_type": "establishing",
                       "pace": "normal", "hold_s": 1.5}]}
    if history is not None:
        plan["history"] = history
    (folder / "plan.json").write_text(json.dumps(plan))
    return folder


def test_a_turn_runs_the_earlier_scenario_into_its_own_folder(tmp_path):
    run = _earlier_run(tmp_path / "outputs" / "bar")
    s = follow_up_scenario(run, "slower, and skip the bar", ["{refinement: {iterations: 5}}"])
    assert s.scene == "restaurant" and s.prompt == "Show me the bar and the dining hall"
    assert s.director.follow_up == "slower, and skip the bar"
    assert s.director.follow_up_plan == str((run / "plan.json").resolve())
    assert s.output_dir == str(tmp_path / "outputs" / "bar_turn2") and s.refinement.iterations == 5
    assert s.director.chat_api_key == ""  # a redacted key is not taken for a key
    third = _earlier_run(tmp_path / "outputs" / "bar_turn2",
                         history=[{"prompt": "x"}, {"follow_up": "slower", "changes": ["..."]}])
    assert follow_up_scenario(third, "higher").output_dir == str(tmp_path / "outputs" / "bar_turn3")
    assert follow_up_scenario(third, "higher", output_dir=str(tmp_path / "mine")).output_dir == str(tmp_path / "mine")


@pytest.mark.parametrize("text, says", [("skip the kitchen", "no shot of the kitchen to skip"),
                                        ("skip the garage", "has no garage"),
                                        ("lovely", "changes nothing")])
def test_what_cannot_apply_is_refused_before_any_work(tmp_path, text, says):
    run = _earlier_run(tmp_path / "run")
    with pytest.raises(AcdcInputError, match=says):
        follow_up_scenario(run, text)


def test_the_command_line_refuses_with_exit_code_2(tmp_path):
    run = _earlier_run(tmp_path / "run")
    for argv, says in ((["--follow_up", "skip the kitchen", "--from", str(run)], "no shot of the kitchen"),
                       (["--follow_up", "slower", "--from", str(tmp_path / "nothing")], "has no summary.json"),
                       (["--follow_up", "slower"], "go together")):
        p = subprocess.run([sys.executable, "-m", "acdc_drake", "run", "--no_meshcat", *argv],
                           capture_output=True, text=True, timeout=120)
        assert p.returncode == 2 and says in p.stderr and "Traceback" not in p.stderr
        assert not (tmp_path / "run_turn2").exists()
