"""Follow-up turns: an earlier run's shot list, changed as the person asks.

"slower, and skip the washroom", "also show the fireplace", "end on the
bed", "closer to the sofa", "higher", "spend longer on the fireplace",
"orbit the dining table instead".  The follow-up is read with the prompt
parser (names, negation, first / last, before / after, shot words, pace)
and the comparatives a change of mind uses (slower, higher, closer,
longer, and their opposites).  Each clause changes the shots of the
subjects it names, or every shot when it names none.  A subject the plan
does not have is added (grounded in the building as a prompt would be),
except where the clause asks to skip it.

Refused, with a message naming what the plan has: skipping a subject the
plan never filmed, naming something the building lacks, and a follow-up
that changes nothing.
"""

from __future__ import annotations

import copy
import re
from dataclasses import dataclass, field

from acdc_drake.core.errors import AcdcInputError, quote
from acdc_drake.director.knowledge import ROOM_GROUPS
from acdc_drake.director.parsing import Mention, parse
from acdc_drake.director.shots import HOLD_S, PACES, Shot, ShotList, Subject, describe, validate_shot_list

# How far one "higher" / "lower" moves the camera, and one "closer" /
# "farther": enough to see the change in the footage, small enough that
# the planner's clearance check rarely has to move the pose back.
HEIGHT_STEP_M = 0.4
DISTANCE_STEP_M = 0.5
# A follow-up never moves the camera more than this from the refined pose.
MAX_OFFSET_M = 1.2
# "Longer" doubles a shot's hold, "shorter" halves it, within the planner's
# range of hold times.
HOLD_FACTOR = 2.0
MAX_HOLD_S = 12.0
MIN_HOLD_S = 0.3


def _words(*alternatives: str) -> re.Pattern:
    return re.compile(r"\b(?:" + "|".join(alternatives) + r")\b")


# Comparatives, on the parser's normalised text (lower case, typos fixed).
# The lower-camera phrases are matched before "closer" ("closer to the
# floor" means lower).
CHANGES: tuple[tuple[str, re.Pattern], ...] = (
    ("lower", _words(r"lower(?! (?:the )?(?:speed|pace))", r"(?:closer|nearer) to the (?:floor|ground)",
                     r"(?:fly|go|move) (?:a (?:bit|little) )?down", r"further down", r"less high", r"down a bit")),
    ("higher", _words(r"higher", r"(?:fly|go|move) (?:a (?:bit|little) )?up", r"further up", r"from (?:higher|above)",
                      r"raise the camera", r"up high")),
    ("closer", _words(r"closer", r"nearer", r"get close", r"move in", r"zoom in", r"tighter", r"less far")),
    ("farther", _words(r"farther", r"further (?:away|back|off)", r"wider", r"pull back", r"zoom out",
                       r"back off", r"less close")),
    ("slower", _words(r"slower", r"more slowly", r"slow(?: it)? down", r"less (?:fast|quickly)",
                      r"take (?:it|your) time", r"more leisurely", r"gentler")),
    ("faster", _words(r"faster", r"quicker", r"more quickly", r"speed(?: it)? up", r"hurry", r"less slowly",
                      r"pick up the pace", r"snappier")),
    ("longer", _words(r"longer", r"linger", r"more time", r"more of", r"dwell", r"stay (?:a (?:bit|little) )?more")),
    ("shorter", _words(r"shorter", r"less time", r"less of", r"briefer", r"briefly", r"a quick look", r"less long")),
)


@dataclass
class FollowUpResult:
    shot_list: ShotList
    changes: list[str] = field(default_factory=list)


def load_shot_list(data: dict, environment) -> ShotList:
    """The shot list of an earlier run's plan.json, checked against the
    building the new run's scan shows."""
    rooms = {r.name: list(r.objects) for r in environment.rooms}
    try:
        shot_list = validate_shot_list(data, rooms)
    except ValueError as e:
        raise AcdcInputError(f"follow-up: the earlier plan does not fit this scan: {e}; run the prompt again "
                             "instead of a follow-up") from None
    for shot, raw in zip(shot_list.shots, data.get("shots", [])):
        shot.description = str(raw.get("description") or "")
        shot.raise_m = float(raw.get("raise_m") or 0.0)
        shot.approach_m = float(raw.get("approach_m") or 0.0)
        shot.order = str(raw.get("order") or shot_list.order)
    shot_list.history = [dict(h) for h in data.get("history", [])]
    return shot_list


