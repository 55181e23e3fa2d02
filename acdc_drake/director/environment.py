"""Environment description E from the exploration scan (paper Sec. III-A).

The paper has a language model summarise the video.  Offline we describe
what the scan shows from two sources that must agree:

- *where* the frames were taken: the traversability map's free space is cut
  into places (walls reach the ceiling, doorways have lintels, so just under
  the ceiling every room is its own pocket of free space); every frame
  belongs to the place its fused camera position lies in, so one place is
  one room, never a stretch of the walk;
- *what* they show: the image-text encoder scores every frame against the
  room and object words it was trained on; a place takes the room kind its
  frames agree on, and an object is listed only where enough of the place's
  frames show it clearly (thresholds calibrated on other scene seeds).

The result is structured (for the offline director: rooms with their kind,
frames, objects, area; geodesic distances on the map) and a text (for a
chat director).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from acdc_drake.director.knowledge import OBJECTS, ROOMS, Lexicon, kind_in_setting, usually_in
from acdc_drake.scene.places import places_of_positions, segment_places


@dataclass
class SeenRoom:
    name: str  # instance name: the kind, numbered from the second of a kind ("bathroom 2")
    kind: str  # room kind of the knowledge table
    frames: list[int]  # scan frames taken in it, in scan order
    objects: list[str]  # objects it shows, best supported first
    area_m2: float = 0.0
    center: np.ndarray = field(default_factory=lambda: np.zeros(3))
    object_scores: dict[str, float] = field(default_factory=dict)
    # How much more than others of its kind it looks like a named variant
    # ("master" bedroom), from the encoder.
    variant_scores: dict[str, float] = field(default_factory=dict)


@dataclass
class EnvironmentDescription:
    rooms: list[SeenRoom]  # in order of first appearance in the scan
    frame_room: list[str]  # room instance per scan frame ("" where none)
    start_position: np.ndarray = field(default_factory=lambda: np.zeros(3))  # first frame's position
    flight_map: "FlightMap | None" = None
    # Weaker evidence for every object the encoder knows: (mean similarity
    # of its best frames over the whole scan, rooms holding them, most
    # first).  Enough to find an object a person names, not to list it.
    object_evidence: dict[str, tuple[float, list[str]]] = field(default_factory=dict)
    # The map's places (segment_places: (nx, ny) labels on the map's x-y
    # grid) and the room each place became, so that a point can be told
    # which room it is in from the scan alone.
    place_labels: np.ndarray | None = None
    place_rooms: dict[int, str] = field(default_factory=dict)
    grid_origin: np.ndarray | None = None
    grid_resolution: float = 0.0

    def on_place_grid(self, grid: np.ndarray, points, outside=0) -> np.ndarray:
        """The value of `grid` (laid out as `place_labels`) at each point's
        x-y cell, `outside` for points off the map."""
        p = np.atleast_2d(np.asarray(points, float))
        idx = np.floor((p[:, :2] - self.grid_origin[:2]) / self.grid_resolution).astype(int)
        ok = np.all((idx >= 0) & (idx < np.array(grid.shape)), axis=1)
        out = np.full(len(p), outside, dtype=grid.dtype)
        out[ok] = grid[idx[ok, 0], idx[ok, 1]]
        return out

    def rooms_at(self, points) -> list[str]:
        """The room (instance name) each point is in, "" where the map puts
        it in none (or there is no map)."""
        if self.place_labels is None:
            return [""] * len(np.atleast_2d(points))
        return [self.place_rooms.get(int(lab), "") for lab in self.on_place_grid(self.place_labels, points)]

    @property
    def objects(self) -> list[str]:
        out: list[str] = []
        for r in self.rooms:
            out += [o for o in r.objects if o not in out]
        return out

    @property
    def object_frames(self) -> dict[str, list[int]]:
        out: dict[str, list[int]] = {}
        for r in self.rooms:
            for o in r.objects:
                out.setdefault(o, []).extend(r.frames)
        return out

    def room(self, name: str) -> SeenRoom | None:
        return next((r for r in self.rooms if r.name == name), None)

    def room_of_object(self, obj: str) -> str | None:
        best = max((r for r in self.rooms if obj in r.objects), key=lambda r: r.object_scores.get(obj, 0.0), default=None)
        return best.name if best else None

    def object_support(self, room: str, obj: str) -> float:
        r = self.room(room)
        return r.object_scores.get(obj, 0.0) if r else 0.0

    def distance(self, a: SeenRoom, b: SeenRoom) -> float:
        """Flyable distance between two rooms' centres (straight line if
        there is no map)."""
        if self.flight_map is not None:
            d = self.flight_map.distances(np.array([a.center]), np.array([b.center]))[0, 0]
            if np.isfinite(d):
                return float(d)
        return float(np.linalg.norm(a.center[:2] - b.center[:2]))

    def entrance_position(self) -> np.ndarray:
        """Where a tour starts: the entrance, or the scan's start."""
        ent = next((r for r in self.rooms if r.kind == "entrance"), None)
        if ent is not None and ent.frames:
            return ent.center
        return self.start_position

    def text(self) -> str:
        if not self.rooms:
            return "The exploration video shows no room the director recognises."
        parts = []
        for r in self.rooms:
            objs = f" with {', '.join(r.objects)}" if r.objects else ""
            parts.append(f"the {r.name}{objs} (about {r.area_m2:.0f} m2, {len(r.frames)} frames)")
        return "The exploration video shows " + "; ".join(parts) + "."


