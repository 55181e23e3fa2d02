"""PoseRefiner as a Drake system: ports, refinement of every waypoint, caching."""

import numpy as np
import pytest
from pydrake.systems.framework import DiagramBuilder

from acdc_drake.core.errors import AcdcInputError
from acdc_drake.core.waypoints import InitialWaypoint, RefinedWaypoint
from acdc_drake.refinement.config import RefinementConfig
from acdc_drake.refinement.oracles import View
from acdc_drake.refinement.system import PoseRefiner

GOALS = {"the fireplace": np.array([2.8, 1.2, 1.4, 0.5]), "the window": np.array([1.0, 3.0, 1.1, 2.5])}


class PoseViews:
    def __init__(self):
        self.renders = 0

    def render(self, pose):
        self.renders += 1
        return View(np.zeros((4, 4, 3), np.uint8), None, np.array(pose, dtype=float))


class GoalOracle:
    """Prefers the view whose pose is nearer the described goal."""

    def score(self, view, description):
        g = GOALS[description]
        p = view.pose
        return -np.sum((p[:3] - g[:3]) ** 2) + 0.5 * np.cos(p[3] - g[3])

    def prefer(self, a, b, description):
        return int(self.score(b, description) > self.score(a, description))


def build(box_map, **cfg):
    config = RefinementConfig(iterations=30, progress=False)
    for k, v in cfg.items():
        setattr(config, k, v)
    views = PoseViews()
    builder = DiagramBuilder()
    refiner = builder.AddSystem(PoseRefiner(config, views, GoalOracle(), box_map))
    builder.ExportInput(refiner.GetInputPort("initial_waypoints"), "initial_waypoints")
    builder.ExportOutput(refiner.GetOutputPort("refined_waypoints"), "refined_waypoints")
    diagram = builder.Build()
    return diagram, diagram.CreateDefaultContext(), views


def test_refines_every_waypoint_in_order(box_map):
    diagram, context, views = build(box_map)
    wps = [
        InitialWaypoint("the fireplace", 2.9, 0.6, 1.0, -1.0, name="fireplace"),
        InitialWaypoint("the window", 0.7, 3.3, 1.4, 1.5, name="window"),
    ]
    diagram.get_input_port(0).FixValue(context, wps)
    out = diagram.get_output_port(0).Eval(context)
    assert [w.name for w in out] == ["fireplace", "window"]
    assert all(isinstance(w, RefinedWaypoint) and w.comparisons == 30 for w in out)
    oracle = GoalOracle()
    for wp, before in zip(out, wps):
        score = lambda w: oracle.score(View(None, None, np.array([w.x, w.y, w.z, w.yaw])), w.description)
        assert score(wp) > score(before)
        assert wp.initial == before and wp.pitch == 0.0 and wp.roll == 0.0
        assert box_map.clearance(np.array([[wp.x, wp.y, wp.z]]))[0] >= 0.25
    renders = views.renders
    diagram.get_output_port(0).Eval(context)  # cached: no new renders
    assert views.renders == renders


def test_waypoint_in_collision_is_reported(box_map):
    diagram, context, _ = build(box_map)
    diagram.get_input_port(0).FixValue(context, [InitialWaypoint("the window", 2.0, 2.0, 1.0, 0.0, name="window")])
    with pytest.raises(AcdcInputError, match="window initial pose .* in collision"):
        diagram.get_output_port(0).Eval(context)


def test_shot_type_from_the_field_or_the_directors_name():
    from acdc_drake.core.waypoints import InitialWaypoint
    from acdc_drake.refinement.system import shot_type_of

    assert shot_type_of(InitialWaypoint("d", 0, 0, 1, 0, name="wp3_close_frame120")) == "close"
    assert shot_type_of(InitialWaypoint("d", 0, 0, 1, 0, name="wp0_top_down_frame7")) == "top_down"
    assert shot_type_of(InitialWaypoint("d", 0, 0, 1, 0, name="wp1_view_frame7")) == ""
    assert shot_type_of(InitialWaypoint("d", 0, 0, 1, 0, name="kitchen")) == ""
    assert shot_type_of(InitialWaypoint("d", 0, 0, 1, 0, name="wp3_close_frame1", shot_type="establishing")) == "establishing"


