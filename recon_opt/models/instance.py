"""The planning problem of one phase-2 round: a recon orienteering instance."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from recon_opt.models.errors import ReconInputError
from recon_opt.models.grid import DEFAULT_SIDE_M, Cell
from recon_opt.models.hypothesis import Hypothesis

__all__ = ["ReconInstance", "Waypoint", "cell_centre", "waypoint_id"]


def waypoint_id(cell: Cell) -> str:
    """The stable name of a cell's waypoint, ``wp_r{row}_c{col}``.

    Examples
    --------
    >>> waypoint_id((3, 7))
    'wp_r3_c7'
    """
    return f"wp_r{cell[0]}_c{cell[1]}"


def cell_centre(cell: Cell, n: int, side_m: float = DEFAULT_SIDE_M) -> tuple[float, float]:
    """Centre ``(x, y)`` in metres of a cell: x east from the left edge, y north from the bottom.

    Examples
    --------
    >>> cell_centre((0, 0), 20)
    (50.0, 1950.0)
    """
    size = side_m / n
    return ((cell[1] + 0.5) * size, (n - cell[0] - 0.5) * size)


@dataclass(frozen=True, slots=True)
class Waypoint:
    """A cell centre the vehicle can visit.

    Parameters
    ----------
    id
        Stable name, ``wp_r{row}_c{col}``.
    row, col
        The cell.
    x, y
        Its centre in metres (x east, y north).
    """

    id: str
    row: int
    col: int
    x: float
    y: float

    def __post_init__(self) -> None:
        if not self.id:
            raise ReconInputError("waypoint id must be a non-empty string")
        if self.row < 0 or self.col < 0:
            raise ReconInputError(f"waypoint {self.id}: row and col must be >= 0")
        for name in ("x", "y"):
            value = getattr(self, name)
            if not math.isfinite(value):
                raise ReconInputError(f"waypoint {self.id}: {name} must be finite, got {value}")

    @property
    def cell(self) -> Cell:
        """The waypoint's cell ``(row, col)``."""
        return (self.row, self.col)

    @classmethod
    def of_cell(cls, cell: Cell, n: int, side_m: float = DEFAULT_SIDE_M) -> Waypoint:
        """The waypoint at the centre of ``cell``."""
        x, y = cell_centre(cell, n, side_m)
        return cls(waypoint_id(cell), cell[0], cell[1], x, y)


def _readonly(array: NDArray[np.float64]) -> NDArray[np.float64]:
    array.setflags(write=False)
    return array


