"""Separation: the connectivity rows a point of the model violates.

On a fractional point, for each node ``i`` (by decreasing ``y_i``) and each
merged set ``m`` (by decreasing ``z_m``), the maximum flow from the start on
the support graph (capacities ``x``) must reach ``y_i`` (resp. ``z_m``); if
it does not, the sink side ``S`` of a minimum cut gives the violated row
``x(δ⁻(S)) ≥ y_i`` (resp. ``≥ z_m``).  The widest path from the start
bounds each maximum flow from below, so nodes it already serves need no
flow computed, and a cut found for one target is not asked for again for
the targets the same ``S`` cuts off in that round.  On an integer point the
cycles beside the path give the rows directly.
"""

from __future__ import annotations

import heapq
from collections import defaultdict

import numpy as np
from numpy.typing import NDArray

from recon_opt.solver.cuts import Cut
from recon_opt.solver.model import ArcModel

__all__ = ["cycle_cuts", "fractional_cuts", "widest_paths"]

_EPS = 1e-6


def widest_paths(
    n_nodes: int,
    source: int,
    tails: NDArray[np.int64],
    heads: NDArray[np.int64],
    caps: NDArray[np.float64],
) -> NDArray[np.float64]:
    """Bottleneck capacity of the widest path from ``source`` to every node (a lower bound
    on the maximum flow to it).

    Examples
    --------
    >>> widest_paths(3, 0, np.array([0, 1, 0]), np.array([1, 2, 2]),
    ...              np.array([0.5, 0.4, 0.3])).tolist()
    [inf, 0.5, 0.4]
    """
    out: dict[int, list[tuple[int, float]]] = defaultdict(list)
    for a, b, c in zip(tails.tolist(), heads.tolist(), caps.tolist(), strict=True):
        out[a].append((b, c))
    width = np.zeros(n_nodes)
    width[source] = np.inf
    heap = [(-np.inf, source)]
    done = np.zeros(n_nodes, dtype=bool)
    while heap:
        w, v = heapq.heappop(heap)
        if done[v]:
            continue
        done[v] = True
        for u, c in out[v]:
            cand = min(-w, c)
            if cand > width[u]:
                width[u] = cand
                heapq.heappush(heap, (-cand, u))
    return width


def _set_members(model: ArcModel) -> tuple[NDArray[np.int64], NDArray[np.int64]]:
    """The merged sets' covering nodes end to end, and where each set's run starts."""
    sizes = np.array([len(nodes) for nodes, _ in model.merged], dtype=np.int64)
    flat = np.array([v for nodes, _ in model.merged for v in nodes], dtype=np.int64)
    return flat, np.concatenate([[0], np.cumsum(sizes)[:-1]]).astype(np.int64)


def fractional_cuts(model: ArcModel, col_values: NDArray[np.float64]) -> list[Cut]:
    """Violated connectivity rows of a fractional point, by maximum flow from the start.

    For a node ``i``: ``x(δ⁻(S)) ≥ y_i`` for ``S ∋ i``; for a merged set
    ``m``: ``x(δ⁻(S)) ≥ z_m`` for ``S ⊇ C_m``.  Both hold for every path.
    """
    arcs = model.arcs
    x = model.arc_values(col_values)
    y = col_values[: model.n_visit]
    z = col_values[model.z0 : model.z0 + model.n_sets]
    support = x > 1e-9
    tails, heads, x_s = arcs.tail[support], arcs.head[support], x[support]
    s = model.problem.start
    from recon_opt.solver.mincut import ResidualGraph  # numba, imported when first needed

    graph = ResidualGraph(model.n_graph, tails, heads, x_s)
    reach = widest_paths(model.n_graph, s, tails, heads, x_s)
    node_open = (y > _EPS) & (reach[model.visit_nodes] < y - _EPS)
    set_open = np.zeros(0, dtype=bool)
    flat, starts = _set_members(model)
    if model.n_sets:
        set_reach = np.array([reach[list(nodes)].max() for nodes, _ in model.merged])
        set_open = (z > _EPS) & (set_reach < z - _EPS)
    cuts: list[Cut] = []

    def record(inside: NDArray[np.bool_], col: int) -> None:
        """Add the row of the target; nodes and sets the same S cuts off wait a round."""
        cuts.append((inside, col))
        enter = float(x_s[~inside[tails] & inside[heads]].sum())  # what flows into S
        node_open[node_open & inside[model.visit_nodes] & (y > enter + _EPS)] = False
        if model.n_sets:
            within = np.logical_and.reduceat(inside[flat], starts)  # sets wholly in S
            set_open[set_open & within & (z > enter + _EPS)] = False

    for j in np.argsort(-y, kind="stable"):
        if node_open[j]:
            node_open[j] = False
            inside = graph.min_cut(s, [int(model.visit_nodes[j])], float(y[j]) - _EPS)
            if inside is not None:
                record(inside, int(j))
    for m in np.argsort(-z, kind="stable"):
        if set_open[m]:
            set_open[m] = False
            inside = graph.min_cut(s, list(model.merged[m][0]), float(z[m]) - _EPS)
            if inside is not None:
                record(inside, model.z0 + int(m))
    return cuts


def cycle_cuts(model: ArcModel, cycles: list[list[int]]) -> list[Cut]:
    """Rows that cut off the given cycles of an integer point: ``x(δ⁻(C)) ≥ y_v`` for every
    node ``v`` of a cycle ``C``."""
    cuts: list[Cut] = []
    for cyc in cycles:
        inside = np.zeros(model.n_graph, dtype=bool)
        inside[cyc] = True
        cuts.extend((inside, model.y_of[v]) for v in cyc if v in model.y_of)
    return cuts
