"""The director as a Drake system: exploration scan in, ordered initial
waypoints (with descriptions) out."""

from __future__ import annotations

import sys

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.systems.framework import LeafSystem

from acdc_drake.core.camera import pose_from_transform
from acdc_drake.core.errors import AcdcInputError
from acdc_drake.core.waypoints import InitialWaypoint
from acdc_drake.director.config import DirectorConfig
from acdc_drake.director.director import Candidate, DirectorModel, OfflineDirectorModel, direct


def make_director_model(config: DirectorConfig) -> DirectorModel:
    if config.follow_up:
        from acdc_drake.director.follow_up import FollowUpDirectorModel

        if not config.follow_up_plan:
            raise AcdcInputError("director.follow_up needs director.follow_up_plan, the plan.json of the earlier run")
        return FollowUpDirectorModel(config.follow_up, config.follow_up_plan)
    if config.backend == "offline":
        return OfflineDirectorModel()
    if config.backend == "chat":
        from acdc_drake.director.chat import ChatDirectorModel

        return ChatDirectorModel.from_config(config)
    raise AcdcInputError(f"director.backend: unknown backend {config.backend!r}; choose 'offline' or 'chat'")


def direct_scan(prompt: str, scan, encoder, config: DirectorConfig, top_k: int = 3, log=None, tmap=None):
    """(initial waypoints, environment description, directed waypoints) for
    an `ExplorationScan` (frames + fused poses) and its traversability map;
    each directed waypoint carries its shot."""
    initial, environment, plan = direct_scan_plan(prompt, scan, encoder, config, top_k, log, tmap)
    return initial, environment, plan.waypoints


def direct_scan_plan(prompt: str, scan, encoder, config: DirectorConfig, top_k: int = 3, log=None, tmap=None):
    """(initial waypoints, environment description, `DirectorPlan`)."""
    import numpy as np

    from acdc_drake.perception.retrieval import FrameRetriever, LazyFrames, scan_embedding_key

    log = log or (lambda m: print(f"[director] {m}", file=sys.stderr, flush=True))
    # Decoded only where needed: to embed them (when not cached) or to show
    # them to a chat model.
    frames = LazyFrames(scan.frame, scan.num_frames)
    sequence = getattr(scan, "sequence", None)
    key = scan_embedding_key(sequence) if hasattr(sequence, "content_hash") else None
    log(f"embedding {len(frames)} scan frames")
    retriever = FrameRetriever(encoder, frames, scan.X_WC, key=key)
    positions = np.array([X.translation() for X in scan.X_WC])
    environment = describe_scan_environment(retriever.frame_embeddings, encoder, positions, tmap)
    log(environment.text())
    model = make_director_model(config)

    def retrieve(texts, frame_sets):
        sims = retriever.similarities(texts)
        out = []
        for row, allowed in zip(sims, frame_sets):
            idx = np.arange(len(row)) if allowed is None else np.asarray(allowed, dtype=int)
            best = idx[np.argsort(-row[idx], kind="stable")[:top_k]]
            out.append([
                Candidate(int(i), float(row[i]), scan.X_WC[i].translation().copy(), pose_from_transform(scan.X_WC[i])[3],
                          frames[i] if config.backend == "chat" else None)
                for i in best
            ])
        return out

    plan = direct(prompt, environment, retrieve, model, config.num_waypoints, config.max_waypoints)
    for w in plan.shot_list.warnings:
        log(f"warning: {w}")
    for line in plan.shot_list.summary():
        log(line)
    return initial_waypoints(plan), environment, plan


def initial_waypoints(plan) -> list[InitialWaypoint]:
    """The refinement's input, in visiting order; the name carries the shot
    type for the stages that do not read the shot list yet."""
    return [
        InitialWaypoint(d.description, float(d.position[0]), float(d.position[1]), float(d.position[2]), d.yaw,
                        name=f"wp{k}_{d.shot.shot_type if d.shot else 'view'}_frame{d.frame_index}",
                        shot_type=d.shot.shot_type if d.shot else "")
        for k, d in enumerate(plan.waypoints)
    ]


def excluded_places(environment, excluded, positions, spacing_m: float = 0.3) -> np.ndarray:
    """Points inside the rooms a shot list excludes, from the scan alone:
    where the scan camera stood in them (one per `spacing_m` cell) and
    the same points 1 m lower, near what stands on the floor.  (N, 3); empty
    when nothing is excluded or no excluded room was seen."""
    wanted = set(excluded or [])
    if environment is None or not wanted:
        return np.zeros((0, 3))
    positions = np.asarray(positions, float)
    frames = [i for r in environment.rooms if r.name in wanted or r.kind in wanted for i in r.frames]
    if not frames:
        return np.zeros((0, 3))
    pts = positions[np.asarray(frames, int)]
    _, first = np.unique(np.floor(pts / spacing_m).astype(int), axis=0, return_index=True)
    pts = pts[np.sort(first)]
    return np.vstack([pts, pts - np.array([0.0, 0.0, 1.0])])


