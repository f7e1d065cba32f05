"""Stopping criteria: small objects that every loop of a solve asks, in one combination.

A solve's loops — the local-search descent, the LP cut-and-price rounds,
the perturbations of the search, HiGHS's own simplex and branch-and-bound
(through its interrupt callbacks) — all ask one :class:`Stop` whether to go
on, and tell it what they did through a :class:`Progress`.  A criterion
either ends the whole solve (the clock, a stop flag, the gap) or only the
search for better paths (iterations, patience); the MIP and the LP are
exact procedures that iterations do not cut.

Examples
--------
>>> stop = Stop(MaxRuntime(10), MaxIterations(100))
>>> progress = Progress()
>>> progress.perturbations = 100
>>> stop(progress), stop(progress, search=True)
(False, True)
>>> stop.first_holding(progress, search=True)
MaxIterations(count=100)
"""

from __future__ import annotations

import math
import threading
import time
from dataclasses import dataclass, field
from typing import Protocol

from recon_opt.models import ReconInputError, SolveStatus

__all__ = [
    "DEFAULT_TIME_LIMIT",
    "Criterion",
    "GapReached",
    "MaxIterations",
    "MaxRuntime",
    "NoImprovement",
    "Progress",
    "Stop",
    "StopFlag",
]

DEFAULT_TIME_LIMIT = 10.0
"""Seconds of wall clock a solve takes at most unless told otherwise: the paper's 10 s
planning bound (§4.3), used by ``solve``, the mission's rounds and the command line."""


@dataclass
class Progress:
    """What the loops of one solve have done so far; the criteria read it.

    Parameters
    ----------
    started
        ``time.perf_counter()`` at the start of the solve.
    perturbations
        Perturbations the search has made.
    since_improvement
        Perturbations since the search last found a better path.
    value
        The best value found (``-inf`` before the first path).
    bound
        The best proven upper bound (``inf`` before the first).
    """

    started: float = field(default_factory=time.perf_counter)
    perturbations: int = 0
    since_improvement: int = 0
    value: float = -math.inf
    bound: float = math.inf

    def elapsed(self) -> float:
        """Seconds since the start."""
        return time.perf_counter() - self.started

    def gap_within(self, tolerance: float) -> bool:
        """Whether the value is within ``tolerance`` (relative) of the bound."""
        if not math.isfinite(self.value) or not math.isfinite(self.bound):
            return False
        slack = tolerance * abs(self.value) + 1e-9 * max(1.0, abs(self.bound))
        return self.bound - self.value <= slack


class Criterion(Protocol):
    """A stopping criterion: true once the solve (or its search) should stop."""

    @property
    def search_only(self) -> bool:
        """Whether it ends only the search for better paths, not the whole solve."""
        ...

    @property
    def status(self) -> SolveStatus:
        """The status of a solve it ends without a proof."""
        ...

    def __call__(self, progress: Progress) -> bool:
        """Whether it holds now."""
        ...


def _positive(name: str, value: float, whole: bool = False) -> None:
    kind = int if whole else (int, float)
    ok = isinstance(value, kind) and not isinstance(value, bool)
    if not (ok and math.isfinite(value) and value > 0):
        what = "a whole number >= 1" if whole else "a positive number"
        raise ReconInputError(f"{name} must be {what}, got {value!r}")


@dataclass(frozen=True)
class MaxRuntime:
    """Stop the solve after ``seconds`` of wall clock (status ``TIME_LIMIT``)."""

    seconds: float
    search_only = False
    status = SolveStatus.TIME_LIMIT

    def __post_init__(self) -> None:
        _positive("time limit", self.seconds)

    def __call__(self, progress: Progress) -> bool:
        return progress.elapsed() >= self.seconds


@dataclass(frozen=True)
class MaxIterations:
    """End the search after ``count`` perturbations (status ``FEASIBLE``).

    Iterations count work, not seconds: with a seed they make the search, and
    every method whose other stages end on their own criteria, repeat exactly.
    """

    count: int
    search_only = True
    status = SolveStatus.FEASIBLE

    def __post_init__(self) -> None:
        _positive("iterations", self.count, whole=True)

    def __call__(self, progress: Progress) -> bool:
        return progress.perturbations >= self.count


@dataclass(frozen=True)
class NoImprovement:
    """End the search after ``count`` perturbations in a row without a better path."""

    count: int
    search_only = True
    status = SolveStatus.FEASIBLE

    def __post_init__(self) -> None:
        _positive("patience", self.count, whole=True)

    def __call__(self, progress: Progress) -> bool:
        return progress.since_improvement >= self.count


@dataclass(frozen=True)
class GapReached:
    """Stop the solve once the best path is proven within ``tolerance`` (relative) of the
    optimum (status ``FEASIBLE``, ``OPTIMAL`` when the bound is met)."""

    tolerance: float
    search_only = False
    status = SolveStatus.FEASIBLE

    def __post_init__(self) -> None:
        tol = self.tolerance
        if not (isinstance(tol, int | float) and 0 <= tol < 1):
            raise ReconInputError(f"gap tolerance must lie in [0, 1), got {tol!r}")

    def __call__(self, progress: Progress) -> bool:
        return progress.gap_within(self.tolerance)


@dataclass(frozen=True, eq=False)
class StopFlag:
    """Stop the solve once ``event`` is set — by a signal handler or another thread
    (status ``INTERRUPTED``)."""

    event: threading.Event = field(default_factory=threading.Event)
    search_only = False
    status = SolveStatus.INTERRUPTED

    def __call__(self, progress: Progress) -> bool:
        return self.event.is_set()


class Stop:
    """Criteria combined: the first that holds stops.

    The solve always stops once its value meets its bound (a proof); the
    criteria given add to that.

    Parameters
    ----------
    *criteria
        Any of :class:`MaxRuntime`, :class:`MaxIterations`,
        :class:`NoImprovement`, :class:`GapReached`, :class:`StopFlag`, or
        objects of the :class:`Criterion` protocol.
    """

    def __init__(self, *criteria: Criterion):
        self.criteria = tuple(criteria)

    def __or__(self, other: Stop | Criterion) -> Stop:
        more = other.criteria if isinstance(other, Stop) else (other,)
        return Stop(*self.criteria, *more)

    def __repr__(self) -> str:
        return f"Stop({', '.join(map(repr, self.criteria))})"

    def first_holding(self, progress: Progress, search: bool = False) -> Criterion | None:
        """The first criterion that holds for a loop of the solve (``search``: of the search)."""
        for criterion in self.criteria:
            if (search or not criterion.search_only) and criterion(progress):
                return criterion
        return None

    def __call__(self, progress: Progress, search: bool = False) -> bool:
        """Whether a loop should stop: the search if ``search``, else any loop."""
        if progress.gap_within(0.0):
            return True
        return self.first_holding(progress, search) is not None

    @property
    def time_limit(self) -> float:
        """The least :class:`MaxRuntime` in seconds (``inf`` without one)."""
        return min(
            (c.seconds for c in self.criteria if isinstance(c, MaxRuntime)), default=math.inf
        )

    @property
    def gap_tolerance(self) -> float:
        """The largest :class:`GapReached` tolerance (0 without one)."""
        return max((c.tolerance for c in self.criteria if isinstance(c, GapReached)), default=0.0)

    @property
    def counts_work(self) -> bool:
        """Whether the search is bounded by :class:`MaxIterations`: then every stage is
        measured in work rather than in seconds, so that the solve can repeat exactly."""
        return any(isinstance(c, MaxIterations) for c in self.criteria)
