"""The sonar's swath: the cells a leg observes at 25, 40, 50 and 100 m cells, worked by hand;
the paper's sonar over 100 m cells is the supercover exactly; an exact rational reference;
many legs at once as each alone."""

from __future__ import annotations

import random
from fractions import Fraction

import numpy as np
import pytest

from recon_opt.models import ReconInputError, check_sonar_range
from recon_opt.models.grid import supercover
from recon_opt.world.survey import cells_along
from recon_opt.world.swath import Swath, _band, _leg_cells, leg_sightings

AREA_M = 2000.0

STRAIGHT = ((5, 2), (5, 6))
DIAGONAL = ((2, 2), (4, 4))


def _row(r: int, cols: range) -> set[tuple[int, int]]:
    return {(r, c) for c in cols}


# What a leg observes with the 50 m sonar over the 2 km area, worked by hand.  A cell's centre
# is at its (row, col); the range in cells is 50 m over the cell's side.
HAND = {
    # 100 m cells, reach 0.5: the cells the track touches; the diagonal passes through the
    # corners it shares with (2, 3), (3, 2), (3, 4) and (4, 3)
    (100.0, STRAIGHT): _row(5, range(2, 7)),
    (100.0, DIAGONAL): {(2, 2), (2, 3), (3, 2), (3, 3), (3, 4), (4, 3), (4, 4)},
    # 50 m cells, reach 1: the rows beside the track (centres 1 cell away) and one cell past
    # each end; a cell diagonally past an end is √2 away
    (50.0, STRAIGHT): _row(4, range(2, 7)) | _row(5, range(1, 8)) | _row(6, range(2, 7)),
    # the diagonal's neighbours across it are 1/√2 away, the next ones √2; one cell past
    # each end along the rows and columns
    (50.0, DIAGONAL): {
        *((r, r) for r in (2, 3, 4)),
        *((2, 3), (3, 2), (3, 4), (4, 3)),
        *((1, 2), (2, 1), (4, 5), (5, 4)),
    },
    # 40 m cells, reach 1.25: the same cells (2 cells away is 80 m, √2 cells 56.6 m)
    (40.0, STRAIGHT): _row(4, range(2, 7)) | _row(5, range(1, 8)) | _row(6, range(2, 7)),
    (40.0, DIAGONAL): {
        *((r, r) for r in (2, 3, 4)),
        *((2, 3), (3, 2), (3, 4), (4, 3)),
        *((1, 2), (2, 1), (4, 5), (5, 4)),
    },
    # 25 m cells, reach 2: two rows each side, and past each end the cells within 2 of it
    # (two along the row, one diagonally)
    (25.0, STRAIGHT): {(r, c) for r in range(3, 8) for c in range(2, 7)}
    | {(5, 0), (5, 1), (4, 1), (6, 1), (5, 7), (5, 8), (4, 7), (6, 7)},
    # cells with |c − r| ≤ 2 (√2 away) beside the segment, and around each end the cells
    # within 2 of it
    (25.0, DIAGONAL): {
        (3, 1), (2, 2), (1, 3), (3, 2), (2, 3), (4, 2), (3, 3), (2, 4),
        (4, 3), (3, 4), (5, 3), (4, 4), (3, 5),
        (1, 2), (2, 1), (1, 1), (0, 2), (2, 0),
        (5, 4), (4, 5), (5, 5), (6, 4), (4, 6),
    },
}  # fmt: skip


@pytest.mark.parametrize(("cell_m", "leg"), list(HAND), ids=lambda v: str(v))
def test_a_leg_observes_the_cells_worked_by_hand(
    cell_m: float, leg: tuple[tuple[int, int], tuple[int, int]]
) -> None:
    swath = Swath(round(AREA_M / cell_m), cell_m)
    cells = swath.leg(*leg)
    assert set(cells) == HAND[cell_m, leg]
    assert len(cells) == len(set(cells))
    assert cells[0] == leg[0]
    assert swath.leg(*leg[::-1])[0] == leg[1]


@pytest.mark.parametrize("cell_m", [40.0, 50.0])
def test_a_straight_leg_at_finer_cells_sees_a_band_three_cells_wide(cell_m: float) -> None:
    """Across a long leg along a row: its row and the rows either side (within 50 m)."""
    n = round(AREA_M / cell_m)
    cells = Swath(n, cell_m).leg((20, 0), (20, n - 1))
    assert {r for r, _ in cells} == {19, 20, 21}
    assert len(cells) == 3 * n


