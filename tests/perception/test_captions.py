import numpy as np

from acdc_drake.perception.captions import (
    FrameFacts,
    InstanceInfo,
    VisibleObject,
    article,
    caption_set,
    colour_word,
    frame_facts,
    words,
)


def test_words_and_colours():
    assert words("dining_table") == "dining table"
    assert words("tv") == "television"
    assert article("armchair") == "an armchair" and article("sofa") == "a sofa"
    assert colour_word((0.95, 0.95, 0.95)) == "white"
    assert colour_word((0.05, 0.05, 0.05)) == "black"
    assert colour_word((0.5, 0.5, 0.5)) == "grey"
    assert colour_word((0.45, 0.28, 0.15)) == "brown"
    assert colour_word((0.1, 0.2, 0.8)) == "blue"


def test_facts_from_label_image():
    label = np.full((30, 60), -1, np.int32)
    label[:, :6] = 0  # wall at the far left: structural, ignored
    label[5:25, 40:60] = 1  # sofa on the right, 22 % of the image
    label[10:12, 10:12] = 2  # 0.2 %: below the visibility threshold
    infos = [
        InstanceInfo("wall", "living_room", "white", "", False),
        InstanceInfo("sofa", "living_room", "blue", "fabric", False),
        InstanceInfo("vase", "living_room", "red", "", False),
    ]
    facts = frame_facts(label, infos, "living_room", ["modern"])
    assert [o.object_class for o in facts.objects] == ["sofa"]
    sofa = facts.objects[0]
    assert sofa.position == "right" and sofa.size == "large"
    caps = dict(caption_set(facts))
    for text, kind in [
        ("the living room", "room"),
        ("a modern living room", "room"),
        ("a sofa", "object"),
        ("a blue sofa", "attribute"),
        ("a fabric sofa", "attribute"),
        ("a sofa on the right", "attribute"),
        ("a large sofa", "attribute"),
    ]:
        assert caps[text] == kind
    assert not any("vase" in c or "wall" in c for c in caps)
    mirrored = dict(caption_set(facts.mirrored()))
    assert "a sofa on the left" in mirrored and "a sofa on the right" not in mirrored


def test_pairs_and_wall_mounting():
    facts = FrameFacts(
        "living_room",
        [
            VisibleObject("tv", 0.05, 0.5, "black", "", True),
            VisibleObject("armchair", 0.04, 0.2, "white", "", False),
        ],
    )
    caps = dict(caption_set(facts))
    assert caps["a television on the wall"] == "attribute"
    assert caps["a television in the centre"] == "attribute"
    assert caps["a white armchair"] == "attribute"
    assert caps["a television and an armchair"] == "pair"
    assert "an armchair on the wall" not in caps
    assert len(caps) == len(caption_set(facts))  # no duplicates
