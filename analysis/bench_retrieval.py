"""Prompt-to-frame retrieval benchmark.

On held-out seeds (>= HELD_OUT_SEED_START, never trained on) of every scene
kind: render an exploration-like scan at 640x480, embed it, and for every
room and every visible object class ask descriptions that name it.
  recall_at_3_room:   one of the 3 retrieved frames was taken in that room
  recall_at_3_object: the object is visible (label image, >= 0.5 % of the
                      pixels) in one of the 3 retrieved frames
The random baseline is the exact expected recall of a uniformly random
ranking, 1 - C(N - m, 3) / C(N, 3) for m matching frames of N.
image_embed_fps: frames per second of `embed_images` on the 640x480 scan
(batched, 2 torch threads, after a warm-up batch).

Also runs the encoder on the ICL-NUIM living-room frames (../shared) for the
four object queries of ICL_QUERIES and writes their top-3 frames as a PNG.

    python analysis/bench_retrieval.py --out bench_retrieval.json
"""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
import time
from pathlib import Path

import numpy as np

REPO_ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO_ROOT))
sys.path.insert(0, str(REPO_ROOT / "analysis"))
os.environ.setdefault("HF_HUB_OFFLINE", "1")

from acdc_drake.perception.backends import make_encoder  # noqa: E402
from acdc_drake.perception.captions import MIN_VISIBLE_FRACTION, STRUCTURAL_CLASSES, article, words  # noqa: E402
from acdc_drake.perception.config import PerceptionConfig  # noqa: E402
from acdc_drake.perception.retrieval import cosine_similarities, top_k_indices  # noqa: E402
from provenance import finish, require, start  # noqa: E402

ICL_ROOT = (REPO_ROOT / ".." / "shared" / "data" / "icl_livingroom").resolve()

FIGURES = REPO_ROOT / "analysis" / "figures" / "perception"
# "a photo of ..." is a phrasing the training captions never use.
ROOM_TEMPLATES = ("the {room}", "a photo of the {room}")
OBJECT_TEMPLATES = ("{a_object}", "a photo of {a_object}")
ICL_QUERIES = ("a television on the wall", "a white armchair", "a window with curtains", "a wooden cabinet")
K = 3


def random_recall(n: int, m: int, k: int = K) -> float:
    if m <= 0:
        return 0.0
    if n - m < k:
        return 1.0
    return 1.0 - math.comb(n - m, k) / math.comb(n, k)


def load_or_render_scan(scene, tmap, n_frames: int, seed: int):
    """(frames, labels, poses, instance classes); renders are cached on disk
    (keyed by scene content, scan settings and the renderer's appearance
    version) so that re-running the bench after retraining the heads does
    not re-render."""
    import dataclasses
    import hashlib

    from acdc_drake.perception.views import ViewPose, render_scan
    from acdc_drake.scene.renderer import RENDER_APPEARANCE_VERSION
    from acdc_drake.core.paths import cache_dir

    # A renderer whose images change re-renders, as the reconstruction's scan cache does.
    settings = (scene.content_hash(), n_frames, seed, 640, 480, 1, RENDER_APPEARANCE_VERSION)
    key = hashlib.sha256(repr(settings).encode()).hexdigest()[:16]
    path = cache_dir() / "bench_scans" / f"{scene.kind}_{scene.seed}_{key}.npz"
    if path.exists():
        with np.load(path, allow_pickle=False) as d:
            poses = [ViewPose(**p) for p in json.loads(str(d["poses"]))]
            return list(d["frames"]), list(d["labels"]), poses, json.loads(str(d["classes"]))
    scan = render_scan(scene, tmap, n_frames, seed)
    classes = [scan.renderer.instance_class(i) for i in range(len(scan.renderer.instances))]
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_suffix(".tmp.npz")
    np.savez_compressed(tmp, frames=np.stack(scan.frames), labels=np.stack(scan.labels),
                        poses=json.dumps([dataclasses.asdict(p) for p in scan.poses]), classes=json.dumps(classes))
    tmp.replace(path)
    return scan.frames, scan.labels, scan.poses, classes


def visible_classes(label: np.ndarray, classes: list[str]) -> set[str]:
    ids, counts = np.unique(label[label >= 0], return_counts=True)
    share: dict[str, float] = {}
    for i, c in zip(ids, counts):
        share[classes[i]] = share.get(classes[i], 0.0) + c / label.size
    return {c for c, f in share.items() if f >= MIN_VISIBLE_FRACTION and c not in STRUCTURAL_CLASSES}


