"""The barrier check in missions: seeded and hand-made missions, barrier first, a fleet, and
replays of logs written with and without a setting."""

from __future__ import annotations

import json
from dataclasses import replace

import numpy as np
import pytest

from recon_opt.cli import main
from recon_opt.fleet.flight import FleetConfig, run_fleet_mission
from recon_opt.mission.loop import MissionConfig, audit, run_mission
from recon_opt.mission.proofs import FIXED_BARRIER_RULES
from recon_opt.models import Outcome, RoundStatus
from recon_opt.options.replay import MissionSpec, spec_from_dict, spec_to_dict
from recon_opt.world.corridors import flat_corridor_exists
from recon_opt.world.seabed import random_seabed
from tests.marks import fast_first


@pytest.mark.parametrize("seed", fast_first(range(30), 2))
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
    """The CLI's default seabed of seed 0 has no corridor: with the fixed barrier rules, one
    greedy leg, then two barrier rounds prove it (10.7 km; the SPEC §6 mission flies 17.8 km
    there with auto)."""
    sb = random_seabed(20, 0.5, 2.0, 0)
    cfg = MissionConfig(planner="greedy", barrier_check=True, **FIXED_BARRIER_RULES)
    log = run_mission(sb, cfg)
    assert log.outcome is Outcome.NO_PASSAGE
    barrier = RoundStatus.BARRIER
    assert [r.status for r in log.rounds] == [RoundStatus.FEASIBLE, barrier, barrier]
    assert log.distance_m == pytest.approx(10_703, abs=1)
    assert all(r.note.startswith("barrier check of") for r in log.rounds[1:])


def test_barrier_first_weighs_the_barrier_before_a_confident_corridor() -> None:
    """At confidence 0 every candidate corridor is confident enough for phase 3: without
    ``barrier_first`` the mission tries it (and fails: this seabed has no corridor), with it
    the likelier barrier at fixed odds is checked first; both are right (the loop of 0.2.0,
    legs flown to their ends)."""
    sb = random_seabed(10, 0.4, 1.5, 0)
    barrier = RoundStatus.BARRIER
    rules = {"planner": "greedy", "confidence": 0.0, "leg_stop": "end", **FIXED_BARRIER_RULES}
    late = run_mission(sb, MissionConfig(barrier_first=False, **rules))
    first = run_mission(sb, MissionConfig(barrier_first=True, **rules))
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
    barriers on the seabed above (barriers weighed at odds, nearest first), and is right."""
    sb = random_seabed(10, 0.4, 1.5, 0)
    counts = []
    for first in (False, True):
        rules = {"barrier_weigh": "odds", "barrier_route": "nearest"}
        cfg = MissionConfig(confidence=0.0, barrier_first=first, **rules)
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
    """A log without ``barrier_first`` replays with phase 3 first, and one without
    ``phase3_order`` from the nearer end: as the code that wrote it flew."""
    sb = random_seabed(10, 0.4, 1.5, 0)
    doc = spec_to_dict(MissionSpec(sb, MissionConfig(planner="greedy", confidence=0.0)))
    assert doc["config"][setting] == getattr(MissionConfig(), setting) != then
    del doc["config"][setting]
    spec = spec_from_dict(doc)
    assert spec.config is not None
    assert getattr(spec.config, setting) == then
