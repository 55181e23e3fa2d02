"""`--threads N` read before numpy or torch load: BLAS and OpenMP take their
thread counts from the environment once, at import.  The refinement benches'
GP matrices are small, so one thread is the default and more only contend on
a shared machine."""

from __future__ import annotations

import argparse
import os


def pin_threads_from_argv(default: int = 1) -> int:
    pre = argparse.ArgumentParser(add_help=False)
    pre.add_argument("--threads", type=int, default=default)
    n = pre.parse_known_args()[0].threads
    for var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
        os.environ[var] = str(n)
    return n
