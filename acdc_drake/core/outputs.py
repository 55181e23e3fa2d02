"""Outputs written as a unit.

A run writes into a temporary folder beside its output folder and renames it
into place only when every file is written, so a failure or an interrupt
leaves the previous complete run untouched and no half-written files.  A
lock file beside the folder refuses a second run into the same folder while
one is going.  Cache entries are written the same way: under a temporary
name renamed into place (`write_atomically`), one process per key under a
file lock while the others wait and read (`computed_once`).
`sweep_stale_cache_entries` removes the temporary cache entries of writers
that no longer run (SIGKILL, power loss).
"""

from __future__ import annotations

import fcntl
import os
import shutil
import uuid
from contextlib import contextmanager
from pathlib import Path

from acdc_drake.core.errors import AcdcInputError, quote, raise_if_interrupted

# Marks a folder written by `run_folder`; only such a folder (or an empty
# one) is ever replaced, never a folder of someone's own files.
RUN_MARKER = ".acdc_run"
# Files by which a folder of an earlier acdc run (before the marker) is known.
EARLIER_RUN_FILES = ("summary.json", "map_topdown.png")
# What other commands write under output_dir (acdc refine, acdc fly, acdc
# show): kept when a run replaces the folder.
OTHER_COMMAND_OUTPUTS = ("refinement", "flight", "*_scene.html")


def _other_command_outputs(folder: Path) -> list[Path]:
    return sorted({p for pattern in OTHER_COMMAND_OUTPUTS for p in folder.glob(pattern)})
TMP_PREFIX = ".tmp_"


def check_output_dir(path: Path, what: str, replacing: bool = False) -> None:
    """Refuse, before any work, an output folder that cannot be written or,
    with `replacing` (acdc run replaces it as a whole), must not be replaced."""
    text = str(path)
    if not text.strip():
        raise AcdcInputError(f"{what}: is empty; name a folder")
    resolved = path.expanduser().resolve()
    if resolved == Path(resolved.anchor) or resolved == Path.home().resolve() or resolved == Path.cwd().resolve() \
            or Path.cwd().resolve().is_relative_to(resolved):
        raise AcdcInputError(f"{what}: {quote(text)} is the current folder, one above it, your home or the root; "
                             "name a folder of its own, e.g. outputs/default")
    if resolved.exists() and not resolved.is_dir():
        raise AcdcInputError(f"{what}: {quote(text)} exists and is not a folder; choose another path")
    _check_parent_writable(resolved, what, text)
    if replacing and resolved.is_dir() and not is_run_folder(resolved):
        raise AcdcInputError(
            f"{what}: {quote(text)} already holds files that an acdc run did not write; a run replaces its "
            "output folder as a whole, so choose an empty or new folder"
        )


def is_run_folder(path: Path) -> bool:
    """An empty folder, one an acdc run wrote, or one holding only what
    other acdc commands write there."""
    path = Path(path)
    if not path.is_dir():
        return False
    if any((path / n).exists() for n in (RUN_MARKER,) + EARLIER_RUN_FILES):
        return True
    others = set(_other_command_outputs(path))
    return all(p in others for p in path.iterdir())


def _check_parent_writable(resolved: Path, what: str, text: str) -> None:
    parent = resolved.parent
    while not parent.exists():
        parent = parent.parent
    if not parent.is_dir():
        raise AcdcInputError(f"{what}: {quote(text)} lies under {parent}, which is a file, not a folder")
    if not os.access(parent, os.W_OK | os.X_OK):
        raise AcdcInputError(f"{what}: cannot write under {parent} (permission denied); choose another path")


def check_output_file(path: Path, what: str, suffixes: tuple[str, ...] | None = None) -> None:
    """Refuse, before any work, an output file path that cannot be written."""
    text = str(path)
    if not text.strip():
        raise AcdcInputError(f"{what}: is empty; name a file")
    if suffixes and path.suffix.lower() not in suffixes:
        raise AcdcInputError(f"{what}: {quote(text)} must end in {' or '.join(suffixes)}")
    resolved = path.expanduser().resolve()
    if resolved.is_dir():
        raise AcdcInputError(f"{what}: {quote(text)} is a folder; name a file")
    _check_parent_writable(resolved, what, text)


def check_output_folder(path: Path, what: str) -> None:
    """A folder that a command adds files to (it may hold other files)."""
    text = str(path)
    if not text.strip():
        raise AcdcInputError(f"{what}: is empty; name a folder")
    resolved = path.expanduser().resolve()
    if resolved.exists() and not resolved.is_dir():
        raise AcdcInputError(f"{what}: {quote(text)} exists and is not a folder; choose another path")
    _check_parent_writable(resolved, what, text)


