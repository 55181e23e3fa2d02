"""Running a sweep on Ray.

`run_point` runs in a Ray worker: it builds the point's diagram from its
`Scenario` (pydrake diagrams do not pickle; the scenario, plain
dataclasses, does) through `pipeline.run`, which writes DIR/points/<id>
whole or not at all, and returns the point's row.  A point that fails by
itself (bad input, solver failure, a bug) comes back as a row with its
error; a worker that dies (SIGKILL, a lost node) has its task run again by
Ray, up to `max_retries` times.

`run_sweep` drives it: skips the points the manifest already holds, keeps
at most `workers` points in flight, appends each finished point to the
manifest, prints progress, and writes the tables once every point is done.
"""

from __future__ import annotations

import os
import socket
import sys
import time
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path

from acdc_drake.core.errors import AcdcInputError, AcdcSolverError
from acdc_drake.sweep import results

# Where each attempt of a point leaves a note (host and pid): the attempt
# count in timings.csv, and what a test or a bench kills to see a retry.
ATTEMPTS = "attempts"
LOGS = "logs"


@dataclass
class SweepOptions:
    out_dir: Path
    # None: a Ray instance on this machine (ray.init()); "auto" or
    # "ray://host:10001": an existing cluster.
    address: str | None = None
    # Points in flight at once (and the local instance's CPUs); None: this
    # machine's cores, or the cluster's CPUs.
    workers: int | None = None
    # The content-hash cache every worker reads and writes (a shared
    # filesystem on a cluster); None: ACDC_CACHE_DIR or the repository's .cache.
    cache_dir: Path | None = None
    max_retries: int = 2
    progress_every_s: float = 30.0


@dataclass
class SweepOutcome:
    points: int
    skipped: int  # finished before this invocation (manifest)
    ran: int
    failed: int  # rows whose status is not "ok", all points
    files: dict = field(default_factory=dict)
    wall_s: float = 0.0


def _log(message: str) -> None:
    print(f"[sweep] {message}", file=sys.stderr, flush=True)


@contextmanager
def _output_to(path: Path):
    """The process's stdout and stderr (file descriptors, so child
    processes too) into `path` for the duration."""
    sys.stdout.flush()
    sys.stderr.flush()
    path.parent.mkdir(parents=True, exist_ok=True)
    saved = os.dup(1), os.dup(2)
    with open(path, "a") as log:
        os.dup2(log.fileno(), 1)
        os.dup2(log.fileno(), 2)
        try:
            yield
        finally:
            sys.stdout.flush()
            sys.stderr.flush()
            os.dup2(saved[0], 1)
            os.dup2(saved[1], 2)
            os.close(saved[0])
            os.close(saved[1])


def _note_attempt(out_dir: Path, point_id: str) -> int:
    folder = out_dir / ATTEMPTS
    folder.mkdir(parents=True, exist_ok=True)
    n = len(list(folder.glob(f"{point_id}.*"))) + 1
    (folder / f"{point_id}.{n}").write_text(f"{socket.gethostname()} {os.getpid()}\n")
    return n


def run_point(point, out_dir: str, cache_dir: str | None = None) -> dict:
    """Run one point (in a Ray worker); its manifest entry: id, key, row,
    timing."""
    if cache_dir:
        os.environ["ACDC_CACHE_DIR"] = str(cache_dir)
    os.environ.setdefault("HF_HUB_OFFLINE", "1")
    from acdc_drake.core.outputs import sweep_stale_cache_entries
    from acdc_drake.core.paths import cache_dir as current_cache_dir
    from acdc_drake.pipeline import run

    out_dir = Path(out_dir)
    attempt = _note_attempt(out_dir, point.id)
    # Whatever a killed attempt left half-written (its lock is free now).
    sweep_stale_cache_entries(current_cache_dir())
    t0 = time.time()
    status, error, metrics, stages = "ok", "", {}, {}
    with _output_to(out_dir / LOGS / f"{point.id}.log"):
        print(f"[sweep] {point.id} attempt {attempt} on {socket.gethostname()} pid {os.getpid()}", flush=True)
        try:
            outputs = run(point.scenario, serve_meshcat=False)
            stages = dict(outputs.timings_s)
            metrics = results.metrics_of(outputs.output_dir)
        except AcdcSolverError as e:
            status, error = "solver_failure", str(e)
        except AcdcInputError as e:
            status, error = "input_error", str(e)
        except Exception as e:  # noqa: BLE001 - a bug in one point must not end the sweep
            status, error = "error", f"{type(e).__name__}: {e}"
        print(f"[sweep] {point.id}: {status} {error}", flush=True)
    timing = {"point": point.id, "attempt": attempt, "host": socket.gethostname(), "pid": os.getpid(),
              "wall_s": round(time.time() - t0, 1), **{f"{k}_s": round(v, 1) for k, v in stages.items()}}
    return {"id": point.id, "key": point.key, "row": results.make_row(point, status, error, metrics),
            "timing": timing}


def _duration(seconds: float) -> str:
    return f"{seconds:.0f} s" if seconds < 120 else f"{seconds / 60:.1f} min"


class _Progress:
    def __init__(self, total: int, skipped: int, failed: int, workers: int):
        self.total, self.done, self.failed, self.workers = total, skipped, failed, workers
        self.t0, self.ran = time.time(), 0

    def line(self, running: int) -> str:
        left = self.total - self.done
        text = f"{self.done}/{self.total} done, {running} running, {self.failed} failed"
        if self.ran and left:
            per_point = (time.time() - self.t0) / self.ran  # wall per point at this parallelism
            text += f", about {_duration(per_point * left)} left"
        return text


