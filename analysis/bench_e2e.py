"""The whole default run as a newcomer meets it: cold, then warm.

Runs `acdc run` on a scenario (default: the embedded default scenario)
twice, each in a fresh output folder, with its cache in a fresh temporary
folder (ACDC_CACHE_DIR):
- cold: nothing cached, every stage computed (scan render, SfM, maps,
  the scan's frame embeddings, refinement, planning, flight, footage);
- warm: the same cache with what depends on the scan alone kept (the scan,
  its reconstruction and its frame embeddings, all keyed by the scan's
  content) and the refined waypoints removed, so the prompt's direction,
  refinement, planning, flight and footage are computed: a second prompt
  on a building already scanned.

Records the wall and CPU seconds of each run, the run's own stage timings
(`summary.json` `timings_s`) and the reconstruction's sub-stages (its
`stats.json`), the load at the start, the refined waypoints and the
flight's collisions and clearance.  The cold run is sampled by py-spy
(`.venv/bin/pip install -e '.[bench]'`; a sampling profiler, so the run is timed
as it is; without it the bench says so and runs unprofiled):
the JSON lists the top ten functions by own time and by time including
callees.  The reconstruction figures of the cold run's scan are re-checked
by `bench_reconstruction.py` against that cache.  With `--reference F.json`
(an earlier bench_e2e JSON) it reports how far the waypoints moved; with
`--reference_cache DIR` (a cache made by earlier code) whether the cold
run's scan frames and fused trajectory are the same, byte for byte.

    .venv/bin/python analysis/bench_e2e.py --out analysis/bench_e2e.json

Targets: cold <= 600 s and warm <= 150 s on a quiet machine (load < 1.5 at
the start), the reconstruction figures met, 0 collisions.
"""

from __future__ import annotations

import argparse
import collections
import json
import os
import resource
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / "analysis"))

TARGET_COLD_S, TARGET_WARM_S = 600.0, 150.0
# What the warm run recomputes: the cache entries that depend on the
# prompt, the refined waypoints (the scan, its poses, maps and frame
# embeddings, and the scene's render assets stay).
RECOMPUTED_IN_WARM = ("refinement",)
PROFILE_RATE_HZ = 20


# The reconstruction targets the cold run's scan must still meet.
RECONSTRUCTION_TARGETS = {"registered_fraction": (">=", 0.95), "ate_rmse_m": ("<=", 0.05), "map_iou": (">=", 0.85),
                          "doorways_passable_fraction": (">=", 1.0)}


def reconstruction_met(check: dict) -> bool:
    rows = check.get("scans", {})
    rows = list(rows.values()) if isinstance(rows, dict) else list(rows)
    if not rows:
        return False
    for row in rows:
        for key, (op, bound) in RECONSTRUCTION_TARGETS.items():
            v = row.get(key)
            if v is None or (v < bound if op == ">=" else v > bound):
                return False
    return True


def log(msg: str) -> None:
    print(f"[bench_e2e] {msg}", file=sys.stderr, flush=True)


def children_cpu_s() -> float:
    ru = resource.getrusage(resource.RUSAGE_CHILDREN)
    return ru.ru_utime + ru.ru_stime


