"""Routes of one problem: a path with its covered-set counts, and the arithmetic the moves share.

A :class:`Route` holds the start first, and the end node (fixed end) or the
start again (closed tour) last, so that every leg is a pair of neighbours;
``counts[k]`` is how many of its nodes cover set ``k`` and ``length`` its
length.  :class:`Routes` builds, values and edits routes of one problem and
keeps those three in step (the tests check it after every move).
"""

from __future__ import annotations

import copy
import itertools
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from recon_opt.models import EndRule, Objective, OrienteeringProblem
from recon_opt.solver.shortest import shortest_route

if TYPE_CHECKING:
    from scipy.sparse import csr_matrix

    from recon_opt.solver.expected_kernel import Discount
    from recon_opt.solver.mf_kernel import Decay

__all__ = ["TOL", "Route", "Routes"]

TOL = 1e-9
"""A change of value above this counts as a gain."""

EXPECTED_MIN_GAIN = 1e-6
"""Under the expected objective a move must also add this fraction of the route's value: a
plan is cut short at its first flat waypoint, so a move where the chance of still flying it
is about a millionth adds about a millionth; without it the search keeps lengthening and
reordering plans far past where they will be flown (routes of 50 nodes whose last 40 add
nothing a float can hold), and each move costs in the square of the length."""


@dataclass
class Route:
    """A path with its covered-set counts and its length, kept in step by the moves."""

    nodes: list[int]
    counts: NDArray[np.int64]
    length: float

    def copy(self) -> Route:
        """An independent copy."""
        return Route(list(self.nodes), self.counts.copy(), self.length)


