"""Benchmark of the trajectory planner.

Cases: the TOGT race tracks race_uzh_7g_multiprisma and race_uzh_19wp with
the CPC quadrotor's limits, five indoor tours of 6-12 waypoints across the
three embedded scenes, and solve time against tour length (6, 12, 24, 48
waypoints).  Every number is measured on the trajectory the planner returns,
sampled at 1 kHz.

    .venv/bin/python analysis/bench_planner.py --out bench_planner.json

The race cases read the TOGT tracks from ../shared/benchmarks/togt
(`--togt DIR` elsewhere); without them the bench stops with exit code 2
unless `--cases` leaves the races out.

Writes the JSON summary, one PNG per case under analysis/figures/planner/,
and per case a 1 kHz CSV and a JSON of the polynomial pieces next to the
output file (in <out>_files/).
"""

from __future__ import annotations

import argparse
import json
import logging
import os
import sys
import time
from dataclasses import asdict
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))
sys.path.insert(0, str(REPO / "analysis"))

from acdc_drake.planning.config import PlannerConfig  # noqa: E402
from acdc_drake.planning.export import write_csv, write_json  # noqa: E402
from acdc_drake.planning.figures import plot_plan  # noqa: E402
from acdc_drake.planning.quadrotor import load_cpc_quadrotor  # noqa: E402
from acdc_drake.planning.race import plan_race, race_problem, racing_solver_config  # noqa: E402
from acdc_drake.planning.racetrack import load_race_track  # noqa: E402
from acdc_drake.planning.time_optimal import DynamicLimits  # noqa: E402
from acdc_drake.planning.tour import plan_tour  # noqa: E402
from acdc_drake.planning.tour_waypoints import tour_waypoints  # noqa: E402
from provenance import finish, require, start  # noqa: E402

TOGT = REPO / ".." / "shared" / "benchmarks" / "togt"
FIGURES = REPO / "analysis" / "figures" / "planner"
RACES = {
    # name: (published reference lap, target)
    "race_uzh_7g_multiprisma": {"reference_s": 8.23, "target": "lap_s <= 8.23 and violation_ratio == 0"},
    "race_uzh_19wp": {"reference_s": 17.56, "target": "lap_s <= 1.03 * 17.56 and violation_ratio == 0"},
}
TOURS = [("cottage", 8), ("restaurant", 7), ("luxury", 8), ("cottage", 12), ("luxury", 6)]
GROWTH = [6, 12, 24, 48]
GROWTH_SCENE = "cottage"

RACE_SOLVER = racing_solver_config()


def _metrics(plan, samples) -> dict:
    r = samples["rotor_thrusts"]
    w = samples["body_rates"]
    return {
        "lap_s": plan.duration,
        "solve_s": plan.solve_s,
        "solve_cpu_s": plan.solve_cpu_s,
        "plan_s": plan.plan_s,
        "max_rotor_thrust_N": float(r.max()),
        "min_rotor_thrust_N": float(r.min()),
        "max_body_rate_xy": float(np.abs(w[:, :2]).max()),
        "max_body_rate_z": float(np.abs(w[:, 2]).max()),
        "max_speed_mps": float(samples["speed"].max()),
        "violation_ratio": samples["violation_ratio"],
        "violation_by_limit": samples["ratios"],
        # converged: the solver converged and the result needed no slow-down;
        # nlp_converged: the solver reported convergence in some round.
        "converged": plan.optimal,
        "nlp_converged": bool(any(a.get("success") for a in plan.attempts if "rejected" not in a)),
        "status": plan.status,
        "warm_start_lap_s": plan.warm_start_duration,
    }


def _write(case: str, plan, samples, files: Path, scene=None) -> dict:
    csv = write_csv(files / f"{case}.csv", samples)
    js = write_json(files / f"{case}.json", plan.position, plan.yaw, plan.model, plan.chart,
                    extra={"pass_times": plan.pass_times.tolist()})
    png = plot_plan(plan, samples, FIGURES / f"{case}.png", title=case, scene=scene)
    return {"csv": str(csv), "polynomials_json": str(js), "figure": str(png)}


def race_case(name: str, files: Path, togt: Path = TOGT) -> dict:
    track = load_race_track(togt / f"{name}.yaml")
    model, lim = load_cpc_quadrotor(togt / "cpc_quad.yaml")
    limits = DynamicLimits(lim["thrust_min_N"], lim["thrust_max_N"], lim["omega_max"][0], lim["omega_max"][2])
    plan = plan_race(track, model, limits, RACE_SOLVER)
    samples = plan.samples(1000.0)
    out = _metrics(plan, samples)
    # Corridor here = the tunnel prisms: fraction of the samples flown in
    # tunnel pieces that lie inside their prism.
    problem, _ = race_problem(track)
    t = samples["t"]
    k = np.clip(np.searchsorted(plan.position.breaks, t, side="right") - 1, 0, problem.num_pieces - 1)
    inside, total = 0, 0
    for piece, region in enumerate(problem.piece_regions):
        if region is None:
            continue
        sel = k == piece
        total += int(sel.sum())
        inside += int(np.sum(np.all(samples["position"][sel] @ region.A.T <= region.b + 1e-9, axis=1)))
    out["inside_corridor_fraction"] = inside / total if total else None
    out["corridor"] = "tunnel prisms (pieces between tunnel entry and exit)"
    out["attitude_chart"] = "transport (no rotation about the thrust axis; yaw column = resulting heading)"
    out["pieces"] = len(plan.position.durations)
    out["solver_settings"] = asdict(RACE_SOLVER)
    out.update(RACES[name])
    ok = out["violation_ratio"] == 0.0 and (
        out["lap_s"] <= 8.23 if "7g" in name else out["lap_s"] <= 1.03 * 17.56)
    out["target_met"] = bool(ok)
    out.update(_write(name, plan, samples, files))
    return out


