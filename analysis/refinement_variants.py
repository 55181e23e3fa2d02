"""One table of the refinement robustness study's variants: which setting
gave which outcome, measured at which commit.

Each input is the JSON that `analysis/bench_refinement_robustness.py` wrote
for one setting (both the current layout, with `study` and `runs`, and the
older one, with seed-0 lists and `other_refinement_seeds`, are read), or the
printed lines of a run that wrote no JSON.  A row is one (T*, arm) of one
input:

- setting: what differs from the current refinement defaults
  (acdc_drake/refinement/config.py), plus the T*, room and set of starts;
- outcome: runs that reach cos 0.95 (per refinement seed), final yaw within
  15 deg, final pose within 0.2 m and 10 deg, median iterations to 0.95
  over all runs ("never" when more than half never reach it), median final
  position and yaw error;
- commit: the code's commit as the result records it (or as its file name
  says), else the commit that added the result to the repository.

    python analysis/refinement_variants.py DIR_OR_FILES... --out analysis/refinement_variants.md
    python analysis/refinement_variants.py --git REV:analysis/bench_refinement_variants --git REV:FILE.json ...

With `--git`, inputs are read from the repository's history, so the table
can be regenerated after the raw files have left the tree; the command that
generated the committed table is its last line.
"""

from __future__ import annotations

import argparse
import json
import math
import re
import shlex
import subprocess
import sys
from dataclasses import asdict
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))

from acdc_drake.refinement.config import OracleConfig, RefinementConfig  # noqa: E402

HASH_IN_NAME = re.compile(r"_([0-9a-f]{7})$")
# A run stopped before it wrote its JSON leaves only its printed lines; the
# settings it ran with are those of the code at its commit.
PRINTED_RUNS = {
    "local_lose_shift_stop20.log": {
        "commit": "ecf1fd9",
        "settings": {"ours": {"local.schedule": "lose_shift", "local.every": 2, "stop_after_unchanged": 20},
                     "algorithm1": {"algorithm": "algorithm1", "trust_rot_deg": 30.0, "stop_after_unchanged": 0}},
    },
}
RUN_LINE = re.compile(r"^\s+(\w+) (\w+) seed (\d+) run (\d+): cos [\d.]+ -> ([\d.]+), iters to 0.95 (\w+), .*?"
                      r"pos err [\d.]+ -> ([\d.]+) m, yaw err ([\d.]+) -> ([\d.]+) deg")


def defaults() -> dict:
    c = RefinementConfig()
    o = OracleConfig()
    return {
        "algorithm": c.algorithm, "iterations": c.iterations, "candidates": c.candidates,
        "trust_radius_m": c.trust_radius_m, "trust_rot_deg": c.trust_rot_deg,
        "trust_shrink_per_win": c.trust_shrink_per_win,
        "kernel.trans_lengthscale_m": c.kernel.trans_lengthscale_m,
        "kernel.rot_lengthscale_deg": round(math.degrees(c.kernel.rot_lengthscale_rad), 1),
        "kernel.outputscale": c.kernel.outputscale, "evidence_fit.every": c.evidence_fit.every,
        "max_offset_m": c.max_offset_m, "render_supersample": c.render_supersample,
        "render_size": f"{c.render_width}x{c.render_height}",
        "stop_after_unchanged": c.stop_after_unchanged,
        "local.every": c.local.every, "local.schedule": c.local.schedule,
        "embedding_stages": "+".join(o.reference_embedding_stages),
        "embedding_grids": "+".join(map(str, o.reference_embedding_grids)),
    } | {f"local.{k}": v for k, v in asdict(c.local).items() if k not in ("every", "schedule")}


def _round(v):
    return round(v, 3) if isinstance(v, float) else v


