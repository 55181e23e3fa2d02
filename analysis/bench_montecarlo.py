"""Randomised flights of the mission's closed loop with Drake's MonteCarloSimulation.

    OMP_NUM_THREADS=1 python analysis/bench_montecarlo.py --out analysis/bench_montecarlo.json
    OMP_NUM_THREADS=1 python analysis/bench_montecarlo.py --flights 12 --parallelism 2 --out F.json

Flies the default scenario's tour (the plan `acdc run` flies: its director,
refinement and shot planner on the cached cottage scan, computed once at
the start) and planner tours (A*, corridor, time-optimal plan, yaw spline,
planned on each scene's ground-truth map) through the restaurant and the
luxury house; `--tours` adds the cottage tour the control bench flies
(`bench_mpcc.planner_tour`, 4 waypoints across the rooms).  The default
tour is long (about a minute of flight), so it gets
`--default-tour-flights` of the flights and the other tours share the
rest.  Each tour is one diagram, the
closed loop of `control.flight.add_closed_loop` (the mission's) on the
hardware-like plant, and every flight is a fresh Context of it with the
variation `SetRandomContext` draws: wind gusts, mass and inertia, command
latency, sensor noise, with some probability one rotor at reduced thrust,
and with some probability a stall of the flight computer (no control step
completes for half a second), which hands the flight to the hover-and-land
fallback (`FlightVariationConfig` below).  MonteCarloSimulation flies them in
chunks (`--chunk` flights per call, each call with its own generator
seed; the tours take turns); `--parallelism N` hands the chunks to N worker
processes (each builds its own diagrams: Diagrams do not pickle).  The JSON
is rewritten after every chunk; `--max-wall-s` stops starting chunks after
that long and the JSON says it stopped.

Per flight: collisions (SceneModel.signed_distance at every 10 ms against the
vehicle radius), min clearance, tracking error to the plan while tracking,
whether the flight completed (no fallback, no collision, within 0.3 m of the
last waypoint at the end), and for a fallback its reason and whether it
landed (touched down on the floor descending at most 0.5 m/s and drifting
at most 0.2 m/s, no collision before touchdown; a flight whose fallback has
not landed by the end is flown on for 15 s more).  Targets: 0 collisions;
completion >= 0.99 over the flights without a degraded rotor (and without
a stall, which ends the flight in the fallback by design); every fallback
lands without collision.
"""

from __future__ import annotations

import os

os.environ.setdefault("OMP_NUM_THREADS", "1")

import argparse  # noqa: E402
import dataclasses  # noqa: E402
import itertools  # noqa: E402
import json  # noqa: E402
import math  # noqa: E402
import multiprocessing  # noqa: E402
import platform  # noqa: E402
import shutil  # noqa: E402
import subprocess  # noqa: E402
import sys  # noqa: E402
import tempfile  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))

from acdc_drake.control.config import ControllerConfig, FlightVariationConfig, HardwareConfig  # noqa: E402

VARIATION = FlightVariationConfig(
    mass_spread=0.10, inertia_spread=0.15, latency_spread_s=0.010, noise_scale_range=[0.5, 2.0],
    random_seeds=True, degraded_rotor_probability=0.25, degraded_rotor_thrust=[0.75, 0.9],
    solver_stall_probability=0.1, solver_stall_window_s=[2.0, 8.0], solver_stall_s=0.5)
# Tours: (name, scene, number of waypoints picked across the rooms; 0:
# the default scenario's own plan).
TOURS = (("default", "cottage", 0), ("restaurant", "restaurant", 3), ("luxury", "luxury", 3),
         ("cottage", "cottage", 4))
