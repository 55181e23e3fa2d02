"""Robustness study of pose refinement with the reference-view oracle.

For each target pose T* in the cottage's living room (`--targets`: "open",
far from the room centre looking at it, and "overview", the room's levelled
corner pose), 7 initial poses within 1 m of it with arbitrary yaw are
refined with the reference-view oracle (cosine similarity of image
embeddings to the target view), over 3 refinement seeds, by the refinement
defaults ("ours") and by the paper's Algorithm 1 ("algorithm1": 64
candidates uniform in a fixed 1 m / +-30 deg trust region, a Thompson duel
per iteration, all iterations) on the same starts and views.  Every run is
a record in `runs` (final cosine, iteration of first cos >= 0.95, final
position / yaw error, comparisons made and why the loop stopped, wall
time); `study[T*][arm]` summarises the 21 runs against the targets: all
reach cos 0.95, median iterations to 0.95 <= 35, median final error <= 0.2
m and <= 10 deg.  Writes a PNG per T* with the seed-0 curves and
before/after thumbnails.  `--landscape` adds a similarity probe around T*
(cosine vs yaw and on a position grid, for the study's embedding and
baselines); `--endgame-probe` scores all candidates of the late iterations.
Flags override refinement settings one at a time;
`analysis/refinement_variants.py` tabulates which setting gave which
outcome (analysis/refinement_variants.md).

    OMP_NUM_THREADS=1 python analysis/bench_refinement_robustness.py
    python analysis/bench_refinement_robustness.py --targets open --refine-seeds 1 --out /tmp/quick.json
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path


if __name__ == "__main__":
    sys.path.insert(0, str(Path(__file__).resolve().parent))
    from bench_threads import pin_threads_from_argv

    pin_threads_from_argv()

import numpy as np  # noqa: E402

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))
sys.path.insert(0, str(REPO / "analysis"))

from acdc_drake.refinement.config import OracleConfig  # noqa: E402
from acdc_drake.refinement.spaces import YawPoseSpace, wrap_angle  # noqa: E402
from provenance import finish, start  # noqa: E402

FIGURES = REPO / "analysis" / "figures" / "refinement"


def pick_target_pose(scene, tmap, room_name: str, height_m: float = 1.3, min_clearance_m: float = 1.0):
    """T*: a level camera in `room_name` with wide clearance (so poses within
    1 m of it are mostly free), as far from the room centre as that allows,
    looking at the centre of the room."""
    room = next((r for r in scene.rooms if r.name == room_name), None)
    if room is None:
        raise SystemExit(f"scene {scene.name} has no room {room_name!r}: {[r.name for r in scene.rooms]}")
    k = int(np.floor((room.floor_z + height_m - tmap.origin[2]) / tmap.resolution))
    idx = np.argwhere(tmap.distance_m[:, :, k] >= min_clearance_m)
    pts = tmap.center_of(np.column_stack([idx, np.full(len(idx), k)]))
    inside = np.array([room.contains(p, margin=-0.3) for p in pts])
    pts = pts[inside]
    if len(pts) == 0:
        raise SystemExit(f"room {room_name!r} has no free point at {height_m} m with {min_clearance_m} m clearance "
                         "for T*; pick another --room")
    c = room.center
    p = pts[int(np.argmax(np.linalg.norm(pts[:, :2] - c[:2], axis=1)))]
    return np.array([p[0], p[1], room.floor_z + height_m, np.arctan2(c[1] - p[1], c[0] - p[0])])


def sample_initial_poses(target, tmap, count: int, rng, config) -> list[np.ndarray]:
    """Poses uniform in the 1 m ball around T* (z clamped, at least the
    safety margin from obstacles along the straight line from T*) with
    arbitrary yaw."""
    out = []
    while len(out) < count:
        u = rng.standard_normal(3)
        p = target[:3] + rng.uniform(0, 1) ** (1 / 3) * u / np.linalg.norm(u)
        p[2] = np.clip(p[2], config.z_min_m, config.z_max_m)
        if np.linalg.norm(p - target[:3]) > 1.0:
            continue
        # Reachable from T* in a straight line (not behind a wall, where the
        # target view could only be found through a doorway).
        segment = target[:3] + np.linspace(0, 1, 25)[:, None] * (p - target[:3])
        if np.all(tmap.is_free(segment)) and np.all(tmap.clearance(segment) >= config.safety_margin_m):
            out.append(np.array([*p, rng.uniform(-np.pi, np.pi)]))
    return out


class RecordingOracle:
    """The reference-view oracle, remembering each judged pose's similarity."""

    def __init__(self, base):
        self.base = base
        self.similarity: dict[bytes, float] = {}

    def prefer(self, a, b, description=""):
        for v in (a, b):
            self.similarity[v.pose.tobytes()] = self.base.similarity(v)
        return self.base.prefer(a, b, description)


