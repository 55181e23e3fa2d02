"""Benchmark of the refined waypoints of the three scenes' default
scenarios (scenarios/default.yaml: default, restaurant, luxury).

For each scenario: the reconstruction front end (cached scan), direction
(the offline director and retrieval, as `acdc run` does them), then each
waypoint is refined exactly as the mission refines it (description
oracle with its shot priors, the refinement views of the reconstruction,
the retrieval's other candidates as extra starts), timed per waypoint in
wall and process CPU time.  Then, for evaluation only, the ground-truth
scene is rendered at the retrieved and the refined pose (depth + instance
labels): the share of the waypoint's room's floor in view (0.1 m cells
covered by pixels of that room's floor or a rug on it), and the camera's
height above the room's floor.

    OMP_NUM_THREADS=1 python analysis/bench_refinement_shots.py
    python analysis/bench_refinement_shots.py --scenarios default --out /tmp/shots.json
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))
sys.path.insert(0, str(REPO / "analysis"))
SCENARIOS = ("default", "restaurant", "luxury")
FLOOR_CLASSES = ("floor", "rug")
FLOOR_CELL_M = 0.1
EVAL_SIZE = (320, 240)
HEIGHT_BAND_M = (0.95, 1.75)


def floor_fraction(renderer, room, X_WC, cell_m: float = FLOOR_CELL_M) -> float:
    """Share of `room`'s floor area seen from X_WC: ground-truth depth and
    instance labels; each pixel of the room's floor (or a rug in the room)
    is placed in the world and the 0.1 m cells it falls in are counted."""
    depth = renderer.render_depth(X_WC)
    label = renderer.render_label(X_WC)
    K = renderer.intrinsics.K()
    ids = np.unique(label[label >= 0])
    floor_ids = [i for i in ids if renderer.instance_class(int(i)) in FLOOR_CLASSES
                 and renderer.instance_room(int(i)) == room.name]
    mask = np.isin(label, floor_ids) & np.isfinite(depth)
    if not mask.any():
        return 0.0
    v, u = np.nonzero(mask)
    z = depth[mask].astype(float)
    p_C = np.stack([(u + 0.5 - K[0, 2]) * z / K[0, 0], (v + 0.5 - K[1, 2]) * z / K[1, 1], z])
    p_W = X_WC.rotation().matrix() @ p_C + X_WC.translation()[:, None]
    inside = ((p_W[0] >= room.xy_min[0]) & (p_W[0] <= room.xy_max[0])
              & (p_W[1] >= room.xy_min[1]) & (p_W[1] <= room.xy_max[1]))
    cells = np.unique(np.floor(p_W[:2, inside].T / cell_m).astype(np.int64), axis=0)
    area = (room.xy_max[0] - room.xy_min[0]) * (room.xy_max[1] - room.xy_min[1])
    return float(min(1.0, len(cells) * cell_m * cell_m / area))


def run_scenario(name: str, args, log) -> dict:
    from acdc_drake.core.camera import CameraIntrinsics, pose_from_transform
    from acdc_drake.director.system import direct_scan
    from acdc_drake.perception.backends import make_encoder
    from acdc_drake.perception.encoder import set_torch_threads
    from acdc_drake.reconstruction.system import ReconstructionFrontEnd
    from acdc_drake.refinement.refiner import make_oracle, make_space, make_views, refine_pose, validate_config
    from acdc_drake.refinement.system import shot_type_of, waypoint_to_row
    from acdc_drake.scenario import load_scenario
    from acdc_drake.scene.renderer import SceneRenderer
    from acdc_drake.scene.setup import build_scene

    scenario = load_scenario(REPO / "scenarios" / "default.yaml", name)
    scenario.perception.num_threads = 1
    rc = scenario.refinement
    rc.progress = False
    if args.render_supersample > 0:
        rc.render_supersample = args.render_supersample
    if args.stop_after >= 0:
        rc.stop_after_unchanged = args.stop_after
    validate_config(rc)
    setup = build_scene(scenario)
    t0 = time.perf_counter()
    frontend = ReconstructionFrontEnd.from_scene(setup.scene, scenario.reconstruction, setup.intrinsics)
    log(f"[part 3] {name}: reconstruction front end {time.perf_counter() - t0:.0f} s")
    set_torch_threads(1)
    encoder = make_encoder(scenario.perception)
    scan = frontend.exploration_scan
    t0 = time.perf_counter()
    initial, _, directed = direct_scan(scenario.prompt, scan, encoder, scenario.director,
                                       scenario.perception.top_k, log=lambda m: None,
                                       tmap=frontend.result.traversability)
    log(f"[part 3] {name}: direction {time.perf_counter() - t0:.0f} s, {len(initial)} waypoints")
    space = make_space(rc)
    w = rc.render_width or setup.intrinsics.width
    h = rc.render_height or setup.intrinsics.height
    views = make_views(rc, frontend.scene_handle.make_renderer, w, h, setup.intrinsics.fov_x_deg, space)
    oracle = make_oracle(rc, encoder=encoder)
    truth = SceneRenderer(setup.scene, CameraIntrinsics(*EVAL_SIZE, setup.intrinsics.fov_x_deg))
    out = []
    for k, (wp, d) in enumerate(zip(initial, directed)):
        # The retrieval's other candidates (scan frames) as extra starts.
        alternatives = []
        for i in d.candidates:
            if i != d.frame_index:
                x, y, z, yaw, _, _ = pose_from_transform(scan.X_WC[i])
                alternatives.append(np.array([x, y, z, yaw]))
        # The shot list's type, as the director hands it over (its shot, or
        # the waypoint's field); none: the oracle's default.
        shot = getattr(d, "shot", None)
        shot_type = getattr(shot, "shot_type", "") or shot_type_of(wp) or rc.oracle.default_shot_type
        row = waypoint_to_row(wp, rc.six_dof)
        c0 = time.process_time()
        res = refine_pose(row, wp.description, views, oracle, rc, frontend.result.traversability,
                          np.random.default_rng([rc.seed, k]), label=wp.name, alternatives=alternatives,
                          shot_type=shot_type)
        cpu_s = time.process_time() - c0
        before, after = space.to_transform(row), space.to_transform(res.refined)
        room = setup.scene.room_at(res.refined[:3]) or setup.scene.room_at(row[:3])
        floor_z = room.floor_z if room is not None else 0.0
        entry = {
            "scenario": name,
            "waypoint": wp.name,
            "description": wp.description,
            "shot_type": shot_type,
            "room": getattr(room, "name", None),
            "retrieved_pose": row.tolist(),
            "refined_pose": res.refined.tolist(),
            "alternatives": len(alternatives),
            "started_from_alternative": bool(res.trace.modes[:1] == ["start"] and any(
                dd.challenger_won for dd, m in zip(res.trace.duels, res.trace.modes) if m == "start")),
            "comparisons": len(res.trace.duels),
            "stop_reason": res.trace.stop_reason,
            "seconds_per_waypoint": res.wall_s,
            "cpu_seconds_per_waypoint": cpu_s,
            "height_m": float(res.refined[2] - floor_z),
            "retrieved_height_m": float(row[2] - floor_z),
        }
        if room is not None:
            entry["floor_fraction_retrieved"] = floor_fraction(truth, room, before)
            entry["floor_fraction_refined"] = floor_fraction(truth, room, after)
        out.append(entry)
        log(f"  {name} {wp.name} ({shot_type}, {entry['room']}): height {entry['retrieved_height_m']:.2f} -> "
            f"{entry['height_m']:.2f} m, floor {entry.get('floor_fraction_retrieved', float('nan')):.3f} -> "
            f"{entry.get('floor_fraction_refined', float('nan')):.3f}, {entry['comparisons']} comparisons "
            f"({entry['stop_reason']}), {entry['seconds_per_waypoint']:.1f} s wall, {cpu_s:.1f} s cpu")
    return {"prompt": scenario.prompt, "scene": scenario.scene, "waypoints": out,
            "settings": {"render_supersample": rc.render_supersample, "stop_after_unchanged": rc.stop_after_unchanged,
                         "iterations": rc.iterations, "render_size": [w, h]}}


def refined_waypoints(args, log=print) -> dict:
    scenarios = {name: run_scenario(name, args, log) for name in args.scenarios.split(",")}
    wps = [w for s in scenarios.values() for w in s["waypoints"]]
    est = [w for w in wps if w["shot_type"] == "establishing"]
    with_floor = [w for w in wps if "floor_fraction_refined" in w]
    above = [w["floor_fraction_refined"] > w["floor_fraction_retrieved"] for w in with_floor]
    secs = [w["seconds_per_waypoint"] for w in wps]
    cpu = [w["cpu_seconds_per_waypoint"] for w in wps]
    summary = {
        "waypoints": len(wps),
        "establishing_shots": len(est),
        "establishing_within_band": int(sum(HEIGHT_BAND_M[0] <= w["height_m"] <= HEIGHT_BAND_M[1] for w in est)),
        "establishing_heights_m": [w["height_m"] for w in est],
        "floor_fraction_above_retrieved": int(sum(above)),
        "floor_fraction_above_retrieved_share": float(np.mean(above)) if above else None,
        "floor_fraction_median": {"retrieved": float(np.median([w["floor_fraction_retrieved"] for w in with_floor])),
                                  "refined": float(np.median([w["floor_fraction_refined"] for w in with_floor]))},
        "seconds_per_waypoint_max": float(np.max(secs)),
        "seconds_per_waypoint_median": float(np.median(secs)),
        "cpu_seconds_per_waypoint_max": float(np.max(cpu)),
        "cpu_seconds_per_waypoint_median": float(np.median(cpu)),
        "median_comparisons": float(np.median([w["comparisons"] for w in wps])),
        # Cores this process may run on (`taskset -c 0` for the one-core figure).
        "cores_allowed": len(os.sched_getaffinity(0)),
    }
    summary["targets"] = {
        "establishing_within_0_95_1_75m": summary["establishing_within_band"] == len(est),
        "floor_fraction_above_retrieved_in_80pct": bool(above) and summary["floor_fraction_above_retrieved_share"] >= 0.8,
        "seconds_per_waypoint_max_le_10": summary["seconds_per_waypoint_max"] <= 10.0,
        "seconds_per_waypoint_median_le_5": summary["seconds_per_waypoint_median"] <= 5.0,
    }
    return {"scenarios": scenarios, "summary": summary}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=str(REPO / "analysis" / "bench_refinement_shots.json"), help="JSON file for the results")
    ap.add_argument("--scenarios", default=",".join(SCENARIOS),
                    help="comma-separated scenarios of scenarios/default.yaml whose waypoints are refined")
    ap.add_argument("--render-supersample", type=float, default=0,
                    help="refinement.render_supersample for every scenario (0: the scenario's)")
    ap.add_argument("--stop-after", type=int, default=-1,
                    help="refinement.stop_after_unchanged for every scenario (negative: the scenario's)")
    args = ap.parse_args(argv)
    from provenance import finish, start

    prov = start()
    out = refined_waypoints(args, log=lambda m: print(m, flush=True))
    out["provenance"] = finish(prov)
    Path(args.out).parent.mkdir(parents=True, exist_ok=True)
    Path(args.out).write_text(json.dumps(out, indent=1))
    print(json.dumps(out["summary"], indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
