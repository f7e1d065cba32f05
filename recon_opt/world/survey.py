"""Phase 1, the coarse lawnmower (SPEC §2), and observation along any path
(:mod:`recon_opt.world.swath` says what a leg observes)."""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence
from functools import lru_cache

import numpy as np
from numpy.typing import NDArray

from recon_opt.models import Cell, Knowledge, ReconInputError, Seabed
from recon_opt.models.grid import supercover
from recon_opt.world.swath import Swath

__all__ = [
    "PHASE1S",
    "PHASE1_SETTINGS",
    "cells_along",
    "check_phase1",
    "lawnmower_route",
    "lawnmower_shares",
    "observe_route",
    "phase1_route",
    "route_length_m",
]


def lawnmower_route(n: int, no_fly: NDArray[np.bool_] | None = None) -> tuple[Cell, ...]:
    """The turning points of the phase-1 lawnmower on an ``n × n`` grid.

    Down column 0, along row ``n − 1`` to column ``n // 2``, up column
    ``n // 2``, along row 0 to column ``n − 1``, down column ``n − 1``.  With ``no_fly``
    cells (an area's outside, exclusion zones) each column's lane runs from its first to its
    last free cell, and the lanes are joined between those ends (the legs go around no-fly
    cells as every leg does).

    Examples
    --------
    >>> lawnmower_route(20)
    ((0, 0), (19, 0), (19, 10), (0, 10), (0, 19), (19, 19))
    >>> zones = np.zeros((5, 5), dtype=bool); zones[0, :2] = zones[4, 2] = True
    >>> lawnmower_route(5, zones)
    ((1, 0), (4, 0), (3, 2), (0, 2), (0, 4), (4, 4))
    """
    if isinstance(n, bool) or not isinstance(n, int) or n < 3:
        raise ReconInputError(f"n must be an integer of at least 3, got n={n!r}")
    mid, last = n // 2, n - 1

    def lane(col: int) -> tuple[int, int]:
        free = np.arange(n) if no_fly is None else np.flatnonzero(~no_fly[:, col])
        return (int(free[0]), int(free[-1])) if free.size else (0, last)

    (t0, b0), (tm, bm), (tl, bl) = lane(0), lane(mid), lane(last)
    return ((t0, 0), (b0, 0), (bm, mid), (tm, mid), (tl, last), (bl, last))


PHASE1S = ("lawnmower", "none")
"""What phase 1 flies: the coarse lawnmower (``lawnmower``, SPEC §2, the paper's) or nothing
(``none``: the mission's rounds start at the launch cell)."""

PHASE1_SETTINGS = ("auto", *PHASE1S)
"""What a mission may ask of phase 1: one of :data:`PHASE1S`, or ``auto`` (the phase 1 its
phase 2 needs, :meth:`~recon_opt.mission.loop.MissionConfig.flown_phase1`)."""


def check_phase1(phase1: object, setting: bool = False) -> str:
    """Refuse a phase 1 not in :data:`PHASE1S` (with ``setting``, not in
    :data:`PHASE1_SETTINGS`)."""
    choices = PHASE1_SETTINGS if setting else PHASE1S
    if phase1 not in choices:
        raise ReconInputError(f"phase1 must be one of {', '.join(choices)}, got {phase1!r}")
    return str(phase1)


def phase1_route(
    n: int, no_fly: NDArray[np.bool_] | None = None, phase1: str = "lawnmower"
) -> tuple[Cell, ...]:
    """The turning points of phase 1 from the launch: :func:`lawnmower_route`, or the launch
    cell alone (``phase1="none"``).

    Examples
    --------
    >>> phase1_route(20, phase1="none")
    ((0, 0),)
    """
    route = lawnmower_route(n, no_fly)
    return route if check_phase1(phase1) == "lawnmower" else route[:1]


