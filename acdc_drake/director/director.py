"""The director: prompt + environment -> shot list -> ordered, posed initial waypoints.

Paper Sec. III-A: a language model writes waypoint descriptions D_k from
the prompt and the environment description E; retrieval gives each D_k a
candidate set C_k of three frames; a multimodal model picks one frame per
description and orders the waypoints in the flow the user intends.  Here
the descriptions are the shots of a shot list (`shots.py`), each
retrieved among the frames taken in its room, and the order is the
person's when the prompt gives one, otherwise the shortest flyable route
from the entrance.

Two backends behind one interface (`DirectorModel`):
- `OfflineDirectorModel`: rules for closed-class words and the sentence
  encoder against a written knowledge table (`parsing.py`, `grounding.py`);
- `ChatDirectorModel`: any OpenAI-compatible chat API, answering the same
  shot list by JSON schema.
"""

from __future__ import annotations

from dataclasses import dataclass
from itertools import permutations
from typing import Protocol, Sequence

import numpy as np

from acdc_drake.core.errors import AcdcInputError
from acdc_drake.director.environment import EnvironmentDescription
from acdc_drake.director.shots import Shot, ShotList


@dataclass
class Candidate:
    """One frame of a candidate set, with the pose it was taken from."""

    frame_index: int
    similarity: float
    position: np.ndarray  # (3,)
    yaw: float
    image: np.ndarray | None = None


@dataclass
class DirectedWaypoint:
    description: str
    frame_index: int
    position: np.ndarray
    yaw: float
    candidates: list[int]  # frame indices of C_k
    shot: Shot | None = None


@dataclass
class DirectorPlan:
    waypoints: list[DirectedWaypoint]  # in visiting order
    shot_list: ShotList  # shots in the same order, positions set


class DirectorModel(Protocol):
    def write_shot_list(self, prompt: str, environment: EnvironmentDescription, n: int, max_shots: int) -> ShotList:
        ...

    def choose_and_order(
        self, shot_list: ShotList, candidates: Sequence[Sequence[Candidate]], environment: EnvironmentDescription
    ) -> tuple[list[int], list[int]]:
        """(chosen candidate per shot, visiting order of the shots)."""
        ...


def check_prompt_is_understood(prompt: str) -> None:
    """Refuses, before any heavy stage runs, a prompt the offline director
    cannot read at all: empty, no letters, or nothing but unknown words.
    Whether the building has what it names is checked against the scan."""
    from acdc_drake.director.grounding import MEANING_FLOOR, MEANING_TOP, default_meaning_model, is_style_request
    from acdc_drake.director.knowledge import ROOMS
    from acdc_drake.director.parsing import STOPWORDS, parse

    if not isinstance(prompt, str) or not prompt.strip():
        raise AcdcInputError("prompt: is empty; describe the video you want, e.g. 'a tour of the kitchen'")
    parsed = parse(prompt)
    if not parsed.tokens:
        raise AcdcInputError(f"prompt: {prompt.strip()!r} has no words; describe the video you want, "
                             "e.g. 'a tour of the kitchen'")
    if parsed.off_topic:
        raise AcdcInputError(f"prompt: {prompt.strip()!r} asks for something other than a video of this building; "
                             "describe the video you want, e.g. 'a tour of the house' or 'show the kitchen'")
    if parsed.mentions or parsed.strong_tour or parsed.weak_tour:
        return
    words = [w for (_, _, w), u in zip(parsed.tokens, parsed.used) if not u and w not in STOPWORDS]
    if words:
        kinds = [r.name for r in ROOMS]
        if default_meaning_model().room_scores([" ".join(words), parsed.text], kinds, top=MEANING_TOP).max() \
                >= MEANING_FLOOR or is_style_request(parsed, default_meaning_model()):
            return
    raise AcdcInputError(
        f"prompt: {prompt.strip()!r} names no room, object or part of this building and asks for no tour"
        + (f" (words not understood: {', '.join(dict.fromkeys(words))})" if words else "")
        + "; describe the video you want, e.g. 'a tour of the house' or 'show the kitchen'"
    )


class OfflineDirectorModel:
    """Shot list from rules and meaning; per shot the best-matching frame of
    its room that is not where another shot already stands; the person's
    order, or the shortest flyable route from the entrance."""

    def __init__(self, meaning=None):
        self.meaning = meaning

    def write_shot_list(self, prompt, environment, n=0, max_shots=10) -> ShotList:
        from acdc_drake.director.grounding import shot_list_for

        return shot_list_for(prompt, environment, self.meaning, max_shots=max_shots, num_shots=n)

    def choose_and_order(self, shot_list, candidates, environment):
        chosen = choose_distinct(candidates)
        if shot_list.order == "person":
            return chosen, list(range(len(candidates)))
        positions = np.array([cands[i].position for cands, i in zip(candidates, chosen)])
        # A tour that films the entrance starts there.
        first = [k for k, s in enumerate(shot_list.shots)
                 if environment is not None and (r := environment.room(s.room)) is not None and r.kind == "entrance"]
        return chosen, tour_order(positions, environment, first[0] if first else None)


def choose_distinct(candidates: Sequence[Sequence[Candidate]], min_gap_m: float = 0.5) -> list[int]:
    """Best similarity first, but never the same spot twice: two waypoints
    at one place make a dull shot and a degenerate path."""
    chosen: list[int] = []
    taken: list[np.ndarray] = []
    for cands in candidates:
        pick = 0
        for i, c in enumerate(cands):
            if all(np.linalg.norm(np.asarray(c.position) - p) > min_gap_m for p in taken):
                pick = i
                break
        chosen.append(pick)
        taken.append(np.asarray(cands[pick].position))
    return chosen


