"""Minimum cuts between a source and a set of target nodes on a small capacitated digraph.

The separation of connectivity rows asks, for many targets of one
fractional point, whether the maximum flow from the start reaches a
value, and if not, for the cut that stops it.  The support graphs are
small (hundreds of arcs) and most answers are "yes" after one or two
augmenting paths, so a plain augmenting-path method (Edmonds–Karp:
shortest paths first) that stops as soon as the flow reaches the value
needed is far cheaper here than a general solver's set-up per call.
"""

from __future__ import annotations

from collections import deque

import numpy as np
from numpy.typing import NDArray

__all__ = ["ResidualGraph"]

_EPS = 1e-9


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
        head = np.empty(2 * m, dtype=np.int64)
        head[0::2], head[1::2] = heads, tails
        tail = np.empty(2 * m, dtype=np.int64)
        tail[0::2], tail[1::2] = tails, heads
        cap = np.zeros(2 * m)
        cap[0::2] = capacities
        self._capacity: list[float] = cap.tolist()
        self._head: list[int] = head.tolist()
        self._tail: list[int] = tail.tolist()
        self._out: list[list[int]] = [[] for _ in range(n_nodes)]
        self._in: list[list[int]] = [[] for _ in range(n_nodes)]
        for a, (t, h) in enumerate(zip(self._tail, self._head, strict=True)):
            self._out[t].append(a)
            self._in[h].append(a)

    def min_cut(self, source: int, targets: list[int], need: float) -> NDArray[np.bool_] | None:
        """The sink side of a minimum cut if the maximum flow from ``source`` into the
        ``targets`` (together) is below ``need``, else None.

        The sink side returned is the smallest one: the nodes with a path to a
        target in the residual graph of a maximum flow.
        """
        residual = list(self._capacity)
        is_target = [False] * self.n_nodes
        for t in targets:
            is_target[t] = True
        if is_target[source]:
            return None
        heads, tails, out = self._head, self._tail, self._out
        flow = 0.0
        while flow < need - _EPS:
            pred = [-1] * self.n_nodes
            seen = [False] * self.n_nodes
            seen[source] = True
            queue = deque([source])
            end = -1
            while queue and end < 0:
                v = queue.popleft()
                for a in out[v]:
                    w = heads[a]
                    if not seen[w] and residual[a] > _EPS:
                        seen[w], pred[w] = True, a
                        if is_target[w]:
                            end = w
                            break
                        queue.append(w)
            if end < 0:
                break
            push, w = np.inf, end
            while w != source:
                a = pred[w]
                push = min(push, residual[a])
                w = tails[a]
            w = end
            while w != source:
                a = pred[w]
                residual[a] -= push
                residual[a ^ 1] += push
                w = tails[a]
            flow += push
        if flow >= need - _EPS:
            return None
        inside = [False] * self.n_nodes
        back = deque(targets)
        for t in targets:
            inside[t] = True
        into = self._in
        while back:
            v = back.popleft()
            for a in into[v]:
                u = tails[a]
                if not inside[u] and residual[a] > _EPS:
                    inside[u] = True
                    back.append(u)
        return np.array(inside, dtype=bool)
