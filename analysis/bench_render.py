"""Rendering throughput of SceneRenderer at 640x480.

    python analysis/bench_render.py --out bench_render.json [--cores 1] [--scene cottage]

Pins the process (and Mesa llvmpipe's thread pool) to `--cores` CPUs, renders
views from every room's overview pose with small perturbations, and reports
the median frames per second over repeated timed batches.

It also renders the same views with the reference colour layout
(`color_layout="per_material"`: one merged mesh per material) and reports
its colour fps and the per-pixel difference of the two: mean absolute
difference (0-255 levels, over all pixels and channels), PSNR and the
fraction of pixels that differ by more than 10 levels.
"""

import argparse
import json
import os
import sys
import time


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--out", required=True)
    parser.add_argument("--cores", type=int, default=1)
    parser.add_argument("--scene", default="cottage")
    parser.add_argument("--frames", type=int, default=60, help="frames per timed batch")
    parser.add_argument("--batches", type=int, default=5)
    parser.add_argument("--no-reference", action="store_true", help="skip the per-material reference renderer")
    args = parser.parse_args()
    from provenance import finish, start

    prov = start()

    # Must happen before VTK creates its GL context.
    os.environ["LP_NUM_THREADS"] = str(args.cores)
    os.sched_setaffinity(0, set(sorted(os.sched_getaffinity(0))[: args.cores]))

    import numpy as np

    from acdc_drake.core.camera import CameraIntrinsics, pose_from_transform, camera_pose
    from acdc_drake.scene import load_scene
    from acdc_drake.scene.renderer import RENDER_APPEARANCE_VERSION, SceneRenderer
    from acdc_drake.scene.traversability import load_or_compute_traversability
    from acdc_drake.scene.views import room_overview_pose

    scene = load_scene(args.scene)
    tmap = load_or_compute_traversability(scene)
    renderer = SceneRenderer(scene, CameraIntrinsics(640, 480, 90.0))
    base = [pose_from_transform(room_overview_pose(r, tmap)) for r in scene.rooms]
    rng = np.random.default_rng(0)
    poses = []
    for i in range(args.frames):
        x, y, z, yaw, pitch, _ = base[i % len(base)]
        poses.append(camera_pose(x, y, z, yaw + rng.uniform(-0.3, 0.3), pitch))

    def fps(render) -> tuple[float, float]:
        """(frames per wall second, frames per CPU second of this process).
        On a shared machine the second is what one unshared core would give
        (all of the process's threads are pinned to the same cores)."""
        render(poses[0])  # warm-up (shader compilation, texture upload)
        wall, cpu = [], []
        for _ in range(args.batches):
            t, c = time.perf_counter(), time.process_time()
            for X in poses:
                render(X)
            wall.append(len(poses) / (time.perf_counter() - t))
            cpu.append(len(poses) / max(1e-9, time.process_time() - c))
        return float(np.median(wall)), float(np.median(cpu))

    color, depth, label = fps(renderer.render_color), fps(renderer.render_depth), fps(renderer.render_label)
    reference = {}
    if not args.no_reference:
        old = SceneRenderer(scene, CameraIntrinsics(640, 480, 90.0), color_layout="per_material")
        old_color = fps(old.render_color)
        abs_sum = sq_sum = 0.0
        changed = count = 0
        for X in poses:  # one frame at a time: the whole stack would be GBs
            diff = np.abs(renderer.render_color(X).astype(np.float64) - old.render_color(X))
            abs_sum += float(diff.sum())
            sq_sum += float((diff**2).sum())
            changed += int((diff.max(axis=2) > 10).sum())
            count += diff.size
        mse = sq_sum / count
        reference = {
            "reference_layout": "per_material",
            "fps_color_640x480_reference": round(old_color[0], 2),
            "fps_color_640x480_per_cpu_second_reference": round(old_color[1], 2),
            "color_mean_abs_diff_vs_reference": round(abs_sum / count, 4),
            "color_psnr_db_vs_reference": round(10 * np.log10(255.0**2 / mse), 2) if mse > 0 else float("inf"),
            "color_fraction_pixels_diff_gt10_vs_reference": round(changed / (count / 3), 6),
        }
    result = {
        "fps_color_640x480": round(color[0], 2),
        "fps_depth_640x480": round(depth[0], 2),
        "fps_label_640x480": round(label[0], 2),
        "fps_color_640x480_per_cpu_second": round(color[1], 2),
        "fps_depth_640x480_per_cpu_second": round(depth[1], 2),
        "fps_label_640x480_per_cpu_second": round(label[1], 2),
        "load_average_1min": os.getloadavg()[0],
        "cores": len(os.sched_getaffinity(0)),
        "scene": args.scene,
        "primitives": len(scene.objects),
        "materials": len(scene.materials),
        "color_layout": renderer.color_layout,
        "render_appearance_version": RENDER_APPEARANCE_VERSION,
        "instances": len(renderer.instances),
        "frames_per_batch": args.frames,
        "batches": args.batches,
        "statistic": "median over batches",
        **reference,
        "provenance": finish(prov),
    }
    with open(args.out, "w") as f:
        json.dump(result, f, indent=2)
    print(json.dumps(result, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
