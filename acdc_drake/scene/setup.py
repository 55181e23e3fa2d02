"""Build the scene, its traversability map and renderer from a scenario."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from acdc_drake.core.camera import CameraIntrinsics
from acdc_drake.core.errors import AcdcInputError
from acdc_drake.scene import load_scene
from acdc_drake.scene.model import SceneModel, nearest_obstacle
from acdc_drake.scene.traversability import TraversabilityMap, load_or_compute_traversability


@dataclass
class SceneSetup:
    scene: SceneModel
    tmap: TraversabilityMap
    intrinsics: CameraIntrinsics
    _renderer: object = field(default=None, repr=False)

    def renderer(self):
        """One renderer per setup, built on first use (it writes meshes and
        starts VTK, which takes a second)."""
        if self._renderer is None:
            from acdc_drake.scene.renderer import SceneRenderer

            self._renderer = SceneRenderer(self.scene, self.intrinsics)
        return self._renderer


def build_scene(scenario) -> SceneSetup:
    return setup_checked(scenario, {})


def colorize_labels(label: np.ndarray) -> np.ndarray:
    """A distinct colour per instance id, black where nothing."""
    rng = np.random.default_rng(12345)
    n = int(label.max()) + 1 if label.size and label.max() >= 0 else 1
    palette = rng.integers(40, 255, size=(max(n, 1), 3), dtype=np.uint8)
    out = np.zeros(label.shape + (3,), np.uint8)
    valid = label >= 0
    out[valid] = palette[label[valid]]
    return out


def check_pose_in_scene(scene, position, what: str, min_clearance_m: float = 0.1) -> None:
    """Refuse a camera position inside an obstacle or outside every room
    from the scene alone, before the traversability map is computed."""
    p = [float(v) for v in position]
    obj, d = nearest_obstacle(scene, np.asarray(p))
    where = f"({p[0]:.2f}, {p[1]:.2f}, {p[2]:.2f})"
    if obj is not None and (d < 0 or d < min_clearance_m):
        state = "inside" if d < 0 else f"{d:.2f} m from"
        raise AcdcInputError(f"{what} {where} is {state} obstacle {obj.name!r} ({obj.object_class}); "
                             f"choose a position at least {max(min_clearance_m, 0.1):.2f} m from obstacles")
    if scene.room_at(np.asarray(p)) is None:
        raise AcdcInputError(f"{what} {where} is outside every room of scene {scene.name!r}; "
                             f"rooms: {', '.join(r.name for r in scene.rooms)}")


def setup_checked(scenario, poses: dict, min_clearance_m: float = 0.1) -> SceneSetup:
    """The scene setup, after checking each named position against the
    scene (cheap) and before the traversability map (seconds, cold)."""
    scene = load_scene(scenario.scene, scenario.scene_config.seed)
    for what, position in poses.items():
        check_pose_in_scene(scene, position, what, min_clearance_m)
    tmap = load_or_compute_traversability(scene, scenario.scene_config.voxel_size_m)
    r = scenario.render
    return SceneSetup(scene, tmap, CameraIntrinsics(r.width, r.height, r.fov_x_deg))