def _ray_init(options: SweepOptions, env: dict):
    import ray

    runtime_env = {"env_vars": env} if env else None
    if options.address:
        try:
            ray.init(address=options.address, runtime_env=runtime_env, log_to_driver=False)
        except (ConnectionError, ValueError, RuntimeError) as e:
            raise AcdcInputError(f"--address {options.address}: cannot connect to a Ray cluster ({e}); "
                                 "start one with 'ray start --head' or check the address") from None
    else:
        ray.init(num_cpus=options.workers or os.cpu_count(), runtime_env=runtime_env, include_dashboard=False,
                 log_to_driver=False)
    return ray


@contextmanager
def _sweep_lock(out_dir: Path):
    import fcntl

    fd = os.open(out_dir / ".sweep.lock", os.O_RDWR | os.O_CREAT, 0o644)
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except BlockingIOError:
        os.close(fd)
        raise AcdcInputError(f"--out: another acdc sweep is writing {out_dir} right now; wait for it or choose "
                             "another folder") from None
    try:
        yield
    finally:
        os.close(fd)


def run_sweep(points: list, options: SweepOptions, point_runner=run_point) -> SweepOutcome:
    """Run every point not yet in the manifest; write the tables when all
    are done.  An interrupt (Ctrl-C) leaves the manifest of the points that
    finished, so the same command goes on from there."""
    from acdc_drake.core.outputs import sweep_stale_cache_entries

    t_start = time.time()
    out_dir = Path(options.out_dir).expanduser().absolute()
    (out_dir / "points").mkdir(parents=True, exist_ok=True)
    cache = str(Path(options.cache_dir).expanduser().absolute()) if options.cache_dir else None
    with _sweep_lock(out_dir):
        # Point folders half-written by a killed or interrupted earlier sweep.
        sweep_stale_cache_entries(out_dir / "points", depth=1)
        manifest = results.read_manifest(out_dir)
        done = results.finished(points, manifest)
        todo = [p for p in points if p.id not in done]
        failed = sum(manifest[i]["row"]["status"] != "ok" for i in done)
        _log(f"{len(points)} points, {len(done)} already finished (manifest), {len(todo)} to run"
             + (f"; cache {cache}" if cache else ""))
        fresh: dict[str, dict] = {}
        if todo:
            fresh = _run_on_ray(todo, options, out_dir, cache, point_runner,
                                _Progress(len(points), len(done), failed, options.workers or 0))
        entries = {**{i: manifest[i] for i in done}, **fresh}
        rows = [entries[p.id]["row"] for p in points]
        axes = list(points[0].axes) if points else []
        files = results.write_tables(out_dir, rows, [entries[p.id]["timing"] for p in points],
                                     results.result_columns(axes))
        figure = results.write_summary_figure(out_dir, rows, axes)
        if figure is not None:
            files["summary_png"] = figure
    failed = sum(r["status"] != "ok" for r in rows)
    return SweepOutcome(len(points), len(done), len(todo), failed, files, time.time() - t_start)


def _run_on_ray(todo: list, options: SweepOptions, out_dir: Path, cache: str | None, point_runner,
                progress: _Progress) -> dict[str, dict]:
    env = {"ACDC_CACHE_DIR": cache} if cache else {}
    ray = _ray_init(options, env)
    try:
        workers = options.workers or max(1, int(ray.cluster_resources().get("CPU", 1)))
        progress.workers = workers
        task = ray.remote(point_runner).options(num_cpus=1, max_retries=options.max_retries, retry_exceptions=False)
        queue, in_flight, fresh = list(todo), {}, {}
        last_line = 0.0
        try:
            while queue or in_flight:
                while queue and len(in_flight) < workers:
                    point = queue.pop(0)
                    in_flight[task.remote(point, str(out_dir), cache)] = point
                ready, _ = ray.wait(list(in_flight), num_returns=1, timeout=options.progress_every_s)
                for ref in ready:
                    point = in_flight.pop(ref)
                    entry = _entry(ray, ref, point)
                    results.append_manifest(out_dir, entry)
                    fresh[point.id] = entry
                    progress.done += 1
                    progress.ran += 1
                    status = entry["row"]["status"]
                    if status != "ok":
                        progress.failed += 1
                    _log(f"{point.id} {status}" + (f": {entry['row']['error']}" if entry["row"]["error"] else "")
                         + f" ({entry['timing'].get('wall_s', 0):.0f} s); {progress.line(len(in_flight))}")
                    last_line = time.time()
                if not ready or time.time() - last_line >= options.progress_every_s:
                    _log(progress.line(len(in_flight)))
                    last_line = time.time()
        except BaseException:
            for ref in in_flight:
                ray.cancel(ref, force=True)
            raise
        return fresh
    finally:
        ray.shutdown()


def _entry(ray, ref, point) -> dict:
    """The point's manifest entry, or a row saying its worker was lost more
    times than max_retries allows."""
    try:
        return ray.get(ref)
    except ray.exceptions.RayError as e:
        # The row says what happened in words that do not change from run to
        # run; Ray's own message (node and worker ids) goes to the log.
        _log(f"{point.id}: {type(e).__name__}: {' '.join(str(e).split())[:500]}")
        return {"id": point.id, "key": point.key,
                "row": results.make_row(point, "worker_lost", f"{type(e).__name__}: the point's worker died "
                                        "more often than max_retries allows (out of memory, killed, node lost)"),
                "timing": {"point": point.id}}