@dataclass(frozen=True, slots=True)
class ReconInstance:
    """A recon orienteering instance (SPEC §3–§4).

    Node 0 is the start (the vehicle's cell); node ``i ≥ 1`` is
    ``waypoints[i - 1]``.  A plan is an open path from node 0 through
    distinct waypoints; it is worth ``λ · Σ weight(h)`` over the hypotheses
    it covers, minus its length.

    Parameters
    ----------
    start
        Where the vehicle is.
    waypoints
        The waypoints of interest (unknown cells).
    hypotheses
        The open hypotheses; ``hypotheses[k].id == k``.
    coverage
        ``coverage[i]`` lists the hypotheses that waypoint ``i`` covers
        (finding it complex disproves them), as indices into ``hypotheses``.
    lam
        λ, metres of travel that disproving one unit of hypothesis weight is worth.
    n
        Grid size.
    side_m
        Side of the area in metres; default 2000.
    budget
        Optional bound on the path length in metres; default none.
    beta
        The β used for the weights (recorded for reference); default 1.
    no_fly
        Cells no vehicle may go to (SPEC §10.2); default none. A leg whose straight line
        meets one is valued at the length of its path around them
        (:class:`~recon_opt.models.waters.Waters`).
    """

    start: Waypoint
    waypoints: tuple[Waypoint, ...]
    hypotheses: tuple[Hypothesis, ...]
    coverage: tuple[tuple[int, ...], ...]
    lam: float
    n: int
    side_m: float = DEFAULT_SIDE_M
    budget: float | None = None
    beta: float = 1.0
    no_fly: tuple[Cell, ...] = ()
    distances: NDArray[np.float64] = field(init=False, repr=False, compare=False)
    weights: NDArray[np.float64] = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        if not (math.isfinite(self.lam) and self.lam >= 0):
            raise ReconInputError(f"lam must be finite and >= 0, got {self.lam}")
        if not (math.isfinite(self.beta) and self.beta >= 0):
            raise ReconInputError(f"beta must be finite and >= 0, got {self.beta}")
        if self.budget is not None and not (math.isfinite(self.budget) and self.budget >= 0):
            raise ReconInputError(f"budget must be finite and >= 0, got {self.budget}")
        if self.n < 3:
            raise ReconInputError(f"n must be at least 3, got n={self.n}")
        if len(self.coverage) != len(self.waypoints):
            raise ReconInputError(
                f"coverage has {len(self.coverage)} entries for {len(self.waypoints)} waypoints"
            )
        nodes = (self.start, *self.waypoints)
        ids = [w.id for w in nodes]
        if len(set(ids)) != len(ids):
            dup = next(i for i in ids if ids.count(i) > 1)
            raise ReconInputError(f"waypoint id {dup!r} appears twice (start included)")
        for w in nodes:
            if w.row >= self.n or w.col >= self.n:
                raise ReconInputError(
                    f"waypoint {w.id}: cell {w.cell} is outside the {self.n}x{self.n} grid"
                )
            x, y = cell_centre(w.cell, self.n, self.side_m)
            if abs(x - w.x) > 1e-6 * self.side_m or abs(y - w.y) > 1e-6 * self.side_m:
                raise ReconInputError(
                    f"waypoint {w.id}: (x, y) = ({w.x}, {w.y}) is not its cell centre ({x}, {y})"
                )
        for k, h in enumerate(self.hypotheses):
            if h.id != k:
                raise ReconInputError(f"hypotheses[{k}] has id {h.id}; ids must be 0..H-1 in order")
        n_h = len(self.hypotheses)
        for i, cov in enumerate(self.coverage):
            for k in cov:
                if not 0 <= k < n_h:
                    raise ReconInputError(
                        f"coverage[{i}] names hypothesis {k}, but there are {n_h} hypotheses"
                    )
            if len(set(cov)) != len(cov):
                raise ReconInputError(f"coverage[{i}] lists a hypothesis twice")
        object.__setattr__(self, "distances", _readonly(self.leg_lengths([w.cell for w in nodes])))
        weights = np.array([h.weight for h in self.hypotheses], dtype=np.float64)
        object.__setattr__(self, "weights", _readonly(weights))

    def leg_lengths(self, cells: Sequence[Cell]) -> NDArray[np.float64]:
        """The leg lengths in metres between every two of ``cells`` (the nodes' for
        :attr:`distances`): straight, or around the no-fly cells.

        Raises
        ------
        ReconInputError
            If a no-fly cell is off the grid, or one of ``cells`` is no-fly.
        """
        if not self.no_fly:
            xy = np.array([cell_centre(c, self.n, self.side_m) for c in cells], dtype=np.float64)
            out: NDArray[np.float64] = np.sqrt(((xy[:, None, :] - xy[None, :, :]) ** 2).sum(2))
            return out
        from recon_opt.models.waters import Waters

        mask = np.zeros((self.n, self.n), dtype=bool)
        for r, c in self.no_fly:
            if not (0 <= r < self.n and 0 <= c < self.n):
                raise ReconInputError(f"no-fly cell {(r, c)} is outside the {self.n}x{self.n} grid")
            mask[r, c] = True
        for cell in cells:
            if mask[cell]:
                raise ReconInputError(f"cell {cell} is no-fly: no leg goes there")
        return Waters.of(mask, self.n).distances(cells) * (self.side_m / self.n)

    @property
    def nodes(self) -> tuple[Waypoint, ...]:
        """The start followed by the waypoints: node ``i`` is ``nodes[i]``."""
        return (self.start, *self.waypoints)

    @property
    def n_waypoints(self) -> int:
        """Number of waypoints, the start excluded."""
        return len(self.waypoints)

    @property
    def cell_m(self) -> float:
        """Side of one cell in metres."""
        return self.side_m / self.n

    def covered_by(self, node: int) -> tuple[int, ...]:
        """Hypotheses that node ``node`` covers (none for the start, node 0)."""
        return () if node == 0 else self.coverage[node - 1]

    def reward(self, node: int) -> float:
        """``rewardof(w) = λ · Σ_{h ∈ H(w)} weight(h)`` of node ``node``."""
        cov = self.covered_by(node)
        return float(self.lam * self.weights[list(cov)].sum()) if cov else 0.0

    def mf(self, v: int, w: int) -> float:
        """Decay factor ``mf(v, w) = 1 − weight(H(v) ∩ H(w)) / weight(H(w))``; ``mf(w, w) = 0``."""
        if v == w:
            return 0.0
        hw = self.covered_by(w)
        total = float(self.weights[list(hw)].sum()) if hw else 0.0
        if total == 0.0:
            return 1.0
        common = set(self.covered_by(v)).intersection(hw)
        shared = float(self.weights[list(common)].sum()) if common else 0.0
        return 1.0 - shared / total

    @property
    def total_reward(self) -> float:
        """λ times the total weight of the hypotheses that some waypoint covers."""
        covered = sorted({k for cov in self.coverage for k in cov})
        return float(self.lam * self.weights[covered].sum()) if covered else 0.0

    def node_index(self, waypoint_id: str) -> int:
        """The node index of the waypoint named ``waypoint_id``."""
        for i, w in enumerate(self.nodes):
            if w.id == waypoint_id:
                return i
        raise ReconInputError(f"unknown waypoint id {waypoint_id!r}")