def test_a_waypoint_refines_alike_wherever_it_stands_and_is_read_back_from_the_cache(box_map, tmp_path):
    from acdc_drake.refinement.system import RefinementCache, refine_waypoints

    config = RefinementConfig(iterations=12, progress=False)
    fire = InitialWaypoint("the fireplace", 2.9, 0.6, 1.0, -1.0, name="wp1_establishing_frame3")
    window = InitialWaypoint("the window", 0.7, 3.3, 1.4, 1.5, name="wp0_establishing_frame9")
    views = PoseViews()
    alone = refine_waypoints([fire], views, GoalOracle(), config, box_map)[0]
    second = refine_waypoints([window, fire], views, GoalOracle(), config, box_map)[1]
    assert (alone.x, alone.y, alone.z, alone.yaw) == (second.x, second.y, second.z, second.yaw)

    cache = RefinementCache("test views|test oracle", tmp_path)
    first = refine_waypoints([window, fire], views, GoalOracle(), config, box_map, cache)
    renders = views.renders
    # A later turn with the fireplace first and renamed: read back, nothing rendered.
    moved = InitialWaypoint("the fireplace", 2.9, 0.6, 1.0, -1.0, name="wp0_establishing_frame3")
    again = refine_waypoints([moved], views, GoalOracle(), config, box_map, cache)[0]
    assert views.renders == renders
    assert (again.x, again.y, again.z, again.yaw, again.comparisons) == (
        first[1].x, first[1].y, first[1].z, first[1].yaw, first[1].comparisons)
    assert again.name == "wp0_establishing_frame3" and again.initial.x == moved.x
    # Another config, another shot or another identity refines afresh.
    for other_cache, other_config, wp in ((cache, RefinementConfig(iterations=13, progress=False), moved),
                                          (cache, config, InitialWaypoint("the fireplace", 2.9, 0.6, 1.0, -1.0,
                                                                          shot_type="close")),
                                          (RefinementCache("other views|test oracle", tmp_path), config, moved)):
        assert other_cache.get(wp, other_config) is None
    assert len(list(tmp_path.glob("*.json"))) == 2 and not list(tmp_path.glob(".tmp_*"))


def test_a_second_process_waits_for_the_waypoint_being_refined_and_reads_it(box_map, tmp_path):
    """Two runs sharing a cache: while one holds a waypoint's entry, the
    other waits, then reads what the first wrote instead of refining it too."""
    import threading

    from acdc_drake.refinement.system import RefinementCache, refine_waypoints

    config = RefinementConfig(iterations=12, progress=False)
    fire = InitialWaypoint("the fireplace", 2.9, 0.6, 1.0, -1.0, name="wp0_establishing_frame3")
    first_views, second_views = PoseViews(), PoseViews()
    cache = RefinementCache("test views|test oracle", tmp_path)
    holding, release = threading.Event(), threading.Event()
    written = {}

    def first_run():
        with cache.lock(fire, config):
            holding.set()
            release.wait(10)
            written["wp"] = refine_waypoints([fire], first_views, GoalOracle(), config, box_map)[0]
            cache.put(fire, config, written["wp"])

    worker = threading.Thread(target=first_run)
    worker.start()
    assert holding.wait(10)
    result = {}
    second = threading.Thread(target=lambda: result.update(wp=refine_waypoints(
        [fire], second_views, GoalOracle(), config, box_map, cache)[0]))
    second.start()
    second.join(0.5)
    assert second.is_alive()  # it waits on the entry
    release.set()
    worker.join(10)
    second.join(10)
    assert second_views.renders == 0 and first_views.renders > 0
    assert (result["wp"].x, result["wp"].yaw) == (written["wp"].x, written["wp"].yaw)
