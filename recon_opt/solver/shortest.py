"""Shortest paths over a complete graph given by a distance matrix.

Benchmark distances need not obey the triangle inequality (TSPLIB rounds
them to integers, and users may give any non-negative matrix): a detour can
be shorter than the direct arc, so reach tests and least paths use these.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

__all__ = ["shortest_distances", "shortest_route"]


def shortest_distances(d: NDArray[np.float64]) -> NDArray[np.float64]:
    """All-pairs shortest path lengths (Floyd–Warshall).

    Zero entries are arcs of length 0 (``scipy``'s dense routines would read
    them as missing arcs).

    Examples
    --------
    >>> shortest_distances(np.array([[0.0, 1, 5], [1, 0, 1], [5, 1, 0]]))[0, 2]
    np.float64(2.0)
    """
    reach = np.array(d, dtype=np.float64)
    for k in range(reach.shape[0]):
        np.minimum(reach, reach[:, k : k + 1] + reach[k : k + 1, :], out=reach)
    return reach


def shortest_route(d: NDArray[np.float64], source: int, target: int) -> list[int]:
    """The nodes of a shortest path from ``source`` to ``target`` (Dijkstra), both included.

    Of equally short paths, the one with fewer arcs is taken, so a direct arc
    that is a shortest path is returned as ``[source, target]``.

    Examples
    --------
    >>> shortest_route(np.array([[0.0, 1, 5], [1, 0, 1], [5, 1, 0]]), 0, 2)
    [0, 1, 2]
    """
    n = d.shape[0]
    dist = np.full(n, np.inf)
    hops = np.full(n, np.inf)
    pred = np.full(n, -1, dtype=np.int64)
    done = np.zeros(n, dtype=bool)
    dist[source], hops[source] = 0.0, 0.0
    tol = 1e-9 * max(1.0, float(np.max(d)) if d.size else 1.0)
    for _ in range(n):
        open_ = np.where(done, np.inf, dist)
        u = int(np.argmin(open_))
        if not np.isfinite(open_[u]) or u == target:
            break
        done[u] = True
        new = dist[u] + d[u]
        better = ~done & ((new < dist - tol) | ((np.abs(new - dist) <= tol) & (hops[u] + 1 < hops)))
        dist[better], hops[better], pred[better] = new[better], hops[u] + 1, u
    route = [target]
    while route[-1] != source:
        route.append(int(pred[route[-1]]))
    return route[::-1]
