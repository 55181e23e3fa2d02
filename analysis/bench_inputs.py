"""Bad inputs over every subcommand: one clear line, the right exit code,
fast, nothing left behind.

    .venv/bin/python analysis/bench_inputs.py --out analysis/bench_inputs.json

Runs every probe of analysis/inputs/*.yaml (written by
analysis/inputs/build_corpus.py) as its own `acdc` process, niced, at most
`--jobs` at a time, each in an empty working folder and with an empty cache
folder of its own (ACDC_CACHE_DIR), so every probe starts from a cold cache.
Probes marked `needs_scan` (a prompt naming subjects the building lacks,
refused once the scan's description exists) run against `--scan-cache`, a
cache that already holds the scene's scan, and are timed apart.

Reported: tracebacks (stderr or stdout holding a Python traceback),
exit codes by probe class and by category, probes whose exit code or message
differ from what they expect, max_seconds_to_input_error over the cold
probes, hangs (probes still running at `--timeout`, then sent SIGTERM and
after 30 s SIGKILL), partial_outputs (a failed probe
that left a file in its folder, other than its inputs and the lock file
beside an output folder, or a `.tmp_` entry in its cache), secret leaks
(a probe's key found in any output or message), and messages longer than one
line or quoting more than 200 characters of the input.
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import yaml

REPO = Path(__file__).resolve().parents[1]
SHARED = REPO.parent / "shared"
INPUTS = REPO / "analysis" / "inputs"
sys.path.insert(0, str(REPO / "analysis"))
from provenance import finish, start  # noqa: E402


def load_corpus(folder: Path) -> list[dict]:
    probes = []
    for path in sorted(folder.glob("*.yaml")):
        for probe in yaml.safe_load(path.read_text()) or []:
            probe["source"] = path.name
            probes.append(probe)
    return probes


def _subst(text: str, probe_dir: Path) -> str:
    return text.replace("{dir}", str(probe_dir)).replace("{repo}", str(REPO)).replace("{shared}", str(SHARED))


def _write_files(probe: dict, probe_dir: Path) -> set[Path]:
    written = set()
    for name, content in (probe.get("files") or {}).items():
        path = probe_dir / name
        path.parent.mkdir(parents=True, exist_ok=True)
        if isinstance(content, str) and content.startswith("hex:"):
            path.write_bytes(bytes.fromhex(content[4:]))
        else:
            path.write_text(_subst(content, probe_dir))
        written.add(path)
        written.update(p for p in path.parents if probe_dir in p.parents)
    return written


def _left_behind(probe_dir: Path, inputs: set[Path]) -> list[str]:
    out = []
    for p in sorted(probe_dir.rglob("*")):
        if p in inputs or (p.is_file() and p.name.endswith(".lock")):
            continue
        if p.is_dir() and (any(p.iterdir()) or p in inputs):
            continue  # a folder counts through its files
        out.append(str(p.relative_to(probe_dir)))
    return out


def run_probe(probe: dict, timeout_s: float, scan_cache: Path | None, scan_timeout_s: float = 900.0) -> dict:
    probe_dir = Path(tempfile.mkdtemp(prefix="acdc_probe_"))
    cache = Path(tempfile.mkdtemp(prefix="acdc_probe_cache_"))
    inputs = _write_files(probe, probe_dir)
    argv = [_subst(a, probe_dir) for a in probe["argv"]]
    env = dict(os.environ, ACDC_CACHE_DIR=str(cache), OMP_NUM_THREADS="1", PYTHONUNBUFFERED="1")
    if probe.get("needs_scan"):
        if scan_cache is None:
            shutil.rmtree(probe_dir, ignore_errors=True)
            shutil.rmtree(cache, ignore_errors=True)
            return {"id": probe["id"], "skipped": "needs --scan-cache"}
        env["ACDC_CACHE_DIR"] = str(scan_cache)
        timeout_s = scan_timeout_s  # direction embeds every scan frame first
    cmd = ["nice", "-n", "10", sys.executable, "-m", "acdc_drake"] + argv
    t0 = time.monotonic()
    proc = subprocess.Popen(cmd, cwd=probe_dir, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True, errors="replace", start_new_session=True)
    hang = False
    try:
        stdout, stderr = proc.communicate(timeout=timeout_s)
    except subprocess.TimeoutExpired:
        # SIGTERM first, as a person or a scheduler would: the run must
        # clean up after itself; SIGKILL only if it does not end.
        hang = True
        os.killpg(proc.pid, signal.SIGTERM)
        try:
            stdout, stderr = proc.communicate(timeout=30)
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, signal.SIGKILL)
            stdout, stderr = proc.communicate()
    seconds = time.monotonic() - t0
    code = proc.returncode
    left = _left_behind(probe_dir, inputs) if code != 0 else []
    # Only the probe's own (fresh) cache is searched; a shared scan cache
    # may hold other processes' work in progress.
    tmp_cache = [str(p.relative_to(cache)) for p in cache.rglob(".tmp_*")] if not probe.get("needs_scan") else []
    secret = probe.get("secret")
    leaks = []
    if secret:
        if secret in stdout or secret in stderr:
            leaks.append("<stdout/stderr>")
        for p in list(probe_dir.rglob("*")) + list(cache.rglob("*")):
            if p.is_file() and p not in inputs:
                try:
                    if secret.encode() in p.read_bytes():
                        leaks.append(str(p))
                except OSError:
                    pass
    error_lines = [line for line in stderr.splitlines() if line.startswith("acdc ")]
    shutil.rmtree(probe_dir, ignore_errors=True)
    if not probe.get("needs_scan"):
        shutil.rmtree(cache, ignore_errors=True)
    else:
        shutil.rmtree(cache, ignore_errors=True)
    expect = probe["expect_exit"]
    has = probe.get("stderr_has")
    return {
        "id": probe["id"],
        "source": probe["source"],
        "category": probe["category"],
        "class": "infeasible" if expect == 3 else ("needs_scan" if probe.get("needs_scan") else "input"),
        "argv": argv,
        "exit_code": code,
        "expected": expect,
        "seconds": round(seconds, 2),
        "hang": hang,
        "traceback": "Traceback (most recent call last)" in stderr or "Traceback (most recent call last)" in stdout,
        "message": error_lines[-1][:1000] if error_lines else stderr.strip().splitlines()[-1][:1000] if stderr.strip() else "",
        "message_names_input": (has is None) or any(has.lower() in line.lower() for line in error_lines + [stderr]),
        "message_lines": len(error_lines),
        "message_chars": max((len(line) for line in error_lines), default=0),
        "partial_outputs": left,
        "tmp_cache_entries": tmp_cache,
        "secret_leaks": leaks,
    }


def summarize(results: list[dict], timeout_s: float) -> dict:
    ran = [r for r in results if "skipped" not in r]
    by_class: dict[str, dict[str, int]] = {}
    by_category: dict[str, dict[str, int]] = {}
    for r in ran:
        by_class.setdefault(r["class"], {}).setdefault(str(r["exit_code"]), 0)
        by_class[r["class"]][str(r["exit_code"])] += 1
        by_category.setdefault(r["category"], {}).setdefault(str(r["exit_code"]), 0)
        by_category[r["category"]][str(r["exit_code"])] += 1
    cold_input = [r for r in ran if r["class"] == "input" and r["exit_code"] == 2]
    slowest = sorted(cold_input, key=lambda r: -r["seconds"])[:5]
    scan_probes = [r for r in ran if r["class"] == "needs_scan"]
    return {
        "probes": len(results),
        "probes_run": len(ran),
        "skipped": [r["id"] for r in results if "skipped" in r],
        "subcommands": sorted({r["argv"][0] for r in ran if not r["argv"][0].startswith("-")}),
        "tracebacks": sum(r["traceback"] for r in ran),
        "exit_codes": by_class,
        "exit_codes_by_category": by_category,
        "unexpected_exit": [{"id": r["id"], "exit_code": r["exit_code"], "expected": r["expected"],
                             "message": r["message"][:300]} for r in ran if r["exit_code"] != r["expected"]],
        "message_misses_input": [{"id": r["id"], "message": r["message"][:300]} for r in ran
                                 if r["exit_code"] == r["expected"] and not r["message_names_input"]],
        "max_seconds_to_input_error": max((r["seconds"] for r in cold_input), default=None),
        "median_seconds_to_input_error": (sorted(r["seconds"] for r in cold_input)[len(cold_input) // 2]
                                          if cold_input else None),
        "slowest_input_errors": [{"id": r["id"], "seconds": r["seconds"]} for r in slowest],
        "seconds_to_prompt_subject_error_with_scan_cached": [{"id": r["id"], "seconds": r["seconds"],
                                                              "exit_code": r["exit_code"]} for r in scan_probes],
        "hangs": sum(r["hang"] for r in ran if r["class"] != "needs_scan"),
        "hang_ids": [r["id"] for r in ran if r["hang"] and r["class"] != "needs_scan"],
        "needs_scan_past_timeout": [r["id"] for r in ran if r["hang"] and r["class"] == "needs_scan"],
        "timeout_s": timeout_s,
        "hang_rule": "a cold probe still running at timeout_s; a needs_scan probe at --scan-timeout",
        "partial_outputs": sum(bool(r["partial_outputs"] or r["tmp_cache_entries"]) for r in ran),
        "partial_output_ids": [{"id": r["id"], "files": r["partial_outputs"][:5], "tmp": r["tmp_cache_entries"][:5]}
                               for r in ran if r["partial_outputs"] or r["tmp_cache_entries"]],
        "secret_leaks": sum(bool(r["secret_leaks"]) for r in ran),
        "multi_line_errors": [r["id"] for r in ran if r["message_lines"] > 1],
        "longest_error_chars": max((r["message_chars"] for r in ran), default=0),
    }


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", required=True, help="JSON file to write")
    ap.add_argument("--inputs", default=str(INPUTS), help="corpus folder of probe YAML files")
    ap.add_argument("--jobs", type=int, default=2, help="probes at a time (the machine is shared)")
    ap.add_argument("--timeout", type=float, default=60.0, help="seconds before a probe counts as a hang")
    ap.add_argument("--scan-cache", default=None,
                    help="cache folder holding the default scene's scan, for the needs_scan probes")
    ap.add_argument("--scan-timeout", type=float, default=900.0,
                    help="seconds before a needs_scan probe counts as a hang (it embeds the whole scan)")
    ap.add_argument("--only", default=None, help="run only probes whose id contains this")
    args = ap.parse_args()
    prov = start()

    probes = load_corpus(Path(args.inputs))
    if args.only:
        probes = [p for p in probes if args.only in p["id"]]
    scan_cache = Path(args.scan_cache) if args.scan_cache else None
    t0 = time.time()
    load_before = os.getloadavg()
    results = []
    with ThreadPoolExecutor(max_workers=max(1, args.jobs)) as pool:
        for i, r in enumerate(pool.map(lambda p: run_probe(p, args.timeout, scan_cache, args.scan_timeout), probes)):
            results.append(r)
            if "skipped" in r:
                continue
            flag = "" if r["exit_code"] == r["expected"] and not r["traceback"] else "  <-- "
            print(f"[{i + 1}/{len(probes)}] {r['id']}: exit {r['exit_code']} in {r['seconds']:.1f} s{flag}"
                  f"{r['message'][:160] if flag else ''}", flush=True)
    summary = summarize(results, args.timeout)
    summary["wall_seconds"] = round(time.time() - t0, 1)
    summary["load_average_before"] = [round(v, 2) for v in load_before]
    summary["load_average_after"] = [round(v, 2) for v in os.getloadavg()]
    summary["jobs"] = args.jobs
    out = {"summary": summary, "results": results, "provenance": finish(prov)}
    Path(args.out).write_text(json.dumps(out, indent=1))
    keys = ("probes_run", "tracebacks", "exit_codes", "max_seconds_to_input_error", "median_seconds_to_input_error",
            "hangs", "partial_outputs", "secret_leaks", "longest_error_chars")
    print(json.dumps({k: summary[k] for k in keys}, indent=1))
    print(f"unexpected exit codes: {len(summary['unexpected_exit'])}; messages not naming the input: "
          f"{len(summary['message_misses_input'])}; wrote {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
