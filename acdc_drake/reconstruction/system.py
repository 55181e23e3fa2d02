"""`ReconstructionFrontEnd`: the first system of the ACDC diagram.

It owns the exploration scan and its reconstruction and offers them on
abstract-valued output ports:

- ``scan``: an `ExplorationScan` (the frames on disk and their fused poses),
- ``traversability_map``: the `TraversabilityMap` built from the scan,
- ``scene``: a `SceneHandle` that makes renderers of the ground-truth scene
  or of the mesh reconstructed from the scan (config.render_source),
- ``unreachable_visited_rooms``: the places the scan visited that the
  planner cannot reach on the map (list of dicts).

`ReconstructionFrontEnd.for_scene` scans and reconstructs the building on
its input port ``scene`` (a `SceneModel`) in its output calculation, cached
on that input, so a diagram holding it builds at once and computes on the
first evaluation.  `ReconstructionFrontEnd(result, scene_handle)` offers a
reconstruction already made.  Both are cached on disk by content hash (see
`pipeline.reconstruct`).
"""

from __future__ import annotations

import math
import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform
from pydrake.systems.framework import LeafSystem, ValueProducer

from acdc_drake.core.errors import AcdcInputError
from acdc_drake.reconstruction.config import ReconstructionConfig
from acdc_drake.reconstruction.connectivity import (
    UnreachableRegion,
    unreachable_visited_regions,
    unreachable_warning,
)
from acdc_drake.core.camera import CameraIntrinsics
from acdc_drake.reconstruction.pipeline import GridSpec, ReconstructionResult, reconstruct, update_stats
from acdc_drake.reconstruction.sequence import ScanSequence
from acdc_drake.scene.model import SceneModel
from acdc_drake.scene.traversability import TraversabilityMap

RENDER_SOURCES = ("ground_truth", "reconstructed_mesh")


@dataclass
class ExplorationScan:
    """The exploration video and the poses the pipeline uses for it."""

    sequence: ScanSequence
    X_WC: list[RigidTransform]  # fused (metric) camera poses, one per frame
    registered: np.ndarray  # bool per frame: SfM registered it

    @property
    def num_frames(self) -> int:
        return self.sequence.num_frames

    def frame(self, i: int) -> np.ndarray:
        """(H, W, 3) uint8 RGB of frame i."""
        return self.sequence.read_color(i)

    def frame_path(self, i: int) -> Path:
        return self.sequence.image_path(i)


@dataclass
class SceneHandle:
    """What to render views from: the ground-truth scene or the mesh
    reconstructed from the scan."""

    render_source: str
    scene: SceneModel | None = None
    mesh_obj: Path | None = None

    def make_renderer(self, intrinsics: CameraIntrinsics | None = None):
        """A renderer with `render_color(X_WC)` and `render_depth(X_WC)`."""
        if self.render_source == "reconstructed_mesh":
            from acdc_drake.reconstruction.mesh_renderer import MeshRenderer

            return MeshRenderer(self.mesh_obj, intrinsics)
        if self.scene is None:
            raise AcdcInputError(
                "reconstruction.render_source 'ground_truth' needs a simulated scene; "
                "a real image sequence has none: use 'reconstructed_mesh'"
            )
        from acdc_drake.scene.renderer import SceneRenderer

        return SceneRenderer(self.scene, intrinsics)


def check_render_source(config: ReconstructionConfig) -> None:
    if config.render_source not in RENDER_SOURCES:
        raise AcdcInputError(
            f"reconstruction.render_source {config.render_source!r} is unknown: use one of {', '.join(RENDER_SOURCES)}"
        )


def reconstruct_scene_scan(
    scene: SceneModel,
    config: ReconstructionConfig,
    intrinsics: CameraIntrinsics | None = None,
    voxel_size_m: float | None = None,
    before_sfm=None,
) -> tuple[ReconstructionResult, TraversabilityMap]:
    """Simulated scan of `scene` (cached), reconstructed on the grid of the
    scene's ground-truth traversability map; returns (result, ground truth).
    `before_sfm(sequence)` as `reconstruct` calls it."""
    from acdc_drake.reconstruction.scan import load_or_simulate_scan
    from acdc_drake.scene.traversability import load_or_compute_traversability

    res = voxel_size_m or config.map.voxel_size_m
    gt = load_or_compute_traversability(scene, res)
    sequence = load_or_simulate_scan(scene, gt, config.scan, config.odometry, intrinsics,
                                     processes=config.render_processes)
    map_config = config.map
    if map_config.voxel_size_m != res:
        from dataclasses import replace

        config = replace(config, map=replace(map_config, voxel_size_m=res))
    result = reconstruct(
        sequence,
        config,
        grid=GridSpec(origin=[float(v) for v in gt.origin], shape=[int(v) for v in gt.shape]),
        build_mesh=config.render_source == "reconstructed_mesh",
        before_sfm=before_sfm,
    )
    return result, gt


