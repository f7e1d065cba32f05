"""The three-phase mission and the baselines: audits, outcomes, hand-made maps, replanning."""

from __future__ import annotations

import numpy as np
import pytest

from recon_opt.mission.loop import (
    AuditError,
    MissionConfig,
    audit,
    run_baseline,
    run_mission,
)
from recon_opt.mission.proofs import FIXED_BARRIER_RULES
from recon_opt.models import AnchorLayers, Knowledge, MissionLog, Outcome, ReconInputError, Seabed
from recon_opt.world.corridors import flat_corridor_exists
from recon_opt.world.hypotheses import build_instance, generate_hypotheses
from recon_opt.world.seabed import random_seabed, seabed_from_ascii
from tests.marks import fast_first, fast_where


def expected(seabed_flat: bool) -> Outcome:
    return Outcome.CORRIDOR if seabed_flat else Outcome.NO_PASSAGE


def _random(seed: int):  # type: ignore[no-untyped-def]
    rng = np.random.default_rng(seed)
    return random_seabed(
        int(rng.integers(8, 13)), float(rng.uniform(0.3, 0.8)), float(rng.uniform(0.5, 2.5)), seed
    )


SEEDS = {"greedy": range(120), "heuristic": range(30), "auto": range(30), "mip": range(30)}
PLANNER_SEEDS = [(planner, seed) for planner in sorted(SEEDS) for seed in SEEDS[planner]]


@pytest.mark.parametrize(("planner", "seed"), fast_where(PLANNER_SEEDS, lambda _, seed: seed < 3))
def test_missions_are_audited_and_right(planner: str, seed: int) -> None:
    """Seeded missions on small seabeds (210 in all, with the 180 baseline missions below 390):
    each ends, passes its audit and reports what the truth says."""
    sb = _random(seed)
    log = run_mission(sb, MissionConfig(planner=planner, time_limit=0.1, seed=seed))
    assert log.outcome is expected(flat_corridor_exists(sb))
    audit(log, sb)


@pytest.mark.parametrize("seed", fast_first(range(60), 3))
@pytest.mark.parametrize("kind", ["full", "seebyte", "oracle"])
def test_baselines_are_right(kind: str, seed: int) -> None:
    """60 seeded baseline missions each: the outcome agrees with the truth."""
    sb = _random(seed)
    log = run_baseline(sb, kind)
    assert log.outcome is expected(flat_corridor_exists(sb))
    audit(log, sb)
    if kind != "oracle":
        assert log.observed_fraction == 1.0


def test_baseline_distances_on_20x20() -> None:
    """Full coverage flies 399 cells before the corridor; the oracle the 76-cell lawnmower."""
    sb = random_seabed(20, 0.6, 2.0, 1)
    full, oracle = run_baseline(sb, "full"), run_baseline(sb, "oracle")
    assert full.distance_by_phase()["coverage"] == pytest.approx(39_900)
    assert oracle.distance_by_phase()["survey"] == pytest.approx(7_600)
    assert oracle.distance_m < full.distance_m


HAND_MAPS = {
    "winding corridor": """
        ##########
        ...#######
        ##.#######
        ##.....###
        ######.###
        ######....
        ##########
        ##########
        ##########
        ##########
    """,
    "corridor along the top edge": """
        ..........
        ##########
        ##########
        ##.#####.#
        ##########
        #.########
        ##########
        ####.#####
        ##########
        ##########
    """,
    "corridor along the bottom edge": """
        ####.#####
        ##########
        #.######.#
        ##########
        ##########
        ####.#####
        ##########
        ##########
        ##########
        ..........
    """,
    "all-complex middle column": """
        .....#....
        .....#....
        .....#....
        .....#....
        .....#....
        .....#....
        .....#....
        .....#....
        .....#....
        .....#....
    """,
    "fully flat": "\n".join(["." * 10] * 10),
    "single-cell gap": """
        .....#....
        .....#....
        .....#....
        .....#....
        ..........
        .....#....
        .....#....
        .....#....
        .....#....
        .....#....
    """,
}


@pytest.mark.parametrize("name", sorted(HAND_MAPS))
@pytest.mark.parametrize("planner", ["greedy", "auto"])
def test_hand_made_maps(name: str, planner: str) -> None:
    """Maps with known answers give them, with every planner."""
    sb = seabed_from_ascii(HAND_MAPS[name])
    log = run_mission(sb, MissionConfig(planner=planner, time_limit=0.5))
    assert log.outcome is expected(flat_corridor_exists(sb)), name
    if name == "all-complex middle column":
        assert log.outcome is Outcome.NO_PASSAGE
        assert log.rounds == ()  # the lawnmower alone proves it
    if name == "single-cell gap":
        assert (4, 5) in log.corridor_cells


def test_fallback_column_survey() -> None:
    """A corridor no hypothesis between the first layers can show needs another column.

    ::

        #######     columns 0, 3 and 6 are surveyed; both hypotheses from (1,0) to
        ..#####     column 3 cross complex cells, (3,3)-(3,6) is already confirmed:
        #.#####     nothing is left to disprove, so the vehicle surveys column 4,
        #.#....     then column 1, whose anchors and the adjacent-anchor edges
        #...###     join the winding corridor.
        #######
        #######
    """
    sb = seabed_from_ascii(
        """
        #######
        ..#####
        #.#####
        #.#....
        #...###
        #######
        #######
        """
    )
    assert flat_corridor_exists(sb)
    log = run_mission(sb, MissionConfig(planner="greedy"))
    assert log.outcome is Outcome.CORRIDOR
    surveys = [leg for leg in log.legs if leg.phase.value == "survey" and leg.round > 0]
    assert surveys, "a fallback column survey was flown"
    assert (2, 1) in log.corridor_cells


