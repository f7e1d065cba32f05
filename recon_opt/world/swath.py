"""What the sonar observes: the one rule for every leg a vehicle flies and every point it visits.

A leg observes the cells its track touches (its supercover) and every cell of the grid whose
centre lies within the sonar's range of the track (the segment between the two cell
centres); a point observes its own cell and every cell whose centre lies within the range of
its centre.  Where the range is at most half a cell (the paper's 50 m sonar over 100 m cells)
the second set adds nothing: a cell whose centre is within half a cell of the track has the
track inside the disc inscribed in its square, so the track meets the square.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np
from numba import njit
from numpy.typing import NDArray

from recon_opt.models import DEFAULT_SONAR_RANGE_M, Cell, Knowledge, Seabed, check_sonar_range
from recon_opt.models.grid import supercover

__all__ = ["Swath", "leg_sightings"]

_HALF_CELL = 0.5
_TOLERANCE = 1e-9
"""Relative slack of the range test: a centre at the range exactly (50 m cells and a 50 m
range) is within it despite rounding."""


@dataclass(frozen=True, slots=True)
class Swath:
    """The cells a sonar of ``range_m`` metres each side observes on an ``n × n`` grid of
    cells of side ``cell_m``.

    Parameters
    ----------
    n
        Cells per side of the grid.
    cell_m
        A cell's side in metres.
    range_m
        Metres each side of the track; default :data:`~recon_opt.models.DEFAULT_SONAR_RANGE_M`.

    Examples
    --------
    >>> Swath(20, 100.0).leg((0, 0), (0, 2))
    ((0, 0), (0, 1), (0, 2))
    >>> Swath(50, 40.0).view((5, 3))
    ((5, 3), (4, 3), (5, 2), (5, 4), (6, 3))
    """

    n: int
    cell_m: float
    range_m: float = DEFAULT_SONAR_RANGE_M

    def __post_init__(self) -> None:
        object.__setattr__(self, "range_m", check_sonar_range(self.range_m))

    @classmethod
    def of(cls, grid: Seabed | Knowledge, range_m: float = DEFAULT_SONAR_RANGE_M) -> Swath:
        """The swath of a sonar of ``range_m`` over ``grid``'s cells."""
        return cls(grid.n, grid.cell_m, range_m)

    @property
    def reach(self) -> float:
        """The range in cells."""
        return self.range_m / self.cell_m

    @property
    def width_m(self) -> float:
        """The swath's width in metres: twice the range."""
        return 2 * self.range_m

    def leg(self, a: Cell, b: Cell) -> tuple[Cell, ...]:
        """The cells a leg from ``a`` to ``b`` observes, nearest to ``a`` first (a leg of one
        cell: :meth:`view`)."""
        return _leg_cells(a, b, self.n, self.reach)

    def view(self, cell: Cell) -> tuple[Cell, ...]:
        """The cells observed from the centre of ``cell``: itself first."""
        return _leg_cells(cell, cell, self.n, self.reach)


@lru_cache(maxsize=4096)
def _leg_cells(a: Cell, b: Cell, n: int, reach: float) -> tuple[Cell, ...]:
    """The supercover of ``a``–``b``, then the grid's other cells whose centres lie within
    ``reach`` cells of the segment, sorted stably by the squared distance of their centres
    from ``a``."""
    track = list(supercover(a, b)) if a != b else [a]
    if reach > _HALF_CELL:
        on_track = set(track)
        track.extend(c for c in _band(a, b, n, reach) if c not in on_track)
    ar, ac = a
    return tuple(sorted(track, key=lambda c: (c[0] - ar) ** 2 + (c[1] - ac) ** 2))


def _band(a: Cell, b: Cell, n: int, reach: float) -> list[Cell]:
    """The cells of the grid whose centres lie within ``reach`` cells of the segment ``a``–``b``
    (centres at integer coordinates), in row-major order."""
    (ar, ac), (br, bc) = a, b
    dr, dc = br - ar, bc - ac
    length2 = dr * dr + dc * dc
    wide = math.floor(reach)
    rows = np.arange(max(0, min(ar, br) - wide), min(n - 1, max(ar, br) + wide) + 1)
    cols = np.arange(max(0, min(ac, bc) - wide), min(n - 1, max(ac, bc) + wide) + 1)
    r, c = np.meshgrid(rows, cols, indexing="ij")
    pr, pc = r - ar, c - ac
    d2 = (pr * pr + pc * pc).astype(float)  # to a, where the nearest point of the track is a
    if length2:
        along = pr * dr + pc * dc  # the projection on the track, times its length
        d2 = np.where(along >= length2, (r - br) ** 2 + (c - bc) ** 2, d2)
        inside = (along > 0) & (along < length2)
        d2 = np.where(inside, d2 - along * along / length2, d2)
    keep = d2 <= reach * reach * (1 + _TOLERANCE)
    return list(zip(r[keep].tolist(), c[keep].tolist(), strict=True))


