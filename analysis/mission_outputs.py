"""Record the mission's outputs on a reduced default scenario, or compare a
run against such a record.

    python analysis/mission_outputs.py --out analysis/mission_outputs_reference.json
    python analysis/mission_outputs.py --compare analysis/mission_outputs_reference.json --out F.json
    python analysis/mission_outputs.py --plan-only --compare analysis/mission_outputs_reference.json --out F.json

The record holds, in full precision, the director's initial waypoints, the
refined waypoints, the plan's duration (the lap) and pass times, and the
flown path's final state; the comparison reports the largest difference of
each and whether the waypoints and the lap lie within --tolerance.
`--plan-only` evaluates the mission diagram's plan without flying it (the
waypoints and the lap do not depend on the flight).  The scenario is the default
one with 3 refinement iterations and footage at 10 fps, on the cached scan
of the cottage.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]
SCENARIO_TEXT = ("{refinement: {iterations: 3}, execution: {footage_fps: 10.0}, "
                 "visualization: {meshcat: false, show_traversability: false}}")


def _waypoints(ws) -> list[list[float]]:
    return [[float(w.x), float(w.y), float(w.z), float(w.yaw)] for w in ws]


def record(scenario_text: str = SCENARIO_TEXT) -> dict:
    from acdc_drake.mission import run_mission
    from acdc_drake.scenario import load_scenario
    from acdc_drake.scene.setup import build_scene

    scenario = load_scenario(scenario_text=scenario_text)
    setup = build_scene(scenario)
    t0 = time.time()
    with tempfile.TemporaryDirectory() as tmp:
        result = run_mission(scenario, setup, Path(tmp))
    plan = result.plan
    return {
        "scenario_text": scenario_text,
        "initial_waypoints": _waypoints(result.initial_waypoints),
        "refined_waypoints": _waypoints(result.refined_waypoints),
        "descriptions": [w.description for w in result.refined_waypoints],
        "lap_s": float(plan.duration),
        "pass_times_s": [float(t) for t in plan.pass_times],
        "final_state": [float(v) for v in result.flight.states[-1]],
        "flight_samples": int(len(result.flight.times)),
        "seconds": round(time.time() - t0, 1),
    }


def record_plan(scenario_text: str = SCENARIO_TEXT) -> dict:
    """The waypoints and the lap of the mission diagram's plan, not flown."""
    from acdc_drake.mission import MakeMissionDiagram
    from acdc_drake.scenario import load_scenario
    from acdc_drake.scene.setup import build_scene

    scenario = load_scenario(scenario_text=scenario_text)
    t0 = time.time()
    diagram, h = MakeMissionDiagram(scenario, setup=build_scene(scenario))
    context = diagram.CreateDefaultContext()

    def value(system, port):
        return system.GetOutputPort(port).Eval(system.GetMyContextFromRoot(context))

    plan = value(h.planner, "plan")
    refined = value(h.refiner, "refined_waypoints")
    return {
        "scenario_text": scenario_text,
        "initial_waypoints": _waypoints(value(h.director, "initial_waypoints")),
        "refined_waypoints": _waypoints(refined),
        "descriptions": [w.description for w in refined],
        "lap_s": float(plan.duration),
        "pass_times_s": [float(t) for t in plan.pass_times],
        "seconds": round(time.time() - t0, 1),
    }


def compare(reference: dict, current: dict, tolerance: float) -> dict:
    def gap(key):
        a, b = np.asarray(reference[key], float), np.asarray(current[key], float)
        if a.shape != b.shape:
            return float("inf")
        return float(np.max(np.abs(a - b))) if a.size else 0.0

    keys = ("initial_waypoints", "refined_waypoints", "lap_s", "pass_times_s", "final_state")
    gaps = {k: gap(k) for k in keys if k in reference and k in current}
    same_descriptions = reference["descriptions"] == current["descriptions"]
    # Waypoints and lap are the outputs held to the tolerance; the flown
    # state is reported (noise and gusts are seeded, so it should agree too).
    held = ("initial_waypoints", "refined_waypoints", "lap_s", "pass_times_s")
    return {"max_abs_difference": gaps, "same_descriptions": same_descriptions, "tolerance": tolerance,
            "within_tolerance": bool(same_descriptions and all(gaps[k] <= tolerance for k in held)),
            "final_state_within_tolerance": bool(gaps["final_state"] <= tolerance) if "final_state" in gaps else None}


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--out", required=True)
    parser.add_argument("--compare", help="a record to compare this run against")
    parser.add_argument("--tolerance", type=float, default=1e-6)
    parser.add_argument("--plan-only", action="store_true", help="evaluate the plan, do not fly it")
    args = parser.parse_args()
    commit = subprocess.run(["git", "rev-parse", "HEAD"], cwd=REPO, capture_output=True, text=True).stdout.strip()
    dirty = subprocess.run(["git", "status", "--short", "--untracked-files=no"], cwd=REPO, capture_output=True,
                           text=True).stdout.split()[1::2]
    current = record_plan() if args.plan_only else record()
    current["git_commit"] = commit  # HEAD when the run started
    current["modified_files"] = dirty  # uncommitted changes in the working tree then
    current["date_utc"] = time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime())
    current["load_average"] = list(os.getloadavg())
    current["command"] = " ".join(sys.argv)
    out = current
    if args.compare:
        reference = json.loads(Path(args.compare).read_text())
        out = {"reference": args.compare, "reference_commit": reference.get("git_commit"), "current": current,
               **compare(reference, current, args.tolerance)}
        print(json.dumps({k: v for k, v in out.items() if k != "current"}, indent=1))
    Path(args.out).write_text(json.dumps(out, indent=1))
    print(f"wrote {args.out}")
    return 0 if not args.compare or out["within_tolerance"] else 1


if __name__ == "__main__":
    sys.exit(main())