def apply_follow_up(text: str, previous: ShotList, environment, meaning=None) -> FollowUpResult:
    """`previous` changed as `text` asks; raises AcdcInputError when it
    cannot apply."""
    if not isinstance(text, str) or not text.strip():
        raise AcdcInputError("follow-up: is empty; say what to change, e.g. 'slower, and skip the bathroom'")
    parsed = parse(text)
    shots = [copy.deepcopy(s) for s in previous.shots]
    described_as = {id(s): s.shot_type for s in shots}  # the type each description was written for
    excluded = list(previous.excluded)
    changes: list[str] = []
    reordered = False
    kinds = {r.name: r.kind for r in environment.rooms}

    def plan_has() -> str:
        return "; ".join(f"{s.shot_type} of {s.subjects[0].text()}" for s in shots) or "no shot"

    def matching(m: Mention) -> list[int]:
        return [k for k, s in enumerate(shots) if _shot_matches(s, m, kinds)]

    for clause in parsed.clauses:
        mentions = [_as_asked(parsed.mentions[i], parsed.text, clause) for i in clause.mentions]
        comparatives = [name for name, pattern in CHANGES if pattern.search(clause.text)]
        # "closer to the floor" is a lower camera, not a closer one.
        if "lower" in comparatives and re.search(r"(?:closer|nearer) to the (?:floor|ground)", clause.text):
            comparatives = [c for c in comparatives if c != "closer"]
        if clause.pace == "slow" and "slower" not in comparatives and not mentions:
            comparatives.append("slower")
        # Skips first, so that what a clause adds or moves is counted after them.
        mentions.sort(key=lambda m: not m.negated)
        targets: list[Shot] = []
        for m in mentions:
            if m.kind == "absent":
                raise AcdcInputError(f"follow-up: the building has no {m.text}; the plan films {plan_has()}")
            if m.kind in ("building", "reference"):
                targets += shots
                continue
            found = matching(m)
            if m.negated:
                if not found:
                    raise AcdcInputError(f"follow-up: the plan has no shot of the {m.text} to skip; it films "
                                         f"{plan_has()}")
                changes += [f"removed the {shots[k].shot_type} of {shots[k].subjects[0].text()}" for k in found]
                shots = [s for k, s in enumerate(shots) if k not in found]
                excluded.append(m.canonical)
                continue
            if not found:
                added = _grounded_shots(m, environment, meaning)
                if INSTEAD.search(parsed.text):
                    # "orbit the dining table instead": it replaces the
                    # plan's view of that room.
                    rooms_added = {s.room for s in added}
                    gone = [s for s in shots if s.room in rooms_added]
                    changes += [f"removed the {s.shot_type} of {s.subjects[0].text()}" for s in gone]
                    shots = [s for s in shots if s.room not in rooms_added]
                shots += added
                changes += [f"added {_a(s.shot_type)} of {s.subjects[0].text()}" for s in added]
                found = list(range(len(shots) - len(added), len(shots)))
            for k in found:
                s = shots[k]
                if m.shot and m.shot != s.shot_type and not (m.shot == "establishing" and s.subjects[0].object):
                    changes.append(f"{s.subjects[0].text()}: {s.shot_type} -> {m.shot}")
                    s.shot_type = m.shot
                if m.pace:
                    _set_pace(s, m.pace, changes)
            chosen = [shots[k] for k in found]
            if m.anchor or m.relation is not None:
                # The person gave an order: it is kept from now on.
                shots, moved = _reorder(shots, found, m, parsed.mentions, kinds)
                reordered = True
                if moved:
                    changes.append(moved)
            targets += chosen
        if clause.pace and clause.pace != "slow" and not mentions:
            for s in shots:
                _set_pace(s, clause.pace, changes)
        # A clause that names only what to skip ("skip the bathroom and go
        # slower") changes every shot left.
        scope = [s for s in shots if any(s is t for t in targets)] if targets else list(shots)
        for name in comparatives:
            for s in scope:
                _apply_comparative(s, name, changes)

    if not shots:
        raise AcdcInputError("follow-up: it leaves no shot to film; keep at least one subject of the plan")
    if not changes:
        raise AcdcInputError(f"follow-up: {quote(text)} changes nothing in the plan, which films {plan_has()}; "
                             "say what to skip, add, reorder, or film slower, higher, closer or longer")
    # A shot whose type changed gets the description of its new type (the
    # style words of the old one kept); the others keep theirs, so that
    # retrieval and refinement give what they gave before.
    # An added shot takes the style words every earlier shot shares.
    rooms = {r.name: r for r in environment.rooms}
    styles = {p.description.split(", ", 1)[1] if ", " in p.description else "" for p in previous.shots}
    shared = styles.pop() if len(styles) == 1 else ""
    for s in shots:
        if id(s) in described_as and s.description and s.shot_type == described_as[id(s)]:
            continue
        room = rooms.get(s.room)
        style = s.description.split(", ", 1)[1] if id(s) in described_as and ", " in s.description else shared
        s.description = describe(s.shot_type, s.subjects[0], list(room.objects) if room else [], style)
    order = "person" if reordered or previous.order == "person" else "free"
    for s in shots:
        s.order = order if reordered else s.order
    history = list(previous.history) + [{"follow_up": text, "changes": changes}]
    return FollowUpResult(ShotList(shots, sorted(set(excluded)), list(previous.warnings), order, history), changes)


