"""Where a bench result came from: commit, date, machine, load, command.

Every `analysis/bench_*.py` records this under the key `provenance` of the
JSON it writes, so that a figure can be traced to the code and the machine
state that produced it:

    from provenance import finish, start, require
    prov = start()                       # first thing in main()
    ...
    result["provenance"] = finish(prov)  # just before writing the JSON

`require(path, what)` makes a bench stop with exit code 2 and one line
naming the missing reference data, rather than report on fewer cases.
"""

from __future__ import annotations

import datetime as _dt
import os
import platform
import shlex
import subprocess
import sys
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]


def _git(*args: str) -> str | None:
    try:
        done = subprocess.run(["git", "-C", str(REPO), *args], capture_output=True, text=True, timeout=10)
    except (OSError, subprocess.SubprocessError):
        return None
    return done.stdout.strip() if done.returncode == 0 else None


def _load() -> list[float]:
    return [round(v, 2) for v in os.getloadavg()]


def start(argv: list[str] | None = None) -> dict:
    """The record at the start of a bench: git commit (and whether tracked
    files differ from it), UTC date, host, CPU count, load averages (1, 5,
    15 min) and the command line."""
    argv = sys.argv if argv is None else argv
    status = _git("status", "--porcelain", "--untracked-files=no")
    return {
        "git_commit": _git("rev-parse", "HEAD"),
        "git_tracked_files_modified": None if status is None else bool(status),
        "date_utc": _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds"),
        "host": platform.node(),
        "cpu_count": os.cpu_count(),
        "python": platform.python_version(),
        "command": shlex.join(["python", *argv]),
        "load_average_at_start": _load(),
        "_t0": time.time(),
    }


def finish(record: dict) -> dict:
    """`record` completed at the end of the bench: load averages then and
    the bench's wall time."""
    out = {k: v for k, v in record.items() if not k.startswith("_")}
    out["load_average_at_end"] = _load()
    out["wall_s"] = round(time.time() - record["_t0"], 1)
    return out


def require(path: Path, what: str) -> Path:
    """`path` if it exists, else exit 2 naming the missing reference data."""
    path = Path(path)
    if not path.exists():
        print(f"error: {what} not found at {path}; put it there (or pass its location) and run again",
              file=sys.stderr)
        raise SystemExit(2)
    return path
