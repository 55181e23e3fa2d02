"""Shots, judged from the footage: one flight per shot type on each scene
where its subject exists, and the ACDC project-page prompts against two
baselines.

Everything runs from the cached scans (a scene whose reconstruction is not
cached is skipped and listed): the reconstruction front end, the offline
encoder's retrieval of a waypoint from the scan, the shot planned as
constraints of the time-optimal program (planning/shot_tour.py), and the
plan's camera path (position, locked or splined heading, gimbal pitch)
rendered as label + depth images at 5 fps (control/footage_metrics.py;
labels are evaluation only).  With --fly each plan is also flown by the
MPCC on the ideal plant and the flown camera path is judged instead.

Part 1, shot types: for each type a subject class the scene has; the
waypoint is the first the director (grounding + retrieval, as in a run)
chooses for "Show me the <class or room>", refined as a run refines it
(with that shot type's priors; `--unrefined` plans at the retrieved frame,
to measure the planner alone), and the shot type is set by the bench.  Reported per flight:
subject_screen_time, orbit in_frame_fraction, blocked_view_time_s, 1 kHz
violations, minimum clearance (ground-truth signed distance along the flown
path), measured speed on slow shots, planner solve time.

Part 2, prompts: for each project-page prompt (analysis/prompts/suite.yaml)
three flights: ACDC (director, refinement, shots), baseline (a) a
room-by-room tour of the whole building that ignores the prompt, baseline
(b) the director's retrieved waypoints without refinement or shots.
prompt_alignment = share of the footage whose frames show an asked subject
(the camera in an asked room, or an asked object covering >= 5 % of the
frame) minus the share showing an excluded one; beats_baselines when ACDC's
is higher than both.

    python analysis/bench_shots.py --out analysis/bench_shots.json
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import math
import os
import sys
import time
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))

SCENARIOS = {"cottage": "default", "restaurant": "restaurant", "luxury": "luxury"}
FPS = 5.0
EVAL_SIZE = (320, 240)
# Per shot type: subject classes in order of preference (the first the
# scene has is used), or None for a room shot with its room types.
SUBJECTS = {
    "establishing": (None, ["living_room", "dining_hall", "living_area", "entrance"]),
    "close": (["fridge", "stove", "bed", "sofa"], None),
    "orbit": (["dining_table", "coffee_table", "bed", "kitchen_island"], None),
    "reveal": (["sofa", "bed", "dining_table"], None),
    "dolly_in": (["bed", "sofa", "bathtub", "dining_table"], None),
    "pan": (None, ["living_room", "dining_hall", "living_area", "kitchen"]),
    "rise": (None, ["kitchen", "commercial_kitchen", "study", "bedroom"]),
    "top_down": (["dining_table", "coffee_table", "bed"], None),
}
PACE = {"orbit": "slow", "pan": "slow", "reveal": "slow", "dolly_in": "slow"}
TOUR_PROMPT = "Show me every room of the building, one room after the other."


def log(message: str) -> None:
    print(f"[bench_shots] {message}", file=sys.stderr, flush=True)


def reconstruction_cached(scene: str) -> bool:
    poses = REPO / ".cache" / "reconstruction" / "poses"
    return poses.is_dir() and any(p.name.startswith(f"{scene}_") and (p / "COMPLETE").exists()
                                  for p in poses.iterdir())


class SceneBench:
    """The cached front end, encoder and judge renderer of one scene."""

    def __init__(self, scene_kind: str, threads: int = 1, fly: bool = False):
        from acdc_drake.core.camera import CameraIntrinsics
        from acdc_drake.perception.backends import make_encoder
        from acdc_drake.perception.encoder import set_torch_threads
        from acdc_drake.reconstruction.system import ReconstructionFrontEnd
        from acdc_drake.scenario import load_scenario
        from acdc_drake.scene.renderer import SceneRenderer
        from acdc_drake.scene.setup import build_scene

        self.kind, self.fly = scene_kind, fly
        self.scenario = load_scenario(REPO / "scenarios" / "default.yaml", SCENARIOS[scene_kind])
        self.scenario.perception.num_threads = threads
        self.scenario.refinement.progress = False
        self.setup = build_scene(self.scenario)
        t0 = time.perf_counter()
        self.frontend = ReconstructionFrontEnd.from_scene(self.setup.scene, self.scenario.reconstruction,
                                                          self.setup.intrinsics)
        log(f"{scene_kind}: front end {time.perf_counter() - t0:.0f} s")
        set_torch_threads(threads)
        self.encoder = make_encoder(self.scenario.perception)
        self.scan = self.frontend.exploration_scan
        self.tmap = self.frontend.result.traversability
        self.judge = SceneRenderer(self.setup.scene, CameraIntrinsics(*EVAL_SIZE, self.setup.intrinsics.fov_x_deg))
        self._retriever = None
        self._directed = {}
        self.subject_prompt = ""

    @property
    def scene(self):
        return self.setup.scene

    def direct(self, prompt: str):
        """The director's (initial waypoints, directed waypoints) for a
        prompt, once per prompt (each call embeds and describes the scan)."""
        from acdc_drake.director.system import direct_scan

        if prompt not in self._directed:
            t0 = time.perf_counter()
            initial, _, directed = direct_scan(prompt, self.scan, self.encoder, self.scenario.director,
                                               self.scenario.perception.top_k, log=lambda m: None, tmap=self.tmap)
            self._directed[prompt] = (initial, directed)
            log(f"{self.kind}: direction of {prompt[:50]!r} {time.perf_counter() - t0:.0f} s")
        return self._directed[prompt]

    def subject_waypoints(self):
        """One director call for every shot type's subject candidates the
        scene has: 'Show me the living room, the fridge, ...'."""
        from acdc_drake.control.footage_metrics import object_instances

        have = {i[0] for i in object_instances(self.scene)}
        names = []
        for classes, room_types in SUBJECTS.values():
            for c in classes or []:
                if c in have and c not in names:
                    names.append(c)
            for t in room_types or []:
                if any(r.room_type == t for r in self.scene.rooms) and t not in names:
                    names.append(t)
        prompt = "Show me " + ", ".join(f"the {n.replace('_', ' ')}" for n in names) + "."
        self.subject_prompt = prompt
        return self.direct(prompt)

    def refine(self, initial, iterations: int = 0):
        """The initial waypoints refined as a run refines them (the
        scenario's refinement, `iterations` if given)."""
        from acdc_drake.refinement.refiner import make_oracle, make_space, make_views
        from acdc_drake.refinement.system import RefinementCache, refine_waypoints, refinement_identity

        rc = dataclasses.replace(self.scenario.refinement, iterations=iterations or self.scenario.refinement.iterations)
        views = make_views(rc, self.frontend.scene_handle.make_renderer,
                           rc.render_width or self.setup.intrinsics.width,
                           rc.render_height or self.setup.intrinsics.height, self.setup.intrinsics.fov_x_deg,
                           make_space(rc))
        oracle = make_oracle(rc, encoder=self.encoder)
        # The run's refinement cache: a waypoint a run (or an earlier bench)
        # refined the same way is read back.
        identity = refinement_identity(self.frontend.scene_handle, oracle, views) if rc.cache else None
        cache = RefinementCache(identity) if identity else None
        return refine_waypoints(list(initial), views, oracle, rc, self.tmap, cache)

    def retriever(self):
        from acdc_drake.perception.retrieval import FrameRetriever

        if self._retriever is None:
            frames = [self.scan.frame(i) for i in range(self.scan.num_frames)]
            self._retriever = FrameRetriever(self.encoder, frames, self.scan.X_WC)
        return self._retriever

    def retrieve_pose(self, text: str):
        from acdc_drake.core.camera import pose_from_transform

        best = self.retriever().retrieve([text], k=1)[0].frames[0]
        x, y, z, yaw, _, _ = pose_from_transform(best.X_WC)
        return np.array([x, y, z]), yaw, best.index

    def fly_and_judge(self, plan, subjects=None, excluded=None):
        from acdc_drake.control.flight import fly
        from acdc_drake.control.footage import onboard_camera_poses
        from acdc_drake.control.footage_metrics import planned_camera_poses, render_frames
        from acdc_drake.control.reference import ReferencePath
        from acdc_drake.core.vehicle import load_vehicle

        vehicle = load_vehicle(self.scenario.control.vehicle.vehicle)
        out = {"flight_s": float(plan.duration), "flown": bool(self.fly)}
        if not self.fly:
            # The plan's own camera path (a perfect tracker), checked at 1 kHz.
            times, poses = planned_camera_poses(plan, FPS)
            frames = render_frames(self.judge, self.scene, times, poses, 1.0 / FPS)
            s = plan.samples(1000.0)
            out["min_clearance_m"] = float(self.scene.signed_distance(s["position"]).min())
            return None, frames, out
        ref = ReferencePath(plan.position_trajectory(), plan.yaw_trajectory())
        t0 = time.perf_counter()
        flight = fly(ref, vehicle, self.scenario.control, None, duration_s=plan.duration + 1.0)
        out["fly_wall_s"] = time.perf_counter() - t0
        pitch = plan.pitch.evaluate if plan.pitch is not None else 0.0
        times, poses = onboard_camera_poses(flight, FPS, True, pitch)
        frames = render_frames(self.judge, self.scene, times, poses, 1.0 / FPS)
        d = self.scene.signed_distance(flight.positions)
        out.update({"min_clearance_m": float(d.min()),
                    "collisions": int(np.sum((d[1:] < vehicle.collision_radius_m) & (d[:-1] >= vehicle.collision_radius_m))),
                    "max_flown_speed_m_s": float(np.linalg.norm(flight.states[:, 7:10], axis=1).max())})
        return flight, frames, out


# ---- part 1 -------------------------------------------------------------------
def shot_flight(sb: SceneBench, shot_type: str, args) -> dict:
    from acdc_drake.control.footage_metrics import ShotTruth, TruthSubject, footage_metrics
    from acdc_drake.core.waypoints import Waypoint
    from acdc_drake.planning.shots import PACE_HOLD_S, ShotPlan
    from acdc_drake.planning.tour import plan_tour

    classes, room_types = SUBJECTS[shot_type]
    pace = PACE.get(shot_type, "normal")
    from acdc_drake.control.footage_metrics import object_instances

    inst = object_instances(sb.scene)
    # Candidate subjects the scene has, in order of preference.  The
    # director grounds each in its room and picks the frame, as a run does;
    # a subject whose waypoint the director puts in another room (a
    # perception miss, judged by the labels) is listed and the next tried,
    # so that the planner's shot is what is measured.
    if classes:
        options = [(c, None) for c in classes if any(i[0] == c for i in inst)]
    else:
        options = [(None, r) for t in room_types for r in sb.scene.rooms if r.room_type == t][:3]
    if not options:
        return {"shot_type": shot_type, "skipped": f"the {sb.kind} has none of {classes or room_types}"}
    misses = []
    first = d = None
    for cls, room in options:
        words = (cls or room.room_type).replace("_", " ")
        pick = [(w, dd) for w, dd in zip(*sb.subject_waypoints()) if words in w.description]
        if not pick:
            misses.append(f"{words!r}: no waypoint of the director's subject tour describes it")
            continue
        first, d = pick[0]
        p = np.array([first.x, first.y, first.z])
        at = getattr(sb.scene.room_at(p), "name", None)
        hits = [i for i in inst if i[0] == cls and i[1] == at] if cls else []
        if (cls and hits) or (room is not None and at == room.name):
            ask = f"the {words}"
            break
        misses.append(f"{words!r}: waypoint in the {at}")
    else:
        return {"scene": sb.kind, "shot_type": shot_type, "skipped": "no director waypoint in the subject's room",
                "director_misses": misses}
    yaw, frame, text = first.yaw, d.frame_index, first.description
    refine_s, extra = 0.0, {}
    if not args.unrefined:
        # The shot is planned at the refined pose, as in a run; the
        # refinement's priors are the shot type's.
        t0 = time.perf_counter()
        refined = sb.refine([dataclasses.replace(first, shot_type=shot_type)], args.iterations)[0]
        refine_s = time.perf_counter() - t0
        p, yaw = np.array([refined.x, refined.y, refined.z]), refined.yaw
        extra = {"subject_bearing": refined.subject_bearing}  # where the refinement found the subject
    wp = Waypoint(p, yaw, text, extra=extra, shot=ShotPlan(shot_type, pace, PACE_HOLD_S[pace]))
    t0 = time.process_time()
    plan = plan_tour([wp], sb.tmap, sb.scenario.planning)
    plan_cpu = time.process_time() - t0
    rec = plan.shots[0]
    if classes:
        subject = np.asarray(rec["subject"])
        best = min(hits, key=lambda h: float(np.linalg.norm(h[2] - subject)))
        truth = TruthSubject(best[1], best[0], best[2])
    else:
        truth = TruthSubject(room.name)
    flight, frames, fl = sb.fly_and_judge(plan)
    m = footage_metrics(frames, [ShotTruth(rec["t_start"], rec["t_end"], truth, rec["flown_type"])])
    s = plan.samples(1000.0)
    in_shot = (s["t"] >= rec["t_start"]) & (s["t"] <= rec["t_end"])
    out = {
        "scene": sb.kind, "shot_type": shot_type, "flown_type": rec["flown_type"], "pace": pace,
        "asked": ask, "director_prompt": sb.subject_prompt, "waypoint_description": text, "scan_frame": int(frame), "subject_truth": truth.text(),
        "waypoint_room_truth": at, "director_misses": misses, "refined": not args.unrefined,
        "refinement_s": refine_s,
        "subject_screen_time": m["shots"][0]["subject_screen_time"],
        "blocked_view_time_s": m["blocked_view_time_s"],
        "violations_1khz": float(s["violation_ratio"]), "planned_min_clearance_m": float(
            sb.scene.signed_distance(s["position"]).min()),
        "planned_max_speed_in_shot_m_s": float(s["speed"][in_shot].max()) if in_shot.any() else 0.0,
        "planner_solve_s": float(plan.solve_s), "planner_cpu_s": plan_cpu, "plan_s": float(plan.plan_s),
        "arc_deg": rec["arc_deg"], "radius_m": rec["radius_m"], "move_m": rec["move_m"], "notes": rec["notes"],
        **fl,
    }
    if "in_frame_fraction" in m["shots"][0]:
        out["in_frame_fraction"] = m["shots"][0]["in_frame_fraction"]
    if classes:
        # How far the subject point the planner placed from the map lies
        # from the object's true centre (evaluation only).
        out["subject_error_m"] = float(np.linalg.norm(truth.center - subject))
        out["subject_error_xy_m"] = float(np.linalg.norm((truth.center - subject)[:2]))
    if pace == "slow" and flight is not None:
        t = flight.times
        shot_mask = (t >= rec["t_start"]) & (t <= rec["t_end"])
        out["flown_max_speed_in_shot_m_s"] = float(np.linalg.norm(flight.states[shot_mask, 7:10], axis=1).max())
    return out


# ---- part 2 -------------------------------------------------------------------
def load_prompts():
    import yaml

    suite = yaml.safe_load((REPO / "analysis" / "prompts" / "suite.yaml").read_text())
    items = suite["prompts"] if isinstance(suite, dict) else suite
    return [p for p in items if p.get("category") == "project_page"]


def rooms_of_types(scene, types) -> list:
    out = []
    for t in types or []:
        out += [r.name for r in scene.rooms if r.room_type == t or r.name == t or r.name.startswith(t)]
    return sorted(set(out))


def alignment(frames, asked_rooms, excluded_rooms) -> dict:
    from acdc_drake.control.footage_metrics import TruthSubject, seen, visible_or_inside

    asked = np.zeros(len(frames.times), bool)
    for r in asked_rooms:
        asked |= seen(frames, TruthSubject(r))
    shown = np.zeros(len(frames.times), bool)
    for r in excluded_rooms:
        shown |= visible_or_inside(frames, TruthSubject(r))
    rooms_seen = sorted({r for r in asked_rooms if seen(frames, TruthSubject(r)).any()})
    return {"asked_share": float(asked.mean()), "excluded_share": float(shown.mean()),
            "excluded_time_s": float(shown.sum() * frames.dt), "prompt_alignment": float(asked.mean() - shown.mean()),
            "asked_rooms_seen": rooms_seen, "asked_rooms_missed": sorted(set(asked_rooms) - set(rooms_seen))}


def plan_waypoints(sb: SceneBench, waypoints, shots: bool):
    from acdc_drake.mission import PlannerWaypoints
    from acdc_drake.planning.tour import plan_tour

    clearance = sb.scenario.planning.safety_margin_m + math.sqrt(3) * sb.tmap.resolution
    system = PlannerWaypoints(sb.tmap, clearance)
    ctx = system.CreateDefaultContext()
    system.get_input_port().FixValue(ctx, list(waypoints))
    wps = list(system.get_output_port().Eval(ctx))
    if not shots:
        for w in wps:
            w.shot = None
    t0 = time.process_time()
    plan = plan_tour(wps, sb.tmap, sb.scenario.planning)
    return plan, time.process_time() - t0


def prompt_flights(sb: SceneBench, item, args) -> dict:
    from acdc_drake.control.footage_metrics import footage_metrics, truth_subject_of_shot, ShotTruth

    sc = sb.scenario
    expect = item.get("expect", {})
    asked = rooms_of_types(sb.scene, expect.get("include"))
    excluded = rooms_of_types(sb.scene, expect.get("exclude"))
    initial, directed = sb.direct(item["prompt"])
    rc = dataclasses.replace(sc.refinement, iterations=args.iterations or sc.refinement.iterations)
    t0 = time.perf_counter()
    refined = sb.refine(initial, rc.iterations)
    refine_s = time.perf_counter() - t0
    # The director's shots ride on the refined waypoints to the planner.
    for w, d in zip(refined, directed):
        shot = getattr(d, "shot", None)
        if shot is not None:
            w.shot_type, w.pace, w.hold_s = shot.shot_type, shot.pace, float(shot.hold_s)
    tour, _ = sb.direct(TOUR_PROMPT)
    out = {"id": item["id"], "scene": sb.kind, "prompt": item["prompt"], "asked_rooms": asked,
           "excluded_rooms": excluded, "refinement_iterations": rc.iterations, "refinement_s": refine_s}
    for name, wps, shots in (("acdc", refined, True), ("baseline_tour", tour, False),
                             ("baseline_unrefined", initial, False)):
        try:
            plan, plan_cpu = plan_waypoints(sb, wps, shots)
        except Exception as e:  # an arm that cannot fly is recorded, not hidden
            out[name] = {"error": f"{type(e).__name__}: {e}"}
            log(f"{item['id']} {name}: {e}")
            continue
        flight, frames, fl = sb.fly_and_judge(plan)
        entry = {"waypoints": len(plan.waypoints), "shot_types": [s["flown_type"] for s in plan.shots],
                 "planner_cpu_s": plan_cpu, "planner_solve_s": float(plan.solve_s),
                 "violations_1khz": float(plan.samples(1000.0)["violation_ratio"]), **fl,
                 **alignment(frames, asked, excluded)}
        if plan.shots:
            truths = [ShotTruth(r["t_start"], r["t_end"], truth_subject_of_shot(r, sb.scene, w.position),
                                r["flown_type"]) for r, w in zip(plan.shots, plan.waypoints)]
            m = footage_metrics(frames, truths)
            entry.update({"subject_screen_time": m["subject_screen_time"], "order_ok": m["order_ok"],
                          "blocked_view_time_s": m["blocked_view_time_s"],
                          "per_shot_screen_time": [s["subject_screen_time"] for s in m["shots"]]})
            if "orbit_in_frame_fraction" in m:
                entry["orbit_in_frame_fraction"] = m["orbit_in_frame_fraction"]
        out[name] = entry
        log(f"{item['id']} {name}: alignment {entry['prompt_alignment']:.3f}, {plan.duration:.0f} s flight")
    scores = {k: out[k].get("prompt_alignment", -np.inf) for k in ("acdc", "baseline_tour", "baseline_unrefined")}
    out["beats_baselines"] = bool(scores["acdc"] > max(scores["baseline_tour"], scores["baseline_unrefined"]))
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", type=Path, required=True)
    ap.add_argument("--parts", default="1,2", help="comma-separated: 1 shot types, 2 prompts")
    ap.add_argument("--scenes", default="cottage,restaurant,luxury")
    ap.add_argument("--shots", default=",".join(SUBJECTS))
    ap.add_argument("--prompts", default="", help="comma-separated ids (default: all six)")
    ap.add_argument("--iterations", type=int, default=0, help="refinement iterations (0: the scenario's)")
    ap.add_argument("--unrefined", action="store_true",
                    help="part 1 plans each shot at the director's retrieved frame, without refinement (the "
                         "planner alone); default: at the refined pose, as a run does")
    ap.add_argument("--fly", action="store_true",
                    help="fly each plan with the MPCC on the ideal plant and judge the flown camera path "
                         "(about 10x slower than real time on a shared core); default: the plan's camera path")
    args = ap.parse_args()
    parts = {int(p) for p in args.parts.split(",") if p}
    from provenance import finish, start

    prov = start()
    result = {"command": " ".join(sys.argv), "started": time.strftime("%Y-%m-%d %H:%M:%S"),
              "load_average_at_start": list(os.getloadavg()), "cpu_count": os.cpu_count(), "skipped_scenes": {},
              "shot_flights": [], "prompts": []}
    benches = {}
    prompts = load_prompts()
    if args.prompts:
        prompts = [p for p in prompts if p["id"] in args.prompts.split(",")]
    for kind in args.scenes.split(","):
        if not reconstruction_cached(kind):
            result["skipped_scenes"][kind] = "reconstruction not cached (.cache/reconstruction/poses)"
            log(f"{kind}: skipped, reconstruction not cached")
            continue
        benches[kind] = sb = SceneBench(kind, fly=args.fly)
        if 1 in parts:
            for t in args.shots.split(","):
                r = shot_flight(sb, t, args)
                result["shot_flights"].append(r)
                log(f"{kind} {t}: " + ", ".join(f"{k} {v:.3f}" if isinstance(v, float) else f"{k} {v}"
                                                for k, v in r.items() if k in (
                                                    "flown_type", "subject_screen_time", "in_frame_fraction",
                                                    "min_clearance_m", "violations_1khz", "planner_solve_s",
                                                    "skipped")))
                args.out.write_text(json.dumps(result, indent=1))
        if 2 in parts:
            for item in prompts:
                if item["scene"] == kind:
                    try:
                        result["prompts"].append(prompt_flights(sb, item, args))
                    except Exception as e:  # recorded with the prompt, not hidden
                        result["prompts"].append({"id": item["id"], "scene": kind, "prompt": item["prompt"],
                                                  "error": f"{type(e).__name__}: {e}", "beats_baselines": False})
                        log(f"{item['id']}: {e}")
                    args.out.write_text(json.dumps(result, indent=1))
    result["summary"] = summarize(result)
    result["finished"] = time.strftime("%Y-%m-%d %H:%M:%S")
    result["load_average_at_end"] = list(os.getloadavg())
    result["provenance"] = finish(prov)
    args.out.write_text(json.dumps(result, indent=1))
    print(json.dumps(result["summary"], indent=1))


def summarize(result) -> dict:
    flights = [f for f in result["shot_flights"] if "skipped" not in f]
    s = {"shot_flights": len(flights)}
    if flights:
        s["subject_screen_time_min"] = min(f["subject_screen_time"] for f in flights)
        s["shots_meeting_screen_time_0.8"] = sum(f["subject_screen_time"] >= 0.8 for f in flights)
        orbits = [f["in_frame_fraction"] for f in flights if "in_frame_fraction" in f]
        if orbits:
            s["orbit_in_frame_fraction_min"] = min(orbits)
        s["blocked_view_time_s_max"] = max(f["blocked_view_time_s"] for f in flights)
        s["violations_1khz_max"] = max(f["violations_1khz"] for f in flights)
        s["min_clearance_m"] = min(f["min_clearance_m"] for f in flights)
        slow = [f["flown_max_speed_in_shot_m_s"] for f in flights if "flown_max_speed_in_shot_m_s" in f]
        if slow:
            s["slow_flown_speed_max_m_s"] = max(slow)
        slow_plan = [f["planned_max_speed_in_shot_m_s"] for f in flights if f["pace"] == "slow"]
        if slow_plan:
            s["slow_planned_speed_max_m_s"] = max(slow_plan)
        s["planner_solve_s_max"] = max(f["planner_solve_s"] for f in flights)
        s["flown_types_differing"] = [f"{f['scene']} {f['shot_type']}->{f['flown_type']}" for f in flights
                                      if f["flown_type"] != f["shot_type"]]
    if result["prompts"]:
        s["beats_baselines"] = {p["id"]: p["beats_baselines"] for p in result["prompts"]}
        s["prompt_alignment"] = {p["id"]: {k: p.get(k, {}).get("prompt_alignment") for k in
                                           ("acdc", "baseline_tour", "baseline_unrefined")} for p in result["prompts"]}
    return s


if __name__ == "__main__":
    main()
