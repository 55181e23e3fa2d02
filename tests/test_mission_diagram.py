"""The mission as one Drake diagram: built without running anything, every
input port connected, and a closed loop whose state lives in the Context
(two fresh Contexts fly alike; SetRandomContext draws a new flight)."""

import numpy as np
import pytest
from pydrake.common import RandomGenerator
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder

from acdc_drake.control import reference as refs
from acdc_drake.control.config import ControllerConfig, FlightVariationConfig, HardwareConfig
from acdc_drake.control.flight import add_closed_loop, flight_result
from acdc_drake.control.reference import ReferencePath
from acdc_drake.core.vehicle import load_vehicle

MISSION_SYSTEMS = [
    "scene", "reconstruction_front_end", "director", "pose_refiner", "planner_waypoints", "trajectory_planner",
    "quadrotor_plant", "state_estimator", "mpcc_controller", "flight_variation", "flight_draw", "command_latency",
    "wind", "state_logger", "controller_logger", "camera_gimbal", "camera_pitch_logger", "onboard_camera",
]


class _NoFootage:
    def append_data(self, image):
        raise AssertionError("nothing is filmed while only building")


def test_mission_diagram_builds_without_running_and_connects_every_input(monkeypatch):
    import acdc_drake.reconstruction.system as front_end_module
    from acdc_drake.mission import MakeMissionDiagram
    from acdc_drake.scenario import load_scenario

    # Building must not scan or reconstruct: the front end computes when
    # its outputs are first evaluated.
    def no_reconstruction(*args, **kwargs):
        raise AssertionError("the front end reconstructed while building")

    monkeypatch.setattr(front_end_module, "reconstruct_scene_scan", no_reconstruction)
    scenario = load_scenario(scenario_text="{refinement: {iterations: 2}, render: {width: 160, height: 120}}")
    diagram, handles = MakeMissionDiagram(scenario, footage=_NoFootage())
    names = [s.get_name() for s in diagram.GetSystems()]
    assert names == MISSION_SYSTEMS
    connected = {(system.get_name(), int(index)) for system, index in diagram.connection_map().keys()}
    unconnected = [f"{s.get_name()}.{s.get_input_port(i).get_name()}"
                   for s in diagram.GetSystems() for i in range(s.num_input_ports())
                   if (s.get_name(), i) not in connected]
    assert unconnected == [] and diagram.num_input_ports() == 0
    # The Context exists before anything ran; the graph renders.
    context = diagram.CreateDefaultContext()
    assert context.get_time() == 0.0
    assert "mpcc_controller" in diagram.GetGraphvizString(max_depth=1)
    assert handles.loop.controller.get_name() == "mpcc_controller"

    # What the front end computes is cached on its input alone: flying
    # (time, the plant's state) does not make it, nor anything after it,
    # compute again.
    calls = []
    monkeypatch.setattr(front_end_module, "reconstruct_front_end",
                        lambda scene, *a, **k: calls.append(scene) or front_end_module.FrontEndOutputs(
                            result=None, exploration_scan="scan", scene_handle="handle", unreachable_regions=[]))
    scene_port = handles.front_end.GetOutputPort("scene")
    front_context = handles.front_end.GetMyContextFromRoot(context)
    assert scene_port.Eval(front_context) == "handle"
    context.SetTime(5.0)
    handles.loop.set_initial_state(context, handles.loop.hover_at([1.0, 2.0, 1.5], 0.3))
    assert scene_port.Eval(front_context) == "handle" and len(calls) == 1


