"""Minimum barriers against brute force; the barrier check in seeded and hand-made missions."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from recon_opt.barrier import barrier_is_likelier, minimum_barrier
from recon_opt.corridors import connects_sides, flat_corridor_exists, no_passage_proven
from recon_opt.mission import MissionConfig, audit, run_mission
from recon_opt.models import Corridor, Knowledge, Outcome, RoundStatus
from recon_opt.seabed import random_seabed, seabed_from_ascii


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


@pytest.mark.parametrize("seed", range(150))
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


@pytest.mark.parametrize("seed", range(30))
@pytest.mark.parametrize("planner", ["greedy", "heuristic", "auto"])
def test_missions_with_barrier_check_are_right(planner: str, seed: int) -> None:
    """90 seeded missions with the barrier check: each ends, passes its audit and is right."""
    rng = np.random.default_rng(seed)
    sb = random_seabed(
        int(rng.integers(8, 13)),
        float(rng.uniform(0.3, 0.8)),
        float(rng.uniform(0.5, 2.5)),
        seed,
    )
    cfg = MissionConfig(planner=planner, time_limit=0.1, seed=seed, barrier_check=True)
    log = run_mission(sb, cfg)
    want = Outcome.CORRIDOR if flat_corridor_exists(sb) else Outcome.NO_PASSAGE
    assert log.outcome is want
    assert log.method == f"{planner}+barrier"
    audit(log, sb)


def test_barrier_check_on_the_default_seabed() -> None:
    """The CLI's default seabed of seed 0 has no corridor: one greedy leg, then two barrier
    rounds prove it (10.7 km; the SPEC §6 mission flies 17.8 km there with auto)."""
    sb = random_seabed(20, 0.5, 2.0, 0)
    log = run_mission(sb, MissionConfig(planner="greedy", barrier_check=True))
    assert log.outcome is Outcome.NO_PASSAGE
    barrier = RoundStatus.BARRIER
    assert [r.status for r in log.rounds] == [RoundStatus.FEASIBLE, barrier, barrier]
    assert log.distance_m == pytest.approx(10_703, abs=1)
    assert all(r.note.startswith("barrier check of") for r in log.rounds[1:])
