"""Director: operators of the parser, grounding and refusals, the shot list,
the chat backend's schema, the scan description and the order kept into
the planner's waypoints."""

import json

import numpy as np
import pytest

from acdc_drake.director.chat import ChatClient, ChatDirectorModel
from acdc_drake.director.director import (
    Candidate, OfflineDirectorModel, check_prompt_is_understood, direct, shortest_open_path, tour_order)
from acdc_drake.director.environment import EnvironmentDescription, FlightMap, SeenRoom, describe_scan
from acdc_drake.core.errors import AcdcInputError
from acdc_drake.director.grounding import shot_list_for
from acdc_drake.director.parsing import parse
from acdc_drake.director.shots import validate_shot_list
from acdc_drake.scene.places import segment_places
from acdc_drake.scene.traversability import TraversabilityMap


# ---- a small house -----------------------------------------------------------------
def _house() -> EnvironmentDescription:
    """Entrance, living room, kitchen, bedroom, two bathrooms; 10 frames each
    (frames 10k..10k+9 in room k), rooms 3 m apart along x."""
    spec = [("entrance", ["console table"]), ("living room", ["sofa", "television"]),
            ("kitchen", ["stove", "fridge"]), ("bedroom", ["bed", "wardrobe"]),
            ("bathroom", ["bathtub", "sink"]), ("bathroom", ["shower", "sink"])]
    rooms = []
    for k, (kind, objs) in enumerate(spec):
        rooms.append(SeenRoom("", kind, list(range(10 * k, 10 * k + 10)), objs, 12.0 + k,
                              np.array([3.0 * k, 0.0, 1.4]), {o: 0.5 for o in objs}))
    from acdc_drake.director.environment import _finish

    positions = np.array([[3.0 * (i // 10) + 0.1 * (i % 10), 0.0, 1.4] for i in range(60)])
    return _finish(rooms, 60, positions, None)


def _retrieve_for(env):
    """Candidates: the room's frames, first frame best."""
    positions = np.array([[3.0 * (i // 10) + 0.1 * (i % 10), 0.0, 1.4] for i in range(60)])

    def retrieve(texts, frame_sets):
        return [[Candidate(int(i), 1.0 - 0.01 * n, positions[i], 0.0) for n, i in enumerate(fs[:3])]
                for fs in frame_sets]

    return retrieve


def _shots(prompt, env=None):
    sl = shot_list_for(prompt, env or _house())
    return [(s.subjects[0].room, s.subjects[0].object, s.shot_type, s.pace) for s in sl.shots], sl


# ---- operators -------------------------------------------------------------------
def test_order_words_mark_the_persons_order():
    p = parse("Start in the kitchen, then the living room, and finish on the bed")
    assert p.ordered and [m.canonical for m in p.mentions] == ["kitchen", "living room", "bed"]
    assert [m.anchor for m in p.mentions] == ["first", "", "last"]
    p = parse("Before the dining hall show the kitchen")
    assert p.mentions[1].relation == ("before", [0])
    p = parse("1: the entrance 2: the kitchen 3: the bedroom")
    assert [m.step for m in p.mentions] == [1, 2, 3]
    p = parse("first the kitchen, second the entrance, third the bedroom")
    assert [m.ordinal for m in p.mentions] == [1, 2, 3]
    assert not parse("the kitchen and the bedroom").ordered


def test_negation_and_exclusivity():
    p = parse("Everything except the bathrooms")
    assert p.strong_tour and p.mentions[0].negated and p.mentions[0].plural
    for prompt in ("skip the kitchen", "without the kitchen", "no kitchen please", "avoid the kitchen",
                   "don't go into the kitchen", "leave out the kitchen"):
        assert parse(prompt).mentions[0].negated, prompt
    assert not parse("show the kitchen").mentions[0].negated
    p = parse("tour everything but the corridor")
    assert p.strong_tour and p.mentions[0].negated
    assert [m.negated for m in parse("not only the kitchen but also the bar").mentions] == [False, False]
    assert [m.negated for m in parse("rather than the kitchen, show the bar").mentions] == [True, False]
    assert parse("only the kitchen, nothing else").exclusive
    assert not parse("the storage, only then the kitchen").exclusive


def test_counts_pace_and_duration():
    assert parse("give me three shots of the kitchen").count == 3
    assert parse("a couple of views of the bar").count == 2
    p = parse("a quick tour in 30 seconds")
    assert p.global_pace == "quick" and p.duration_s == 30
    assert parse("a two-minute tour").duration_s == 120
    p = parse("linger on the bedroom, then zip through the kitchen")
    assert [m.pace for m in p.mentions] == ["slow", "quick"]
    p = parse("slowly show the kitchen, actually do it quickly")
    assert p.global_pace == "quick"


@pytest.mark.parametrize("prompt, shot", [
    ("circle around the sofa", "orbit"), ("orbit the bed", "orbit"), ("do a 360 around the bed", "orbit"),
    ("look down on the bed from above", "top_down"), ("a bird's-eye view of the kitchen", "top_down"),
    ("start close on the bed and pull back", "reveal"), ("get up close to the stove", "close"),
    ("pan across the living room", "pan"), ("fly through the kitchen", "dolly_in"),
    ("push in on the fridge", "dolly_in"), ("rise up over the bed", "rise"),
    ("a wide establishing shot of the kitchen", "establishing"),
])
def test_shot_words(prompt, shot):
    shots, _ = _shots(prompt)
    assert shots[0][2] == shot, shots


def test_typos_are_corrected_and_said():
    shots, sl = _shots("show the kitchn and the bedrom")
    assert [s[0] for s in shots] == ["kitchen", "bedroom"]
    assert any("'kitchn' as 'kitchen'" in w for w in sl.warnings)


# ---- grounding -------------------------------------------------------------------
def test_negation_gives_the_rest_of_the_building():
    shots, sl = _shots("Everything except the bathrooms")
    rooms = [s[0] for s in shots]
    assert "bathroom" not in rooms and "bathroom 2" not in rooms
    assert {"entrance", "living room", "kitchen", "bedroom"} <= set(rooms)
    assert set(sl.excluded) == {"bathroom", "bathroom 2"}


def test_objects_instances_and_shot_types():
    shots, _ = _shots("circle slowly around the sofa, then the second bathroom")
    assert shots[0] == ("living room", "sofa", "orbit", "slow")
    shots, _ = _shots("the bedroom and its bathroom, then the other bathroom")
    assert [s[0] for s in shots] == ["bedroom", "bathroom", "bathroom 2"]


def test_single_subject_still_gives_two_views_of_it():
    shots, _ = _shots("only the kitchen")
    assert len(shots) >= 2 and all(s[0] == "kitchen" for s in shots)


def test_meaning_grounds_roles_and_moods():
    assert _shots("someone who loves to cook wants to see what matters to them")[0][0][0] == "kitchen"
    assert _shots("where would our guests sleep")[0][0][0] == "bedroom"


def test_refusal_names_missing_subjects_once_and_what_the_building_has():
    with pytest.raises(AcdcInputError) as e:
        shot_list_for("film the swimming pool and the pool", _house())
    msg = str(e.value)
    assert msg.count("'swimming pool'") == 1 and "'pool'" not in msg
    assert "entrance, living room, kitchen, bedroom, bathroom, bathroom 2" in msg and "\n" not in msg


def test_partial_match_goes_ahead_with_a_warning():
    shots, sl = _shots("the kitchen and the swimming pool")
    assert shots[0][0] == "kitchen"
    assert any("no 'swimming pool'" in w for w in sl.warnings)


def test_contradiction_follows_the_later_clause():
    shots, sl = _shots("only the kitchen, and the bedroom too")
    assert {s[0] for s in shots} == {"kitchen", "bedroom"} and sl.warnings
    shots, sl = _shots("skip the kitchen. Actually, show the kitchen and the bedroom")
    assert "kitchen" in {s[0] for s in shots} and any("later clause" in w for w in sl.warnings)


@pytest.mark.parametrize("prompt", ["", "   ", "...", "asdf qwerty zxcv", "what's the weather like tomorrow?"])
def test_unreadable_prompts_are_refused_in_one_line(prompt):
    with pytest.raises(AcdcInputError) as e:
        shot_list_for(prompt, _house())
    assert "\n" not in str(e.value) and str(e.value).startswith("prompt:")
    with pytest.raises(AcdcInputError):
        check_prompt_is_understood(prompt)


def test_unused_words_are_warned():
    _, sl = _shots("show the kitchen with zorblax")
    assert any("'zorblax'" in w for w in sl.warnings)


# ---- order ----------------------------------------------------------------------------
def test_persons_order_is_kept_through_choose_and_order_into_planner_waypoints():
    from acdc_drake.director.system import initial_waypoints
    from acdc_drake.mission import PlannerWaypoints

    env = _house()
    plan = direct("Start in the bedroom, then the entrance, then the kitchen, finish in the living room", env,
                  _retrieve_for(env), OfflineDirectorModel())
    assert [w.shot.room for w in plan.waypoints] == ["bedroom", "entrance", "kitchen", "living room"]
    assert plan.shot_list.order == "person" and [s.position for s in plan.shot_list.shots] == [0, 1, 2, 3]
    # The model's own order would be the shortest path: the person's wins.
    chosen, order = OfflineDirectorModel().choose_and_order(plan.shot_list, [[Candidate(0, 1, w.position, 0)]
                                                            for w in plan.waypoints], env)
    assert order == [0, 1, 2, 3]
    system = PlannerWaypoints()
    context = system.CreateDefaultContext()
    system.get_input_port().FixValue(context, initial_waypoints(plan))
    out = system.get_output_port().Eval(context)
    xs = [float(w.position[0]) for w in out]
    assert xs == [float(w.position[0]) for w in plan.waypoints]
    assert [round(x) for x in xs] == [9, 0, 6, 3]


def _u_map() -> TraversabilityMap:
    """A U-shaped flyable space: two arms along y joined at y ~ 0, a wall
    between the arms (straight lines cross it)."""
    occ = np.ones((60, 60, 30), bool)
    occ[5:15, 5:55, 1:28] = False  # left arm
    occ[45:55, 5:55, 1:28] = False  # right arm
    occ[5:55, 5:15, 1:28] = False  # bottom bar
    dist = np.zeros(occ.shape, np.float32)
    from scipy import ndimage

    dist = (ndimage.distance_transform_edt(~occ) * 0.1).astype(np.float32)
    return TraversabilityMap(origin=np.zeros(3), resolution=0.1, occupied=occ, distance_m=dist)


def test_free_order_starts_at_the_entrance_and_follows_flyable_distances():
    tmap = _u_map()
    fm = FlightMap(tmap)
    a, b = np.array([[1.0, 5.0, 1.4]]), np.array([[5.0, 5.0, 1.4]])
    assert fm.distances(a, b)[0, 0] > 8.0  # down, across and up: not the 4 m straight line
    env = _house()
    env.flight_map = fm
    # Entrance at the top of the left arm; shots at the top of the right arm,
    # the bottom bar and the middle of the left arm.
    env.rooms[0].center = np.array([1.0, 5.4, 1.4])
    pts = np.array([[5.0, 5.0, 1.4], [3.0, 1.0, 1.4], [1.0, 3.0, 1.4]])
    # Straight lines from the entrance would go to the right arm early.
    assert tour_order(pts, env) == [2, 1, 0]


def test_shortest_open_path_is_exact_for_small_tours():
    pts = np.array([[0, 0], [1, 0], [-1.1, 0], [2, 0], [-2.2, 0]], float)
    D = np.linalg.norm(pts[:, None] - pts[None], axis=-1)
    order = shortest_open_path(D, start=0)
    assert order[0] == 0 and sum(D[order[i], order[i + 1]] for i in range(4)) == pytest.approx(6.2)


# ---- the scan description ----------------------------------------------------------------
class _WordEncoder:
    """Texts and 'frames' embedded by the words they contain."""

    vocab = ["kitchen", "bedroom", "bed", "stove", "entrance", "living"]

    def embed_texts(self, texts):
        out = []
        for t in texts:
            v = np.array([1.0 if w in t.split() or f"{w}s" in t.split() else 0.0 for w in self.vocab]) + 0.05
            out.append(v / np.linalg.norm(v))
        return np.array(out)


def test_places_split_at_doorways_and_frames_take_their_place(two_room_voxel_map):
    tmap = two_room_voxel_map
    labels = segment_places(tmap)
    assert len(np.unique(labels[labels > 0])) == 2
    enc = _WordEncoder()
    # 20 frames in each room; the kitchen's show a stove, the bedroom's a bed;
    # two kitchen frames look through the door at the bed.
    shows = ["kitchen stove"] * 18 + ["bedroom bed"] * 2 + ["bedroom bed"] * 20
    emb = enc.embed_texts(shows)
    pos = np.array([[1.0 + 0.1 * i, 2.0, 1.4] for i in range(20)] + [[6.0 + 0.1 * i, 2.0, 1.4] for i in range(20)])
    env = describe_scan(emb, enc, pos, tmap)
    assert [r.kind for r in env.rooms] == ["kitchen", "bedroom"]
    assert env.rooms[0].frames == list(range(20)) and env.rooms[1].frames == list(range(20, 40))
    assert "stove" in env.rooms[0].objects and "bed" in env.rooms[1].objects and "bed" not in env.rooms[0].objects


# ---- the chat backend --------------------------------------------------------------------
def _chat(chat_stub):
    return ChatDirectorModel(ChatClient(chat_stub.url, "test-model", timeout_s=5, max_retries=1))


def test_chat_backend_returns_a_validated_shot_list(chat_stub):
    env = _house()
    answer = {"shots": [{"subjects": [{"room": "kitchen", "object": "stove"}], "shot_type": "orbit", "pace": "slow"},
                        {"subjects": [{"room": "bedroom"}], "shot_type": "establishing", "pace": "normal",
                         "hold_s": 2}], "order": "person", "excluded": ["bathroom"], "warnings": []}
    chat_stub.answers = [(200, "Here you are: " + json.dumps(answer))]
    sl = _chat(chat_stub).write_shot_list("orbit the stove slowly, then the bedroom", env, 0, 10)
    assert [(s.room, s.subjects[0].object, s.shot_type, s.pace) for s in sl.shots] == [
        ("kitchen", "stove", "orbit", "slow"), ("bedroom", "", "establishing", "normal")]
    assert sl.order == "person" and sl.excluded == ["bathroom"] and sl.shots[1].hold_s == 2
    assert "kitchen" in sl.shots[0].description
    sent = chat_stub.requests[0][2]["messages"][1]["content"]
    assert "orbit the stove" in sent and '"shot_type"' in sent


@pytest.mark.parametrize("bad", [
    "no json here",
    '{"shots": []}',
    '{"shots": [{"subjects": [{"room": "kitchen"}], "shot_type": "orbit"}]}',  # partial: no pace
    '{"shots": [{"subjects": [{"room": "garage"}], "shot_type": "orbit", "pace": "slow"}]}',
    '{"shots": [{"subjects": [{"room": "kitchen", "object": "piano"}], "shot_type": "orbit", "pace": "slow"}]}',
    '{"shots": [{"subjects": [{"room": "kitchen"}], "shot_type": "spin", "pace": "slow"}]}',
    '{"shots": [{"subjects": [{"room": "kitchen"}], "shot_type": "orbit", "pace": "slow", "hold_s": -1}]}',
])
def test_chat_backend_retries_then_rejects_malformed_and_partial_answers(chat_stub, bad):
    chat_stub.answers = [(200, bad), (200, bad)]
    with pytest.raises(AcdcInputError, match="gave no valid shot list after 2 attempts"):
        _chat(chat_stub).write_shot_list("the kitchen", _house(), 0, 10)


def test_chat_backend_recovers_after_a_malformed_answer_and_passes_refusals_on(chat_stub):
    good = '{"shots": [{"subjects": [{"room": "kitchen"}], "shot_type": "pan", "pace": "quick"}]}'
    chat_stub.answers = [(200, '{"shots": [{"subjects": []}]}'), (200, good)]
    sl = _chat(chat_stub).write_shot_list("pan the kitchen", _house(), 0, 10)
    assert sl.shots[0].shot_type == "pan" and len(chat_stub.requests) == 2
    chat_stub.answers = [(200, '{"error": "there is no pool; the building has a kitchen"}')]
    with pytest.raises(AcdcInputError, match="cannot film this request: there is no pool"):
        _chat(chat_stub).write_shot_list("film the pool", _house(), 0, 10)


def test_chat_choice_keeps_the_persons_order(chat_stub):
    env = _house()
    sl = validate_shot_list({"shots": [{"subjects": [{"room": "kitchen"}], "shot_type": "pan", "pace": "quick"},
                                       {"subjects": [{"room": "bedroom"}], "shot_type": "pan", "pace": "quick"}],
                             "order": "person"}, {r.name: r.objects for r in env.rooms})
    img = np.zeros((8, 8, 3), np.uint8)
    cands = [[Candidate(i, 0.9, np.array([i, 0, 1.0]), 0.0, img) for i in (20, 21)],
             [Candidate(i, 0.9, np.array([i, 0, 1.0]), 0.0, img) for i in (30, 31)]]
    chat_stub.answers = [(200, '{"choices": [1, 0], "order": [1, 0]}'), (200, '{"choices": [1, 0], "order": [0, 1]}')]
    assert _chat(chat_stub).choose_and_order(sl, cands, env) == ([1, 0], [0, 1])


def test_chat_director_unreachable_server_is_a_clear_error():
    model = ChatDirectorModel(ChatClient("http://127.0.0.1:9/v1", "m", timeout_s=1, max_retries=0))
    with pytest.raises(AcdcInputError, match="no valid shot list after 1 attempts"):
        model.write_shot_list("a tour", _house(), 0, 10)


# ---- subjects the table lacks, real words, questions ------------------------------
def _open_plan_house() -> EnvironmentDescription:
    """Entrance, open living area (no dining room), kitchen, bedroom."""
    from acdc_drake.director.environment import _finish

    spec = [("entrance", []), ("open living area", ["sofa", "dining table"]), ("kitchen", ["stove"]),
            ("bedroom", ["bed"])]
    rooms = [SeenRoom("", kind, list(range(10 * k, 10 * k + 10)), objs, 20.0, np.array([3.0 * k, 0.0, 1.4]),
                      {o: 0.5 for o in objs}) for k, (kind, objs) in enumerate(spec)]
    positions = np.array([[3.0 * (i // 10), 0.0, 1.4] for i in range(40)])
    return _finish(rooms, 40, positions, None)


@pytest.mark.parametrize("prompt, named", [
    ("the grand piano in the ballroom", ["'grand piano'", "'ballroom'"]),
    ("show me the billiard room", ["'billiard room'"]),
    ("film the trophy room", ["'trophy room'"]),
    ("fly around the fountain in the courtyard", ["'fountain'", "'courtyard'"]),
])
def test_places_and_things_the_building_lacks_are_refused_by_name(prompt, named):
    with pytest.raises(AcdcInputError) as e:
        shot_list_for(prompt, _house())
    msg = str(e.value)
    assert "\n" not in msg and all(msg.count(n) == 1 for n in named)
    assert "entrance, living room, kitchen, bedroom, bathroom, bathroom 2" in msg


def test_describing_words_before_room_are_not_missing_places():
    for prompt in ("a cosy room to read in", "show the other room", "the biggest room"):
        for m in parse(prompt).mentions:
            assert m.kind != "absent", (prompt, m)


def test_real_words_are_not_bent_into_names():
    for prompt in ("warm and inviting, the heart of the home", "a chill evening with a friend", "a date night"):
        _, sl = _shots(prompt)
        assert not any("read '" in w for w in sl.warnings), (prompt, sl.warnings)
    _, sl = _shots("show the kitchn")
    assert any("'kitchn' as 'kitchen'" in w for w in sl.warnings)


@pytest.mark.parametrize("prompt", ["skip everything", "show nothing", "what time does the house open?", "I like turtles",
                                    "tell me a joke", "lorem ipsum dolor sit amet"])
def test_nothing_to_film_or_not_a_video_request_is_refused(prompt):
    with pytest.raises(AcdcInputError) as e:
        shot_list_for(prompt, _house())
    assert "\n" not in str(e.value)


def test_negation_said_after_the_name():
    for prompt in ("tour the house, leave the bathrooms out", "the bathrooms are off limits, show the rest"):
        shots, sl = _shots(prompt)
        rooms = {s[0] for s in shots}
        assert "bathroom" not in rooms and "bathroom 2" not in rooms and "kitchen" in rooms, prompt
    shots, _ = _shots("sleek and modern, nothing cluttered")
    assert shots


def test_state_words_are_not_a_whole_building_tour():
    assert not parse("the kitchen at full service").strong_tour
    assert parse("a full tour of the house").strong_tour and parse("the entire place").strong_tour


def test_meaning_of_a_missing_room_kind_goes_to_its_stand_in():
    shots, _ = _shots("a candlelit dinner for two", _open_plan_house())
    assert shots[0][0] == "open living area"


def test_words_beside_a_name_add_the_room_they_describe():
    shots, _ = _shots("my friend is staying the weekend, show her where she'll sleep and the shower")
    assert {"bedroom"} <= {s[0] for s in shots} and any(s[1] == "shower" for s in shots)


def test_a_look_and_feel_with_no_room_is_a_styled_tour_not_a_refusal():
    for prompt in ("make it cinematic and epic", "show how modern it is"):
        shots, sl = _shots(prompt)
        assert len({s[0] for s in shots}) == 6 and sl.warnings, prompt
        check_prompt_is_understood(prompt)
    for prompt in ("play some music", "write me a poem"):
        with pytest.raises(AcdcInputError):
            shot_list_for(prompt, _house())


def _two_bedroom_house() -> EnvironmentDescription:
    from acdc_drake.director.environment import _finish

    spec = [("entrance", []), ("study", ["desk"]), ("bedroom", ["bed"]), ("bedroom", ["bed"]), ("hallway", ["stairs"]),
            ("kitchen", ["stairs", "stove"])]
    rooms = [SeenRoom("", kind, list(range(10 * k, 10 * k + 10)), objs, 20.0 - k, np.array([3.0 * k, 0.0, 1.4]),
                      {o: 0.5 for o in objs}, {"master": 1.0 if k == 2 else 0.0} if kind == "bedroom" else {})
             for k, (kind, objs) in enumerate(spec)]
    positions = np.array([[3.0 * (i // 10), 0.0, 1.4] for i in range(60)])
    return _finish(rooms, 60, positions, None)


def test_a_guest_or_a_child_gets_the_guest_room():
    env = _two_bedroom_house()
    shots, _ = _shots("where would the kids go to bed", env)
    assert {s[0] for s in shots} == {"bedroom 2"}
    shots, _ = _shots("show the bed", env)
    assert shots[0][0] == "bedroom"


def test_a_name_ending_in_s_is_not_a_plural():
    assert not parse("the stairs").mentions[0].plural and parse("the sinks").mentions[0].plural
    shots, _ = _shots("end on the stairs", _two_bedroom_house())
    assert [s for s in shots if s[1] == "stairs"] == [("hallway", "stairs", "close", "normal")]


def test_a_second_room_the_building_lacks_is_said():
    shots, sl = _shots("show the second bedroom")
    assert shots[0][0] == "bedroom" and any("not a second one" in w for w in sl.warnings)


def _sized_house() -> EnvironmentDescription:
    """Entrance 8 m2, living room 40, kitchen 25, bedroom 18, bedroom 14,
    bathroom 6, study 9."""
    from acdc_drake.director.environment import _finish

    spec = [("entrance", ["console table"], 8.0), ("living room", ["sofa", "window"], 40.0),
            ("kitchen", ["stove"], 25.0), ("bedroom", ["bed"], 18.0), ("bedroom", ["bed"], 14.0),
            ("bathroom", ["bathtub"], 6.0), ("study", ["desk"], 9.0)]
    rooms = [SeenRoom("", kind, list(range(10 * k, 10 * k + 10)), objs, area, np.array([3.0 * k, 0.0, 1.4]),
                      {o: 0.5 for o in objs}) for k, (kind, objs, area) in enumerate(spec)]
    positions = np.array([[3.0 * (i // 10), 0.0, 1.4] for i in range(70)])
    return _finish(rooms, 70, positions, None)


def test_a_feeling_of_space_films_the_larger_rooms():
    env = _sized_house()
    for prompt in ("Shoot a video that shows how spacious this house feels",
                   "show off how big and open the place is", "the sense of space in this flat"):
        shots, _ = _shots(prompt, env)
        rooms = {s[0] for s in shots}
        assert rooms == {"living room", "kitchen", "bedroom", "bedroom 2"}, (prompt, shots)
        assert all(s[2] == "establishing" for s in shots)


def test_a_mood_of_the_whole_house_is_more_than_one_room():
    env = _sized_house()
    shots, _ = _shots("a cosy video of the home", env)
    rooms = [s[0] for s in shots]
    assert len(set(rooms)) >= 3 and "living room" in rooms and not any(s[1] for s in shots)
    assert "bathroom" not in rooms
    # A role or activity in the building keeps its rooms.
    shots, _ = _shots("where would you cook in this house", env)
    assert {s[0] for s in shots} == {"kitchen"}


def test_a_room_takes_the_kind_its_building_has():
    from acdc_drake.director.knowledge import kind_in_setting

    restaurant = ["entrance", "bar", "commercial kitchen", "storage room", "bathroom"]
    assert kind_in_setting("dining room", restaurant) == "dining hall"
    house = ["entrance", "living room", "bedroom", "kitchen", "bathroom"]
    assert kind_in_setting("dining hall", house) == "dining room"
    assert kind_in_setting("dining room", house) == "dining room"
    # A tie, or rooms of neither setting, keep what the views read.
    assert kind_in_setting("commercial kitchen", ["bar", "dining room"]) == "commercial kitchen"
    assert kind_in_setting("dining room", ["entrance", "bathroom"]) == "dining room"
    assert kind_in_setting("bathroom", restaurant) == "bathroom"
