"""A barrier check's route, compiled: the expected metres of an order of the barrier's cells and
the local search that improves it (:func:`recon_opt.mission.proofs.proof_route`).

A check flies to the barrier's unknown cells in turn, skipping a cell already seen, until one is
found flat; with ``stay[i]`` the chance that cell ``i`` is complex, the leg to a cell is flown
with the chance that every cell seen before it was complex.  On a 50 × 50 grid a barrier has
some fifty unknown cells and a round weighs several barriers with thousands of routes each,
most of a round's planning in Python.  The arithmetic is the same, operation for
operation, in the same order, so the routes and their costs are the same to the last bit.
"""

from __future__ import annotations

import numpy as np
from numba import njit
from numpy.typing import NDArray

__all__ = ["improve_route", "route_cost"]


@njit(cache=True)
def route_cost(
    order: NDArray[np.int64],
    length: NDArray[np.float64],
    seen_start: NDArray[np.int64],
    seen_cells: NDArray[np.int64],
    stay: NDArray[np.float64],
) -> float:
    """Expected metres of flying to cell ``i`` for ``i`` in ``order`` in turn, from node 0 (the
    vehicle; cell ``i`` is node ``i + 1``).  ``length[a, b]`` is the leg from node ``a`` to node
    ``b`` in metres; the cells it observes are ``seen_cells[seen_start[a * k + b] :
    seen_start[a * k + b + 1]]``, in increasing order (``k`` nodes)."""
    k = length.shape[0]
    seen = np.zeros(k - 1, dtype=np.bool_)
    at, running, total = 0, 1.0, 0.0
    for i in order:
        if seen[i]:
            continue
        total += running * length[at, i + 1]
        pair = at * k + i + 1
        for s in range(seen_start[pair], seen_start[pair + 1]):
            cell = seen_cells[s]
            if not seen[cell]:
                seen[cell] = True
                running *= stay[cell]
        at = i + 1
    return total


@njit(cache=True)
def _neighbour(
    order: NDArray[np.int64], i: int, j: int, reverse: bool, out: NDArray[np.int64]
) -> None:
    """``order`` one move away into ``out``: the stretch ``i..j`` reversed (``i < j``), or the
    cell at ``i`` moved to position ``j``."""
    m = order.shape[0]
    if reverse:
        out[:] = order
        out[i : j + 1] = order[i : j + 1][::-1]
        return
    w = 0
    for p in range(m):
        if p != i:
            out[w] = order[p]
            w += 1
    held = order[i]
    for p in range(m - 1, j, -1):
        out[p] = out[p - 1]
    out[j] = held


@njit(cache=True)
def improve_route(
    order: NDArray[np.int64],
    length: NDArray[np.float64],
    seen_start: NDArray[np.int64],
    seen_cells: NDArray[np.int64],
    stay: NDArray[np.float64],
    moves: int,
) -> tuple[NDArray[np.int64], float]:
    """Local search on ``order``, first improvement, until no move improves its cost by more
    than 1e-9 m or ``moves`` routes are tried; the moves of each pass in turn, for each
    position ``i`` and ``j``: the stretch ``i..j`` reversed (``i < j``), then the cell at ``i``
    moved to ``j`` (``i ≠ j``).  The order found and its cost."""
    m = order.shape[0]
    order = order.copy()
    trial = np.empty_like(order)
    best = route_cost(order, length, seen_start, seen_cells, stay)
    tried = 0
    while tried < moves:
        improved = False
        for i in range(m):
            for j in range(m):
                for reverse in (True, False):
                    if (reverse and i >= j) or (not reverse and i == j):
                        continue
                    _neighbour(order, i, j, reverse, trial)
                    tried += 1
                    cost = route_cost(trial, length, seen_start, seen_cells, stay)
                    if cost < best - 1e-9:
                        order[:] = trial
                        best = cost
                        improved = True
                        break
                    if tried >= moves:
                        return order, best
                if improved:
                    break
            if improved:
                break
        if not improved:
            return order, best
    return order, best
