"""The whole ACDC loop as one Drake diagram.

    ReconstructionFrontEnd --scan--> DirectorSystem --initial waypoints-->
    PoseRefiner --refined waypoints--> PlannerWaypoints --> TrajectoryPlanner
    --position/yaw trajectories--> MpccController <--estimate-- estimator
    <--state-- QuadrotorPlant;  QuadrotorPlant --state--> OnboardCamera
    (footage) and the quadrotor geometry --> Meshcat.

The upstream systems compute once (their outputs are cached on their
inputs); the controller pulls the plan at its first update.  `run_mission`
evaluates the plan first to learn the flight's duration, then simulates.
"""

from __future__ import annotations

import math
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder, LeafSystem
from pydrake.systems.primitives import DiscreteTimeDelay, LogVectorOutput

from acdc_drake.errors import AcdcInputError, AcdcSolverError


def _log(message: str) -> None:
    print(f"[acdc] {message}", file=sys.stderr, flush=True)


def reachable_subset(positions: np.ndarray, tmap, clearance_m: float, search_m: float = 0.3) -> list[int]:
    """Indices of the waypoints that lie in the largest group of waypoints
    sharing one connected region of voxels with `clearance_m` of clearance
    (26-connected); a waypoint joins the region of the nearest such voxel
    within `search_m`.  Waypoints outside it cannot be flown to."""
    from scipy import ndimage

    labels, _ = ndimage.label(tmap.distance_m >= clearance_m, structure=np.ones((3, 3, 3)))
    r = int(np.ceil(search_m / tmap.resolution))
    groups = []
    for p in positions:
        i = tmap.index_of(p[None])[0]
        lo, hi = np.maximum(i - r, 0), np.minimum(i + r + 1, np.array(tmap.shape))
        window = labels[lo[0]:hi[0], lo[1]:hi[1], lo[2]:hi[2]]
        idx = np.argwhere(window > 0)
        if len(idx) == 0:
            groups.append(0)
            continue
        d = np.linalg.norm(tmap.center_of(idx + lo) - p, axis=1)
        groups.append(int(window[tuple(idx[int(np.argmin(d))])]))
    counts = {g: groups.count(g) for g in set(groups) if g > 0}
    if not counts:
        return []
    best = max(counts, key=lambda g: (counts[g], -groups.index(g)))
    return [k for k, g in enumerate(groups) if g == best]


def planning_with_asked_length(planning, prompt: str):
    """The planner config with the flight length the prompt asks for ("in
    30 seconds", read by the director's parser) as its total duration,
    unless planning.total_duration_s already sets one."""
    import dataclasses

    if planning.total_duration_s > 0:
        return planning
    try:
        from acdc_drake.director.parsing import parse
    except ImportError:  # a director without the prompt parser
        return planning
    asked = float(parse(prompt).duration_s)
    if asked <= 0:
        return planning
    _log(f"the prompt asks for a {asked:g} s flight: planning.total_duration_s = {asked:g}")
    return dataclasses.replace(planning, total_duration_s=asked)


