"""HiGHS as the solver uses it: silent instances, one status map, runs that stop when asked.

HiGHS is stopped only through its interrupt callbacks, which ask a
predicate; nothing is ever raised inside a callback (an exception unwinding
through HiGHS's C++ frames ends the process).  Its own ``time_limit`` is set
a little earlier than the wall-clock deadline, on the cumulative clock it
keeps across re-solves, because it polls coarsely in places.
"""

from __future__ import annotations

import ctypes
import math
import os
import sys
import time
from collections.abc import Callable
from enum import Enum

import highspy

__all__ = ["HIGHS_OUTCOMES", "HighsOutcome", "InterruptibleHighs", "new_highs", "outcome_of"]

_banner_muted = False
_scheduler_threads: int | None = None
"""The thread count HiGHS's process-wide scheduler was last set up for."""


def _use_threads(h: highspy.Highs, threads: int) -> None:
    """Give ``h`` ``threads`` threads.  HiGHS keeps one scheduler per process, made for the
    thread count of its first run, and refuses a run with another count (model status
    "Not Set"); the scheduler is made anew when the count changes."""
    global _scheduler_threads
    if _scheduler_threads is not None and _scheduler_threads != threads:
        highspy.Highs.resetThreadScheduler(True)
    _scheduler_threads = threads
    h.setOptionValue("threads", int(threads))


def new_highs(threads: int = 1) -> highspy.Highs:
    """A silent HiGHS instance with ``threads`` threads (default 1).

    The first instance of a process prints a banner on file descriptor 1
    while it is constructed; that one construction runs with descriptor 1
    pointed at ``/dev/null``.
    """
    global _banner_muted
    if _banner_muted:
        h = highspy.Highs()  # type: ignore[no-untyped-call]
    else:
        sys.stdout.flush()
        saved, devnull = os.dup(1), os.open(os.devnull, os.O_WRONLY)
        try:
            os.dup2(devnull, 1)
            h = highspy.Highs()  # type: ignore[no-untyped-call]
            ctypes.CDLL(None).fflush(None)
        finally:
            os.dup2(saved, 1)
            os.close(saved)
            os.close(devnull)
        _banner_muted = True
    h.setOptionValue("output_flag", False)
    _use_threads(h, threads)
    return h


class HighsOutcome(Enum):
    """What a HiGHS run ended with, as the solver reads it."""

    OPTIMAL = "optimal"
    """Solved to optimality (for a MIP, within its gap options)."""
    INFEASIBLE = "infeasible"
    """No point satisfies the rows."""
    STOPPED = "stopped"
    """A limit or the interrupt stopped it; what it found so far stands."""
    ERROR = "error"
    """Anything else: unbounded, numerical trouble, a failed run."""


HIGHS_OUTCOMES: dict[highspy.HighsModelStatus, HighsOutcome] = {
    highspy.HighsModelStatus.kOptimal: HighsOutcome.OPTIMAL,
    highspy.HighsModelStatus.kInfeasible: HighsOutcome.INFEASIBLE,
    highspy.HighsModelStatus.kTimeLimit: HighsOutcome.STOPPED,
    highspy.HighsModelStatus.kInterrupt: HighsOutcome.STOPPED,
    highspy.HighsModelStatus.kSolutionLimit: HighsOutcome.STOPPED,
    highspy.HighsModelStatus.kIterationLimit: HighsOutcome.STOPPED,
}
"""The one map from HiGHS's model statuses; any status not in it is :attr:`HighsOutcome.ERROR`."""


def outcome_of(status: highspy.HighsModelStatus) -> HighsOutcome:
    """The outcome of a HiGHS model status."""
    return HIGHS_OUTCOMES.get(status, HighsOutcome.ERROR)


class InterruptibleHighs:
    """A silent HiGHS instance whose runs stop at a deadline or when a predicate holds.

    Parameters
    ----------
    threads
        Threads HiGHS may use.
    """

    def __init__(self, threads: int = 1):
        self.highs = new_highs(threads)
        self.deadline = float("inf")
        self.should_stop: Callable[[], bool] = lambda: False
        self._hooks = (
            self.highs.cbSimplexInterrupt,
            self.highs.cbIpmInterrupt,
            self.highs.cbMipInterrupt,
        )
        for hook in self._hooks:
            hook.subscribe(self._poll)

    def _poll(self, event: object) -> None:
        # never raise here: the callback runs inside HiGHS's C++ frames
        try:
            stop = time.perf_counter() > self.deadline or self.should_stop()
        except BaseException:
            stop = True
        if stop:
            event.interrupt()  # type: ignore[attr-defined]

    def run(self, deadline: float, should_stop: Callable[[], bool]) -> HighsOutcome:
        """Solve the model as it stands, stopping at the wall-clock ``deadline`` or once
        ``should_stop()`` holds."""
        self.deadline, self.should_stop = deadline, should_stop
        remaining = deadline - time.perf_counter()
        if remaining <= 0 or should_stop():
            return HighsOutcome.STOPPED
        limit = highspy.kHighsInf
        if math.isfinite(remaining):
            own = max(remaining - min(0.1 * remaining, 1.0), 1e-3)
            limit = float(self.highs.getRunTime()) + own
        self.highs.setOptionValue("time_limit", limit)
        self.highs.run()
        return outcome_of(self.highs.getModelStatus())

    def close(self) -> None:
        """Release HiGHS: its callbacks hold this object in a cycle the collector cannot see."""
        for hook in self._hooks:
            hook.unsubscribe(self._poll)
        self.highs.clear()
