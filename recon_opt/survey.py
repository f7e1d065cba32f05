"""Phase 1, the coarse lawnmower (SPEC §2), and observation along any path."""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence

from recon_opt.models import Cell, Knowledge, ReconInputError, Seabed
from recon_opt.seabed import supercover

__all__ = ["cells_along", "lawnmower_route", "observe_route", "route_length_m"]


def lawnmower_route(n: int) -> tuple[Cell, ...]:
    """The turning points of the phase-1 lawnmower on an ``n × n`` grid.

    Down column 0, along row ``n − 1`` to column ``n // 2``, up column
    ``n // 2``, along row 0 to column ``n − 1``, down column ``n − 1``.

    Examples
    --------
    >>> lawnmower_route(20)
    ((0, 0), (19, 0), (19, 10), (0, 10), (0, 19), (19, 19))
    """
    if isinstance(n, bool) or not isinstance(n, int) or n < 3:
        raise ReconInputError(f"n must be an integer of at least 3, got n={n!r}")
    mid, last = n // 2, n - 1
    return ((0, 0), (last, 0), (last, mid), (0, mid), (0, last), (last, last))


def cells_along(route: Sequence[Cell]) -> tuple[Cell, ...]:
    """Cells observed along a route of cell centres, in the order first touched.

    A single-cell route observes that cell.
    """
    if not route:
        return ()
    seen: dict[Cell, None] = {route[0]: None}
    for a, b in itertools.pairwise(route):
        if a == b:
            continue
        # order the leg's cells by distance from its start
        ax, ay = a[1], a[0]
        leg = sorted(supercover(a, b), key=lambda c: (c[1] - ax) ** 2 + (c[0] - ay) ** 2)
        for cell in leg:
            seen.setdefault(cell, None)
    return tuple(seen)


def observe_route(knowledge: Knowledge, seabed: Seabed, route: Sequence[Cell]) -> Knowledge:
    """Knowledge after travelling ``route``: every touched cell takes its true state."""
    n = knowledge.n
    for cell in route:
        if not (0 <= cell[0] < n and 0 <= cell[1] < n):
            raise ReconInputError(f"route cell {cell} is outside the {n}x{n} grid")
    return knowledge.observe(cells_along(route), seabed)


def route_length_m(route: Sequence[Cell], cell_m: float) -> float:
    """Length in metres of a route of cell centres with cells of side ``cell_m``."""
    return cell_m * sum(math.hypot(a[0] - b[0], a[1] - b[1]) for a, b in itertools.pairwise(route))
