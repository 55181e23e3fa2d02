"""A signal whose exception is swallowed on its way up still stops the run."""

import signal

import pytest

from acdc_drake.core import errors
from acdc_drake.core.errors import AcdcInterrupted
from acdc_drake.core.progress import CountedProgress, heartbeat


@pytest.fixture
def no_signals_yet(monkeypatch):
    monkeypatch.setattr(errors, "_signals_received", [])


def _swallowed_signal(signum):
    # What a `__del__`, a weakref callback or an import that turns the
    # interrupt into ImportError does to the handler's exception.
    try:
        errors._raise_interrupt(signum, None)
    except BaseException:
        pass


def test_the_next_progress_report_raises_a_swallowed_interrupt(no_signals_yet):
    counter = CountedProgress("test", "work", 10, stream=None)
    counter.update(1)
    _swallowed_signal(signal.SIGINT)
    with pytest.raises(AcdcInterrupted) as info:
        counter.update(2)
    assert info.value.signal_name == "SIGINT"
    assert errors.interrupt_received() == "SIGINT"


def test_a_heartbeat_block_ends_by_raising_a_swallowed_interrupt(no_signals_yet):
    with pytest.raises(AcdcInterrupted) as info:
        with heartbeat("test", "work", first_s=60):
            _swallowed_signal(signal.SIGTERM)
    assert info.value.signal_name == "SIGTERM"


def test_nothing_is_raised_without_a_signal(no_signals_yet):
    errors.raise_if_interrupted()
    CountedProgress("test", "work", 3).update(1)
    assert errors.interrupt_received() is None
