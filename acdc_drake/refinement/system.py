"""`PoseRefiner`: the refinement stage as a Drake LeafSystem.

Input port `initial_waypoints` carries the ordered waypoints chosen by the
retrieval stage (an abstract `list[InitialWaypoint]`); output port
`refined_waypoints` carries the same waypoints after preference-based
refinement (`list[RefinedWaypoint]`).  The output is cached by Drake and
recomputed only when the input changes; each waypoint shows a progress bar
on stderr.
"""

from __future__ import annotations

import contextlib
import dataclasses
import hashlib
import json
import os
import re
import sys
import uuid
from pathlib import Path

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.systems.framework import LeafSystem

from acdc_drake.core.camera import pose_from_transform
from acdc_drake.core.errors import AcdcInputError
from acdc_drake.core.outputs import entry_lock
from acdc_drake.core.waypoints import InitialWaypoint, RefinedWaypoint
from acdc_drake.refinement.config import RefinementConfig
from acdc_drake.refinement.grounding import subject_bearing
from acdc_drake.refinement.refiner import RefinementResult, make_space, refine_pose, validate_config
from acdc_drake.refinement.spaces import SixDofPoseSpace, YawPoseSpace


def waypoint_to_row(wp: InitialWaypoint, six_dof: bool) -> np.ndarray:
    if six_dof:
        return SixDofPoseSpace.from_xyz_ypr(wp.x, wp.y, wp.z, wp.yaw, wp.pitch, wp.roll)
    return YawPoseSpace.from_xyz_yaw(wp.x, wp.y, wp.z, wp.yaw)


def row_to_waypoint(row: np.ndarray, source: InitialWaypoint, six_dof: bool, result: RefinementResult) -> RefinedWaypoint:
    if six_dof:
        x, y, z, yaw, pitch, roll = pose_from_transform(SixDofPoseSpace.to_transform(row))
    else:
        (x, y, z, yaw), pitch, roll = row, 0.0, 0.0  # the 4-DoF pose is level
    return RefinedWaypoint(
        description=source.description, x=float(x), y=float(y), z=float(z), yaw=float(yaw),
        pitch=float(pitch), roll=float(roll), name=source.name, shot_type=source.shot_type, initial=source,
        comparisons=len(result.trace.duels),
        challenger_wins=int(sum(d.challenger_won for d in result.trace.duels)),
        renders=result.renders,
        incumbents=[r.tolist() for r in result.trace.incumbents],
        stop_reason=result.trace.stop_reason,
        wall_s=result.wall_s,
    )


_NAMED_SHOT = re.compile(r"^wp\d+_(?P<shot>[a-z_]+?)_frame\d+$")


def shot_type_of(wp: InitialWaypoint) -> str:
    """The waypoint's shot type: its field, else the one the director puts
    in its name ("wp3_close_frame120"; "view" means none), else ""."""
    if wp.shot_type:
        return wp.shot_type
    m = _NAMED_SHOT.match(wp.name or "")
    return "" if m is None or m["shot"] == "view" else m["shot"]


def waypoint_key(wp: InitialWaypoint) -> dict:
    """What a waypoint's refinement depends on, besides the views, the
    oracle and the config."""
    return {"description": wp.description, "pose": [round(float(v), 6) for v in (wp.x, wp.y, wp.z, wp.yaw, wp.pitch,
                                                                                 wp.roll)],
            "shot_type": shot_type_of(wp),
            "alternatives": [[round(float(v), 6) for v in a[:4]] for a in (wp.alternatives or [])]}


def waypoint_seed(wp: InitialWaypoint) -> int:
    """The waypoint's own random stream: the same shot refines alike
    wherever it stands in the tour (a follow-up that skips one shot leaves
    the others' refinements as they were)."""
    digest = hashlib.sha256(json.dumps(waypoint_key(wp), sort_keys=True).encode()).hexdigest()
    return int(digest[:12], 16)