def run_once(label: str, args, cache: Path, out_dir: Path, profile: Path | None, log_path: Path) -> dict:
    overrides = json.dumps({"output_dir": str(out_dir)})
    cmd = [sys.executable, "-m", "acdc_drake", "run", "--scenario_file", args.scenario_file,
           "--scenario_name", args.scenario_name, "--scenario_text", overrides]
    if args.scenario_text:
        cmd += ["--scenario_text", args.scenario_text]
    if profile is not None:
        cmd = [shutil.which("py-spy") or str(Path(sys.executable).with_name("py-spy")), "record", "--format", "raw",
               "--rate", str(PROFILE_RATE_HZ), "--subprocesses", "--output", str(profile), "--", *cmd]
    env = dict(os.environ, ACDC_CACHE_DIR=str(cache))
    load = [round(v, 2) for v in os.getloadavg()]
    log(f"{label} run: load {load[0]:.2f}")
    cpu0, t0 = children_cpu_s(), time.time()
    with open(log_path, "w") as sink:
        proc = subprocess.Popen(cmd, cwd=REPO, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        for line in proc.stdout:
            sink.write(line)
            if not line.startswith("py-spy>"):
                print(f"  {label}| {line}", end="", file=sys.stderr, flush=True)
        rc = proc.wait()
    wall, cpu = time.time() - t0, children_cpu_s() - cpu0
    out = {"exit_code": rc, "seconds": round(wall, 1), "cpu_seconds": round(cpu, 1), "load_average_at_start": load,
           "log": str(log_path)}
    summary_path = out_dir / "summary.json"
    if rc != 0 or not summary_path.exists():
        out["error"] = f"acdc run exited {rc}; see {log_path}"
        return out
    summary = json.loads(summary_path.read_text())
    # The run's own CPU time: under py-spy the children's time does not
    # reach this process's rusage.
    out["cpu_seconds"] = summary.get("cpu_seconds", out["cpu_seconds"] if profile is None else None)
    out["stages_s"] = summary.get("timings_s", {})
    out["refined_waypoints"] = summary.get("refined_waypoints", [])
    out["dropped_waypoints"] = summary.get("dropped_waypoints", [])
    flight = summary.get("flight", {})
    out["flight"] = {k: v for k, v in flight.items() if isinstance(v, (int, float))}
    out["reconstruction_substages_s"] = reconstruction_substages(cache)
    return out


def reconstruction_substages(cache: Path) -> dict:
    """The reconstruction's own timings from the stats.json of its cache."""
    out = {}
    for stats in sorted((cache / "reconstruction").glob("*/stats.json")):
        data = json.loads(stats.read_text())
        out[stats.parent.name] = {k: round(float(v), 1) for k, v in data.items()
                                  if k.endswith("_seconds") or k == "seconds"}
    return out


def summarise_profile(path: Path, top: int = 10) -> dict:
    """Top functions of a py-spy raw profile (one 'frame;frame;... count'
    line per stack, outermost first), by own samples and by samples
    including callees, as shares of all samples."""
    own, inclusive = collections.Counter(), collections.Counter()
    total = 0
    for line in path.read_text().splitlines():
        stack, _, count = line.rpartition(" ")
        if not stack or not count.isdigit():
            continue
        n = int(count)
        frames = stack.split(";")
        total += n
        own[_short(frames[-1])] += n
        for f in set(_short(f) for f in frames):
            inclusive[f] += n

    def rows(counter):
        return [{"function": f, "share": round(c / total, 4), "samples": c} for f, c in counter.most_common(top)]

    # Inclusive shares are led by the entry points that hold every stack;
    # the project's own functions say where the run goes.
    ours = collections.Counter({f: c for f, c in inclusive.items() if "acdc_drake/" in f and "__main__" not in f
                                and "cli.py" not in f})
    return {"samples": total, "rate_hz": PROFILE_RATE_HZ, "top_own": rows(own), "top_inclusive_acdc": rows(ours)}


def _short(frame: str) -> str:
    # "name (path:line)": keep the path from the package on.
    name, _, where = frame.partition(" (")
    for marker in ("site-packages/", "acdc_drake/", "lib/python3"):
        k = where.find(marker)
        if k >= 0:
            where = where[k:]
            break
    return f"{name} ({where}" if where else name


def recheck_reconstruction(cache: Path, scene: str, seed: int, out: Path) -> dict:
    cmd = [sys.executable, str(REPO / "analysis" / "bench_reconstruction.py"), "--only", "doorways",
           "--scans", f"{scene}:{seed}", "--out", str(out)]
    done = subprocess.run(cmd, cwd=REPO, env=dict(os.environ, ACDC_CACHE_DIR=str(cache)),
                          capture_output=True, text=True)
    if done.returncode != 0 or not out.exists():
        return {"error": f"bench_reconstruction exited {done.returncode}: {done.stderr.strip()[-400:]}"}
    data = json.loads(out.read_text())
    return data.get("doorways", data)


def waypoint_shift(a: list[dict], b: list[dict]) -> dict:
    import math

    if len(a) != len(b):
        return {"same_count": False, "count": [len(a), len(b)]}
    pos = [math.dist((p["x"], p["y"], p["z"]), (q["x"], q["y"], q["z"])) for p, q in zip(a, b)]
    yaw = [abs((p["yaw_deg"] - q["yaw_deg"] + 180) % 360 - 180) for p, q in zip(a, b)]
    return {"same_count": True, "max_position_m": round(max(pos, default=0.0), 3),
            "max_yaw_deg": round(max(yaw, default=0.0), 1)}


def same_as_reference_cache(cache: Path, reference: Path) -> dict:
    """Whether the scan frames and fused trajectories of `cache` equal, byte
    for byte, the entries of the same keys in `reference`; for a fused
    trajectory also the largest pose difference and whether the same
    frames registered."""
    import hashlib

    import numpy as np

    def digest(folder: Path) -> str:
        h = hashlib.sha256()
        for f in sorted(p for p in folder.rglob("*") if p.is_file()):
            h.update(f.relative_to(folder).as_posix().encode())
            h.update(f.read_bytes())
        return h.hexdigest()

    out = {}
    for kind, pattern in (("scan_frames", "scans/*/image"), ("scan_depth", "scans/*/depth"),
                          ("fused_trajectory", "poses/*/trajectory.npz")):
        rows = {}
        for path in sorted((cache / "reconstruction").glob(pattern)):
            rel = path.relative_to(cache / "reconstruction")
            other = reference / "reconstruction" / rel
            if other.exists():
                a = digest(path) if path.is_dir() else hashlib.sha256(path.read_bytes()).hexdigest()
                b = digest(other) if other.is_dir() else hashlib.sha256(other.read_bytes()).hexdigest()
                rows[str(rel)] = a == b
                if path.suffix == ".npz":
                    with np.load(path) as x, np.load(other) as y:
                        rows[str(rel)] = {"identical_bytes": a == b,
                                          "max_pose_difference": float(np.abs(x["T_WC"] - y["T_WC"]).max()),
                                          "same_frames_registered": bool(np.array_equal(x["registered"],
                                                                                         y["registered"]))}
        out[kind] = rows or "no entry of the same key in the reference cache"
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", required=True)
    ap.add_argument("--scenario_file", default=str(REPO / "scenarios" / "default.yaml"))
    ap.add_argument("--scenario_name", default="default")
    ap.add_argument("--scenario_text", default="", help="YAML overrides applied to both runs")
    ap.add_argument("--no-profile", action="store_true", help="do not sample the cold run with py-spy")
    ap.add_argument("--reference", help="an earlier bench_e2e JSON: report how far the waypoints moved")
    ap.add_argument("--keep", help="keep the temporary cache and outputs in this folder")
    ap.add_argument("--reference_cache", help="a cache made by earlier code: compare the cold run's scan frames and "
                                              "fused trajectory with its entries of the same keys")
    args = ap.parse_args()
    from provenance import finish, start

    prov = start()
    profile_ok = not args.no_profile and (shutil.which("py-spy") or Path(sys.executable).with_name("py-spy").exists())
    if not args.no_profile and not profile_ok:
        log("py-spy is not installed (.venv/bin/pip install -e '.[bench]'): the cold run is not profiled")
    work = Path(args.keep) if args.keep else Path(tempfile.mkdtemp(prefix="acdc_e2e_"))
    work.mkdir(parents=True, exist_ok=True)
    cache = work / "cache"
    if cache.exists():
        shutil.rmtree(cache)
    report: dict = {"scenario": f"{args.scenario_file}:{args.scenario_name}", "scenario_text": args.scenario_text,
                    "work_dir": str(work) if args.keep else None, "warm_recomputes": list(RECOMPUTED_IN_WARM)}
    try:
        profile = work / "cold_profile.txt" if profile_ok else None
        cold = run_once("cold", args, cache, work / "out_cold", profile, work / "cold.log")
        report["cold"] = cold
        report["seconds_total_cold"] = cold["seconds"]
        if profile is not None and profile.exists():
            report["cold_profile"] = summarise_profile(profile)
        if args.reference_cache:
            report["reference_cache"] = args.reference_cache
            report["cold_vs_reference_cache"] = same_as_reference_cache(cache, Path(args.reference_cache))
        if cold["exit_code"] == 0:
            for name in RECOMPUTED_IN_WARM:
                shutil.rmtree(cache / name, ignore_errors=True)
            warm = run_once("warm", args, cache, work / "out_warm", None, work / "warm.log")
            report["warm"] = warm
            report["seconds_total_warm"] = warm["seconds"]
            scenario = json.loads((work / "out_cold" / "summary.json").read_text())["scene"]
            report["reconstruction_check"] = recheck_reconstruction(
                cache, scenario["name"], int(scenario.get("seed") or 0), work / "bench_reconstruction.json")
            if warm.get("refined_waypoints"):
                report["warm_vs_cold_waypoints"] = waypoint_shift(cold["refined_waypoints"], warm["refined_waypoints"])
        if args.reference and cold.get("refined_waypoints"):
            ref = json.loads(Path(args.reference).read_text())
            report["reference"] = args.reference
            report["cold_vs_reference_waypoints"] = waypoint_shift(ref["cold"]["refined_waypoints"],
                                                                   cold["refined_waypoints"])
    finally:
        if not args.keep:
            shutil.rmtree(work, ignore_errors=True)
    quiet = prov["load_average_at_start"][0] < 1.5
    report["targets"] = {
        "quiet_machine_at_start": quiet,
        "seconds_total_cold_at_most_600": report.get("seconds_total_cold", float("inf")) <= TARGET_COLD_S,
        "seconds_total_warm_at_most_150": report.get("seconds_total_warm", float("inf")) <= TARGET_WARM_S,
        "zero_collisions": all(r.get("flight", {}).get("collisions", 1) == 0
                               for r in (report.get("cold", {}), report.get("warm", {}))),
        "reconstruction_figures_met": reconstruction_met(report.get("reconstruction_check", {})),
    }
    report["provenance"] = finish(prov)
    Path(args.out).write_text(json.dumps(report, indent=1) + "\n")
    log(f"cold {report.get('seconds_total_cold')} s, warm {report.get('seconds_total_warm')} s; wrote {args.out}")
    if report.get("cold", {}).get("exit_code") != 0:
        sys.exit(1)


if __name__ == "__main__":
    main()
