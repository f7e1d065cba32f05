"""Minimum barriers against brute force; the barrier check in seeded and hand-made missions."""

from __future__ import annotations

import itertools
import json
from dataclasses import replace

import numpy as np
import pytest

from recon_opt.cli import main
from recon_opt.fleet.flight import FleetConfig, run_fleet_mission
from recon_opt.mission.loop import MissionConfig, audit, run_mission
from recon_opt.models import Corridor, Knowledge, Outcome, RoundStatus
from recon_opt.options.replay import MissionSpec, spec_from_dict, spec_to_dict
from recon_opt.world.barrier import barrier_is_likelier, minimum_barrier
from recon_opt.world.corridors import connects_sides, flat_corridor_exists, no_passage_proven
from recon_opt.world.seabed import random_seabed, seabed_from_ascii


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


def test_barrier_first_weighs_the_barrier_before_a_confident_corridor() -> None:
    """At confidence 0 every candidate corridor is confident enough for phase 3: without
    ``barrier_first`` the mission tries it (and fails: this seabed has no corridor), with it
    the likelier barrier is checked first; both are right."""
    sb = random_seabed(10, 0.4, 1.5, 0)
    barrier = RoundStatus.BARRIER
    late = run_mission(sb, MissionConfig(planner="greedy", confidence=0.0, barrier_first=False))
    first = run_mission(sb, MissionConfig(planner="greedy", confidence=0.0, barrier_first=True))
    assert late.phase3_attempts == 1
    assert [r.status for r in late.rounds].count(barrier) == 0
    assert first.phase3_attempts == 0
    assert [r.status for r in first.rounds].count(barrier) == 2
    for log in (late, first):
        assert log.outcome is Outcome.NO_PASSAGE
        audit(log, sb)


def test_barrier_first_without_the_barrier_check_changes_nothing() -> None:
    sb = random_seabed(10, 0.4, 1.5, 0)
    cfg = MissionConfig(planner="greedy", confidence=0.0, barrier_check=False)
    logs = [run_mission(sb, replace(cfg, barrier_first=b)) for b in (False, True)]
    assert logs[0].distance_m == logs[1].distance_m
    assert logs[0].legs == logs[1].legs


def test_a_fleet_weighs_the_barrier_first_too() -> None:
    """The fleet decides as the single vehicle does: with ``barrier_first`` it checks more
    barriers on the seabed above, and is right."""
    sb = random_seabed(10, 0.4, 1.5, 0)
    counts = []
    for first in (False, True):
        cfg = MissionConfig(confidence=0.0, barrier_first=first)
        log = run_fleet_mission(sb, FleetConfig.identical(2), cfg)
        assert log.outcome is Outcome.NO_PASSAGE
        counts.append([r.status for r in log.rounds].count(RoundStatus.BARRIER))
    assert counts == [2, 3]


def test_barrier_first_replays(tmp_path) -> None:  # type: ignore[no-untyped-def]
    log = tmp_path / "m.json"
    argv = ["mission", "--n", "10", "--flat", "0.4", "--corr", "1.5", "--planner", "greedy"]
    assert main([*argv, "--confidence", "0", "--barrier-first", "--log", str(log)]) == 0
    assert json.loads(log.read_text())["replay"]["config"]["barrier_first"] is True
    assert main(["mission", "--replay", str(log)]) == 0


@pytest.mark.parametrize(
    ("setting", "then"), [("barrier_first", False), ("phase3_order", "nearer-end")]
)
def test_a_log_from_before_a_setting_replays_as_its_code_flew(setting: str, then: object) -> None:
    """Logs written before ``barrier_first`` existed flew phase 3 first, and those written
    before ``phase3_order`` from the nearer end: their replay does too."""
    sb = random_seabed(10, 0.4, 1.5, 0)
    doc = spec_to_dict(MissionSpec(sb, MissionConfig(planner="greedy", confidence=0.0)))
    assert doc["config"][setting] == getattr(MissionConfig(), setting) != then
    del doc["config"][setting]
    spec = spec_from_dict(doc)
    assert spec.config is not None
    assert getattr(spec.config, setting) == then
