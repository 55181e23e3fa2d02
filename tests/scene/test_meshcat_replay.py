"""The replay page's framing, drawings and animation settings (the browser
test in tests/browser/ checks what a browser shows of them)."""

import math
from types import SimpleNamespace

import numpy as np
from pydrake.trajectories import PiecewisePolynomial

from acdc_drake.scene.meshcat_replay import building_view, write_mission_replay
from acdc_drake.scene.model import Material, Room, SceneModel, SceneObject


def _two_rooms() -> SceneModel:
    objs = [
        SceneObject("a/floor_0/slab", "floor", "a", "box", [8.0, 4.0, 0.1], [2.0, 0.0, -0.05], material="m"),
        SceneObject("a/wall_0/a", "wall", "a", "box", [0.1, 4.0, 2.6], [-2.0, 0.0, 1.3], material="m"),
        SceneObject("a/wall_1/a", "wall", "a", "box", [0.1, 4.0, 2.6], [6.0, 0.0, 1.3], material="m"),
        # A ceiling far wider than the house must not widen the framing.
        SceneObject("a/ceiling_0/slab", "ceiling", "a", "box", [40.0, 40.0, 0.1], [2.0, 0.0, 2.65], material="m"),
    ]
    rooms = [Room("a", "living_room", (-2, -2), (2, 2), 2.6), Room("b", "kitchen", (2, -2), (6, 2), 2.6)]
    return SceneModel("two", "test", 0, rooms, objs, {"m": Material("m", (0.8, 0.8, 0.8, 1))})


def test_building_view_looks_down_on_the_floor_plan_from_outside_it():
    camera, target = building_view(_two_rooms())
    np.testing.assert_allclose(target, [2.0, 0.0, -0.1])
    d = camera - target
    elevation = math.degrees(math.atan2(d[2], np.hypot(d[0], d[1])))
    assert 30.0 < elevation < 70.0
    # The whole floor plan (8 x 4 m, ceiling excluded) fits a 75 deg view.
    assert 4.5 < np.linalg.norm(d) < 12.0


def test_mission_replay_draws_the_flight_and_pauses_the_animation(tmp_path):
    from acdc_drake.control.dynamics import hover_state
    from acdc_drake.control.visual import record_vehicle_animation
    from acdc_drake.core.vehicle import VehicleParams
    from acdc_drake.scene.meshcat_view import publish_scene, start_meshcat

    scene = _two_rooms()
    meshcat = start_meshcat()
    publish_scene(meshcat, scene)
    times = np.linspace(0.0, 2.0, 21)
    xyz = np.column_stack([np.linspace(0, 4, 21), np.zeros(21), np.full(21, 1.3)])
    states = np.array([hover_state(VehicleParams(), p, 0.0) for p in xyz])
    record_vehicle_animation(meshcat, times, states, fps=10.0)
    result = SimpleNamespace(
        plan=SimpleNamespace(duration=2.0, position_trajectory=lambda: PiecewisePolynomial.FirstOrderHold(times, xyz.T)),
        flight=SimpleNamespace(positions=xyz),
        refined_waypoints=[SimpleNamespace(x=0.0, y=0.0, z=1.3), SimpleNamespace(x=4.0, y=0.0, z=1.3)],
    )
    html = write_mission_replay(meshcat, tmp_path / "meshcat.html", scene, result).read_text()
    for path in ("/flight/planned_path", "/flight/flown_path", "/flight/waypoints/01", "/flight/waypoints/02"):
        assert meshcat.HasPath(path), path
    assert not meshcat.HasPath("/flight/waypoints/03")
    assert meshcat.get_mutable_recording().autoplay() is False
    assert "viewer.gui.open()" in html and html.rstrip().endswith("</html>")
