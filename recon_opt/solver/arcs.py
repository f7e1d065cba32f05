"""The graph a path lives in: the terminal, the nodes and arcs a path within the budget may use.

A path runs from the start ``s`` to a terminal ``t``: a dummy node joined
from every node at no cost (free end), a copy of the start (closed tour) or
the end node (fixed end).  With a budget ``B``, a node or arc is kept only
if some path through it is within ``B`` — tested on shortest-path
distances, since distances may break the triangle inequality (rounded
TSPLIB distances) and a detour can then be shorter than a direct arc.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from recon_opt.models import EndRule, OrienteeringProblem
from recon_opt.solver.shortest import shortest_distances

__all__ = ["CandidateArcs"]


def _one_way(graph: NDArray[np.float64], s: int, t: int) -> NDArray[np.float64]:
    """The graph a path moves in: nothing leaves the terminal, nothing enters the start."""
    out = np.array(graph, dtype=np.float64)
    out[t, :] = np.inf
    out[:, s] = np.inf
    np.fill_diagonal(out, 0.0)
    return out


@dataclass(frozen=True, eq=False)
class CandidateArcs:
    """The nodes and arcs of the model, before any enters HiGHS.

    Built by :meth:`of`; arrays are indexed by candidate arc.
    """

    problem: OrienteeringProblem
    terminal: int
    """The terminal node of the graph (``n_nodes`` unless the end is fixed)."""
    distances: NDArray[np.float64]
    """Distances of the graph with the terminal (``n_graph × n_graph``)."""
    reach: NDArray[np.float64]
    """Shortest-path distances of the graph in which nothing leaves the terminal and nothing
    enters the start (the distances themselves without a budget)."""
    budget: float
    """The budget with a relative 1e-9 of slack (``inf`` without one)."""
    visit_nodes: NDArray[np.int64]
    """Nodes a path may visit, other than the start and the terminal."""
    tail: NDArray[np.int64]
    head: NDArray[np.int64]
    length: NDArray[np.float64]

    @classmethod
    def of(cls, problem: OrienteeringProblem) -> CandidateArcs:
        """The candidate arcs of ``problem``.

        Examples
        --------
        >>> p = OrienteeringProblem.from_node_prizes(
        ...     [[0, 2, 9], [2, 0, 3], [9, 3, 0]], [0, 4, 5], budget=4)
        >>> arcs = CandidateArcs.of(p)
        >>> arcs.terminal, arcs.visit_nodes.tolist()
        (3, [1])
        >>> list(zip(arcs.tail.tolist(), arcs.head.tolist()))
        [(0, 1), (0, 3), (1, 3)]
        """
        p, n, s = problem, problem.n_nodes, problem.start
        if p.end is EndRule.FIXED:
            assert p.end_node is not None
            t, graph = p.end_node, np.asarray(p.distances)
        else:
            t = n
            graph = np.zeros((n + 1, n + 1))
            graph[:n, :n] = p.distances
            if p.end is EndRule.CLOSED:
                graph[:n, n] = p.distances[:, s]
        budget = np.inf if p.budget is None else p.budget * (1 + 1e-9) + 1e-9
        reach = graph if p.budget is None else shortest_distances(_one_way(graph, s, t))
        to_end = reach[:, t]
        visit = [i for i in range(n) if i not in (s, t) and reach[s, i] + to_end[i] <= budget]
        vs = np.array(visit, dtype=np.int64)
        tails = [np.full(vs.size, s), np.array([s])]
        heads = [vs, np.array([t])]
        if vs.size:
            ti, hj = np.meshgrid(vs, vs, indexing="ij")
            off = ti != hj
            tails += [ti[off], vs]
            heads += [hj[off], np.full(vs.size, t)]
        tail = np.concatenate(tails).astype(np.int64)
        head = np.concatenate(heads).astype(np.int64)
        keep = reach[s, tail] + graph[tail, head] + to_end[head] <= budget
        tail, head = tail[keep], head[keep]
        return cls(p, t, graph, reach, float(budget), vs, tail, head, graph[tail, head])

    @property
    def n_graph(self) -> int:
        """Nodes of the graph, the terminal included."""
        return int(self.distances.shape[0])

    @property
    def size(self) -> int:
        """Number of candidate arcs."""
        return int(self.tail.size)

    @property
    def to_end(self) -> NDArray[np.float64]:
        """Least distance from each node to the terminal."""
        return np.asarray(self.reach[:, self.terminal])

    def index(self) -> dict[tuple[int, int], int]:
        """The candidate arc of each (tail, head) pair."""
        pairs = zip(self.tail.tolist(), self.head.tolist(), strict=True)
        return {pair: i for i, pair in enumerate(pairs)}

    def nearest(self, k: int) -> NDArray[np.int64]:
        """The arcs the LP starts on: every arc from the start or into the terminal, and the
        arcs to and from each node's ``k`` nearest nodes."""
        s, t = self.problem.start, self.terminal
        near = (self.tail == s) | (self.head == t)
        inner = np.nonzero(~near)[0]
        if inner.size:
            # by end, by length within an end: np.lexsort's order, in a stable sort by length
            # and then one by end in the narrowest integer type (a radix sort for 16 bits)
            by_length = np.argsort(self.length[inner], kind="stable")
            narrow = np.min_scalar_type(self.n_graph)
            for ends in (self.tail, self.head):
                by_end = np.argsort(ends[inner][by_length].astype(narrow), kind="stable")
                order = by_length[by_end]
                sorted_ends = ends[inner][order]
                rank = np.arange(order.size) - np.searchsorted(sorted_ends, sorted_ends)
                near[inner[order[rank < k]]] = True
        return np.nonzero(near)[0]

    def conflicts(self) -> list[tuple[int, int]]:
        """Pairs of positions in :attr:`visit_nodes` that no path within the budget visits
        both (``y_i + y_j ≤ 1``); none without a budget."""
        if self.problem.budget is None:
            return []
        vs, s, t = self.visit_nodes, self.problem.start, self.terminal
        r = self.reach
        one_way = r[s, vs][:, None] + r[np.ix_(vs, vs)] + r[vs, t][None, :]
        apart = np.triu(np.minimum(one_way, one_way.T) > self.budget, 1)
        return [(int(i), int(j)) for i, j in np.argwhere(apart).tolist()]
