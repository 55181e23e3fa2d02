"""The whole ACDC loop as one Drake diagram.

    scene --> ReconstructionFrontEnd --scan, map--> DirectorSystem
    --initial waypoints, shots--> PoseRefiner (views of the front end's scene,
    its map) --refined waypoints--> PlannerWaypoints --> TrajectoryPlanner
    --position/yaw trajectories--> MpccController <--estimate-- estimator
    <--state-- QuadrotorPlant (the closed loop of control.flight);
    QuadrotorPlant --state--> OnboardCamera (footage, with the gimbal) and
    the quadrotor geometry --> Meshcat.

`MakeMissionDiagram(scenario)` builds it without computing anything: the
upstream systems compute when their outputs are first evaluated, once per
Context (their outputs are cached on their inputs), and the controller
pulls the plan at its first update.  `run_mission` builds the diagram,
creates its Context, flies the plan and writes the outputs.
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
from pydrake.systems.framework import DiagramBuilder, LeafSystem, ValueProducer
from pydrake.systems.primitives import LogVectorOutput

from acdc_drake.core.errors import AcdcInputError, AcdcSolverError, raise_if_interrupted
from acdc_drake.core.progress import CountedProgress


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
    from acdc_drake.director.parsing import parse

    asked = float(parse(prompt).duration_s)
    if asked <= 0:
        return planning
    _log(f"the prompt asks for a {asked:g} s flight: planning.total_duration_s = {asked:g}")
    return dataclasses.replace(planning, total_duration_s=asked)


def excluded_truth(scene, excluded: list[str]) -> list:
    """The scene's labelled rooms and objects of the kinds a shot list
    excludes ("bathroom", "sofa"), for judging the footage (evaluation
    only)."""
    from acdc_drake.control.footage_metrics import TruthSubject, object_instances
    from acdc_drake.director.environment import kind_of_object_class, kind_of_room_type

    wanted = set(excluded or [])
    rooms = [TruthSubject(r.name) for r in scene.rooms if kind_of_room_type(r.room_type) in wanted]
    classes = sorted({c for c, _, _ in object_instances(scene) if kind_of_object_class(c) in wanted})
    return rooms + [TruthSubject("", c) for c in classes]


def moved_by_follow_up(waypoint, shot):
    """The refined waypoint moved as a follow-up asked of its shot (camera
    higher or lower by `raise_m`, closer or farther along its view by
    `approach_m`); the planner's waypoint check keeps it clear."""
    import dataclasses

    up, ahead = float(getattr(shot, "raise_m", 0.0) or 0.0), float(getattr(shot, "approach_m", 0.0) or 0.0)
    if not (up or ahead):
        return waypoint
    return dataclasses.replace(waypoint, x=waypoint.x + ahead * math.cos(waypoint.yaw),
                               y=waypoint.y + ahead * math.sin(waypoint.yaw), z=waypoint.z + up)