@dataclass
class FrontEndOutputs:
    """What the front end offers on its ports."""

    result: ReconstructionResult
    exploration_scan: ExplorationScan
    scene_handle: SceneHandle
    unreachable_regions: list


def front_end_outputs(result: ReconstructionResult, scene_handle: SceneHandle,
                      unreachable_regions: list | None = None) -> FrontEndOutputs:
    scan = ExplorationScan(sequence=result.sequence, X_WC=[RigidTransform(T) for T in result.T_WC],
                           registered=result.registered)
    return FrontEndOutputs(result, scan, scene_handle, list(unreachable_regions or []))


def reconstruct_front_end(scene: SceneModel, config: ReconstructionConfig, intrinsics: CameraIntrinsics | None = None,
                          safety_margin_m: float | None = None, before_sfm=None) -> FrontEndOutputs:
    """The front end's outputs for a simulated scene: its scan rendered and
    reconstructed (both cached); with the planner's `safety_margin_m`, the
    places the scan visited that the planner cannot reach
    (`check_connectivity`).  `before_sfm(sequence)` as `reconstruct` calls it."""
    result, _ = reconstruct_scene_scan(scene, config, intrinsics, before_sfm=before_sfm)
    unreachable = []
    if safety_margin_m is not None:
        unreachable = check_connectivity(
            result, planner_graph_clearance(safety_margin_m, result.traversability.resolution),
            room_of=lambda p: getattr(scene.room_at(p), "name", None))
    return front_end_outputs(result, _scene_handle(result, config, scene), unreachable)


