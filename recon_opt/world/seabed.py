"""Seabeds: the seeded correlated generator, ASCII maps and arrays."""

from __future__ import annotations

import math
import textwrap

import numpy as np
from numpy.typing import ArrayLike, NDArray

from recon_opt.models import DEFAULT_SIDE_M, ReconInputError, Seabed
from recon_opt.models.checks import check_seed

__all__ = [
    "noise_order",
    "random_seabed",
    "seabed_from_array",
    "seabed_from_ascii",
]


def random_seabed(
    n: int = 20,
    flat_fraction: float = 0.5,
    correlation: float = 2.0,
    seed: int = 0,
    side_m: float = DEFAULT_SIDE_M,
) -> Seabed:
    """A seeded, spatially correlated random seabed.

    White Gaussian noise is smoothed by a Gaussian filter of standard
    deviation ``correlation`` cells (no smoothing at 0) and the
    ``round(flat_fraction · n²)`` lowest cells are made flat, so the flat
    fraction is exact up to rounding.  The same arguments give the same seabed.

    Parameters
    ----------
    n
        Cells along each side, at least 3; default 20.
    flat_fraction
        Target fraction of flat cells, in [0, 1]; default 0.5.
    correlation
        Correlation length in cells, >= 0; default 2.
    seed
        Seed of the random generator; default 0.
    side_m
        Side of the area in metres; default 2000.

    Examples
    --------
    >>> sb = random_seabed(n=10, flat_fraction=0.3, seed=1)
    >>> int(sb.flat.sum())
    30
    >>> sb == random_seabed(n=10, flat_fraction=0.3, seed=1)
    True
    """
    if not (isinstance(flat_fraction, int | float) and 0.0 <= flat_fraction <= 1.0):
        raise ReconInputError(f"flat fraction must lie in [0, 1], got {flat_fraction!r}")
    n_flat = round(flat_fraction * n * n)
    flat = np.zeros(n * n, dtype=bool)
    flat[noise_order(n, correlation, seed)[:n_flat]] = True
    return Seabed(flat.reshape(n, n), side_m)


def noise_order(n: int, correlation: float, seed: int) -> NDArray[np.intp]:
    """The cells of an ``n × n`` grid (flat indices) from the lowest to the highest value of
    seeded white Gaussian noise smoothed by a Gaussian filter of standard deviation
    ``correlation`` cells: the field every generated seabed is cut from."""
    if isinstance(n, bool) or not isinstance(n, int) or n < 3:
        raise ReconInputError(f"n must be an integer of at least 3, got n={n!r}")
    if not (
        isinstance(correlation, int | float) and math.isfinite(correlation) and correlation >= 0
    ):
        raise ReconInputError(f"correlation length must be finite and >= 0, got {correlation!r}")
    rng = np.random.default_rng(check_seed(seed))
    noise = rng.standard_normal((n, n))
    if correlation > 0:
        from scipy.ndimage import gaussian_filter  # imported when needed: commands start faster

        noise = gaussian_filter(noise, sigma=float(correlation), mode="reflect")
    order: NDArray[np.intp] = np.argsort(noise, axis=None, kind="stable")
    return order


def seabed_from_ascii(text: str, side_m: float = DEFAULT_SIDE_M) -> Seabed:
    """A seabed from a map: ``.`` flat, ``#`` complex, ``X`` a cell in an exclusion zone
    (no-fly, SPEC §10.2), one row per line.

    Blank lines before and after the map, white space at the ends of lines and
    indentation common to all lines are ignored.

    Examples
    --------
    >>> seabed_from_ascii('''
    ... ..#
    ... #..
    ... ...
    ... ''').to_ascii()
    '..#\\n#..\\n...'
    """
    lines = [line.rstrip() for line in textwrap.dedent(text).splitlines()]
    while lines and not lines[0]:
        lines.pop(0)
    while lines and not lines[-1]:
        lines.pop()
    if not lines:
        raise ReconInputError("the map is empty: it has no rows")
    width = len(lines[0])
    for i, line in enumerate(lines, start=1):
        if len(line) != width:
            raise ReconInputError(
                f"the map is ragged: row {i} has {len(line)} cells, row 1 has {width}"
            )
        for j, ch in enumerate(line, start=1):
            if ch not in ".#X":
                raise ReconInputError(
                    f"the map has an unknown character {ch!r} at row {i}, column {j} "
                    "(use '.' for flat, '#' for complex, 'X' for no-fly)"
                )
    if len(lines) != width:
        raise ReconInputError(f"the map must be square, got {len(lines)} rows of {width} cells")
    flat = np.array([[ch == "." for ch in line] for line in lines], dtype=bool)
    no_fly = np.array([[ch == "X" for ch in line] for line in lines], dtype=bool)
    return Seabed(flat, side_m, no_fly if no_fly.any() else None)


def seabed_from_array(array: ArrayLike, side_m: float = DEFAULT_SIDE_M) -> Seabed:
    """A seabed from a square array: nonzero (or ``True``) is flat.

    NaN or infinite entries are rejected.
    """
    arr = np.asarray(array)
    if arr.dtype == object or not (np.issubdtype(arr.dtype, np.number) or arr.dtype == np.bool_):
        raise ReconInputError(f"the seabed array must be numeric or boolean, got dtype {arr.dtype}")
    if np.issubdtype(arr.dtype, np.floating) and not np.isfinite(arr).all():
        r, c = (int(v) for v in np.argwhere(~np.isfinite(arr))[0])
        raise ReconInputError(f"the seabed array has a non-finite value {arr[r, c]} at [{r}, {c}]")
    return Seabed(arr.astype(bool), side_m)
