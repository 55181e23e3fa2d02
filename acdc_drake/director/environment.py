"""Environment description E from the exploration scan (paper Sec. III-A).

The paper has a language model summarise the video.  Offline we read the
scan with the image-text encoder instead: every frame is scored against the
vocabulary's room and object phrases, each frame is assigned its best room,
and a room or object counts as seen when enough frames support it.  The
result is both structured (for the offline director) and a text (for a
chat director).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from acdc_drake.director.vocabulary import OBJECT_TERMS, ROOM_TERMS


@dataclass
class SeenRoom:
    name: str
    frames: list[int]  # scan frames assigned to this room, in scan order
    objects: list[str]  # objects most associated with its frames, best first


@dataclass
class EnvironmentDescription:
    rooms: list[SeenRoom]  # in order of first appearance in the scan
    objects: list[str]  # objects seen anywhere, best supported first
    frame_room: list[str]  # best room per frame
    object_frames: dict[str, list[int]] = field(default_factory=dict)

    def room(self, name: str) -> SeenRoom | None:
        return next((r for r in self.rooms if r.name == name), None)

    def room_of_object(self, obj: str) -> str | None:
        frames = self.object_frames.get(obj, [])
        if not frames:
            return None
        names, counts = np.unique([self.frame_room[i] for i in frames], return_counts=True)
        return str(names[int(np.argmax(counts))])

    def text(self) -> str:
        parts = []
        for r in self.rooms:
            objs = f" with {', '.join(r.objects)}" if r.objects else ""
            parts.append(f"a {r.name}{objs} (frames {r.frames[0]}-{r.frames[-1]})")
        return "The exploration video shows " + "; ".join(parts) + "."


def room_prompt(room: str) -> str:
    return f"the {room}"


def object_prompt(obj: str) -> str:
    return f"a {obj}"


def describe_environment(
    frame_embeddings: np.ndarray,
    encoder,
    min_room_frames: int = 3,
    objects_per_frame: int = 3,
    min_object_frames: int = 2,
    objects_per_room: int = 3,
    smooth_frames: int = 15,
    min_room_fraction: float = 0.01,
) -> EnvironmentDescription:
    """Rooms and objects the scan shows, from unit-norm frame embeddings."""
    rooms = list(ROOM_TERMS)
    objects = list(OBJECT_TERMS)
    # A room's score is its best phrase ("the washroom", "the restroom", ...).
    phrases = [(r, a) for r in rooms for a in ROOM_TERMS[r]]
    phrase_sim = frame_embeddings @ encoder.embed_texts([room_prompt(a) for _, a in phrases]).T
    room_sim = np.full((len(frame_embeddings), len(rooms)), -np.inf)
    for j, (r, _) in enumerate(phrases):
        k = rooms.index(r)
        room_sim[:, k] = np.maximum(room_sim[:, k], phrase_sim[:, j])
    # The scan is a walk: smooth over neighbouring frames so that one
    # ambiguous view does not open a room of its own.
    if smooth_frames > 1 and len(room_sim) > smooth_frames:
        kernel = np.ones(smooth_frames) / smooth_frames
        room_sim = np.column_stack([np.convolve(c, kernel, mode="same") for c in room_sim.T])
    obj_sim = frame_embeddings @ encoder.embed_texts([object_prompt(o) for o in objects]).T  # (N, O)
    frame_room = [rooms[i] for i in np.argmax(room_sim, axis=1)]
    min_room_frames = max(min_room_frames, int(min_room_fraction * len(frame_embeddings)))
    # An object is shown by a frame when it is among that frame's best
    # object phrases; z-scoring per phrase removes each phrase's bias.
    z = (obj_sim - obj_sim.mean(axis=0)) / (obj_sim.std(axis=0) + 1e-9)
    top = np.argsort(-z, axis=1)[:, :objects_per_frame]
    object_frames: dict[str, list[int]] = {}
    for frame, row in enumerate(top):
        for j in row:
            if z[frame, j] > 0.5:
                object_frames.setdefault(objects[j], []).append(frame)
    object_frames = {o: f for o, f in object_frames.items() if len(f) >= min_object_frames}
    seen_objects = sorted(object_frames, key=lambda o: -len(object_frames[o]))

    seen_rooms = []
    for name in rooms:
        frames = [i for i, r in enumerate(frame_room) if r == name]
        if len(frames) < min_room_frames:
            continue
        support = {o: sum(1 for i in object_frames[o] if frame_room[i] == name) for o in seen_objects}
        objs = [o for o, c in sorted(support.items(), key=lambda kv: -kv[1]) if c >= min_object_frames][:objects_per_room]
        seen_rooms.append(SeenRoom(name, frames, objs))
    seen_rooms.sort(key=lambda r: r.frames[0])
    return EnvironmentDescription(seen_rooms, seen_objects, frame_room, object_frames)