class ReconstructionFrontEnd(LeafSystem):
    """Scan, traversability map, scene handle and the unreachable visited
    rooms as output ports."""

    def __init__(self, result: ReconstructionResult | None, scene_handle: SceneHandle | None = None,
                 compute=None):
        """With `result` (and its `scene_handle`): offers that reconstruction.
        With `compute` (see `for_scene`): input port `scene`, and
        compute(scene) -> FrontEndOutputs runs on the first evaluation."""
        super().__init__()
        self._compute = compute
        if compute is None:
            outputs = front_end_outputs(result, scene_handle)
            self.result, self.exploration_scan, self.scene_handle = result, outputs.exploration_scan, scene_handle
            # Places the scan visited that the planner cannot reach (filled by
            # check_connectivity when the planner's margin is known).
            self.unreachable_regions: list[UnreachableRegion] = []
            prerequisites = {self.nothing_ticket()}
        else:
            self._scene = self.DeclareAbstractInputPort("scene", AbstractValue.Make(object()))
            prerequisites = {self._scene.ticket()}
        # Never invalidated by time or state, so nothing downstream
        # (director, refiner, planner) recomputes while flying.
        self._outputs = self.DeclareCacheEntry(
            "reconstruction", ValueProducer(allocate=lambda: AbstractValue.Make(None), calc=self._calc_outputs),
            prerequisites)
        ticket = {self._outputs.ticket()}
        for name, get in (("scan", lambda o: o.exploration_scan), ("traversability_map", lambda o: o.result.traversability),
                          ("scene", lambda o: o.scene_handle),
                          ("unreachable_visited_rooms", lambda o: [r.as_dict() for r in o.unreachable_regions])):
            self.DeclareAbstractOutputPort(name, lambda: AbstractValue.Make(object()), self._output(get),
                                           prerequisites_of_calc=ticket)

    def _calc_outputs(self, context, value):
        if self._compute is None:
            value.set_value(FrontEndOutputs(self.result, self.exploration_scan, self.scene_handle,
                                            self.unreachable_regions))
        else:
            value.set_value(self._compute(self._scene.Eval(context)))

    def _output(self, get):
        def calc(context, output):
            output.set_value(get(self._outputs.Eval(context)))
        return calc

    def outputs(self, context) -> FrontEndOutputs:
        """Everything the front end computed in `context` (the root Context)."""
        context = self.GetMyContextFromRoot(context)
        return self._outputs.Eval(context)

    @staticmethod
    def for_scene(config: ReconstructionConfig, intrinsics: CameraIntrinsics | None = None,
                  safety_margin_m: float | None = None, before_sfm=None) -> "ReconstructionFrontEnd":
        """Front end of the simulated building on input port `scene`: its
        scan is rendered and reconstructed (both cached on disk) when an
        output is first evaluated.  With the planner's `safety_margin_m`,
        the places the scan visited that the planner cannot reach are
        reported.  `before_sfm(sequence)` is called when SfM is about to
        run on the scan."""
        check_render_source(config)

        def compute(scene: SceneModel) -> FrontEndOutputs:
            return reconstruct_front_end(scene, config, intrinsics, safety_margin_m, before_sfm)

        return ReconstructionFrontEnd(None, compute=compute)

    @staticmethod
    def from_scene(
        scene: SceneModel,
        config: ReconstructionConfig,
        intrinsics: CameraIntrinsics | None = None,
        safety_margin_m: float | None = None,
    ) -> "ReconstructionFrontEnd":
        """Front end of a simulated scene: its scan is rendered and
        reconstructed (both cached).  With the planner's `safety_margin_m`,
        the places the scan visited that the planner cannot reach are
        reported (`check_connectivity`)."""
        check_render_source(config)
        outputs = reconstruct_front_end(scene, config, intrinsics, safety_margin_m)
        frontend = ReconstructionFrontEnd(outputs.result, outputs.scene_handle)
        frontend.unreachable_regions = outputs.unreachable_regions
        return frontend

    @staticmethod
    def from_sequence(sequence: ScanSequence, config: ReconstructionConfig) -> "ReconstructionFrontEnd":
        """Front end of a real image sequence (no ground-truth scene: views
        come from the reconstructed mesh)."""
        check_render_source(config)
        if config.render_source != "reconstructed_mesh":
            raise AcdcInputError(
                "a real image sequence has no ground-truth scene to render: set "
                "reconstruction.render_source to 'reconstructed_mesh'"
            )
        result = reconstruct(sequence, config, build_mesh=True)
        return ReconstructionFrontEnd(result, _scene_handle(result, config, None))


def planner_graph_clearance(safety_margin_m: float, resolution: float) -> float:
    """The clearance the planner's A* graph keeps from occupied voxel
    centres: the safety margin plus a whole voxel diagonal (planning/tour.py)."""
    return safety_margin_m + math.sqrt(3.0) * resolution


def check_connectivity(result: ReconstructionResult, clearance_m: float, room_of=None) -> list[UnreachableRegion]:
    """The places the scan walked into that the fused map cuts off from the
    scan's start at `clearance_m`; warns naming them and records them in
    the reconstruction's stats (and its cached stats.json)."""
    regions = unreachable_visited_regions(
        result.traversability, result.T_WC[:, :3, 3], clearance_m, result.sequence.rate_hz, room_of=room_of
    )
    update_stats(result, connectivity={
        "clearance_m": round(float(clearance_m), 4),
        "unreachable_visited_rooms": list(dict.fromkeys(r.name for r in regions)),
        "unreachable_visited_regions": [r.as_dict() for r in regions],
    })
    if regions:
        print(f"[reconstruction] warning: {unreachable_warning(regions, clearance_m)}", file=sys.stderr, flush=True)
    return regions


def _scene_handle(result: ReconstructionResult, config: ReconstructionConfig, scene) -> SceneHandle:
    mesh_obj = None
    if config.render_source == "reconstructed_mesh":
        from acdc_drake.reconstruction.mesh_renderer import write_textured_mesh

        if result.mesh_path is None:
            raise AcdcInputError("the reconstruction has no mesh: rebuild it with render_source 'reconstructed_mesh'")
        obj_dir = result.mesh_path.parent / "textured"
        mesh_obj = obj_dir / "mesh.obj"
        if not mesh_obj.exists():
            from acdc_drake.reconstruction.cache import computed_entry

            computed_entry(obj_dir, lambda tmp: write_textured_mesh(result.mesh_path, tmp))
    return SceneHandle(render_source=config.render_source, scene=scene, mesh_obj=mesh_obj)
