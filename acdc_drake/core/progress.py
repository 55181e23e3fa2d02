"""Progress lines for long stages, the same in a terminal and in a log file.

`CountedProgress` reports a loop of known length ("rendering scan: 410 / 1826
frames (22 %), 61 s, about 3.5 min left") at most every `every_s` seconds;
`heartbeat` reports a call that cannot count ("SfM: still running, 2.0 min")
from a background thread.  Both write whole lines (no carriage returns), so
a log file gets one line per report rather than per frame.
"""

from __future__ import annotations

import contextlib
import sys
import threading
import time

from acdc_drake.core.errors import raise_if_interrupted

# First report after this long, then every this long: a stage that ends
# sooner prints nothing extra.
DEFAULT_EVERY_S = 10.0
HEARTBEAT_EVERY_S = 30.0


def _duration(seconds: float) -> str:
    return f"{seconds:.0f} s" if seconds < 120 else f"{seconds / 60:.1f} min"


def _print(prefix: str, message: str, stream) -> None:
    print(f"[{prefix}] {message}", file=stream or sys.stderr, flush=True)


class CountedProgress:
    """`update(done)` after each item; a line at most every `every_s`
    seconds, and one at `close()` when any was printed."""

    def __init__(self, prefix: str, label: str, total: int, unit: str = "frames",
                 every_s: float = DEFAULT_EVERY_S, stream=None):
        self.prefix, self.label, self.total, self.unit = prefix, label, int(total), unit
        self.every_s, self.stream = every_s, stream
        self.t0 = time.monotonic()
        self.next_report = self.t0 + every_s
        self.done = 0
        self.reported = False

    def update(self, done: int) -> None:
        raise_if_interrupted()
        self.done = int(done)
        now = time.monotonic()
        if now >= self.next_report:
            self.next_report = now + self.every_s
            self._report(now)

    def _report(self, now: float) -> None:
        elapsed = now - self.t0
        share = self.done / self.total if self.total else 1.0
        left = f", about {_duration(elapsed * (1 - share) / share)} left" if 0 < share < 1 else ""
        _print(self.prefix, f"{self.label}: {self.done} / {self.total} {self.unit} ({100 * share:.0f} %), "
                            f"{_duration(elapsed)}{left}", self.stream)
        self.reported = True

    def close(self) -> None:
        if self.reported:
            self._report(time.monotonic())


@contextlib.contextmanager
def heartbeat(prefix: str, label: str, every_s: float = HEARTBEAT_EVERY_S, first_s: float = DEFAULT_EVERY_S,
              stream=None):
    """While the block runs: "[prefix] label: still running, T" after
    `first_s`, then every `every_s` seconds."""
    stop = threading.Event()
    t0 = time.monotonic()

    def beat():
        wait = first_s
        while not stop.wait(wait):
            _print(prefix, f"{label}: still running, {_duration(time.monotonic() - t0)}", stream)
            wait = every_s

    thread = threading.Thread(target=beat, name=f"heartbeat {label}", daemon=True)
    thread.start()
    try:
        yield
    finally:
        stop.set()
        thread.join()
    raise_if_interrupted()
