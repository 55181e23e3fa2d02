"""The director as a Drake system: exploration scan in, ordered initial
waypoints (with descriptions) out."""

from __future__ import annotations

import sys

from pydrake.common.value import AbstractValue
from pydrake.systems.framework import LeafSystem

from acdc_drake.director.config import DirectorConfig
from acdc_drake.director.director import Candidate, direct, make_director_model
from acdc_drake.director.environment import describe_environment
from acdc_drake.refinement.system import InitialWaypoint
from acdc_drake.scene.camera import pose_from_transform


def direct_scan(prompt: str, scan, encoder, config: DirectorConfig, top_k: int = 3, log=None):
    """(initial waypoints, environment description, directed waypoints) for
    an `ExplorationScan` (frames + fused poses)."""
    from acdc_drake.perception.retrieval import FrameRetriever

    log = log or (lambda m: print(f"[director] {m}", file=sys.stderr, flush=True))
    frames = [scan.frame(i) for i in range(scan.num_frames)]
    # Every frame has a fused pose (the pose graph covers frames SfM did not
    # register), so every frame can be described and chosen.
    usable = list(range(scan.num_frames))
    log(f"embedding {len(frames)} scan frames")
    retriever = FrameRetriever(encoder, frames, scan.X_WC)
    environment = describe_environment(retriever.frame_embeddings[usable], encoder, config.min_room_frames)
    # describe_environment indexed the usable frames; map back to scan indices.
    for room in environment.rooms:
        room.frames = [usable[i] for i in room.frames]
    environment.object_frames = {o: [usable[i] for i in f] for o, f in environment.object_frames.items()}
    full_room = [""] * scan.num_frames
    for j, i in enumerate(usable):
        full_room[i] = environment.frame_room[j]
    environment.frame_room = full_room
    log(environment.text())
    model = make_director_model(config)

    def retrieve(texts):
        out = []
        for cs in retriever.retrieve(texts, k=top_k):
            cands = cs.frames
            out.append([
                Candidate(f.index, f.similarity, f.X_WC.translation().copy(), pose_from_transform(f.X_WC)[3],
                          frames[f.index] if config.backend == "chat" else None)
                for f in cands
            ])
        return out

    directed = direct(prompt, environment, retrieve, model, config.num_waypoints, config.max_waypoints)
    initial = [
        InitialWaypoint(d.description, float(d.position[0]), float(d.position[1]), float(d.position[2]), d.yaw,
                        name=f"wp{k}_frame{d.frame_index}")
        for k, d in enumerate(directed)
    ]
    for w in initial:
        log(f"{w.name}: {w.description}")
    return initial, environment, directed


class DirectorSystem(LeafSystem):
    """Input `scan` (ExplorationScan); output `initial_waypoints`
    (list[InitialWaypoint]), computed once per scan."""

    def __init__(self, prompt: str, encoder, config: DirectorConfig | None = None, top_k: int = 3):
        super().__init__()
        self.prompt, self.encoder, self.config, self.top_k = prompt, encoder, config or DirectorConfig(), top_k
        self.environment = None
        self.directed = None
        self.runs = 0  # how often direction really ran (once per scan)
        self._scan = self.DeclareAbstractInputPort("scan", AbstractValue.Make(object()))
        self.DeclareAbstractOutputPort(
            "initial_waypoints",
            lambda: AbstractValue.Make([InitialWaypoint("", 0, 0, 0, 0)]),
            self._calc,
            prerequisites_of_calc={self.input_port_ticket(self._scan.get_index())},
        )

    def _calc(self, context, output):
        scan = self._scan.Eval(context)
        self.runs += 1
        initial, self.environment, self.directed = direct_scan(self.prompt, scan, self.encoder, self.config, self.top_k)
        output.set_value(initial)
