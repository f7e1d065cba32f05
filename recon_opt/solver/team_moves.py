"""A team's routes and the moves between them: one route per vehicle over one set count.

Every vehicle's :class:`~recon_opt.solver.route.Route` holds the *same*
``counts`` array, the team's: how many nodes of all the routes cover each
set.  The single-vehicle moves of :mod:`~recon_opt.solver.moves` then value
an insertion, drop or swap on one route by what it adds to or takes from the
team (a node another vehicle visits adds nothing), within that vehicle's own
budget.  One move joins routes: :func:`relocate` (a node to another route),
taken when it shortens the team's paths, which frees budget for the
insertions after it.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from recon_opt.models import OrienteeringProblem
from recon_opt.solver.moves import MOVES, best_insertion
from recon_opt.solver.route import Route, Routes
from recon_opt.solver.search import insert_at_random, keep_only, remove_stretch

__all__ = [
    "Team",
    "TeamNeighbourhood",
    "TeamRoutes",
    "construct_team",
    "insert_best",
    "relocate",
    "unvisited",
]


@dataclass
class Team:
    """One route per vehicle, all over the team's set counts ``counts``."""

    routes: list[Route]
    counts: NDArray[np.int64]

    @property
    def length(self) -> float:
        """The total length of the routes."""
        return sum(r.length for r in self.routes)

    def copy(self) -> Team:
        """An independent copy (its routes over a copy of the counts)."""
        counts = self.counts.copy()
        return Team([Route(list(r.nodes), counts, r.length) for r in self.routes], counts)


class TeamRoutes:
    """Building and valuing the routes of a team problem, one :class:`Routes` per vehicle.

    Parameters
    ----------
    problem
        The team problem (coverage objective).
    dense_incidence
        See :class:`~recon_opt.solver.route.Routes`.
    """

    def __init__(self, problem: OrienteeringProblem, dense_incidence: int = 4_000_000):
        self.problem = problem
        first = Routes(problem.vehicle_problem(0), dense_incidence)
        self.vehicles = [first] + [
            first.for_vehicle(problem.vehicle_problem(k)) for k in range(1, problem.n_vehicles)
        ]
        self.values, self.alpha = first.values, first.alpha

    def team(self, paths: list[list[int]]) -> Team:
        """The team of one feasible path per vehicle."""
        routes = [rs.route(path) for rs, path in zip(self.vehicles, paths, strict=True)]
        counts = np.sum([r.counts for r in routes], axis=0).astype(np.int64)
        for r in routes:
            r.counts = counts
        return Team(routes, counts)

    def empty(self) -> Team:
        """Every vehicle on its least path."""
        return self.team([rs.empty_path() for rs in self.vehicles])

    def value(self, team: Team) -> float:
        """The team's objective: the sets its routes cover minus α · their total length."""
        return float(self.values[team.counts > 0].sum()) - self.alpha * team.length

    def plan(self, team: Team) -> list[list[int]]:
        """One path per vehicle, in the problem's convention."""
        return [rs.path(r) for rs, r in zip(self.vehicles, team.routes, strict=True)]

    def pairs(self, team: Team) -> list[tuple[int, int]]:
        """Every ordered pair of distinct vehicles."""
        k = len(team.routes)
        return [(a, b) for a in range(k) for b in range(k) if a != b]


def relocate(rs: TeamRoutes, team: Team) -> bool:
    """Move the node whose move to another route (where it fits in that vehicle's budget)
    shortens the team most."""
    best, move = 1e-9 * max(1.0, team.length), None
    for a, b in rs.pairs(team):
        ra, rb, va, vb = team.routes[a], team.routes[b], rs.vehicles[a], rs.vehicles[b]
        positions = list(va.removable(ra))
        if not positions:
            continue
        nodes = np.array([ra.nodes[p] for p in positions], dtype=np.int64)
        saving = np.array([va.removal_saving(ra.nodes, p) for p in positions])
        cost = vb.insertion_costs(rb.nodes, nodes)
        gain = np.where(rb.length + cost <= vb.budget, saving[None, :] - cost, -np.inf)
        r, c = np.unravel_index(int(np.argmax(gain)), gain.shape)
        if gain[r, c] > best:
            best, move = float(gain[r, c]), (a, b, positions[c], int(r) + 1, float(cost[r, c]))
    if move is None:
        return False
    a, b, pos, at, added = move
    v = team.routes[a].nodes[pos]
    rs.vehicles[a].remove(team.routes[a], pos)
    rs.vehicles[b].insert(team.routes[b], at, v, added)
    return True


TEAM_MOVES: tuple[Callable[[TeamRoutes, Team], bool], ...] = (relocate,)
"""The moves between routes, after each vehicle's own moves.  (No exchange of two nodes
between routes: on eight TOP instances of sets 1, 4, 5 and 7 at 10 s it costs a fifth of
the perturbations and gains nothing, mean shortfall 2.2 % against 2.0 % without it.  No
exchange of the tails of two routes that end alike either: at 1000 perturbations it brings
19 against 18 of 27 set 1 and 3 instances to the best-known value, 4 against 5 of 10 of
sets 4, 5 and 7.)"""


