"""Benchmark of the reconstruction front end.

For the ICL-NUIM living room (real images, ../shared/data/icl_livingroom)
and a simulated scan of `cottage`, runs SfM + pose-graph fusion + map
fusion from scratch (the reconstruction cache is bypassed; the rendered
cottage scan itself is cached) and writes

    registered_fraction, ate_rmse_m, map_iou (cottage only), seconds

plus diagnostics, to --out as JSON, and the top-down figures to
analysis/figures/reconstruction/.

The `doorways` section takes the scans of the three scenes at their
default seed and at one held-out seed (fused trajectories from the cache)
and measures every cased doorway of each scene in the fused map against
its true geometry: free width at flight height and passability at the
planner's clearance, with the map's IoU and occupied recall.

    .venv/bin/python analysis/bench_reconstruction.py --out bench_reconstruction.json
"""

from __future__ import annotations

import argparse
import json
import logging
import os
import sys
import time
from pathlib import Path

os.environ.setdefault("OMP_NUM_THREADS", "2")

import numpy as np  # noqa: E402

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))
sys.path.insert(0, str(REPO / "analysis"))

from acdc_drake.reconstruction.config import ReconstructionConfig  # noqa: E402
from acdc_drake.reconstruction.figures import save_topdown_comparison  # noqa: E402
from acdc_drake.reconstruction.geometry import ate_rmse  # noqa: E402
from acdc_drake.reconstruction.mapping import fuse_traversability, map_iou  # noqa: E402
from acdc_drake.reconstruction.odometry import integrate_odometry  # noqa: E402
from provenance import finish, require, start  # noqa: E402

FIGURES = REPO / "analysis" / "figures" / "reconstruction"
SHARED = REPO.parent / "shared"
REGISTERED_DEFINITION = (
    "fraction of the SfM keyframes (sfm_frames) whose pose was estimated from image features, by one of: "
    "(a) pycolmap's incremental mapper (2D-3D absolute pose registration, single-threaded for reproducibility); "
    "(b) for keyframes the mapper left out or posed inconsistently, pycolmap.estimate_and_refine_absolute_pose "
    "(LO-RANSAC) on 2D-3D matches against the model parts' triangulated points (sfm.register_leftover_frames; "
    "count in sfm_leftover_frames_posed); (c) for keyframes still left, the same LO-RANSAC on RGB-D "
    "correspondences: the frame's two-view-verified SIFT matches with a part's frames, whose keypoints are "
    "lifted to 3D with those frames' depth images (scan depth; ICL depth) and part poses, depth converted to "
    "model units by the part's measured scale (sfm.register_leftover_frames_with_depth; count in "
    "sfm_leftover_frames_posed_with_depth). (b) and (c) need >= 15 inliers and an inlier ratio >= 0.25, and "
    "a pose is kept only if its part stays one odometry-consistent part with it; (c) also only if the part, "
    "with the frame, fits the odometry within 5 s of it to a Sim(3) RMSE <= 0.03 m at a scale within 10 % of "
    "the depth scale (sfm.local_odometry_fit). Every registered frame lies "
    "in a model part whose motion agrees with the odometry prior (sfm.split_at_odometry_disagreements, "
    "applied after the mapper and after each left-over step); odometry and ICP-bridged frames do not count"
)
TARGETS = {
    "icl_livingroom": {"registered_fraction": 0.95, "ate_rmse_m": 0.015, "seconds": 120.0},
    "cottage": {"registered_fraction": 0.95, "ate_rmse_m": 0.05, "map_iou": 0.85},
}
# The doorways section: every scene's default seed and one held-out seed.
DOORWAY_SCANS = [("cottage", 0), ("restaurant", 0), ("luxury", 0), ("cottage", 1000), ("restaurant", 1000),
                 ("luxury", 1000)]
DOORWAY_TARGETS = {"doorways_passable_fraction": 1.0, "median_free_width_error_m": 0.05, "map_iou": 0.85,
                   "occupied_recall_walls": 0.95, "occupied_recall_furniture": 0.95}
# Obstacle classes of the occupied-recall figures: the building's walls
# (with door casings and windows) and its furniture (everything else but
# floors and ceilings).
WALL_CLASSES = {"wall", "door", "doorway", "window"}


