"""Corridors in the general world (SPEC §9.4): their risk, the safest one, and the decisions.

A corridor is a 4-connected chain of cells from column 0 to column n − 1. Its risk, the chance
that it holds at least one undetected mine, is ``1 − Π (1 − m_c)`` over its cells, the cells
independent given their evidence. The safest corridor minimises ``Σ −log(1 − m_c)``: a shortest
path with weights on the cells, found exactly by Dijkstra's algorithm (ties: fewest cells). A
cell where a pass reported a mine is never part of a corridor.

A mission accepts a corridor when its risk is at most ``r*`` and every one of its cells has been
passed over: evidence inferred from neighbours never certifies a cell on its own (a route must be
surveyed to be declared clear). It proves that no corridor can reach ``r*`` when even the best
outcome of the passes each cell has left under the cap (``K`` = the cap less its passes so far;
each cell's most favourable readings and no detection) leaves the safest corridor above ``r*``;
the cells that stay above it then separate column 0 from column n − 1, the two-class barrier
proof generalised.

The mission holds a simpler view of each cell (:func:`cell_verdicts`): cleared, blocked or
undecided, at the clear level ``τ`` of :meth:`~recon_opt.models.sensor.Sensing.clear_level`; the
two-class loop runs on that view.

With two classes, a perfect sensor and mines exactly on the complex cells, each seen cell has
``m_c`` 0 or 1, so a corridor is accepted exactly when every cell of it is seen flat, and no
corridor can be reached exactly when the cells not seen complex do not connect the sides.
"""

from __future__ import annotations

import heapq
import itertools
import math
from collections.abc import Iterable
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from recon_opt.models import Cell, CellState, ReconInputError
from recon_opt.models.classes import N_CLASSES
from recon_opt.models.evidence import Evidence
from recon_opt.models.sensor import Sensing, Sensor
from recon_opt.world.posterior import Posterior

__all__ = [
    "RiskCorridor",
    "RiskDecision",
    "best_case_mine",
    "cell_verdicts",
    "cheapest_chain",
    "corridor_risk",
    "decide",
    "safest_corridor",
]


def corridor_risk(cells: Iterable[Cell], mine: NDArray[np.float64]) -> float:
    """``1 − Π (1 − m_c)`` over the cells: the chance that at least one holds a mine.

    Examples
    --------
    >>> import numpy as np
    >>> round(corridor_risk([(0, 0), (0, 1)], np.array([[0.1, 0.2], [0, 0]])), 12)
    0.28
    """
    m = np.array([float(mine[r, c]) for r, c in cells])
    return float(-np.expm1(np.log1p(-m).sum())) + 0.0 if m.size else 0.0  # + 0.0: no −0


@dataclass(frozen=True, slots=True)
class RiskCorridor:
    """A corridor, its risk and how many of its cells no pass has seen."""

    cells: tuple[Cell, ...]
    risk: float
    unseen: int

    @property
    def certified(self) -> bool:
        """Whether every cell of it has been seen (a condition of acceptance)."""
        return self.unseen == 0


def _cost(mine: NDArray[np.float64], blocked: NDArray[np.bool_]) -> NDArray[np.float64]:
    with np.errstate(divide="ignore"):
        cost: NDArray[np.float64] = -np.log1p(-np.clip(mine, 0.0, 1.0))
    cost[blocked | (mine >= 1.0)] = math.inf
    return cost


def cheapest_chain(
    cost: NDArray[np.float64], entry: NDArray[np.float64] | None = None
) -> tuple[Cell, ...] | None:
    """The 4-connected chain of cells from column 0 to column n − 1 of least total ``cost``
    (infinite: no way through) plus ``entry[r]`` for starting at row ``r`` of column 0 (default
    nothing), ties broken by fewer cells; None if there is none. Exact: Dijkstra from every cell
    of column 0."""
    n = cost.shape[0]
    best: dict[Cell, tuple[float, int]] = {}
    prev: dict[Cell, Cell | None] = {}
    heap: list[tuple[float, int, Cell, Cell | None]] = []
    for r in range(n):
        if math.isfinite(cost[r, 0]):
            start = float(cost[r, 0]) + (0.0 if entry is None else float(entry[r]))
            heapq.heappush(heap, (start, 1, (r, 0), None))
    done: set[Cell] = set()
    while heap:
        w, k, cell, parent = heapq.heappop(heap)
        if cell in done:
            continue
        done.add(cell)
        prev[cell] = parent
        if cell[1] == n - 1:
            path = [cell]
            while (p := prev[path[-1]]) is not None:
                path.append(p)
            return tuple(reversed(path))
        r, c = cell
        for nxt in ((r - 1, c), (r + 1, c), (r, c - 1), (r, c + 1)):
            if 0 <= nxt[0] < n and 0 <= nxt[1] < n and nxt not in done:
                step = cost[nxt]
                if math.isfinite(step) and (w + step, k + 1) < best.get(nxt, (math.inf, 0)):
                    best[nxt] = (w + step, k + 1)
                    heapq.heappush(heap, (w + step, k + 1, nxt, cell))
    return None


