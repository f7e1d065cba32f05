"""The connectivity rows of the model: ``x(δ⁻(S)) ≥ col`` for node sets ``S`` without the start.

Each row says that a node or a covered set inside ``S`` (the column
``col``: its ``y`` or ``z``) can only be visited if some arc enters ``S``.
The pool keeps each row's node set, so that arcs entering the model later
get their coefficients, pricing can read the duals, and rows whose slack
stays basic can be deleted (the LP stays a relaxation: every row left is
valid, and a row dropped too early is separated again).
"""

from __future__ import annotations

from collections.abc import Iterator
from typing import Any, Protocol

import highspy
import numpy as np
from numpy.typing import NDArray

from recon_opt.solver.arcs import CandidateArcs

__all__ = ["Cut", "CutPool", "Row", "add_rows"]

Row = tuple[float, float, list[int], list[float]]
"""A row: lower, upper, column indices, values."""

Cut = tuple[NDArray[np.bool_], int]
"""A connectivity row: the node set ``S`` (a mask over the graph) and the column it bounds."""

_INF = highspy.kHighsInf


def add_rows(highs: highspy.Highs, rows: list[Row]) -> None:
    """Append ``rows`` to a HiGHS model in one call."""
    if not rows:
        return
    starts: list[int] = []
    index: list[int] = []
    value: list[float] = []
    for _, _, idx, val in rows:
        starts.append(len(index))
        index.extend(idx)
        value.extend(val)
    highs.addRows(
        len(rows),
        np.array([r[0] for r in rows], dtype=np.float64),
        np.array([r[1] for r in rows], dtype=np.float64),
        len(index),
        np.array(starts, dtype=np.int32),
        np.array(index, dtype=np.int32),
        np.array(value, dtype=np.float64),
    )


class _Model(Protocol):
    """What the pool needs of its model (:class:`recon_opt.solver.model.ArcModel`)."""

    arcs: CandidateArcs
    arc_col: NDArray[np.int64]
    n_rows: int
    highs: highspy.Highs
    order: Any

    def add_rows(self, rows: list[Row]) -> None: ...


class CutPool:
    """The connectivity rows of one model, in the order of their rows.

    The first rows, added with ``permanent=True`` (one per merged set), are
    never deleted; the cuts after them are the model's last rows while the LP
    cut loop runs.
    """

    def __init__(self, model: _Model, max_idle_rounds: int = 2):
        self.model = model
        self.max_idle = max_idle_rounds
        self.rows: list[int] = []
        self.masks: list[NDArray[np.bool_]] = []
        self.idle: list[int] = []
        self.n_permanent = 0
        self.first_cut_row = model.n_rows
        self.n_added = 0
        """Cuts added so far (deleted ones included)."""

    def __len__(self) -> int:
        return len(self.rows)

    def add(self, cuts: list[Cut], permanent: bool = False) -> None:
        """Add rows ``x(δ⁻(S)) − col ≥ 0`` over the arcs in the model."""
        m = self.model
        arcs = m.arcs
        active = np.nonzero(m.arc_col >= 0)[0]
        rows: list[Row] = []
        for inside, col in cuts:
            enter = active[~inside[arcs.tail[active]] & inside[arcs.head[active]]]
            rows.append((0.0, _INF, [*m.arc_col[enter].tolist(), col], [1.0] * enter.size + [-1.0]))
            self.rows.append(m.n_rows + len(rows) - 1)
            self.masks.append(inside)
            self.idle.append(0)
        m.add_rows(rows)
        if permanent:
            self.n_permanent += len(cuts)
            self.first_cut_row = m.n_rows
        else:
            self.n_added += len(cuts)

    def entries(
        self, tails: NDArray[np.int64], heads: NDArray[np.int64], chunk: int = 2048
    ) -> Iterator[tuple[NDArray[np.int64], NDArray[np.int64]]]:
        """For arcs about to enter the model: (positions among them, rows) of every
        coefficient 1 they get in the pool's rows, in chunks."""
        if not self.rows:
            return
        masks = np.array(self.masks, dtype=bool)
        rows = np.array(self.rows, dtype=np.int64)
        for lo in range(0, tails.size, chunk):
            sl = slice(lo, lo + chunk)
            r, c = np.nonzero(masks[:, heads[sl]] & ~masks[:, tails[sl]])
            yield c + lo, rows[r]

    def drop_idle(self) -> int:
        """Delete the cuts whose slack has been basic for more than ``max_idle`` solves.

        Only rows with a basic slack go, so the basis stays valid.  Returns the
        number of rows deleted.
        """
        m, first = self.model, self.n_permanent
        if m.order is not None:
            raise RuntimeError("cuts are deleted only while the cuts are the model's last rows")
        if first == len(self.rows):
            return 0
        basic = np.asarray(m.highs.getBasis().row_status) == highspy.HighsBasisStatus.kBasic
        idle = np.where(basic[self.first_cut_row : m.n_rows], np.array(self.idle[first:]) + 1, 0)
        drop = np.nonzero(idle > self.max_idle)[0]
        self.idle[first:] = idle.tolist()
        if drop.size == 0:
            return 0
        m.highs.deleteRows(drop.size, (self.first_cut_row + drop).astype(np.int32))
        keep = [*range(first), *(first + np.nonzero(idle <= self.max_idle)[0]).tolist()]
        self.masks = [self.masks[k] for k in keep]
        self.idle = [self.idle[k] for k in keep]
        m.n_rows -= int(drop.size)
        self.rows = [*self.rows[:first], *range(self.first_cut_row, m.n_rows)]
        return int(drop.size)

    def dual_weights(self, row_duals: NDArray[np.float64]) -> NDArray[np.float64]:
        """The duals of the pool's rows."""
        return np.asarray(row_duals)[np.array(self.rows, dtype=np.int64)]