def _passes(name: str, row: dict) -> dict:
    t = TARGETS[name]
    out = {}
    for key, target in t.items():
        if key in ("ate_rmse_m", "seconds"):
            out[key] = row[key] <= target
        else:
            out[key] = row[key] >= target
    return out


def bench_icl(config: ReconstructionConfig) -> dict:
    from acdc_drake.reconstruction.pipeline import reconstruct
    from acdc_drake.reconstruction.sequence import load_icl_livingroom

    root = require(SHARED / "data" / "icl_livingroom", "the ICL-NUIM living room sequence (../shared/data)")
    t0, c0 = time.perf_counter(), time.process_time()
    seq = load_icl_livingroom(root, config.odometry)
    result = reconstruct(seq, config, use_cache=False)
    seconds, cpu_seconds = time.perf_counter() - t0, time.process_time() - c0
    ref = seq.reference_T_WC
    odo = integrate_odometry(seq.T_W0, seq.odometry)
    interior = interior_mask(scene, gt.origin, gt.shape, gt.resolution)
    row = {
        "frames": seq.num_frames,
        "sfm_frames": int(len(result.sfm_frames)),
        "sfm_keyframes": {
            "max_stride": config.sfm.frame_stride,
            "translation_m": config.sfm.keyframe_translation_m,
            "rotation_deg": config.sfm.keyframe_rotation_deg,
        },
        "sfm_reproducible": config.sfm.reproducible,
        "registered_fraction": result.registered_fraction,
        "ate_rmse_m": ate_rmse(result.T_WC[:, :3, 3], ref[:, :3, 3]),
        "registered_definition": REGISTERED_DEFINITION,
        "seconds": seconds,
        "cpu_seconds": cpu_seconds,
        "sfm_only_ate_rmse_m": result.stats.get("sfm_only_ate_rmse_m"),
        "odometry_only_ate_rmse_m": ate_rmse(odo[:, :3, 3], ref[:, :3, 3]),
        "stage_seconds": {k: v for k, v in result.stats.items() if k.endswith("_seconds")},
        "sfm_model_sizes": result.stats["sfm_model_sizes"],
        "sfm_mapper_model_sizes": result.stats.get("sfm_mapper_model_sizes"),
        "sfm_consistent_mapper_frames": result.stats.get("sfm_consistent_mapper_frames"),
        "sfm_leftover_frames_posed": result.stats.get("sfm_leftover_frames_posed"),
        "sfm_leftover_frames_posed_with_depth": result.stats.get("sfm_leftover_frames_posed_with_depth"),
        "num_sfm_factors": result.stats["num_sfm_factors"],
        "num_sfm_outliers": result.stats["num_sfm_outliers"],
        "num_scans": result.stats.get("num_scans"),
        "num_scan_matches": result.stats.get("num_scan_matches"),
        "num_scan_loop_matches": result.stats.get("num_scan_loop_matches"),
        "reference": "Open3D-estimated trajectory shipped with the data (not ground truth); "
        "odometry prior simulated from it with seeded noise and drift",
    }
    # The reference map: the same fusion with the reference poses.
    ref_map = fuse_traversability(seq, ref, config.map, origin=result.traversability.origin, shape=result.traversability.shape)
    row["map_iou_vs_reference_poses"] = map_iou(result.traversability, ref_map)
    save_topdown_comparison(
        FIGURES / "icl_livingroom_topdown.png",
        "ICL-NUIM living room (camera frame of frame 0, y down; view along y)",
        result.T_WC[:, :3, 3],
        result.traversability,
        ref[:, :3, 3],
        ref_map,
        up_axis=1,
        band=(-0.3, 0.6),
        metrics={"ATE (m)": row["ate_rmse_m"], "registered": row["registered_fraction"]},
        reference_label="reference trajectory over map fused with reference poses",
    )
    row["passes"] = _passes("icl_livingroom", row)
    return row


