"""The iterated local search: remove a random stretch, repair, descend; record-to-record travel.

A perturbed path becomes the current one when it improves on it or lies
within ``record_slack`` of the best value (record-to-record travel); after
``restart_after`` perturbations without a better current path the walk
restarts.  With a population (:class:`Breeding`, :mod:`recon_opt.solver.elites`)
the restarts take turns: from a fresh path (a random node, then the best
insertions), from a child of two kept paths of different regions, from the
best path; without one, from the best path.  A walk that returns to the best
path only cannot leave the best path's region: on Chao's instance 66_1_015
(budget 15) it keeps a path of 95 where the optimum, 120, runs the other
way round from the start to the end.  The search runs in slices (:meth:`run`), between
which the solve may do other work; it keeps its own clock, the time spent
in it, so that its stall rules do not count the other stages.  What it
walks over is a :class:`Neighbourhood`: one vehicle's routes
(:class:`RouteNeighbourhood`) or a team's (:mod:`recon_opt.solver.team_moves`).
"""

from __future__ import annotations

import time
from collections.abc import Callable
from typing import Any, Generic, Protocol, TypeVar

import numpy as np
from numpy.typing import NDArray

from recon_opt.solver.elites import Elites
from recon_opt.solver.moves import best_insert, descend
from recon_opt.solver.route import Route, Routes
from recon_opt.solver.stop import Progress

__all__ = [
    "Breeding",
    "IteratedLocalSearch",
    "Neighbourhood",
    "RouteNeighbourhood",
    "remove_stretch",
]

S = TypeVar("S")


class Neighbourhood(Protocol[S]):
    """What the search needs of the solutions it walks over (states of type ``S``)."""

    def value(self, state: S) -> float:
        """The state's objective."""
        ...

    def length(self, state: S) -> float:
        """Its length (ties of value go to the shorter)."""
        ...

    def copy(self, state: S) -> S:
        """An independent copy."""
        ...

    def descend(self, state: S, should_stop: Callable[[], bool]) -> S:
        """Improving moves until none helps; returns ``state``, changed in place."""
        ...

    def perturb(self, state: S, rng: np.random.Generator) -> S:
        """A perturbed copy."""
        ...

    def plan(self, state: S) -> Any:
        """The state as the solve's incumbents take it (a path, or one per vehicle)."""
        ...


class Breeding(Protocol[S]):
    """What a population needs of the states: their nodes, whether they fit the budgets, new
    states, and children (which leave their parents as they were)."""

    def nodes(self, state: S) -> frozenset[int]:
        """The nodes the state visits (what two states' difference is measured on)."""
        ...

    def fits(self, state: S) -> bool:
        """Whether the state is within its budgets (taking a node out of a route can lengthen
        it where the distances break the triangle inequality)."""
        ...

    def fresh(self, rng: np.random.Generator) -> S:
        """A new state, repaired (not yet descended)."""
        ...

    def recombine(self, a: S, b: S, rng: np.random.Generator) -> S:
        """A child of two states, repaired (not yet descended)."""
        ...


