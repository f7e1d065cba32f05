"""Hypotheses: straight segments between anchors that may be clear."""

from __future__ import annotations

import math
from dataclasses import dataclass
from enum import Enum

from recon_opt.models.errors import ReconInputError
from recon_opt.models.grid import Cell

__all__ = ["Hypothesis", "HypothesisStatus"]


class HypothesisStatus(Enum):
    """Where a hypothesis stands given what is known."""

    OPEN = "open"
    """Some cells unknown, none known complex: still to be disproved."""
    CONFIRMED = "confirmed"
    """Every cell known flat: a confirmed segment."""
    DISCARDED = "discarded"
    """It touches a known-complex cell."""


@dataclass(frozen=True, slots=True)
class Hypothesis:
    """The hypothesis that the straight segment between two anchors is clear.

    Parameters
    ----------
    id
        Index of the hypothesis in the set it belongs to.
    a, b
        The anchor cells at its ends, ``a`` in the left (lower-column) layer.
    cells
        Its supercover: every cell whose square the segment meets, sorted.
    status
        Whether it is open, confirmed or discarded.
    weight
        ``1 + β · (known-flat fraction of its cells)`` (SPEC §3).
    """

    id: int
    a: Cell
    b: Cell
    cells: tuple[Cell, ...]
    status: HypothesisStatus
    weight: float

    def __post_init__(self) -> None:
        if self.id < 0:
            raise ReconInputError(f"hypothesis id must be >= 0, got {self.id}")
        if self.a == self.b:
            raise ReconInputError(f"hypothesis {self.id}: ends a and b are the same cell {self.a}")
        if not self.cells:
            raise ReconInputError(f"hypothesis {self.id}: cells must not be empty")
        if self.a not in self.cells or self.b not in self.cells:
            raise ReconInputError(f"hypothesis {self.id}: cells must contain both ends")
        if not (math.isfinite(self.weight) and self.weight > 0):
            raise ReconInputError(
                f"hypothesis {self.id}: weight must be positive and finite, got {self.weight}"
            )