DEFAULT_TOURS = "default,restaurant,luxury"
COMPLETE_WITHIN_M = 0.3
# A fallback has landed when it touches down (the plant has no ground
# contact, so touchdown is when the vehicle comes within its radius of the
# floor) no faster than this, drifting sideways no faster than this.
TOUCHDOWN_DESCENT_M_S = 0.5
TOUCHDOWN_DRIFT_M_S = 0.2
LANDING_EXTRA_S = 15.0
TOUCHDOWN_MARGIN_M = 0.05


def default_tour_json(path: Path) -> dict:
    """Plan the default scenario's tour as `acdc run` does (scan and
    reconstruction from the cache, direction, refinement, shot planning)
    and write its trajectory JSON to `path`; returns what it planned."""
    from acdc_drake.mission import MakeMissionDiagram
    from acdc_drake.planning.export import write_json
    from acdc_drake.scenario import load_scenario

    t0 = time.time()
    scenario = load_scenario(REPO / "scenarios" / "default.yaml", "default")
    diagram, h = MakeMissionDiagram(scenario)
    context = diagram.CreateDefaultContext()
    plan = h.planner.GetOutputPort("plan").Eval(h.planner.GetMyContextFromRoot(context))
    waypoints = h.planner_waypoints.GetOutputPort("waypoints").Eval(h.planner_waypoints.GetMyContextFromRoot(context))
    write_json(path, plan.position, plan.yaw, plan.model, plan.chart)
    return {"prompt": scenario.prompt, "waypoints": len(waypoints), "plan_duration_s": float(plan.duration),
            "planned_in_s": round(time.time() - t0, 1)}


def reference_from_json(path):
    from acdc_drake.control.reference import ReferencePath
    from acdc_drake.planning.export import read_json

    position, yaw = read_json(path)
    return ReferencePath(position, yaw)


def plan_tour_reference(scene_name: str, n_waypoints: int):
    """(ReferencePath, plan, scene) of a planner tour."""
    from acdc_drake.control.reference import ReferencePath
    from acdc_drake.core.vehicle import load_vehicle
    from acdc_drake.planning.config import PlannerConfig
    from acdc_drake.planning.tour import plan_tour
    from acdc_drake.planning.tour_waypoints import tour_waypoints
    from acdc_drake.scene import load_scene
    from acdc_drake.scene.traversability import load_or_compute_traversability

    scene = load_scene(scene_name)
    tmap = load_or_compute_traversability(scene)
    cfg = PlannerConfig()
    radius = cfg.safety_margin_m + math.sqrt(3.0) * tmap.resolution + 0.05
    plan = plan_tour(tour_waypoints(scene, tmap, n_waypoints, radius), tmap, cfg, vehicle=load_vehicle("indoor_quad"))
    return ReferencePath(plan.position_trajectory(), plan.yaw_trajectory()), plan, scene


