"""User-facing errors, and keeping secrets out of what a run prints.

Anything a user can fix (a bad scenario file, an unknown scene, a pose inside
an obstacle) is raised as an `AcdcInputError`: the command line turns it into
one line on stderr and exit code 2, never a traceback.  A solver or planner
that cannot meet its constraints raises `AcdcSolverError` (exit code 3).
SIGINT and SIGTERM surface as `AcdcInterrupted` so that every `finally`
cleans up (exit code 130).  Internal bugs stay ordinary exceptions (exit 1).
"""

from __future__ import annotations

import re
import signal

# Longest piece of a user's input an error message quotes.
MAX_QUOTED_CHARS = 200


class AcdcInputError(Exception):
    """An input the user can change is invalid; the message says which and how."""

    exit_code = 2


class AcdcSolverError(AcdcInputError):
    """A solver failed on a valid-looking input; the message says what to relax."""

    exit_code = 3


class AcdcInterrupted(KeyboardInterrupt):
    """SIGINT or SIGTERM arrived; raised so that cleanup code runs."""

    exit_code = 130

    def __init__(self, signal_name: str = "SIGINT"):
        super().__init__(signal_name)
        self.signal_name = signal_name


# The signals received so far, oldest first.  Kept because an exception
# raised by a signal handler can be swallowed on its way up (a `__del__`, a
# weakref or C callback prints "Exception ignored" and goes on), and the run
# must still stop: `raise_if_interrupted` raises it again at the next check.
_signals_received: list[str] = []


def _raise_interrupt(signum, frame):
    name = signal.Signals(signum).name
    _signals_received.append(name)
    raise AcdcInterrupted(name)


def install_interrupt_handlers() -> None:
    """SIGINT and SIGTERM raise `AcdcInterrupted`, so that `finally` blocks
    remove temporary outputs and cache entries; SIGTERM unwinds like Ctrl-C."""
    signal.signal(signal.SIGTERM, _raise_interrupt)
    signal.signal(signal.SIGINT, _raise_interrupt)


def interrupt_received() -> str | None:
    """The name of the first signal received, or None."""
    return _signals_received[0] if _signals_received else None


def raise_if_interrupted() -> None:
    """Raise `AcdcInterrupted` if a signal arrived: called by progress
    reports and between stages, which long work reaches often."""
    if _signals_received:
        raise AcdcInterrupted(_signals_received[0])


def quote(value, limit: int = MAX_QUOTED_CHARS) -> str:
    """repr(value), keys written inline redacted, cut to `limit` characters
    with a note of the full length."""
    text = redact(repr(value), inline=True)
    if len(text) <= limit:
        return text
    return f"{text[:limit]}... ({len(text)} characters)"


# ---- secrets -------------------------------------------------------------------
_SECRETS: set[str] = set()
# A key written inline (YAML, JSON, a header) whose value we were never told.
_INLINE_KEY = re.compile(
    r"""(?ix)
    ((?:api[_-]?key|token|secret|password)["']?\s{0,8}[:=]\s{0,8}["']?)   # name and separator
    ([^\s"',}\]]+)                                                         # the value
    """
)
_BEARER = re.compile(r"(?i)(bearer\s+)([^\s\"',}]+)")
REDACTED = "<redacted>"


def register_secret(value) -> None:
    """Remember a key's value so `redact` removes it from any text."""
    if isinstance(value, str) and len(value.strip()) >= 4:
        _SECRETS.add(value.strip())


def redact(text: str, inline: bool = False) -> str:
    """`text` without any registered secret or `Bearer value`; with
    `inline` (a user's own text) also without the value of any
    `...api_key: value`."""
    for secret in sorted(_SECRETS, key=len, reverse=True):
        text = text.replace(secret, REDACTED)
    if inline:
        text = _INLINE_KEY.sub(lambda m: m.group(1) + REDACTED, text)
    return _BEARER.sub(lambda m: m.group(1) + REDACTED, text)


def is_secret_field(name: str) -> bool:
    """Config fields whose values are keys (never written anywhere)."""
    lowered = name.lower()
    return any(w in lowered for w in ("api_key", "apikey", "token", "secret", "password"))
