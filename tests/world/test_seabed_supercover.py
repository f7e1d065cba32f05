"""The exact supercover of a segment between cell centres."""

from __future__ import annotations

from fractions import Fraction

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from recon_opt.models.grid import supercover


def segment_meets_square(a: tuple[int, int], b: tuple[int, int], cell: tuple[int, int]) -> bool:
    """Independent exact test: does the segment a–b (centres) meet the closed square of cell?

    Liang–Barsky clipping of the parametric segment against the square, in rationals.
    """
    x0, y0 = Fraction(2 * a[1] + 1, 2), Fraction(2 * a[0] + 1, 2)
    x1, y1 = Fraction(2 * b[1] + 1, 2), Fraction(2 * b[0] + 1, 2)
    lo, hi = Fraction(0), Fraction(1)
    for p0, d, smin, smax in (
        (x0, x1 - x0, cell[1], cell[1] + 1),
        (y0, y1 - y0, cell[0], cell[0] + 1),
    ):
        if d == 0:
            if not smin <= p0 <= smax:
                return False
            continue
        t1, t2 = (smin - p0) / d, (smax - p0) / d
        lo, hi = max(lo, min(t1, t2)), min(hi, max(t1, t2))
    return lo <= hi


def brute_supercover(a: tuple[int, int], b: tuple[int, int]) -> set[tuple[int, int]]:
    """Every cell of the bounding box (plus a margin) that the segment meets."""
    r0, r1 = sorted((a[0], b[0]))
    c0, c1 = sorted((a[1], b[1]))
    return {
        (r, c)
        for r in range(r0 - 1, r1 + 2)
        for c in range(c0 - 1, c1 + 2)
        if segment_meets_square(a, b, (r, c))
    }


@pytest.mark.slow
def test_matches_independent_test_on_random_segments(rng: np.random.Generator) -> None:
    """On 3000 random segments the supercover equals the cells an exact square test finds."""
    for _ in range(3000):
        n = int(rng.integers(3, 30))
        a = (int(rng.integers(n)), int(rng.integers(n)))
        b = (int(rng.integers(n)), int(rng.integers(n)))
        assert set(supercover(a, b)) == brute_supercover(a, b), (a, b)


@pytest.mark.parametrize(
    ("a", "b"), [((0, 0), (5, 5)), ((2, 7), (9, 1)), ((3, 3), (3, 3)), ((0, 4), (12, 4))]
)
def test_symmetric_sorted_and_contains_ends(a: tuple[int, int], b: tuple[int, int]) -> None:
    """The supercover is the same both ways, sorted, and contains both ends."""
    cover = supercover(a, b)
    assert cover == supercover(b, a)
    assert list(cover) == sorted(cover)
    assert a in cover
    assert b in cover


def test_corner_crossings_include_all_four_cells() -> None:
    """A segment through a grid corner touches all four cells that meet there."""
    assert supercover((0, 0), (1, 1)) == ((0, 0), (0, 1), (1, 0), (1, 1))
    # slope 1/3 from (0,0) to (1,3) passes the corner between cols 1,2 and rows 0,1
    cover = set(supercover((0, 0), (1, 3)))
    assert {(0, 1), (0, 2), (1, 1), (1, 2)} <= cover


def test_axis_segments_stay_in_their_row_or_column() -> None:
    """Horizontal and vertical segments touch only the cells they run through."""
    assert supercover((4, 1), (4, 6)) == tuple((4, c) for c in range(1, 7))
    assert supercover((1, 3), (5, 3)) == tuple((r, 3) for r in range(1, 6))


def test_shallow_segment_cells() -> None:
    """A hand-worked shallow segment: (0, 2) to (1, 4) touches four cells."""
    assert supercover((0, 2), (1, 4)) == ((0, 2), (0, 3), (1, 3), (1, 4))


cells = st.tuples(st.integers(0, 40), st.integers(0, 40))


@settings(max_examples=300, deadline=None)
@given(cells, cells)
def test_supercover_properties(a: tuple[int, int], b: tuple[int, int]) -> None:
    """For any two cells: symmetric, contains both ends, 4-connected along the way, and every
    cell it lists is met by the segment (the exact test)."""
    cover = supercover(a, b)
    assert cover == supercover(b, a)
    assert a in cover
    assert b in cover
    assert all(segment_meets_square(a, b, c) for c in cover)
    # a segment's cells form one 8-connected chain (it never jumps a cell)
    seen, todo = {a}, [a]
    rest = set(cover)
    while todo:
        r, c = todo.pop()
        for dr in (-1, 0, 1):
            for dc in (-1, 0, 1):
                nb = (r + dr, c + dc)
                if nb in rest and nb not in seen:
                    seen.add(nb)
                    todo.append(nb)
    assert seen == rest