LANDSCAPE_YAW_DEG = list(range(0, 360, 5))
LANDSCAPE_GRID_STEP_M = 0.25
# The embeddings the landscape compares (stages, grids): the study's own is
# added as "study".
LANDSCAPE_BASELINES = {
    "stage2_head_grid124": (("stage2", "head"), (1, 2, 4)),  # mid-level and head features, no colour stage
    "head_grid124": (("head",), (1, 2, 4)),  # the head alone, pooled on grids
    "head_global": (("head",), (1,)),  # the globally pooled 1280-d vector
    "stage2_grid124": (("stage2",), (1, 2, 4)),  # the early stage alone
}
TRUST_ROT_WINDOW_DEG = 30


def yaw_landscape_summary(yaw_deg, cos, window_deg: int = TRUST_ROT_WINDOW_DEG) -> dict:
    """What a trust-region climber meets on a yaw sweep at T*'s position:
    where the maximum is, which yaws are local maxima over +-window (a
    search that only moves by window-sized yaw steps stops there), and
    whether the similarity falls monotonically within the window around T*."""
    yaw_deg, cos = np.asarray(yaw_deg), np.asarray(cos)
    step = int(yaw_deg[1] - yaw_deg[0])
    w = window_deg // step
    n = len(cos)
    traps = [int(yaw_deg[i]) for i in range(1, n) if all(cos[i] >= cos[(i + k) % n] for k in range(-w, w + 1))]
    right = all(cos[k] > cos[k + 1] for k in range(w))
    left = all(cos[-k % n] > cos[-(k + 1) % n] for k in range(w))
    rel = lambda d: int(d if d <= 180 else d - 360)  # noqa: E731
    # Greedy +-window climb from every start yaw: share of starts that end
    # within 10 deg of T* (yaw only, position held at T*).
    def climb(i):
        while True:
            j = max(((i + k) % n for k in range(-w, w + 1)), key=lambda t: cos[t])
            if cos[j] <= cos[i]:
                return i
            i = j
    ends = [climb(i) for i in range(n)]
    return {
        "yaw_of_max_deg": rel(int(yaw_deg[int(np.argmax(cos))])),
        "max_at_target": bool(int(np.argmax(cos)) == 0),
        "local_maxima_over_trust_window_deg": [rel(t) for t in traps],
        "monotone_within_trust_window": bool(right and left),
        "yaw_climb_reaches_target_share": float(np.mean([abs(rel(int(yaw_deg[e]))) <= 10 for e in ends])),
        "cos_at_yaw_offsets": {str(d): float(cos[(d // step) % n]) for d in (-90, -30, -15, -5, 5, 15, 30, 90, 180)},
        "yaw_halfwidth_cos_ge_0_95_deg": int(step * next((k for k in range(1, n // 2) if cos[k] < 0.95 or cos[-k] < 0.95), n // 2) - step),
    }


def probe_landscape(target, views, embedder, tmap) -> dict:
    """Cosine similarity to the target view (a) at T*'s position against
    yaw, 0..355 deg in 5 deg steps, and (b) at T*'s height and yaw on a
    horizontal grid of positions within 1 m of T* (0.25 m steps, free cells
    only), for the study's embedding and the baselines, all from the same
    renders: is the global maximum at T*, is the similarity smooth within the
    paper's 30 deg trust region, and where does a search facing away get stuck?"""
    embeddings = {"study": (embedder.stages, embedder.grids), **LANDSCAPE_BASELINES}

    def embed_all(poses):
        imgs = [views.render(p).color for p in poses]
        return {name: embedder.embed_with(imgs, g, st) for name, (st, g) in embeddings.items()}

    ref = embed_all([target])
    yaw_poses = [target + np.array([0, 0, 0, np.radians(d)]) for d in LANDSCAPE_YAW_DEG]
    steps = np.arange(-1.0, 1.0 + 1e-9, LANDSCAPE_GRID_STEP_M)
    offsets = [(dx, dy) for dx in steps for dy in steps if dx * dx + dy * dy <= 1.0 + 1e-9]
    grid_poses = [target + np.array([dx, dy, 0.0, 0.0]) for dx, dy in offsets]
    free = tmap.is_free(np.array([p[:3] for p in grid_poses]))
    grid_poses = [p for p, ok in zip(grid_poses, free) if ok]
    offsets = [o for o, ok in zip(offsets, free) if ok]
    e_yaw, e_grid = embed_all(yaw_poses), embed_all(grid_poses)
    out = {"yaw_offset_deg": LANDSCAPE_YAW_DEG, "grid_offsets_m": [list(map(float, o)) for o in offsets],
           "embeddings": {name: {"stages": list(st), "grids": list(g)} for name, (st, g) in embeddings.items()},
           "cos_vs_yaw": {}, "cos_on_grid": {}, "summary": {}}
    for name in embeddings:
        cy = e_yaw[name] @ ref[name][0]
        cg = e_grid[name] @ ref[name][0]
        out["cos_vs_yaw"][name] = cy.astype(float).tolist()
        out["cos_on_grid"][name] = cg.astype(float).tolist()
        best = int(np.argmax(cg))
        r = np.hypot(*np.array(offsets).T)
        out["summary"][name] = {
            **yaw_landscape_summary(LANDSCAPE_YAW_DEG, cy),
            "grid_best_offset_m": list(map(float, offsets[best])),
            "grid_max_at_target": bool(r[best] < 1e-9),
            "grid_max_cos_off_target": float(np.max(cg[r > 1e-9])),
            "grid_radius_cos_ge_0_95_m": float(np.max(r[cg >= 0.95])),
        }
    return out


def _suffix(args) -> str:
    d = OracleConfig()
    same = (args.embedding_grids == ",".join(map(str, d.reference_embedding_grids))
            and args.embedding_stages == ",".join(d.reference_embedding_stages))
    room = "" if args.room == "living_room" else f"_{args.room}"  # other rooms must not overwrite the study's figures
    emb = "" if same else "_" + args.embedding_stages.replace(",", "-") + "_grid" + args.embedding_grids.replace(",", "-")
    # Any other setting changed from the study's gets its own figure name too.
    from acdc_drake.refinement.config import RefinementConfig

    c = RefinementConfig()
    changed = [
        ("offset", args.max_offset, args.max_offset >= 0 and args.max_offset != c.max_offset_m),
        ("ss", args.supersample, args.supersample and args.supersample != c.render_supersample),
        ("ls", args.trans_lengthscale, args.trans_lengthscale and args.trans_lengthscale != c.kernel.trans_lengthscale_m),
        ("rls", args.rot_lengthscale_deg, bool(args.rot_lengthscale_deg)),
        ("os", args.outputscale, args.outputscale and args.outputscale != c.kernel.outputscale),
        ("rot", args.trust_rot_deg, args.trust_rot_deg and args.trust_rot_deg != c.trust_rot_deg),
        ("tr", args.trust_radius, args.trust_radius and args.trust_radius != c.trust_radius_m),
        ("shrink", args.trust_shrink, args.trust_shrink and args.trust_shrink != c.trust_shrink_per_win),
        ("trmin", args.trust_radius_min, args.trust_radius_min and args.trust_radius_min != c.trust_radius_min_m),
        ("rotmin", args.trust_rot_min_deg, args.trust_rot_min_deg and args.trust_rot_min_deg != c.trust_rot_min_deg),
        ("cands", args.candidates, args.candidates and args.candidates != c.candidates),
        ("stop", args.stop_after, args.stop_after >= 0 and args.stop_after != c.stop_after_unchanged),
        ("local", args.local_every, args.local_every >= 0 and args.local_every != c.local.every),
        ("lr", args.local_radius, args.local_radius and args.local_radius != c.local.radius_m),
        ("lrot", args.local_rot_deg, args.local_rot_deg and args.local_rot_deg != c.local.rot_deg),
        ("lc", args.local_candidates, args.local_candidates and args.local_candidates != c.local.candidates),
        ("lmin", args.local_min_radius, args.local_min_radius and args.local_min_radius != c.local.min_radius_m),
        ("lrotmin", args.local_min_rot_deg, args.local_min_rot_deg and args.local_min_rot_deg != c.local.min_rot_deg),
        ("w", args.width, args.width and args.width != c.render_width),
        ("fit", args.fit_every, bool(args.fit_every)),
        ("seed", args.seed, bool(args.seed)),
    ]
    if args.local_schedule:
        changed.append(("sched_" + args.local_schedule, 0.0, True))
    if args.local_scales:
        changed.append(("lscales", float(len(args.local_scales.split(","))), True))
    return room + emb + "".join(f"_{name}{value:g}" for name, value, on in changed if on)


def _plot_landscape(land, args, target_rule: str) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    FIGURES.mkdir(parents=True, exist_ok=True)
    names = list(land["cos_vs_yaw"])
    fig, axs = plt.subplots(1, 1 + len(names), figsize=(5 + 3.6 * len(names), 3.6),
                            gridspec_kw={"width_ratios": [1.6] + [1] * len(names)})
    yaw = np.array(land["yaw_offset_deg"])
    rel = np.where(yaw > 180, yaw - 360, yaw)
    order = np.argsort(rel)
    label = {n: f"{n}: {'+'.join(e['stages'])} grids {'+'.join(map(str, e['grids']))}" for n, e in land["embeddings"].items()}
    for name in names:
        axs[0].plot(rel[order], np.array(land["cos_vs_yaw"][name])[order], marker=".", ms=3, label=label[name])
    axs[0].axvspan(-TRUST_ROT_WINDOW_DEG, TRUST_ROT_WINDOW_DEG, color="0.9", zorder=0)
    axs[0].axhline(0.95, color="k", ls=":", lw=1)
    axs[0].set_xlabel("yaw offset from T* (deg), position at T*")
    axs[0].set_ylabel("cosine similarity to the target view")
    axs[0].legend(fontsize=7, loc="upper left")
    axs[0].grid(alpha=0.3)
    off = np.array(land["grid_offsets_m"])
    for a, name in zip(axs[1:], names):
        sc = a.scatter(off[:, 0], off[:, 1], c=land["cos_on_grid"][name], s=140, marker="s", cmap="viridis", vmin=0.5, vmax=1.0)
        a.plot(0, 0, "r+", ms=12)
        a.set_aspect("equal")
        a.set_title(f"{name}, yaw of T*", fontsize=9)
        a.set_xlabel("x offset (m)")
    axs[1].set_ylabel("y offset (m)")
    fig.colorbar(sc, ax=axs[1:], shrink=0.8, label="cosine to target")
    fig.suptitle(f"similarity landscape around T*, {args.scene}/{args.room}", fontsize=10)
    suffix = ("" if target_rule == "open" else f"_{target_rule}") + _suffix(args)
    fig.savefig(FIGURES / f"landscape_reference_view{suffix}.png", dpi=110, bbox_inches="tight")
    plt.close(fig)


ENDGAME_COS = (0.85, 0.95)


def probe_endgame(trace, curve, views, oracle) -> dict:
    """How well the Thompson draw chose in the end game: for every iteration
    whose incumbent scored in ENDGAME_COS, score all its candidates (extra
    renders, after the run, so the refinement itself is unchanged) and count
    the iterations that had a candidate better than the incumbent, and those
    whose challenger was one.  A uniformly random pick would have chosen a
    better candidate at `random_pick_better_rate`."""
    lo, hi = ENDGAME_COS
    rows = []
    for i, cands in enumerate(trace.candidates):
        if not lo <= curve[i] < hi:
            continue
        cos = np.array([oracle.similarity(views.render(c)) for c in cands])
        better = cos > curve[i]
        m = trace.challenger_index[i]
        rows.append({
            "better": int(better.sum()),
            "any_ge_0_95": bool((cos >= 0.95).any()),
            "chosen_better": bool(better[m]),
            "share_better": float(better.mean()),
            "chosen_yaw_offset_deg": float(np.degrees(abs(wrap_angle(cands[m, 3] - trace.incumbents[i][3])))),
            "chosen_step_m": float(np.linalg.norm(cands[m, :3] - trace.incumbents[i][:3])),
        })
    n = len(rows)
    return {
        "cos_range": list(ENDGAME_COS),
        "iterations": n,
        "with_better_candidate": sum(r["better"] > 0 for r in rows),
        "with_candidate_ge_0_95": sum(r["any_ge_0_95"] for r in rows),
        "challenger_better": sum(r["chosen_better"] for r in rows),
        "better_candidates_mean": float(np.mean([r["better"] for r in rows])) if n else None,
        "random_pick_better_rate": float(np.mean([r["share_better"] for r in rows])) if n else None,
        "chosen_yaw_offset_deg_median": float(np.median([r["chosen_yaw_offset_deg"] for r in rows])) if n else None,
        "chosen_step_m_median": float(np.median([r["chosen_step_m"] for r in rows])) if n else None,
    }


def summarize_endgame(runs) -> dict:
    """The end-game probe summed over the study's runs."""
    probes = [r["endgame"] for r in runs]
    total = sum(p["iterations"] for p in probes)
    keys = ("iterations", "with_better_candidate", "with_candidate_ge_0_95", "challenger_better")
    out = {k: int(sum(p[k] for p in probes)) for k in keys}
    if total:
        # Per-run means weighted by their iterations: the means over all probed iterations.
        pooled = lambda key: float(sum(p["iterations"] * p[key] for p in probes if p["iterations"]) / total)  # noqa: E731
        out["challenger_better_rate"] = out["challenger_better"] / total
        out["random_pick_better_rate"] = pooled("random_pick_better_rate")
        out["better_candidates_mean"] = pooled("better_candidates_mean")
    return out


STUDY_TARGETS = {
    "all_reach_cos_0_95": "every run reaches cos 0.95",
    "median_iters_to_0_95_le_35": "median iterations to cos 0.95 <= 35",
    "median_final_pos_err_le_0_2m": "median final position error <= 0.2 m",
    "median_final_yaw_err_le_10deg": "median final yaw error <= 10 deg",
}


def summarize_study(runs) -> dict:
    """The study's metrics and targets for one set of runs (a run that never
    reaches 0.95 counts as infinitely many iterations in the median)."""
    iters = [r["iters_to_0_95"] for r in runs]
    med_iters = float(np.median([np.inf if i is None else i for i in iters]))
    out = {
        "runs": len(runs),
        "reach_cos_0_95": int(sum(i is not None for i in iters)),
        "final_cos_ge_0_95": int(sum(r["final_cos"] >= 0.95 for r in runs)),
        "iters_to_0_95": iters,
        "final_cos": [r["final_cos"] for r in runs],
        "median_iters_to_0_95": med_iters,
        "median_final_pos_err_m": float(np.median([r["final_pos_err_m"] for r in runs])),
        "median_final_yaw_err_deg": float(np.median([r["final_yaw_err_deg"] for r in runs])),
        "median_comparisons": float(np.median([r["comparisons"] for r in runs])),
        "median_wall_s": float(np.median([r["wall_s"] for r in runs])),
        "stop_reasons": {k: sum(r["stop_reason"] == k for r in runs) for k in sorted({r["stop_reason"] for r in runs})},
    }
    out["targets"] = {
        "all_reach_cos_0_95": out["reach_cos_0_95"] == len(runs),
        "median_iters_to_0_95_le_35": med_iters <= 35,
        "median_final_pos_err_le_0_2m": out["median_final_pos_err_m"] <= 0.2,
        "median_final_yaw_err_le_10deg": out["median_final_yaw_err_deg"] <= 10.0,
    }
    return out


def study_config(args, algorithm: str):
    """The refinement config of one arm of the study: "ours" is the
    defaults (with the flags' overrides); "algorithm1" is the paper's loop
    (uniform candidates in a fixed +-30 deg / 1 m trust region, 64
    candidates, all iterations) on the same views, bound and kernel."""
    from acdc_drake.refinement.config import RefinementConfig

    config = RefinementConfig(iterations=args.iterations, progress=False, seed=args.seed)
    if args.supersample:
        config.render_supersample = args.supersample
    if args.max_offset >= 0:
        config.max_offset_m = args.max_offset
    config.evidence_fit.every = args.fit_every
    if args.trans_lengthscale:
        config.kernel.trans_lengthscale_m = args.trans_lengthscale
    if args.rot_lengthscale_deg:
        config.kernel.rot_lengthscale_rad = float(np.radians(args.rot_lengthscale_deg))
    if args.outputscale:
        config.kernel.outputscale = args.outputscale
    if algorithm == "algorithm1":
        config.algorithm = "algorithm1"
        config.trust_rot_deg = 30.0
        config.trust_radius_m = 1.0
        config.candidates = 64
        config.trust_shrink_per_win = 1.0
        return config
    for flag, name in (("trust_rot_deg", "trust_rot_deg"), ("trust_radius", "trust_radius_m"),
                       ("trust_shrink", "trust_shrink_per_win"), ("trust_radius_min", "trust_radius_min_m"),
                       ("trust_rot_min_deg", "trust_rot_min_deg"), ("candidates", "candidates")):
        if getattr(args, flag):
            setattr(config, name, getattr(args, flag))
    if args.stop_after >= 0:
        config.stop_after_unchanged = args.stop_after
    loc = config.local
    if args.local_every >= 0:
        loc.every = args.local_every
    for flag, name in (("local_radius", "radius_m"), ("local_rot_deg", "rot_deg"), ("local_candidates", "candidates"),
                       ("local_min_radius", "min_radius_m"), ("local_min_rot_deg", "min_rot_deg")):
        if getattr(args, flag):
            setattr(loc, name, getattr(args, flag))
    if args.local_scales:
        loc.scales = [float(v) for v in args.local_scales.split(",")]
    if args.local_schedule:
        loc.schedule = args.local_schedule
    return config


def describe_config(config) -> dict:
    return {
        "algorithm": config.algorithm,
        "iterations": config.iterations,
        "candidates": config.candidates,
        "trust_region": {"radius_m": config.trust_radius_m, "rot_deg": config.trust_rot_deg,
                         "shrink_per_win": config.trust_shrink_per_win},
        "local": None if config.algorithm == "algorithm1" or not config.local.every else dict(vars(config.local)),
        "stop_after_unchanged": None if config.algorithm == "algorithm1" else config.stop_after_unchanged,
        "max_offset_m": config.max_offset_m,
        "render_supersample": config.render_supersample,
        "evidence_fit_every": config.evidence_fit.every,
        "kernel": {"trans_lengthscale_m": config.kernel.trans_lengthscale_m,
                   "rot_lengthscale_deg": float(np.degrees(config.kernel.rot_lengthscale_rad)),
                   "outputscale": config.kernel.outputscale},
    }


def robustness_study(args) -> dict:
    import torch

    from acdc_drake.refinement.embedding import EfficientNetImageEmbedder
    from acdc_drake.refinement.oracles import ReferenceViewOracle
    from acdc_drake.refinement.refiner import make_views, refine_pose
    from acdc_drake.scene import load_scene
    from acdc_drake.scene.renderer import SceneRenderer
    from acdc_drake.scene.traversability import load_or_compute_traversability

    torch.set_num_threads(args.torch_threads)
    scene = load_scene(args.scene)
    tmap = load_or_compute_traversability(scene)
    arms = ["ours"] + ([] if args.no_algorithm1 else ["algorithm1"])
    configs = {a: study_config(args, a) for a in arms}
    space = YawPoseSpace()
    # Both arms compare the same views (the defaults' render size and supersampling).
    width = args.width or configs["ours"].render_width
    height = args.height or configs["ours"].render_height
    views = make_views(configs["ours"], lambda intrinsics: SceneRenderer(scene, intrinsics), width, height, 90.0,
                       space, with_depth=False)
    grids = tuple(int(g) for g in args.embedding_grids.split(","))
    stages = tuple(args.embedding_stages.split(","))
    embedder = EfficientNetImageEmbedder(grids=grids, stages=stages)
    result = {
        "scene": args.scene,
        "scene_content_hash": scene.content_hash(),
        "room": args.room,
        "embedding": embedder.describe(),
        "embedding_grids": list(embedder.grids),
        "embedding_stages": list(embedder.stages),
        "render_size": [width, height],
        "starts_per_target": args.runs,
        "refinement_seeds": args.refine_seeds,
        "configs": {a: describe_config(c) for a, c in configs.items()},
        "study": {},
        "runs": [],
    }
    for target_rule in args.targets.split(","):
        if target_rule == "overview":
            # The room's overview pose (corner, looking at the centre), levelled.
            from acdc_drake.core.camera import pose_from_transform
            from acdc_drake.scene.views import room_overview_pose

            room = next(r for r in scene.rooms if r.name == args.room)
            x, y, z, yaw, _, _ = pose_from_transform(room_overview_pose(room, tmap, height_m=1.3))
            target = np.array([x, y, z, yaw])
        elif target_rule == "open":
            target = pick_target_pose(scene, tmap, args.room)
        else:
            raise SystemExit(f"--targets: unknown target {target_rule!r}; choose open, overview")
        target_img = views.render(target).color
        base = ReferenceViewOracle(embedder, target_img)
        rng = np.random.default_rng(args.seed)
        initials = sample_initial_poses(target, tmap, args.runs, rng, configs["ours"])
        print(f"{args.scene}/{args.room} {target_rule} T* = {np.round(target, 3).tolist()}, "
              f"{args.runs} starts x {args.refine_seeds} seeds, at most {args.iterations} iterations at "
              f"{width}x{height}", flush=True)
        entry = {"target_pose": target.tolist(),
                 "initial_yaw_err_deg": [float(np.degrees(abs(wrap_angle(p[3] - target[3])))) for p in initials]}
        if args.landscape:
            entry["landscape"] = probe_landscape(target, views, embedder, tmap)
            _plot_landscape(entry["landscape"], args, target_rule)
        for arm in arms:
            config = configs[arm]
            runs = []
            seeds = args.refine_seeds if arm == "ours" or args.algorithm1_seeds <= 0 else args.algorithm1_seeds
            for refine_seed in range(seeds):
                for k, init in enumerate(initials):
                    oracle = RecordingOracle(base)
                    # refine_seed 0 draws the stream [seed, start], so its runs repeat across versions of the study
                    stream = [args.seed, k] if refine_seed == 0 else [args.seed, k, refine_seed]
                    res = refine_pose(init, "", views, oracle, config, tmap, np.random.default_rng(stream),
                                      label=f"run {k}")
                    curve = [oracle.similarity[p.tobytes()] for p in res.trace.incumbents]
                    hit = next((i for i, c in enumerate(curve) if c >= 0.95), None)
                    final = res.refined
                    run = {
                        "target": target_rule, "algorithm": arm, "refine_seed": refine_seed, "start": k,
                        "initial_pose": init.tolist(), "final_pose": final.tolist(),
                        "initial_cos": curve[0], "final_cos": curve[-1], "iters_to_0_95": hit,
                        "initial_pos_err_m": float(np.linalg.norm(init[:3] - target[:3])),
                        "initial_yaw_err_deg": float(np.degrees(abs(wrap_angle(init[3] - target[3])))),
                        "final_pos_err_m": float(np.linalg.norm(final[:3] - target[:3])),
                        "final_yaw_err_deg": float(np.degrees(abs(wrap_angle(final[3] - target[3])))),
                        "comparisons": len(res.trace.duels),
                        "stop_reason": res.trace.stop_reason,
                        "challenger_wins": int(sum(d.challenger_won for d in res.trace.duels)),
                        "wins_by_mode": {m: int(sum(d.challenger_won for d, mm in zip(res.trace.duels, res.trace.modes)
                                                    if mm == m)) for m in sorted(set(res.trace.modes))},
                        "renders": res.renders,
                        "wall_s": res.wall_s,
                        "overhead_ms_median": float(np.median(res.trace.overhead_ms)),
                        "cos_curve": curve,
                    }
                    if refine_seed == 0 and args.endgame_probe:
                        run["endgame"] = probe_endgame(res.trace, curve, views, base)
                    if refine_seed == 0 and arm == "ours":
                        run["_images"] = (views.render(init).color, views.render(final).color)
                    runs.append(run)
                    print(f"  {target_rule} {arm} seed {refine_seed} run {k}: cos {run['initial_cos']:.3f} -> "
                          f"{run['final_cos']:.3f}, iters to 0.95 {hit}, {run['comparisons']} comparisons "
                          f"({run['stop_reason']}), pos err {run['initial_pos_err_m']:.2f} -> "
                          f"{run['final_pos_err_m']:.3f} m, yaw err {run['initial_yaw_err_deg']:.0f} -> "
                          f"{run['final_yaw_err_deg']:.1f} deg, {run['wall_s']:.1f} s", flush=True)
            entry[arm] = summarize_study(runs)
            entry[arm]["per_refinement_seed"] = {
                str(s): summarize_study([r for r in runs if r["refine_seed"] == s]) for s in range(seeds)
            }
            if args.endgame_probe:
                entry[arm]["endgame_probe"] = summarize_endgame([r for r in runs if "endgame" in r])
            e = entry[arm]
            print(f"{target_rule} {arm}: {e['reach_cos_0_95']}/{e['runs']} reach 0.95, median iters "
                  f"{e['median_iters_to_0_95']}, pos {e['median_final_pos_err_m']:.3f} m, yaw "
                  f"{e['median_final_yaw_err_deg']:.2f} deg, median {e['median_comparisons']:.0f} comparisons, "
                  f"{e['median_wall_s']:.1f} s per run", flush=True)
            if arm == "ours":
                _plot_robustness([r for r in runs if "_images" in r], target_img, args, target_rule)
            result["runs"] += [{k: v for k, v in r.items() if not k.startswith("_")} for r in runs]
        result["study"][target_rule] = entry
    result["targets"] = {
        t: {arm: result["study"][t][arm]["targets"] for arm in arms} for t in result["study"]
    }
    result["target_meaning"] = STUDY_TARGETS
    return result


def _plot_robustness(runs, target_img, args, target_rule: str) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.gridspec import GridSpec

    FIGURES.mkdir(parents=True, exist_ok=True)
    n = len(runs)
    fig = plt.figure(figsize=(13, 1.25 * n + 1.5))
    gs = GridSpec(n, 4, figure=fig, width_ratios=[3.2, 1, 1, 1], wspace=0.05, hspace=0.1)
    ax = fig.add_subplot(gs[:, 0])
    colors = plt.cm.tab10(np.arange(n) % 10)
    for k, r in enumerate(runs):
        ax.plot(r["cos_curve"], color=colors[k], label=f"run {k}")
    ax.axhline(0.95, color="k", ls=":", lw=1)
    ax.set_xlabel("iteration (comparisons)")
    ax.set_ylabel("cosine similarity to the target view")
    ax.set_title(f"reference-view refinement, {args.scene}/{args.room} ({target_rule} target)")
    ax.legend(loc="lower right", fontsize=8)
    for k, r in enumerate(runs):
        before, after = r["_images"]
        for col, (img, name) in enumerate(((before, "before"), (after, "after"), (target_img, "target"))):
            a = fig.add_subplot(gs[k, col + 1])
            a.imshow(img)
            a.set_xticks([]), a.set_yticks([])
            for side in a.spines.values():
                side.set_color(colors[k]), side.set_linewidth(2)
            if k == 0:
                a.set_title(name, fontsize=9)
            if col == 0:
                a.set_ylabel(f"{r['initial_cos']:.2f}", fontsize=8)
            if col == 1:
                a.set_ylabel(f"{r['final_cos']:.2f}", fontsize=8)
    suffix = "" if target_rule == "open" else f"_{target_rule}"
    suffix += _suffix(args)
    fig.savefig(FIGURES / f"robustness_reference_view{suffix}.png", dpi=110, bbox_inches="tight")
    plt.close(fig)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=str(REPO / "analysis" / "bench_refinement_robustness.json"),
                    help="JSON file for the results")
    ap.add_argument("--threads", type=int, default=1, help="BLAS threads for the GP")
    ap.add_argument("--iterations", type=int, default=100, help="refinement iterations per run")
    ap.add_argument("--scene", default="cottage")
    ap.add_argument("--room", default="living_room")
    ap.add_argument("--targets", default="open,overview",
                    help="comma-separated T* rules: far from the room centre with 1 m clearance, looking "
                    "at the centre (open), and the room's levelled overview pose from a corner (overview)")
    ap.add_argument("--no-algorithm1", action="store_true", help="skip the paper's Algorithm 1 arm")
    ap.add_argument("--algorithm1-seeds", type=int, default=0,
                    help="refinement seeds of the Algorithm 1 arm (0: as --refine-seeds)")
    ap.add_argument("--fit-every", type=int, default=0, help="refit kernel hyperparameters every N comparisons (0: fixed)")
    ap.add_argument("--trans-lengthscale", type=float, default=0.0, help="kernel translation lengthscale (m; 0: config default)")
    ap.add_argument("--rot-lengthscale-deg", type=float, default=0.0, help="kernel yaw lengthscale (deg; 0: config default)")
    ap.add_argument("--outputscale", type=float, default=0.0, help="kernel outputscale (0: config default)")
    ap.add_argument("--supersample", type=float, default=0, help="render supersampling factor (0: config default)")
    ap.add_argument("--max-offset", type=float, default=-1.0,
                    help="refinement.max_offset_m, candidates' bound around the start (0: unbounded; "
                    "negative: config default)")
    ap.add_argument("--trust-rot-deg", type=float, default=0.0, help="yaw half-width of the trust region (deg; 0: config default)")
    ap.add_argument("--trust-radius", type=float, default=0.0, help="translation radius of the trust region (m; 0: config default)")
    ap.add_argument("--trust-shrink", type=float, default=0.0,
                    help="refinement.trust_shrink_per_win, the trust region's contraction after each won "
                    "duel (1: fixed; 0: config default)")
    ap.add_argument("--trust-radius-min", type=float, default=0.0,
                    help="smallest translation radius under contraction (m; 0: config default)")
    ap.add_argument("--trust-rot-min-deg", type=float, default=0.0,
                    help="smallest yaw half-width under contraction (deg; 0: config default)")
    ap.add_argument("--candidates", type=int, default=0, help="global candidates per iteration (0: config default)")
    ap.add_argument("--stop-after", type=int, default=-1,
                    help="refinement.stop_after_unchanged (0: never stop early; negative: config default)")
    ap.add_argument("--local-every", type=int, default=-1,
                    help="refinement.local.every (0: no local iterations; negative: config default)")
    ap.add_argument("--local-radius", type=float, default=0.0, help="refinement.local.radius_m (0: default)")
    ap.add_argument("--local-rot-deg", type=float, default=0.0, help="refinement.local.rot_deg (0: default)")
    ap.add_argument("--local-candidates", type=int, default=0, help="refinement.local.candidates (0: default)")
    ap.add_argument("--local-min-radius", type=float, default=0.0, help="refinement.local.min_radius_m (0: default)")
    ap.add_argument("--local-min-rot-deg", type=float, default=0.0, help="refinement.local.min_rot_deg (0: default)")
    ap.add_argument("--local-schedule", default="", help="refinement.local.schedule (empty: default)")
    ap.add_argument("--local-scales", default="", help="refinement.local.scales, comma-separated (empty: default)")
    ap.add_argument("--seed", type=int, default=0, help="initial poses and refinement seed")
    ap.add_argument("--torch-threads", type=int, default=1, help="threads for the image embedding")
    ap.add_argument("--embedding-grids", default=",".join(map(str, OracleConfig().reference_embedding_grids)),
                    help="pooling grids of the EfficientNet-Lite0 feature map for the reference-view "
                    "embedding (1: the globally pooled 1280-d vector; default %(default)s)")
    ap.add_argument("--embedding-stages", default=",".join(OracleConfig().reference_embedding_stages),
                    help="EfficientNet-Lite0 feature maps pooled for the reference-view embedding "
                    "(stage1..stage7, head; default %(default)s)")
    ap.add_argument("--landscape", action="store_true", help="probe the similarity landscape around each T*")
    ap.add_argument("--endgame-probe", action="store_true",
                    help="after each refinement-seed-0 run, score every candidate of the iterations whose "
                    "incumbent scored 0.85-0.95 (extra renders): did the draw pick a better one?")
    ap.add_argument("--runs", type=int, default=7, help="initial poses per T*")
    ap.add_argument("--refine-seeds", type=int, default=3,
                    help="repeat each study with refinement seeds 0..N-1 (same starts)")
    ap.add_argument("--width", type=int, default=0, help="view width (0: refinement.render_width)")
    ap.add_argument("--height", type=int, default=0, help="view height (0: refinement.render_height)")
    args = ap.parse_args(argv)
    prov = start()
    out = robustness_study(args)
    out["provenance"] = finish(prov)
    Path(args.out).parent.mkdir(parents=True, exist_ok=True)
    Path(args.out).write_text(json.dumps(out, indent=1))
    summary = {t: {arm: {k: v for k, v in e.items() if k not in ("per_refinement_seed", "final_cos")}
                   for arm, e in entry.items() if isinstance(e, dict) and "runs" in e}
               for t, entry in out["study"].items()}
    print(json.dumps(summary, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