def lawnmower_shares(n: int, weights: Sequence[float]) -> tuple[tuple[Cell, ...], ...]:
    """The lawnmower cut into consecutive pieces, one per vehicle, of lengths proportional to
    ``weights`` (the vehicles' speeds: they finish together); each piece is its turning points.

    The pieces observe together what the whole lawnmower observes.

    Examples
    --------
    >>> lawnmower_shares(20, [1, 1])
    (((0, 0), (19, 0), (19, 10), (10, 10)), ((10, 10), (0, 10), (0, 19), (19, 19)))
    """
    route = lawnmower_route(n)
    steps: list[Cell] = [route[0]]
    for a, b in itertools.pairwise(route):
        dr, dc = (b[0] > a[0]) - (b[0] < a[0]), (b[1] > a[1]) - (b[1] < a[1])
        while steps[-1] != b:
            steps.append((steps[-1][0] + dr, steps[-1][1] + dc))
    total = sum(weights)
    cuts = [0]
    for k in range(1, len(weights)):
        cuts.append(round(len(steps[1:]) * sum(weights[:k]) / total))
    cuts.append(len(steps) - 1)
    if any(b <= a for a, b in itertools.pairwise(cuts)):
        raise ReconInputError(
            f"the {len(steps) - 1} cells of the lawnmower cannot be shared by {len(weights)} "
            "vehicles in these proportions"
        )
    return tuple(_turning_points(steps[a : b + 1]) for a, b in itertools.pairwise(cuts))


def _turning_points(cells: Sequence[Cell]) -> tuple[Cell, ...]:
    """The first cell, every cell where the direction changes, and the last."""
    keep = [cells[0]]
    for prev, here, nxt in zip(cells, cells[1:], cells[2:], strict=False):
        if (here[0] - prev[0], here[1] - prev[1]) != (nxt[0] - here[0], nxt[1] - here[1]):
            keep.append(here)
    if len(cells) > 1:
        keep.append(cells[-1])
    return tuple(keep)


def cells_along(route: Sequence[Cell], swath: Swath | None = None) -> tuple[Cell, ...]:
    """Cells observed along a route of cell centres, in the order first seen.

    Each leg observes what ``swath`` says (:meth:`Swath.leg`); without one, the cells its
    track touches (its supercover), nearest to the leg's start first.  A single-cell route
    observes that cell (and, with a swath, what is in view of it).
    """
    if not route:
        return ()
    if len(route) == 2:
        return _leg_seen(route[0], route[1], swath)
    return _seen(route, swath)


@lru_cache(maxsize=1 << 14)
def _leg_seen(a: Cell, b: Cell, swath: Swath | None) -> tuple[Cell, ...]:
    """:func:`cells_along` of the one leg ``a``–``b``: a round weighs its attempts and barriers
    by legs that recur within it and from round to round."""
    return _seen((a, b), swath)


def _seen(route: Sequence[Cell], swath: Swath | None) -> tuple[Cell, ...]:
    """:func:`cells_along` of a route of at least one cell."""
    first = swath.view(route[0]) if swath is not None else (route[0],)
    seen: dict[Cell, None] = dict.fromkeys(first)
    for a, b in itertools.pairwise(route):
        if a == b:
            continue
        for cell in swath.leg(a, b) if swath is not None else _track(a, b):
            seen.setdefault(cell, None)
    return tuple(seen)


def _track(a: Cell, b: Cell) -> list[Cell]:
    """The supercover of ``a``–``b``, nearest to ``a`` first."""
    ax, ay = a[1], a[0]
    return sorted(supercover(a, b), key=lambda c: (c[1] - ax) ** 2 + (c[0] - ay) ** 2)


def observe_route(
    knowledge: Knowledge, seabed: Seabed, route: Sequence[Cell], swath: Swath | None = None
) -> Knowledge:
    """Knowledge after travelling ``route``: every cell observed (:func:`cells_along`) takes
    its true state."""
    n = knowledge.n
    for cell in route:
        if not (0 <= cell[0] < n and 0 <= cell[1] < n):
            raise ReconInputError(f"route cell {cell} is outside the {n}x{n} grid")
    return knowledge.observe(cells_along(route, swath), seabed)


def route_length_m(route: Sequence[Cell], cell_m: float) -> float:
    """Length in metres of a route of cell centres with cells of side ``cell_m``."""
    return cell_m * sum(math.hypot(a[0] - b[0], a[1] - b[1]) for a, b in itertools.pairwise(route))
