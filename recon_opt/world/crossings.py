"""The cells where one gap's hypotheses cross, and the midpoint cells beside the crossings
(SPEC §3), in one compiled pass over the pairs.

A gap holds up to a few thousand hypotheses (a 20 × 20 round late in a mission: 3658), so
their pairs number in the millions; the pass keeps no pair arrays, only the grid's cells that
were hit and, per hypothesis, its nearest crossings to each end.  Arithmetic is exact, on
integers: coordinates are half-cell units, in which cell centres are odd.
"""

from __future__ import annotations

import numpy as np
from numba import njit
from numpy.typing import NDArray

__all__ = ["interest_cells"]


@njit(cache=True)
def _cell(x_num: int, y_num: int, d: int, n: int) -> int:
    """The flat index of the cell holding the point ``(x_num / d, y_num / d)`` in half-cell
    units (``d > 0``); a point on a cell border lies in the cell below/right of it, and a
    point off the grid in the nearest cell on it."""
    col = min(max(x_num // (2 * d), 0), n - 1)
    row = min(max(y_num // (2 * d), 0), n - 1)
    return row * n + col


@njit(cache=True)
def _mark(ends: NDArray[np.int64], n: int) -> NDArray[np.bool_]:
    """Which of the ``n * n`` cells hold a crossing, a nearest-crossing midpoint or a lone
    midpoint of the segments ``ends[k] = (x_a, y_a, x_b, y_b)``."""
    m = ends.shape[0]
    hit = np.zeros(n * n, dtype=np.bool_)
    xs, ys = ends[:, 0].copy(), ends[:, 1].copy()
    dx, dy = ends[:, 2] - xs, ends[:, 3] - ys
    for i in range(m):
        px, py, rx, ry = xs[i], ys[i], dx[i], dy[i]
        crossed = False
        first_t, first_d, last_t, last_d = 0, 1, 0, 1
        for j in range(m):
            sx, sy = dx[j], dy[j]
            den = rx * sy - ry * sx
            if den == 0:
                continue  # parallel (or the same segment): no crossing counted
            # P_i + (t / den) r_i = P_j + (u / den) r_j
            qx, qy = xs[j] - px, ys[j] - py
            t = qx * sy - qy * sx
            u = qx * ry - qy * rx
            if den < 0:
                den, t, u = -den, -t, -u
            if not (0 < t < den and 0 <= u <= den):
                continue  # not strictly inside i (its own ends do not count), or off j
            hit[_cell(px * den + t * rx, py * den + t * ry, den, n)] = True
            # the nearest crossing to each end along i; on ties the lowest j
            if not crossed or t * first_d < first_t * den:
                first_t, first_d = t, den
            if not crossed or t * last_d > last_t * den:
                last_t, last_d = t, den
            crossed = True
        if crossed:
            # midpoint of end a and the first crossing: a + (t / 2) r;
            # of the last crossing and end b: a + ((1 + t) / 2) r
            hit[
                _cell(
                    2 * px * first_d + first_t * rx, 2 * py * first_d + first_t * ry, 2 * first_d, n
                )
            ] = True
            t_b = last_t + last_d
            hit[_cell(2 * px * last_d + t_b * rx, 2 * py * last_d + t_b * ry, 2 * last_d, n)] = True
        else:
            hit[_cell(2 * px + rx, 2 * py + ry, 2, n)] = True
    return hit


def interest_cells(ends: NDArray[np.int64], n: int) -> NDArray[np.int64]:
    """The crossing, nearest-crossing midpoint and lone midpoint cells of one gap's segments.

    Parameters
    ----------
    ends
        One row ``(x_a, y_a, x_b, y_b)`` per segment, in half-cell units (a cell's centre
        ``(2 col + 1, 2 row + 1)``).
    n
        The grid's side in cells.

    Returns
    -------
    numpy.ndarray
        The cells as sorted, distinct flat indices ``row * n + col``.  Crossings at a
        segment's own ends and between parallel segments are not counted; a segment that
        crosses none gives its midpoint's cell.
    """
    if len(ends) == 0:
        return np.empty(0, dtype=np.int64)
    return np.flatnonzero(_mark(np.ascontiguousarray(ends, dtype=np.int64), n))
