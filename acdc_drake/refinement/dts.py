"""Dueling Thompson Sampling in a trust region (the paper's Algorithm 1),
with our local end game, extra starts and early stop.

Each iteration: sample M feasible candidates around the incumbent, draw one
joint posterior sample over [incumbent, candidates], take the challenger
with the largest a_m = f(x_m) - f(incumbent), ask `judge(incumbent,
challenger)` (render + oracle live behind it), add the comparison to the GP,
and keep the challenger if it won.  Exactly one comparison per iteration.

Our additions (all off in Algorithm 1):
* `starts`: the first iterations duel the incumbent against each extra
  start (the retrieval's other candidates) instead of a sampled challenger.
* `local` / `local_every` / `local_schedule`: some iterations draw their
  candidates near the incumbent at the adaptive step of `LocalStep`
  instead of over the whole trust region (`iteration_mode` says which).  A Thompson draw over the whole
  region prefers far candidates (their utility is the most uncertain), so
  near the top it rarely proposes the small step that would still improve;
  the local iterations do, while the global ones keep the wide search.
* `stop_after_unchanged`: stop once the incumbent has survived that many
  duels in a row; the trace records why the loop ended.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from acdc_drake.refinement.gp import PreferenceGP, single_threaded_blas
from acdc_drake.refinement.trust_region import LocalStep, TrustRegionSampler

STOP_ITERATIONS = "iterations"
STOP_UNCHANGED = "unchanged"
STOP_NOT_REFINED = "shot type not refined"  # refinement.unrefined_shot_types


@dataclass
class DuelRecord:
    incumbent: np.ndarray
    challenger: np.ndarray
    challenger_won: bool


@dataclass
class RefinementTrace:
    """What happened during one refinement."""

    incumbents: list[np.ndarray] = field(default_factory=list)  # after each iteration (index 0: initial)
    duels: list[DuelRecord] = field(default_factory=list)
    overhead_ms: list[float] = field(default_factory=list)  # GP update + acquisition per iteration (wall)
    # The same in process CPU time: on a shared machine it excludes
    # the time the process waits descheduled.
    overhead_cpu_ms: list[float] = field(default_factory=list)
    sampling_ms: list[float] = field(default_factory=list)  # candidate sampling per iteration
    fit_ms: list[float] = field(default_factory=list)  # evidence fits, when enabled
    # Each iteration's candidate set and the challenger's row in it, so a
    # benchmark can ask afterwards how good the choice was.
    candidates: list[np.ndarray] = field(default_factory=list)
    challenger_index: list[int] = field(default_factory=list)
    # Where each iteration's challenger came from: "start", "global", "local".
    modes: list[str] = field(default_factory=list)
    # Why the loop ended: "iterations" (the budget) or "unchanged" (the
    # incumbent survived `stop_after_unchanged` duels in a row).
    stop_reason: str = ""

    @property
    def final(self) -> np.ndarray:
        return self.incumbents[-1]


def choose_challenger(gp: PreferenceGP, incumbent: np.ndarray, candidates: np.ndarray, rng) -> int:
    """Index of the candidate maximising f(x_m) - f(incumbent) in one joint draw."""
    draw = gp.sample_joint(np.vstack([incumbent[None, :], candidates]), rng)
    return int(np.argmax(draw[1:] - draw[0]))


def dueling_thompson_refine(
    initial: np.ndarray,
    judge: Callable[[np.ndarray, np.ndarray], bool],
    gp: PreferenceGP,
    sampler: TrustRegionSampler,
    iterations: int,
    candidates: int,
    rng: np.random.Generator,
    fit_every: int = 0,
    fit_kwargs: dict | None = None,
    on_iteration: Callable[[int, RefinementTrace], None] | None = None,
    draw_rng: np.random.Generator | None = None,
    local: LocalStep | None = None,
    local_every: int = 0,
    local_schedule: str = "every",
    local_candidates: int = 0,
    starts: list[np.ndarray] | None = None,
    stop_after_unchanged: int = 0,
) -> RefinementTrace:
    """Refine `initial`; `judge(a, b)` returns True when b is preferred to a.
    `rng` samples candidates and, unless `draw_rng` is given, the Thompson
    draws (a separate stream lets benchmarks share draws across models).
    See the module docstring for `local`, `starts` and `stop_after_unchanged`
    (defaults: Algorithm 1)."""
    # The GP's matrices are a few hundred wide: multithreaded BLAS only adds
    # contention (10x slower on a shared 2-core machine).
    with single_threaded_blas():
        return _refine_loop(
            initial, judge, gp, sampler, iterations, candidates, rng, fit_every, fit_kwargs, on_iteration,
            rng if draw_rng is None else draw_rng, local if local_every > 0 else None, local_every,
            local_schedule, local_candidates or candidates, list(starts or []), stop_after_unchanged,
        )


def iteration_mode(it: int, n_starts: int, local_every: int, last: tuple[str, bool] | None = None,
                   schedule: str = "every") -> str:
    """"start" for the first `n_starts` iterations; then, with `local_every`
    0, always "global".  Schedule "every": "local" on every
    `local_every`-th iteration, "global" otherwise.  Schedule "lose_shift":
    keep the previous iteration's draw after a won duel and switch to the
    other after a lost one (`last` = (mode, won)), so a search that keeps
    winning with wide steps keeps taking them, and one whose wide draws
    stop winning near a top alternates them with local steps."""
    if it < n_starts:
        return "start"
    if local_every <= 0:
        return "global"
    if schedule == "lose_shift":
        if last is None or last[0] == "start":
            return "global"
        mode, won = last
        return mode if won else ("local" if mode == "global" else "global")
    k = it - n_starts
    return "local" if k % local_every == local_every - 1 else "global"


def _refine_loop(initial, judge, gp, sampler, iterations, candidates, rng, fit_every, fit_kwargs, on_iteration,
                 draw_rng, local, local_every, local_schedule, local_candidates, starts, stop_after_unchanged):
    incumbent = np.asarray(initial, dtype=float).copy()
    trace = RefinementTrace(incumbents=[incumbent.copy()], stop_reason=STOP_ITERATIONS)
    unchanged = 0
    last = None
    for it in range(iterations):
        mode = iteration_mode(it, len(starts), local_every if local is not None else 0, last, local_schedule)
        t0 = time.perf_counter()
        if mode == "start":
            cands = np.asarray(starts[it], dtype=float)[None, :]
        elif mode == "local":
            cands = local.sample(sampler, incumbent, local_candidates, rng)
        else:
            cands = sampler.sample(incumbent, candidates, rng)
        t1, c1 = time.perf_counter(), time.process_time()
        m = 0 if mode == "start" else choose_challenger(gp, incumbent, cands, draw_rng)
        challenger = cands[m]
        t2, c2 = time.perf_counter(), time.process_time()
        won = bool(judge(incumbent, challenger))
        if mode == "global":
            sampler.record_duel(won)
        elif mode == "local":
            local.record(won)
        t3, c3 = time.perf_counter(), time.process_time()
        if won:
            gp.add_comparison(challenger, incumbent)
        else:
            gp.add_comparison(incumbent, challenger)
        gp.update()
        t4, c4 = time.perf_counter(), time.process_time()
        trace.sampling_ms.append(1e3 * (t1 - t0))
        trace.overhead_ms.append(1e3 * ((t2 - t1) + (t4 - t3)))
        trace.overhead_cpu_ms.append(1e3 * ((c2 - c1) + (c4 - c3)))
        if fit_every and (it + 1) % fit_every == 0:
            tf = time.perf_counter()
            gp.fit_hyperparameters(**(fit_kwargs or {}))
            trace.fit_ms.append(1e3 * (time.perf_counter() - tf))
        trace.duels.append(DuelRecord(incumbent.copy(), challenger.copy(), won))
        trace.candidates.append(cands)
        trace.challenger_index.append(m)
        trace.modes.append(mode)
        if won:
            incumbent = challenger.copy()
        unchanged = 0 if won else unchanged + 1
        last = (mode, won)
        trace.incumbents.append(incumbent.copy())
        if on_iteration is not None:
            on_iteration(it, trace)
        if stop_after_unchanged and unchanged >= stop_after_unchanged and it + 1 < iterations:
            trace.stop_reason = STOP_UNCHANGED
            break
    return trace
