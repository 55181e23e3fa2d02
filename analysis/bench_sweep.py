"""`acdc sweep` on Ray: throughput with 1 and 2 workers, identical tables,
resume after an interrupt, retry after a killed worker.

    python analysis/bench_sweep.py --out analysis/bench_sweep.json          # 8 points
    python analysis/bench_sweep.py --points 2 --out /tmp/bench_sweep.json   # smoke test

The sweep flies two planner tours (short prompts naming two or three rooms
of the cottage, whose scan is cached in .cache) under `--points / 2`
disturbance draws each, with few refinement iterations and 2 fps footage so
that a point costs about a minute.  Each phase runs the real command
(`acdc sweep`, a local Ray instance) in its own output folder:

1. warm-up and retry: one point of each tour with 2 workers; the worker of
   the first point is SIGKILLed mid-run.  `retry_ok`: Ray ran it again and
   it finished, and no temporary point folder or cache entry is left.  It
   also fills the cache (refinements of both tours), so phases 2 and 3 time
   the same work.
2. the sweep with 1 worker, then with 2.  `speedup`: the ratio of their
   throughputs (points per wall second, Ray's start included), target 1.6;
   `tables_identical`: results.csv and results.parquet equal byte for byte.
3. resume: the first tour's first three draws (or the whole sweep when it
   is smaller), 1 worker, interrupted with SIGINT once the first point is
   in the manifest, then the same command again.  `resume_ok`: the second
   invocation ran only the points the manifest lacked, and their rows equal
   those of phase 2.
"""

from __future__ import annotations

import argparse
import json
import os
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))
sys.path.insert(0, str(Path(__file__).resolve().parent))

TOURS = ("Show the kitchen and the bedroom", "Film the living room, then the dining room and the entrance")
BASE = {"scene": "cottage", "refinement": {"iterations": 3, "progress": False},
        "execution": {"footage_fps": 2.0}}


def log(message: str) -> None:
    print(f"[bench_sweep] {message}", file=sys.stderr, flush=True)


def write_sweep(path: Path, prompts, draws) -> Path:
    import yaml

    path.write_text(yaml.safe_dump({"base": BASE, "axes": {"prompts": list(prompts), "disturbance_draws": list(draws)},
                                    "max_retries": 2}, sort_keys=False))
    return path


def acdc(args: list[str], log_path: Path) -> subprocess.Popen:
    with open(log_path, "a") as f:
        return subprocess.Popen([sys.executable, "-m", "acdc_drake", "sweep", *args], cwd=REPO, stdout=f,
                                stderr=subprocess.STDOUT, start_new_session=True)


def run_sweep(sweep: Path, out: Path, workers: int, log_path: Path, timeout_s: float) -> dict:
    t0 = time.time()
    p = acdc(["--sweep_file", str(sweep), "--out", str(out), "--workers", str(workers)], log_path)
    rc = p.wait(timeout_s)
    return {"exit_code": rc, "wall_s": round(time.time() - t0, 1)}


def manifest_ids(out: Path) -> list[str]:
    from acdc_drake.sweep.results import read_manifest

    return sorted(read_manifest(out))


def attempts(out: Path, point_id: str) -> list[str]:
    return sorted(p.name for p in (out / "attempts").glob(f"{point_id}.*"))


def temporaries(*roots: Path) -> list[str]:
    return sorted(str(p) for root in roots if root.exists() for p in root.rglob(".tmp_*"))


def csv_rows(out: Path) -> dict[str, str]:
    """Point id -> its line of results.csv, as written."""
    lines = (out / "results.csv").read_text().splitlines()
    return {line.split(",", 1)[0]: line for line in lines[1:]}


def statuses(out: Path) -> dict[str, int]:
    import csv

    with open(out / "results.csv") as f:
        found = [row["status"] for row in csv.DictReader(f)]
    return {s: found.count(s) for s in sorted(set(found))}


def phase_retry(work: Path, timeout_s: float) -> dict:
    from acdc_drake.core.paths import cache_dir

    out = work / "retry"
    sweep = write_sweep(work / "retry.yaml", TOURS, [0])
    t0 = time.time()
    p = acdc(["--sweep_file", str(sweep), "--out", str(out), "--workers", "2"], work / "retry.log")
    killed = None
    while p.poll() is None and time.time() - t0 < timeout_s:
        first = attempts(out, "p0000")
        if first and killed is None and time.time() - (out / "attempts" / first[0]).stat().st_mtime > 15:
            killed = int((out / "attempts" / first[0]).read_text().split()[1])
            os.kill(killed, signal.SIGKILL)
            log(f"killed the worker of p0000 (pid {killed}) mid-run")
        time.sleep(0.5)
    rc = p.wait(max(1.0, timeout_s - (time.time() - t0)))
    rows = csv_rows(out) if (out / "results.csv").exists() else {}
    # Temporary names left by this phase (the cache may be shared with other work).
    left = [p for p in temporaries(out / "points", cache_dir()) if Path(p).exists() and Path(p).stat().st_mtime >= t0]
    ok = rc == 0 and killed is not None and len(attempts(out, "p0000")) == 2 and ",ok," in rows.get("p0000", "") \
        and not left
    return {"exit_code": rc, "wall_s": round(time.time() - t0, 1), "killed_pid": killed,
            "attempts_p0000": len(attempts(out, "p0000")), "row_p0000": rows.get("p0000"),
            "temporaries_left": left, "retry_ok": ok}


