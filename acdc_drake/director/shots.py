"""The director's output: a shot list.

Each shot films one subject (a room, or an object in a room, as the scan
shows them) with a named shot type at a pace, holds it for a while, and has
a place in the order, which is either the person's or the director's
(free).  The plan also carries what the person excluded and one warning per
word it could not use.  The same structure is what the chat backend must
answer, by `SHOT_LIST_SCHEMA`, and both are checked by `validate_shot_list`.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, field

SHOT_TYPES = ("establishing", "close", "orbit", "reveal", "dolly_in", "pan", "rise", "top_down")
PACES = ("slow", "normal", "quick")
ORDER_SOURCES = ("person", "free")
# Seconds a shot holds its view at each pace: long enough to read the view
# at a slow pace, a beat at a quick one.
HOLD_S = {"slow": 3.0, "normal": 1.5, "quick": 0.5}


@dataclass
class Subject:
    room: str  # the room instance of the environment ("bathroom 2")
    object: str = ""  # an object in it, or "" for the room itself

    @property
    def kind(self) -> str:
        return "object" if self.object else "room"

    def text(self) -> str:
        return f"the {self.object} in the {self.room}" if self.object else f"the {self.room}"


@dataclass
class Shot:
    subjects: list[Subject]
    shot_type: str = "establishing"
    pace: str = "normal"
    hold_s: float = HOLD_S["normal"]
    position: int = 0  # place in the visiting order, from 0
    order: str = "free"  # "person": the prompt gave the order; "free": the director chose it
    description: str = ""  # what the view shows, in words the image-text encoder knows
    # A follow-up's change of the camera from the refined pose: up (+) or
    # down, and towards (+) or away from what it looks at, in metres.
    raise_m: float = 0.0
    approach_m: float = 0.0

    @property
    def room(self) -> str:
        return self.subjects[0].room


@dataclass
class ShotList:
    shots: list[Shot]
    excluded: list[str] = field(default_factory=list)  # rooms/objects the person ruled out
    warnings: list[str] = field(default_factory=list)
    order: str = "free"
    # The turns that made this list: {"prompt": ...} first, then one
    # {"follow_up": ..., "changes": [...]} per follow-up.
    history: list[dict] = field(default_factory=list)

    def to_json(self) -> dict:
        return asdict(self)

    def summary(self) -> list[str]:
        return [f"{s.position + 1}. {s.shot_type} of {' and '.join(x.text() for x in s.subjects)}, {s.pace}, "
                f"hold {s.hold_s:g} s ({s.order} order)" for s in self.shots]


def describe(shot_type: str, subject: Subject, room_objects: list[str], vibe: str = "") -> str:
    """A waypoint description the image-text encoder can match: its words
    are the room and object names it was trained on."""
    style = f", {vibe}" if vibe else ""
    if subject.object:
        frame = "a close view of" if shot_type in ("close", "dolly_in", "orbit", "top_down") else "a view of"
        return f"{frame} the {subject.object} in the {room_name_for_encoder(subject.room)}{style}"
    shown = f" with the {' and the '.join(room_objects[:2])}" if room_objects else ""
    return f"a wide view of the {room_name_for_encoder(subject.room)}{shown}{style}"


def room_name_for_encoder(instance: str) -> str:
    """"bathroom 2" -> "bathroom": the encoder knows kinds, not instances."""
    head, _, tail = instance.rpartition(" ")
    return head if tail.isdigit() else instance


SHOT_LIST_SCHEMA: dict = {
    "type": "object",
    "properties": {
        "shots": {
            "type": "array",
            "minItems": 1,
            "items": {
                "type": "object",
                "properties": {
                    "subjects": {
                        "type": "array",
                        "minItems": 1,
                        "items": {
                            "type": "object",
                            "properties": {"room": {"type": "string"}, "object": {"type": "string"}},
                            "required": ["room"],
                        },
                    },
                    "shot_type": {"enum": list(SHOT_TYPES)},
                    "pace": {"enum": list(PACES)},
                    "hold_s": {"type": "number", "minimum": 0, "maximum": 30},
                },
                "required": ["subjects", "shot_type", "pace"],
            },
        },
        "order": {"enum": list(ORDER_SOURCES)},
        "excluded": {"type": "array", "items": {"type": "string"}},
        "warnings": {"type": "array", "items": {"type": "string"}},
        "error": {"type": "string"},
    },
}


def validate_shot_list(data, rooms: dict[str, list[str]]) -> ShotList:
    """A `ShotList` from JSON-like data, checked against the schema and the
    building (`rooms`: room instance -> objects the scan shows in it).
    Raises ValueError naming the first problem."""
    if not isinstance(data, dict):
        raise ValueError("the shot list must be a JSON object")
    shots_data = data.get("shots")
    if not isinstance(shots_data, list) or not shots_data:
        raise ValueError('"shots" must be a non-empty list')
    order = data.get("order", "free")
    if order not in ORDER_SOURCES:
        raise ValueError(f'"order" must be one of {ORDER_SOURCES}, got {order!r}')
    shots: list[Shot] = []
    for k, s in enumerate(shots_data):
        if not isinstance(s, dict):
            raise ValueError(f"shot {k} must be an object")
        subs = s.get("subjects")
        if not isinstance(subs, list) or not subs:
            raise ValueError(f'shot {k}: "subjects" must be a non-empty list')
        subjects = []
        for sub in subs:
            if not isinstance(sub, dict) or not isinstance(sub.get("room"), str):
                raise ValueError(f'shot {k}: each subject needs a "room" string')
            room, obj = sub["room"].strip(), str(sub.get("object") or "").strip()
            if room not in rooms:
                raise ValueError(f"shot {k}: room {room!r} is not in the building (it has {', '.join(rooms)})")
            if obj and obj not in rooms[room]:
                raise ValueError(f"shot {k}: the scan shows no {obj!r} in the {room}")
            subjects.append(Subject(room, obj))
        shot_type = s.get("shot_type")
        if shot_type not in SHOT_TYPES:
            raise ValueError(f"shot {k}: shot_type {shot_type!r} is not one of {', '.join(SHOT_TYPES)}")
        pace = s.get("pace")
        if pace not in PACES:
            raise ValueError(f"shot {k}: pace {pace!r} is not one of {', '.join(PACES)}")
        hold = s.get("hold_s", HOLD_S[pace])
        if isinstance(hold, bool) or not isinstance(hold, (int, float)) or not 0 <= hold <= 30:
            raise ValueError(f"shot {k}: hold_s {hold!r} must be a number of seconds in [0, 30]")
        shots.append(Shot(subjects, shot_type, pace, float(hold), k, order))
    excluded = data.get("excluded", [])
    warnings = data.get("warnings", [])
    for name, value in (("excluded", excluded), ("warnings", warnings)):
        if not isinstance(value, list) or not all(isinstance(v, str) for v in value):
            raise ValueError(f'"{name}" must be a list of strings')
    return ShotList(shots, list(excluded), list(warnings), order)