class ExcludedRooms:
    """Where the camera is inside a room the person excluded, or within
    `margin_m` of it (in its doorway, still seeing it), from the scan alone:
    the reconstructed map's places and the rooms the scan saw in them.  The
    footage leaves those frames out when the flight must cross such a room."""

    def __init__(self, environment, excluded, margin_m: float = 0.5):
        from scipy import ndimage

        wanted = set(excluded or [])
        self.environment = environment
        self.rooms = sorted(r.name for r in environment.rooms if r.name in wanted or r.kind in wanted)
        self.mask = None
        if self.rooms and environment.place_labels is not None:
            places = [p for p, room in environment.place_rooms.items() if room in self.rooms]
            mask = np.isin(environment.place_labels, places)
            reach = int(np.ceil(margin_m / environment.grid_resolution))
            self.mask = ndimage.binary_dilation(mask, iterations=reach) if reach > 0 else mask

    def inside(self, points) -> np.ndarray:
        """bool per point: in (or within the margin of) an excluded room."""
        if self.mask is None:
            return np.zeros(len(np.atleast_2d(points)), bool)
        return self.environment.on_place_grid(self.mask, points, outside=False)


def describe_scan_environment(frame_embeddings, encoder, positions, tmap):
    """The scan's environment description; without a map, frames are grouped
    by the room kind they show (no geodesic distances)."""
    from acdc_drake.director.environment import describe_frames_without_map, describe_scan

    if tmap is None:
        return describe_frames_without_map(frame_embeddings, encoder, positions)
    return describe_scan(frame_embeddings, encoder, positions, tmap)


class DirectorSystem(LeafSystem):
    """Input `scan` (ExplorationScan) and optional `traversability_map`;
    outputs `initial_waypoints` (list[InitialWaypoint]), `shots` (the
    director's shot per waypoint, in the same order), `shot_list`
    (ShotList) and `environment` (its description, text), all from one
    direction per scan (a cache entry on the inputs)."""

    def __init__(self, prompt: str, encoder, config: DirectorConfig | None = None, top_k: int = 3):
        super().__init__()
        from pydrake.systems.framework import ValueProducer

        self.prompt, self.encoder, self.config, self.top_k = prompt, encoder, config or DirectorConfig(), top_k
        self._scan = self.DeclareAbstractInputPort("scan", AbstractValue.Make(object()))
        # The traversability map places the frames in rooms and measures
        # flyable distances; optional (without it rooms come from the frames alone).
        self._map = self.DeclareAbstractInputPort("traversability_map", AbstractValue.Make(object()))
        self._direction = self.DeclareCacheEntry(
            "direction", ValueProducer(allocate=lambda: AbstractValue.Make(None), calc=self._calc_direction),
            {self._scan.ticket(), self._map.ticket()})
        ticket = {self._direction.ticket()}
        self.DeclareAbstractOutputPort(
            "initial_waypoints", lambda: AbstractValue.Make([InitialWaypoint("", 0, 0, 0, 0)]),
            lambda c, o: o.set_value(self._direction.Eval(c)[0]), prerequisites_of_calc=ticket)
        self.DeclareAbstractOutputPort(
            "shots", lambda: AbstractValue.Make([]),
            lambda c, o: o.set_value([getattr(d, "shot", None) for d in self._direction.Eval(c)[2].waypoints]),
            prerequisites_of_calc=ticket)
        self.DeclareAbstractOutputPort(
            "shot_list", lambda: AbstractValue.Make(object()),
            lambda c, o: o.set_value(self._direction.Eval(c)[2].shot_list), prerequisites_of_calc=ticket)
        # Points inside the excluded rooms: the planner turns the camera away.
        self.DeclareAbstractOutputPort(
            "keep_out_of_view", lambda: AbstractValue.Make(np.zeros((0, 3))), self._calc_keep_out,
            prerequisites_of_calc=ticket)
        # Where the footage cuts: inside an excluded room (None: nowhere).
        self.DeclareAbstractOutputPort(
            "excluded_rooms", lambda: AbstractValue.Make(object()), self._calc_excluded_rooms,
            prerequisites_of_calc=ticket)
        self.DeclareAbstractOutputPort(
            "environment", lambda: AbstractValue.Make(""),
            lambda c, o: o.set_value(self._direction.Eval(c)[1].text() if self._direction.Eval(c)[1] else ""),
            prerequisites_of_calc=ticket)

    def _calc_keep_out(self, context, output):
        _, environment, plan = self._direction.Eval(context)
        positions = np.array([X.translation() for X in self._scan.Eval(context).X_WC])
        output.set_value(excluded_places(environment, getattr(plan.shot_list, "excluded", []), positions))

    def _calc_excluded_rooms(self, context, output):
        _, environment, plan = self._direction.Eval(context)
        excluded = getattr(plan.shot_list, "excluded", [])
        output.set_value(ExcludedRooms(environment, excluded, self.config.cut_margin_m)
                         if environment is not None and excluded else None)

    def _calc_direction(self, context, value):
        scan = self._scan.Eval(context)
        tmap = self._map.Eval(context) if self._map.HasValue(context) else None
        if tmap is not None and not hasattr(tmap, "occupied"):
            tmap = None
        value.set_value(direct_scan_plan(self.prompt, scan, self.encoder, self.config, self.top_k, tmap=tmap))
