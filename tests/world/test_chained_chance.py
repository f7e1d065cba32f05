"""Chained chances: one cell is the single-cell estimate, a chain holds at least as often as
its cells taken apart, the expected metres of a route, the fitted chain weight, bad input."""

from __future__ import annotations

import math

import pytest

from recon_opt.mission.confirmation import expected_attempt_m
from recon_opt.mission.vehicle import AUV
from recon_opt.models import Corridor, Phase, ReconInputError
from recon_opt.world.chained_chance import ChainedChance, fit_chain_weight
from recon_opt.world.flat_chance import flat_chance
from recon_opt.world.seabed import random_seabed
from recon_opt.world.survey import lawnmower_route
from tests.conftest import knowledge_from_text

_MAP = """
.?????
.?????
#?????
.???##
.?????
.?????
"""


def test_one_cell_is_the_single_cell_estimate() -> None:
    """A cell with no earlier one has its flat_chance; a known cell is certain."""
    k = knowledge_from_text(_MAP)
    chain = ChainedChance(k, length=2.0, weight=4.0)
    p = flat_chance(k, 2.0)
    for cell in [(0, 1), (3, 3), (5, 5)]:
        assert chain.conditional(cell, [], True) == pytest.approx(p[cell])
        assert chain.conditional(cell, [], False) == pytest.approx(1.0 - p[cell])
    assert chain.conditional((0, 0), [], True) == 1.0
    assert chain.conditional((2, 0), [], True) == 0.0
    assert chain.conditional((2, 0), [], False) == 1.0


@pytest.mark.parametrize("flat", [True, False])
def test_a_chain_holds_at_least_as_often_as_its_cells_apart(flat: bool) -> None:
    """Conditioning on earlier cells of the same kind only raises a cell's chance; weight 0 is
    the product of the single-cell chances."""
    k = knowledge_from_text(_MAP)
    p = flat_chance(k, 2.0)
    cells = [(1, c) for c in range(1, 6)]
    apart = math.prod(p[c] if flat else 1.0 - p[c] for c in cells)
    assert ChainedChance(k, 2.0, 0.0).chance(cells, flat) == pytest.approx(apart)
    chained = [ChainedChance(k, 2.0, w).chance(cells, flat) for w in (1.0, 4.0, 16.0)]
    assert apart <= chained[0] <= chained[1] <= chained[2] <= 1.0


def test_along_with_weight_zero_is_the_independent_attempt() -> None:
    """Without conditioning, the expected metres of flying a corridor along are phase 3's
    independent estimate (:func:`expected_attempt_m`)."""
    k = knowledge_from_text(_MAP)
    verts = ((4, 0), (4, 5))
    cells = tuple((4, c) for c in range(6))
    corridor = Corridor(verts, cells, 2 / 6, 5 * k.cell_m)
    route = [(0, 0), *verts]
    expected, holds = ChainedChance(k, 2.0, 0.0).along(route, cells, True)
    p = flat_chance(k, 2.0)
    assert expected == pytest.approx(expected_attempt_m(route, corridor, k, p))
    assert holds == pytest.approx(math.prod(p[c] for c in cells if k.unknown_mask[c]))


def test_along_by_hand() -> None:
    """Two unknown cells in a row, flown one after the other from a known flat cell: the
    second leg is flown only if the first cell holds."""
    k = knowledge_from_text(".??\n...\n...")
    chain = ChainedChance(k, 1.0, 2.0)
    first = chain.conditional((0, 1), [], True)
    second = chain.conditional((0, 2), [(0, 1)], True)
    expected, holds = chain.along([(0, 0), (0, 1), (0, 2)], [(0, 1), (0, 2)], True)
    assert expected == pytest.approx(k.cell_m * (1.0 + first))
    assert holds == pytest.approx(first * second)


def test_smooth_seabeds_fit_a_larger_chain_weight() -> None:
    """After the lawnmower, a seabed of wide patches fits a larger weight than white noise."""
    weights = []
    for corr in (0.0, 3.0):
        sb = random_seabed(20, 0.5, corr, 4)
        v = AUV(sb, 1e6)
        v.fly_route(lawnmower_route(20)[1:], Phase.SURVEY)
        weights.append(ChainedChance(v.knowledge).weight)
    assert weights[0] < weights[1]


def test_the_smallest_weight_without_a_pair() -> None:
    """No observed cell beside an observed flat one: nothing to fit, the smallest weight."""
    k = knowledge_from_text(".?#\n???\n#?.")
    assert fit_chain_weight(k, 1.0, weights=(2.0, 8.0)) == 2.0


BAD = [
    ({"weight": -1.0}, "chain weight must be a number >= 0, got -1.0"),
    ({"weight": math.nan}, "chain weight must be a number >= 0, got nan"),
    ({"weight": math.inf}, "chain weight must be a number >= 0, got inf"),
    ({"length": 0.0}, "correlation length must be a positive number of cells, got 0.0"),
    ({"length": -2.0}, "correlation length must be a positive number of cells"),
    ({"prior_weight": 0.0}, "prior weight must be a positive number, got 0.0"),
]


@pytest.mark.parametrize(("kwargs", "message"), BAD)
def test_bad_settings_are_refused(kwargs: dict[str, float], message: str) -> None:
    """A negative or non-finite weight, a length or prior weight that is not positive."""
    k = knowledge_from_text(_MAP)
    settings = {"length": 1.0, **kwargs}
    with pytest.raises(ReconInputError) as info:
        ChainedChance(k, **settings)  # type: ignore[arg-type]
    assert message in str(info.value)
