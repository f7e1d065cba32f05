"""The iterated local search: remove a random stretch, repair, descend; record-to-record travel.

A perturbed path becomes the current one when it improves on it or lies
within ``record_slack`` of the best value (record-to-record travel); after
``restart_after`` perturbations without a better current path the walk
returns to the best path.  The search runs in slices (:meth:`run`), between
which the solve may do other work; it keeps its own clock, the time spent
in it, so that its stall rules do not count the other stages.
"""

from __future__ import annotations

import time
from collections.abc import Callable

import numpy as np

from recon_opt.solver.moves import best_insert, descend
from recon_opt.solver.route import Route, Routes
from recon_opt.solver.stop import Progress

__all__ = ["IteratedLocalSearch"]


class IteratedLocalSearch:
    """The search over the routes of one problem.

    Parameters
    ----------
    routes
        The problem's routes.
    rng
        The random generator of the perturbations.
    progress
        The solve's progress: the search counts its perturbations there.
    on_best
        Called with each path better than the search's best so far.
    record_slack, restart_after
        See :class:`~recon_opt.solver.params.SolveParams`.
    """

    def __init__(
        self,
        routes: Routes,
        rng: np.random.Generator,
        progress: Progress,
        on_best: Callable[[list[int]], object],
        record_slack: float = 0.01,
        restart_after: int = 50,
    ):
        self.routes, self.rng, self.progress, self.on_best = routes, rng, progress, on_best
        self.record_slack, self.restart_after = record_slack, restart_after
        self.best: Route | None = None
        self.best_value = -np.inf
        self.current: Route | None = None
        self.stale = 0
        self.clock = 0.0
        """Seconds spent in the search so far."""
        self.found_at = 0.0
        """Its clock when the best path was found."""

    def consider(self, route: Route) -> bool:
        """Take ``route`` as the best if it is better (or as good and shorter)."""
        val = self.routes.value(route)
        tie = 1e-9 * max(1.0, abs(self.best_value))
        better = self.best is None or val > self.best_value + tie
        if not better and abs(val - self.best_value) <= tie:
            better = self.best is not None and route.length < self.best.length - 1e-9
        if better:
            self.best, self.best_value = route.copy(), val
            self.found_at = self.clock
            self.on_best(self.routes.path(self.best))
        return better

    def start_from(self, route: Route, should_stop: Callable[[], bool]) -> None:
        """Descend from ``route`` and consider it; the walk continues from the best."""
        began = time.perf_counter()
        self.consider(descend(self.routes, route, should_stop))
        assert self.best is not None
        self.current, self.stale = self.best.copy(), 0
        self.clock += time.perf_counter() - began

    def offer_start(self, route: Route, should_stop: Callable[[], bool]) -> None:
        """Descend from ``route`` and consider it, without ending the walk unless it is better
        than the best path (then the walk goes on from it)."""
        began = time.perf_counter()
        if self.consider(descend(self.routes, route, should_stop)):
            assert self.best is not None
            self.current, self.stale = self.best.copy(), 0
        self.clock += time.perf_counter() - began

    def perturb(self, route: Route) -> Route:
        """Remove a random stretch of the route, then repair by insertion."""
        out = route.copy()
        removable = list(self.routes.removable(out))
        if removable:
            size = int(self.rng.integers(1, max(2, len(removable) // 4 + 2)))
            first = int(self.rng.integers(0, len(removable)))
            for pos in sorted(removable[first : first + size], reverse=True):
                self.routes.remove(out, pos)
        while best_insert(self.routes, out, ratio=bool(self.rng.random() < 0.5)):
            pass
        return out

    def step(self, should_stop: Callable[[], bool]) -> None:
        """One perturbation, its descent, and the walk's acceptance."""
        assert self.current is not None
        assert self.best is not None
        cand = descend(self.routes, self.perturb(self.current), should_stop)
        val, current_val = self.routes.value(cand), self.routes.value(self.current)
        if val > current_val + 1e-9:
            self.current, self.stale = cand, 0
        elif val > self.best_value - self.record_slack * abs(self.best_value) and (
            val != current_val
        ):
            self.current, self.stale = cand, self.stale + 1  # a walk near the record
        else:
            self.stale += 1
        improved = self.consider(cand)
        self.progress.perturbations += 1
        self.progress.since_improvement = 0 if improved else self.progress.since_improvement + 1
        if self.stale > self.restart_after:
            self.current, self.stale = self.best.copy(), 0

    def run(self, until: Callable[[], bool], should_stop: Callable[[], bool]) -> None:
        """Perturb until ``until()`` holds (asked before each perturbation); ``should_stop``
        also cuts a descent short."""
        while not until():
            began = time.perf_counter()
            self.step(should_stop)
            self.clock += time.perf_counter() - began

    @property
    def stalled_for(self) -> float:
        """Seconds of search since the best path was found."""
        return self.clock - self.found_at

    def path(self) -> list[int]:
        """The best path found."""
        assert self.best is not None
        return self.routes.path(self.best)
