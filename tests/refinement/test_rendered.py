"""Refinement on real renders of a small hand-made room (Drake VTK)."""

import numpy as np
import pytest
from pydrake.systems.framework import DiagramBuilder

from acdc_drake.core.camera import CameraIntrinsics
from acdc_drake.core.waypoints import InitialWaypoint
from acdc_drake.refinement.config import RefinementConfig
from acdc_drake.refinement.oracles import DescriptionOracle, ReferenceViewOracle
from acdc_drake.refinement.refiner import RendererViews
from acdc_drake.refinement.spaces import YawPoseSpace
from acdc_drake.refinement.system import PoseRefiner
from acdc_drake.scene.model import Light, Material, Room, SceneModel, SceneObject
from acdc_drake.scene.traversability import compute_traversability


def room() -> SceneModel:
    """5 x 4 m room with a red cabinet and a wooden table."""
    B = "box"
    objs = [
        SceneObject("room/floor_0/s", "floor", "room", B, [5.4, 4.4, 0.1], [0, 0, -0.05], material="floor"),
        SceneObject("room/ceiling_0/s", "ceiling", "room", B, [5.4, 4.4, 0.1], [0, 0, 2.65], material="white"),
        SceneObject("room/wall_0/a", "wall", "room", B, [0.1, 4.4, 2.6], [2.65, 0, 1.3], material="white"),
        SceneObject("room/wall_1/a", "wall", "room", B, [0.1, 4.4, 2.6], [-2.65, 0, 1.3], material="blue"),
        SceneObject("room/wall_2/a", "wall", "room", B, [5.4, 0.1, 2.6], [0, 2.15, 1.3], material="white"),
        SceneObject("room/wall_3/a", "wall", "room", B, [5.4, 0.1, 2.6], [0, -2.15, 1.3], material="white"),
        SceneObject("room/cabinet_0/b", "cabinet", "room", B, [0.4, 1.2, 1.4], [2.35, 0.6, 0.7], material="red"),
        SceneObject("room/table_0/top", "table", "room", B, [1.0, 0.8, 0.05], [0.8, -1.0, 0.75], material="wood"),
    ]
    mats = {
        "floor": Material("floor", (0.55, 0.4, 0.25, 1)),
        "white": Material("white", (0.9, 0.9, 0.88, 1)),
        "blue": Material("blue", (0.2, 0.3, 0.8, 1)),
        "wood": Material("wood", (0.45, 0.3, 0.15, 1)),
        "red": Material("red", (0.85, 0.1, 0.1, 1)),
    }
    return SceneModel("refineroom", "test", 0, [Room("room", "living_room", (-2.6, -2.1), (2.6, 2.1), 2.6)], objs,
                      mats, [Light((0, 0, 2.5), 1.0)])


@pytest.fixture(scope="module")
def setup():
    from acdc_drake.scene.renderer import SceneRenderer

    scene = room()
    tmap = compute_traversability(scene, 0.1)
    renderer = SceneRenderer(scene, CameraIntrinsics(160, 120, 90.0))
    return scene, tmap, RendererViews(renderer, YawPoseSpace())


def test_reference_view_refinement_in_a_diagram(setup):
    pytest.importorskip("efficientnet_lite_pytorch")
    from acdc_drake.refinement.embedding import EfficientNetImageEmbedder

    _, tmap, views = setup
    target = np.array([0.5, 0.5, 1.3, 0.0])  # looking at the red cabinet
    oracle = ReferenceViewOracle(EfficientNetImageEmbedder(num_threads=1), views.render(target).color)
    config = RefinementConfig(iterations=15, progress=False, seed=0)
    builder = DiagramBuilder()
    refiner = builder.AddSystem(PoseRefiner(config, views, oracle, tmap))
    diagram = builder.Build()
    context = diagram.CreateDefaultContext()
    start = InitialWaypoint("the red cabinet", -0.2, 0.9, 1.1, 0.7, name="cabinet")
    refiner.GetInputPort("initial_waypoints").FixValue(refiner.GetMyContextFromRoot(context), [start])
    (out,) = refiner.GetOutputPort("refined_waypoints").Eval(refiner.GetMyContextFromRoot(context))
    before = oracle.similarity(views.render(np.array([start.x, start.y, start.z, start.yaw])))
    after = oracle.similarity(views.render(np.array([out.x, out.y, out.z, out.yaw])))
    assert after > before
    assert out.challenger_wins >= 1
    assert tmap.clearance(np.array([[out.x, out.y, out.z]]))[0] >= config.safety_margin_m


def test_rendered_depth_flags_a_wall_up_close(setup):
    _, _, views = setup

    class FlatEncoder:  # every view equally similar: only composition decides
        def embed_images(self, images):
            return np.ones((len(images), 3)) / np.sqrt(3)

        def embed_texts(self, texts):
            return np.ones((len(texts), 3)) / np.sqrt(3)

    close = views.render(np.array([-2.3, 0.0, 1.3, np.pi]))  # 0.3 m from the blue wall
    open_view = views.render(np.array([-1.5, 0.0, 1.3, 0.0]))  # across the room
    oracle = DescriptionOracle(FlatEncoder())
    assert oracle.terms(close, "room")["near"] > 0.9
    assert oracle.terms(open_view, "room")["near"] < 0.05
    assert oracle.prefer(close, open_view, "room") == 1