def tour_order(positions: np.ndarray, environment: EnvironmentDescription | None, first: int | None = None) -> list[int]:
    """Visiting order from the entrance (or the scan's start; or from shot
    `first`) along the shortest flyable route: distances on the
    traversability map when the environment has one, straight lines
    otherwise."""
    n = len(positions)
    if n <= 1:
        return list(range(n))
    if first is not None:
        start = positions[first]
    else:
        start = environment.entrance_position() if environment is not None else positions[0]
    points = np.vstack([np.asarray(start, float)[None, :3], np.asarray(positions, float)[:, :3]])
    D = None
    if environment is not None and environment.flight_map is not None:
        D = environment.flight_map.distances(points, points)
        if not np.all(np.isfinite(D)):
            # A point the map cannot reach keeps its straight-line distance.
            straight = np.linalg.norm(points[:, None, :2] - points[None, :, :2], axis=-1)
            D = np.where(np.isfinite(D), D, straight)
    if D is None:
        D = np.linalg.norm(points[:, None, :2] - points[None, :, :2], axis=-1)
    if first is not None:
        D[0, first + 1] = D[first + 1, 0] = 0.0  # the route leaves from that shot
        for j in range(1, n + 1):
            if j != first + 1:
                D[0, j] = D[j, 0] = D[first + 1, j] + 1e6
    return [k - 1 for k in shortest_open_path(D, start=0)[1:]]


def shortest_open_path(D: np.ndarray, start: int) -> list[int]:
    """Visiting order of all nodes from `start` minimising the summed
    distances `D` (n x n): exact (Held-Karp) up to 10 nodes, nearest
    neighbour improved by 2-opt beyond."""
    n = len(D)
    if n <= 2:
        return [start] + [i for i in range(n) if i != start]
    if n <= 10:
        return _held_karp(D, start)
    order, left = [start], set(range(n)) - {start}
    while left:
        nxt = min(left, key=lambda j: D[order[-1], j])
        order.append(nxt)
        left.remove(nxt)

    def length(o):
        return sum(D[o[i], o[i + 1]] for i in range(len(o) - 1))

    improved = True
    while improved:
        improved = False
        for i in range(1, n - 1):
            for j in range(i + 1, n):
                cand = order[:i] + order[i: j + 1][::-1] + order[j + 1:]
                if length(cand) < length(order) - 1e-9:
                    order, improved = cand, True
    return order


def _held_karp(D: np.ndarray, start: int) -> list[int]:
    others = [i for i in range(len(D)) if i != start]
    m = len(others)
    if m <= 6:
        best = min(permutations(others), key=lambda p: D[start, p[0]] + sum(D[p[i], p[i + 1]] for i in range(m - 1)))
        return [start, *best]
    full = 1 << m
    cost = np.full((full, m), np.inf)
    parent = np.full((full, m), -1, dtype=int)
    for j in range(m):
        cost[1 << j, j] = D[start, others[j]]
    for mask in range(full):
        for j in range(m):
            c = cost[mask, j]
            if not (mask >> j) & 1 or not np.isfinite(c):
                continue
            for k in range(m):
                if (mask >> k) & 1:
                    continue
                nm = mask | (1 << k)
                v = c + D[others[j], others[k]]
                if v < cost[nm, k]:
                    cost[nm, k], parent[nm, k] = v, j
    mask, j = full - 1, int(np.argmin(cost[full - 1]))
    path = []
    while j >= 0:
        path.append(others[j])
        mask, j = mask & ~(1 << j), parent[mask, j]
    return [start, *path[::-1]]


# ---- orchestration -----------------------------------------------------------
def direct(
    prompt: str,
    environment: EnvironmentDescription,
    retrieve,
    model: DirectorModel,
    num_waypoints: int = 0,
    max_waypoints: int = 10,
) -> DirectorPlan:
    """The shot list and its posed waypoints in visiting order.

    `retrieve(texts, frame_sets)` returns, per text, candidate frames
    (best first) among the frames of `frame_sets[k]` (the frames taken in
    the shot's room; None: any frame)."""
    if not isinstance(prompt, str) or not prompt.strip():
        raise AcdcInputError("prompt: is empty; describe the video you want, e.g. 'a tour of the kitchen'")
    shot_list = model.write_shot_list(prompt, environment, num_waypoints, max_waypoints)
    if not shot_list.shots:
        raise AcdcInputError(f"prompt: {prompt!r} gives no shot to film; name a room or an object of this building")
    frame_sets = []
    for s in shot_list.shots:
        room = environment.room(s.room)
        frame_sets.append(list(room.frames) if room is not None and room.frames else None)
    candidates = retrieve([s.description for s in shot_list.shots], frame_sets)
    for s, cands in zip(shot_list.shots, candidates):
        if not cands:
            raise AcdcInputError(f"scan: no frame matches the shot {s.description!r}; rescan the building")
    chosen, order = model.choose_and_order(shot_list, candidates, environment)
    n = len(shot_list.shots)
    if sorted(order) != list(range(n)) or len(chosen) != n:
        raise AcdcInputError("director: the model returned an invalid choice or order of waypoints")
    if shot_list.order == "person" and order != list(range(n)):
        # The person's order is not the model's to change.
        order = list(range(n))
    shots = [shot_list.shots[k] for k in order]
    waypoints = []
    for pos, k in enumerate(order):
        c = candidates[k][chosen[k]]
        shot = shot_list.shots[k]
        shot.position = pos
        waypoints.append(DirectedWaypoint(shot.description, c.frame_index, np.asarray(c.position, float), float(c.yaw),
                                          [x.frame_index for x in candidates[k]], shot))
    shot_list.shots = shots
    return DirectorPlan(waypoints, shot_list)