def bench_cottage(config: ReconstructionConfig) -> dict:
    from acdc_drake.reconstruction.pipeline import GridSpec, reconstruct
    from acdc_drake.reconstruction.scan import load_or_simulate_scan
    from acdc_drake.scene import load_scene
    from acdc_drake.scene.traversability import interior_mask, load_or_compute_traversability

    scene = load_scene("cottage")
    gt = load_or_compute_traversability(scene, config.map.voxel_size_m)
    t_scan = time.perf_counter()
    seq = load_or_simulate_scan(scene, gt, config.scan, config.odometry)
    scan_seconds = time.perf_counter() - t_scan
    t0, c0 = time.perf_counter(), time.process_time()
    result = reconstruct(
        seq,
        config,
        grid=GridSpec(origin=[float(v) for v in gt.origin], shape=[int(v) for v in gt.shape]),
        use_cache=False,
    )
    seconds, cpu_seconds = time.perf_counter() - t0, time.process_time() - c0
    ref = seq.reference_T_WC
    odo = integrate_odometry(seq.T_W0, seq.odometry)
    interior = interior_mask(scene, gt.origin, gt.shape, gt.resolution)
    row = {
        "frames": seq.num_frames,
        "sfm_frames": int(len(result.sfm_frames)),
        "sfm_keyframes": {
            "max_stride": config.sfm.frame_stride,
            "translation_m": config.sfm.keyframe_translation_m,
            "rotation_deg": config.sfm.keyframe_rotation_deg,
        },
        "sfm_reproducible": config.sfm.reproducible,
        "registered_fraction": result.registered_fraction,
        "ate_rmse_m": ate_rmse(result.T_WC[:, :3, 3], ref[:, :3, 3]),
        "map_iou": map_iou(result.traversability, gt, within=interior),
        "map_iou_whole_grid": map_iou(result.traversability, gt),
        "registered_definition": REGISTERED_DEFINITION,
        "seconds": seconds,
        "cpu_seconds": cpu_seconds,
        "scan_load_or_render_seconds": scan_seconds,
        "sfm_only_ate_rmse_m": result.stats.get("sfm_only_ate_rmse_m"),
        "odometry_only_ate_rmse_m": ate_rmse(odo[:, :3, 3], ref[:, :3, 3]),
        "map_iou_with_true_poses": map_iou(
            fuse_traversability(seq, ref, config.map, origin=gt.origin, shape=gt.shape), gt, within=interior
        ),
        "stage_seconds": {k: v for k, v in result.stats.items() if k.endswith("_seconds")},
        "sfm_model_sizes": result.stats["sfm_model_sizes"],
        "sfm_mapper_model_sizes": result.stats.get("sfm_mapper_model_sizes"),
        "sfm_consistent_mapper_frames": result.stats.get("sfm_consistent_mapper_frames"),
        "sfm_leftover_frames_posed": result.stats.get("sfm_leftover_frames_posed"),
        "sfm_leftover_frames_posed_with_depth": result.stats.get("sfm_leftover_frames_posed_with_depth"),
        "num_sfm_factors": result.stats["num_sfm_factors"],
        "num_sfm_outliers": result.stats["num_sfm_outliers"],
        "num_scans": result.stats.get("num_scans"),
        "num_scan_matches": result.stats.get("num_scan_matches"),
        "num_scan_loop_matches": result.stats.get("num_scan_loop_matches"),
        "map_iou_definition": "IoU of free voxels against compute_traversability on the same grid, inside the "
        "building (scene.traversability.interior_mask); map_iou_whole_grid over the whole grid",
        "scene_content_hash": scene.content_hash(),
    }
    save_topdown_comparison(
        FIGURES / "cottage_topdown.png",
        "cottage: simulated handheld scan",
        result.T_WC[:, :3, 3],
        result.traversability,
        ref[:, :3, 3],
        gt,
        up_axis=2,
        band=(0.3, 1.8),
        metrics={"ATE (m)": row["ate_rmse_m"], "map IoU": row["map_iou"], "registered": row["registered_fraction"]},
    )
    row["passes"] = _passes("cottage", row)
    return row