def flight_summary(flight, scene, config: ControllerConfig) -> dict:
    from acdc_drake.control.flight import count_collisions

    ref = flight.reference
    log = flight.log
    modes = np.asarray(log.mode)
    fallback_at = float(log.times[int(np.argmax(modes != "tracking"))]) if np.any(modes != "tracking") else None
    t = flight.times
    tracking = (t <= ref.duration) & (t < (fallback_at if fallback_at is not None else np.inf))
    err = np.linalg.norm(flight.positions[tracking] - ref.position(ref.t_start + t[tracking]), axis=1)
    radius = flight.vehicle.collision_radius_m
    checked = flight.positions
    touchdown = None
    if fallback_at is not None:
        # The fallback lands on the floor (the floor is an obstacle): the
        # check runs up to touchdown, when the vehicle comes within its
        # radius of the floor height while landing.
        low = (t >= fallback_at) & (flight.positions[:, 2] <= config.floor_z_m + radius + TOUCHDOWN_MARGIN_M)
        if np.any(low):
            touchdown = int(np.argmax(low))
            checked = flight.positions[:touchdown]
    collisions, clearance = count_collisions(checked, scene, radius)
    final_err = float(np.linalg.norm(flight.positions[-1] - ref.position(ref.t_end)))
    out = {
        "variation": flight.variation,
        "degraded_rotor": flight.variation["degraded_rotor"] >= 0,
        "solver_stall": flight.variation.get("solver_stall_at_s") is not None,
        "collisions": collisions,
        "min_clearance_m": clearance,
        "max_tracking_error_m": float(err.max()) if err.size else float("nan"),
        "rmse_m": float(np.sqrt(np.mean(err**2))) if err.size else float("nan"),
        "tracking_errors_m": err,
        "final_error_m": final_err,
        "solver_failures": int(len(log.success) - int(np.sum(log.success))),
        "fallback": fallback_at is not None,
        "completed": fallback_at is None and collisions == 0 and final_err <= COMPLETE_WITHIN_M,
    }
    if fallback_at is not None:
        v = flight.states[touchdown, 7:10] if touchdown is not None else None
        out.update({
            "fallback_at_s": fallback_at,
            "fallback_reason": log.fallback_reason or "no plan",
            "touchdown_at_s": float(t[touchdown]) if touchdown is not None else None,
            "touchdown_descent_m_s": float(-v[2]) if v is not None else None,
            "touchdown_drift_m_s": float(np.linalg.norm(v[:2])) if v is not None else None,
            "fallback_landed": bool(v is not None and -v[2] <= TOUCHDOWN_DESCENT_M_S
                                    and np.linalg.norm(v[:2]) <= TOUCHDOWN_DRIFT_M_S and collisions == 0),
            "final_mode": str(modes[-1]),
        })
    return out


_TOUR_DIAGRAMS: dict = {}  # per process: tour name -> (diagram, loop, plan, scene)


def tour_diagram(job: dict):
    """The tour's closed-loop diagram, built once per process (Diagrams do
    not pickle; every flight is a fresh Context of it)."""
    if job["tour"] not in _TOUR_DIAGRAMS:
        from pydrake.systems.framework import DiagramBuilder

        from acdc_drake.control.flight import add_closed_loop
        from acdc_drake.core.vehicle import load_vehicle

        if job.get("trajectory"):
            from acdc_drake.scene import load_scene

            reference, scene = reference_from_json(job["trajectory"]), load_scene(job["scene"])
            duration = reference.t_end - reference.t_start
        else:
            reference, plan, scene = plan_tour_reference(job["scene"], job["waypoints"])
            duration = float(plan.duration)
        config = ControllerConfig()
        builder = DiagramBuilder()
        loop = add_closed_loop(builder, load_vehicle(config.vehicle.vehicle), config, HardwareConfig(),
                               reference=reference, variation=VARIATION,
                               start_at_rest=(reference.position(reference.t_start), reference.yaw[0]))
        # The fallback searches the scene's map for a clear way down.
        from pydrake.common.value import AbstractValue
        from pydrake.systems.primitives import ConstantValueSource

        from acdc_drake.scene.traversability import load_or_compute_traversability

        landing_map = builder.AddNamedSystem("landing_map", ConstantValueSource(
            AbstractValue.Make(load_or_compute_traversability(scene))))
        builder.Connect(landing_map.get_output_port(), loop.controller.GetInputPort("landing_map"))
        _TOUR_DIAGRAMS[job["tour"]] = (builder.Build(), loop, duration, scene)
    return _TOUR_DIAGRAMS[job["tour"]]


