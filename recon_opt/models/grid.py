"""The seabed (ground truth) and what the vehicle knows of it."""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass, field
from enum import IntEnum
from functools import lru_cache
from typing import Any

import numpy as np
from numpy.typing import NDArray

from recon_opt.models.errors import ReconInputError

__all__ = [
    "DEFAULT_SIDE_M",
    "Cell",
    "CellState",
    "Knowledge",
    "Seabed",
    "cut_off",
    "frozen_array",
    "launch_cell",
    "supercover",
]

Cell = tuple[int, int]
"""A grid cell as ``(row, col)``; row 0 is the top edge, col 0 the left edge."""

DEFAULT_SIDE_M = 2000.0
"""Side of the square area in metres (SPEC §1)."""


class CellState(IntEnum):
    """What the vehicle knows of one cell."""

    UNKNOWN = 0
    FLAT = 1
    COMPLEX = 2


_STATE_CHARS = {CellState.UNKNOWN: "?", CellState.FLAT: ".", CellState.COMPLEX: "#"}


def _check_side(side_m: float) -> None:
    if not (isinstance(side_m, int | float) and math.isfinite(side_m) and side_m > 0):
        raise ReconInputError(f"side_m must be a positive finite number of metres, got {side_m!r}")


def frozen_array(array: object, dtype: type | None = None) -> NDArray[Any]:
    """A read-only copy of ``array`` (cast to ``dtype`` if given): the arrays every frozen value
    object holds."""
    out: NDArray[Any] = np.array(array, dtype=dtype, copy=True)
    out.setflags(write=False)
    return out


@dataclass(frozen=True, slots=True, eq=False)
class Seabed:
    """Ground truth: which cells of the ``n × n`` grid are flat.

    Parameters
    ----------
    flat
        Boolean array of shape ``(n, n)``; ``True`` where the seabed is flat.
        It is copied and made read-only.
    side_m
        Side of the square area in metres; default 2000, so a 20 × 20 grid
        has 100 m cells.
    no_fly
        Boolean array of the same shape, ``True`` where no vehicle may go (a cell an exclusion
        zone touches, SPEC §10.2); such a cell is never flat: it is no part of a corridor.
        Default None: every cell may be flown.

    Examples
    --------
    >>> import numpy as np
    >>> sb = Seabed(np.ones((3, 3), dtype=bool))
    >>> sb.n, sb.cell_m, sb.no_fly_cells
    (3, 666.666..., ())
    """

    flat: NDArray[np.bool_]
    side_m: float = DEFAULT_SIDE_M
    no_fly: NDArray[np.bool_] | None = None

    def __post_init__(self) -> None:
        arr = np.asarray(self.flat)
        if arr.ndim != 2 or arr.shape[0] != arr.shape[1]:
            raise ReconInputError(f"flat must be a square 2-D array, got shape {arr.shape}")
        if arr.shape[0] < 3:
            raise ReconInputError(f"n must be at least 3, got n={arr.shape[0]}")
        if arr.dtype != np.bool_:
            raise ReconInputError(f"flat must be a boolean array, got dtype {arr.dtype}")
        _check_side(self.side_m)
        object.__setattr__(self, "flat", frozen_array(arr))
        zones = np.zeros(arr.shape, dtype=bool) if self.no_fly is None else np.asarray(self.no_fly)
        if zones.shape != arr.shape or zones.dtype != np.bool_:
            raise ReconInputError(
                f"no_fly must be a boolean array of shape {arr.shape}, got {zones.dtype} "
                f"of shape {zones.shape}"
            )
        if (zones & arr).any():
            r, c = (int(v) for v in np.argwhere(zones & arr)[0])
            raise ReconInputError(f"cell ({r}, {c}) is no-fly and flat: a no-fly cell is complex")
        object.__setattr__(self, "no_fly", frozen_array(zones))
        if zones.any():
            _check_reachable(zones)

    @property
    def n(self) -> int:
        """Number of cells along each side."""
        return int(self.flat.shape[0])

    @property
    def cell_m(self) -> float:
        """Side of one cell in metres."""
        return self.side_m / self.n

    @property
    def flat_fraction(self) -> float:
        """Fraction of cells that are flat."""
        return float(self.flat.mean())

    def is_flat(self, cell: Cell) -> bool:
        """Whether ``cell`` is flat in truth."""
        return bool(self.flat[cell])

    @property
    def no_fly_cells(self) -> tuple[Cell, ...]:
        """The cells no vehicle may go to, in row-major order."""
        assert self.no_fly is not None  # made an array by __post_init__
        return tuple((int(r), int(c)) for r, c in np.argwhere(self.no_fly))

    def to_ascii(self) -> str:
        """The map as text: ``.`` flat, ``#`` complex, ``X`` no-fly, one row per line."""
        assert self.no_fly is not None
        return "\n".join(
            "".join("X" if z else "." if v else "#" for v, z in zip(row, zones, strict=True))
            for row, zones in zip(self.flat, self.no_fly, strict=True)
        )

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Seabed):
            return NotImplemented
        return (
            self.side_m == other.side_m
            and np.array_equal(self.flat, other.flat)
            and np.array_equal(self.no_fly, other.no_fly)  # type: ignore[arg-type]
        )

    def __hash__(self) -> int:
        assert self.no_fly is not None
        return hash((self.side_m, self.flat.tobytes(), self.no_fly.tobytes(), self.n))