def test_planted_flat_waypoint_triggers_one_replan() -> None:
    """A flat cell planted at the first planned waypoint: exactly one replan in that round,
    naming it, and the next round's instance joins the new anchor to its layers.  Seed 9 is
    the first whose greedy mission has two rounds and a complex first waypoint."""
    base = random_seabed(12, 0.5, 1.5, 9)
    # confidence 0.75, phase 3 not after the barrier, fixed barrier rules: settings that plan
    # rounds here
    loop = MissionConfig(
        planner="greedy", confidence=0.75, barrier_first=False, **FIXED_BARRIER_RULES
    )
    log = run_mission(base, loop)
    assert len(log.rounds) >= 2
    assert not base.flat[log.rounds[0].plan[1]]
    first = log.rounds[0].plan[1]
    flat = np.array(base.flat)
    flat[first] = True
    planted = Seabed(flat, base.side_m)
    log2 = run_mission(planted, loop)
    r1 = log2.rounds[0].round
    assert log2.rounds[0].plan[1] == first
    replans = [r for r in log2.replans if r.round == r1]
    assert len(replans) == 1
    assert replans[0].cause == f"wp_r{first[0]}_c{first[1]} found flat"
    assert replans[0].cell == first
    # rebuild the next round's problem from what was observed by then
    seen = [log2.legs[0].start] + [c for leg in log2.legs if leg.round <= r1 for c in leg.observed]
    knowledge = Knowledge.unknown(12).observe(seen, planted)
    layers = AnchorLayers.initial(12).with_anchor(first)
    assert any(first in (h.a, h.b) for h in generate_hypotheses(knowledge, layers).hypotheses)
    position = [leg for leg in log2.legs if leg.round <= r1][-1].end
    inst = build_instance(knowledge, layers, position)
    assert log2.rounds[1].waypoints == inst.n_waypoints
    assert log2.rounds[1].hypotheses == len(inst.hypotheses)


def test_audit_catches_a_wrong_outcome() -> None:
    """A log claiming no passage over a seabed with a corridor fails its audit."""
    sb = seabed_from_ascii("\n".join(["." * 5] * 5))
    log = MissionLog("x", 5, 2000.0, (), (), (), Outcome.NO_PASSAGE)
    with pytest.raises(AuditError, match="no passage"):
        audit(log, sb)
    bad = MissionLog("x", 5, 2000.0, (), (), (), Outcome.CORRIDOR, corridor=((0, 0), (0, 4)))
    audit(bad, sb)
    sb2 = seabed_from_ascii(".#...\n.....\n.....\n.....\n.....")
    with pytest.raises(AuditError, match="complex"):
        audit(bad, sb2)


def test_endurance_ends_the_mission() -> None:
    """An endurance shorter than the lawnmower ends the mission there, within it."""
    log = run_mission(
        random_seabed(10, 0.5, 1.0, 3), MissionConfig(planner="greedy", endurance_m=2500)
    )
    assert log.outcome is Outcome.ENDURANCE
    assert log.distance_m <= 2500


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"planner": "astar"}, "planner must be one of auto, mip, heuristic, greedy"),
        ({"endurance_m": 0.0}, "endurance must be a positive distance"),
        ({"endurance_m": -5.0}, "endurance must be a positive distance"),
        ({"time_limit": 0.0}, "time limit must be positive"),
        ({"confidence": 1.5}, "confidence must lie in"),
        ({"iterations": 0}, "iterations must be a whole number >= 1"),
    ],
)
def test_bad_config(kwargs: dict[str, object], message: str) -> None:
    """Bad mission settings are refused, naming the field."""
    with pytest.raises(ReconInputError, match=message):
        MissionConfig(**kwargs)  # type: ignore[arg-type]


@pytest.mark.parametrize(
    "config",
    [
        MissionConfig(planner="greedy"),
        MissionConfig(planner="auto", time_limit=30),
        MissionConfig(planner="heuristic", iterations=40, time_limit=60, seed=3),
        MissionConfig(planner="auto", iterations=40, time_limit=60, seed=3),
    ],
    ids=["greedy", "auto-proof", "heuristic-iterations", "auto-iterations"],
)
def test_one_seed_fixes_a_mission(config: MissionConfig) -> None:
    """The same seabed and seed give the same mission: greedy; auto when its rounds end on a
    proof; heuristic and auto with iterations."""
    sb = random_seabed(10, 0.55, 1.5, 11)
    a = run_mission(sb, config)
    b = run_mission(sb, config)
    assert [leg.end for leg in a.legs] == [leg.end for leg in b.legs]
    assert a.outcome is b.outcome
    assert all(r.status.value != "TIME_LIMIT" for r in a.rounds)


def test_a_set_stop_flag_interrupts_the_mission() -> None:
    """A stop flag already set: the mission stops before its first leg, outcome interrupted,
    and the audit (which has no claim to check) passes."""
    import threading

    flag = threading.Event()
    flag.set()
    sb = random_seabed(10, 0.55, 1.5, 11)
    log = run_mission(sb, MissionConfig(planner="greedy"), stop=flag)
    assert log.outcome is Outcome.INTERRUPTED
    assert log.legs == ()
    audit(log, sb)
