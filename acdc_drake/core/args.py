"""Command-line values checked before any work starts: a bad one is an
`AcdcInputError` naming the flag, never a traceback."""

from __future__ import annotations

import math

from acdc_drake.core.errors import AcdcInputError, quote


def parse_pose(text: str, flag: str = "--pose") -> tuple[float, float, float, float]:
    parts = text.split(",")
    try:
        values = [float(v) for v in parts]
    except ValueError:
        values = []
    if len(values) != 4 or not all(math.isfinite(v) for v in values):
        raise AcdcInputError(f"{flag}: expected four finite numbers x,y,z,yaw_deg such as 1.0,2.0,1.5,90; "
                             f"got {quote(text)}")
    if any(abs(v) > 1000 for v in values[:3]) or abs(values[3]) > 3600:
        raise AcdcInputError(f"{flag}: {quote(text)} is far outside any building (|x|, |y|, |z| <= 1000 m, "
                             "|yaw| <= 3600 deg)")
    return values[0], values[1], values[2], values[3]


def check_number(flag: str, value, lo=None, hi=None, lo_open=False, integer=False):
    """A command-line number, finite and inside [lo, hi] (strict where asked)."""
    if value is None:
        return value
    ok = math.isfinite(float(value))
    if ok and lo is not None:
        ok = value > lo if lo_open else value >= lo
    if ok and hi is not None:
        ok = value <= hi
    if not ok:
        bound = " and ".join(
            b for b in ((f"{'>' if lo_open else '>='} {lo:g}" if lo is not None else ""),
                        (f"<= {hi:g}" if hi is not None else "")) if b)
        raise AcdcInputError(f"{flag}: {quote(value)}; give a {'whole ' if integer else ''}number {bound}".rstrip())
    return value


def check_port(port) -> None:
    """A free TCP port in 1..65535 (Meshcat would otherwise serve elsewhere or fail late)."""
    import socket

    if port is None:
        return
    check_number("--port", port, 1, 65535, integer=True)
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as sock:
        try:
            sock.bind(("127.0.0.1", port))
        except OSError:
            raise AcdcInputError(f"--port: {port} is in use (or not allowed); choose another or leave it out") from None
