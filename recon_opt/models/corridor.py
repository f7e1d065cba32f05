"""A corridor across the area: a polyline through cell centres."""

from __future__ import annotations

import math
from dataclasses import dataclass

from recon_opt.models.errors import ReconInputError
from recon_opt.models.grid import Cell

__all__ = ["Corridor"]


@dataclass(frozen=True, slots=True)
class Corridor:
    """A polyline through cell centres from column 0 to column ``n − 1``.

    Parameters
    ----------
    vertices
        The cells whose centres the polyline joins, left end first.
    cells
        Every cell the polyline touches (the union of its segments' supercovers), sorted.
    known_flat_fraction
        Fraction of ``cells`` known to be flat when the corridor was chosen.
    length_m
        Length of the polyline in metres.
    """

    vertices: tuple[Cell, ...]
    cells: tuple[Cell, ...]
    known_flat_fraction: float
    length_m: float

    def __post_init__(self) -> None:
        if not self.vertices:
            raise ReconInputError("a corridor needs at least one vertex")
        if not 0.0 <= self.known_flat_fraction <= 1.0:
            raise ReconInputError(
                f"known_flat_fraction must lie in [0, 1], got {self.known_flat_fraction}"
            )
        if not (math.isfinite(self.length_m) and self.length_m >= 0):
            raise ReconInputError(f"length_m must be finite and >= 0, got {self.length_m}")