def leg_sightings(
    nodes: NDArray[np.int64], cells: NDArray[np.int64], reach: float
) -> tuple[NDArray[np.int64], NDArray[np.int64]]:
    """Which of ``cells`` (``m × 2``) every leg between two of ``nodes`` (``k × 2``) observes,
    for a sonar of ``reach`` cells (0: the track alone), compiled: the leg from ``nodes[a]`` to
    ``nodes[b]`` observes ``cells[i]`` for ``i`` in ``seen[starts[a * k + b] : starts[a * k +
    b + 1]]``, in increasing order (a leg from a node to itself: the node's own view).

    The cells are those of ``_leg_cells(nodes[a], nodes[b], n, reach)``, the ones
    :meth:`Swath.leg` names: a leg's track is tested exactly, in integers, as
    :func:`~recon_opt.models.grid.supercover` finds it (the segment meets the cell's closed
    square: their boxes overlap and the square's corners are not all strictly on one side of
    the segment's line), and the band by the same arithmetic as the leg's own, so the two
    agree cell for cell.  A barrier check weighs thousands of routes through some fifty
    cells on a 50 × 50 grid, each leg's cells needed (:mod:`recon_opt.mission.proofs`)."""
    return _sightings(nodes, cells, float(reach), reach > _HALF_CELL, _TOLERANCE)


@njit(cache=True)
def _sightings(
    nodes: NDArray[np.int64], cells: NDArray[np.int64], reach: float, band: bool, tol: float
) -> tuple[NDArray[np.int64], NDArray[np.int64]]:
    """:func:`leg_sightings`'s loops over every pair of nodes and every cell, ``band`` whether
    the range reaches past the track's own cells, ``tol`` the range test's slack."""
    k, m = nodes.shape[0], cells.shape[0]
    starts = np.zeros(k * k + 1, dtype=np.int64)
    seen = np.empty(k * k * m, dtype=np.int64)
    w = 0
    for a in range(k):
        for b in range(k):
            starts[a * k + b] = w
            for i in range(m):
                r, c = cells[i, 0], cells[i, 1]
                if _on_track(nodes[a, 0], nodes[a, 1], nodes[b, 0], nodes[b, 1], r, c) or (
                    band
                    and _in_band(
                        nodes[a, 0], nodes[a, 1], nodes[b, 0], nodes[b, 1], r, c, reach, tol
                    )
                ):
                    seen[w] = i
                    w += 1
    starts[k * k] = w
    return starts, seen[:w].copy()


@njit(cache=True)
def _on_track(ar: int, ac: int, br: int, bc: int, r: int, c: int) -> bool:
    """Whether the segment from ``(ar, ac)`` to ``(br, bc)`` meets cell ``(r, c)``'s closed
    square, in half cells (centres at odd coordinates, a cell's square from ``2c`` to
    ``2c + 2``)."""
    x0, y0, x1, y1 = 2 * ac + 1, 2 * ar + 1, 2 * bc + 1, 2 * br + 1
    lo_x, hi_x, lo_y, hi_y = 2 * c, 2 * c + 2, 2 * r, 2 * r + 2
    if min(x0, x1) > hi_x or max(x0, x1) < lo_x or min(y0, y1) > hi_y or max(y0, y1) < lo_y:
        return False
    dx, dy = x1 - x0, y1 - y0
    s0 = dx * (lo_y - y0) - dy * (lo_x - x0)
    s1 = dx * (hi_y - y0) - dy * (lo_x - x0)
    s2 = dx * (lo_y - y0) - dy * (hi_x - x0)
    s3 = dx * (hi_y - y0) - dy * (hi_x - x0)
    return min(min(s0, s1), min(s2, s3)) <= 0 and max(max(s0, s1), max(s2, s3)) >= 0


@njit(cache=True)
def _in_band(ar: int, ac: int, br: int, bc: int, r: int, c: int, reach: float, tol: float) -> bool:
    """:func:`_band`'s test of one cell: its centre within ``reach`` of the segment and in the
    segment's box widened by ``floor(reach)``, in the same arithmetic."""
    wide = math.floor(reach)
    if r < min(ar, br) - wide or r > max(ar, br) + wide:
        return False
    if c < min(ac, bc) - wide or c > max(ac, bc) + wide:
        return False
    dr, dc = br - ar, bc - ac
    length2 = dr * dr + dc * dc
    pr, pc = r - ar, c - ac
    d2 = float(pr * pr + pc * pc)
    along = pr * dr + pc * dc
    if length2 > 0 and along >= length2:
        d2 = float((r - br) ** 2 + (c - bc) ** 2)
    elif 0 < along < length2:
        d2 = d2 - along * along / length2
    return d2 <= reach * reach * (1 + tol)