def test_the_papers_sonar_over_100_m_cells_is_the_supercover() -> None:
    """With the default range over 100 m cells every leg observes the cells its track touches,
    in the same order: a cell whose centre is within half a cell of the track is among them."""
    rng = random.Random(7)
    swath = Swath(20, 100.0)
    for _ in range(400):
        a = (rng.randrange(20), rng.randrange(20))
        b = (rng.randrange(20), rng.randrange(20))
        assert cells_along([a, b], swath) == cells_along([a, b])
        assert set(_band(a, b, 20, 0.5)) <= set(supercover(a, b))


def _exact(a: tuple[int, int], b: tuple[int, int], n: int, reach: Fraction) -> set[tuple[int, int]]:
    """The supercover and every centre within ``reach`` of the segment, in rationals."""
    out = set(supercover(a, b)) | {a}
    (ar, ac), (br, bc) = a, b
    dr, dc = br - ar, bc - ac
    length2 = dr * dr + dc * dc
    for r in range(n):
        for c in range(n):
            t = Fraction((r - ar) * dr + (c - ac) * dc, length2) if length2 else Fraction(0)
            t = min(max(t, Fraction(0)), Fraction(1))
            d2 = (r - ar - t * dr) ** 2 + (c - ac - t * dc) ** 2
            if d2 <= reach * reach:
                out.add((r, c))
    return out


@pytest.mark.parametrize(
    ("n", "cell_m", "range_m"),
    [(16, 40.0, 50.0), (16, 50.0, 50.0), (16, 25.0, 50.0), (12, 100.0, 130.0), (12, 30.0, 75.0)],
)
def test_the_swath_agrees_with_an_exact_rational_reference(
    n: int, cell_m: float, range_m: float
) -> None:
    rng = random.Random(n * 1000 + int(cell_m))
    swath = Swath(n, cell_m, range_m)
    reach = Fraction(range_m) / Fraction(cell_m)
    for _ in range(60):
        a = (rng.randrange(n), rng.randrange(n))
        b = (rng.randrange(n), rng.randrange(n))
        assert set(swath.leg(a, b)) == _exact(a, b, n, reach), (a, b)


def test_a_point_sees_the_cells_within_range_of_it() -> None:
    assert Swath(20, 100.0).view((3, 3)) == ((3, 3),)
    assert set(Swath(50, 40.0).view((0, 0))) == {(0, 0), (0, 1), (1, 0)}
    assert cells_along([(4, 4)], Swath(40, 50.0))[0] == (4, 4)


@pytest.mark.parametrize(
    ("value", "message"),
    [
        (0.0, "sonar range must be a finite number of metres > 0, got 0.0"),
        (-5.0, "sonar range must be a finite number of metres > 0, got -5.0"),
        (float("nan"), "sonar range must be a finite number of metres > 0, got nan"),
        (float("inf"), "sonar range must be a finite number of metres > 0, got inf"),
        ("50", "sonar range must be a finite number of metres > 0, got '50'"),
        (True, "sonar range must be a finite number of metres > 0, got True"),
        (1000.5, "sonar range must be at most 1000 m (a swath no wider than the 2000 m area)"),
    ],
)
def test_bad_sonar_ranges_are_refused(value: object, message: str) -> None:
    with pytest.raises(ReconInputError, match=message.replace("(", r"\(").replace(")", r"\)")):
        check_sonar_range(value, AREA_M)
    if "at most" not in message:
        with pytest.raises(ReconInputError, match="sonar range"):
            Swath(20, 100.0, value)  # type: ignore[arg-type]


def test_a_swath_as_wide_as_the_area_is_allowed() -> None:
    """A user's range may make a swath as wide as the area; a default range on an area
    narrower than its swath observes the whole width (nothing to refuse)."""
    assert check_sonar_range(1000, AREA_M) == 1000.0
    assert len(Swath(8, 10.0).leg((4, 0), (4, 7))) == 64


@pytest.mark.parametrize("reach", [0.0, 0.5, 0.75, 1.0, 1.25, 2.6])
def test_legs_at_once_observe_what_each_leg_does(reach: float) -> None:
    """:func:`leg_sightings` names, for every leg between some cells at once, exactly the cells
    each leg's own :meth:`Swath.leg` does (a leg to its own start: the start's view)."""
    rng = random.Random(int(reach * 100))
    n = 14
    cells = np.array([(r, c) for r in range(n) for c in range(n)], dtype=np.int64)
    for _ in range(6):
        nodes = np.array([(rng.randrange(n), rng.randrange(n)) for _ in range(6)], dtype=np.int64)
        starts, seen = leg_sightings(nodes, cells, reach)
        k = len(nodes)
        for a in range(k):
            for b in range(k):
                pair = a * k + b
                got = {tuple(cells[i].tolist()) for i in seen[starts[pair] : starts[pair + 1]]}
                want = set(_leg_cells(tuple(nodes[a]), tuple(nodes[b]), n, reach))
                assert got == want, (nodes[a], nodes[b])
