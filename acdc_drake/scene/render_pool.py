"""Render many independent views of a scene in several processes.

A view's pixels depend only on the scene, the intrinsics and its pose, so
the images are the same whichever process renders them; each process
builds its own renderer once (the VTK pipeline is not shared across
processes).  Used where a stage renders hundreds of views and nothing else
runs beside it, such as the exploration scan.
"""

from __future__ import annotations

import os
from typing import Callable, Sequence

from acdc_drake.core.processes import spawned_pool

_renderer = None
_write = None


def _start_worker(scene, intrinsics, write) -> None:
    import signal

    from acdc_drake.scene.renderer import SceneRenderer

    global _renderer, _write
    # Ctrl-C reaches the whole process group; the parent stops the pool.
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    _renderer, _write = SceneRenderer(scene, intrinsics), write


def _run(job) -> None:
    _write(_renderer, job)


def render_in_processes(scene, intrinsics, jobs: Sequence, write: Callable, processes: int,
                        on_done: Callable[[int], None] | None = None) -> None:
    """Call `write(renderer, job)` for every job, in `processes` spawned
    processes (or here, with one).  `write` is a module-level function
    that renders its job's views and saves them; `on_done(count)` follows
    progress.  A job that raises stops the rest and raises here."""
    processes = max(1, min(int(processes), len(jobs), os.cpu_count() or 1))
    if processes == 1:
        from acdc_drake.scene.renderer import SceneRenderer

        renderer = SceneRenderer(scene, intrinsics)
        for done, job in enumerate(jobs, start=1):
            write(renderer, job)
            if on_done:
                on_done(done)
        return
    with spawned_pool(processes, _start_worker, (scene, intrinsics, write)) as pool:
        # Small chunks keep the processes equally busy to the end.
        for done, _ in enumerate(pool.imap_unordered(_run, jobs, chunksize=8), start=1):
            if on_done:
                on_done(done)