def bench_scene(kind: str, seed: int, n_frames: int, encoder, fps_log: list) -> dict:
    from acdc_drake.scene import load_scene
    from acdc_drake.scene.traversability import load_or_compute_traversability

    try:
        scene = load_scene(kind, seed)
    except Exception as exc:  # noqa: BLE001 - a variation the generator cannot build
        return {"kind": kind, "seed": seed, "skipped": f"generator failed: {exc}"}
    tmap = load_or_compute_traversability(scene)
    t0 = time.time()
    frames, labels, poses, classes = load_or_render_scan(scene, tmap, n_frames, seed)
    render_s = time.time() - t0
    # Ground truth per frame: the camera's room type and visible classes.
    frame_rooms = [p.room_type for p in poses]
    frame_classes = [visible_classes(lab, classes) for lab in labels]
    encoder.embed_images(frames[:8])  # warm-up (allocation)
    t0, c0 = time.time(), time.process_time()
    frame_emb = encoder.embed_images(frames)
    wall, cpu = time.time() - t0, time.process_time() - c0
    fps = len(frames) / wall
    fps_log.append((fps, len(frames) / (cpu / 2.0), os.getloadavg()[0]))

    results = {"room": [], "object": []}
    for room_type in sorted(set(frame_rooms)):
        truth = np.array([r == room_type for r in frame_rooms])
        for tpl in ROOM_TEMPLATES:
            results["room"].append((tpl.format(room=words(room_type)), truth))
    for cls in sorted(set().union(*frame_classes)):
        truth = np.array([cls in fc for fc in frame_classes])
        for tpl in OBJECT_TEMPLATES:
            results["object"].append((tpl.format(a_object=article(words(cls))), truth))
    out = {"kind": kind, "seed": seed, "frames": len(frames), "render_or_load_seconds": round(render_s, 1),
           "image_embed_fps": fps}
    for what, queries in results.items():
        texts = [q[0] for q in queries]
        sims = cosine_similarities(encoder.embed_texts(texts), frame_emb)
        top = top_k_indices(sims, K)
        hits = [bool(truth[top[j]].any()) for j, (_, truth) in enumerate(queries)]
        rand = [random_recall(len(truth), int(truth.sum())) for _, truth in queries]
        out[f"recall_at_3_{what}"] = float(np.mean(hits)) if hits else float("nan")
        out[f"random_recall_at_3_{what}"] = float(np.mean(rand)) if rand else float("nan")
        out[f"{what}_queries"] = [
            {"text": t, "hit": h, "matching_frames": int(q[1].sum()), "top3": [int(i) for i in top[j]]}
            for j, (t, h, q) in enumerate(zip(texts, hits, queries))
        ]
    # One heat map per scene for a person to look at.
    from acdc_drake.perception.heatmap import plot_retrieval_heatmap

    text = results["room"][0][0]
    s = cosine_similarities(encoder.embed_texts([text]), frame_emb)[0]
    xy = np.array([[p.x, p.y] for p in poses])
    yaw = np.array([p.yaw for p in poses])
    plot_retrieval_heatmap(FIGURES / f"heatmap_{kind}_{seed}.png", text, s, xy, yaw, frames, K, scene,
                           f'{kind} seed {seed} (held out): "{text}"')
    return out


