"""Progress lines of long stages: whole lines at a bounded rate, also when
the stream is a file rather than a terminal."""

import io
import time

from acdc_drake.core.progress import CountedProgress, heartbeat


def test_counted_progress_prints_whole_lines_at_most_every_period():
    out = io.StringIO()
    p = CountedProgress("reconstruction", "rendering scan", 100, every_s=0.05, stream=out)
    for i in range(100):
        p.update(i + 1)
        time.sleep(0.002)
    p.close()
    lines = out.getvalue().splitlines()
    assert 2 <= len(lines) <= 10, lines  # about 0.2 s of work at one line per 0.05 s, not one per frame
    assert "\r" not in out.getvalue()
    assert lines[0].startswith("[reconstruction] rendering scan: ") and "/ 100 frames" in lines[0]
    assert lines[-1].startswith("[reconstruction] rendering scan: 100 / 100 frames (100 %)")


def test_counted_progress_is_silent_for_a_short_loop():
    out = io.StringIO()
    p = CountedProgress("x", "quick", 10, every_s=10.0, stream=out)
    for i in range(10):
        p.update(i + 1)
    p.close()
    assert out.getvalue() == ""


def test_heartbeat_reports_a_long_call_and_stops_with_it():
    out = io.StringIO()
    with heartbeat("reconstruction", "SfM", every_s=0.05, first_s=0.05, stream=out):
        time.sleep(0.28)
    n = len(out.getvalue().splitlines())
    time.sleep(0.15)
    assert 3 <= n <= 6 and len(out.getvalue().splitlines()) == n
    assert out.getvalue().splitlines()[0].startswith("[reconstruction] SfM: still running, 0 s")
