"""Follow-up turns: every verb applied to an earlier shot list, refusals of
what cannot apply, the plan.json round trip and the director model that
carries the change into a run."""

import json

import numpy as np
import pytest

from acdc_drake.core.errors import AcdcInputError
from acdc_drake.director.director import Candidate, direct
from acdc_drake.director.environment import SeenRoom, _finish
from acdc_drake.director.follow_up import (
    DISTANCE_STEP_M, HEIGHT_STEP_M, FollowUpDirectorModel, apply_follow_up, load_shot_list, precheck_follow_up)
from acdc_drake.director.grounding import shot_list_for
from acdc_drake.director.shots import HOLD_S


def _house():
    spec = [("entrance", ["console table"]), ("living room", ["sofa", "television", "fireplace"]),
            ("kitchen", ["stove", "fridge"]), ("bedroom", ["bed", "wardrobe"]),
            ("bathroom", ["bathtub", "sink"]), ("bathroom", ["shower", "sink"])]
    rooms = [SeenRoom("", kind, list(range(10 * k, 10 * k + 10)), objs, 12.0 + k, np.array([3.0 * k, 0.0, 1.4]),
                      {o: 0.5 for o in objs}) for k, (kind, objs) in enumerate(spec)]
    positions = np.array([[3.0 * (i // 10) + 0.1 * (i % 10), 0.0, 1.4] for i in range(60)])
    return _finish(rooms, 60, positions, None)


@pytest.fixture(scope="module")
def env():
    return _house()


@pytest.fixture(scope="module")
def tour(env):
    return shot_list_for("a tour of the whole house", env)


def _subjects(shot_list):
    return [s.subjects[0].text() for s in shot_list.shots]


def test_slower_and_skip_the_washroom(env, tour):
    assert any("bathroom" in t for t in _subjects(tour))
    r = apply_follow_up("slower, and skip the washroom", tour, env)
    assert not any("bathroom" in t for t in _subjects(r.shot_list))
    assert len(r.shot_list.shots) == len(tour.shots) - 2  # both bathrooms
    assert all(s.pace == "slow" and s.hold_s == HOLD_S["slow"] for s in r.shot_list.shots)
    assert "bathroom" in r.shot_list.excluded
    assert r.shot_list.history[-1] == {"follow_up": "slower, and skip the washroom", "changes": r.changes}
    # The earlier list is left as it was.
    assert all(s.pace == "normal" for s in tour.shots)


def test_faster_raises_every_shot_one_pace(env, tour):
    r = apply_follow_up("a bit faster please", tour, env)
    assert {s.pace for s in r.shot_list.shots} == {"quick"}
    slow = apply_follow_up("slower", tour, env).shot_list
    assert {s.pace for s in apply_follow_up("faster", slow, env).shot_list.shots} == {"normal"}


def test_an_addition_is_grounded_in_its_room(env, tour):
    r = apply_follow_up("also show the fireplace", tour, env)
    added = r.shot_list.shots[-1]
    assert (added.subjects[0].room, added.subjects[0].object) == ("living room", "fireplace")
    assert len(r.shot_list.shots) == len(tour.shots) + 1 and "fireplace" in added.description


def test_reorder_first_last_and_before(env, tour):
    first = apply_follow_up("start with the kitchen", tour, env).shot_list
    assert _subjects(first)[0] == "the kitchen" and first.order == "person"
    last = apply_follow_up("end on the bed", tour, env).shot_list
    assert _subjects(last)[-1] == "the bed in the bedroom" and last.order == "person"
    before = apply_follow_up("film the bedroom before the kitchen", tour, env).shot_list
    names = _subjects(before)
    assert names.index("the bedroom") == names.index("the kitchen") - 1


def test_closer_higher_lower_and_longer_change_only_what_they_name(env, tour):
    sofa = apply_follow_up("add the sofa", tour, env).shot_list
    closer = apply_follow_up("closer to the sofa", sofa, env).shot_list
    by = {s.subjects[0].text(): s for s in closer.shots}
    assert by["the sofa in the living room"].approach_m == pytest.approx(DISTANCE_STEP_M)
    assert by["the kitchen"].approach_m == 0.0
    higher = apply_follow_up("higher", tour, env).shot_list
    assert all(s.raise_m == pytest.approx(HEIGHT_STEP_M) for s in higher.shots)
    lower = apply_follow_up("fly a bit closer to the floor", tour, env).shot_list
    assert all(s.raise_m == pytest.approx(-HEIGHT_STEP_M) and s.approach_m == 0.0 for s in lower.shots)
    longer = apply_follow_up("spend longer on the kitchen", tour, env).shot_list
    holds = {s.subjects[0].text(): s.hold_s for s in longer.shots}
    assert holds["the kitchen"] == 2 * HOLD_S["normal"] and holds["the entrance"] == HOLD_S["normal"]


def test_a_shot_word_with_instead_replaces_the_rooms_view(env, tour):
    r = apply_follow_up("orbit the bed instead", tour, env).shot_list
    in_bedroom = [s for s in r.shots if s.room == "bedroom"]
    assert [(s.shot_type, s.subjects[0].object) for s in in_bedroom] == [("orbit", "bed")]


def test_other_ways_of_saying_skip_replace_and_move_the_camera(env, tour):
    dropped = apply_follow_up("drop the kitchen", tour, env).shot_list
    assert "the kitchen" not in _subjects(dropped)
    swapped = apply_follow_up("replace the kitchen with the fridge", tour, env).shot_list
    kitchen = [s.subjects[0].text() for s in swapped.shots if s.room == "kitchen"]
    assert kitchen == ["the fridge in the kitchen"]
    up = apply_follow_up("go up a bit", tour, env).shot_list
    assert all(s.raise_m > 0 for s in up.shots)
    back = apply_follow_up("from further back", tour, env).shot_list
    assert all(s.approach_m < 0 for s in back.shots)
    less = apply_follow_up("less of the kitchen", tour, env).shot_list
    assert [s.hold_s for s in less.shots if s.room == "kitchen"] == [HOLD_S["normal"] / 2]


@pytest.mark.parametrize("text, says", [
    ("skip the garage", "has no garage"),
    ("skip the sofa", "no shot of the sofa to skip"),
    ("drop the sofa", "no shot of the sofa to skip"),
    ("hmm, nice", "changes nothing"),
    ("", "is empty"),
])
def test_a_follow_up_that_cannot_apply_is_refused(env, tour, text, says):
    with pytest.raises(AcdcInputError, match=says):
        apply_follow_up(text, tour, env)
    plan = {"prompt": "a tour", **tour.to_json()}
    with pytest.raises(AcdcInputError, match=says):
        precheck_follow_up(text, plan)


def test_skipping_everything_is_refused(env):
    two = shot_list_for("the kitchen and the bedroom", env)
    with pytest.raises(AcdcInputError, match="leaves no shot"):
        apply_follow_up("skip the kitchen and the bedroom", two, env)


def test_the_plan_json_round_trip_keeps_shots_offsets_and_history(env, tour):
    changed = apply_follow_up("higher, and skip the bathrooms", tour, env).shot_list
    data = json.loads(json.dumps({"prompt": "a tour", **changed.to_json()}))
    back = load_shot_list(data, env)
    assert _subjects(back) == _subjects(changed)
    assert [s.raise_m for s in back.shots] == [s.raise_m for s in changed.shots]
    assert back.history == changed.history
    # A second turn builds on the first.
    again = apply_follow_up("slower", back, env).shot_list
    assert len(again.history) == 2 and all(s.raise_m == pytest.approx(HEIGHT_STEP_M) for s in again.shots)


def test_the_follow_up_model_carries_the_change_into_direction(env, tour, tmp_path):
    plan = tmp_path / "plan.json"
    plan.write_text(json.dumps({"prompt": "a tour", **tour.to_json(), "history": [{"prompt": "a tour"}]}))
    positions = np.array([[3.0 * (i // 10) + 0.1 * (i % 10), 0.0, 1.4] for i in range(60)])

    def retrieve(texts, frame_sets):
        return [[Candidate(int(i), 1.0 - 0.01 * n, positions[i], 0.0) for n, i in enumerate(fs[:3])]
                for fs in frame_sets]

    model = FollowUpDirectorModel("start with the bedroom, and skip the bathrooms", str(plan))
    directed = direct("a tour", env, retrieve, model)
    rooms = [w.shot.room for w in directed.waypoints]
    assert rooms[0] == "bedroom" and not any(r.startswith("bathroom") for r in rooms)
    assert directed.shot_list.history[0] == {"prompt": "a tour"} and model.changes


def test_unchanged_shots_keep_their_descriptions_and_a_changed_type_is_described_anew(env):
    styled = shot_list_for("a modern tour of the house", env)
    assert all(s.description.endswith(", modern") for s in styled.shots)
    r = apply_follow_up("slower, and orbit the bed instead", styled, env).shot_list
    kept = [s for s in r.shots if s.room != "bedroom"]
    assert [s.description for s in kept] == [s.description for s in styled.shots if s.room != "bedroom"]
    bed = [s for s in r.shots if s.room == "bedroom"]
    assert bed and "close view of the bed" in bed[0].description
    # The new shot takes the style words the list shares.
    assert bed[0].description.endswith(", modern")