def settings_of(doc: dict, arm_config: dict | None) -> dict:
    """The study's settings in the keys of `defaults()`.  The older layout
    predates early stop and the local end game: every run ran all its
    iterations with the global draw only."""
    s = {"embedding_stages": "+".join(doc.get("embedding_stages", [])),
         "embedding_grids": "+".join(map(str, doc.get("embedding_grids", [])))}
    if doc.get("render_size"):
        s["render_size"] = "x".join(map(str, doc["render_size"]))
    cfg = arm_config if arm_config is not None else doc
    tr = cfg.get("trust_region", {})
    s.update({"trust_radius_m": tr.get("radius_m"), "trust_rot_deg": tr.get("rot_deg"),
              "trust_shrink_per_win": tr.get("shrink_per_win", 1.0)})
    if tr.get("shrink_per_win", 1.0) != 1.0:
        s.update({"trust_radius_min_m": tr.get("radius_min_m"), "trust_rot_min_deg": tr.get("rot_min_deg")})
    k = cfg.get("kernel", {})
    s.update({"kernel.trans_lengthscale_m": k.get("trans_lengthscale_m"),
              "kernel.rot_lengthscale_deg": round(k["rot_lengthscale_deg"], 1) if "rot_lengthscale_deg" in k else None,
              "kernel.outputscale": k.get("outputscale")})
    s["evidence_fit.every"] = cfg.get("evidence_fit_every", 0)
    # Older results that record no bound or supersampling ran without them.
    s["max_offset_m"] = cfg.get("max_offset_m", 0.0)
    s["render_supersample"] = cfg.get("render_supersample", 1)
    if arm_config is None:
        s.update({"algorithm": "local_global", "iterations": 100, "candidates": 64, "stop_after_unchanged": 0,
                  "local.every": 0})
    else:
        s.update({"algorithm": cfg.get("algorithm"), "iterations": cfg.get("iterations"),
                  "candidates": cfg.get("candidates"), "stop_after_unchanged": cfg.get("stop_after_unchanged", 0)})
        local = cfg.get("local") or {"every": 0}
        for key, v in local.items():
            s[f"local.{key}"] = v
        if local.get("every") and "schedule" not in local:
            s["local.schedule"] = "every"  # the only schedule before lose_shift existed
    return {k: _round(v) for k, v in s.items() if v is not None}


# Run conditions rather than settings under study: shown in their own column.
CONDITIONS = ("render_size", "stop_after_unchanged", "iterations")
# Sections of the table, by which part of the loop a row's setting changes.
SECTIONS = (
    ("defaults", "The current defaults"),
    ("trust", "Trust region (`trust_radius_m`, `trust_rot_deg`, `trust_shrink_per_win`)"),
    ("kernel", "GP kernel (`kernel.*`, `evidence_fit.every`)"),
    ("embedding", "Reference-view embedding (`oracle.reference_embedding_*`)"),
    ("bound", "Search bound and anti-aliasing (`max_offset_m`, `render_supersample`)"),
    ("local", "Local end game (`local.*`)"),
    ("algorithm1", "The paper's Algorithm 1"),
    ("combined", "Several settings at once (earlier defaults)"),
)


def section_of(diff_keys: list[str], algorithm: str) -> str:
    if algorithm == "algorithm1":
        return "algorithm1"
    kinds = set()
    for k in diff_keys:
        if k.startswith("trust_"):
            kinds.add("trust")
        elif k.startswith("kernel.") or k.startswith("evidence_fit"):
            kinds.add("kernel")
        elif k.startswith("embedding"):
            kinds.add("embedding")
        elif k in ("max_offset_m", "render_supersample"):
            kinds.add("bound")
        elif k.startswith("local."):
            kinds.add("local")
        else:
            kinds.add("combined")
    if not kinds:
        return "defaults"
    return kinds.pop() if len(kinds) == 1 else "combined"


def conditions_text(s: dict) -> str:
    stop = s.get("stop_after_unchanged", 0)
    return (f"{s.get('render_size', '?')}, {s.get('iterations', '?')} iterations, "
            + (f"stop after {stop} unchanged" if stop else "no early stop"))


def setting_diff(s: dict, base: dict) -> list[tuple[str, object]]:
    local_on = s.get("local.every", 0) != 0
    diff = []
    for k, v in s.items():
        if k in CONDITIONS or (k.startswith("local.") and k != "local.every" and not local_on):
            continue
        if k in ("trust_radius_min_m", "trust_rot_min_deg") or (k in base and base[k] != v):
            diff.append((k, v))
    return diff


def setting_text(s: dict, base: dict) -> str:
    if s.get("algorithm") == "algorithm1":
        shown = {k: v for k, v in s.items() if k in ("trust_radius_m", "trust_rot_deg", "candidates", "iterations")
                 or k.startswith("embedding") or k.startswith("kernel.")}
        diff = [f"{k} {v}" for k, v in shown.items() if base.get(k) != v and k not in ("candidates", "iterations")]
        return "the paper's Algorithm 1" + (f" ({', '.join(diff)})" if diff else "")
    diff = [f"{k} {v}" for k, v in setting_diff(s, base)]
    return ", ".join(diff) if diff else "defaults"


