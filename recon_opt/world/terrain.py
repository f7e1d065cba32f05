"""Seabeds of the general world (SPEC §9.1): four classes cut from one correlated field, mines
drawn per cell from a density per class, and maps with one symbol per class.

The classes are bands of the smoothed noise field of :func:`~recon_opt.world.seabed.random_seabed`,
in the order F, R, M, C, so flat borders rippled, rippled borders mixed and mixed borders complex,
as real seabeds grade; the fractions ``(f, 0, 0, 1 − f)`` give exactly the seabed of flat fraction
``f``. Mines come from their own random stream, so the same seed gives the same classes whatever
the densities.
"""

from __future__ import annotations

import textwrap

import numpy as np
from numpy.typing import NDArray

from recon_opt.models import DEFAULT_SIDE_M, ReconInputError
from recon_opt.models.checks import check_seed
from recon_opt.models.classes import (
    CLASS_SYMBOLS,
    N_CLASSES,
    TODAYS_MINES,
    MinedSeabed,
    SeabedClass,
    check_class_vector,
)
from recon_opt.world.seabed import noise_order

__all__ = [
    "draw_mines",
    "mined_seabed_from_ascii",
    "random_classes",
    "random_mined_seabed",
]

_MINE_STREAM = 1
"""The mines' random stream: the seed sequence ``(seed, 1)``, apart from the classes' ``seed``."""


def random_classes(
    n: int, fractions: object, correlation: float = 2.0, seed: int = 0
) -> NDArray[np.int8]:
    """Four classes in bands of the seeded smoothed field: the lowest ``round(F · n²)`` cells
    flat, up to ``round((F + R) · n²)`` rippled, up to ``round((F + R + M) · n²)`` mixed, the
    rest complex.

    Examples
    --------
    >>> from recon_opt.world.seabed import random_seabed
    >>> c = random_classes(10, (0.3, 0, 0, 0.7), seed=1)
    >>> bool(((c == 0) == random_seabed(10, 0.3, seed=1).flat).all())
    True
    """
    f = check_class_vector(fractions, "fractions", total=1.0)
    order = noise_order(n, correlation, seed)
    classes = np.full(n * n, N_CLASSES - 1, dtype=np.int8)
    start, cumulative = 0, 0.0
    for cls in range(N_CLASSES - 1):
        cumulative += f[cls]
        stop = round(cumulative * n * n)
        classes[order[start:stop]] = cls
        start = max(start, stop)
    return classes.reshape(n, n)


def draw_mines(classes: NDArray[np.int8], density: object, seed: int = 0) -> NDArray[np.bool_]:
    """Whether each cell holds a mine: drawn once, with the chance ``density[class]``."""
    rho = np.array(check_class_vector(density, "mine density"))
    rng = np.random.default_rng([check_seed(seed), _MINE_STREAM])
    u = rng.random(np.shape(classes))
    mines: NDArray[np.bool_] = u < rho[np.asarray(classes)]
    return mines


def random_mined_seabed(
    n: int = 20,
    fractions: object = (0.5, 0.0, 0.0, 0.5),
    correlation: float = 2.0,
    seed: int = 0,
    side_m: float = DEFAULT_SIDE_M,
    mine_density: object = TODAYS_MINES,
) -> MinedSeabed:
    """A seeded general seabed: :func:`random_classes` and :func:`draw_mines` of one seed."""
    classes = random_classes(n, fractions, correlation, seed)
    return MinedSeabed(classes, draw_mines(classes, mine_density, seed), side_m)


def _block(lines: list[str], chars: str, what: str, first_row: int) -> list[str]:
    for i, line in enumerate(lines, start=first_row):
        for j, ch in enumerate(line, start=1):
            if ch not in chars:
                raise ReconInputError(
                    f"the map has an unknown character {ch!r} at row {i}, column {j} of {what} "
                    f"(use {' '.join(repr(c) for c in chars)})"
                )
    return lines


def _blocks(text: str) -> list[list[str]]:
    """The map's blocks of rows, split at blank lines."""
    blocks: list[list[str]] = [[]]
    for line in textwrap.dedent(text).splitlines():
        if line.strip():
            blocks[-1].append(line.strip())
        elif blocks[-1]:
            blocks.append([])
    return [b for b in blocks if b]


def mined_seabed_from_ascii(
    text: str,
    side_m: float = DEFAULT_SIDE_M,
    mine_density: object = TODAYS_MINES,
    seed: int = 0,
) -> MinedSeabed:
    """A general seabed from a map: ``.`` flat, ``~`` rippled, ``+`` mixed, ``#`` complex,
    ``X`` a no-fly (complex) cell, one row per line; optionally, after a blank line, a block
    of the same shape marking each mine with ``*`` (``.`` elsewhere). Without that block the
    mines are drawn from ``mine_density`` with ``seed``.

    Examples
    --------
    >>> sb = mined_seabed_from_ascii('''
    ... .~+
    ... .~#
    ... ...
    ...
    ... ..*
    ... ...
    ... ...
    ... ''')
    >>> sb.to_ascii().splitlines()[1], sb.mine_cells()
    ('.~#', [(0, 2)])
    """
    blocks = _blocks(text)
    if not blocks:
        raise ReconInputError("the map is empty: it has no rows")
    if len(blocks) > 2:
        raise ReconInputError(
            f"the map has {len(blocks)} blocks of rows: expected the classes and, "
            "after a blank line, at most one block of mines"
        )
    rows = _block(blocks[0], CLASS_SYMBOLS + "X", "the classes", 1)
    width = len(rows[0])
    for i, line in enumerate(rows, start=1):
        if len(line) != width:
            raise ReconInputError(
                f"the map is ragged: row {i} has {len(line)} cells, row 1 has {width}"
            )
    if len(rows) != width:
        raise ReconInputError(f"the map must be square, got {len(rows)} rows of {width} cells")
    complex_ = int(SeabedClass.COMPLEX)  # a no-fly cell is complex
    classes = np.array(
        [[complex_ if ch == "X" else CLASS_SYMBOLS.index(ch) for ch in line] for line in rows],
        dtype=np.int8,
    )
    no_fly = np.array([[ch == "X" for ch in line] for line in rows], dtype=bool)
    zones = no_fly if no_fly.any() else None
    if len(blocks) == 1:
        return MinedSeabed(classes, draw_mines(classes, mine_density, seed), side_m, zones)
    marks = _block(blocks[1], ".*", "the mines", len(rows) + 2)
    if len(marks) != width or any(len(line) != width for line in marks):
        raise ReconInputError(
            f"the block of mines must have the classes' shape, {width} rows of {width} cells"
        )
    mines = np.array([[ch == "*" for ch in line] for line in marks], dtype=bool)
    return MinedSeabed(classes, mines, side_m, zones)
