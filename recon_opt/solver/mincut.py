"""Minimum cuts between a source and a set of target nodes on a small capacitated digraph.

The separation of connectivity rows asks, for many targets of one
fractional point, whether the maximum flow from the start reaches a
value, and if not, for the cut that stops it.  The support graphs are
small (hundreds of arcs) and most answers are "yes" after one or two
augmenting paths, so a plain augmenting-path method (Edmonds–Karp:
shortest paths first) that stops as soon as the flow reaches the value
needed is far cheaper here than a general solver's set-up per call.
It is compiled (numba): a mission asks thousands of these queries.
"""

from __future__ import annotations

import numpy as np
from numba import njit
from numpy.typing import NDArray

__all__ = ["ResidualGraph", "load_kernel"]

_EPS = 1e-9


@njit(cache=True)
def _min_cut(
    source: int,
    targets: NDArray[np.int64],
    need: float,
    capacity: NDArray[np.float64],
    head: NDArray[np.int64],
    tail: NDArray[np.int64],
    out_ptr: NDArray[np.int64],
    out_arcs: NDArray[np.int64],
    in_ptr: NDArray[np.int64],
    in_arcs: NDArray[np.int64],
) -> tuple[bool, NDArray[np.bool_]]:
    """Augment along shortest residual paths until the flow reaches ``need``; if it does
    not, ``(True, sink side)``, else ``(False, —)``.  Arcs ``2k``/``2k + 1`` are a pair."""
    n = out_ptr.size - 1
    is_target = np.zeros(n, dtype=np.bool_)
    for t in targets:
        is_target[t] = True
    inside = np.zeros(n, dtype=np.bool_)
    if is_target[source]:
        return False, inside
    residual = capacity.copy()
    pred = np.full(n, -1, dtype=np.int64)
    seen = np.zeros(n, dtype=np.bool_)
    queue = np.empty(n + targets.size, dtype=np.int64)
    flow = 0.0
    while flow < need - _EPS:
        seen[:] = False
        seen[source] = True
        queue[0], first, last, end = source, 0, 1, -1
        while first < last and end < 0:
            v = queue[first]
            first += 1
            for k in range(out_ptr[v], out_ptr[v + 1]):
                a = out_arcs[k]
                w = head[a]
                if not seen[w] and residual[a] > _EPS:
                    seen[w], pred[w] = True, a
                    if is_target[w]:
                        end = w
                        break
                    queue[last] = w
                    last += 1
        if end < 0:
            break
        push, w = np.inf, end
        while w != source:
            a = pred[w]
            push = min(push, residual[a])
            w = tail[a]
        w = end
        while w != source:
            a = pred[w]
            residual[a] -= push
            residual[a ^ 1] += push
            w = tail[a]
        flow += push
    if flow >= need - _EPS:
        return False, inside
    first, last = 0, 0
    for t in targets:
        inside[t] = True
        queue[last] = t
        last += 1
    while first < last:
        v = queue[first]
        first += 1
        for k in range(in_ptr[v], in_ptr[v + 1]):
            a = in_arcs[k]
            u = tail[a]
            if not inside[u] and residual[a] > _EPS:
                inside[u] = True
                queue[last] = u
                last += 1
    return True, inside


def _adjacency(
    n_nodes: int, ends: NDArray[np.int64]
) -> tuple[NDArray[np.int64], NDArray[np.int64]]:
    """Arcs grouped by one end, in arc order within a node: pointers and arc indices."""
    order = np.argsort(ends, kind="stable").astype(np.int64)
    ptr = np.zeros(n_nodes + 1, dtype=np.int64)
    np.cumsum(np.bincount(ends, minlength=n_nodes), out=ptr[1:])
    return ptr, order


class ResidualGraph:
    """A digraph with capacities, for repeated source–targets cut queries.

    Parameters
    ----------
    n_nodes
        Number of nodes ``0 .. n_nodes − 1``.
    tails, heads, capacities
        The arcs and their non-negative capacities (parallel arcs allowed).
    """

    def __init__(
        self,
        n_nodes: int,
        tails: NDArray[np.int64],
        heads: NDArray[np.int64],
        capacities: NDArray[np.float64],
    ):
        self.n_nodes = n_nodes
        m = int(tails.size)
        # arc 2k runs tail -> head with the capacity, arc 2k + 1 back with none
        self._head = np.empty(2 * m, dtype=np.int64)
        self._head[0::2], self._head[1::2] = heads, tails
        self._tail = np.empty(2 * m, dtype=np.int64)
        self._tail[0::2], self._tail[1::2] = tails, heads
        self._capacity = np.zeros(2 * m)
        self._capacity[0::2] = capacities
        self._out = _adjacency(n_nodes, self._tail)
        self._in = _adjacency(n_nodes, self._head)

    def min_cut(self, source: int, targets: list[int], need: float) -> NDArray[np.bool_] | None:
        """The sink side of a minimum cut if the maximum flow from ``source`` into the
        ``targets`` (together) is below ``need``, else None.

        The sink side returned is the smallest one: the nodes with a path to a
        target in the residual graph of a maximum flow.
        """
        cut, inside = _min_cut(
            source,
            np.asarray(targets, dtype=np.int64),
            need,
            self._capacity,
            self._head,
            self._tail,
            *self._out,
            *self._in,
        )
        return inside if cut else None


def load_kernel() -> None:
    """Answer one query on a two-arc graph, so that numba has loaded (or compiled) the
    kernel: most of a second the first time in a process, a cost of starting it."""
    ResidualGraph(3, np.array([0, 1]), np.array([1, 2]), np.ones(2)).min_cut(0, [2], 2.0)