def _lock_path(final: Path) -> Path:
    return final.parent / f".{final.name}.lock"


def temporary_name(final: Path, suffix: str = "") -> Path:
    """A fresh temporary name beside `final` (`.tmp_<name>_<pid>_<hex>`,
    then `suffix` for writers that choose the format by extension).  The
    random part keeps two hosts with one pid apart on a shared cache; the
    pid lets `sweep_stale_cache_entries` judge an entry with no lock."""
    final = Path(final)
    return final.parent / f"{TMP_PREFIX}{final.name}_{os.getpid()}_{uuid.uuid4().hex[:8]}{suffix}"


def write_atomically(final: Path, write, suffix: str = "") -> Path:
    """`write(tmp)` fills a temporary file that is then renamed to `final`:
    a reader sees the whole file or none.  For cheap entries that any
    writer makes alike; `computed_once` for those worth one writer."""
    final = Path(final)
    final.parent.mkdir(parents=True, exist_ok=True)
    tmp = temporary_name(final, suffix)
    try:
        write(tmp)
        os.replace(tmp, final)
    finally:
        if tmp.is_dir():
            shutil.rmtree(tmp, ignore_errors=True)
        else:
            tmp.unlink(missing_ok=True)
    return final


def computed_once(final: Path, write, ready=None, suffix: str = "") -> Path:
    """The cache entry `final`, written by `write(tmp)` (a temporary file
    renamed into place) unless `ready(final)` (default: it exists).  One
    process computes a key at a time, under its `entry_lock`; the others
    wait, then find it ready and read it.  A writer killed halfway leaves
    only its temporary name, which the next sweep removes."""
    final = Path(final)
    ready = ready or (lambda p: p.exists())
    if ready(final):
        return final
    with entry_lock(final):
        if not ready(final):
            write_atomically(final, write, suffix)
    return final


def loaded_or_computed(entry: Path, load, compute):
    """`load()` of a cache entry (None when it is absent or unreadable),
    else `compute()`, which computes the value and writes the entry (under
    a temporary name, renamed) and returns the value.  One process computes
    a key at a time, under its `entry_lock`; the others wait and load it."""
    value = load()
    if value is not None:
        return value
    with entry_lock(entry):
        value = load()
        return value if value is not None else compute()


@contextmanager
def entry_lock(entry: Path):
    """Holds an exclusive lock on a cache entry's name while it is computed,
    so that of two processes wanting one entry, one computes and the other
    waits and then reads it.  The lock goes with the process (flock), so a
    killed writer blocks nobody."""
    entry = Path(entry)
    entry.parent.mkdir(parents=True, exist_ok=True)
    fd = os.open(_lock_path(entry), os.O_RDWR | os.O_CREAT, 0o644)
    try:
        fcntl.flock(fd, fcntl.LOCK_EX)
        yield
    finally:
        os.close(fd)


@contextmanager
def run_folder(final: Path):
    """Yields a fresh temporary folder beside `final`.  On success it
    replaces `final` (the previous run's folder is removed only then); on
    any exception or interrupt it is deleted and `final` is untouched.  A
    second process asking for the same `final` while one holds it gets an
    AcdcInputError."""
    final = Path(final).expanduser().absolute()
    lock_file = _lock_path(final)
    try:
        final.parent.mkdir(parents=True, exist_ok=True)
        fd = os.open(lock_file, os.O_RDWR | os.O_CREAT, 0o644)
    except OSError as e:
        raise AcdcInputError(f"output_dir: cannot write beside {final} ({e.strerror}); choose another folder") from None
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except BlockingIOError:
        os.close(fd)
        raise AcdcInputError(
            f"output_dir: another acdc run is writing {final} right now; wait for it or choose another output_dir"
        ) from None
    tmp = final.parent / f"{TMP_PREFIX}{final.name}_{os.getpid()}_{uuid.uuid4().hex[:8]}"
    try:
        check_output_dir(final, "output_dir", replacing=True)
        _remove_stale_siblings(final)
        tmp.mkdir()
        (tmp / RUN_MARKER).write_text(f"written by acdc, pid {os.getpid()}\n")
        yield tmp
        raise_if_interrupted()  # a swallowed interrupt must not publish the run
        old = None
        if final.exists():
            if not is_run_folder(final):
                raise AcdcInputError(f"output_dir: {final} now holds files no acdc run wrote; not replacing it")
            for p in _other_command_outputs(final):
                if not (tmp / p.name).exists():
                    os.replace(p, tmp / p.name)  # what acdc refine / fly / show wrote stays
            old = final.parent / f"{TMP_PREFIX}old_{final.name}_{os.getpid()}_{uuid.uuid4().hex[:8]}"
            os.replace(final, old)
        os.replace(tmp, final)
        if old is not None:
            shutil.rmtree(old, ignore_errors=True)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    finally:
        os.close(fd)