def launch_cell(no_fly: NDArray[np.bool_] | None) -> Cell:
    """Where a vehicle is launched: the first free cell of column 0 from the top (the phase-1
    lawnmower's start), cell (0, 0) in open waters.

    Raises
    ------
    ReconInputError
        If every cell of column 0 is no-fly.

    Examples
    --------
    >>> launch_cell(np.array([[True, False], [False, False]]))
    (1, 0)
    >>> launch_cell(None)
    (0, 0)
    """
    if no_fly is None:
        return (0, 0)
    free = np.flatnonzero(~np.asarray(no_fly)[:, 0])
    if free.size == 0:
        raise ReconInputError(
            "every cell of column 0 is no-fly: a vehicle is launched in free water there"
        )
    return (int(free[0]), 0)


def cut_off(no_fly: NDArray[np.bool_]) -> NDArray[np.bool_]:
    """The free cells that ``no_fly`` cuts off from the launch cell (:func:`launch_cell`):
    those no 4-connected path of free cells joins to it."""
    from scipy.ndimage import label

    labels, _ = label(~no_fly)
    cut: NDArray[np.bool_] = (labels != labels[launch_cell(no_fly)]) & ~no_fly
    return cut


def _check_reachable(no_fly: NDArray[np.bool_]) -> None:
    """Refuse no-fly cells that cut free cells off from the launch cell: a vehicle could never
    reach them."""
    cut = cut_off(no_fly)
    if cut.any():
        r, c = (int(v) for v in np.argwhere(cut)[0])
        raise ReconInputError(
            f"the no-fly cells cut the area in two: {int(cut.sum())} free cells, the first "
            f"({r}, {c}), cannot be reached from the launch cell {launch_cell(no_fly)}"
        )


