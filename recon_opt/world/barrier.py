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

import numpy as np
from numpy.typing import NDArray

from recon_opt.models import Cell, Corridor, Knowledge, ReconInputError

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
    flat = knowledge.known_flat
    # node 2k is cell k's entry, 2k + 1 its exit; the source is 2n², the sink 2n² + 1
    source, sink = 2 * n * n, 2 * n * n + 1
    tails: list[int] = []
    heads: list[int] = []
    caps: list[int] = []

    def arc(a: int, b: int, cap: int) -> None:
        tails.append(a)
        heads.append(b)
        caps.append(cap)

    for r in range(n):
        for c in range(n):
            if not open_cells[r, c]:
                continue
            k = r * n + c
            arc(2 * k, 2 * k + 1, big if flat[r, c] else int(capacity[r, c]))
            for rr, cc in ((r - 1, c), (r + 1, c), (r, c - 1), (r, c + 1)):
                if 0 <= rr < n and 0 <= cc < n and open_cells[rr, cc]:
                    arc(2 * k + 1, 2 * (rr * n + cc), big)
            if c == 0:
                arc(source, 2 * k, big)
            if c == n - 1:
                arc(2 * k + 1, sink, big)
    from scipy.sparse import csr_matrix  # imported when first needed: commands start faster
    from scipy.sparse.csgraph import breadth_first_order, maximum_flow

    size = 2 * n * n + 2
    graph = csr_matrix(
        (np.array(caps, dtype=np.int32), (np.array(tails), np.array(heads))), shape=(size, size)
    )
    flow = maximum_flow(graph, source, sink)
    if flow.flow_value >= big:  # every cut crosses a known flat cell
        return None
    if flow.flow_value == 0:
        return ()
    residual = graph - flow.flow
    residual.data[residual.data < 0] = 0
    residual.eliminate_zeros()
    reach = np.zeros(size, dtype=bool)
    reach[breadth_first_order(residual, source, directed=True, return_predecessors=False)] = True
    cells = [
        (r, c)
        for r in range(n)
        for c in range(n)
        if open_cells[r, c] and reach[2 * (r * n + c)] and not reach[2 * (r * n + c) + 1]
    ]
    return tuple(cells)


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
