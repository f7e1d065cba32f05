"""A fleet's lawnmower: phase 1 cut into one consecutive piece per vehicle, every second piece
flown backwards so that neighbours end where they meet, and where the pieces' ends bring the
fleet together for its first rendezvous.

A fleet that never surfaces flies each vehicle's whole lawnmower instead: its own piece first,
then the rest of the lawnmower (:func:`whole_lawnmower`).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from recon_opt.models import Cell
from recon_opt.world.survey import lawnmower_shares

__all__ = ["first_place", "fleet_shares", "whole_lawnmower"]


def fleet_shares(n: int, speeds: Sequence[float]) -> tuple[tuple[Cell, ...], ...]:
    """The pieces of the ``n`` × ``n`` lawnmower, of lengths proportional to the vehicles'
    ``speeds``, each its turning points, every second one reversed.

    Examples
    --------
    >>> fleet_shares(20, [1, 1])
    (((0, 0), (19, 0), (19, 10), (10, 10)), ((19, 19), (0, 19), (0, 10), (10, 10)))
    """
    shares = lawnmower_shares(n, speeds)
    return tuple(s[::-1] if k % 2 else s for k, s in enumerate(shares))


def first_place(shares: Sequence[Sequence[Cell]]) -> Cell:
    """The first rendezvous: the cell nearest the mean of the pieces' ends."""
    ends = np.array([s[-1] for s in shares], dtype=np.float64).mean(axis=0)
    return (round(ends[0]), round(ends[1]))


def whole_lawnmower(shares: Sequence[Sequence[Cell]], k: int) -> list[Cell]:
    """Vehicle ``k``'s lawnmower: its piece, then the pieces before it and those after it,
    the nearer part first, each from its nearer end."""
    pieces = [s[::-1] if j % 2 else s for j, s in enumerate(shares)]
    parts = [
        [c for j, p in enumerate(pieces[:k]) for c in p[bool(j) :]],
        [c for j, p in enumerate(pieces[k + 1 :]) for c in p[bool(j) :]],
    ]
    route = list(shares[k])
    for part in sorted((p for p in parts if p), key=lambda p: _reach(route[-1], p)):
        route.extend(
            part if math.dist(route[-1], part[0]) <= math.dist(route[-1], part[-1]) else part[::-1]
        )
    return route


def _reach(here: Cell, part: Sequence[Cell]) -> float:
    """How far ``here`` is from the nearer end of ``part``."""
    return min(math.dist(here, part[0]), math.dist(here, part[-1]))