def test_direction_runs_once_per_context(monkeypatch):
    """The director's outputs come from one cache entry on its inputs: time
    and the flight's state do not make it direct again."""
    import acdc_drake.director.system as director_module
    from acdc_drake.director.system import DirectorSystem

    calls = []
    shot_list = object()
    plan = type("Plan", (), {"waypoints": [], "shot_list": shot_list})()
    monkeypatch.setattr(director_module, "direct_scan_plan",
                        lambda *a, **k: calls.append(a[0]) or (["wp"], None, plan))
    director = DirectorSystem("show the kitchen", encoder=None)
    context = director.CreateDefaultContext()
    director.GetInputPort("scan").FixValue(context, object())
    for t in (0.0, 1.0, 5.0):
        context.SetTime(t)
        assert director.GetOutputPort("initial_waypoints").Eval(context) == ["wp"]
        assert director.GetOutputPort("shot_list").Eval(context) is shot_list
    assert calls == ["show the kitchen"]
    assert director.GetOutputPort("environment").Eval(context) == ""
    # A fresh Context directs afresh.
    fresh = director.CreateDefaultContext()
    director.GetInputPort("scan").FixValue(fresh, object())
    director.GetOutputPort("initial_waypoints").Eval(fresh)
    assert len(calls) == 2


def _loop_diagram(variation=None, hardware=None, landing_map=None):
    vehicle = load_vehicle("indoor_quad")
    named = refs.circle()
    path = ReferencePath(named.position, named.yaw)
    builder = DiagramBuilder()
    loop = add_closed_loop(builder, vehicle, ControllerConfig(), hardware or HardwareConfig(), reference=path,
                           variation=variation)
    if landing_map is not None:
        from pydrake.common.value import AbstractValue
        from pydrake.systems.primitives import ConstantValueSource

        source = builder.AddSystem(ConstantValueSource(AbstractValue.Make(landing_map)))
        builder.Connect(source.get_output_port(), loop.controller.GetInputPort("landing_map"))
    diagram = builder.Build()
    return diagram, loop, path


def _fly(diagram, loop, path, seconds, generator=None):
    simulator = Simulator(diagram)
    context = simulator.get_mutable_context()
    if generator is not None:
        diagram.SetRandomContext(context, generator)
    loop.set_initial_state(context, loop.hover_at(path.position(path.t_start), path.yaw[0]))
    simulator.get_mutable_integrator().set_maximum_step_size(0.005)
    simulator.Initialize()
    simulator.AdvanceTo(seconds)
    return flight_result(loop, context)


def test_two_fresh_contexts_of_one_diagram_fly_identically():
    """Observer, warm start, fallback, failure count, noise and gusts live
    in the Context: a second simulation of the same diagram from a fresh
    Context repeats the first exactly."""
    diagram, loop, path = _loop_diagram()
    a = _fly(diagram, loop, path, 1.5)
    b = _fly(diagram, loop, path, 1.5)
    assert len(a.times) == len(b.times) > 100
    assert np.array_equal(a.states, b.states)
    assert np.array_equal(np.asarray(a.log.commands), np.asarray(b.log.commands))
    assert a.log.theta == b.log.theta and a.log.mode == b.log.mode
    assert np.array_equal(np.asarray(a.log.disturbance), np.asarray(b.log.disturbance))
    # It did fly the hardware: noise and model errors moved the commands.
    assert np.ptp(np.asarray(a.log.commands)) > 0.01
    assert a.variation == b.variation and a.variation["mass_factor"] == 1.0


