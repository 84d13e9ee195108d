"""SIGINT and SIGTERM during a run: stop the drives first, then write everything that was recorded.

While the loop runs, either signal raises `RunInterrupted` in the main thread (the loop catches it,
quick-stops and disables the drives). While the outputs are written, signals are held and re-raised
as the exit code afterwards, so the .rrd, the logs and summary.json are always complete files.

Outside the main thread (a campaign's worker runs each run in a thread of its pool) Python cannot
install handlers; there the process that owns the main thread (the campaign) handles the signals, so
both blocks only run their body.
"""

from __future__ import annotations

import signal
import threading
from collections.abc import Iterator
from contextlib import contextmanager

EXIT_CODES = {signal.SIGINT: 130, signal.SIGTERM: 143}


class RunInterrupted(BaseException):
    """A run stopped by a signal; `signum` says which. A BaseException, as KeyboardInterrupt is:
    raised wherever the main thread is, it must not be swallowed by a library's `except
    Exception` (an optional import's guard inside a lazily imported module would lose a SIGINT
    that way, and the run would go on to exit 0)."""

    def __init__(self, signum: int) -> None:
        super().__init__(f"interrupted by {signal.Signals(signum).name}")
        self.signum = signum


@contextmanager
def interrupt_on_signals() -> Iterator[None]:
    """SIGINT / SIGTERM raise RunInterrupted inside the block."""

    def handler(signum, _frame):
        raise RunInterrupted(signum)

    if threading.current_thread() is not threading.main_thread():
        yield
        return
    old = {s: signal.signal(s, handler) for s in EXIT_CODES}
    try:
        yield
    finally:
        for s, h in old.items():
            signal.signal(s, h)


@contextmanager
def hold_signals(received: list[int]) -> Iterator[None]:
    """SIGINT / SIGTERM are recorded in `received` instead of interrupting the block."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    old = {s: signal.signal(s, lambda signum, _frame: received.append(signum)) for s in EXIT_CODES}
    try:
        yield
    finally:
        for s, h in old.items():
            signal.signal(s, h)
