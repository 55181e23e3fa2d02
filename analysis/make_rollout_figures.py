"""The paper's Fig. 4 on our scenes, from run outputs: per run, the flown
path and its waypoints on the floor plan, and three keyframes of the
footage (the middle of the first, a middle and the last shot).

    .venv/bin/python analysis/make_rollout_figures.py --runs outputs/default outputs/restaurant \\
        --out analysis/figures/rollouts.png
    .venv/bin/python analysis/make_rollout_figures.py --make --out analysis/figures/rollouts.png

`--runs` takes output folders of `acdc run` (footage.mp4, trajectory.csv,
summary.json, metrics.json).  `--make` first runs the two prompts per scene
of PROMPTS below into `--work` (default outputs/rollouts/), each a full
`acdc run` with the scan from the cache.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))

# Two prompts per scene, in the style of the paper's figure: one fine
# grained, one situation- or vibe-level.
PROMPTS = {
    "cottage": ("Start in the kitchen, then the living room, and finish on the bed",
                "Create a drone tour that highlights the modern design of the cottage"),
    "restaurant": ("Give a customer a feel for dining here",
                   "A food inspector is coming. Show what they will check."),
    "luxury": ("Shoot a video that shows how spacious this house feels",
               "Show me the master bedroom and its bathroom, slowly"),
}
SCENARIO_OF = {"cottage": "default", "restaurant": "restaurant", "luxury": "luxury"}


def keyframe_times(run: Path, summary: dict) -> list[float]:
    """Middle of the first, the middle and the last shot (metrics.json), or
    the flight's quarter points without shots."""
    metrics = run / "metrics.json"
    shots = json.loads(metrics.read_text()).get("shots", []) if metrics.exists() else []
    if len(shots) >= 3:
        picks = [shots[0], shots[len(shots) // 2], shots[-1]]
        return [0.5 * (s["t_start"] + s["t_end"]) for s in picks]
    duration = float(summary["plan"]["duration_s"])
    return [duration * f for f in (0.2, 0.5, 0.8)]


def footage_frames(video: Path, times: list[float], fps: float) -> list[np.ndarray]:
    import imageio.v2 as imageio

    wanted = {int(round(t * fps)): k for k, t in enumerate(times)}
    frames: list = [None] * len(times)
    reader = imageio.get_reader(str(video))
    try:
        last = None
        for i, frame in enumerate(reader):
            last = frame
            if i in wanted:
                frames[wanted[i]] = frame
            if all(f is not None for f in frames):
                break
    finally:
        reader.close()
    return [f if f is not None else last for f in frames]


def draw(runs: list[Path], out: Path) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from acdc_drake.core.figures import save_figure
    from acdc_drake.scene import load_scene
    from acdc_drake.scene.figures import draw_floor_plan

    fig, axes = plt.subplots(len(runs), 4, figsize=(16, 3.3 * len(runs)), squeeze=False,
                             gridspec_kw={"width_ratios": [1.25, 1, 1, 1]})
    for row, run in zip(axes, runs):
        summary = json.loads((run / "summary.json").read_text())
        scenario = summary["scenario"]
        scene = load_scene(summary["scene"]["name"], seed=summary["scene"]["seed"])
        table = np.loadtxt(run / "trajectory.csv", delimiter=",", skiprows=1)
        t, p = table[:, 0], table[:, 1:4]
        times = keyframe_times(run, summary)
        fps = float(scenario["execution"]["footage_fps"])
        ax = row[0]
        draw_floor_plan(ax, scene)
        ax.plot(p[:, 0], p[:, 1], color="tab:blue", lw=1.2, zorder=5)
        wps = summary.get("refined_waypoints", [])
        for k, w in enumerate(wps):
            ax.plot(w["x"], w["y"], "o", ms=4, color="tab:orange", zorder=6)
            ax.text(w["x"], w["y"], f" {k + 1}", fontsize=6, zorder=7)
        for k, tk in enumerate(times):
            q = p[int(np.argmin(np.abs(t - tk)))]
            ax.plot(q[0], q[1], "s", ms=9, mfc="none", mec="tab:red", mew=1.5, zorder=8)
            ax.text(q[0], q[1], f"  {'abc'[k]}", color="tab:red", fontsize=9, weight="bold", zorder=8)
        ax.set_aspect("equal")
        ax.autoscale()
        ax.set_xticks([])
        ax.set_yticks([])
        ax.set_title(f"{scene.name}: \u201c{scenario['prompt']}\u201d", fontsize=8, loc="left", wrap=True)
        for k, (a, frame) in enumerate(zip(row[1:], footage_frames(run / "footage.mp4", times, fps))):
            a.imshow(frame)
            a.set_axis_off()
            a.set_title(f"({'abc'[k]}) t = {times[k]:.1f} s", fontsize=8)
    return save_figure(fig, out, dpi=90)


def make_runs(work: Path) -> list[Path]:
    runs = []
    for scene, prompts in PROMPTS.items():
        for k, prompt in enumerate(prompts):
            folder = work / f"{scene}_{k + 1}"
            text = json.dumps({"prompt": prompt, "output_dir": str(folder)})
            print(f"[rollouts] {scene}: {prompt!r}", file=sys.stderr, flush=True)
            subprocess.run([sys.executable, "-m", "acdc_drake", "run", "--no_meshcat", "--scenario_name",
                            SCENARIO_OF[scene], "--scenario_text", text], cwd=REPO, check=True)
            runs.append(folder)
    return runs


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--runs", nargs="*", type=Path, default=[])
    ap.add_argument("--make", action="store_true", help="run the prompts of PROMPTS first")
    ap.add_argument("--work", type=Path, default=REPO / "outputs" / "rollouts")
    ap.add_argument("--out", type=Path, required=True)
    args = ap.parse_args()
    runs = list(args.runs) + (make_runs(args.work) if args.make else [])
    missing = [r for r in runs if not (r / "summary.json").exists() or not (r / "footage.mp4").exists()]
    if not runs or missing:
        print(f"give --runs output folders of acdc run (missing or incomplete: {missing or 'none given'})",
              file=sys.stderr)
        return 2
    print(f"wrote {draw(runs, args.out)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
