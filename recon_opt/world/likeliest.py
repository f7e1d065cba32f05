"""Likeliest corridors: the least-cost paths from column 0 to the last column through the cells
not known complex, each cell costing its length and the doubt that it is flat.

A path steps to any of a cell's eight neighbours; a diagonal step needs both cells beside it
not known complex, since a corridor's leg through a corner touches them (the rule of
:func:`~recon_opt.world.corridors.known_corridor`).  A step costs its length in cells, plus
``weight · −log p`` for each cell it enters and, for a diagonal, for the two cells beside it
(``p`` each cell's chance to be flat: 0 for a known flat cell), plus a pull towards the
vehicle: ``pull`` times the entered cell's distance from it over the grid's side.  A larger
``weight`` prefers likelier paths to shorter ones; a pull prefers paths near the vehicle (the
same pulls as :data:`~recon_opt.mission.proofs.PULLS` give the likeliest barriers).  The
search is :func:`scipy.sparse.csgraph.dijkstra` from a source joined to every cell of column
0.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from recon_opt.models import Cell, Knowledge

__all__ = ["likeliest_path"]

_CHANCE_FLOOR = 1e-9
"""Chances are kept above this, so that a cell all but sure complex has a finite cost."""
_STEPS = ((0, 1), (1, 0), (0, -1), (-1, 0), (1, 1), (1, -1), (-1, 1), (-1, -1))


def likeliest_path(
    knowledge: Knowledge,
    chance: NDArray[np.float64],
    weight: float,
    pos: Cell | None = None,
    pull: float = 0.0,
) -> list[Cell] | None:
    """The least-cost path (the module's costs) of cells not known complex from column 0 to the
    last column, first cell first; None if the known complex cells leave none.

    Examples
    --------
    >>> import numpy as np
    >>> from recon_opt.models import CellState
    >>> state = np.zeros((3, 3), dtype=np.int8)
    >>> state[0, 1] = state[1, 1] = CellState.COMPLEX
    >>> p = np.full((3, 3), 0.5)
    >>> likeliest_path(Knowledge(state), p, weight=1.0)
    [(2, 0), (2, 1), (2, 2)]
    """
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import dijkstra

    n = knowledge.n
    open_ = ~knowledge.known_complex
    if not open_[:, 0].any():
        return None
    doubt = weight * -np.log(np.clip(chance, _CHANCE_FLOOR, 1.0))
    doubt[knowledge.known_flat] = 0.0
    if pull and pos is not None:
        rows, cols = np.indices((n, n))
        enter = doubt + pull * np.hypot(rows - pos[0], cols - pos[1]) / n
    else:
        enter = doubt
    index = np.arange(n * n).reshape(n, n)
    heads, tails, costs = [], [], []
    for dr, dc in _STEPS:
        r0, r1 = max(0, -dr), n - max(0, dr)
        c0, c1 = max(0, -dc), n - max(0, dc)
        here = (slice(r0, r1), slice(c0, c1))
        there = (slice(r0 + dr, r1 + dr), slice(c0 + dc, c1 + dc))
        ok = open_[here] & open_[there]
        cost = enter[there] + math.hypot(dr, dc)
        if dr and dc:
            side_r = (slice(r0 + dr, r1 + dr), slice(c0, c1))
            side_c = (slice(r0, r1), slice(c0 + dc, c1 + dc))
            ok &= open_[side_r] & open_[side_c]
            cost = cost + doubt[side_r] + doubt[side_c]
        heads.append(index[here][ok])
        tails.append(index[there][ok])
        costs.append(cost[ok])
    source = n * n
    starts = index[:, 0][open_[:, 0]]
    heads.append(np.full(starts.size, source))
    tails.append(starts)
    costs.append(1.0 + enter[:, 0][open_[:, 0]])
    graph = coo_matrix(
        (np.concatenate(costs), (np.concatenate(heads), np.concatenate(tails))),
        shape=(source + 1, source + 1),
    ).tocsr()
    dist, pred = dijkstra(graph, indices=source, return_predecessors=True)
    ends = dist[index[:, n - 1]]
    if not np.isfinite(ends).any():
        return None
    node = int(index[int(np.argmin(ends)), n - 1])
    path: list[Cell] = []
    while node != source:
        path.append((node // n, node % n))
        node = int(pred[node])
    return path[::-1]
