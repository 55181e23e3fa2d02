"""Build the scene, its traversability map and renderer from a scenario."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from acdc_drake.scene import load_scene
from acdc_drake.scene.camera import CameraIntrinsics
from acdc_drake.scene.model import SceneModel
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
    scene = load_scene(scenario.scene, scenario.scene_config.seed)
    tmap = load_or_compute_traversability(scene, scenario.scene_config.voxel_size_m)
    r = scenario.render
    return SceneSetup(scene, tmap, CameraIntrinsics(r.width, r.height, r.fov_x_deg))


def colorize_labels(label: np.ndarray) -> np.ndarray:
    """A distinct colour per instance id, black where nothing."""
    rng = np.random.default_rng(12345)
    n = int(label.max()) + 1 if label.size and label.max() >= 0 else 1
    palette = rng.integers(40, 255, size=(max(n, 1), 3), dtype=np.uint8)
    out = np.zeros(label.shape + (3,), np.uint8)
    valid = label >= 0
    out[valid] = palette[label[valid]]
    return out