INSTEAD = re.compile(r"\b(?:instead|rather than|in place of|replace)\b")
# Verbs that take a subject out ("drop the kitchen"), besides the parser's
# negations ("skip", "without", "no", "don't").
SKIP_VERBS = _words(r"drop", r"remove", r"cut(?: out)?", r"lose", r"get rid of", r"take out", r"delete", r"omit",
                    r"leave out", r"ditch", r"forget(?: about)?", r"exclude")
# "replace / swap the kitchen with / for the fridge": the first goes, the second comes.
REPLACE = re.compile(r"\b(?:replace|swap|switch|exchange)\b(?P<old>.*?)\b(?:with|for|by)\b(?P<new>.*)")


def _as_asked(m: Mention, text: str, clause) -> Mention:
    """The mention as a follow-up means it: named after a skip verb, or as
    the first half of a replacement, it is to be skipped."""
    import dataclasses

    before = text[clause.start:m.start]
    replace = REPLACE.search(text, clause.start, clause.end)
    if replace is not None and replace.start("old") <= m.start < replace.end("old"):
        return dataclasses.replace(m, negated=True)
    if not m.negated and SKIP_VERBS.search(before) and not re.search(r"\b(?:and|but|then)\b", before[
            SKIP_VERBS.search(before).end():]):
        return dataclasses.replace(m, negated=True)
    return m


def _a(word: str) -> str:
    return f"{'an' if word[:1] in 'aeiou' else 'a'} {word.replace('_', ' ')}"


def _shot_matches(shot: Shot, m: Mention, kinds: dict[str, str]) -> bool:
    subject = shot.subjects[0]
    kind = kinds.get(subject.room, subject.room)
    if m.kind == "room":
        return kind == m.canonical or subject.room == m.text
    if m.kind == "group":
        return kind in ROOM_GROUPS.get(m.canonical, ())
    if m.kind == "object":
        return subject.object == m.canonical
    return False


def _grounded_shots(m: Mention, environment, meaning) -> list[Shot]:
    """The shot a prompt naming the mention would get (its shot word and
    pace kept), grounded in the building; one per room for a plural."""
    from acdc_drake.director.grounding import shot_list_for

    words = " ".join(w for w in (m.pace and {"slow": "slowly", "quick": "quickly"}.get(m.pace, ""),
                                 (m.shot or "").replace("_", " "), "the", m.text) if w)
    try:
        grounded = shot_list_for(f"show {words}", environment, meaning, max_shots=3)
    except AcdcInputError as e:
        raise AcdcInputError(f"follow-up: cannot add the {m.text}: {str(e).removeprefix('prompt: ')}") from None
    keep = [s for s in grounded.shots if _shot_matches(s, m, {r.name: r.kind for r in environment.rooms})]
    if not keep:
        raise AcdcInputError(f"follow-up: the scan shows no {m.text} to add")
    for s in keep:
        s.order = "free"
    return keep if (m.plural or m.kind == "group") else keep[:1]


def _set_pace(shot: Shot, pace: str, changes: list[str]) -> None:
    if pace in PACES and shot.pace != pace:
        changes.append(f"{shot.subjects[0].text()}: pace {shot.pace} -> {pace}")
        shot.pace = pace
        shot.hold_s = HOLD_S[pace]


def _apply_comparative(shot: Shot, name: str, changes: list[str]) -> None:
    what = shot.subjects[0].text()
    if name in ("slower", "faster"):
        k = PACES.index(shot.pace) + (-1 if name == "slower" else 1)
        if 0 <= k < len(PACES):
            _set_pace(shot, PACES[k], changes)
    elif name in ("higher", "lower"):
        new = max(-MAX_OFFSET_M, min(MAX_OFFSET_M, shot.raise_m + (HEIGHT_STEP_M if name == "higher" else -HEIGHT_STEP_M)))
        if new != shot.raise_m:
            changes.append(f"{what}: camera {name} by {abs(new - shot.raise_m):.1f} m")
            shot.raise_m = new
    elif name in ("closer", "farther"):
        step = DISTANCE_STEP_M if name == "closer" else -DISTANCE_STEP_M
        new = max(-MAX_OFFSET_M, min(MAX_OFFSET_M, shot.approach_m + step))
        if new != shot.approach_m:
            changes.append(f"{what}: camera {abs(new - shot.approach_m):.1f} m {name}")
            shot.approach_m = new
    elif name in ("longer", "shorter"):
        hold = shot.hold_s * HOLD_FACTOR if name == "longer" else shot.hold_s / HOLD_FACTOR
        hold = max(MIN_HOLD_S, min(MAX_HOLD_S, max(hold, 1.0) if name == "longer" else hold))
        if abs(hold - shot.hold_s) > 1e-9:
            changes.append(f"{what}: hold {shot.hold_s:g} s -> {hold:g} s")
            shot.hold_s = hold