@dataclass(frozen=True, slots=True, eq=False)
class Knowledge:
    """What the vehicle knows: one :class:`CellState` per cell.

    Parameters
    ----------
    state
        Integer array of shape ``(n, n)`` holding :class:`CellState` values.
    side_m
        Side of the square area in metres; default 2000.
    """

    state: NDArray[np.int8]
    side_m: float = DEFAULT_SIDE_M
    _counts: tuple[int, int, int] = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        arr = np.asarray(self.state)
        if arr.ndim != 2 or arr.shape[0] != arr.shape[1]:
            raise ReconInputError(f"state must be a square 2-D array, got shape {arr.shape}")
        if arr.shape[0] < 3:
            raise ReconInputError(f"n must be at least 3, got n={arr.shape[0]}")
        if not np.issubdtype(arr.dtype, np.integer):
            raise ReconInputError(f"state must be an integer array, got dtype {arr.dtype}")
        bad = ~np.isin(arr, [int(s) for s in CellState])
        if bad.any():
            r, c = (int(v) for v in np.argwhere(bad)[0])
            raise ReconInputError(f"state[{r}, {c}] = {arr[r, c]} is not a CellState (0, 1, 2)")
        _check_side(self.side_m)
        object.__setattr__(self, "state", frozen_array(arr, np.int8))
        counts = np.bincount(self.state.ravel(), minlength=3)
        object.__setattr__(self, "_counts", (int(counts[0]), int(counts[1]), int(counts[2])))

    @classmethod
    def unknown(cls, n: int, side_m: float = DEFAULT_SIDE_M) -> Knowledge:
        """A grid of ``n × n`` unknown cells."""
        if not isinstance(n, int) or n < 3:
            raise ReconInputError(f"n must be an integer of at least 3, got n={n!r}")
        return cls(np.zeros((n, n), dtype=np.int8), side_m)

    @property
    def n(self) -> int:
        """Number of cells along each side."""
        return int(self.state.shape[0])

    @property
    def cell_m(self) -> float:
        """Side of one cell in metres."""
        return self.side_m / self.n

    @property
    def known_flat(self) -> NDArray[np.bool_]:
        """Boolean mask of the cells known to be flat."""
        return np.asarray(self.state == CellState.FLAT)

    @property
    def known_complex(self) -> NDArray[np.bool_]:
        """Boolean mask of the cells known to be complex."""
        return np.asarray(self.state == CellState.COMPLEX)

    @property
    def unknown_mask(self) -> NDArray[np.bool_]:
        """Boolean mask of the cells not yet observed."""
        return np.asarray(self.state == CellState.UNKNOWN)

    @property
    def observed_fraction(self) -> float:
        """Fraction of the area that has been observed."""
        return 1.0 - self._counts[0] / self.state.size

    def at(self, cell: Cell) -> CellState:
        """The state of one cell."""
        return CellState(int(self.state[cell]))

    def observe(self, cells: Iterable[Cell], seabed: Seabed) -> Knowledge:
        """A copy in which ``cells`` take their true state from ``seabed``."""
        if seabed.n != self.n:
            raise ReconInputError(f"seabed has n={seabed.n} but knowledge has n={self.n}")
        new = np.array(self.state, copy=True)
        for r, c in cells:
            new[r, c] = CellState.FLAT if seabed.flat[r, c] else CellState.COMPLEX
        return Knowledge(new, self.side_m)

    def to_ascii(self) -> str:
        """The knowledge as text: ``.`` flat, ``#`` complex, ``?`` unknown."""
        chars = {int(k): v for k, v in _STATE_CHARS.items()}
        return "\n".join("".join(chars[int(v)] for v in row) for row in self.state)

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Knowledge):
            return NotImplemented
        return self.side_m == other.side_m and np.array_equal(self.state, other.state)

    def __hash__(self) -> int:
        return hash((self.side_m, self.state.tobytes(), self.n))


@lru_cache(maxsize=1 << 16)
def supercover(a: Cell, b: Cell) -> tuple[Cell, ...]:
    """Every cell whose closed square the segment between the centres of ``a`` and ``b`` meets.

    Exact: the computation is in integers (cell centres are at odd
    coordinates on a grid of half cells), so a segment through a grid
    corner includes all four cells that meet there.  The result is sorted
    and symmetric in ``a`` and ``b``, and contains both ends.

    Examples
    --------
    >>> supercover((0, 0), (0, 2))
    ((0, 0), (0, 1), (0, 2))
    >>> supercover((0, 0), (1, 1))
    ((0, 0), (0, 1), (1, 0), (1, 1))
    """
    (ra, ca), (rb, cb) = a, b
    if (ca, ra) > (cb, rb):
        (ra, ca), (rb, cb) = (rb, cb), (ra, ca)
    x0, y0, x1, y1 = 2 * ca + 1, 2 * ra + 1, 2 * cb + 1, 2 * rb + 1
    dx, dy = x1 - x0, y1 - y0
    if dx == 0:
        lo, hi = min(ra, rb), max(ra, rb)
        return tuple((r, ca) for r in range(lo, hi + 1))
    cells: list[Cell] = []
    for col in range(ca, cb + 1):
        xa, xb = max(2 * col, x0), min(2 * col + 2, x1)
        # y at xa and xb, as numerators over dx
        ya = y0 * dx + (xa - x0) * dy
        yb = y0 * dx + (xb - x0) * dy
        ylo, yhi = min(ya, yb), max(ya, yb)
        # rows whose closed band [2r, 2r+2] meets [ylo/dx, yhi/dx]
        r_lo = -((2 * dx - ylo) // (2 * dx))  # ceil(ylo / (2 dx)) - 1
        r_hi = yhi // (2 * dx)
        cells.extend((r, col) for r in range(max(r_lo, 0), r_hi + 1))
    return tuple(sorted(cells))