def _refine_one(wp: InitialWaypoint, views, oracle, config: RefinementConfig, tmap, label: str) -> RefinedWaypoint:
    row = waypoint_to_row(wp, config.six_dof)
    rng = np.random.default_rng([config.seed, waypoint_seed(wp)])
    alternatives = [waypoint_to_row(InitialWaypoint(wp.description, *a[:4]), config.six_dof)
                    for a in (wp.alternatives or [])]
    result = refine_pose(row, wp.description, views, oracle, config, tmap, rng, label=label,
                         alternatives=alternatives, shot_type=shot_type_of(wp))
    refined = row_to_waypoint(result.refined, wp, config.six_dof, result)
    encoder = getattr(getattr(oracle, "base", oracle), "encoder", None)
    if shot_type_of(wp) in config.ground_subject_shot_types and encoder is not None:
        # A judge without an image encoder (a hosted VLM) leaves the
        # subject at the view's centre.
        view = result.final_view if result.final_view is not None else views.render(result.refined)
        refined.subject_bearing = subject_bearing(view.color, wp.description, encoder)
    return refined


def refine_waypoints(
    waypoints: list[InitialWaypoint], views, oracle, config: RefinementConfig, tmap=None, cache: "RefinementCache | None" = None
) -> list[RefinedWaypoint]:
    """Refine every waypoint in order (pure function behind the system);
    with a cache, a waypoint refined before under the same views, oracle
    and config is read back instead."""
    validate_config(config)
    out = []
    for k, wp in enumerate(waypoints):
        if not isinstance(wp, InitialWaypoint):
            raise AcdcInputError(f"waypoint {k} is a {type(wp).__name__}, expected an InitialWaypoint")
        label = wp.name or f"waypoint {k + 1}/{len(waypoints)}"
        with cache.lock(wp, config) if cache is not None else contextlib.nullcontext():
            cached = cache.get(wp, config) if cache is not None else None
            if cached is not None:
                out.append(cached)
                if config.progress:
                    print(f"[refinement] {label}: refined before, read from the cache", file=sys.stderr)
                continue
            out.append(_refine_one(wp, views, oracle, config, tmap, label))
            if cache is not None:
                cache.put(wp, config, out[-1])
        if config.progress:
            print(f"[refinement] {label}: {out[-1].challenger_wins}/{out[-1].comparisons} challengers kept, stopped: "
                  f"{out[-1].stop_reason}, {out[-1].wall_s:.1f} s", file=sys.stderr)
    return out


class RefinementCache:
    """Refined waypoints on disk, one JSON file per waypoint, keyed by the
    waypoint, the config and `identity` (what the views render and what
    the oracle judges with).  Written to a temporary name and renamed, so
    a reader never sees half an entry."""

    def __init__(self, identity: str, folder: Path | None = None):
        from acdc_drake.core.paths import cache_dir

        self.identity = identity
        self.folder = Path(folder) if folder is not None else cache_dir() / "refinement"

    def path(self, wp: InitialWaypoint, config: RefinementConfig) -> Path:
        settings = {k: v for k, v in dataclasses.asdict(config).items() if k != "progress"}
        key = json.dumps({"identity": self.identity, "config": settings, "waypoint": waypoint_key(wp)},
                         sort_keys=True, default=str)
        return self.folder / f"{hashlib.sha256(key.encode()).hexdigest()[:24]}.json"

    def get(self, wp: InitialWaypoint, config: RefinementConfig) -> RefinedWaypoint | None:
        path = self.path(wp, config)
        try:
            data = json.loads(path.read_text())
        except (OSError, ValueError):
            return None
        try:
            initial = data.pop("initial")
            refined = RefinedWaypoint(**data, initial=InitialWaypoint(**initial) if initial else None)
        except TypeError:  # an entry of another version of the fields
            return None
        # The cached record names the waypoint as it was then.
        refined.name, refined.description = wp.name, wp.description
        if refined.initial is not None:
            refined.initial.name = wp.name
        return refined

    def lock(self, wp: InitialWaypoint, config: RefinementConfig):
        """Held while the entry is looked up and, if absent, computed: a
        second process refining the same waypoint waits and reads it."""
        return entry_lock(self.path(wp, config))

    def put(self, wp: InitialWaypoint, config: RefinementConfig, refined: RefinedWaypoint) -> None:
        path = self.path(wp, config)
        path.parent.mkdir(parents=True, exist_ok=True)
        tmp = path.with_name(f".tmp_{path.name}_{os.getpid()}_{uuid.uuid4().hex[:8]}")
        try:
            tmp.write_text(json.dumps(dataclasses.asdict(refined), default=float))
            os.replace(tmp, path)
        finally:
            tmp.unlink(missing_ok=True)


