"""Minimum barriers against brute force, and the odds of a barrier against a corridor."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from recon_opt.models import Corridor, Knowledge
from recon_opt.world.barrier import barrier_is_likelier, minimum_barrier
from recon_opt.world.corridors import connects_sides, no_passage_proven
from recon_opt.world.seabed import random_seabed, seabed_from_ascii
from tests.marks import fast_first


def _random_knowledge(seed: int) -> Knowledge:
    """A random seabed of side 3–5, a random third to two thirds of it observed."""
    rng = np.random.default_rng(seed)
    n = int(rng.integers(3, 6))
    sb = random_seabed(n, float(rng.uniform(0.3, 0.8)), 1.0, seed)
    cells = [(r, c) for r in range(n) for c in range(n) if rng.random() < rng.uniform(0.3, 0.7)]
    return Knowledge.unknown(n).observe(cells, sb)


def _brute_force_size(kn: Knowledge) -> int | None:
    """The fewest unknown cells that, made complex, disconnect the sides (None: impossible)."""
    unknown = [tuple(int(v) for v in c) for c in np.argwhere(kn.unknown_mask)]
    open_cells = ~kn.known_complex
    for k in range(len(unknown) + 1):
        for cut in itertools.combinations(unknown, k):
            passable = open_cells.copy()
            for c in cut:
                passable[c] = False
            if not connects_sides(passable):
                return k
    return None


@pytest.mark.parametrize("seed", fast_first(range(150), 15))
def test_minimum_barrier_equals_brute_force(seed: int) -> None:
    """Its size is the brute-force minimum; its cells are unknown and, made complex, block."""
    kn = _random_knowledge(seed)
    barrier = minimum_barrier(kn)
    best = _brute_force_size(kn)
    if best is None:
        assert barrier is None
        assert connects_sides(kn.known_flat)  # the known flat cells already cross
        return
    assert barrier is not None
    assert len(barrier) == best
    assert all(kn.unknown_mask[c] for c in barrier)
    passable = ~kn.known_complex
    for c in barrier:
        passable[c] = False
    assert not connects_sides(passable)
    assert (barrier == ()) == no_passage_proven(kn)


def test_barrier_odds() -> None:
    """Fewer cells to check than the candidate has unknown: the barrier is likelier; and
    with no candidate at all, always."""
    sb = seabed_from_ascii(
        """
        ....
        .#..
        ....
        ....
        """
    )
    kn = Knowledge.unknown(4).observe([(0, 0), (1, 1), (2, 2), (3, 3)], sb)  # p = 3/4
    one_cell = ((0, 1),)
    wide = Corridor(((0, 0), (0, 3)), ((0, 0), (0, 1), (0, 2), (0, 3)), 0.25, 300.0)
    assert barrier_is_likelier(kn, one_cell, None)
    # barrier: 1/4; corridor with 3 unknown cells: 27/64 — the corridor is likelier
    assert not barrier_is_likelier(kn, one_cell, wide, odds=1.0)
    # against a corridor of 4 unknown cells (0.75^4 ≈ 0.32) the barrier is 0.79 × as likely
    row_3 = Corridor(((3, 0), (3, 3)), ((3, 0), (3, 1), (3, 2), (3, 3)), 0.0, 300.0)
    kn_3 = Knowledge.unknown(4).observe([(0, 0), (1, 1), (2, 2), (0, 3)], sb)
    assert barrier_is_likelier(kn_3, one_cell, row_3, odds=0.75)
    assert not barrier_is_likelier(kn_3, one_cell, row_3, odds=0.8)
    assert not barrier_is_likelier(kn_3, one_cell, row_3)  # the default odds: 100