def bench_icl(encoder) -> dict:
    import imageio.v3 as iio

    from acdc_drake.perception.heatmap import plot_top_frames

    root = ICL_ROOT
    paths = sorted((root / "image").glob("*.jpg"))
    frames = [iio.imread(p) for p in paths]
    emb = encoder.embed_images(frames)
    sims = cosine_similarities(encoder.embed_texts(list(ICL_QUERIES)), emb)
    top = top_k_indices(sims, K)
    rows, out = [], {}
    for j, q in enumerate(ICL_QUERIES):
        picks = [(paths[i].stem, frames[i], float(sims[j, i])) for i in top[j]]
        rows.append((q, picks))
        out[q] = [{"frame": paths[i].stem, "cos": round(float(sims[j, i]), 4)} for i in top[j]]
    fig = plot_top_frames(FIGURES / "icl_livingroom_top3.png", rows,
                          "ICL-NUIM living room (real-image check, never trained on): top-3 frames")
    return {"frames": len(frames), "top3": out, "figure": str(fig.relative_to(REPO_ROOT))}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", required=True, help="JSON file for the results")
    ap.add_argument("--seeds", type=int, nargs="+", default=[1000, 1001], help="held-out scene seeds")
    ap.add_argument("--kinds", nargs="+", default=["cottage", "restaurant", "luxury"])
    ap.add_argument("--frames", type=int, default=120, help="scan frames per scene")
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--heads_dir", default=PerceptionConfig.lit_heads_dir, help="trained LiT heads")
    ap.add_argument("--skip_icl", action="store_true", help="skip the ICL living-room check")
    args = ap.parse_args()
    prov = start()
    if not args.skip_icl and not any((ICL_ROOT / "image").glob("*.jpg")):
        require(ICL_ROOT / "image" / "00000.jpg", "the ICL-NUIM living-room frames (or pass --skip_icl)")

    from acdc_drake.scene import HELD_OUT_SEED_START

    if any(s < HELD_OUT_SEED_START for s in args.seeds):
        print(f"--seeds must be held out (>= {HELD_OUT_SEED_START})", file=sys.stderr)
        return 2
    cfg = PerceptionConfig(num_threads=args.threads, lit_heads_dir=args.heads_dir)
    encoder = make_encoder(cfg)
    fps_log: list[float] = []
    scenes = []
    for kind in args.kinds:
        for seed in args.seeds:
            r = bench_scene(kind, seed, args.frames, encoder, fps_log)
            scenes.append(r)
            if "skipped" in r:
                print(f"{kind} seed {seed}: skipped ({r['skipped']})", flush=True)
                continue
            print(f"{kind} seed {seed}: room {r['recall_at_3_room']:.3f} (random {r['random_recall_at_3_room']:.3f}), "
                  f"object {r['recall_at_3_object']:.3f} (random {r['random_recall_at_3_object']:.3f}), "
                  f"{r['image_embed_fps']:.1f} fps", flush=True)

    skipped = [s for s in scenes if "skipped" in s]
    scenes = [s for s in scenes if "skipped" not in s]

    def pooled(key: str) -> float:
        vals = [q["hit"] for s in scenes for q in s[f"{key}_queries"]]
        return float(np.mean(vals)) if vals else float("nan")

    def pooled_random(key: str) -> float:
        vals = [random_recall(s["frames"], q["matching_frames"]) for s in scenes for q in s[f"{key}_queries"]]
        return float(np.mean(vals)) if vals else float("nan")

    result = {
        "encoder": encoder.identity(),
        "seeds": args.seeds,
        "frames_per_scene": args.frames,
        "frame_size": [640, 480],
        "room_templates": list(ROOM_TEMPLATES),
        "object_templates": list(OBJECT_TEMPLATES),
        "recall_at_3_room": pooled("room"),
        "recall_at_3_object": pooled("object"),
        "random_recall_at_3_room": pooled_random("room"),
        "random_recall_at_3_object": pooled_random("object"),
        "room_queries": sum(len(s["room_queries"]) for s in scenes),
        "object_queries": sum(len(s["object_queries"]) for s in scenes),
        "image_embed_fps": float(np.median([f[0] for f in fps_log])),
        # Frames per second of the 2 threads' CPU time: what 2 unshared
        # cores would give; the wall-clock number above is what we got on
        # the shared machine (load average alongside).
        "image_embed_fps_per_2_cpu_seconds": float(np.median([f[1] for f in fps_log])),
        "load_average_1min_during_embedding": [round(f[2], 2) for f in fps_log],
        "threads": args.threads,
        "skipped_scenes": skipped,
        "targets": {"recall_at_3_room": 0.9, "recall_at_3_object": 0.75, "image_embed_fps": 30},
        "scenes": scenes,
    }
    result["icl_livingroom"] = {"skipped": "--skip_icl"} if args.skip_icl else bench_icl(encoder)
    result["provenance"] = finish(prov)
    Path(args.out).parent.mkdir(parents=True, exist_ok=True)
    Path(args.out).write_text(json.dumps(result, indent=2) + "\n")
    summary = {k: result[k] for k in ("recall_at_3_room", "recall_at_3_object", "random_recall_at_3_room",
                                       "random_recall_at_3_object", "image_embed_fps", "image_embed_fps_per_2_cpu_seconds",
                                       "room_queries", "object_queries")}
    print(json.dumps(summary, indent=2))
    print("icl top-3:", json.dumps(result["icl_livingroom"].get("top3"), indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