class PlannerWaypoints(LeafSystem):
    """Refined waypoints (refinement's dataclass) -> planner `Waypoint`s,
    keeping those the planner can connect (a waypoint in a part of the map
    the others cannot reach at the planner's clearance is dropped, loudly)
    and dropping, also loudly, one that refinement moved to the same spot as
    the waypoint before it (two descriptions of one shot: the planner needs
    two voxels between consecutive waypoints)."""

    # The director's shots, one per refined waypoint in order (a callable
    # returning them, or None: each waypoint's own shot type, if any).
    shot_source = None

    def __init__(self, tmap=None, clearance_m: float = 0.0, room_of=None):
        super().__init__()
        from acdc_drake.planning.waypoint import Waypoint

        self._Waypoint = Waypoint
        self._tmap, self._clearance = tmap, clearance_m
        # Names the room of a position in messages (a simulated scene's
        # labels; None where there is no scene).
        self._room_of = room_of
        self.dropped: list[str] = []
        self.dropped_details: list[dict] = []  # description, room, reason
        self._in = self.DeclareAbstractInputPort("refined_waypoints", AbstractValue.Make([]))
        self.DeclareAbstractOutputPort(
            "waypoints", lambda: AbstractValue.Make([]), self._calc,
            prerequisites_of_calc={self.input_port_ticket(self._in.get_index())},
        )

    def _calc(self, context, output):
        refined = list(self._in.Eval(context))
        keep = list(range(len(refined)))
        self.dropped = []
        self.dropped_details = []
        if self._tmap is not None and len(refined) > 1:
            keep = reachable_subset(np.array([[w.x, w.y, w.z] for w in refined]), self._tmap, self._clearance)
            for k in range(len(refined)):
                if k in keep:
                    continue
                d, room = refined[k].description, self._room_name(refined[k])
                self.dropped.append(d)
                self.dropped_details.append({"description": d, "room": room, "reason": "unreachable"})
                _log(f"dropping waypoint {d!r}{f' in the {room}' if room else ''}: the map connects it to no other "
                     f"waypoint at {self._clearance:.2f} m clearance (rescan the doorway on the way there, or lower "
                     "planning.safety_margin_m)")
            if len(keep) < 2:
                raise AcdcInputError(
                    "planner: fewer than two waypoints lie in one connected part of the traversability map; "
                    "rescan the building or lower planning.safety_margin_m"
                )
        if self._tmap is not None and len(keep) > 1:
            keep = self._drop_repeated_spots(refined, keep, 2.0 * self._tmap.resolution)
        from acdc_drake.planning.shots import shot_from_director, shot_from_refined

        shots = list(self.shot_source()) if self.shot_source is not None else []
        if len(shots) != len(refined):
            shots = [None] * len(refined)  # not one per waypoint: use the waypoints' own
        output.set_value([
            self._Waypoint(np.array([refined[k].x, refined[k].y, refined[k].z]), float(refined[k].yaw),
                           refined[k].description, extra={"pitch": float(getattr(refined[k], "pitch", 0.0))},
                           shot=shot_from_director(shots[k], refined[k].description) if shots[k] is not None
                           else shot_from_refined(refined[k]))
            for k in keep
        ])

    def _room_name(self, w) -> str | None:
        return self._room_of(np.array([w.x, w.y, w.z])) if self._room_of is not None else None

    def _drop_repeated_spots(self, refined, keep: list[int], min_separation_m: float) -> list[int]:
        kept: list[int] = []
        for k in keep:
            if kept:
                prev = refined[kept[-1]]
                gap = float(np.linalg.norm([refined[k].x - prev.x, refined[k].y - prev.y, refined[k].z - prev.z]))
                if gap < min_separation_m:
                    self.dropped.append(refined[k].description)
                    self.dropped_details.append({"description": refined[k].description,
                                                 "room": self._room_name(refined[k]), "reason": "same spot"})
                    _log(f"dropping waypoint {refined[k].description!r}: refined to {gap:.2f} m from the waypoint "
                         f"before it ({prev.description!r}), the same shot")
                    continue
            kept.append(k)
        if len(kept) < 2:
            raise AcdcInputError(
                "planner: refinement moved the waypoints to fewer than two distinct spots; "
                "ask for more than one view in the prompt"
            )
        return kept


class OnboardCamera(LeafSystem):
    """Renders the gimballed onboard view at `fps` from the plant state and
    appends it to an MP4 writer (the footage the flight films).  The
    optional `camera_pitch` input (the gimbal joint's angle, rad) adds to
    the fixed mount pitch."""

    def __init__(self, renderer, writer, fps: float, camera_pitch_rad: float = 0.0,
                 camera_offset_B=(0.08, 0.0, -0.01), state_size: int = 17):
        super().__init__()
        self.renderer, self.writer = renderer, writer
        self.pitch = camera_pitch_rad
        self.offset = np.asarray(camera_offset_B, float)
        self.frames = 0
        self.thumbnails: list[tuple[float, np.ndarray]] = []
        self._state = self.DeclareVectorInputPort("state", state_size)
        self._gimbal = self.DeclareVectorInputPort("camera_pitch", 1)
        self.DeclarePeriodicPublishEvent(1.0 / fps, 0.0, self._shoot)

    def _shoot(self, context):
        from acdc_drake.control.dynamics import quat_to_rotation, quat_yaw
        from acdc_drake.scene.camera import camera_pose

        x = np.asarray(self._state.Eval(context), float)
        q = x[3:7] / np.linalg.norm(x[3:7])
        R_WB = quat_to_rotation(q[None])[0]
        p_WC = x[:3] + R_WB @ self.offset
        pitch = self.pitch + (float(self._gimbal.Eval(context)[0]) if self._gimbal.HasValue(context) else 0.0)
        image = self.renderer.render_color(camera_pose(*p_WC, float(quat_yaw(q)), pitch))
        self.writer.append_data(image)
        if self.frames % 30 == 0:
            self.thumbnails.append((context.get_time(), image[::4, ::4].copy()))
        self.frames += 1


