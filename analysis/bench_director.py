"""Scores the director on the prompt suite (analysis/prompts/suite.yaml).

For each scene of the suite the director runs twice on every prompt:
- from the real scan: the environment is described from the scan's frames
  (the offline image-text encoder), its fused poses and the reconstructed
  traversability map, and every shot is retrieved among the frames;
- from a ground-truth environment: rooms, their frames and objects from the
  labels, retrieval as before; so grounding errors (language) and
  perception errors (what the scan was read to show) are told apart.

Every waypoint is judged by the labels: the room its frame was taken in (by
the frame's true pose), the room most of its pixels show, and the objects
covering at least 3 % of it.  Prompts pass when all their expectations hold.
The environment description is scored against the labels on held-out scene
seeds (room and object precision and recall).

    OMP_NUM_THREADS=1 .venv/bin/python analysis/bench_director.py --out analysis/bench_director.json

Scans come from the reconstruction cache; a scene whose scan is not cached
is rendered and reconstructed first (tens of minutes) unless --cached-only.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
from pathlib import Path

import numpy as np
import yaml

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))
os.environ.setdefault("HF_HUB_OFFLINE", "1")

OBJECT_MIN_FRACTION = 0.03  # an object counts as filmed when it covers 3 % of the frame
CATEGORIES = ("fine_grained", "situation", "vibe", "negation", "order", "shot", "pace", "refuse", "project_page")


def log(msg: str) -> None:
    print(f"[bench_director] {msg}", file=sys.stderr, flush=True)


# ---- scans ---------------------------------------------------------------------
def load_scan(kind: str, seed: int, cached_only: bool):
    """(scene, reconstruction result) for the scene's default scan; result
    None when `cached_only` and its scan or fused trajectory is not cached."""
    from acdc_drake.reconstruction.cache import is_complete, reconstruction_cache_root
    from acdc_drake.reconstruction.config import ReconstructionConfig
    from acdc_drake.reconstruction.pipeline import poses_cache_key
    from acdc_drake.reconstruction.scan import load_or_simulate_scan
    from acdc_drake.reconstruction.system import reconstruct_scene_scan
    from acdc_drake.scene.generator import generate_scene
    from acdc_drake.scene.traversability import load_or_compute_traversability

    scene = generate_scene(kind, seed)
    config = ReconstructionConfig()
    if cached_only:
        root = reconstruction_cache_root()
        rendered = [p for p in (root / "scans").glob(f"{scene.name}_{scene.content_hash()}_*")
                    if "_lidar_" not in p.name and is_complete(p)]
        if not rendered:
            return scene, None
        gt = load_or_compute_traversability(scene, config.map.voxel_size_m)
        sequence = load_or_simulate_scan(scene, gt, config.scan, config.odometry)
        if not is_complete(root / "poses" / poses_cache_key(sequence, config)):
            return scene, None
    result, _ = reconstruct_scene_scan(scene, config)
    return scene, result


class Scan:
    """Frames, fused and true poses, the map and the frame embeddings."""

    def __init__(self, scene, result, encoder):
        from acdc_drake.perception.retrieval import FrameRetriever
        from pydrake.math import RigidTransform

        self.scene, self.result = scene, result
        seq = result.sequence
        self.frames = [seq.read_color(i) for i in range(seq.num_frames)]
        self.X_WC = [RigidTransform(T) for T in result.T_WC]
        self.fused_positions = np.array([T[:3, 3] for T in result.T_WC])
        self.true_T_WC = np.asarray(seq.reference_T_WC)
        self.true_positions = self.true_T_WC[:, :3, 3]
        self.tmap = result.traversability
        t = time.perf_counter()
        self.retriever = FrameRetriever(encoder, self.frames, self.X_WC)
        self.embed_s = time.perf_counter() - t

    def retrieve(self, texts, frame_sets, top_k: int = 3):
        from acdc_drake.core.camera import pose_from_transform
        from acdc_drake.director.director import Candidate

        sims = self.retriever.similarities(texts)
        out = []
        for row, allowed in zip(sims, frame_sets):
            idx = np.arange(len(row)) if allowed is None else np.asarray(allowed, dtype=int)
            best = idx[np.argsort(-row[idx], kind="stable")[:top_k]]
            out.append([Candidate(int(i), float(row[i]), self.fused_positions[i].copy(),
                                  pose_from_transform(self.X_WC[i])[3]) for i in best])
        return out


class QuickScan(Scan):
    """Every `stride`-th pose of the scene's scan trajectory rendered here,
    placed by its true pose on the ground-truth map (no SfM): for scenes
    whose reconstructed scan is not available."""

    def __init__(self, scene, stride: int, encoder):
        from acdc_drake.core.camera import CameraIntrinsics
        from acdc_drake.perception.retrieval import FrameRetriever
        from acdc_drake.reconstruction.config import ReconstructionConfig
        from acdc_drake.reconstruction.scan import scan_trajectory
        from acdc_drake.scene.renderer import SceneRenderer
        from acdc_drake.scene.traversability import load_or_compute_traversability
        from pydrake.math import RigidTransform

        config = ReconstructionConfig()
        self.scene, self.result = scene, None
        self.tmap = load_or_compute_traversability(scene, config.map.voxel_size_m)
        self.true_T_WC = scan_trajectory(scene, self.tmap, config.scan)[::stride]
        renderer = SceneRenderer(scene, CameraIntrinsics())
        self.X_WC = [RigidTransform(T) for T in self.true_T_WC]
        self.frames = [renderer.render_color(X) for X in self.X_WC]
        self.fused_positions = self.true_positions = self.true_T_WC[:, :3, 3]
        t = time.perf_counter()
        self.retriever = FrameRetriever(encoder, self.frames, self.X_WC)
        self.embed_s = time.perf_counter() - t


# ---- judging -----------------------------------------------------------------
class Judge:
    """Ground-truth facts of scan frames (evaluation only)."""

    def __init__(self, scene, true_T_WC):
        from acdc_drake.core.camera import CameraIntrinsics
        from acdc_drake.scene.renderer import SceneRenderer

        self.scene, self.T = scene, true_T_WC
        self.renderer = SceneRenderer(scene, CameraIntrinsics(160, 120, 90.0))
        self._cache: dict[int, dict] = {}

    def facts(self, frame: int) -> dict:
        if frame in self._cache:
            return self._cache[frame]
        from pydrake.math import RigidTransform

        X = RigidTransform(self.T[frame])
        room = self.scene.room_at(X.translation())
        label = self.renderer.render_label(X)
        ids, counts = np.unique(label[label >= 0], return_counts=True)
        classes: dict[str, float] = {}
        room_pixels: dict[str, int] = {}
        for i, c in zip(ids, counts):
            cls = self.renderer.instance_class(int(i))
            classes[cls] = classes.get(cls, 0.0) + c / label.size
            r = self.renderer.instance_room(int(i))
            if r:
                room_pixels[r] = room_pixels.get(r, 0) + int(c)
        shown = max(room_pixels, key=room_pixels.get) if room_pixels else ""
        shown_room = next((r for r in self.scene.rooms if r.name == shown), None)
        f = {
            "room": room.name if room else "",
            "room_type": room.room_type if room else "",
            "shown_room": shown,
            "shown_type": shown_room.room_type if shown_room else "",
            "objects": {c for c, v in classes.items() if v >= OBJECT_MIN_FRACTION},
        }
        self._cache[frame] = f
        return f


def matches(token: str, f: dict) -> bool:
    if token == "*":
        return True
    if token.startswith("obj:"):
        return token[4:] in f["objects"]
    return token in (f["room"], f["room_type"])


def judge_prompt(expect: dict, plan, refused: bool, judge: Judge) -> tuple[bool, list[str], dict]:
    fails: list[str] = []
    info: dict = {}
    if expect.get("refused"):
        if not refused:
            fails.append("not refused")
        return not fails, fails, info
    if refused:
        return False, ["refused"], info
    wps = plan.waypoints
    facts = [judge.facts(w.frame_index) for w in wps]
    shots = [w.shot for w in wps]

    def hits(token):
        return [k for k, f in enumerate(facts) if matches(token, f)]

    for t in expect.get("include", []):
        if not hits(t):
            fails.append(f"missing {t}")
    for t in expect.get("exclude", []):
        if hits(t):
            fails.append(f"films excluded {t}")
    if "only" in expect:
        for k, f in enumerate(facts):
            if not any(matches(t, f) for t in expect["only"]):
                fails.append(f"shot {k} ({f['room']}) outside {expect['only']}")
                break
    if "order" in expect:
        firsts = [hits(t)[0] if hits(t) else None for t in expect["order"]]
        found = [x for x in firsts if x is not None]
        if None in firsts or found != sorted(found) or len(set(found)) != len(found):
            fails.append(f"order {expect['order']} came as first visits {firsts}")
        if len(found) >= 2:
            from scipy.stats import kendalltau

            tau = kendalltau(range(len(found)), found).statistic
            info["kendall_tau"] = float(tau) if np.isfinite(tau) else 0.0
        elif len(found) == 1 and len(expect["order"]) == 1:
            info["kendall_tau"] = 1.0
    if "first" in expect and (not facts or not matches(expect["first"], facts[0])):
        fails.append(f"first shot is {facts[0]['room'] if facts else None}, not {expect['first']}")
    if "last" in expect and (not facts or not matches(expect["last"], facts[-1])):
        fails.append(f"last shot is {facts[-1]['room'] if facts else None}, not {expect['last']}")
    for token, shot_type in expect.get("shots", []):
        if not any(matches(token, f) and s.shot_type == shot_type for f, s in zip(facts, shots)):
            fails.append(f"no {shot_type} shot of {token}")
    pace = expect.get("pace")
    if isinstance(pace, str):
        if any(s.pace != pace for s in shots):
            fails.append(f"paces {[s.pace for s in shots]}, not all {pace}")
    elif isinstance(pace, list):
        for token, p in pace:
            if not any(matches(token, f) and s.pace == p for f, s in zip(facts, shots)):
                fails.append(f"no {p} shot of {token}")
    if "count" in expect and len(wps) != expect["count"]:
        fails.append(f"{len(wps)} shots, not {expect['count']}")
    if expect.get("warns") and not plan.shot_list.warnings:
        fails.append("no warning")
    return not fails, fails, info


def waypoint_room_correct(plan, environment, judge: Judge) -> list[bool]:
    """Per waypoint: the frame was taken in, or mostly shows, a room of the
    kind its shot names."""
    from acdc_drake.director.environment import kind_of_room_type

    out = []
    for w in plan.waypoints:
        room = environment.room(w.shot.room)
        f = judge.facts(w.frame_index)
        kinds = {kind_of_room_type(f["room_type"]), kind_of_room_type(f["shown_type"])} if f["room_type"] else \
            {kind_of_room_type(f["shown_type"])}
        out.append(room is not None and room.kind in kinds)
    return out


# ---- environment description ---------------------------------------------------
def description_scores(environment, scene, true_positions) -> dict:
    from acdc_drake.director.environment import kind_of_object_class, kind_of_room_type

    gt_rooms = {r.name: r for r in scene.rooms}
    gt_objects = {r.name: {kind_of_object_class(o.object_class) for o in scene.objects if o.room == r.name} - {None}
                  for r in scene.rooms}
    frames_in = {name: 0 for name in gt_rooms}
    for p in true_positions:
        r = scene.room_at(p)
        if r:
            frames_in[r.name] += 1
    claimed, correct_rooms, pairs_ok, pairs = set(), 0, 0, 0
    details = []
    for r in environment.rooms:
        names = [scene.room_at(true_positions[i]) for i in r.frames]
        names = [n.name for n in names if n is not None]
        majority = max(set(names), key=names.count) if names else ""
        ok = bool(majority) and kind_of_room_type(gt_rooms[majority].room_type) == r.kind and majority not in claimed
        if ok:
            claimed.add(majority)
            correct_rooms += 1
        objs_ok = [o for o in r.objects if majority and o in gt_objects[majority]]
        pairs += len(r.objects)
        pairs_ok += len(objs_ok)
        details.append({"room": r.name, "kind": r.kind, "gt_room": majority, "correct": ok, "objects": r.objects,
                        "objects_correct": objs_ok, "frames": len(r.frames)})
    seen_gt = [n for n, c in frames_in.items() if c > 0]
    total_gt_pairs = sum(len(gt_objects[n]) for n in seen_gt)
    return {
        "room_precision": correct_rooms / max(len(environment.rooms), 1),
        "room_recall": len(claimed) / max(len(seen_gt), 1),
        "object_precision": pairs_ok / pairs if pairs else None,
        "object_recall": pairs_ok / max(total_gt_pairs, 1),
        "rooms": details,
    }


def quick_descriptions(scenes, seeds, stride: int, encoder) -> dict:
    """Description scores on held-out seeds without reconstructing them:
    every `stride`-th pose of the scan trajectory is rendered, the frames
    are embedded, and they are placed with their true poses on the
    ground-truth traversability map.  Scores perception (room kinds,
    objects) on unseen variations, not the reconstruction."""
    from acdc_drake.core.camera import CameraIntrinsics
    from acdc_drake.director.environment import describe_scan
    from acdc_drake.reconstruction.config import ReconstructionConfig
    from acdc_drake.reconstruction.scan import scan_trajectory
    from acdc_drake.scene.generator import generate_scene
    from acdc_drake.scene.renderer import SceneRenderer
    from acdc_drake.scene.traversability import load_or_compute_traversability
    from pydrake.math import RigidTransform

    config = ReconstructionConfig()
    out = {}
    for seed in seeds:
        for kind in scenes:
            t = time.perf_counter()
            scene = generate_scene(kind, seed)
            tmap = load_or_compute_traversability(scene, config.map.voxel_size_m)
            T = scan_trajectory(scene, tmap, config.scan)[::stride]
            renderer = SceneRenderer(scene, CameraIntrinsics())
            frames = [renderer.render_color(RigidTransform(X)) for X in T]
            emb = encoder.embed_images(frames)
            env = describe_scan(emb, encoder, T[:, :3, 3], tmap)
            out[f"{kind}_{seed}"] = {**description_scores(env, scene, T[:, :3, 3]), "frames": len(frames),
                                     "environment": env.text(), "seconds": round(time.perf_counter() - t, 1)}
            log(f"quick description {kind} {seed}: {out[f'{kind}_{seed}']['room_precision']:.2f} "
                f"{out[f'{kind}_{seed}']['room_recall']:.2f} {out[f'{kind}_{seed}']['object_precision']}")
    scored = list(out.values())
    pairs = [v for v in scored if v["object_precision"] is not None]
    return {
        "stride": stride, "poses": "true", "map": "ground truth",
        "room_precision": float(np.mean([v["room_precision"] for v in scored])),
        "room_recall": float(np.mean([v["room_recall"] for v in scored])),
        "object_precision": float(np.mean([v["object_precision"] for v in pairs])) if pairs else None,
        "object_recall": float(np.mean([v["object_recall"] for v in scored])),
        "scans": out,
    }


# ---- main --------------------------------------------------------------------------
def run_prompts(prompts, environment, scan: Scan, judge: Judge, label: str) -> list[dict]:
    from acdc_drake.core.errors import AcdcInputError
    from acdc_drake.director.director import OfflineDirectorModel, direct

    model = OfflineDirectorModel()
    rows = []
    for p in prompts:
        t, cpu = time.perf_counter(), time.process_time()
        plan, refused, message = None, False, ""
        try:
            plan = direct(p["prompt"], environment, scan.retrieve, model)
        except AcdcInputError as e:
            refused, message = True, str(e)
        seconds, cpu_seconds = time.perf_counter() - t, time.process_time() - cpu
        ok, fails, info = judge_prompt(p["expect"], plan, refused, judge)
        row = {"id": p["id"], "scene": p["scene"], "category": p["category"], "environment": label, "pass": ok,
               "fails": fails, "seconds": round(seconds, 4), "cpu_seconds": round(cpu_seconds, 4), **info}
        if plan is not None:
            row["shots"] = [f"{w.shot.shot_type} {w.shot.subjects[0].text()} ({w.shot.pace}) "
                            f"-> {judge.facts(w.frame_index)['room']}" for w in plan.waypoints]
            row["warnings"] = plan.shot_list.warnings
            row["waypoint_room_correct"] = waypoint_room_correct(plan, environment, judge)
        else:
            row["refusal"] = message
        rows.append(row)
        if not ok:
            log(f"{label} {p['id']} FAIL {fails} {row.get('shots', message)}")
    return rows


def summarise(rows: list[dict]) -> dict:
    out = {"prompts": len(rows), "pass_rate": float(np.mean([r["pass"] for r in rows])) if rows else None}
    out["per_category"] = {c: float(np.mean([r["pass"] for r in rows if r["category"] == c]))
                           for c in CATEGORIES if any(r["category"] == c for r in rows)}
    taus = [r["kendall_tau"] for r in rows if "kendall_tau" in r]
    out["order_kendall_tau"] = float(np.mean(taus)) if taus else None
    wr = [x for r in rows for x in r.get("waypoint_room_correct", [])]
    out["waypoint_room_accuracy"] = float(np.mean(wr)) if wr else None
    # Wall time on a shared machine, and the CPU time of the one thread
    # the bench runs on (what "one core" costs when others load it).
    secs = [r["seconds"] for r in rows]
    out["seconds_per_prompt"] = {"mean": float(np.mean(secs)), "max": float(np.max(secs))} if secs else None
    cpu = [r["cpu_seconds"] for r in rows]
    out["cpu_seconds_per_prompt"] = {"mean": float(np.mean(cpu)), "max": float(np.max(cpu))} if cpu else None
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", required=True)
    ap.add_argument("--suite", default=str(REPO / "analysis/prompts/suite.yaml"))
    ap.add_argument("--scenes", default="cottage,restaurant,luxury")
    ap.add_argument("--seed", type=int, default=0, help="scene seed of the suite's runs")
    ap.add_argument("--description-seeds", default="1000", help="held-out seeds for the description scores")
    ap.add_argument("--cached-only", action="store_true", help="skip scenes whose scan is not cached")
    ap.add_argument("--description-only", action="store_true",
                    help="only score the environment description on the held-out seeds (no prompt suite)")
    ap.add_argument("--quick-scan-stride", type=int, default=0,
                    help="run the suite of a scene whose scan is not cached on every N-th pose of its scan "
                         "trajectory, rendered here, with true poses and the ground-truth map")
    ap.add_argument("--quick-description-stride", type=int, default=0,
                    help="also score the description on held-out seeds from every N-th frame of their scan "
                         "trajectory, rendered here, with true poses and the ground-truth map (no SfM)")
    args = ap.parse_args()
    from provenance import finish, start

    prov = start()

    from acdc_drake.director.environment import describe_scan, ground_truth_environment
    from acdc_drake.director.grounding import default_meaning_model
    from acdc_drake.perception.backends import make_encoder
    from acdc_drake.perception.config import PerceptionConfig
    from acdc_drake.perception.encoder import set_torch_threads

    set_torch_threads(1)
    encoder = make_encoder(PerceptionConfig(num_threads=1))
    suite = yaml.safe_load(Path(args.suite).read_text())["prompts"]
    scenes = args.scenes.split(",")
    t = time.perf_counter()
    _ = default_meaning_model().passage_embeddings  # the sentence encoder loads once
    warmup_s = time.perf_counter() - t
    report = {"suite": os.path.relpath(args.suite, REPO), "seed": args.seed, "scenes": {}, "load": os.getloadavg(),
              "threads": 1, "knowledge_warmup_s": round(warmup_s, 2)}
    all_rows = {"real_scan": [], "ground_truth": []}
    for kind in ([] if args.description_only else scenes):
        prompts = [p for p in suite if p["scene"] == kind]
        scene, result = load_scan(kind, args.seed, args.cached_only)
        if result is None and args.quick_scan_stride > 0:
            log(f"{kind}: scan not cached; rendering every {args.quick_scan_stride}-th pose with true poses")
            scan = QuickScan(scene, args.quick_scan_stride, encoder)
            source = "quick_scan"
        elif result is None:
            log(f"{kind}: scan not cached, skipped")
            report["scenes"][kind] = {"skipped": "scan not cached"}
            continue
        else:
            scan = Scan(scene, result, encoder)
            source = "real_scan"
        judge = Judge(scene, scan.true_T_WC)
        t = time.perf_counter()
        env_real = describe_scan(scan.retriever.frame_embeddings, encoder, scan.fused_positions, scan.tmap)
        describe_s = time.perf_counter() - t
        env_gt = ground_truth_environment(scene, scan.true_positions, scan.tmap)
        log(f"{kind}: {env_real.text()}")
        rows_real = run_prompts(prompts, env_real, scan, judge, source)
        rows_gt = run_prompts(prompts, env_gt, scan, judge, f"ground_truth ({source} frames)")
        all_rows.setdefault(source, []).extend(rows_real)
        all_rows["ground_truth"] += rows_gt
        report["scenes"][kind] = {
            "source": source, "frames": len(scan.frames), "embed_s": round(scan.embed_s, 1),
            "describe_s": round(describe_s, 2), "environment": env_real.text(),
            "description_same_seed": description_scores(env_real, scene, scan.true_positions),
            source: summarise(rows_real), "ground_truth": summarise(rows_gt),
        }
    for source, rows in all_rows.items():
        report[source] = summarise(rows)
    if all_rows.get("quick_scan") is not None and all_rows.get("real_scan"):
        report["real_or_quick_scan"] = summarise(all_rows["real_scan"] + all_rows["quick_scan"])
    held = {}
    for seed in [int(s) for s in args.description_seeds.split(",") if s]:
        for kind in scenes:
            scene, result = load_scan(kind, seed, args.cached_only)
            if result is None:
                held[f"{kind}_{seed}"] = {"skipped": "scan not cached"}
                continue
            scan = Scan(scene, result, encoder)
            env = describe_scan(scan.retriever.frame_embeddings, encoder, scan.fused_positions, scan.tmap)
            held[f"{kind}_{seed}"] = description_scores(env, scene, scan.true_positions)
            held[f"{kind}_{seed}"]["environment"] = env.text()
    scored = [v for v in held.values() if "room_precision" in v]
    if scored:
        pairs = [v for v in scored if v["object_precision"] is not None]
        report["description_held_out"] = {
            "scans": [k for k, v in held.items() if "room_precision" in v],
            "room_precision": float(np.mean([v["room_precision"] for v in scored])),
            "room_recall": float(np.mean([v["room_recall"] for v in scored])),
            "object_precision": float(np.mean([v["object_precision"] for v in pairs])) if pairs else None,
            "object_recall": float(np.mean([v["object_recall"] for v in scored])),
        }
    report["description_held_out_scans"] = held
    if args.quick_description_stride > 0:
        report["description_held_out_quick"] = quick_descriptions(
            scenes, [int(s) for s in args.description_seeds.split(",") if s], args.quick_description_stride, encoder)
    report["rows"] = all_rows
    report["provenance"] = finish(prov)
    Path(args.out).write_text(json.dumps(report, indent=1, default=str))
    brief = {k: report[k] for k in ("real_scan", "quick_scan", "real_or_quick_scan", "ground_truth") if k in report}
    brief["description_held_out"] = report.get("description_held_out")
    if "description_held_out_quick" in report:
        brief["description_held_out_quick"] = {k: v for k, v in report["description_held_out_quick"].items()
                                               if k != "scans"}
    print(json.dumps(brief, indent=1))
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
