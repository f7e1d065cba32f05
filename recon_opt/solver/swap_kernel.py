"""The compiled swap scan that the mf and the expected route kernels share.

A swap takes the node at position ``pos`` out of a route (the route's length falls by the
length its removal saves) and puts a node in before some position of the rest, within the
budget.  What a candidate gains there depends on the objective
(:mod:`~recon_opt.solver.mf_kernel`, :mod:`~recon_opt.solver.expected_kernel`); the rest
of the arithmetic — the rest of the route, the length saved, the length an insertion adds and
the scan for the best swap, positions first, then candidates — is the same for both, here.
"""

from __future__ import annotations

import numpy as np
from numba import njit
from numpy.typing import NDArray

__all__ = ["best_insertion", "removal_saving", "without"]


@njit(cache=True)
def without(nodes: NDArray[np.int64], pos: int) -> NDArray[np.int64]:
    """``nodes`` without the one at ``pos``."""
    rest = np.empty(nodes.size - 1, dtype=np.int64)
    rest[:pos] = nodes[:pos]
    rest[pos:] = nodes[pos + 1 :]
    return rest


@njit(cache=True)
def removal_saving(nodes: NDArray[np.int64], pos: int, d: NDArray[np.float64]) -> float:
    """The length saved by taking the node at ``pos`` (≥ 1) out of the route ``nodes``: the
    leg into it when it is the last, else the detour through it."""
    v = nodes[pos]
    if pos == nodes.size - 1:
        return float(d[nodes[pos - 1], v])
    return float(d[nodes[pos - 1], v] + d[v, nodes[pos + 1]] - d[nodes[pos - 1], nodes[pos + 1]])


@njit(cache=True)
def best_insertion(
    rest: NDArray[np.int64],
    gains: NDArray[np.float64],
    cands: NDArray[np.int64],
    useful: NDArray[np.bool_],
    rows: int,
    pos: int,
    loss: float,
    saving: float,
    length: float,
    budget: float,
    d: NDArray[np.float64],
    alpha: float,
    best: tuple[float, int, int, int],
) -> tuple[float, int, int, int]:
    """The better of ``best`` and the best swap that takes the node at ``pos`` out (losing
    ``loss`` and saving ``saving`` of the route's ``length``) and puts a candidate in.

    ``gains[r, j]`` is what candidate ``cands[j]`` gains put before index ``r + 1`` of
    ``rest`` (the route without it; ``r + 1 = rest.size``: after its last node), for the
    first ``rows`` rows; candidates not ``useful`` are passed over.  Rows are met first, then
    candidates, and a swap replaces the best only when it gains strictly more: the order in
    which a loop over positions takes the first best.  A swap is ``(gain, position out,
    position in, node in)``.
    """
    value, out_at, in_at, node = best
    last = rest.size - 1
    for r in range(rows):
        p = r + 1
        for j in range(cands.size):
            if not useful[j]:
                continue
            w = cands[j]
            if p < rest.size:
                cost = d[rest[p - 1], w] + d[w, rest[p]] - d[rest[p - 1], rest[p]]
            else:
                cost = d[rest[last], w]
            if not length - saving + cost <= budget:
                continue
            delta = gains[r, j] - loss - alpha * (cost - saving)
            if delta > value:
                value, out_at, in_at, node = delta, pos, p, w
    return value, out_at, in_at, node