def outcome(final_cos, iters, pos, yaw, per_seed) -> dict:
    n = len(final_cos)
    reached = [i for i in iters if i is not None and i != "inf" and not (isinstance(i, float) and math.isinf(i))]
    all_iters = sorted(reached) + [math.inf] * (n - len(reached))
    med = all_iters[n // 2] if n % 2 else 0.5 * (all_iters[n // 2 - 1] + all_iters[n // 2])
    return {
        "runs": n, "reach": len(reached), "per_seed": per_seed,
        "yaw_le_15": sum(y <= 15.0 for y in yaw),
        "pose_le_0_2m_10deg": sum(p <= 0.2 and y <= 10.0 for p, y in zip(pos, yaw)),
        "median_iters": med,
        "median_pos_m": sorted(pos)[n // 2] if n % 2 else 0.5 * sum(sorted(pos)[n // 2 - 1:n // 2 + 1]),
        "median_yaw_deg": sorted(yaw)[n // 2] if n % 2 else 0.5 * sum(sorted(yaw)[n // 2 - 1:n // 2 + 1]),
    }


def _reached(i) -> bool:
    return i is not None and i != "inf" and not (isinstance(i, float) and math.isinf(i))


def rows_of(name: str, text: str, starts_label) -> list[dict]:
    if name.endswith(".log"):
        return _rows_of_printed(name, text, starts_label)
    doc = json.loads(text)
    doc = doc.get("part1", doc)
    rows = []
    if "study" in doc:
        by = {}
        for r in doc["runs"]:
            by.setdefault((r["target"], r["algorithm"]), []).append(r)
        for (target, arm), runs in by.items():
            seeds = sorted({r["refine_seed"] for r in runs})
            per_seed = [sum(_reached(r["iters_to_0_95"]) for r in runs if r["refine_seed"] == s) for s in seeds]
            starts = tuple(round(r["initial_yaw_err_deg"]) for r in runs if r["refine_seed"] == seeds[0])
            rows.append({"target": target, "room": doc.get("room"), "starts": starts_label(starts),
                         "settings": settings_of(doc, doc.get("configs", {}).get(arm, {})),
                         **outcome([r["final_cos"] for r in runs], [r["iters_to_0_95"] for r in runs],
                                   [r["final_pos_err_m"] for r in runs], [r["final_yaw_err_deg"] for r in runs],
                                   per_seed)})
        return rows
    seeds = [doc] + [doc["other_refinement_seeds"][k] for k in sorted(doc.get("other_refinement_seeds", {}))]
    cat = lambda key: [v for s in seeds for v in s[key]]  # noqa: E731
    rows.append({"target": doc.get("target_rule", "open"), "room": doc.get("room"),
                 "starts": starts_label(tuple(round(v) for v in doc["initial_yaw_err_deg"])),
                 "settings": settings_of(doc, None),
                 **outcome(cat("final_cos"), cat("iters_to_0_95"), cat("final_pos_err_m"), cat("final_yaw_err_deg"),
                           [sum(_reached(i) for i in s["iters_to_0_95"]) for s in seeds])})
    return rows


def _rows_of_printed(name: str, text: str, starts_label) -> list[dict]:
    known = PRINTED_RUNS.get(Path(name).name)
    if known is None:
        return []
    base = defaults()
    runs = {}
    for line in text.splitlines():
        m = RUN_LINE.match(line)
        if m:
            target, arm, seed, _, cos, iters, pos, yaw0, yaw = m.groups()
            runs.setdefault((target, arm), []).append(
                (int(seed), float(cos), None if iters in ("inf", "None", "never") else int(iters), float(pos), float(yaw),
                 round(float(yaw0))))
    rows = []
    for (target, arm), rs in runs.items():
        seeds = sorted({r[0] for r in rs})
        settings = {**base, **known["settings"].get(arm, {})}
        starts = starts_label(tuple(r[5] for r in rs if r[0] == seeds[0]))
        rows.append({"target": target, "room": "living_room", "starts": starts, "settings": settings,
                     "commit": known["commit"],
                     **outcome([r[1] for r in rs], [r[2] for r in rs], [r[3] for r in rs], [r[4] for r in rs],
                               [sum(r[2] is not None for r in rs if r[0] == s) for s in seeds])})
    return rows


def _git(*args) -> str:
    return subprocess.run(["git", "-C", str(REPO), *args], capture_output=True, text=True, check=True).stdout


def load_inputs(paths: list[str], git_specs: list[str]) -> list[tuple[str, str, str | None]]:
    """(name, text, commit that added it) of every input (commit None when unknown)."""
    items = []
    for spec in git_specs:
        rev, _, path = spec.partition(":")
        if _git("cat-file", "-t", f"{rev}:{path}").strip() == "tree":
            names = [f"{path.rstrip('/')}/{n}" for n in _git("ls-tree", "--name-only", f"{rev}:{path}").split()]
        else:
            names = [path]
        for name in names:
            if name.endswith((".json", ".log")):
                added = _git("log", "--diff-filter=A", "--format=%h", rev, "--", name).split()
                items.append((Path(name).name, _git("show", f"{rev}:{name}"), added[-1] if added else None))
    for p in map(Path, paths):
        for f in sorted(p.glob("*")) if p.is_dir() else [p]:
            if f.suffix in (".json", ".log"):
                try:
                    added = _git("log", "--diff-filter=A", "--format=%h", "--", str(f.resolve())).split()
                except subprocess.CalledProcessError:
                    added = []
                items.append((f.name, f.read_text(), added[-1] if added else None))
    return items


def commit_of(name: str, text: str, added: str | None) -> str:
    if name.endswith(".json"):
        prov = json.loads(text).get("provenance") or {}
        if prov.get("git_commit"):
            return prov["git_commit"][:7]
        if prov.get("recorded_in_commit"):
            return prov["recorded_in_commit"][:7] + " (recorded)"
    m = HASH_IN_NAME.search(Path(name).stem)
    if m:
        return m.group(1)
    return f"{added} (recorded)" if added else "unknown"


def _fmt_iters(v) -> str:
    return "never" if math.isinf(v) else f"{v:g}"


def table(rows: list[dict], command: str) -> str:
    base = defaults()
    lines = [
        "# Refinement robustness study: settings and outcomes",
        "",
        "Generated by `analysis/refinement_variants.py` from the results of",
        "`analysis/bench_refinement_robustness.py`; do not edit by hand.",
        "Reference-view oracle, cottage, 7 starts within 1 m of T* with arbitrary",
        "yaw, each refined with every refinement seed listed.  Setting: what differs",
        "from the current defaults (`acdc_drake/refinement/config.py`, listed at the",
        "end); starts: which set of 7 initial poses (same letter, same poses); runs:",
        "view size, iterations and stop rule.  Commit: the code's commit; \"(recorded)\"",
        "marks the commit that added the result where the result does not name its",
        "code's commit.",
    ]
    header = ("| setting | T* | room | starts | runs | cos >= 0.95 (per seed) | final yaw <= 15 deg "
              "| pose <= 0.2 m, 10 deg | median iters to 0.95 | median final pos / yaw error | result | commit |")
    for key, title in SECTIONS:
        part = [r for r in rows if r["section"] == key]
        if not part:
            continue
        lines += ["", f"## {title}", "", header, "|---|---|---|---|---|---|---|---|---|---|---|---|"]
        for r in sorted(part, key=lambda r: (r["setting"], r["target"], r["starts"], r["file"])):
            lines.append(
                f"| {r['setting']} | {r['target']} | {r['room']} | {r['starts']} | {r['conditions']} | "
                f"{r['reach']}/{r['runs']} ({'/'.join(map(str, r['per_seed']))}) | {r['yaw_le_15']}/{r['runs']} | "
                f"{r['pose_le_0_2m_10deg']}/{r['runs']} | {_fmt_iters(r['median_iters'])} | "
                f"{r['median_pos_m']:.2f} m, {r['median_yaw_deg']:.1f} deg | {r['file']} | {r['commit']} |")
    lines += ["", "Current defaults: " + ", ".join(f"{k} {v}" for k, v in base.items()) + ".",
              "", f"Generated with `{command}`."]
    return "\n".join(lines) + "\n"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("inputs", nargs="*", help="result JSON files (or folders of them) of bench_refinement_robustness.py")
    ap.add_argument("--git", action="append", default=[],
                    help="REV:PATH (a result file or a folder of them) in the repository's history; repeatable")
    ap.add_argument("--out", default=str(REPO / "analysis" / "refinement_variants.md"))
    args = ap.parse_args(argv)
    items = load_inputs(args.inputs, args.git)
    if not items:
        print("error: no inputs: pass result JSON files or folders, or --git REV:PATH", file=sys.stderr)
        return 2
    def starts_label(key: tuple) -> tuple:
        return key

    base = defaults()
    rows = []
    for name, text, added in sorted(items, key=lambda i: i[0]):
        for r in rows_of(name, text, starts_label):
            settings = r.pop("settings")
            r["setting"] = setting_text(settings, base)
            r["conditions"] = conditions_text(settings)
            r["section"] = section_of([k for k, _ in setting_diff(settings, base)], settings.get("algorithm"))
            r["file"] = name
            r["commit"] = r.get("commit") or commit_of(name, text, added)
            rows.append(r)
    # Sets of starts lettered by how many rows use them: A the most.
    counts: dict[tuple, int] = {}
    for r in rows:
        counts[r["starts"]] = counts.get(r["starts"], 0) + 1
    letters = {key: chr(ord("A") + i) for i, key in enumerate(sorted(counts, key=lambda k: -counts[k]))}
    for r in rows:
        r["starts"] = letters[r["starts"]]
    command = shlex.join(["python", "analysis/refinement_variants.py", *(sys.argv[1:] if argv is None else argv)])
    Path(args.out).write_text(table(rows, command))
    print(f"{len(rows)} rows from {len(items)} inputs -> {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