def run_chunk(job: dict) -> list[dict]:
    """MonteCarloSimulation of `job["flights"]` flights of one tour with the
    generator seeded by `job["seed"]`; one summary per flight, in order."""
    from pydrake.common import RandomGenerator
    from pydrake.systems.analysis import InitializeParams, MonteCarloSimulation, Simulator

    from acdc_drake.control.flight import MAX_STEP_S, flight_result

    diagram, loop, duration, scene = tour_diagram(job)
    config = ControllerConfig()
    summaries: list[dict] = []
    clock = {"flight_start": time.process_time()}

    def make_simulator(generator):
        simulator = Simulator(diagram)
        simulator.get_mutable_integrator().set_maximum_step_size(MAX_STEP_S)
        return simulator

    def output(system, context):
        flight = flight_result(loop, context)
        modes = flight.log.mode
        if modes and modes[-1] in ("hover", "landing"):
            # The fallback has not landed yet: fly on until it has.
            rest = Simulator(system, context.Clone())
            rest.get_mutable_integrator().set_maximum_step_size(MAX_STEP_S)
            rest.Initialize(InitializeParams(suppress_initialization_events=True))
            rest.AdvanceTo(context.get_time() + LANDING_EXTRA_S)
            flight = flight_result(loop, rest.get_context())
        summary = flight_summary(flight, scene, config)
        summary.update(tour=job["tour"], seed=job["seed"], sample=len(summaries),
                       cpu_s=time.process_time() - clock["flight_start"])
        summaries.append(summary)
        clock["flight_start"] = time.process_time()
        print(f"[montecarlo] {job['tour']} seed {job['seed']} flight {len(summaries)}/{job['flights']}: "
              f"collisions {summary['collisions']}, max error {summary['max_tracking_error_m']:.3f} m, "
              f"{'completed' if summary['completed'] else 'NOT completed'}"
              f"{', fallback' if summary['fallback'] else ''}{', degraded rotor' if summary['degraded_rotor'] else ''}"
              f"{', stall' if summary['solver_stall'] else ''}"
              f" ({summary['cpu_s']:.0f} s CPU)", file=sys.stderr, flush=True)
        return summary["max_tracking_error_m"]

    results = MonteCarloSimulation(make_simulator=make_simulator, output=output,
                                   final_time=duration + 1.5, num_samples=job["flights"],
                                   generator=RandomGenerator(job["seed"]))
    assert len(results) == len(summaries)
    return summaries


def provenance(argv) -> dict:
    try:
        commit = subprocess.run(["git", "-C", str(REPO), "rev-parse", "--short", "HEAD"], capture_output=True,
                                text=True, check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        commit = None
    return {"measured_at_utc": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()), "git_commit": commit,
            "command": " ".join(["python"] + argv), "load_average_start": list(os.getloadavg()),
            "machine": f"{platform.processor() or platform.machine()}, {os.cpu_count()} cores"}


def pct(values, q) -> float:
    return float(np.percentile(values, q)) if len(values) else float("nan")


def aggregate(flights: list[dict]) -> dict:
    # Completion counts the flights without an injected fault: a stall of
    # the flight computer ends the mission in the fallback by design, and a
    # weak rotor is reported on its own.
    healthy = [f for f in flights if not f["degraded_rotor"] and not f.get("solver_stall")]
    stalled = [f for f in flights if f.get("solver_stall")]
    tracked = [f for f in flights if np.isfinite(f["max_tracking_error_m"])]
    pooled = np.concatenate([f["tracking_errors_m"] for f in tracked]) if tracked else np.zeros(0)
    fallbacks = [f for f in flights if f["fallback"]]
    return {
        "flights": len(flights),
        "flights_with_degraded_rotor": int(sum(f["degraded_rotor"] for f in flights)),
        "flights_with_solver_stall": len(stalled),
        "collisions": int(sum(f["collisions"] for f in flights)),
        "flights_with_collision": int(sum(f["collisions"] > 0 for f in flights)),
        "completion_rate": float(np.mean([f["completed"] for f in flights])) if flights else float("nan"),
        "completion_rate_without_degraded_rotor": float(np.mean([f["completed"] for f in healthy])) if healthy else float("nan"),
        "completion_rate_with_degraded_rotor": (float(np.mean([f["completed"] for f in flights if f["degraded_rotor"]
                                                               and not f.get("solver_stall")]))
                                                if any(f["degraded_rotor"] and not f.get("solver_stall") for f in flights)
                                                else float("nan")),
        "tracking_error_m": {
            "worst": float(max(f["max_tracking_error_m"] for f in tracked)) if tracked else float("nan"),
            "p95_of_flight_max": pct([f["max_tracking_error_m"] for f in tracked], 95),
            "p95_of_all_samples": pct(pooled, 95),
            "median_rmse": pct([f["rmse_m"] for f in tracked], 50),
        },
        "min_clearance_m": float(min(f["min_clearance_m"] for f in flights)) if flights else float("nan"),
        "fallback_landings": {
            "count": len(fallbacks),
            "landed_without_collision": int(sum(f["fallback_landed"] for f in fallbacks)),
            "reasons": [{"tour": f["tour"], "at_s": round(f["fallback_at_s"], 2), "reason": f["fallback_reason"],
                         "landed": f["fallback_landed"], "touchdown_descent_m_s": f["touchdown_descent_m_s"],
                         "degraded_rotor": f["degraded_rotor"], "solver_stall": f.get("solver_stall", False)}
                        for f in fallbacks],
            "unforced": int(sum(not f.get("solver_stall") for f in fallbacks)),
        },
        "cpu_s_per_flight_median": pct([f["cpu_s"] for f in flights], 50),
    }


