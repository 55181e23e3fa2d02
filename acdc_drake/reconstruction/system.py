"""`ReconstructionFrontEnd`: the first system of the ACDC diagram.

It owns the exploration scan and its reconstruction and offers them on
three abstract-valued output ports:

- ``scan``: an `ExplorationScan` (the frames on disk and their fused poses),
- ``traversability_map``: the `TraversabilityMap` built from the scan,
- ``scene``: a `SceneHandle` that makes renderers of the ground-truth scene
  or of the mesh reconstructed from the scan (config.render_source).

Everything is computed once, when the system is built (so bad input fails
at build time with an `AcdcInputError`), and cached on disk by content hash
(see `pipeline.reconstruct`).
"""

from __future__ import annotations

import math
import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform
from pydrake.systems.framework import LeafSystem

from acdc_drake.errors import AcdcInputError
from acdc_drake.reconstruction.config import ReconstructionConfig
from acdc_drake.reconstruction.connectivity import (
    UnreachableRegion,
    unreachable_visited_regions,
    unreachable_warning,
)
from acdc_drake.reconstruction.pipeline import GridSpec, ReconstructionResult, reconstruct, update_stats
from acdc_drake.reconstruction.sequence import ScanSequence
from acdc_drake.scene.camera import CameraIntrinsics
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
) -> tuple[ReconstructionResult, TraversabilityMap]:
    """Simulated scan of `scene` (cached), reconstructed on the grid of the
    scene's ground-truth traversability map; returns (result, ground truth)."""
    from acdc_drake.reconstruction.scan import load_or_simulate_scan
    from acdc_drake.scene.traversability import load_or_compute_traversability

    res = voxel_size_m or config.map.voxel_size_m
    gt = load_or_compute_traversability(scene, res)
    sequence = load_or_simulate_scan(scene, gt, config.scan, config.odometry, intrinsics)
    map_config = config.map
    if map_config.voxel_size_m != res:
        from dataclasses import replace

        config = replace(config, map=replace(map_config, voxel_size_m=res))
    result = reconstruct(
        sequence,
        config,
        grid=GridSpec(origin=[float(v) for v in gt.origin], shape=[int(v) for v in gt.shape]),
        build_mesh=config.render_source == "reconstructed_mesh",
    )
    return result, gt


class ReconstructionFrontEnd(LeafSystem):
    """Scan, traversability map and scene handle as output ports."""

    def __init__(self, result: ReconstructionResult, scene_handle: SceneHandle):
        super().__init__()
        self.result = result
        self.exploration_scan = ExplorationScan(
            sequence=result.sequence,
            X_WC=[RigidTransform(T) for T in result.T_WC],
            registered=result.registered,
        )
        self.scene_handle = scene_handle
        # Places the scan visited that the planner cannot reach (filled by
        # check_connectivity when the planner's margin is known).
        self.unreachable_regions: list[UnreachableRegion] = []
        self.DeclareAbstractOutputPort(
            "scan", lambda: AbstractValue.Make(self.exploration_scan), self._calc_scan,
            # Constant: never invalidated by time or state, so nothing
            # downstream (director, refiner, planner) recomputes while flying.
            prerequisites_of_calc={self.nothing_ticket()},
        )
        self.DeclareAbstractOutputPort(
            "traversability_map", lambda: AbstractValue.Make(result.traversability), self._calc_map,
            prerequisites_of_calc={self.nothing_ticket()},
        )
        self.DeclareAbstractOutputPort(
            "scene", lambda: AbstractValue.Make(self.scene_handle), self._calc_scene,
            prerequisites_of_calc={self.nothing_ticket()},
        )

    # The values never change: each port hands out the cached objects.
    def _calc_scan(self, context, output):
        output.set_value(self.exploration_scan)

    def _calc_map(self, context, output):
        output.set_value(self.result.traversability)

    def _calc_scene(self, context, output):
        output.set_value(self.scene_handle)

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
        result, _ = reconstruct_scene_scan(scene, config, intrinsics)
        frontend = ReconstructionFrontEnd(result, _scene_handle(result, config, scene))
        if safety_margin_m is not None:
            frontend.unreachable_regions = check_connectivity(
                result, planner_graph_clearance(safety_margin_m, result.traversability.resolution),
                room_of=lambda p: getattr(scene.room_at(p), "name", None),
            )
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
            from acdc_drake.reconstruction.cache import atomic_entry

            with atomic_entry(obj_dir) as tmp:
                write_textured_mesh(result.mesh_path, tmp)
    return SceneHandle(render_source=config.render_source, scene=scene, mesh_obj=mesh_obj)