def _remove_stale_siblings(final: Path) -> None:
    """Temporary folders of earlier runs into `final` whose process is gone."""
    for p in final.parent.glob(f"{TMP_PREFIX}*{final.name}_*"):
        if p.is_dir() and _owner_is_gone(p):
            shutil.rmtree(p, ignore_errors=True)


@contextmanager
def staged_files(out_dir: Path):
    """For commands that add files to a shared folder: yields a temporary
    folder beside `out_dir`; on success its files are moved into `out_dir`
    (replacing same-named ones), on failure it is deleted."""
    out_dir = Path(out_dir).expanduser().absolute()
    out_dir.parent.mkdir(parents=True, exist_ok=True)
    tmp = out_dir.parent / f"{TMP_PREFIX}{out_dir.name}_{os.getpid()}_{uuid.uuid4().hex[:8]}"
    tmp.mkdir()
    try:
        yield tmp
        out_dir.mkdir(parents=True, exist_ok=True)
        for p in sorted(tmp.iterdir()):
            os.replace(p, out_dir / p.name)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


def final_path(path: Path, staged: Path, final: Path) -> Path:
    """Where a file written under `staged` lives once moved to `final`."""
    try:
        return Path(final) / Path(path).relative_to(staged)
    except ValueError:
        return Path(path)


# ---- stale temporary cache entries ------------------------------------------
def _pid_of(entry: Path) -> int | None:
    """The owner pid written in a temporary entry's name
    (`.tmp_<name>_<pid>_<hex>[.ext]`), or None for a name without one."""
    parts = entry.name.rsplit("_", 2)
    if len(parts) == 3 and parts[1].isdigit() and len(parts[1]) <= 7 and len(parts[2].split(".")[0]) == 8:
        return int(parts[1])
    return None


def _process_start_time(pid: int) -> float | None:
    """Wall-clock start time of process `pid`, None if it does not run."""
    try:
        stat = Path(f"/proc/{pid}/stat").read_text()
        boot = next(float(line.split()[1]) for line in Path("/proc/stat").read_text().splitlines()
                    if line.startswith("btime"))
    except (OSError, StopIteration, ValueError):
        try:
            os.kill(pid, 0)
        except ProcessLookupError:
            return None
        except PermissionError:
            return 0.0
        return 0.0
    ticks = float(stat.rsplit(")", 1)[1].split()[19])
    return boot + ticks / os.sysconf("SC_CLK_TCK")


def _key_lock_is_free(entry: Path) -> bool | None:
    """For a temporary entry of a key that is written under `entry_lock`:
    True when no process holds that lock (so no writer owns the entry,
    whichever host it ran on), False when one does; None when the key has
    no lock file (judge by the owner pid)."""
    name = entry.name[len(TMP_PREFIX):].rsplit("_", 2)[0]
    lock = entry.parent / f".{name}.lock"
    try:
        fd = os.open(lock, os.O_RDWR)
    except OSError:
        return None
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        return True
    except BlockingIOError:
        return False
    finally:
        os.close(fd)


def _owner_is_gone(entry: Path) -> bool:
    """True when the entry's owner process no longer runs, or the pid now
    belongs to a process started after the entry was made (pid reuse)."""
    pid = _pid_of(entry)
    if pid is None:
        return False  # not ours to judge (another naming scheme)
    if pid == os.getpid():
        return False
    started = _process_start_time(pid)
    if started is None:
        return True
    try:
        made = entry.stat().st_mtime
    except OSError:
        return False
    return started > made + 1.0


def sweep_stale_cache_entries(root: Path, depth: int = 3) -> list[Path]:
    """Remove `.tmp_*` entries at most `depth` levels under `root` whose
    owner process is gone; returns what was removed."""
    removed = []
    root = Path(root)
    for level in range(1, depth + 1):
        for p in root.glob("/".join(["*"] * (level - 1) + [f"{TMP_PREFIX}*"])):
            if any(part.startswith(TMP_PREFIX) for part in p.relative_to(root).parts[:-1]):
                continue  # inside another temporary entry
            free = _key_lock_is_free(p) if _pid_of(p) is not None else None
            if free if free is not None else _owner_is_gone(p):
                if p.is_dir():
                    shutil.rmtree(p, ignore_errors=True)
                else:
                    p.unlink(missing_ok=True)
                removed.append(p)
    return removed