def phase_resume(work: Path, draws: list[int], reference: dict[str, str], timeout_s: float) -> dict:
    out = work / "resume"
    # The first tour's first draws keep the ids of the main sweep's points.
    sweep = write_sweep(work / "resume.yaml", TOURS[:1], draws[:3]) if len(draws) >= 3 \
        else write_sweep(work / "resume.yaml", TOURS, draws)
    args = ["--sweep_file", str(sweep), "--out", str(out), "--workers", "1"]
    t0 = time.time()
    p = acdc(args, work / "resume.log")
    while p.poll() is None and not manifest_ids(out) and time.time() - t0 < timeout_s:
        time.sleep(0.2)
    os.killpg(p.pid, signal.SIGINT)  # as Ctrl-C in a terminal: the whole process group
    first_rc = p.wait(120)
    done_first = manifest_ids(out)
    attempts_first = {i: len(attempts(out, i)) for i in done_first}
    t1 = time.time()
    p = acdc(args, work / "resume.log")
    second_rc = p.wait(timeout_s)
    rows = csv_rows(out) if (out / "results.csv").exists() else {}
    reran = [i for i in done_first if len(attempts(out, i)) != attempts_first[i]]
    manifest_lines = [json.loads(line)["id"] for line in (out / "manifest.jsonl").read_text().splitlines()]
    all_ids = sorted(rows)
    ok = (first_rc == 130 and second_rc == 0 and done_first and len(done_first) < len(all_ids) and not reran
          and sorted(manifest_lines) == all_ids and all(rows[i] == reference.get(i) for i in all_ids))
    return {"first_exit_code": first_rc, "second_exit_code": second_rc, "points": len(all_ids),
            "finished_before_interrupt": done_first, "rerun_of_finished_points": reran,
            "second_invocation_wall_s": round(time.time() - t1, 1),
            "rows_equal_main_sweep": all(rows[i] == reference.get(i) for i in all_ids), "resume_ok": bool(ok)}


def main() -> int:
    from provenance import finish, require, start

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", required=True, help="bench JSON")
    parser.add_argument("--points", type=int, default=8, help="points of the main sweep (even, >= 2): 2 tours x N/2 draws")
    parser.add_argument("--work", default=None, help="folder for the sweeps' outputs (default: a temporary one)")
    parser.add_argument("--timeout-s", type=float, default=3600.0, help="limit per sweep invocation")
    args = parser.parse_args()
    if args.points < 2 or args.points % 2:
        print("error: --points must be even and at least 2 (two tours x N/2 draws)", file=sys.stderr)
        return 2
    prov = start()
    from acdc_drake.core.paths import cache_dir

    require(cache_dir() / "reconstruction" / "scans", "the cottage's cached scan (run acdc run once)")
    work = Path(args.work or tempfile.mkdtemp(prefix="bench_sweep_"))
    work.mkdir(parents=True, exist_ok=True)
    draws = list(range(args.points // 2))
    result: dict = {"points": args.points, "tours": list(TOURS), "disturbance_draws": draws, "base": BASE,
                    "work": str(work)}

    log("phase 1: warm-up with a killed worker (retry)")
    result["retry"] = phase_retry(work, args.timeout_s)
    log(f"retry: {result['retry']}")

    sweep = write_sweep(work / "sweep.yaml", TOURS, draws)
    runs = {}
    for workers in (1, 2):
        log(f"phase 2: {args.points} points with {workers} worker(s)")
        runs[workers] = run_sweep(sweep, work / f"workers_{workers}", workers, work / f"workers_{workers}.log",
                                  args.timeout_s)
        runs[workers]["throughput_points_per_min"] = round(60 * args.points / runs[workers]["wall_s"], 3)
        log(f"{workers} worker(s): {runs[workers]}")
    result["runs"] = {f"workers_{k}": v for k, v in runs.items()}
    result["speedup"] = round(runs[1]["wall_s"] / runs[2]["wall_s"], 3)
    a, b = work / "workers_1", work / "workers_2"
    result["tables_identical"] = all((a / n).is_file() and (a / n).read_bytes() == (b / n).read_bytes()
                                     for n in ("results.csv", "results.parquet"))
    reference = csv_rows(b) if (b / "results.csv").exists() else {}
    result["statuses"] = statuses(b) if reference else {}

    log("phase 3: interrupt and resume")
    result["resume"] = phase_resume(work, draws, reference, args.timeout_s)
    log(f"resume: {result['resume']}")

    result["targets"] = {"speedup >= 1.6": result["speedup"] >= 1.6, "tables_identical": result["tables_identical"],
                         "resume_ok": result["resume"]["resume_ok"], "retry_ok": result["retry"]["retry_ok"]}
    result["provenance"] = finish(prov)
    Path(args.out).write_text(json.dumps(result, indent=2))
    print(f"wrote {args.out}: speedup {result['speedup']}, tables_identical {result['tables_identical']}, "
          f"resume_ok {result['resume']['resume_ok']}, retry_ok {result['retry']['retry_ok']}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
