"""Ctrl-C as a stop flag: a signal sets an event that the solve's loops ask, nothing is raised.

Python's default SIGINT handler raises ``KeyboardInterrupt`` at the next
bytecode, which may be inside a HiGHS callback; unwinding through HiGHS's
C++ frames then ends the process.  While a solve runs in the main thread
with that default handler in place, SIGINT sets the solve's stop flag
instead.  A program that installed its own handler (the command line does,
for SIGINT and SIGTERM) keeps it, and passes its own flag to the solve.
"""

from __future__ import annotations

import contextlib
import os
import signal
import threading
from collections.abc import Iterator
from contextlib import contextmanager
from types import FrameType

__all__ = ["sigint_sets", "signals_set"]


@contextmanager
def sigint_sets(event: threading.Event) -> Iterator[None]:
    """Within the block, SIGINT sets ``event`` — if this is the main thread and SIGINT has
    Python's default handler; otherwise nothing changes."""
    if (
        threading.current_thread() is not threading.main_thread()
        or signal.getsignal(signal.SIGINT) is not signal.default_int_handler
    ):
        yield
        return
    with signals_set(event, (signal.SIGINT,)):
        yield


@contextmanager
def signals_set(
    event: threading.Event,
    signals: tuple[signal.Signals, ...] = (signal.SIGINT, signal.SIGTERM),
    working: threading.Event | None = None,
    early_note: bytes = b"",
) -> Iterator[None]:
    """Within the block, each of ``signals`` sets ``event``; the previous handlers come back
    afterwards.  Outside the main thread (where handlers cannot be set) nothing changes.

    With ``working``, a signal that comes before ``working`` is set (while a program is still
    importing and reading its arguments, with nothing started or written) ends the process at
    once with status 130 instead, after writing ``early_note`` to standard error if it can
    (``os._exit``: an exception raised there could surface inside an extension module's import
    as an ImportError)."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return

    def handler(signum: int, frame: FrameType | None) -> None:
        if working is not None and not working.is_set():
            with contextlib.suppress(OSError):  # a closed or broken standard error
                os.write(2, early_note)
            os._exit(130)
        event.set()

    previous = {s: signal.signal(s, handler) for s in signals}
    try:
        yield
    finally:
        for s, h in previous.items():
            signal.signal(s, h)