def test_set_random_context_draws_a_new_flight_and_repeats_it():
    variation = FlightVariationConfig(mass_spread=0.1, inertia_spread=0.15, latency_spread_s=0.01,
                                      noise_scale_range=[0.5, 2.0], random_seeds=True,
                                      degraded_rotor_probability=0.5, degraded_rotor_thrust=[0.8, 0.9])
    diagram, loop, path = _loop_diagram(variation)
    a = _fly(diagram, loop, path, 0.6, RandomGenerator(7))
    again = _fly(diagram, loop, path, 0.6, RandomGenerator(7))
    other = _fly(diagram, loop, path, 0.6, RandomGenerator(8))
    assert a.variation == again.variation and np.array_equal(a.states, again.states)
    assert a.variation != other.variation and not np.array_equal(a.states, other.states)
    for v in (a.variation, other.variation):
        assert 0.9 <= v["mass_factor"] <= 1.1 and all(0.85 <= f <= 1.15 for f in v["inertia_factors"])
        assert 0.005 <= v["latency_s"] <= 0.025 and 0.5 <= v["noise_scale"] <= 2.0
    # The flown vehicle is the drawn one.
    nominal = loop.true_vehicle.mass_kg
    assert a.vehicle.mass_kg == pytest.approx(nominal * a.variation["mass_factor"])
    if a.variation["degraded_rotor"] >= 0:
        k = a.variation["degraded_rotor"]
        assert a.thrust_map_gain[k] == pytest.approx(HardwareConfig().thrust_map_gain[k]
                                                     * a.variation["degraded_rotor_thrust"])


def test_command_latency_matches_drakes_discrete_time_delay():
    from pydrake.systems.primitives import ConstantVectorSource, DiscreteTimeDelay, LogVectorOutput, Sine

    from acdc_drake.control.flight import CommandLatency

    builder = DiagramBuilder()
    sine = builder.AddSystem(Sine(np.ones(4), np.arange(1.0, 5.0) * 7.0, np.zeros(4)))
    ours = builder.AddSystem(CommandLatency(0.005, 5, np.full(4, 2.0), default_steps=3))
    steps = builder.AddSystem(ConstantVectorSource([3.0]))
    drake = builder.AddSystem(DiscreteTimeDelay(0.005, 3, 4))
    builder.Connect(sine.get_output_port(0), ours.GetInputPort("command"))
    builder.Connect(steps.get_output_port(), ours.GetInputPort("delay_steps"))
    builder.Connect(sine.get_output_port(0), drake.get_input_port())
    log_ours = LogVectorOutput(ours.get_output_port(), builder, 0.001)
    log_drake = LogVectorOutput(drake.get_output_port(), builder, 0.001)
    diagram = builder.Build()
    simulator = Simulator(diagram)
    context = simulator.get_mutable_context()
    drake.GetMyMutableContextFromRoot(context).SetDiscreteState(0, np.full(16, 2.0))
    simulator.AdvanceTo(0.2)
    a, b = log_ours.FindLog(context).data(), log_drake.FindLog(context).data()
    assert a.shape == b.shape and np.array_equal(a, b)


def test_an_injected_flight_computer_stall_hands_over_to_the_fallback_which_lands():
    variation = FlightVariationConfig(solver_stall_probability=1.0, solver_stall_window_s=[1.0, 1.0],
                                      solver_stall_s=0.5)
    # The slowest command latency the Monte Carlo bench draws: the fallback
    # must land through it.
    diagram, loop, path = _loop_diagram(variation, HardwareConfig(latency_s=0.025))
    config = ControllerConfig()
    start_z = path.position(path.t_start)[2]
    seconds = 1.5 + config.hover_before_land_s + (start_z + 0.5 - config.floor_z_m) / config.land_speed_m_s + 1.0
    flight = _fly(diagram, loop, path, seconds, RandomGenerator(3))
    assert flight.variation["solver_stall_at_s"] == pytest.approx(1.0) and flight.variation["solver_stall_s"] == 0.5
    modes = np.asarray(flight.log.mode)
    times = np.asarray(flight.log.times)
    handover = float(times[np.argmax(modes != "tracking")])
    # Three failed steps after the stall begins, not before.
    assert 1.0 < handover <= 1.0 + (config.max_consecutive_solver_failures + 1) * config.control_period_s
    assert "stalled" in flight.log.fallback_reason
    assert modes[-1] == "landed"
    # The plant has no ground contact: the landing is judged at touchdown,
    # when the vehicle comes within its radius of the floor, descending as
    # slowly as the fallback asks and not drifting sideways.
    low = (flight.times > handover) & (
        flight.positions[:, 2] <= config.floor_z_m + flight.vehicle.collision_radius_m + 0.05)
    assert low.any()
    velocity = flight.states[int(np.argmax(low)), 7:10]
    assert -velocity[2] <= config.land_speed_m_s + 0.05 and np.linalg.norm(velocity[:2]) < 0.05
    # Without the fault the same draw flies on.
    calm, loop2, _ = _loop_diagram(FlightVariationConfig())
    assert _fly(calm, loop2, path, 1.6, RandomGenerator(3)).log.mode[-1] == "tracking"