def tour_case(scene_name: str, n: int, files: Path, config: PlannerConfig, write=True) -> dict:
    from acdc_drake.scene import load_scene
    from acdc_drake.scene.traversability import load_or_compute_traversability

    scene = load_scene(scene_name)
    tmap = load_or_compute_traversability(scene)
    radius = config.safety_margin_m + np.sqrt(3.0) * tmap.resolution + 0.05
    waypoints = tour_waypoints(scene, tmap, n, radius)
    plan = plan_tour(waypoints, tmap, config)
    samples = plan.samples(1000.0)
    out = _metrics(plan, samples)
    p = samples["position"]
    out["waypoints"] = n
    out["pieces"] = len(plan.position.durations)
    out["min_clearance_m"] = float(scene.signed_distance(p).min())
    out["delta_safe_m"] = config.safety_margin_m
    inside = np.zeros(len(p), dtype=bool)
    for box in plan.boxes:
        inside |= box.contains(p, tol=1e-9)
    out["inside_corridor_fraction"] = float(inside.mean())
    out["peak_yaw_rate_deg_s"] = float(np.degrees(plan.yaw.peak_rate()))
    out["max_waypoint_miss_m"] = float(max(
        np.linalg.norm(plan.position.evaluate(np.array([tp]))[0] - w.position)
        for tp, w in zip(plan.pass_times, plan.waypoints)))
    out["target_met"] = bool(out["violation_ratio"] == 0.0 and out["min_clearance_m"] >= config.safety_margin_m
                             and out["inside_corridor_fraction"] == 1.0)
    if write:
        out.update(_write(f"indoor_{scene_name}_{n}wp", plan, samples, files, scene))
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", required=True, help="summary JSON to write")
    ap.add_argument("--cases", nargs="*", default=None,
                    help="subset: race names, 'indoor', 'growth' (default: all)")
    ap.add_argument("--togt", type=Path, default=TOGT, help="folder of the TOGT race tracks and quadrotor model")
    args = ap.parse_args(argv)
    prov = start()
    logging.basicConfig(level=logging.WARNING)
    os.environ.setdefault("OMP_NUM_THREADS", "1")
    out_path = Path(args.out)
    files = out_path.parent / (out_path.stem + "_files")
    files.mkdir(parents=True, exist_ok=True)
    wanted = set(args.cases) if args.cases else None
    # Under contention wall time overstates the cost: solve_cpu_s is this
    # process's CPU time; the load averages say how busy the machine was.
    result = {"machine": f"{os.cpu_count()} CPU cores", "load_average_at_start": os.getloadavg(), "cases": {}}
    t_all = time.perf_counter()
    races = [name for name in RACES if wanted is None or name in wanted]
    for name in races:
        require(args.togt / f"{name}.yaml", f"TOGT race track {name}")
    if races:
        require(args.togt / "cpc_quad.yaml", "TOGT quadrotor model")
    for name in races:
        result["cases"][name] = race_case(name, files, args.togt)
        print(name, json.dumps({k: result["cases"][name][k] for k in ("lap_s", "solve_s", "solve_cpu_s", "violation_ratio",
                                                                          "nlp_converged")}))
    config = PlannerConfig()
    if wanted is None or "indoor" in wanted:
        for scene_name, n in TOURS:
            case = f"indoor_{scene_name}_{n}wp"
            result["cases"][case] = tour_case(scene_name, n, files, config)
            c = result["cases"][case]
            print(case, json.dumps({k: c[k] for k in ("lap_s", "solve_s", "solve_cpu_s", "violation_ratio",
                                                         "min_clearance_m", "inside_corridor_fraction", "nlp_converged")}))
    if wanted is None or "growth" in wanted:
        growth = {}
        for n in GROWTH:
            c = tour_case(GROWTH_SCENE, n, files, config, write=False)
            growth[str(n)] = {k: c[k] for k in ("solve_s", "solve_cpu_s", "plan_s", "lap_s", "pieces", "violation_ratio",
                                                 "min_clearance_m", "inside_corridor_fraction", "converged",
                                                 "nlp_converged")}
            print("growth", n, json.dumps(growth[str(n)]))
        result["solve_s_by_waypoints"] = {k: v["solve_s"] for k, v in growth.items()}
        result["growth_detail"] = {"scene": GROWTH_SCENE, **growth}
    solves = [c["solve_s"] for c in result["cases"].values()]
    if solves:
        result["median_solve_s"] = float(np.median(solves))
        result["median_solve_cpu_s"] = float(np.median([c["solve_cpu_s"] for c in result["cases"].values()]))
        result["max_solve_s"] = float(max(solves))
        result["max_solve_cpu_s"] = float(max(c["solve_cpu_s"] for c in result["cases"].values()))
        result["all_solves_under_5s"] = bool(max(solves) < 5.0)
        result["all_targets_met"] = bool(all(c["target_met"] for c in result["cases"].values()))
    result["bench_wall_s"] = time.perf_counter() - t_all
    result["load_average_at_end"] = os.getloadavg()
    result["provenance"] = finish(prov)
    out_path.write_text(json.dumps(result, indent=1, default=float))
    print(json.dumps({k: v for k, v in result.items() if k not in ("cases", "growth_detail", "provenance")}, default=float))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