def report(info: dict, args, tours, flights: list[dict], started: float, stopped_for_time: bool) -> dict:
    summary = aggregate(flights)
    targets = {
        "zero_collisions": summary["collisions"] == 0,
        "completion_without_degraded_rotor_at_least_0.99": summary["completion_rate_without_degraded_rotor"] >= 0.99,
        "every_fallback_lands_without_collision": (summary["fallback_landings"]["landed_without_collision"]
                                                   == summary["fallback_landings"]["count"]),
        "at_least_200_flights": summary["flights"] >= 200,
    }
    return {
        **info,
        "wall_s": round(time.time() - started, 1),
        "load_average_end": list(os.getloadavg()),
        "parallelism": args.parallelism,
        "flights_asked": args.flights,
        "stopped_for_time": stopped_for_time,
        "tours": [{"name": n, "scene": s, "waypoints": w or info.get("default_tour", {}).get("waypoints"),
                   "plan_duration_s": durations.get(n), "flights": sum(f["tour"] == n for f in flights)}
                  for n, s, w in tours],
        "variation": dataclasses.asdict(VARIATION),
        "hardware": dataclasses.asdict(HardwareConfig()),
        "completion": f"no fallback, no collision and within {COMPLETE_WITHIN_M} m of the last waypoint at the end",
        "collision_check": "SceneModel.signed_distance at every logged position (10 ms) against the vehicle radius",
        "tracking_error": "|flown p(t) - planned p(t)| while tracking (before any fallback, within the plan)",
        **summary,
        "per_tour": {n: aggregate([f for f in flights if f["tour"] == n]) for n, _, _ in tours},
        "targets": targets,
        "flights_detail": [{k: v for k, v in f.items() if k != "tracking_errors_m"} for f in flights],
    }