def _map_with_block_below(center_xy, half_m=0.35, top_z=0.5):
    """A 0.1 m map with a floor slab and a box (a sofa) of this half-width
    and top height centred below `center_xy`."""
    from scipy import ndimage

    from acdc_drake.scene.traversability import TraversabilityMap

    res, origin = 0.1, np.array([center_xy[0] - 4.0, center_xy[1] - 4.0, -0.3])
    shape = (80, 80, 30)
    z = origin[2] + res * (np.arange(shape[2]) + 0.5)
    x = origin[0] + res * (np.arange(shape[0]) + 0.5)
    y = origin[1] + res * (np.arange(shape[1]) + 0.5)
    X, Y, Z = np.meshgrid(x, y, z, indexing="ij")
    occupied = (Z < 0.0) | ((np.abs(X - center_xy[0]) < half_m) & (np.abs(Y - center_xy[1]) < half_m) & (Z < top_z))
    distance = (ndimage.distance_transform_edt(~occupied) * res).astype(np.float32)
    return TraversabilityMap(origin, res, occupied, distance)


def test_the_fallback_moves_off_furniture_below_it_before_landing():
    variation = FlightVariationConfig(solver_stall_probability=1.0, solver_stall_window_s=[1.0, 1.0],
                                      solver_stall_s=0.5)
    config = ControllerConfig()
    named = refs.circle()
    above = np.asarray(named.position.value(1.05)).ravel()
    block = _map_with_block_below(above[:2])
    diagram, loop, path = _loop_diagram(variation, HardwareConfig(), landing_map=block)
    seconds = 1.5 + config.hover_before_land_s + 12.0 + above[2] / config.land_speed_m_s
    flight = _fly(diagram, loop, path, seconds, RandomGenerator(3))
    assert "where the way down is clear" in flight.log.fallback_reason
    assert flight.log.mode[-1] == "landed"
    radius = flight.vehicle.collision_radius_m
    # Clear of the box all the way down: the map's distance at every logged
    # position (the floor aside, below the vehicle's radius).
    above_floor = flight.positions[:, 2] > radius + 0.02
    assert np.min(block.clearance(flight.positions[above_floor])) > radius - 0.03
    touchdown = flight.positions[np.argmax(flight.positions[:, 2] <= radius + 0.05)]
    assert np.max(np.abs(touchdown[:2] - above[:2])) > 0.35 + radius - 0.05


def test_a_rug_is_no_obstacle_to_landing_but_a_table_is():
    from acdc_drake.control.fallback import landing_spot

    above = np.array([0.0, 0.0, 1.4])
    rug = _map_with_block_below(above[:2], half_m=1.5, top_z=0.08)
    assert np.allclose(landing_spot(rug, above, 0.25), above)  # straight down onto the rug
    table = _map_with_block_below(above[:2], half_m=0.4, top_z=0.45)
    spot = landing_spot(table, above, 0.25)
    assert spot is not None and np.max(np.abs(spot[:2])) >= 0.4 + 0.25 - 1e-9
    assert np.linalg.norm(spot[:2]) < 1.0  # the nearest clear spot, not any
    wall_to_wall = _map_with_block_below(above[:2], half_m=3.0, top_z=0.45)
    assert landing_spot(wall_to_wall, above, 0.25, search_m=2.0) is None