def insert_best(rs: TeamRoutes, team: Team, ratio: bool) -> bool:
    """Make the best insertion of any vehicle (see
    :func:`~recon_opt.solver.moves.best_insertion`); returns whether there was one."""
    best, where = None, -1
    for k, (vehicle, route) in enumerate(zip(rs.vehicles, team.routes, strict=True)):
        found = best_insertion(vehicle, route, ratio)
        if found is not None and (best is None or found.score > best.score):
            best, where = found, k
    if best is None:
        return False
    rs.vehicles[where].insert(team.routes[where], best.pos, best.node, best.cost)
    return True


class TeamNeighbourhood:
    """A team's routes as the search walks them: each vehicle's moves, the moves between
    routes, and a perturbation that removes random stretches and repairs the team by
    insertion."""

    def __init__(self, routes: TeamRoutes):
        self.routes = routes

    def value(self, state: Team) -> float:
        """The team's objective."""
        return self.routes.value(state)

    def length(self, state: Team) -> float:
        """The team's total length."""
        return state.length

    def copy(self, state: Team) -> Team:
        """An independent copy."""
        return state.copy()

    def descend(self, state: Team, should_stop: Callable[[], bool]) -> Team:
        """Every vehicle's moves, then the moves between routes, until none improves."""
        rs = self.routes
        improved = True
        while improved and not should_stop():
            improved = False
            for vehicle, route in zip(rs.vehicles, state.routes, strict=True):
                for move in MOVES:
                    while not should_stop() and move(vehicle, route):
                        improved = True
            for team_move in TEAM_MOVES:
                while not should_stop() and team_move(rs, state):
                    improved = True
        return state

    def perturb(self, state: Team, rng: np.random.Generator) -> Team:
        """Remove a random stretch of each route with probability 1/2 (of one route at
        least), put a random node that no route visits into each of them at a random place
        (within its budget), then make the best insertion of any vehicle while one adds
        value.  (One or two routes only: mean shortfall 2.6 % against 2.2 % on the eight
        instances above.  Without the random node the repair mostly rebuilds the routes it
        has cut: on the 27 instances of sets 1 and 3 where ``auto`` at 10 s ended short, the
        heuristic at 1000 perturbations reached the best-known value on 12 without it and
        18 with it, on 10 of sets 4, 5 and 7 on 1 and 5.)"""
        out = state.copy()
        rs, k = self.routes, len(out.routes)
        picked = [v for v in range(k) if rng.random() < 0.5] or [int(rng.integers(k))]
        for v in picked:
            remove_stretch(rs.vehicles[v], out.routes[v], rng)
        for v in picked:
            insert_at_random(rs.vehicles[v], out.routes[v], rng, unvisited(rs, out))
        return self._repaired(out, rng)

    def plan(self, state: Team) -> list[list[int]]:
        """One path per vehicle."""
        return self.routes.plan(state)

    def nodes(self, state: Team) -> frozenset[int]:
        """The nodes any route of the team visits."""
        return frozenset(v for route in state.routes for v in route.nodes)

    def fits(self, state: Team) -> bool:
        """Whether every route is within its vehicle's budget."""
        vehicles = self.routes.vehicles
        return all(r.length <= v.budget for v, r in zip(vehicles, state.routes, strict=True))

    def fresh(self, rng: np.random.Generator) -> Team:
        """A new team: a random node that fits each vehicle's budget, then the best
        insertions of any vehicle."""
        rs = self.routes
        team = rs.empty()
        for vehicle, route in zip(rs.vehicles, team.routes, strict=True):
            insert_at_random(vehicle, route, rng, unvisited(rs, team))
        return self._repaired(team, rng)

    def recombine(self, a: Team, b: Team, rng: np.random.Generator) -> Team:
        """``a``'s routes less the nodes ``b`` does not visit, then repaired by insertion."""
        child, keep = a.copy(), self.nodes(b)
        for vehicle, route in zip(self.routes.vehicles, child.routes, strict=True):
            keep_only(vehicle, route, keep)
        return self._repaired(child, rng)

    def _repaired(self, team: Team, rng: np.random.Generator) -> Team:
        """``team`` with the best insertion of any vehicle while one adds value."""
        ratio = bool(rng.random() < 0.5)
        while insert_best(self.routes, team, ratio):
            pass
        return team


def unvisited(rs: TeamRoutes, team: Team) -> NDArray[np.int64]:
    """The nodes on no route of the team."""
    visited = np.zeros(rs.problem.n_nodes, dtype=bool)
    for route in team.routes:
        visited[route.nodes] = True
    return np.flatnonzero(~visited)


def construct_team(rs: TeamRoutes) -> Team:
    """Grow the team's routes by the best value per unit of added length of any vehicle."""
    team = rs.empty()
    while insert_best(rs, team, ratio=True):
        pass
    return team
