"""Anchor layers: which known-flat cells hypotheses may join."""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

from recon_opt.models.errors import ReconInputError
from recon_opt.models.grid import Cell, Knowledge

__all__ = ["AnchorLayers", "anchor_spacing"]


def anchor_spacing(spacing_m: float | None, cell_m: float) -> int:
    """Anchors ``spacing_m`` metres apart as a number of cells (at least 1); None: every cell.

    Examples
    --------
    >>> anchor_spacing(100.0, 100.0), anchor_spacing(100.0, 40.0), anchor_spacing(None, 40.0)
    (1, 2, 1)
    """
    if spacing_m is None:
        return 1
    if isinstance(spacing_m, bool) or not (
        isinstance(spacing_m, int | float) and math.isfinite(spacing_m) and spacing_m > 0
    ):
        raise ReconInputError(
            f"anchor spacing must be a finite number of metres > 0, got {spacing_m!r}"
        )
    # a spacing longer than any grid keeps only a run's ends; the cap keeps floor() finite
    return max(1, math.floor(min(spacing_m / cell_m, 2.0**31) + 1e-9))


@dataclass(frozen=True, slots=True)
class AnchorLayers:
    """The survey columns and the anchors found between them (SPEC §3).

    Every known-flat cell of a *survey column* is an anchor of that
    column's layer.  A waypoint found flat during a plan is a *discovered*
    anchor; it belongs to the gap between the two survey columns around it
    (for the initial layers, "the layer of its half"), and its neighbouring
    layers are those two columns.

    Parameters
    ----------
    n
        Grid size.
    survey_columns
        Fully surveyed columns, increasing; they must include 0 and ``n − 1``.
    discovered
        Cells found flat as plan waypoints.
    spacing
        A survey column's anchors along each run of its known-flat cells: the run's first
        cell, every ``spacing``-th after it, and its last; default 1, every cell.  On fine grids
        a spacing of a swath's width in cells keeps the hypotheses (pairs of anchors) and the
        waypoints (their crossings) as many as over 100 m cells.

    Examples
    --------
    >>> layers = AnchorLayers.initial(20)
    >>> layers.survey_columns
    (0, 10, 19)
    >>> layers.layer_of((4, 3))
    'gap 0-10'
    """

    n: int
    survey_columns: tuple[int, ...]
    discovered: frozenset[Cell] = frozenset()
    spacing: int = 1

    def __post_init__(self) -> None:
        cols = self.survey_columns
        if list(cols) != sorted(set(cols)):
            raise ReconInputError(f"survey_columns must be strictly increasing, got {cols}")
        if not cols or cols[0] != 0 or cols[-1] != self.n - 1:
            raise ReconInputError(f"survey_columns must include 0 and n-1={self.n - 1}, got {cols}")
        for r, c in self.discovered:
            if not (0 <= r < self.n and 0 <= c < self.n):
                raise ReconInputError(f"discovered anchor {(r, c)} is outside the grid")
        s = self.spacing
        if isinstance(s, bool) or not isinstance(s, int) or s < 1:
            raise ReconInputError(f"anchor spacing must be a whole number of cells >= 1, got {s!r}")

    @classmethod
    def initial(cls, n: int, spacing: int = 1) -> AnchorLayers:
        """The layers after the lawnmower: columns 0, ``n // 2`` and ``n − 1``, with anchors
        ``spacing`` cells apart along runs of flat cells."""
        if n < 3:
            raise ReconInputError(f"n must be at least 3, got n={n}")
        return cls(n, (0, n // 2, n - 1), spacing=spacing)

    def with_anchor(self, cell: Cell) -> AnchorLayers:
        """A copy in which ``cell`` (found flat) is a discovered anchor."""
        return replace(self, discovered=self.discovered | {cell})

    def with_survey_column(self, col: int) -> AnchorLayers:
        """A copy with ``col`` added to the survey columns."""
        if not 0 <= col < self.n:
            raise ReconInputError(f"survey column {col} is outside 0..{self.n - 1}")
        return replace(self, survey_columns=tuple(sorted({*self.survey_columns, col})))

    def gap_of(self, col: int) -> int | None:
        """Index ``i`` of the gap ``survey_columns[i] < col < survey_columns[i+1]``, or None."""
        cols = self.survey_columns
        for i in range(len(cols) - 1):
            if cols[i] < col < cols[i + 1]:
                return i
        return None

    def layer_of(self, cell: Cell) -> str:
        """Name of the layer a cell belongs to: ``'col 10'`` or ``'gap 0-10'``."""
        gap = self.gap_of(cell[1])
        if gap is None:
            return f"col {cell[1]}"
        return f"gap {self.survey_columns[gap]}-{self.survey_columns[gap + 1]}"

    def column_anchors(self, knowledge: Knowledge, col: int) -> tuple[Cell, ...]:
        """The anchors of survey column ``col``, top to bottom: its known-flat cells, along
        each run of them the first, every ``spacing``-th after it and the last."""
        flat = knowledge.known_flat
        rows = [r for r in range(self.n) if flat[r, col]]
        if self.spacing > 1:
            kept, start = [], 0
            for k, r in enumerate(rows):
                if k == 0 or rows[k - 1] != r - 1:
                    start = r
                last = k == len(rows) - 1 or rows[k + 1] != r + 1
                if last or (r - start) % self.spacing == 0:
                    kept.append(r)
            rows = kept
        return tuple((r, col) for r in rows)

    def gap_anchors(self, knowledge: Knowledge, gap: int) -> tuple[Cell, ...]:
        """Known-flat discovered anchors inside gap ``gap``, sorted."""
        flat = knowledge.known_flat
        return tuple(sorted(c for c in self.discovered if flat[c] and self.gap_of(c[1]) == gap))

    def anchors_by_layer(self, knowledge: Knowledge) -> dict[str, tuple[Cell, ...]]:
        """Every layer, left to right, with its anchors."""
        if knowledge.n != self.n:
            raise ReconInputError(f"knowledge has n={knowledge.n}, layers have n={self.n}")
        out: dict[str, tuple[Cell, ...]] = {}
        cols = self.survey_columns
        for i, col in enumerate(cols):
            out[f"col {col}"] = self.column_anchors(knowledge, col)
            if i + 1 < len(cols):
                gap = self.gap_anchors(knowledge, i)
                if gap:
                    out[f"gap {col}-{cols[i + 1]}"] = gap
        return out

    def anchors(self, knowledge: Knowledge) -> frozenset[Cell]:
        """All anchors."""
        return frozenset(c for cells in self.anchors_by_layer(knowledge).values() for c in cells)