class Routes:
    """Building, valuing and editing routes of ``problem``.

    Parameters
    ----------
    problem
        The problem.
    dense_incidence
        The node × set incidence is held dense up to this many entries
        (sparse row lookups cost far more than the arithmetic); default
        4,000,000.
    """

    def __init__(self, problem: OrienteeringProblem, dense_incidence: int = 4_000_000):
        from scipy.sparse import csr_matrix  # imported when first needed: commands start faster

        p = self.problem = problem
        rows = [i for i, cov in enumerate(p.covers) for _ in cov]
        cols = [k for cov in p.covers for k in cov]
        incidence = csr_matrix(
            (np.ones(len(rows)), (rows, cols)), shape=(p.n_nodes, max(p.n_sets, 1))
        )
        small = p.n_nodes * max(p.n_sets, 1) <= dense_incidence
        self.incidence: csr_matrix | NDArray[np.float64] = (
            incidence.toarray() if small else incidence
        )
        self.covers = [np.array(sorted(set(cov)), dtype=np.int64) for cov in p.covers]
        self.d = p.distances
        self.alpha = p.alpha
        self.values = np.zeros(max(p.n_sets, 1))
        self.values[: p.n_sets] = p.set_values
        self.budget = np.inf if p.budget is None else p.budget * (1 + 1e-12)
        self.open_end = p.end is EndRule.FREE
        self.discount: Discount | None = None
        """The expected objective's arithmetic, when that is the objective."""
        if p.objective is Objective.EXPECTED:
            from recon_opt.solver.expected_kernel import Discount  # numba, imported when needed

            self.discount = Discount(p)
        self.decay: Decay | None = None
        """The mf metric's arithmetic, when that is the objective."""
        if p.objective is Objective.MF:
            from recon_opt.solver.mf_kernel import Decay  # numba, imported when needed

            self.decay = Decay(p)
        self.ordered: Decay | Discount | None = self.decay or self.discount
        """The arithmetic of an order-dependent objective (mf, expected), else None."""

    def for_vehicle(self, problem: OrienteeringProblem) -> Routes:
        """The routes of another vehicle of the same team (its start, end and budget in
        ``problem``), sharing this one's incidence and distances."""
        other = copy.copy(self)
        other.problem = problem
        other.budget = np.inf if problem.budget is None else problem.budget * (1 + 1e-12)
        other.open_end = problem.end is EndRule.FREE
        return other

    # -------------------------------------------------------------- paths
    def empty_path(self) -> list[int]:
        """The least path: the start alone, or a shortest path to the fixed end.

        That is the direct leg unless the distances break the triangle
        inequality and a detour is shorter (then no path at all is within a
        budget that the detour exceeds).
        """
        p = self.problem
        if p.end is EndRule.FIXED:
            assert p.end_node is not None
            return shortest_route(p.distances, p.start, p.end_node)
        return [p.start]

    def route(self, path: list[int]) -> Route:
        """A route over a feasible path in the problem's convention."""
        nodes = list(path)
        if self.problem.end is EndRule.CLOSED and len(nodes) == 1:
            nodes = [self.problem.start, self.problem.start]
        counts = np.zeros(self.values.size, dtype=np.int64)
        for v in set(nodes):
            counts[self.covers[v]] += 1
        return Route(nodes, counts, self.length_of(nodes))

    def path(self, route: Route) -> list[int]:
        """The route as a path in the problem's convention."""
        if self.problem.end is EndRule.CLOSED and len(route.nodes) == 2:
            return [route.nodes[0]]
        return list(route.nodes)

    def length_of(self, nodes: list[int]) -> float:
        """Length of a node sequence."""
        return float(sum(self.d[a, b] for a, b in itertools.pairwise(nodes)))

    def value(self, route: Route) -> float:
        """The route's objective."""
        return self.reward(route.nodes, route.counts) - self.alpha * route.length

    def min_gain(self, route: Route) -> float:
        """The least change of value a move of ``route`` must make to count: :data:`TOL`,
        under the expected objective at least :data:`EXPECTED_MIN_GAIN` of its value."""
        if self.discount is None:
            return TOL
        return max(TOL, EXPECTED_MIN_GAIN * abs(self.value(route)))

    def reward(self, nodes: list[int], counts: NDArray[np.int64]) -> float:
        """The value of a route before its length term: the covered set values (``counts``
        says which), or the order-dependent objective's (its value plus ``α`` times the
        length)."""
        if self.ordered is not None:
            return self.ordered.reward(nodes)
        return float(self.values[counts > 0].sum())

    # ---------------------------------------------------------- arithmetic
    def gains(self, counts: NDArray[np.int64], cands: NDArray[np.int64]) -> NDArray[np.float64]:
        """Value each candidate node would add to a route with set counts ``counts``."""
        return np.asarray(self.incidence[cands] @ (self.values * (counts == 0)), dtype=np.float64)

    def insertion_gains(
        self, nodes: list[int], counts: NDArray[np.int64], cands: NDArray[np.int64]
    ) -> NDArray[np.float64]:
        """Value each candidate (columns) adds at each position (rows, as
        :meth:`insertion_costs`) before the length term."""
        if self.ordered is not None:
            return self.ordered.insertion_gains(nodes, cands)
        rows = len(nodes) - 1 + int(self.open_end)
        return np.broadcast_to(self.gains(counts, cands)[None, :], (rows, cands.size))

    def removal_losses(self, route: Route) -> NDArray[np.float64]:
        """Value lost, before the length term, by taking out the node at each position
        (entries at :meth:`removable` positions; the others 0)."""
        positions = self.removable(route)
        if self.ordered is not None:
            return self.ordered.removal_losses(route.nodes, positions)
        losses = np.zeros(len(route.nodes))
        for pos in positions:
            losses[pos] = self.loss(route.counts, route.nodes[pos])
        return losses

    def loss(self, counts: NDArray[np.int64], v: int) -> float:
        """Value lost by taking node ``v`` out of a route with set counts ``counts``."""
        sets = self.covers[v]
        return float(self.values[sets][counts[sets] == 1].sum())

    def outside(self, route: Route) -> NDArray[np.int64]:
        """Nodes not on the route."""
        inside = np.zeros(self.problem.n_nodes, dtype=bool)
        inside[route.nodes] = True
        return np.nonzero(~inside)[0]

    def insertion_costs(self, nodes: list[int], cands: NDArray[np.int64]) -> NDArray[np.float64]:
        """Added length of each candidate (columns) at each position (rows: before index
        1, 2, …, and after the last node on an open path)."""
        a = np.array(nodes[:-1], dtype=np.int64)
        b = np.array(nodes[1:], dtype=np.int64)
        # broadcast indices rather than np.ix_, whose own checks cost more than the lookups
        # on routes of tens of nodes (a fifth of a team search's time)
        d = self.d
        cost = d[a[:, None], cands[None, :]] + d[cands[None, :], b[:, None]] - d[a, b][:, None]
        if self.open_end:
            cost = np.vstack([cost, self.d[nodes[-1], cands][None, :]])
        return cost

    def removable(self, route: Route) -> range:
        """Positions of the nodes that may leave the route (not the start or a fixed end)."""
        last = len(route.nodes) if self.open_end else len(route.nodes) - 1
        return range(1, last)

    def removal_saving(self, nodes: list[int], pos: int) -> float:
        """Length saved by taking out the node at ``pos``."""
        v = nodes[pos]
        if pos == len(nodes) - 1:
            return float(self.d[nodes[pos - 1], v])
        return float(
            self.d[nodes[pos - 1], v]
            + self.d[v, nodes[pos + 1]]
            - self.d[nodes[pos - 1], nodes[pos + 1]]
        )

    # -------------------------------------------------------------- edits
    def insert(self, route: Route, pos: int, v: int, added_length: float) -> None:
        """Put ``v`` at position ``pos``; ``added_length`` is what that adds."""
        route.nodes.insert(pos, v)
        route.counts[self.covers[v]] += 1
        route.length += added_length

    def remove(self, route: Route, pos: int) -> None:
        """Take out the node at position ``pos``."""
        v = route.nodes.pop(pos)
        route.counts[self.covers[v]] -= 1
        route.length = self.length_of(route.nodes)