@dataclass
class MissionResult:
    initial_waypoints: list
    refined_waypoints: list
    plan: object
    flight: object
    environment_text: str
    footage_frames: int
    shot_list: object = None  # the director's ShotList (visiting order)
    dropped_waypoints: list = field(default_factory=list)
    dropped_waypoint_details: list = field(default_factory=list)  # description, room, reason
    # Places the scan visited that the planner cannot reach on the map.
    unreachable_visited_rooms: list = field(default_factory=list)
    view_renderer: object = None  # the refinement's renderer, for figures
    files: dict = field(default_factory=dict)
    timings_s: dict = field(default_factory=dict)
    # The footage judged against the shots from the scene's labels
    # (evaluation only; control/footage_metrics.py), also metrics.json.
    footage_metrics: dict = field(default_factory=dict)


def run_mission(scenario, setup, out_dir: Path, meshcat=None) -> MissionResult:
    """Build the diagram for `scenario`, plan, fly, film; write outputs."""
    import imageio.v2 as imageio

    from acdc_drake.control.controller import MpccController
    from acdc_drake.control.flight import FlightResult, MocapImuEstimator, WindSource, hardware_vehicle, seeded_gusts
    from acdc_drake.control.dynamics import hover_state
    from acdc_drake.control.plant import QuadrotorPlant
    from acdc_drake.control.vehicle import load_vehicle
    from acdc_drake.director.system import DirectorSystem
    from acdc_drake.perception.encoder import make_encoder, set_torch_threads
    from acdc_drake.planning.system import TrajectoryPlanner
    from acdc_drake.reconstruction.system import ReconstructionFrontEnd
    from acdc_drake.refinement.refiner import make_oracle, make_space, make_views
    from acdc_drake.refinement.system import PoseRefiner

    timings: dict[str, float] = {}
    t0 = time.time()
    out_dir.mkdir(parents=True, exist_ok=True)
    execution = scenario.execution
    builder = DiagramBuilder()

    _log("reconstruction front end: exploration scan, SfM + pose graph, traversability (cached)")
    frontend = builder.AddNamedSystem(
        "reconstruction_front_end",
        ReconstructionFrontEnd.from_scene(setup.scene, scenario.reconstruction, setup.intrinsics,
                                          safety_margin_m=scenario.planning.safety_margin_m),
    )
    tmap = frontend.result.traversability
    timings["reconstruction"] = time.time() - t0

    set_torch_threads(scenario.perception.num_threads)
    encoder = make_encoder(scenario.perception)
    director = builder.AddNamedSystem(
        "director", DirectorSystem(scenario.prompt, encoder, scenario.director, scenario.perception.top_k)
    )
    builder.Connect(frontend.GetOutputPort("scan"), director.GetInputPort("scan"))
    builder.Connect(frontend.GetOutputPort("traversability_map"), director.GetInputPort("traversability_map"))

    # Refinement compares views at its own (smaller) size; the footage uses
    # the scenario's camera.
    rc = scenario.refinement
    space = make_space(rc)
    views = make_views(
        rc, frontend.scene_handle.make_renderer, rc.render_width or setup.intrinsics.width,
        rc.render_height or setup.intrinsics.height, setup.intrinsics.fov_x_deg, space,
    )
    renderer = frontend.scene_handle.make_renderer(setup.intrinsics)
    refiner = builder.AddNamedSystem("pose_refiner", PoseRefiner(rc, views, make_oracle(rc, encoder=encoder), tmap))
    builder.Connect(director.GetOutputPort("initial_waypoints"), refiner.GetInputPort("initial_waypoints"))
    # The planner's A* graph keeps safety_margin_m plus a whole voxel
    # diagonal from occupied voxel centres (planning/tour.py).
    astar_clearance = scenario.planning.safety_margin_m + math.sqrt(3) * tmap.resolution
    to_planner = builder.AddNamedSystem("planner_waypoints", PlannerWaypoints(
        tmap, astar_clearance, room_of=lambda p: getattr(setup.scene.room_at(p), "name", None)))
    builder.Connect(refiner.GetOutputPort("refined_waypoints"), to_planner.get_input_port())
    to_planner.shot_source = lambda: [getattr(d, "shot", None) for d in (director.directed or [])]
    planner = builder.AddNamedSystem("trajectory_planner", TrajectoryPlanner(tmap, planning_with_asked_length(
        scenario.planning, scenario.prompt)))
    builder.Connect(to_planner.get_output_port(), planner.GetInputPort("waypoints"))

    vehicle = load_vehicle(scenario.control.vehicle.vehicle)
    hardware = execution.hardware if execution.hardware_like else None
    true_vehicle = vehicle if hardware is None else hardware_vehicle(vehicle, hardware)
    gain = None if hardware is None else hardware.thrust_map_gain
    plant = builder.AddNamedSystem("quadrotor_plant", QuadrotorPlant(true_vehicle, thrust_map_gain=gain))
    controller = builder.AddNamedSystem("mpcc_controller", MpccController(vehicle, scenario.control))
    builder.Connect(planner.GetOutputPort("position_trajectory"), controller.GetInputPort("position_trajectory"))
    builder.Connect(planner.GetOutputPort("yaw_trajectory"), controller.GetInputPort("yaw_trajectory"))
    estimator = builder.AddNamedSystem("state_estimator", MocapImuEstimator(scenario.control.control_period_s, hardware))
    builder.Connect(plant.GetOutputPort("state"), estimator.get_input_port())
    builder.Connect(estimator.GetOutputPort("estimated_state"), controller.GetInputPort("estimated_state"))
    delay = None
    if hardware is not None and hardware.latency_s > 0:
        step = 0.005
        delay = builder.AddNamedSystem(
            "command_latency", DiscreteTimeDelay(step, max(1, int(round(hardware.latency_s / step))), 4)
        )
        builder.Connect(controller.GetOutputPort("rotor_thrust_command"), delay.get_input_port())
        builder.Connect(delay.get_output_port(), plant.GetInputPort("rotor_thrust_command"))
    else:
        builder.Connect(controller.GetOutputPort("rotor_thrust_command"), plant.GetInputPort("rotor_thrust_command"))
    wind = None
    if hardware is not None:
        # Gusts are drawn once the plan's duration is known (below).
        wind = builder.AddNamedSystem("wind", WindSource([]))
        builder.Connect(wind.get_output_port(), plant.GetInputPort("wind_velocity"))
    state_log = LogVectorOutput(plant.GetOutputPort("state"), builder, 0.01)

    footage_path = out_dir / "footage.mp4"
    writer = imageio.get_writer(str(footage_path.with_suffix(".tmp.mp4")), fps=execution.footage_fps,
                                codec="libx264", quality=7, macro_block_size=8, ffmpeg_log_level="error")
    camera = builder.AddNamedSystem(
        "onboard_camera",
        OnboardCamera(renderer, writer, execution.footage_fps, math.radians(execution.camera_pitch_deg)),
    )
    builder.Connect(plant.GetOutputPort("state"), camera.GetInputPort("state"))
    # The camera's pitch joint follows the planned pitch (top-down shots,
    # orbits of low subjects).
    from acdc_drake.control.plant import CameraGimbal

    gimbal = builder.AddNamedSystem("camera_gimbal", CameraGimbal())
    builder.Connect(planner.GetOutputPort("camera_pitch_trajectory"), gimbal.GetInputPort("pitch_trajectory"))
    builder.Connect(gimbal.GetOutputPort("camera_pitch"), camera.GetInputPort("camera_pitch"))
    pitch_log = LogVectorOutput(gimbal.GetOutputPort("camera_pitch"), builder, 0.01)

    if meshcat is not None:
        from pydrake.geometry import MeshcatVisualizer, SceneGraph

        from acdc_drake.control.visual import add_quadrotor_geometry

        scene_graph = builder.AddNamedSystem("visual_scene_graph", SceneGraph())
        add_quadrotor_geometry(builder, scene_graph, plant.GetOutputPort("state"))
        MeshcatVisualizer.AddToBuilder(builder, scene_graph, meshcat)

    diagram = builder.Build()
    diagram.set_name("acdc_mission")
    simulator = Simulator(diagram)
    context = simulator.get_mutable_context()

    try:
        # Pull the plan through the agent: direction (which refuses a prompt
        # whose subjects the scan does not show, before any refinement),
        # then refinement, then planning.
        t1 = time.time()
        director.GetOutputPort("initial_waypoints").Eval(director.GetMyContextFromRoot(context))
        timings["direction"] = time.time() - t1
        t1 = time.time()
        refined = refiner.GetOutputPort("refined_waypoints").Eval(refiner.GetMyContextFromRoot(context))
        timings["refinement"] = time.time() - t1
        t1 = time.time()
        plan = planner.GetOutputPort("plan").Eval(planner.GetMyContextFromRoot(context))
        timings["planning"] = time.time() - t1
        _log(f"plan: {plan.duration:.1f} s through {len(refined)} waypoints ({plan.status})")
        if not plan.optimal and "infeasible" in str(plan.status).lower():
            raise AcdcSolverError(f"planner: {plan.status}")
        from acdc_drake.planning.cli import check_plan_meets_constraints

        check_plan_meets_constraints(plan, scenario.planning.solver)
        duration = plan.duration + execution.settle_s
        if wind is not None:
            wind.gusts = seeded_gusts(hardware, duration)
        x0 = hover_state(true_vehicle, np.array([refined[0].x, refined[0].y, refined[0].z]), float(refined[0].yaw))
        plant.set_initial_state(plant.GetMyMutableContextFromRoot(context), x0)
        if delay is not None:
            dctx = delay.GetMyMutableContextFromRoot(context)
            size = dctx.get_discrete_state(0).size()
            dctx.SetDiscreteState(0, np.tile(np.full(4, vehicle.hover_thrust_n()), size // 4))
        simulator.get_mutable_integrator().set_maximum_step_size(0.005)
        if meshcat is not None:
            meshcat.StartRecording(frames_per_second=30.0, set_visualizations_while_recording=False)
        _log(f"flying {duration:.1f} s ({'hardware-like plant' if hardware else 'ideal simulation'}), filming at "
             f"{execution.footage_fps:g} fps")
        t1 = time.time()
        simulator.Initialize()
        step = 2.0
        t = 0.0
        while t < duration:
            t = min(duration, t + step)
            simulator.AdvanceTo(t)
            print(f"\r[acdc] flight {t:5.1f} / {duration:.1f} s", end="", file=sys.stderr, flush=True)
        print(file=sys.stderr)
        timings["flight_and_footage"] = time.time() - t1
    finally:
        writer.close()
    footage_path.with_suffix(".tmp.mp4").replace(footage_path)

    log = state_log.FindLog(context)
    flight = FlightResult(
        label="hardware" if hardware else "ideal",
        times=log.sample_times().copy(),
        states=log.data().T.copy(),
        vehicle=true_vehicle,
        thrust_map_gain=np.ones(4) if gain is None else np.asarray(gain, float),
        reference=controller.reference,
        log=controller.log,
        gusts=list(wind.gusts) if wind is not None else [],
    )
    files = {"footage": footage_path}
    metrics = {}
    if getattr(setup, "scene", None) is not None:
        import json

        from acdc_drake.control.footage_metrics import judge_flight
        from acdc_drake.scene.camera import CameraIntrinsics
        from acdc_drake.scene.renderer import SceneRenderer

        t1 = time.time()
        plog = pitch_log.FindLog(context)
        flown_pitch = lambda t: np.interp(t, plog.sample_times(), plog.data()[0]) + camera.pitch  # noqa: E731
        judge = SceneRenderer(setup.scene, CameraIntrinsics(320, 240, setup.intrinsics.fov_x_deg))
        metrics = judge_flight(plan, flight, setup.scene, judge, pitch_of_time=flown_pitch)
        (out_dir / "metrics.json").write_text(json.dumps(metrics, indent=1))
        files["metrics"] = out_dir / "metrics.json"
        timings["footage_metrics"] = time.time() - t1
    if meshcat is not None:
        meshcat.StopRecording()
        meshcat.PublishRecording()
    if director.runs != 1:
        # The upstream systems must compute once; more means a cache
        # dependency on time or state crept in.
        raise RuntimeError(f"direction ran {director.runs} times during one mission")
    timings["total"] = time.time() - t0
    return MissionResult(
        initial_waypoints=list(director.GetOutputPort("initial_waypoints").Eval(director.GetMyContextFromRoot(context))),
        refined_waypoints=list(refined),
        plan=plan,
        flight=flight,
        environment_text=director.environment.text() if director.environment else "",
        shot_list=director.shot_list,
        footage_frames=camera.frames,
        dropped_waypoints=list(to_planner.dropped),
        dropped_waypoint_details=list(to_planner.dropped_details),
        unreachable_visited_rooms=[r.as_dict() for r in frontend.unreachable_regions],
        view_renderer=views.renderer,
        files=files,
        timings_s=timings,
        footage_metrics=metrics,
    )
