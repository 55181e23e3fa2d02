"""Worker processes for work a stage spreads over the cores."""

from __future__ import annotations

import contextlib
import multiprocessing


@contextlib.contextmanager
def spawned_pool(processes: int, initializer=None, initargs=()):
    """A `multiprocessing` pool of freshly spawned processes (no state of
    this one, such as a renderer or a solver, is forked into them).  When
    the block ends, the workers finish and exit by themselves; only an error
    or an interrupt terminates them (a terminated worker prints the stack
    trace of glog's signal handler, which pydrake and pycolmap install)."""
    pool = multiprocessing.get_context("spawn").Pool(processes, initializer=initializer, initargs=initargs)
    try:
        yield pool
    except BaseException:
        pool.terminate()
        raise
    finally:
        pool.close()
        pool.join()
