"""What a sweep keeps: the manifest of finished points and the tables.

`DIR/manifest.jsonl` gets one line per finished point (its id, key, row and
timing), appended and synced as each point ends, so an interrupted sweep
started again with the same DIR skips them.  `DIR/results.parquet` and
`DIR/results.csv` hold one row per point: its axes, status, error and
metrics, all of them functions of the point alone (floats rounded to 1e-6),
so the same sweep gives the same table bit for bit with any number of
workers.  What differs from run to run (stage times, wall time, attempts,
worker) goes into `DIR/timings.csv` beside it, keyed by point.
"""

from __future__ import annotations

import csv
import io
import json
import math
import os
import re
from pathlib import Path

from acdc_drake.core.outputs import write_atomically

MANIFEST = "manifest.jsonl"
# Column -> (file, key path) of the point's outputs.  metrics.json judges the
# footage against the shots from the scene's labels; summary.json holds the
# plan and the flight.
METRICS = {
    # Share of the footage in which each shot's subject is in view (the
    # prompt's alignment with what was filmed), mean over shots.
    "subject_screen_time": ("metrics", "subject_screen_time"),
    "order_ok": ("metrics", "order_ok"),
    "excluded_time_s": ("metrics", "excluded_time_s"),
    "blocked_view_time_s": ("metrics", "blocked_view_time_s"),
    "min_clearance_m": ("summary", "flight.min_clearance_m"),
    "collisions": ("summary", "flight.collisions"),
    "plan_violation_ratio": ("summary", "plan.violation_ratio"),
    "plan_duration_s": ("summary", "plan.duration_s"),
    "tracking_rmse_m": ("summary", "flight.rmse_m"),
    "tracking_max_err_m": ("summary", "flight.max_err_m"),
    "fallback_engaged": ("summary", "flight.fallback_engaged"),
    "waypoints": ("summary", "refined_waypoints"),
    "dropped_waypoints": ("summary", "dropped_waypoints"),
}
# The metrics summary.png shows by axis.
MAIN_METRICS = ("subject_screen_time", "min_clearance_m", "tracking_rmse_m", "plan_violation_ratio")
# Temporary folder names (outputs.temporary_name) that an error message may
# quote: they differ run to run, the point's own folder does not.
_TMP_NAME = re.compile(r"\.tmp_(?:old_)?([A-Za-z0-9]+)_\d+_[0-9a-f]{8}")


def clean(value):
    """A table cell: floats rounded to 1e-6, non-finite as None, lists and
    mappings as JSON text."""
    if isinstance(value, bool) or value is None or isinstance(value, (int, str)):
        return value
    if isinstance(value, float):
        return round(value, 6) if math.isfinite(value) else None
    return json.dumps(value, sort_keys=True, default=str)


def error_text(message: str) -> str:
    """An error message with the run's temporary folder names replaced by
    the point's folder name (stable from run to run)."""
    return _TMP_NAME.sub(lambda m: m.group(1), " ".join(str(message).split()))


def _get(data: dict, dotted: str):
    for part in dotted.split("."):
        if not isinstance(data, dict):
            return None
        data = data.get(part)
    return data


def metrics_of(point_dir: Path) -> dict:
    """The metric columns of a finished point, from its summary.json and
    metrics.json (a column the files lack is None)."""
    files = {}
    for name in ("summary", "metrics"):
        try:
            files[name] = json.loads((Path(point_dir) / f"{name}.json").read_text())
        except (OSError, ValueError):
            files[name] = {}
    out = {}
    for column, (name, dotted) in METRICS.items():
        value = _get(files[name], dotted)
        out[column] = len(value) if isinstance(value, list) else clean(value)
    return out


def make_row(point, status: str, error: str = "", metrics: dict | None = None) -> dict:
    metrics = metrics or {}
    row = {"point": point.id, **{k: clean(v) for k, v in point.axes.items()}, "status": status,
           "error": error_text(error) if error else ""}
    row.update({column: metrics.get(column) for column in METRICS})
    return row


# ---- manifest -----------------------------------------------------------------
def read_manifest(out_dir: Path) -> dict[str, dict]:
    """id -> the latest entry of each finished point; a line cut short by
    a crash is ignored."""
    path = Path(out_dir) / MANIFEST
    entries: dict[str, dict] = {}
    try:
        text = path.read_text()
    except OSError:
        return entries
    for line in text.splitlines():
        try:
            entry = json.loads(line)
            entries[str(entry["id"])] = entry
        except (ValueError, KeyError, TypeError):
            continue
    return entries


