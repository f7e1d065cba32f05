"""The corridor known flat to fly from where a vehicle is: least approach plus length."""

from __future__ import annotations

import math

import numpy as np
import pytest

from recon_opt.models import Cell, CellState, Corridor, Knowledge
from recon_opt.world.corridors import known_corridor
from tests.conftest import knowledge_from_text

TWO_WAYS = knowledge_from_text(
    """
    #########
    .........
    #########
    #########
    #########
    #########
    ....#####
    ###......
    #########
    """
)
"""A straight corridor in row 1, a longer one with a step low down."""


def _flown_m(corridor: Corridor, pos: Cell, knowledge: Knowledge) -> float:
    ends = corridor.vertices[0], corridor.vertices[-1]
    cell_m = knowledge.side_m / knowledge.n
    return min(math.dist(pos, e) for e in ends) * cell_m + corridor.length_m


def test_from_beside_the_longer_corridor_it_is_the_one_to_fly() -> None:
    shortest = known_corridor(TWO_WAYS)
    assert shortest is not None
    assert {r for r, _ in shortest.vertices} == {1}
    near = known_corridor(TWO_WAYS, (7, 8))
    assert near is not None
    assert {r for r, _ in near.vertices} == {6, 7}
    assert near.length_m > shortest.length_m
    assert _flown_m(near, (7, 8), TWO_WAYS) < _flown_m(shortest, (7, 8), TWO_WAYS)
    assert known_corridor(TWO_WAYS, (1, 0)) == shortest


@pytest.mark.parametrize("seed", range(30))
def test_never_more_to_fly_than_the_shortest(seed: int) -> None:
    """On random maps of known flat, complex and unknown cells, from a random cell: a corridor
    of cells known flat, with no more approach plus length than the least-length one."""
    rng = np.random.default_rng(seed)
    n = 12
    state = rng.choice(
        [CellState.FLAT, CellState.COMPLEX, CellState.UNKNOWN], (n, n), p=[0.7, 0.2, 0.1]
    )
    knowledge = Knowledge(state.astype(np.int8), 2000.0)
    pos = (int(rng.integers(n)), int(rng.integers(n)))
    shortest = known_corridor(knowledge)
    chosen = known_corridor(knowledge, pos)
    assert (shortest is None) == (chosen is None)
    if shortest is None or chosen is None:
        return
    assert all(knowledge.known_flat[c] for c in chosen.cells)
    assert {chosen.vertices[0][1], chosen.vertices[-1][1]} == {0, n - 1}
    assert _flown_m(chosen, pos, knowledge) <= _flown_m(shortest, pos, knowledge) + 1e-9
