"""The general seabed of SPEC §9: four seabed classes, and the mines the cells hold."""

from __future__ import annotations

import math
from dataclasses import dataclass
from enum import IntEnum

import numpy as np
from numpy.typing import NDArray

from recon_opt.models.errors import ReconInputError
from recon_opt.models.grid import DEFAULT_SIDE_M, Cell, Seabed, frozen_array

__all__ = [
    "CLASS_SYMBOLS",
    "N_CLASSES",
    "TODAYS_MINES",
    "MinedSeabed",
    "SeabedClass",
    "check_class_vector",
]


class SeabedClass(IntEnum):
    """A cell's seabed class, from the most benign to the most cluttered (SPEC §9.1)."""

    FLAT = 0
    RIPPLED = 1
    MIXED = 2
    COMPLEX = 3


N_CLASSES = len(SeabedClass)

CLASS_SYMBOLS = ".~+#"
"""One map symbol per class, in the order of :class:`SeabedClass`."""

TODAYS_MINES = (0.0, 0.0, 0.0, 1.0)
"""The mine densities of SPEC §9.6's special case: no flat cell holds one, every complex cell is
counted as holding one (unsafe)."""


def check_class_vector(values: object, name: str, total: float | None = None) -> tuple[float, ...]:
    """Four finite numbers in [0, 1], one per class, summing to ``total`` (within 1e-9) if given.

    Examples
    --------
    >>> check_class_vector([0.5, 0, 0, 0.5], "fractions", total=1.0)
    (0.5, 0.0, 0.0, 0.5)
    >>> check_class_vector([0.5, 0.2], "fractions")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    recon_opt.models.errors.ReconInputError: fractions must hold 4 numbers (...), got 2
    """
    if isinstance(values, str) or not hasattr(values, "__len__"):
        raise ReconInputError(f"{name} must be a list of 4 numbers, got {values!r}")
    items = list(values)  # type: ignore[call-overload]
    if len(items) != N_CLASSES:
        raise ReconInputError(
            f"{name} must hold 4 numbers (flat, rippled, mixed, complex), got {len(items)}"
        )
    out = []
    for cls, v in zip(SeabedClass, items, strict=True):
        ok = isinstance(v, int | float) and not isinstance(v, bool)
        if not (ok and math.isfinite(v) and 0.0 <= v <= 1.0):
            raise ReconInputError(
                f"{name}: the {cls.name.lower()} value must lie in [0, 1], got {v!r}"
            )
        out.append(float(v))
    if total is not None and abs(sum(out) - total) > 1e-9:
        raise ReconInputError(f"{name} must sum to {total:g}, got {sum(out):.12g}")
    return tuple(out)


@dataclass(frozen=True, slots=True, eq=False)
class MinedSeabed:
    """Ground truth of the general world: a class per cell and whether it holds a mine.

    Parameters
    ----------
    classes
        Integer array of shape ``(n, n)`` of :class:`SeabedClass` values.
    mines
        Boolean array of the same shape; ``True`` where a mine lies.
    side_m
        Side of the square area in metres; default 2000.
    no_fly
        Boolean array of the same shape, ``True`` where no vehicle may go (an exclusion
        zone's cells, SPEC §10.2), each of them complex; default None: none.

    Examples
    --------
    >>> import numpy as np
    >>> sb = MinedSeabed(np.array([[0, 1, 3]] * 3), np.zeros((3, 3), dtype=bool))
    >>> sb.to_ascii().splitlines()[0], sb.seabed.flat[0].tolist()
    ('.~#', [True, False, False])
    """

    classes: NDArray[np.int8]
    mines: NDArray[np.bool_]
    side_m: float = DEFAULT_SIDE_M
    no_fly: NDArray[np.bool_] | None = None

    def __post_init__(self) -> None:
        arr = np.asarray(self.classes)
        if arr.ndim != 2 or arr.shape[0] != arr.shape[1] or arr.shape[0] < 3:
            raise ReconInputError(f"classes must be a square array, n >= 3, got shape {arr.shape}")
        if not np.issubdtype(arr.dtype, np.integer):
            raise ReconInputError(f"classes must be an integer array, got dtype {arr.dtype}")
        bad = (arr < 0) | (arr >= N_CLASSES)
        if bad.any():
            r, c = (int(v) for v in np.argwhere(bad)[0])
            raise ReconInputError(f"classes[{r}, {c}] = {arr[r, c]} is not a class (0–3)")
        mines = np.asarray(self.mines)
        if mines.shape != arr.shape or mines.dtype != np.bool_:
            raise ReconInputError(
                f"mines must be a boolean array of shape {arr.shape}, got {mines.dtype} "
                f"of shape {mines.shape}"
            )
        zones = Seabed(arr == SeabedClass.FLAT, self.side_m, self.no_fly).no_fly  # checks them
        assert zones is not None
        if (arr[zones] != SeabedClass.COMPLEX).any():
            r, c = (int(v) for v in np.argwhere(zones & (arr != SeabedClass.COMPLEX))[0])
            raise ReconInputError(f"cell ({r}, {c}) is no-fly: its class must be complex")
        object.__setattr__(self, "classes", frozen_array(arr, np.int8))
        object.__setattr__(self, "mines", frozen_array(mines))
        object.__setattr__(self, "no_fly", zones)

    @property
    def n(self) -> int:
        """Number of cells along each side."""
        return int(self.classes.shape[0])

    @property
    def cell_m(self) -> float:
        """Side of one cell in metres."""
        return self.side_m / self.n

    @property
    def seabed(self) -> Seabed:
        """The two-class seabed of SPEC §1: flat where the class is flat (its no-fly cells as
        this one's)."""
        return Seabed(np.asarray(self.classes == SeabedClass.FLAT), self.side_m, self.no_fly)

    @property
    def no_fly_cells(self) -> tuple[Cell, ...]:
        """The cells no vehicle may go to, in row-major order."""
        return self.seabed.no_fly_cells

    def fractions(self) -> tuple[float, float, float, float]:
        """The fraction of cells of each class."""
        counts = np.bincount(self.classes.ravel(), minlength=N_CLASSES) / self.classes.size
        return (float(counts[0]), float(counts[1]), float(counts[2]), float(counts[3]))

    def mine_cells(self) -> list[Cell]:
        """The cells that hold a mine, in row-major order."""
        return [(int(r), int(c)) for r, c in np.argwhere(self.mines)]

    def to_ascii(self) -> str:
        """The classes as text, one symbol per class (``.~+#``, ``X`` a no-fly cell), one row
        per line."""
        assert self.no_fly is not None
        return "\n".join(
            "".join("X" if z else CLASS_SYMBOLS[v] for v, z in zip(row, zones, strict=True))
            for row, zones in zip(self.classes, self.no_fly, strict=True)
        )

    def mines_ascii(self) -> str:
        """The mines as text: ``*`` a mine, ``.`` none, one row per line."""
        return "\n".join("".join("*" if v else "." for v in row) for row in self.mines)

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, MinedSeabed):
            return NotImplemented
        return (
            self.side_m == other.side_m
            and np.array_equal(self.classes, other.classes)
            and np.array_equal(self.mines, other.mines)
            and np.array_equal(self.no_fly, other.no_fly)  # type: ignore[arg-type]
        )

    def __hash__(self) -> int:
        assert self.no_fly is not None
        return hash(
            (self.side_m, self.classes.tobytes(), self.mines.tobytes(), self.no_fly.tobytes())
        )