def finished(points, manifest: dict[str, dict]) -> set[str]:
    """Ids of the points the manifest holds for the same point (same key)."""
    return {p.id for p in points if manifest.get(p.id, {}).get("key") == p.key}


def append_manifest(out_dir: Path, entry: dict) -> None:
    """One line per finished point, synced: a crash right after loses nothing
    and at worst leaves half a line, which reading skips."""
    path = Path(out_dir) / MANIFEST
    line = json.dumps(entry, default=str) + "\n"
    with open(path, "a") as f:
        if f.tell() > 0:
            # A line cut short by a crash gets its own line ended first.
            with open(path, "rb") as r:
                r.seek(-1, os.SEEK_END)
                if r.read(1) != b"\n":
                    f.write("\n")
        f.write(line)
        f.flush()
        os.fsync(f.fileno())


# ---- tables -------------------------------------------------------------------
def columns_of(rows: list[dict]) -> list[str]:
    seen: list[str] = []
    for row in rows:
        seen += [k for k in row if k not in seen]
    return seen


def csv_text(rows: list[dict], columns: list[str]) -> str:
    buf = io.StringIO()
    writer = csv.writer(buf, lineterminator="\n")
    writer.writerow(columns)
    for row in rows:
        writer.writerow(["" if row.get(c) is None else repr(row[c]) if isinstance(row[c], float) else row[c]
                         for c in columns])
    return buf.getvalue()


def result_columns(axis_columns: list[str]) -> list[str]:
    """The results table's columns, in an order fixed by the sweep's axes
    (not by how a row was stored)."""
    return ["point", *axis_columns, "status", "error", *METRICS]


def write_tables(out_dir: Path, rows: list[dict], timings: list[dict], columns: list[str]) -> dict[str, Path]:
    """results.parquet, results.csv (`columns`, rows sorted by point) and
    timings.csv, each written whole under a temporary name."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    out_dir = Path(out_dir)
    rows = sorted(rows, key=lambda r: r["point"])
    table = pa.table({c: pa.array([r.get(c) for r in rows]) for c in columns})
    files = {"results_parquet": out_dir / "results.parquet", "results_csv": out_dir / "results.csv",
             "timings_csv": out_dir / "timings.csv"}
    write_atomically(files["results_parquet"], lambda tmp: pq.write_table(table, tmp), suffix=".parquet")
    write_atomically(files["results_csv"], lambda tmp: tmp.write_text(csv_text(rows, columns)))
    timings = sorted(timings, key=lambda t: t["point"])
    write_atomically(files["timings_csv"], lambda tmp: tmp.write_text(csv_text(timings, columns_of(timings))))
    return files


def write_summary_figure(out_dir: Path, rows: list[dict], axis_columns: list[str]) -> Path | None:
    """summary.png: each main metric (rows) against each axis (columns):
    every finished point as a dot, the mean per axis value as a bar."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from acdc_drake.core.figures import save_figure

    ok = [r for r in rows if r["status"] == "ok"]
    axes = list(axis_columns) or ["point"]
    metrics = [m for m in MAIN_METRICS if any(isinstance(r.get(m), (int, float)) for r in ok)]
    if not ok or not metrics:
        return None
    fig, grid = plt.subplots(len(metrics), len(axes), figsize=(3.6 * len(axes), 2.4 * len(metrics)), squeeze=False)
    for j, axis in enumerate(axes):
        labels = []
        for r in rows:
            label = str(r.get(axis))
            if label not in labels:
                labels.append(label)
        for i, metric in enumerate(metrics):
            ax = grid[i][j]
            for k, label in enumerate(labels):
                values = [r[metric] for r in ok if str(r.get(axis)) == label and isinstance(r.get(metric), (int, float))]
                if values:
                    ax.bar(k, sum(values) / len(values), color="#9ecae1")
                    ax.plot([k] * len(values), values, "o", color="#08519c", ms=3)
            ax.set_xticks(range(len(labels)))
            ax.set_xticklabels([t if len(t) <= 18 else t[:16] + "..." for t in labels], rotation=30, ha="right",
                               fontsize=7)
            if j == 0:
                ax.set_ylabel(metric.replace("_", " "), fontsize=8)
            if i == 0:
                ax.set_title(axis.replace("_", " "), fontsize=9)
    failed = len(rows) - len(ok)
    fig.suptitle(f"{len(ok)} points ok" + (f", {failed} failed (not shown)" if failed else ""), fontsize=10)
    path = Path(out_dir) / "summary.png"
    return write_atomically(path, lambda tmp: save_figure(fig, tmp, dpi=110), suffix=".png")