def _reorder(shots: list[Shot], found: list[int], m: Mention, mentions: list[Mention], kinds) -> tuple[list, str]:
    """Move the shots `found` first, last, or before / after the shots of
    the mentions it relates to; returns (shots, what moved)."""
    moving = [shots[k] for k in found]
    rest = [s for k, s in enumerate(shots) if k not in found]
    what = moving[0].subjects[0].text()
    if m.anchor == "first":
        out, said = moving + rest, f"{what} moved first"
    elif m.anchor == "last":
        out, said = rest + moving, f"{what} moved last"
    else:
        side, refs = m.relation
        anchors = [k for k, s in enumerate(rest) if any(_shot_matches(s, mentions[i], kinds) for i in refs)]
        if not anchors:
            return shots, ""
        at = min(anchors) if side == "before" else max(anchors) + 1
        out, said = rest[:at] + moving + rest[at:], f"{what} moved {side} {rest[anchors[0]].subjects[0].text()}"
    return out, (said if [id(s) for s in out] != [id(s) for s in shots] else "")


def precheck_follow_up(text: str, plan: dict) -> None:
    """Refuse, from the earlier plan.json alone (before any scan is read),
    a follow-up that skips what the plan never filmed, names what the
    building lacks, or says nothing the follow-up grammar knows."""
    from acdc_drake.director.shots import room_name_for_encoder

    if not isinstance(text, str) or not text.strip():
        raise AcdcInputError("follow-up: is empty; say what to change, e.g. 'slower, and skip the bathroom'")
    shots = []
    for raw in plan.get("shots") or []:
        subjects = raw.get("subjects") or [{}]
        shots.append(Shot([Subject(str(subjects[0].get("room", "")), str(subjects[0].get("object") or ""))],
                          str(raw.get("shot_type", "")), str(raw.get("pace", "normal"))))
    kinds = {s.room: room_name_for_encoder(s.room) for s in shots}
    films = "; ".join(f"{s.shot_type} of {s.subjects[0].text()}" for s in shots) or "no shot"
    parsed = parse(text)
    mentions = [_as_asked(parsed.mentions[i], parsed.text, c) for c in parsed.clauses for i in c.mentions]
    for m in mentions:
        if m.kind == "absent":
            raise AcdcInputError(f"follow-up: the building has no {m.text}; the plan films {films}")
        if m.negated and m.kind in ("room", "group", "object") and not any(_shot_matches(s, m, kinds) for s in shots):
            raise AcdcInputError(f"follow-up: the plan has no shot of the {m.text} to skip; it films {films}")
    said = parsed.mentions or any(c.pace for c in parsed.clauses) or any(p.search(parsed.text) for _, p in CHANGES)
    if not said:
        raise AcdcInputError(f"follow-up: {quote(text)} changes nothing in the plan, which films {films}; say what "
                             "to skip, add, reorder, or film slower, higher, closer or longer")


def previous_plan_shot_list(path, environment) -> ShotList:
    """The shot list of the plan.json at `path`, with its history."""
    import json
    from pathlib import Path

    try:
        data = json.loads(Path(path).read_text())
    except (OSError, ValueError) as e:
        raise AcdcInputError(f"follow-up: cannot read the earlier plan {path} ({e}); pass --from the output "
                             "folder of an earlier acdc run") from None
    shot_list = load_shot_list(data, environment)
    if not shot_list.history and data.get("prompt"):
        shot_list.history = [{"prompt": data["prompt"]}]
    return shot_list


class FollowUpDirectorModel:
    """The offline director for a follow-up turn: the shot list is the
    earlier plan's, changed as the follow-up says; frames are chosen and
    ordered as the offline director does."""

    def __init__(self, follow_up: str, previous_plan_path: str, meaning=None):
        from acdc_drake.director.director import OfflineDirectorModel

        self.follow_up, self.previous_plan_path = follow_up, previous_plan_path
        self.base = OfflineDirectorModel(meaning)
        self.meaning = meaning
        self.changes: list[str] = []

    def write_shot_list(self, prompt, environment, n=0, max_shots=10) -> ShotList:
        previous = previous_plan_shot_list(self.previous_plan_path, environment)
        result = apply_follow_up(self.follow_up, previous, environment, self.meaning)
        self.changes = result.changes
        return result.shot_list

    def choose_and_order(self, shot_list, candidates, environment):
        return self.base.choose_and_order(shot_list, candidates, environment)


__all__ = ["FollowUpDirectorModel", "FollowUpResult", "Subject", "apply_follow_up", "load_shot_list"]
