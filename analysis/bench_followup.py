"""Follow-up turns on the default run: does each apply what it says, and
how long does it take with the caches warm?

    .venv/bin/python analysis/bench_followup.py --out analysis/bench_followup.json
    .venv/bin/python analysis/bench_followup.py --base outputs/default --out F.json

Runs the default scenario once (or takes `--base`, an earlier run of it),
then ten follow-ups with `acdc run --follow_up TEXT --from DIR`, each into
its own folder; one builds on another turn ("closer to the sofa" on the
turn that added the sofa).  Each is checked on the run's own outputs, the
same measures the footage is judged by:
- slower / faster: the flown top speed and the plan's length move the way
  asked;
- skip: no shot of the room, and the footage shows it for 0 s
  (metrics.json `excluded_time_s`, from the renderer's labels);
- add: a shot of the new subject whose subject screen time is >= 0.8;
- first / last: the plan's first or last shot is the subject named;
- higher: the camera at the shots' pass times is >= 0.3 m higher;
- closer: the camera at the subject's shot is >= 0.3 m nearer the subject
  (its labelled centre) than in the turn before;
- longer: that shot's hold and its time in the footage grow;
- refused: a follow-up that cannot apply exits 2 with a message and
  writes nothing.
Each turn's wall time is compared with a third of a cold run's
(`--cold-s`, default the cold run of analysis/bench_e2e.json), and the log
says how many refinements came from the cache.
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))
sys.path.insert(0, str(REPO / "analysis"))

from provenance import finish, start  # noqa: E402

# (name, follow-up, the turn it follows: "base" or another's name)
FOLLOW_UPS = (
    ("slower", "slower please", "base"),
    ("faster", "a bit faster", "base"),
    ("skip", "skip the washroom", "base"),
    ("add", "also show the sofa", "base"),
    ("closer", "closer to the sofa", "add"),
    ("first", "start with the kitchen", "base"),
    ("last", "end on the bed", "base"),
    ("higher", "higher", "base"),
    ("longer", "spend longer on the kitchen", "base"),
    ("refused", "skip the garage", "base"),
)


def log(msg: str) -> None:
    print(f"[bench_followup] {msg}", file=sys.stderr, flush=True)


def acdc_run(args: list[str], log_path: Path, env: dict) -> tuple[int, float, str]:
    cmd = [sys.executable, "-m", "acdc_drake", "run", "--no_meshcat", *args]
    t0 = time.time()
    with open(log_path, "w") as sink:
        proc = subprocess.run(cmd, cwd=REPO, env=env, stdout=sink, stderr=subprocess.STDOUT, text=True)
    return proc.returncode, time.time() - t0, log_path.read_text()


def outputs(folder: Path) -> dict:
    out = {"summary": json.loads((folder / "summary.json").read_text()),
           "plan": json.loads((folder / "plan.json").read_text()),
           "metrics": json.loads((folder / "metrics.json").read_text()),
           "trajectory": json.loads((folder / "trajectory.json").read_text())}
    table = np.loadtxt(folder / "trajectory.csv", delimiter=",", skiprows=1)
    out["t"], out["p"] = table[:, 0], table[:, 1:4]
    return out


def subject_text(shot: dict) -> str:
    s = shot["subjects"][0]
    return f"the {s['object']} in the {s['room']}" if s.get("object") else f"the {s['room']}"


def shot_index(run: dict, words: str) -> int | None:
    for k, shot in enumerate(run["plan"]["shots"]):
        if words in subject_text(shot):
            return k
    return None


def pass_positions(run: dict) -> np.ndarray:
    times = np.asarray(run["trajectory"].get("pass_times", []), float)
    return np.array([run["p"][int(np.argmin(np.abs(run["t"] - t)))] for t in times])


def max_flown_speed(run: dict) -> float:
    return float(run["summary"]["flight"].get("max_speed_m_s", float("nan")))


def check(name: str, run: dict, before: dict, scene) -> dict:
    """{"applied": bool, ...the measures} for one turn against the one it follows."""
    plan, metrics = run["plan"], run["metrics"]
    duration, duration_before = run["summary"]["plan"]["duration_s"], before["summary"]["plan"]["duration_s"]
    if name in ("slower", "faster"):
        v, v0 = max_flown_speed(run), max_flown_speed(before)
        ok = (v < v0 and duration > duration_before) if name == "slower" else (v > v0 or duration < duration_before)
        return {"applied": bool(ok), "max_flown_speed_m_s": [v0, v], "plan_duration_s": [duration_before, duration],
                "paces": sorted({s["pace"] for s in plan["shots"]})}
    if name == "skip":
        left = [subject_text(s) for s in plan["shots"] if "bathroom" in subject_text(s)]
        shown = float(metrics.get("excluded_time_s", float("nan")))
        return {"applied": not left and shown == 0.0, "bathroom_shots_left": left, "excluded_time_s": shown,
                "excluded": metrics.get("excluded", [])}
    if name == "add":
        k = shot_index(run, "sofa")
        screen = metrics["shots"][k]["subject_screen_time"] if k is not None and k < len(metrics["shots"]) else 0.0
        return {"applied": k is not None and screen >= 0.8, "shot": k, "subject_screen_time": screen,
                "shots": len(plan["shots"])}
    if name in ("first", "last"):
        words = "kitchen" if name == "first" else "bed in"
        k = shot_index(run, words)
        want = 0 if name == "first" else len(plan["shots"]) - 1
        return {"applied": k == want, "shot": k, "order": [subject_text(s) for s in plan["shots"]]}
    if name == "higher":
        z, z0 = pass_positions(run)[:, 2], pass_positions(before)[:, 2]
        n = min(len(z), len(z0))
        rise = float(np.median(z[:n] - z0[:n])) if n else float("nan")
        return {"applied": bool(rise >= 0.3), "median_rise_m": rise}
    if name == "closer":
        from acdc_drake.control.footage_metrics import object_instances

        sofa = [c for cls, _, c in object_instances(scene) if cls == "sofa"]
        k, k0 = shot_index(run, "sofa"), shot_index(before, "sofa")
        if k is None or k0 is None or not sofa:
            return {"applied": False, "note": "no sofa shot"}
        d = float(np.linalg.norm(pass_positions(run)[k] - sofa[0]))
        d0 = float(np.linalg.norm(pass_positions(before)[k0] - sofa[0]))
        return {"applied": bool(d0 - d >= 0.3), "distance_to_sofa_m": [d0, d]}
    if name == "longer":
        k, k0 = shot_index(run, "kitchen"), shot_index(before, "kitchen")

        def shown(r, i):
            e = r["metrics"]["shots"][i]
            return e["t_end"] - e["t_start"]

        hold, hold0 = plan["shots"][k]["hold_s"], before["plan"]["shots"][k0]["hold_s"]
        return {"applied": bool(hold > hold0 and shown(run, k) > shown(before, k0)), "hold_s": [hold0, hold],
                "shot_seconds": [shown(before, k0), shown(run, k)]}
    raise ValueError(name)


def main() -> int:
    prov = start()
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", required=True, type=Path)
    ap.add_argument("--base", type=Path, default=None, help="an earlier run of the default scenario (else run now)")
    ap.add_argument("--work", type=Path, default=None, help="folder for the turns' outputs (default: a temporary one)")
    ap.add_argument("--only", default="", help="comma-separated follow-up names (and those they build on)")
    ap.add_argument("--cold-s", type=float, default=None,
                    help="a cold run's seconds (default: seconds_total_cold of analysis/bench_e2e.json)")
    args = ap.parse_args()
    cold = args.cold_s
    if cold is None:
        e2e = REPO / "analysis" / "bench_e2e.json"
        if not e2e.exists():
            print("no --cold-s and no analysis/bench_e2e.json to take the cold run's time from", file=sys.stderr)
            return 2
        cold = float(json.loads(e2e.read_text())["seconds_total_cold"])
    work = args.work or Path(tempfile.mkdtemp(prefix="acdc_followup_"))
    work.mkdir(parents=True, exist_ok=True)
    env = dict(os.environ)
    report = {"cold_run_s": cold, "limit_s": cold / 3.0, "turns": {}, "work": str(work)}

    def write():
        args.out.write_text(json.dumps({**report, "provenance": finish(prov)}, indent=1, default=float))

    base = args.base
    if base is None:
        base = work / "base"
        rc, seconds, _ = acdc_run(["--output_dir", str(base)], work / "base.log", env)
        report["base"] = {"exit_code": rc, "seconds": round(seconds, 1)}
        if rc != 0:
            write()
            log(f"the default run failed ({rc}); see {work / 'base.log'}")
            return 1
    report["base_dir"] = str(base)
    from acdc_drake.scene import load_scene

    runs = {"base": outputs(base)}
    scene = load_scene(runs["base"]["summary"]["scene"]["name"], seed=runs["base"]["summary"]["scene"]["seed"])
    wanted = {n for n in args.only.split(",") if n}
    for name, _, parent in FOLLOW_UPS:
        if name in wanted and parent != "base":
            wanted.add(parent)
    for name, text, parent in FOLLOW_UPS:
        if wanted and name not in wanted:
            continue
        if parent not in runs:
            report["turns"][name] = {"follow_up": text, "skipped": f"{parent} did not run"}
            continue
        folder = work / name
        shutil.rmtree(folder, ignore_errors=True)
        src = base if parent == "base" else work / parent
        log(f"{name}: {text!r} on {parent}")
        rc, seconds, text_log = acdc_run(["--follow_up", text, "--from", str(src), "--output_dir", str(folder)],
                                         work / f"{name}.log", env)
        turn = {"follow_up": text, "on": parent, "exit_code": rc, "seconds": round(seconds, 1),
                "within_a_third_of_cold": seconds <= cold / 3.0,
                "refinements_from_cache": text_log.count("read from the cache"),
                "refinements_computed": text_log.count("challengers kept")}
        if name == "refused":
            lines = [ln for ln in text_log.splitlines() if "error:" in ln]
            turn.update(applied=rc == 2 and bool(lines) and not folder.exists() and "Traceback" not in text_log,
                        message=lines[-1] if lines else "")
        elif rc == 0:
            runs[name] = outputs(folder)
            turn.update(check(name, runs[name], runs[parent], scene))
            turn["changes"] = runs[name]["plan"]["history"][-1].get("changes", [])
            turn["stages_s"] = runs[name]["summary"].get("timings_s", {})
        else:
            turn.update(applied=False, error=text_log.strip().splitlines()[-1] if text_log.strip() else "")
        report["turns"][name] = turn
        log(f"{name}: applied {turn.get('applied')}, {seconds:.0f} s (limit {cold / 3:.0f} s)")
        write()
    turns = report["turns"].values()
    report["summary"] = {
        "turns": len(report["turns"]),
        "applied": sum(bool(t.get("applied")) for t in turns),
        "within_a_third_of_cold": sum(bool(t.get("within_a_third_of_cold")) for t in turns),
        "median_seconds": float(np.median([t["seconds"] for t in turns if "seconds" in t])) if report["turns"] else None,
        "max_seconds": max((t["seconds"] for t in turns if "seconds" in t), default=None),
    }
    report["targets"] = {"every_turn_applies": report["summary"]["applied"] == len(FOLLOW_UPS),
                         "every_turn_within_a_third_of_cold": report["summary"]["within_a_third_of_cold"]
                         == len(FOLLOW_UPS)}
    write()
    print(json.dumps(report["summary"], indent=1))
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