class PlannerWaypoints(LeafSystem):
    """Refined waypoints (refinement's dataclass) -> planner `Waypoint`s,
    keeping those the planner can connect (a waypoint in a part of the map
    the others cannot reach at the planner's clearance is dropped, loudly)
    and dropping, also loudly, one that refinement moved to the same spot as
    the waypoint before it (two descriptions of one shot: the planner needs
    two voxels between consecutive waypoints).

    Input `refined_waypoints`; with `director_shots_port`, input
    `director_shots` (the director's shot per refined waypoint; else each
    waypoint's own shot type, or `shot_source`'s); with `clearance_of`
    (clearance for a map: the planner's depends on its resolution), input
    `traversability_map` instead of `tmap`.  Output `waypoints`; what it
    dropped and why is `dropped(context)`."""

    # A callable returning the director's shots, where they come from no port.
    shot_source = None

    def __init__(self, tmap=None, clearance_m: float = 0.0, room_of=None, clearance_of=None,
                 director_shots_port: bool = False):
        super().__init__()
        from acdc_drake.core.waypoints import Waypoint

        self._Waypoint = Waypoint
        self._tmap, self._clearance, self._clearance_of = tmap, clearance_m, clearance_of
        # Names the room of a position in messages (a simulated scene's
        # labels; None where there is no scene).
        self._room_of = room_of
        self._in = self.DeclareAbstractInputPort("refined_waypoints", AbstractValue.Make([]))
        prerequisites = {self._in.ticket()}
        self._shots = self._map = None
        if director_shots_port:
            self._shots = self.DeclareAbstractInputPort("director_shots", AbstractValue.Make([]))
            prerequisites.add(self._shots.ticket())
        if clearance_of is not None:
            self._map = self.DeclareAbstractInputPort("traversability_map", AbstractValue.Make(object()))
            prerequisites.add(self._map.ticket())
        # (waypoints, dropped) from one selection per input.
        self._selection = self.DeclareCacheEntry(
            "selection", ValueProducer(allocate=lambda: AbstractValue.Make(None), calc=self._calc_selection),
            prerequisites)
        self.DeclareAbstractOutputPort("waypoints", lambda: AbstractValue.Make([]),
                                       lambda c, o: o.set_value(self._selection.Eval(c)[0]),
                                       prerequisites_of_calc={self._selection.ticket()})

    def dropped(self, context) -> list[dict]:
        """The dropped waypoints in `context` (the root Context):
        description, room and reason ("unreachable", "same spot")."""
        context = self.GetMyContextFromRoot(context)
        return list(self._selection.Eval(context)[1])

    def _calc_selection(self, context, value):
        refined = list(self._in.Eval(context))
        if self._shots is not None:
            shots = list(self._shots.Eval(context))
        else:
            shots = list(self.shot_source()) if self.shot_source is not None else []
        if len(shots) != len(refined):
            shots = [None] * len(refined)  # not one per waypoint: use the waypoints' own
        refined = [moved_by_follow_up(w, shot) for w, shot in zip(refined, shots)]
        tmap, clearance = self._tmap, self._clearance
        if self._map is not None:
            tmap = self._map.Eval(context)
            clearance = self._clearance_of(tmap)
        keep = list(range(len(refined)))
        dropped: list[dict] = []
        if tmap is not None and len(refined) > 1:
            keep = reachable_subset(np.array([[w.x, w.y, w.z] for w in refined]), tmap, clearance)
            for k in range(len(refined)):
                if k in keep:
                    continue
                d, room = refined[k].description, self._room_name(refined[k])
                dropped.append({"description": d, "room": room, "reason": "unreachable"})
                _log(f"dropping waypoint {d!r}{f' in the {room}' if room else ''}: the map connects it to no other "
                     f"waypoint at {clearance:.2f} m clearance (rescan the doorway on the way there, or lower "
                     "planning.safety_margin_m)")
            if len(keep) < 2:
                raise AcdcInputError(
                    "planner: fewer than two waypoints lie in one connected part of the traversability map; "
                    "rescan the building or lower planning.safety_margin_m"
                )
        if tmap is not None and len(keep) > 1:
            keep = self._drop_repeated_spots(refined, keep, 2.0 * tmap.resolution, dropped)
        from acdc_drake.planning.shots import shot_from_director, shot_from_refined

        value.set_value(([
            self._Waypoint(np.array([refined[k].x, refined[k].y, refined[k].z]), float(refined[k].yaw),
                           refined[k].description, extra={"pitch": float(getattr(refined[k], "pitch", 0.0)),
                                  "subject_bearing": getattr(refined[k], "subject_bearing", None)},
                           shot=shot_from_director(shots[k], refined[k].description) if shots[k] is not None
                           else shot_from_refined(refined[k]))
            for k in keep
        ], dropped))

    def _room_name(self, w) -> str | None:
        return self._room_of(np.array([w.x, w.y, w.z])) if self._room_of is not None else None

    def _drop_repeated_spots(self, refined, keep: list[int], min_separation_m: float, dropped: list) -> list[int]:
        kept: list[int] = []
        for k in keep:
            if kept:
                prev = refined[kept[-1]]
                gap = float(np.linalg.norm([refined[k].x - prev.x, refined[k].y - prev.y, refined[k].z - prev.z]))
                if gap < min_separation_m:
                    dropped.append({"description": refined[k].description,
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


class SceneSource(LeafSystem):
    """Output `scene`: the simulated building (a SceneModel).  Constant: no
    time, state or parameter invalidates what is computed from it (the
    reconstruction, direction, refinement and plan)."""

    def __init__(self, scene):
        super().__init__()
        self.DeclareAbstractOutputPort("scene", lambda: AbstractValue.Make(scene), lambda c, o: o.set_value(scene),
                                       prerequisites_of_calc={self.nothing_ticket()})


class OnboardCamera(LeafSystem):
    """Renders the gimballed onboard view at `fps` from the plant state and
    hands it to `writer` (the footage the flight films), or hands `writer`
    the camera pose where it renders itself (`append_pose`).  Input `scene`
    (the front end's SceneHandle) gives the renderer, made once per
    Context at `intrinsics`; the optional `camera_pitch` input (the gimbal
    joint's angle, rad) adds to the fixed mount pitch.  The optional
    `cut_region` input (an object with `inside(points)`, or None) cuts the
    footage where the camera is inside it: a writer with `cut(t)` is told
    instead of given the frame."""

    def __init__(self, writer, fps: float, intrinsics, camera_pitch_rad: float = 0.0,
                 camera_offset_B=(0.08, 0.0, -0.01), state_size: int = 17):
        super().__init__()
        self.writer = writer
        self._intrinsics = intrinsics
        self.pitch = camera_pitch_rad
        self.offset = np.asarray(camera_offset_B, float)
        self._state = self.DeclareVectorInputPort("state", state_size)
        self._gimbal = self.DeclareVectorInputPort("camera_pitch", 1)
        self._scene = self.DeclareAbstractInputPort("scene", AbstractValue.Make(object()))
        self._cut = self.DeclareAbstractInputPort("cut_region", AbstractValue.Make(object()))
        self._renderer = self.DeclareCacheEntry(
            "renderer", ValueProducer(allocate=lambda: AbstractValue.Make(None),
                                      calc=lambda c, v: v.set_value(self._scene.Eval(c).make_renderer(intrinsics))),
            {self._scene.ticket()})
        self.DeclarePeriodicPublishEvent(1.0 / fps, 0.0, self._shoot)

    def _shoot(self, context):
        from acdc_drake.control.dynamics import quat_to_rotation, quat_yaw
        from acdc_drake.core.camera import camera_pose

        x = np.asarray(self._state.Eval(context), float)
        q = x[3:7] / np.linalg.norm(x[3:7])
        R_WB = quat_to_rotation(q[None])[0]
        p_WC = x[:3] + R_WB @ self.offset
        pitch = self.pitch + (float(self._gimbal.Eval(context)[0]) if self._gimbal.HasValue(context) else 0.0)
        X_WC = camera_pose(*p_WC, float(quat_yaw(q)), pitch)
        region = self._cut.Eval(context) if self._cut.HasValue(context) else None
        if region is not None and hasattr(self.writer, "cut") and bool(region.inside(p_WC[None])[0]):
            self.writer.cut(context.get_time())
            return
        if hasattr(self.writer, "append_pose"):  # it renders the pose itself (in a second process)
            self.writer.append_pose(self._scene.Eval(context), self._intrinsics, X_WC)
        else:
            self.writer.append_data(self._renderer.Eval(context).render_color(X_WC))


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


@dataclass
class MissionHandles:
    """The systems of the mission diagram a caller reads or starts."""

    scene_source: object
    front_end: object
    director: object
    refiner: object
    planner_waypoints: PlannerWaypoints
    planner: object
    loop: object  # control.flight.ClosedLoop
    gimbal: object
    pitch_logger: object
    camera: OnboardCamera | None = None
    # Work started beside the diagram (the scan's frame embeddings while
    # SfM runs), stopped when the run ends: objects with `stop()`.
    background: list = field(default_factory=list)

    def stop_background(self) -> None:
        for job in self.background:
            job.stop()

    def upstream_ports(self):
        """(stage, output port) in the order the plan is computed."""
        return [("reconstruction", self.front_end.GetOutputPort("traversability_map")),
                ("direction", self.director.GetOutputPort("initial_waypoints")),
                ("refinement", self.refiner.GetOutputPort("refined_waypoints")),
                ("planning", self.planner.GetOutputPort("plan"))]


def MakeMissionDiagram(scenario, *, meshcat=None, setup=None, footage=None):  # noqa: N802 (Drake's naming)
    """The mission of `scenario` as one Diagram, and its `MissionHandles`.

    Builds only: nothing is scanned, directed, refined or planned until an
    output is evaluated.  `setup` (scene.setup.SceneSetup) gives the scene
    and the camera (built from the scenario when None); `footage` (an
    object with `append_data(image)`, or `append_pose(scene_handle, intrinsics,
    X_WC)` as control.footage.FootageRenderProcess has) adds the onboard
    camera; `meshcat` adds the vehicle's visualisation."""
    from acdc_drake.control.flight import add_closed_loop
    from acdc_drake.control.plant import CameraGimbal
    from acdc_drake.core.vehicle import load_vehicle
    from acdc_drake.director.system import DirectorSystem
    from acdc_drake.perception.backends import make_encoder
    from acdc_drake.perception.encoder import set_torch_threads
    from acdc_drake.planning.system import TrajectoryPlanner
    from acdc_drake.reconstruction.system import ReconstructionFrontEnd, planner_graph_clearance
    from acdc_drake.refinement.refiner import make_oracle, make_space, make_views
    from acdc_drake.refinement.system import PoseRefiner

    if setup is None:
        from acdc_drake.scene.setup import build_scene

        setup = build_scene(scenario)
    execution = scenario.execution
    builder = DiagramBuilder()

    scene_source = builder.AddNamedSystem("scene", SceneSource(setup.scene))
    background = []

    def embed_beside_sfm(sequence):
        # The mapper runs on one core; the frame embeddings retrieval needs
        # take the other instead of waiting for the reconstruction.
        from acdc_drake.perception.retrieval import BackgroundScanEmbedding

        _log("embedding the scan's frames for retrieval in a second process, beside SfM")
        background.append(BackgroundScanEmbedding(scenario.perception, sequence))

    front_end = builder.AddNamedSystem("reconstruction_front_end", ReconstructionFrontEnd.for_scene(
        scenario.reconstruction, setup.intrinsics, safety_margin_m=scenario.planning.safety_margin_m,
        before_sfm=embed_beside_sfm if scenario.perception.cache_embeddings else None))
    builder.Connect(scene_source.get_output_port(), front_end.GetInputPort("scene"))

    set_torch_threads(scenario.perception.num_threads)
    encoder = make_encoder(scenario.perception)
    director = builder.AddNamedSystem(
        "director", DirectorSystem(scenario.prompt, encoder, scenario.director, scenario.perception.top_k))
    builder.Connect(front_end.GetOutputPort("scan"), director.GetInputPort("scan"))
    builder.Connect(front_end.GetOutputPort("traversability_map"), director.GetInputPort("traversability_map"))

    # Refinement compares views at its own (smaller) size; the footage uses
    # the scenario's camera.
    rc = scenario.refinement
    space = make_space(rc)
    width, height = rc.render_width or setup.intrinsics.width, rc.render_height or setup.intrinsics.height
    refiner = builder.AddNamedSystem("pose_refiner", PoseRefiner(
        rc, None, make_oracle(rc, encoder=encoder),
        make_views=lambda handle: make_views(rc, handle.make_renderer, width, height, setup.intrinsics.fov_x_deg, space)))
    builder.Connect(director.GetOutputPort("initial_waypoints"), refiner.GetInputPort("initial_waypoints"))
    builder.Connect(front_end.GetOutputPort("scene"), refiner.GetInputPort("scene"))
    builder.Connect(front_end.GetOutputPort("traversability_map"), refiner.GetInputPort("traversability_map"))
    # The planner's A* graph keeps safety_margin_m plus a whole voxel
    # diagonal from occupied voxel centres (planning/tour.py).
    to_planner = builder.AddNamedSystem("planner_waypoints", PlannerWaypoints(
        room_of=lambda p: getattr(setup.scene.room_at(p), "name", None),
        clearance_of=lambda tmap: planner_graph_clearance(scenario.planning.safety_margin_m, tmap.resolution),
        director_shots_port=True))
    builder.Connect(refiner.GetOutputPort("refined_waypoints"), to_planner.GetInputPort("refined_waypoints"))
    builder.Connect(director.GetOutputPort("shots"), to_planner.GetInputPort("director_shots"))
    builder.Connect(front_end.GetOutputPort("traversability_map"), to_planner.GetInputPort("traversability_map"))
    planner = builder.AddNamedSystem("trajectory_planner", TrajectoryPlanner(None, planning_with_asked_length(
        scenario.planning, scenario.prompt)))
    builder.Connect(to_planner.GetOutputPort("waypoints"), planner.GetInputPort("waypoints"))
    builder.Connect(front_end.GetOutputPort("traversability_map"), planner.GetInputPort("traversability_map"))
    builder.Connect(director.GetOutputPort("keep_out_of_view"), planner.GetInputPort("keep_out_of_view"))

    vehicle = load_vehicle(scenario.control.vehicle.vehicle)
    # A disturbance draw varies the hardware as execution.variation says;
    # without one the flight is the nominal one.
    loop = add_closed_loop(builder, vehicle, scenario.control, execution.hardware if execution.hardware_like else None,
                           variation=execution.variation if execution.disturbance_draw is not None else None)
    builder.Connect(planner.GetOutputPort("position_trajectory"), loop.controller.GetInputPort("position_trajectory"))
    builder.Connect(planner.GetOutputPort("yaw_trajectory"), loop.controller.GetInputPort("yaw_trajectory"))
    builder.Connect(front_end.GetOutputPort("traversability_map"), loop.controller.GetInputPort("landing_map"))

    # The camera's pitch joint follows the planned pitch (top-down shots,
    # orbits of low subjects).
    gimbal = builder.AddNamedSystem("camera_gimbal", CameraGimbal())
    builder.Connect(planner.GetOutputPort("camera_pitch_trajectory"), gimbal.GetInputPort("pitch_trajectory"))
    pitch_logger = LogVectorOutput(gimbal.GetOutputPort("camera_pitch"), builder, 0.01)
    pitch_logger.set_name("camera_pitch_logger")
    camera = None
    if footage is not None:
        camera = builder.AddNamedSystem("onboard_camera", OnboardCamera(
            footage, execution.footage_fps, setup.intrinsics, math.radians(execution.camera_pitch_deg)))
        builder.Connect(loop.plant.GetOutputPort("state"), camera.GetInputPort("state"))
        builder.Connect(gimbal.GetOutputPort("camera_pitch"), camera.GetInputPort("camera_pitch"))
        builder.Connect(front_end.GetOutputPort("scene"), camera.GetInputPort("scene"))
        if execution.cut_excluded_rooms:
            builder.Connect(director.GetOutputPort("excluded_rooms"), camera.GetInputPort("cut_region"))

    if meshcat is not None:
        from pydrake.geometry import MeshcatVisualizer, SceneGraph

        from acdc_drake.control.visual import add_quadrotor_geometry

        scene_graph = builder.AddNamedSystem("visual_scene_graph", SceneGraph())
        add_quadrotor_geometry(builder, scene_graph, loop.plant.GetOutputPort("state"))
        MeshcatVisualizer.AddToBuilder(builder, scene_graph, meshcat)

    diagram = builder.Build()
    diagram.set_name("acdc_mission")
    return diagram, MissionHandles(scene_source, front_end, director, refiner, to_planner, planner, loop, gimbal,
                                   pitch_logger, camera, background)


def run_mission(scenario, setup, out_dir: Path, meshcat=None) -> MissionResult:
    """Build the mission diagram for `scenario`, create its Context, fly the
    plan (filming it) and write the outputs."""
    from pydrake.systems.analysis import Simulator

    from acdc_drake.control.flight import MAX_STEP_S, flight_result
    from acdc_drake.control.footage import FootageRenderProcess

    timings: dict[str, float] = {}
    t0 = time.time()
    out_dir.mkdir(parents=True, exist_ok=True)
    execution = scenario.execution
    footage_path = out_dir / "footage.mp4"
    # The footage renders in a second process beside the simulation.
    writer = FootageRenderProcess(footage_path.with_suffix(".tmp.mp4"), execution.footage_fps)
    h = None
    try:
        diagram, h = MakeMissionDiagram(scenario, meshcat=meshcat, setup=setup, footage=writer)
        simulator = Simulator(diagram)
        context = simulator.get_mutable_context()
        if execution.disturbance_draw is not None:
            # Before the plant's initial state is set: drawing the Context
            # resets every state to its (random) default.
            from pydrake.common import RandomGenerator

            diagram.SetRandomContext(context, RandomGenerator(execution.disturbance_draw))
        # The plan, pulled through the agent stage by stage (direction
        # refuses a prompt whose subjects the scan does not show before any
        # refinement), timing each; the flight's length is the plan's.
        _log("reconstruction front end: exploration scan, SfM + pose graph, traversability (computed once per scan, then cached)")
        for stage, port in h.upstream_ports():
            t1 = time.time()
            port.Eval(port.get_system().GetMyContextFromRoot(context))
            timings[stage] = time.time() - t1
            raise_if_interrupted()
            _log(f"{stage}: done in {timings[stage]:.1f} s")
        h.stop_background()
        plan = h.planner.GetOutputPort("plan").Eval(h.planner.GetMyContextFromRoot(context))
        waypoints = h.planner_waypoints.GetOutputPort("waypoints").Eval(h.planner_waypoints.GetMyContextFromRoot(context))
        _log(f"plan: {plan.duration:.1f} s through {len(waypoints)} waypoints ({plan.status})")
        if not plan.optimal and "infeasible" in str(plan.status).lower():
            raise AcdcSolverError(f"planner: {plan.status}")
        from acdc_drake.planning.checks import check_plan_meets_constraints

        check_plan_meets_constraints(plan, scenario.planning.solver)
        duration = plan.duration + execution.settle_s
        h.loop.set_initial_state(context, h.loop.hover_at(waypoints[0].position, waypoints[0].yaw))
        simulator.get_mutable_integrator().set_maximum_step_size(MAX_STEP_S)
        if meshcat is not None:
            meshcat.StartRecording(frames_per_second=30.0, set_visualizations_while_recording=False)
        _log(f"flying {duration:.1f} s ({'hardware-like plant' if h.loop.hardware else 'ideal simulation'}), "
             f"filming at {execution.footage_fps:g} fps")
        t1 = time.time()
        simulator.Initialize()
        progress = CountedProgress("acdc", "flight", int(np.ceil(duration)), unit="s simulated")
        t = 0.0
        while t < duration:
            t = min(duration, t + 2.0)
            simulator.AdvanceTo(t)
            progress.update(int(np.ceil(t)))
        progress.close()
        writer.close()  # the last frames rendered and encoded
        timings["flight_and_footage"] = time.time() - t1
        cuts = writer.cut_intervals()
        if cuts:
            region = h.director.GetOutputPort("excluded_rooms").Eval(h.director.GetMyContextFromRoot(context))
            _log(f"footage: cut {sum(b - a for a, b in cuts):.1f} s where the flight crosses "
                 f"{', '.join(region.rooms)} (excluded): " + ", ".join(f"{a:.1f}-{b:.1f} s" for a, b in cuts))
        _log(f"flight and footage: done in {timings['flight_and_footage']:.1f} s")
    except BaseException:
        writer.abort()
        if h is not None:
            h.stop_background()
        raise
    footage_path.with_suffix(".tmp.mp4").replace(footage_path)

    flight = flight_result(h.loop, context)
    files = {"footage": footage_path}
    metrics = {}
    if getattr(setup, "scene", None) is not None:
        import json

        from acdc_drake.control.footage_metrics import judge_flight
        from acdc_drake.core.camera import CameraIntrinsics
        from acdc_drake.scene.renderer import SceneRenderer

        t1 = time.time()
        plog = h.pitch_logger.FindLog(context)
        flown_pitch = lambda t: np.interp(t, plog.sample_times(), plog.data()[0]) + h.camera.pitch  # noqa: E731
        judge = SceneRenderer(setup.scene, CameraIntrinsics(320, 240, setup.intrinsics.fov_x_deg))
        shot_list = h.director.GetOutputPort("shot_list").Eval(h.director.GetMyContextFromRoot(context))
        metrics = judge_flight(plan, flight, setup.scene, judge, pitch_of_time=flown_pitch,
                               excluded=excluded_truth(setup.scene, getattr(shot_list, "excluded", [])),
                               cut=writer.cut_intervals())
        (out_dir / "metrics.json").write_text(json.dumps(metrics, indent=1))
        files["metrics"] = out_dir / "metrics.json"
        timings["footage_metrics"] = time.time() - t1
        _log(f"footage metrics: done in {timings['footage_metrics']:.1f} s")
    if meshcat is not None:
        meshcat.StopRecording()
        meshcat.PublishRecording()
    timings["total"] = time.time() - t0

    def port_value(system, name):
        return system.GetOutputPort(name).Eval(system.GetMyContextFromRoot(context))

    return MissionResult(
        initial_waypoints=list(port_value(h.director, "initial_waypoints")),
        refined_waypoints=list(port_value(h.refiner, "refined_waypoints")),
        plan=plan,
        flight=flight,
        environment_text=port_value(h.director, "environment"),
        shot_list=port_value(h.director, "shot_list"),
        footage_frames=writer.frames,
        dropped_waypoints=[d["description"] for d in h.planner_waypoints.dropped(context)],
        dropped_waypoint_details=h.planner_waypoints.dropped(context),
        unreachable_visited_rooms=list(port_value(h.front_end, "unreachable_visited_rooms")),
        view_renderer=h.refiner.views_in(context).renderer,
        files=files,
        timings_s=timings,
        footage_metrics=metrics,
    )