def remove_stretch(routes: Routes, route: Route, rng: np.random.Generator) -> None:
    """Take out a random stretch of the route's removable nodes: from a random one, one to
    a quarter of them and one more."""
    removable = list(routes.removable(route))
    if removable:
        size = int(rng.integers(1, max(2, len(removable) // 4 + 2)))
        first = int(rng.integers(0, len(removable)))
        for pos in sorted(removable[first : first + size], reverse=True):
            routes.remove(route, pos)


def keep_only(routes: Routes, route: Route, keep: set[int] | frozenset[int]) -> None:
    """Take out of ``route`` every removable node not in ``keep``."""
    for pos in reversed(routes.removable(route)):
        if route.nodes[pos] not in keep:
            routes.remove(route, pos)


def insert_at_random(
    routes: Routes,
    route: Route,
    rng: np.random.Generator,
    outside: NDArray[np.int64] | None = None,
) -> None:
    """Put a random node of ``outside`` (default: the nodes not on the route) at a random
    position, if that fits the budget."""
    if outside is None:
        outside = routes.outside(route)
    if outside.size == 0:
        return
    v = int(rng.choice(outside))
    cost = routes.insertion_costs(route.nodes, np.array([v]))[:, 0]
    fits = np.flatnonzero(route.length + cost <= routes.budget)
    if fits.size:
        row = int(rng.choice(fits))
        routes.insert(route, row + 1, v, float(cost[row]))


class RouteNeighbourhood:
    """One vehicle's routes: the moves of :mod:`~recon_opt.solver.moves`, and a perturbation
    that removes a random stretch and repairs it by insertion."""

    def __init__(self, routes: Routes):
        self.routes = routes

    def value(self, state: Route) -> float:
        """The route's objective."""
        return self.routes.value(state)

    def length(self, state: Route) -> float:
        """The route's length."""
        return state.length

    def copy(self, state: Route) -> Route:
        """An independent copy."""
        return state.copy()

    def descend(self, state: Route, should_stop: Callable[[], bool]) -> Route:
        """See :func:`~recon_opt.solver.moves.descend`."""
        return descend(self.routes, state, should_stop)

    def perturb(self, state: Route, rng: np.random.Generator) -> Route:
        """Remove a random stretch of the route, then repair by insertion; under an
        order-dependent objective (expected or mf), whose best order the length moves do not
        seek and where a chain of nodes may pay only as a whole, first put a random node in at a
        random place (within the budget)."""
        out = state.copy()
        remove_stretch(self.routes, out, rng)
        if self.routes.ordered is not None:
            insert_at_random(self.routes, out, rng)
        return self._repaired(out, rng)

    def plan(self, state: Route) -> list[int]:
        """The route as a path."""
        return self.routes.path(state)

    def nodes(self, state: Route) -> frozenset[int]:
        """The nodes the route visits."""
        return frozenset(state.nodes)

    def fits(self, state: Route) -> bool:
        """Whether the route is within the budget."""
        return state.length <= self.routes.budget

    def fresh(self, rng: np.random.Generator) -> Route:
        """A new path: a random node that fits the budget, then the best insertions."""
        route = self.routes.route(self.routes.empty_path())
        insert_at_random(self.routes, route, rng)
        return self._repaired(route, rng)

    def recombine(self, a: Route, b: Route, rng: np.random.Generator) -> Route:
        """``a``'s nodes that ``b`` visits too, in ``a``'s order, then repaired by insertion
        (the common core of two good paths, filled again)."""
        child = a.copy()
        keep_only(self.routes, child, set(b.nodes))
        if self.routes.ordered is not None:
            insert_at_random(self.routes, child, rng)
        return self._repaired(child, rng)

    def _repaired(self, route: Route, rng: np.random.Generator) -> Route:
        """``route`` with the best insertions while one adds value (each by value or by value
        per length, drawn before it)."""
        while best_insert(self.routes, route, ratio=bool(rng.random() < 0.5)):
            pass
        return route


class IteratedLocalSearch(Generic[S]):
    """The search over the solutions of one problem.

    Parameters
    ----------
    space
        What it walks over: one vehicle's routes or a team's.
    rng
        The random generator of the perturbations.
    progress
        The solve's progress: the search counts its perturbations there.
    on_best
        Called with each plan better than the search's best so far.
    record_slack, restart_after
        See :class:`~recon_opt.solver.params.SolveParams`.
    breeding, population
        The states' nodes, fresh states and children, and how many states the population
        keeps (:attr:`~recon_opt.solver.params.SolveParams.population`); without ``breeding``,
        or with a population below 2, the walk restarts from the best state alone.
    """

    def __init__(
        self,
        space: Neighbourhood[S],
        rng: np.random.Generator,
        progress: Progress,
        on_best: Callable[[Any], object],
        record_slack: float = 0.01,
        restart_after: int = 50,
        breeding: Breeding[S] | None = None,
        population: int = 1,
    ):
        self.space, self.rng, self.progress, self.on_best = space, rng, progress, on_best
        self.record_slack, self.restart_after = record_slack, restart_after
        self.breeding = breeding if population >= 2 else None
        self.elites: Elites[S] = Elites(max(population, 2))
        self.restarts = 0
        self.best: S | None = None
        self.best_value = -np.inf
        self.current: S | None = None
        self.stale = 0
        self.clock = 0.0
        """Seconds spent in the search so far."""
        self.found_at = 0.0
        """Its clock when the best path was found."""

    def consider(self, state: S) -> bool:
        """Take ``state`` as the best if it is better (or as good and shorter)."""
        space = self.space
        val = space.value(state)
        tie = 1e-9 * max(1.0, abs(self.best_value))
        better = self.best is None or val > self.best_value + tie
        if not better and abs(val - self.best_value) <= tie:
            better = self.best is not None and space.length(state) < space.length(self.best) - 1e-9
        if better:
            self.best, self.best_value = space.copy(state), val
            self.found_at = self.clock
            self.on_best(space.plan(state))
        return better

    def start_from(self, state: S, should_stop: Callable[[], bool]) -> None:
        """Descend from ``state`` and consider it; the walk continues from the best."""
        began = time.perf_counter()
        self.consider(self.space.descend(state, should_stop))
        assert self.best is not None
        self.current, self.stale = self.space.copy(self.best), 0
        self.clock += time.perf_counter() - began

    def offer_start(self, state: S, should_stop: Callable[[], bool]) -> None:
        """Descend from ``state`` and consider it, without ending the walk unless it is better
        than the best (then the walk goes on from it)."""
        began = time.perf_counter()
        if self.consider(self.space.descend(state, should_stop)):
            assert self.best is not None
            self.current, self.stale = self.space.copy(self.best), 0
        self.clock += time.perf_counter() - began

    def step(self, should_stop: Callable[[], bool]) -> None:
        """One perturbation, its descent, and the walk's acceptance."""
        assert self.current is not None
        assert self.best is not None
        space = self.space
        cand = space.descend(space.perturb(self.current, self.rng), should_stop)
        val, current_val = space.value(cand), space.value(self.current)
        if val > current_val + 1e-9:
            self.current, self.stale = cand, 0
        elif val > self.best_value - self.record_slack * abs(self.best_value) and (
            val != current_val
        ):
            self.current, self.stale = cand, self.stale + 1  # a walk near the record
        else:
            self.stale += 1
        improved = self.consider(cand)
        if self.breeding is not None and self.breeding.fits(cand):
            self.elites.admit(val, self.breeding.nodes(cand), cand, space.copy)
        self.progress.perturbations += 1
        self.progress.since_improvement = 0 if improved else self.progress.since_improvement + 1
        if self.stale > self.restart_after:
            self.current, self.stale = self._restart(should_stop), 0

    def _restart(self, should_stop: Callable[[], bool]) -> S:
        """Where the walk goes on after a stale stretch: in turn a fresh state, a child of two
        kept ones (each descended and considered; the best state instead if it does not fit
        its budgets) and the best state; the best state alone without a population (or while
        it keeps fewer than two)."""
        assert self.best is not None
        turn, self.restarts = self.restarts % 3, self.restarts + 1
        pair = self.elites.pair(self.rng) if self.breeding is not None and turn == 1 else None
        if self.breeding is None or turn == 2 or (turn == 1 and pair is None):
            return self.space.copy(self.best)
        if pair is None:
            child = self.breeding.fresh(self.rng)
        else:
            child = self.breeding.recombine(*pair, self.rng)
        child = self.space.descend(child, should_stop)
        if not self.breeding.fits(child):
            return self.space.copy(self.best)
        if self.consider(child):
            self.progress.since_improvement = 0
        return child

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

    def plan(self) -> Any:
        """The best plan found."""
        assert self.best is not None
        return self.space.plan(self.best)