def bench_doorways(config: ReconstructionConfig, scans) -> dict:
    """Per scan (cached scan and fused trajectory; the maps are fused again
    whenever the map settings or the fusion change): every cased doorway
    of the scene against its true geometry, the map's IoU and occupied
    recall, the trajectory's ATE and the front end's connectivity check."""
    import math

    from scipy import ndimage

    from acdc_drake.reconstruction.doorways import FLIGHT_BAND_M, band_free_width, passable, scene_doorways, walked_through
    from acdc_drake.reconstruction.pipeline import GridSpec, reconstruct
    from acdc_drake.reconstruction.scan import load_or_simulate_scan
    from acdc_drake.reconstruction.system import check_connectivity, planner_graph_clearance
    from acdc_drake.planning.config import PlannerConfig
    from acdc_drake.scene import load_scene
    from acdc_drake.scene.traversability import interior_mask, load_or_compute_traversability, rasterise

    margin = PlannerConfig().safety_margin_m
    out = {
        "load_average_at_start": os.getloadavg(),
        "definitions": {
            "free_width_m": "median over the voxel layers with centres "
            f"{FLIGHT_BAND_M[0]}-{FLIGHT_BAND_M[1]} m above the floor of the distance between the first occupied "
            "voxel centres on either side of the opening's middle, along the opening, on the narrowest voxel row "
            "across the casing (reconstruction/doorways.py)",
            "passable": "the voxels with at least the planner's A* clearance (safety_margin_m + sqrt(3) x voxel) "
            "connect the two sides of the doorway within 1 m of it",
            "walked_through": "the scan's true camera path crosses the opening",
            "doorways_passable_fraction": "passable doorways among those walked through",
            "median_free_width_error_m": "median |free width - true width| over the doorways walked through",
            "map_iou": "IoU of free voxels against the scene's map on the same grid, inside the building (between "
            "a floor and the ceiling above it: scene.traversability.interior_mask); map_iou_whole_grid counts the "
            "whole grid, whose space above the ceilings (where a tall object such as a stair rail stretches the "
            "scene's bounds) no indoor scan can observe",
            "occupied_recall": "fraction of the reference map's occupied voxels of walls (wall, door casing, "
            "window) or furniture (every other obstacle but floors and ceilings) that touch its free space inside "
            "the building and that the fused map also calls occupied",
            "doorways": "the scene's cased openings between two rooms (doors, doorways); plain wall gaps and the "
            "closed front door are not listed",
        },
        "scans": {},
    }
    for name, seed in scans:
        scene = load_scene(name, seed)
        gt = load_or_compute_traversability(scene, config.map.voxel_size_m)
        seq = load_or_simulate_scan(scene, gt, config.scan, config.odometry)
        t0 = time.perf_counter()
        result = reconstruct(seq, config, grid=GridSpec(origin=[float(v) for v in gt.origin], shape=[int(v) for v in gt.shape]))
        tmap = result.traversability
        clearance = planner_graph_clearance(margin, tmap.resolution)
        regions = check_connectivity(result, clearance, room_of=lambda p: getattr(scene.room_at(p), "name", None))
        true_path = seq.reference_T_WC[:, :3, 3]
        doors = []
        for d in scene_doorways(scene):
            w = band_free_width(tmap, d)
            doors.append({
                "name": d.name, "rooms": list(d.rooms), "true_width_m": round(d.width, 4), "free_width_m": round(w, 4),
                "error_m": round(w - d.width, 4), "passable": passable(tmap, d, clearance),
                "walked_through": walked_through(d, true_path),
                "reference_map_free_width_m": round(band_free_width(gt, d), 4),
                "reference_map_passable": passable(gt, d, clearance),
            })
        walked = [d for d in doors if d["walked_through"]]
        interior = interior_mask(scene, gt.origin, gt.shape, gt.resolution)
        touches_free = ndimage.binary_dilation(gt.free & interior, structure=np.ones((3, 3, 3)))
        recall = {}
        for group, pick in (("walls", lambda o: o.object_class in WALL_CLASSES),
                            ("furniture", lambda o: o.object_class not in WALL_CLASSES | {"floor", "ceiling"})):
            ref = rasterise([o for o in scene.obstacles() if pick(o)], gt.origin, gt.shape, gt.resolution) & touches_free
            recall[group] = float(tmap.occupied[ref].mean())
        row = {
            "scene": name, "seed": seed,
            "ate_rmse_m": ate_rmse(result.T_WC[:, :3, 3], true_path),
            "registered_fraction": result.registered_fraction,
            "map_iou": map_iou(tmap, gt, within=interior),
            "map_iou_whole_grid": map_iou(tmap, gt),
            "occupied_recall_walls": recall["walls"],
            "occupied_recall_furniture": recall["furniture"],
            "doorways_walked_through": len(walked),
            "doorways_passable_fraction": float(np.mean([d["passable"] for d in walked])) if walked else None,
            "median_free_width_error_m": float(np.median([abs(d["error_m"]) for d in walked])) if walked else None,
            "planner_clearance_m": clearance,
            "unreachable_visited_rooms": [r.as_dict() for r in regions],
            "map_seconds": result.stats.get("map_seconds"),
            "seconds": time.perf_counter() - t0,
            "doorways": doors,
        }
        row["passes"] = {
            k: (row[k] is not None and (row[k] <= t if k == "median_free_width_error_m" else row[k] >= t))
            for k, t in DOORWAY_TARGETS.items()
        }
        out["scans"][f"{name}_{seed}"] = row
        print(json.dumps({f"{name}_{seed}": {k: v for k, v in row.items() if k != "doorways"}}, indent=1, default=float),
              flush=True)
        for d in doors:
            print(f"  {d['name']:28s} {'/'.join(d['rooms']):32s} true {d['true_width_m']:.3f} free {d['free_width_m']:.3f} "
                  f"passable {d['passable']} walked {d['walked_through']}", flush=True)
    rows = list(out["scans"].values())
    out["all_pass"] = all(all(r["passes"].values()) for r in rows)
    return out


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--out", required=True, help="JSON file to write")
    parser.add_argument("--only", choices=["icl_livingroom", "cottage", "doorways"],
                        help="run one case; the other sections of an existing --out file are kept")
    parser.add_argument("--scans", help="doorways section: comma-separated scene:seed list (default: "
                        + ",".join(f"{n}:{s}" for n, s in DOORWAY_SCANS) + ")")
    parser.add_argument("--icl-max-stride", type=int, default=4, help="most frames between SfM keyframes (ICL)")
    parser.add_argument("--icl-key-translation", type=float, default=0.04, help="keyframe translation (m, ICL)")
    parser.add_argument("--icl-key-rotation", type=float, default=4.0, help="keyframe rotation (deg, ICL)")
    args = parser.parse_args()
    prov = start()
    logging.basicConfig(level=logging.WARNING)
    out = {
        "threads": os.environ.get("OMP_NUM_THREADS"),
        "cpu_count": os.cpu_count(),
        "load_average_at_start": os.getloadavg(),
    }
    if args.only in (None, "icl_livingroom"):
        config = ReconstructionConfig()
        config.sfm.frame_stride = args.icl_max_stride
        config.sfm.keyframe_translation_m = args.icl_key_translation
        config.sfm.keyframe_rotation_deg = args.icl_key_rotation
        out["icl_livingroom"] = bench_icl(config)
        print(json.dumps({"icl_livingroom": out["icl_livingroom"]}, indent=1, default=float), flush=True)
    if args.only in (None, "cottage"):
        config = ReconstructionConfig()  # defaults: the simulated-scan keyframes
        out["cottage"] = bench_cottage(config)
        print(json.dumps({"cottage": out["cottage"]}, indent=1, default=float), flush=True)
    if args.only in (None, "doorways"):
        scans = DOORWAY_SCANS
        if args.scans:
            scans = [(item.split(":")[0], int(item.split(":")[1])) for item in args.scans.split(",")]
        out["doorways"] = bench_doorways(ReconstructionConfig(), scans)
        print(json.dumps({"doorways_all_pass": out["doorways"]["all_pass"]}), flush=True)
    path = Path(args.out)
    if args.only and path.exists():
        previous = json.loads(path.read_text())
        previous.update({k: v for k, v in out.items() if k == args.only})
        previous.setdefault("provenance_by_section", {})[args.only] = finish(prov)
        out = previous
    else:
        out["provenance"] = finish(prov)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(out, indent=1, default=float))
    return 0


if __name__ == "__main__":
    sys.exit(main())