def refinement_identity(handle, oracle, views) -> str | None:
    """What a refinement's result depends on besides the waypoint and the
    config: the rendered scene (its content hash, or the mesh file), the
    view size and the oracle's judge.  None where it cannot be named (no
    cache then)."""
    judge = getattr(oracle, "base", oracle)  # a noise wrapper judges with its base
    encoder = getattr(judge, "encoder", None)
    if encoder is not None and hasattr(encoder, "identity"):
        who = f"encoder:{encoder.identity()}"
    elif getattr(judge, "model", None):
        who = f"vlm:{judge.model}"
    else:
        return None
    scene = getattr(handle, "scene", None)
    if getattr(handle, "render_source", "") == "reconstructed_mesh" and getattr(handle, "mesh_obj", None):
        mesh = Path(handle.mesh_obj)
        what = f"mesh:{mesh}:{mesh.stat().st_mtime_ns if mesh.exists() else 0}"
    elif scene is not None and hasattr(scene, "content_hash"):
        what = f"scene:{scene.name}:{scene.content_hash()}"
    else:
        return None
    size = getattr(getattr(views, "renderer", None), "intrinsics", None)
    size = f"{size.width}x{size.height}:{size.fov_x_deg}" if size is not None else ""
    rules = getattr(judge, "SCORE_RULES", "")
    return f"{what}|{who}|{size}|{type(judge).__name__}{':' + rules if rules else ''}"


class PoseRefiner(LeafSystem):
    """Preference-based BO of each initial waypoint (paper Sec. III-B).

    `views` renders a pose row (e.g. `RendererViews` around one
    `SceneRenderer`), `oracle` judges two views against a description,
    `tmap` (a `TraversabilityMap`, optional) rejects unsafe candidates.

    With `make_views` instead of `views` (a function of a `SceneHandle`
    returning the views), the views come from input port `scene` and the
    map from input port `traversability_map`, both read when refining."""

    def __init__(self, config: RefinementConfig, views, oracle, tmap=None, make_views=None):
        super().__init__()
        from pydrake.systems.framework import ValueProducer

        validate_config(config)
        self.config, self.views, self.oracle, self.tmap = config, views, oracle, tmap
        self.space = make_space(config)
        self._in = self.DeclareAbstractInputPort("initial_waypoints", AbstractValue.Make([InitialWaypoint("", 0, 0, 0, 0)]))
        prerequisites = {self.input_port_ticket(self._in.get_index())}
        self._make_views = make_views
        if make_views is not None:
            self._scene = self.DeclareAbstractInputPort("scene", AbstractValue.Make(object()))
            self._map = self.DeclareAbstractInputPort("traversability_map", AbstractValue.Make(object()))
            # One renderer per Context, made when first needed.
            self._views = self.DeclareCacheEntry(
                "views", ValueProducer(allocate=lambda: AbstractValue.Make(None),
                                       calc=lambda c, v: v.set_value(make_views(self._scene.Eval(c)))),
                {self._scene.ticket()})
            prerequisites |= {self._views.ticket(), self._map.ticket()}
        self.DeclareAbstractOutputPort(
            "refined_waypoints",
            lambda: AbstractValue.Make([RefinedWaypoint("", 0, 0, 0, 0)]),
            self._calc_refined,
            prerequisites_of_calc=prerequisites,
        )

    def views_in(self, context):
        """The views the refiner renders in `context` (the root Context)."""
        if self._make_views is None:
            return self.views
        context = self.GetMyContextFromRoot(context)
        return self._views.Eval(context)

    def _calc_refined(self, context, output) -> None:
        waypoints = list(self._in.Eval(context))
        cache = None
        if self._make_views is None:
            views, tmap = self.views, self.tmap
        else:
            views, tmap = self._views.Eval(context), self._map.Eval(context)
            if self.config.cache:
                identity = refinement_identity(self._scene.Eval(context), self.oracle, views)
                cache = RefinementCache(identity) if identity else None
        output.set_value(refine_waypoints(waypoints, views, self.oracle, self.config, tmap, cache))
