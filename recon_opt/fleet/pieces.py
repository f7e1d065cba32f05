"""A route shared out among vehicles: cut into consecutive pieces, one per vehicle at most, each
flown from the end nearer its vehicle, so that the last to finish finishes first.

A route is a sequence of cells to fly through in turn (a candidate corridor's cells, the cells
a probe or a barrier check flies to).  Neighbouring pieces share their boundary cell, so that
every leg of the route is some vehicle's.  A vehicle's time on its piece is its approach to the
nearer end plus the piece's length, over its speed (straight lines: an estimate that ignores
the zones).  The cut of least makespan is found exactly by dynamic programming over the
route's cells and the set of vehicles used, ``O(L² · 2^K · K)`` for ``L`` cells and ``K``
vehicles (a handful share a candidate).
"""

from __future__ import annotations

import functools
import itertools
import math
from collections.abc import Sequence
from dataclasses import dataclass

from recon_opt.models import Cell

__all__ = ["Share", "share_out"]

_Cut = tuple[tuple[int, int, int], ...]
"""Pieces as (vehicle, first cell, last cell), indices into the vehicles and the route."""


@dataclass(frozen=True, slots=True)
class Share:
    """A route shared out.

    Parameters
    ----------
    pieces
        Per vehicle (in the order given), the cells of its piece in the order it flies them
        (empty: no piece).
    makespan_s
        Seconds until the last vehicle finishes its piece.
    """

    pieces: tuple[tuple[Cell, ...], ...]
    makespan_s: float


def share_out(
    route: Sequence[Cell], positions: Sequence[Cell], speeds: Sequence[float], cell_m: float
) -> Share:
    """Cut ``route`` into consecutive pieces for vehicles at ``positions`` flying at ``speeds``
    (m/s), ``cell_m`` metres to a cell, of least makespan (the module's notes); ties go to
    fewer pieces, then to the vehicles in order.

    Examples
    --------
    >>> row = [(0, c) for c in range(9)]
    >>> share = share_out(row, [(0, 0), (0, 8)], [1.0, 1.0], 1.0)
    >>> [p[0] for p in share.pieces], [p[-1] for p in share.pieces], share.makespan_s
    ([(0, 0), (0, 8)], [(0, 4), (0, 4)], 4.0)
    """
    cells = list(route)
    if not cells:
        raise ValueError("route: a route to share out needs at least one cell")
    if len(positions) != len(speeds) or not positions:
        raise ValueError(f"positions and speeds: one each per vehicle, got {positions}, {speeds}")
    last = len(cells) - 1
    cum = [0.0, *itertools.accumulate(math.dist(a, b) for a, b in itertools.pairwise(cells))]

    def seconds(i: int, j: int, v: int) -> tuple[float, bool]:
        """Vehicle ``v`` on the piece from cell ``i`` to cell ``j``, and whether from ``j``."""
        near_i, near_j = math.dist(positions[v], cells[i]), math.dist(positions[v], cells[j])
        return (min(near_i, near_j) + cum[j] - cum[i]) * cell_m / speeds[v], near_j < near_i

    @functools.cache
    def best(i: int, used: int) -> tuple[float, _Cut]:
        """The least makespan covering the route from cell ``i`` on, vehicles ``used`` taken."""
        if i == last and last > 0:
            return 0.0, ()
        found: tuple[float, _Cut] = (math.inf, ())
        for v in range(len(positions)):
            if used >> v & 1:
                continue
            for j in range(i + 1 if last > 0 else 0, last + 1):
                rest, cut = best(j, used | 1 << v) if j < last else (0.0, ())
                total = max(seconds(i, j, v)[0], rest)
                fewer = len(cut) + 1 < len(found[1])
                if total < found[0] - 1e-9 or (total < found[0] + 1e-9 and fewer):
                    found = (total, ((v, i, j), *cut))
        return found

    makespan, cut = best(0, 0)
    pieces: list[tuple[Cell, ...]] = [() for _ in positions]
    for v, i, j in cut:
        run = tuple(cells[i : j + 1])
        pieces[v] = run[::-1] if seconds(i, j, v)[1] else run
    return Share(tuple(pieces), makespan)