def safest_corridor(
    mine: NDArray[np.float64], blocked: NDArray[np.bool_], seen: NDArray[np.bool_] | None = None
) -> RiskCorridor | None:
    """The corridor of least risk through cells not ``blocked``, or None if every chain from
    column 0 to column n − 1 meets a blocked cell or a certain mine: :func:`cheapest_chain` on
    the cells' costs ``−log(1 − m_c)``."""
    m = np.asarray(mine, dtype=float)
    path = cheapest_chain(_cost(m, np.asarray(blocked, dtype=bool)))
    if path is None:
        return None
    unseen = 0 if seen is None else sum(1 for cell in path if not seen[cell])
    return RiskCorridor(path, corridor_risk(path, m), unseen)


def _compositions(cap: int) -> NDArray[np.int64]:
    """Every count of readings per class over at most ``cap`` passes, shape ``(k, 4)``."""
    rows = [
        counts
        for total in range(cap + 1)
        for counts in itertools.product(range(total + 1), repeat=N_CLASSES)
        if sum(counts) == total
    ]
    return np.array(rows, dtype=np.int64)


def best_case_mine(
    posterior: Posterior, sensor: Sensor, more: int | NDArray[np.int_]
) -> NDArray[np.float64]:
    """Per cell, the least ``m_c`` that at most ``more`` more passes (one number, or one per
    cell) can leave: over every count of class readings, with no detection, from the posterior
    as it stands."""
    more_arr = np.broadcast_to(np.asarray(more), posterior.mine.shape)
    if not np.issubdtype(more_arr.dtype, np.integer) or (more_arr < 0).any():
        raise ReconInputError(f"more passes must be whole numbers >= 0, got {more!r}")
    comps = _compositions(int(more_arr.max()))  # (k, 4) counts of readings j
    passes = comps.sum(axis=1)[:, None]  # (k, 1)
    with np.errstate(divide="ignore", invalid="ignore"):
        counts = comps[:, None, :]
        safe = np.where(counts > 0, counts * np.log(sensor.confusion)[None], 0.0).sum(axis=2)
        log_mine = safe + np.where(passes > 0, passes * np.log1p(-sensor.detection)[None], 0.0)
        log_none = safe + np.where(passes > 0, passes * np.log1p(-sensor.false_alarm)[None], 0.0)
        joint = posterior.joint  # (n, n, i, z)
        mine = joint[..., 1] @ np.exp(log_mine).T
        none = joint[..., 0] @ np.exp(log_none).T
        ratio = np.where(mine + none > 0, mine / (mine + none), np.inf)
    ratio[passes[:, 0][None, None, :] > more_arr[..., None]] = np.inf
    out: NDArray[np.float64] = ratio.min(axis=2)
    return out


def cell_verdicts(
    posterior: Posterior, evidence: Evidence, sensing: Sensing, cells: Iterable[Cell]
) -> dict[Cell, CellState]:
    """What the mission holds of each of ``cells`` now: cleared (``FLAT``: no mine reported and
    ``m_c`` at most the clear level ``τ``), blocked (``COMPLEX``: a mine reported, or not even
    the most favourable passes left under the cap can bring ``m_c`` to ``τ``), or undecided
    (``UNKNOWN``: look again).

    With a perfect sensor and today's mines one look decides: flat cells are cleared, complex
    ones blocked.
    """
    tau = sensing.clear_level(evidence.n)
    cells = list(cells)
    more = np.maximum(sensing.pass_cap - evidence.passes, 0)
    best = best_case_mine(posterior, sensing.sensor, more)
    mine, detected = posterior.mine, evidence.detected
    out = {}
    for cell in cells:
        if detected[cell] or best[cell] > tau:
            out[cell] = CellState.COMPLEX
        elif mine[cell] <= tau:
            out[cell] = CellState.FLAT
        else:
            out[cell] = CellState.UNKNOWN
    return out


@dataclass(frozen=True, slots=True)
class RiskDecision:
    """Where the mission stands: a corridor to accept, the proof that none can reach ``r*``,
    or neither yet.

    ``safest`` is the safest corridor on what is known (None if none remains); ``best_case``
    the risk that the most favourable ``K`` more passes could bring the safest corridor to (1
    if every corridor meets a cell where a mine was reported).
    """

    max_risk: float
    safest: RiskCorridor | None
    best_case: float

    @property
    def accepted(self) -> bool:
        """The safest corridor is at or below ``r*`` and every cell of it seen."""
        return (
            self.safest is not None and self.safest.certified and self.safest.risk <= self.max_risk
        )

    @property
    def no_corridor(self) -> bool:
        """No corridor can reach ``r*``, even after the most favourable passes."""
        return self.best_case > self.max_risk

    @property
    def decided(self) -> bool:
        """Either of the two decisions."""
        return self.accepted or self.no_corridor


def decide(
    posterior: Posterior,
    evidence: Evidence,
    sensing: Sensing,
    no_fly: NDArray[np.bool_] | None = None,
) -> RiskDecision:
    """The safest corridor, and whether it is accepted or no corridor can reach ``r*`` within
    the passes left under the cap; no corridor passes a cell of ``no_fly``."""
    blocked = evidence.detected if no_fly is None else evidence.detected | no_fly
    safest = safest_corridor(posterior.mine, blocked, evidence.seen)
    more = np.maximum(sensing.pass_cap - evidence.passes, 0)
    optimistic = safest_corridor(best_case_mine(posterior, sensing.sensor, more), blocked)
    return RiskDecision(sensing.max_risk, safest, 1.0 if optimistic is None else optimistic.risk)
