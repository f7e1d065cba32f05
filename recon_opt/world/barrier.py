"""Barriers: the fewest unknown cells that, all complex, would prove "no passage".

"No passage" holds once the cells not known complex fail to 4-connect
column 0 to column ``n − 1`` (:func:`recon_opt.world.corridors.no_passage_proven`).
A *barrier* of the current knowledge is a set of unknown cells whose
removal (all found complex) disconnects the two sides; the smallest one is a
minimum vertex cut of the grid of cells not known complex, where a known
flat cell cannot be cut.  It is the cheapest proof of "no passage" still
open, as a corridor candidate is the cheapest proof of a corridor: the
mission's barrier check (:class:`recon_opt.mission.loop.MissionConfig`) weighs
one against the other.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from recon_opt.models import Cell, Corridor, Knowledge, ReconInputError

if TYPE_CHECKING:
    from scipy.sparse import csr_matrix

__all__ = ["BARRIER_ODDS", "barrier_is_likelier", "minimum_barrier"]

_BIG = 1 << 20

BARRIER_ODDS = 100.0
"""How many times likelier than the candidate corridor a barrier must be to be checked.

Chosen on seeds 0–2 of the mission study (27 seabeds of 20 × 20, heuristic planner,
0.5 s rounds): odds 1 / 10 / 100 / 1000 gave a median 1.56 / 1.58 / 1.46 / 1.39 × the
oracle with a corridor and 1.37 × (p90 2.0 / 2.4 / 2.1 / 2.8) without one."""


def minimum_barrier(
    knowledge: Knowledge, capacity: NDArray[np.int64] | None = None
) -> tuple[Cell, ...] | None:
    """The smallest set of unknown cells that, all complex, proves "no passage".

    Returns None if no such set exists (the known flat cells already
    4-connect the sides) and an empty tuple if "no passage" is proven.
    Cells are ordered by row, then column.  ``capacity`` (an ``n × n`` array of whole
    numbers, each at least 1 and below 2²⁰) weighs each unknown cell: the barrier is then the
    one of least total weight (default: 1 each, the fewest cells).

    Examples
    --------
    >>> from recon_opt.world.seabed import seabed_from_ascii
    >>> sb = seabed_from_ascii(".#.\\n.#.\\n.#.")
    >>> minimum_barrier(Knowledge.unknown(3).observe([(0, 1), (2, 1), (1, 0), (1, 2)], sb))
    ((1, 1),)
    >>> minimum_barrier(Knowledge.unknown(3).observe([(0, 1), (1, 1), (2, 1)], sb))
    ()
    """
    n = knowledge.n
    open_cells = ~knowledge.known_complex
    big = _BIG
    if capacity is None:
        capacity = np.ones((n, n), dtype=np.int64)
    else:
        big = _infinite(capacity, knowledge)
    graph, source, sink = _split_graph(open_cells, knowledge.known_flat, capacity, big)
    from scipy.sparse.csgraph import breadth_first_order, maximum_flow

    flow = maximum_flow(graph, source, sink)
    if flow.flow_value >= big:  # every cut crosses a known flat cell
        return None
    if flow.flow_value == 0:
        return ()
    residual = graph - flow.flow
    residual.data[residual.data < 0] = 0
    residual.eliminate_zeros()
    reach = np.zeros(graph.shape[0], dtype=bool)
    reach[breadth_first_order(residual, source, directed=True, return_predecessors=False)] = True
    entry, exit_ = reach[0 : 2 * n * n : 2], reach[1 : 2 * n * n : 2]
    cut = (open_cells.ravel() & entry & ~exit_).reshape(n, n)
    return tuple((int(r), int(c)) for r, c in zip(*np.nonzero(cut), strict=True))


def _split_graph(
    open_cells: NDArray[np.bool_],
    flat: NDArray[np.bool_],
    capacity: NDArray[np.int64],
    big: int,
) -> tuple[csr_matrix, int, int]:
    """The flow network of the cells not known complex, each split in two: node ``2k`` is cell
    ``k``'s entry and ``2k + 1`` its exit, joined by the cell's capacity (``big`` for a known
    flat cell, which no cut may take); exits join the entries of open 4-neighbours, the source
    ``2n²`` the entries of column 0, the exits of column ``n − 1`` the sink ``2n² + 1``.  The
    cut found from it does not depend on the order of its arcs (the cells reachable from the
    source after a maximum flow are the same for every maximum flow)."""
    from scipy.sparse import csr_matrix  # imported when first needed: commands start faster

    n = open_cells.shape[0]
    source, sink = 2 * n * n, 2 * n * n + 1
    index = np.arange(n * n).reshape(n, n)
    cells = index[open_cells]
    tails = [2 * cells]
    heads = [2 * cells + 1]
    caps = [np.where(flat[open_cells], big, capacity[open_cells])]
    for a, b in (
        (index[1:, :], index[:-1, :]),
        (index[:-1, :], index[1:, :]),
        (index[:, 1:], index[:, :-1]),
        (index[:, :-1], index[:, 1:]),
    ):
        both = open_cells.ravel()[a] & open_cells.ravel()[b]
        tails.append(2 * a[both] + 1)
        heads.append(2 * b[both])
        caps.append(np.full(int(both.sum()), big))
    left, right = index[:, 0][open_cells[:, 0]], index[:, -1][open_cells[:, -1]]
    tails += [np.full(len(left), source), 2 * right + 1]
    heads += [2 * left, np.full(len(right), sink)]
    caps += [np.full(len(left), big), np.full(len(right), big)]
    size = 2 * n * n + 2
    graph = csr_matrix(
        (
            np.concatenate(caps).astype(np.int32),
            (np.concatenate(tails), np.concatenate(heads)),
        ),
        shape=(size, size),
    )
    return graph, source, sink


def _infinite(capacity: NDArray[np.int64], knowledge: Knowledge) -> int:
    """A capacity no cut of unknown cells reaches: their weights' sum and one; refuses weights
    that are not whole numbers of at least 1, or whose sum does not fit the flow's integers."""
    n = knowledge.n
    if capacity.shape != (n, n) or not np.issubdtype(capacity.dtype, np.integer):
        raise ReconInputError(f"capacity must be an {n} x {n} array of whole numbers")
    if capacity.min() < 1:
        raise ReconInputError(f"capacities must be at least 1, got {capacity.min()}")
    total = int(capacity[knowledge.unknown_mask].sum()) + 1
    if total >= 2**31 - 1:
        raise ReconInputError(f"capacities sum to {total - 1}, too much for a 32-bit flow")
    return max(total, 2)


def barrier_is_likelier(
    knowledge: Knowledge,
    barrier: tuple[Cell, ...],
    candidate: Corridor | None,
    odds: float = BARRIER_ODDS,
) -> bool:
    """Whether the barrier is at least ``odds`` times likelier to hold than the candidate.

    With ``p`` the flat fraction of the cells observed so far and cells
    taken as independent, the barrier holds with probability
    ``(1 − p)^b`` (``b`` unknown cells, all complex) and the candidate with
    ``p^u`` (``u`` of its cells unknown, all flat); no candidate has
    probability 0.  The default odds, :data:`BARRIER_ODDS`, keep the check
    from seabeds with a corridor, where a barrier fails at its first flat cell.
    """
    observed = ~knowledge.unknown_mask
    if not observed.any():
        return False
    if candidate is None:
        return True
    p = float(knowledge.known_flat[observed].mean())
    p = min(max(p, 1e-6), 1 - 1e-6)
    unknown = knowledge.unknown_mask
    u = sum(1 for cell in candidate.cells if unknown[cell])
    return len(barrier) * math.log(1 - p) > u * math.log(p) + math.log(odds)