# ---- flyable distances -------------------------------------------------------------
class FlightMap:
    """Shortest flyable distances on a horizontal slice of the
    traversability map (cells free over the flight heights, with
    clearance), by Dijkstra on the 8-connected cell graph."""

    def __init__(self, tmap, z_lo: float = 0.9, z_hi: float = 1.7, clearance_m: float = 0.2):
        from scipy import ndimage, sparse

        res = tmap.resolution
        k0 = max(int(np.floor((z_lo - tmap.origin[2]) / res)), 0)
        k1 = min(int(np.ceil((z_hi - tmap.origin[2]) / res)), tmap.shape[2])
        column_free = np.all(tmap.free[:, :, k0:k1], axis=2)
        clear = ndimage.distance_transform_edt(column_free) * res
        free = clear >= clearance_m
        # The largest connected part is where one can fly.
        lab, n = ndimage.label(free, structure=np.ones((3, 3)))
        if n > 1:
            sizes = ndimage.sum(free, lab, range(1, n + 1))
            free = lab == (1 + int(np.argmax(sizes)))
        self.tmap, self.free, self.res = tmap, free, res
        idx = -np.ones(free.shape, dtype=np.int64)
        cells = np.argwhere(free)
        idx[free] = np.arange(len(cells))
        rows, cols, w = [], [], []
        for dx, dy in ((1, 0), (0, 1), (1, 1), (1, -1)):
            a = cells
            b = cells + np.array([dx, dy])
            ok = (b[:, 0] >= 0) & (b[:, 0] < free.shape[0]) & (b[:, 1] >= 0) & (b[:, 1] < free.shape[1])
            a, b = a[ok], b[ok]
            ok = free[b[:, 0], b[:, 1]]
            a, b = a[ok], b[ok]
            rows.append(idx[a[:, 0], a[:, 1]])
            cols.append(idx[b[:, 0], b[:, 1]])
            w.append(np.full(len(a), res * np.hypot(dx, dy)))
        self.graph = sparse.csr_matrix((np.concatenate(w), (np.concatenate(rows), np.concatenate(cols))),
                                       shape=(len(cells), len(cells)))
        self.cells, self.index = cells, idx

    def node_of(self, points: np.ndarray) -> np.ndarray:
        """Nearest free cell of each point (x, y)."""
        p = np.asarray(points, float)[:, :2]
        centres = self.tmap.origin[:2] + (self.cells + 0.5) * self.res
        out = []
        for q in p:
            out.append(int(np.argmin(np.sum((centres - q) ** 2, axis=1))))
        return np.array(out)

    def distances(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        """(len(a), len(b)) flyable distances (m); inf where unreachable."""
        from scipy.sparse.csgraph import dijkstra

        na, nb = self.node_of(a), self.node_of(b)
        d = dijkstra(self.graph, directed=False, indices=na)
        return d[:, nb]


# ---- what the frames show -------------------------------------------------------
@dataclass
class DescriptionConfig:
    """Thresholds of the scan description (calibrated on scene seeds the
    evaluation does not use)."""

    # A place is a room when at least this many frames were taken in it.
    min_room_frames: int = 12
    # A place smaller than this (m2) is not a room of its own.
    min_room_area_m2: float = 1.5
    # Objects are found the way retrieval finds them (text to frames, the
    # direction the encoder is good at): an object's `object_top_k` best
    # frames; it is in the room where most of them were taken (and in a
    # second room holding `object_second_share` of them), when their mean
    # cosine similarity reaches `object_min_similarity`.  Frames looking
    # through a doorway see the next room's things: the majority rule keeps
    # them in their own room.
    object_top_k: int = 20
    object_min_share: float = 0.3
    object_second_share: float = 0.4
    object_min_similarity: float = 0.45
    # An object a person names is found when its best frames over the whole
    # scan reach this mean similarity (objects absent from a building stay
    # below it).
    named_object_min_similarity: float = 0.36
    # Most objects listed per room.
    objects_per_room: int = 6


def room_phrases() -> list[tuple[str, str]]:
    return [(r.name, f"{t}") for r in ROOMS for p in r.encoder_phrases
            for t in (f"the {p}", f"a view of the {p}", f"inside the {p}")]


def object_phrases() -> list[tuple[str, str]]:
    return [(o.name, t) for o in OBJECTS for p in o.encoder_phrases for t in (f"a {p}", f"the {p}")]


def frame_scores(frame_embeddings: np.ndarray, encoder) -> tuple[np.ndarray, list[str], np.ndarray, list[str]]:
    """Per-frame room-kind scores, z-scored over the scan (which removes each
    phrase's bias: some words match every frame a little), (N, K), with the
    kinds; per-frame object similarities (N, O) with the object names."""

    def pooled(pairs):
        names = list(dict.fromkeys(n for n, _ in pairs))
        sims = frame_embeddings @ encoder.embed_texts([t for _, t in pairs]).T
        z = (sims - sims.mean(axis=0)) / (sims.std(axis=0) + 1e-9)
        out = np.full((len(frame_embeddings), len(names)), -np.inf, dtype=np.float32)
        for j, (n, _) in enumerate(pairs):
            k = names.index(n)
            out[:, k] = np.maximum(out[:, k], z[:, j])
        return out, names

    rooms, kinds = pooled(room_phrases())
    pairs = object_phrases()
    names = list(dict.fromkeys(n for n, _ in pairs))
    sims = frame_embeddings @ encoder.embed_texts([t for _, t in pairs]).T
    objects = np.full((len(frame_embeddings), len(names)), -1.0, dtype=np.float32)
    for j, (n, _) in enumerate(pairs):
        k = names.index(n)
        objects[:, k] = np.maximum(objects[:, k], sims[:, j])
    return rooms, kinds, objects, names


def describe_scan(
    frame_embeddings: np.ndarray,
    encoder,
    positions: np.ndarray,
    tmap,
    config: DescriptionConfig | None = None,
) -> EnvironmentDescription:
    """Rooms and objects the scan shows, from unit-norm frame embeddings and
    the fused camera positions on the traversability map."""
    config = config or DescriptionConfig()
    positions = np.asarray(positions, float)
    labels = segment_places(tmap, min_area_m2=config.min_room_area_m2)
    place = places_of_positions(labels, tmap, positions)
    room_z, kinds, obj_sim, obj_names = frame_scores(frame_embeddings, encoder)
    found = object_places(obj_sim, obj_names, place, config)
    rooms: list[SeenRoom] = []
    master = _variant_scores(frame_embeddings, encoder, "bedroom", "master bedroom")
    for lab in np.unique(place[place > 0]):
        frames = np.flatnonzero(place == lab)
        area = float((labels == lab).sum() * tmap.resolution ** 2)
        if len(frames) < config.min_room_frames or area < config.min_room_area_m2:
            continue
        kind = kinds[int(np.argmax(room_z[frames].mean(axis=0)))]
        # An object is listed where such things usually are: frames looking
        # through a doorway see the next room's furniture.
        scores = {o: v for o, v in found.get(int(lab), {}).items() if usually_in(o, kind)}
        objs = sorted(scores, key=lambda o: -scores[o])[: config.objects_per_room]
        cells = np.argwhere(labels == lab)
        centre_xy = tmap.origin[:2] + (cells.mean(axis=0) + 0.5) * tmap.resolution
        centre = np.array([centre_xy[0], centre_xy[1], float(np.median(positions[frames, 2]))])
        variants = {"master": float(master[frames].mean())} if kind == "bedroom" else {}
        rooms.append(SeenRoom("", kind, frames.tolist(), objs, area, centre, {o: scores[o] for o in objs}, variants))
    # A room read as a kind of the other setting (a "dining room" among a
    # bar and a commercial kitchen) takes that setting's kind.
    read = [r.kind for r in rooms]
    for k, r in enumerate(rooms):
        r.kind = kind_in_setting(r.kind, read[:k] + read[k + 1:])
    env = _finish(rooms, len(positions), positions, FlightMap(tmap))
    name_of = {}
    for r in env.rooms:
        for i in r.frames[:1]:
            name_of[int(place[i])] = r.name
    env.place_labels, env.place_rooms = labels, dict(name_of)
    env.grid_origin, env.grid_resolution = np.asarray(tmap.origin, float), float(tmap.resolution)
    k = min(config.object_top_k, len(obj_sim))
    for j, o in enumerate(obj_names):
        top = np.argsort(-obj_sim[:, j])[:k]
        sim = float(obj_sim[top, j].mean())
        if sim < config.named_object_min_similarity:
            continue
        ids, counts = np.unique(place[top], return_counts=True)
        where = [name_of[int(i)] for i in ids[np.argsort(-counts)] if int(i) in name_of]
        if where:
            env.object_evidence[o] = (sim, where)
    return env


def _variant_scores(frame_embeddings, encoder, plain: str, variant: str) -> np.ndarray:
    """Per frame: how much more it matches "the <variant>" than "the <plain>"."""
    t = encoder.embed_texts([f"the {variant}", f"the {plain}"])
    s = frame_embeddings @ t.T
    return s[:, 0] - s[:, 1]


def object_places(obj_sim: np.ndarray, names: list[str], place: np.ndarray, config: DescriptionConfig) -> dict:
    """{place: {object: mean similarity of its best frames there}}."""
    out: dict[int, dict[str, float]] = {}
    k = min(config.object_top_k, len(obj_sim))
    for j, o in enumerate(names):
        top = np.argsort(-obj_sim[:, j])[:k]
        labs = place[top]
        valid = labs > 0
        if not valid.any():
            continue
        ids, counts = np.unique(labs[valid], return_counts=True)
        share = counts / k
        order = np.argsort(-share)
        for rank, n in enumerate(order):
            if share[n] < (config.object_min_share if rank == 0 else config.object_second_share) or rank > 1:
                break
            sim = float(obj_sim[top[labs == ids[n]], j].mean())
            if sim >= config.object_min_similarity:
                out.setdefault(int(ids[n]), {})[o] = sim
    return out


def _finish(rooms: list[SeenRoom], n_frames: int, positions: np.ndarray, flight_map) -> EnvironmentDescription:
    rooms.sort(key=lambda r: r.frames[0] if r.frames else 10 ** 9)
    counts: dict[str, int] = {}
    for r in rooms:
        counts[r.kind] = counts.get(r.kind, 0) + 1
        r.name = r.kind if counts[r.kind] == 1 else f"{r.kind} {counts[r.kind]}"
    frame_room = [""] * n_frames
    for r in rooms:
        for i in r.frames:
            frame_room[i] = r.name
    start = positions[0] if len(positions) else np.zeros(3)
    return EnvironmentDescription(rooms, frame_room, np.asarray(start, float), flight_map)


def describe_frames_without_map(frame_embeddings: np.ndarray, encoder, positions: np.ndarray,
                                config: DescriptionConfig | None = None, smooth_frames: int = 15) -> EnvironmentDescription:
    """Without a traversability map: each frame takes the room kind it shows
    (smoothed along the walk), one room per kind seen in enough frames."""
    config = config or DescriptionConfig()
    room_z, kinds, obj_sim, obj_names = frame_scores(frame_embeddings, encoder)
    if len(room_z) > smooth_frames > 1:
        kernel = np.ones(smooth_frames) / smooth_frames
        room_z = np.column_stack([np.convolve(c, kernel, mode="same") for c in room_z.T])
    best = np.argmax(room_z, axis=1) + 1
    found = object_places(obj_sim, obj_names, best, config)
    rooms = []
    for k in np.unique(best):
        frames = np.flatnonzero(best == k)
        if len(frames) < config.min_room_frames:
            continue
        scores = {o: v for o, v in found.get(int(k), {}).items() if usually_in(o, kinds[k - 1])}
        objs = sorted(scores, key=lambda o: -scores[o])[: config.objects_per_room]
        centre = np.median(np.asarray(positions, float)[frames], axis=0)
        rooms.append(SeenRoom("", kinds[k - 1], frames.tolist(), objs, 0.0, centre, {o: scores[o] for o in objs}))
    return _finish(rooms, len(positions), np.asarray(positions, float), None)


# ---- the ground truth, for evaluation ---------------------------------------------
def kind_of_room_type(room_type: str) -> str | None:
    phrases = Lexicon.build().phrases
    hit = phrases.get(room_type.replace("_", " "))
    return hit[1] if hit and hit[0] == "room" else None


def kind_of_object_class(object_class: str) -> str | None:
    from acdc_drake.perception.captions import words

    w = words(object_class)
    for o in OBJECTS:
        if w == o.name or w in o.names or w in o.encoder_phrases:
            return o.name
    return None


def ground_truth_environment(scene, positions: np.ndarray, tmap=None) -> EnvironmentDescription:
    """The environment the labels describe: every room of the scene with the
    frames taken in it and every object class it holds.  For evaluation
    (telling grounding errors from perception errors), never the pipeline."""
    positions = np.asarray(positions, float)
    rooms = []
    for room in scene.rooms:
        frames = [i for i, p in enumerate(positions) if room.contains(p)]
        kind = kind_of_room_type(room.room_type)
        if kind is None or not frames:
            continue
        objs = []
        for o in scene.objects:
            if o.room == room.name:
                k = kind_of_object_class(o.object_class)
                if k and k not in objs:
                    objs.append(k)
        area = (room.xy_max[0] - room.xy_min[0]) * (room.xy_max[1] - room.xy_min[1])
        centre = np.array([room.center[0], room.center[1], 1.4])
        variants = {"master": 1.0} if room.room_type == "master_bedroom" else {}
        rooms.append(SeenRoom("", kind, frames, objs, float(area), centre, {o: 1.0 for o in objs}, variants))
    return _finish(rooms, len(positions), positions, FlightMap(tmap) if tmap is not None else None)