durations: dict = {}


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--out", required=True)
    parser.add_argument("--flights", type=int, default=201, help="flights in all, shared evenly by the tours")
    parser.add_argument("--parallelism", type=int, default=1, help="worker processes (1: this process)")
    parser.add_argument("--chunk", type=int, default=5,
                        help="flights per MonteCarloSimulation call; tours take turns chunk by chunk")
    parser.add_argument("--seed", type=int, default=0, help="seeds the generators of the Monte Carlo draws")
    parser.add_argument("--tours", default=DEFAULT_TOURS,
                        help=f"comma-separated, of {', '.join(t[0] for t in TOURS)}")
    parser.add_argument("--default-tour-flights", type=int, default=30,
                        help="flights of the default tour (the other tours share the rest of --flights)")
    parser.add_argument("--max-wall-s", type=float, default=0.0,
                        help="start no new chunk after this many seconds (0: no limit); the JSON says so")
    args = parser.parse_args()
    if args.flights < 1 or args.parallelism < 1 or args.chunk < 1:
        print("--flights, --parallelism and --chunk must be >= 1", file=sys.stderr)
        return 2
    asked = args.tours.split(",")
    unknown = [t for t in asked if t not in {t[0] for t in TOURS}]
    if unknown or not asked:
        print(f"--tours {args.tours!r}: {', '.join(unknown) or 'empty'}; choose from "
              f"{', '.join(t[0] for t in TOURS)}", file=sys.stderr)
        return 2
    tours = [t for t in TOURS if t[0] in asked]
    started = time.time()
    info = provenance(sys.argv)
    work = Path(tempfile.mkdtemp(prefix="acdc_montecarlo_"))
    trajectory = {}
    if any(n_waypoints == 0 for _, _, n_waypoints in tours):
        print("[montecarlo] planning the default scenario's tour (direction, refinement, shots)", file=sys.stderr,
              flush=True)
        trajectory["default"] = str(work / "default_tour.json")
        info["default_tour"] = default_tour_json(Path(trajectory["default"]))
        print(f"[montecarlo] default tour: {info['default_tour']}", file=sys.stderr, flush=True)
    # Each tour's share of the flights: the default tour its own count, the
    # planner tours the rest evenly.
    others = [t for t in tours if t[2] != 0]
    n_default = min(args.default_tour_flights, args.flights) if len(others) < len(tours) else 0
    rest = args.flights - n_default
    shares, k_other = [], 0
    for name, _, n_waypoints in tours:
        if n_waypoints == 0:
            shares.append(n_default if others else args.flights)
        else:
            shares.append(rest // len(others) + (1 if k_other < rest % len(others) else 0))
            k_other += 1
    # Chunks of each tour's share, the tours taking turns, so that a run
    # stopped early has flown every tour.
    per_tour = []
    for k, ((name, scene, n_waypoints), share) in enumerate(zip(tours, shares)):
        sizes = [args.chunk] * (share // args.chunk) + ([share % args.chunk] if share % args.chunk else [])
        per_tour.append([{"tour": name, "scene": scene, "waypoints": n_waypoints, "flights": n,
                          "trajectory": trajectory.get(name), "seed": args.seed * 1_000_003 + 1000 * k + c}
                         for c, n in enumerate(sizes)])
    jobs = [job for round_ in itertools.zip_longest(*per_tour) for job in round_ if job is not None]
    for name, scene, n_waypoints in tours:
        job = {"tour": name, "scene": scene, "waypoints": n_waypoints, "trajectory": trajectory.get(name)}
        durations[name] = round(float(tour_diagram(job)[2]), 3)
    flights: list[dict] = []
    stopped = False

    def write():
        Path(args.out).write_text(json.dumps(report(info, args, tours, flights, started, stopped), indent=1,
                                             default=float))

    if args.parallelism == 1:
        for job in jobs:
            if args.max_wall_s and time.time() - started > args.max_wall_s:
                stopped = True
                break
            flights += run_chunk(job)
            write()
    else:
        with multiprocessing.get_context("spawn").Pool(args.parallelism) as pool:
            for share in pool.imap(run_chunk, jobs, chunksize=1):
                flights += share
                write()
                if args.max_wall_s and time.time() - started > args.max_wall_s:
                    stopped = True
                    pool.terminate()
                    break
    write()
    shutil.rmtree(work, ignore_errors=True)
    out = report(info, args, tours, flights, started, stopped)
    print(json.dumps({k: out[k] for k in ("flights", "collisions", "completion_rate",
                                          "completion_rate_without_degraded_rotor", "tracking_error_m",
                                          "min_clearance_m", "fallback_landings", "targets", "wall_s")},
                     indent=1, default=float))
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
