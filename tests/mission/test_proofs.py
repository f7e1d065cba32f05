"""Proofs of no passage planned by expected distance, and a confidence that learns from failed
phase-3 attempts: their settings' bad input, weighted barriers, routes, and missions."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from recon_opt.fleet.flight import FleetConfig, run_fleet_mission
from recon_opt.mission.confirmation import corridor_index
from recon_opt.mission.loop import MissionConfig, audit, confidence_needed, run_mission
from recon_opt.mission.proofs import (
    FIXED_BARRIER_RULES,
    ProofPlan,
    barrier_candidates,
    expected_proof_m,
    plan_proof,
    proof_route,
)
from recon_opt.models import (
    CellState,
    Corridor,
    Knowledge,
    Outcome,
    ReconInputError,
    RoundStatus,
)
from recon_opt.world.barrier import minimum_barrier
from recon_opt.world.corridors import flat_corridor_exists
from recon_opt.world.seabed import random_seabed
from tests.conftest import mission_refusal

BAD_CONFIG = [
    ({"barrier_route": "shortest"}, "barrier_route must be one of nearest, expected"),
    ({"barrier_route": ""}, "barrier_route must be one of"),
    ({"barrier_weigh": "odd"}, "barrier_weigh must be one of odds, expected, got 'odd'"),
    ({"barrier_weigh": None}, "barrier_weigh must be one of odds, expected, got None"),
    ({"confidence_learning": 0.0}, "confidence learning must lie in (0, 1], got 0.0"),
    ({"confidence_learning": -0.5}, "confidence learning must lie in (0, 1]"),
    ({"confidence_learning": 1.5}, "confidence learning must lie in (0, 1]"),
    ({"confidence_learning": math.nan}, "confidence learning must lie in (0, 1]"),
    ({"confidence_learning": True}, "confidence learning must lie in (0, 1], got True"),
    ({"confidence_learning": "0.5"}, "confidence learning must lie in (0, 1], got '0.5'"),
]


@pytest.mark.parametrize(("settings", "message"), BAD_CONFIG)
def test_bad_settings_are_refused(settings: dict[str, object], message: str) -> None:
    """A barrier route not in the list, a learning rate outside (0, 1] or not a number."""
    with pytest.raises(ReconInputError) as info:
        MissionConfig(**settings)  # type: ignore[arg-type]
    assert message in str(info.value)


BAD_ARGV = [
    (["--barrier-route", "tsp"], "invalid choice: 'tsp'"),
    (["--barrier-weigh", "ratio"], "invalid choice: 'ratio'"),
    (["--confidence-learning", "0"], "confidence learning must lie in (0, 1], got 0.0"),
    (["--confidence-learning", "2"], "confidence learning must lie in (0, 1], got 2.0"),
    (["--confidence-learning", "nan"], "confidence learning must lie in (0, 1]"),
    (["--confidence-learning", "half"], "invalid float value: 'half'"),
    (["--vehicles", "2", "--confidence-learning", "0.5"], "a fleet weighs candidates at a fixed"),
]


@pytest.mark.parametrize(("argv", "message"), BAD_ARGV)
def test_bad_options_exit_2(
    argv: list[str], message: str, capsys: pytest.CaptureFixture[str]
) -> None:
    """The options' bad values: exit 2 with a one-line message and no traceback."""
    err = mission_refusal(argv, capsys)
    assert message in err


def test_a_fleet_flies_the_fixed_barrier_rules() -> None:
    """A fleet of team rounds flies barriers nearest first at fixed odds and confidence,
    whatever its configuration names: the planner's defaults fly the same fleet mission as the
    fixed rules."""
    sb = random_seabed(10, 0.5, 2.0, 1)
    fleet = FleetConfig.identical(2)
    fixed = run_fleet_mission(sb, fleet, MissionConfig(search="plan", **FIXED_BARRIER_RULES))
    default = run_fleet_mission(sb, fleet, MissionConfig(search="plan"))
    assert default.makespan_s == fixed.makespan_s
    assert [v.legs for v in default.vehicles] == [v.legs for v in fixed.vehicles]


@pytest.mark.parametrize(
    ("confidence", "learning", "failed", "needed"),
    [
        (0.25, 1.0, 5, 0.25),
        (0.25, 0.5, 0, 0.25),
        (0.25, 0.5, 1, 0.625),
        (0.25, 0.5, 2, 0.8125),
        (0.0, 0.5, 3, 0.875),
        (1.0, 0.5, 3, 1.0),
    ],
)
def test_confidence_needed(confidence: float, learning: float, failed: int, needed: float) -> None:
    """``1 − (1 − C) G^k`` after k failed attempts."""
    cfg = MissionConfig(confidence=confidence, confidence_learning=learning)
    assert confidence_needed(cfg, failed) == pytest.approx(needed)


BAD_CAPACITY = [
    (np.ones((3, 4), dtype=np.int64), "must be an 3 x 3 array of whole numbers"),
    (np.ones((3, 3)), "must be an 3 x 3 array of whole numbers"),
    (np.zeros((3, 3), dtype=np.int64), "capacities must be at least 1, got 0"),
    (np.full((3, 3), 2**30, dtype=np.int64), "too much for a 32-bit flow"),
]


@pytest.mark.parametrize(("capacity", "message"), BAD_CAPACITY)
def test_bad_capacities_are_refused(capacity: np.ndarray, message: str) -> None:
    """A weighted barrier's capacities: the grid's shape, whole numbers, at least 1, in range."""
    with pytest.raises(ReconInputError) as info:
        minimum_barrier(Knowledge.unknown(3), capacity)
    assert message in str(info.value)


def test_a_weighted_barrier_avoids_heavy_cells() -> None:
    """On an unknown 3 × 3 grid every column is a barrier of three cells; unit weights take
    the first, a heavy first column moves the cut; ones give the unweighted barrier."""
    k = Knowledge.unknown(3)
    assert minimum_barrier(k, np.ones((3, 3), dtype=np.int64)) == minimum_barrier(k)
    cap = np.ones((3, 3), dtype=np.int64)
    cap[:, 0] = 5
    cut = minimum_barrier(k, cap)
    assert cut is not None
    assert len(cut) == 3
    assert all(c[1] != 0 for c in cut)


def _map(text: str) -> tuple[Knowledge, np.ndarray]:
    """Knowledge of ``#`` (complex), ``.`` (flat) and ``?`` (unknown) in 100 m cells, and flat
    chances of 0.5 for the unknown."""
    rows = text.split()
    state = np.array(
        [
            [
                {"#": CellState.COMPLEX, ".": CellState.FLAT, "?": CellState.UNKNOWN}[ch]
                for ch in row
            ]
            for row in rows
        ],
        dtype=np.int8,
    )
    k = Knowledge(state, side_m=100.0 * len(rows))
    chance = np.where(k.known_flat, 1.0, np.where(k.known_complex, 0.0, 0.5))
    return k, chance


def test_expected_proof_distance_by_hand() -> None:
    """Two unknown cells in the middle column: flying to the near one (one cell away), then
    the far one (two more), costs 100 + 0.5 × 200 m; the best route does no worse."""
    k, chance = _map(".?.\n.#.\n.?.")
    barrier = ((0, 1), (2, 1))
    near_first = expected_proof_m([(2, 1), (0, 1)], barrier, k, (2, 2), chance)
    assert near_first == pytest.approx(100 * math.sqrt(1) + 0.5 * 200)
    route, best = proof_route(barrier, k, (2, 2), chance)
    assert best <= near_first + 1e-9
    assert set(route) == set(barrier)


def test_a_leg_along_the_barrier_sees_its_cells() -> None:
    """A column of unknown cells is seen whole by one leg from end to end: the best route
    flies to the ends only, and costs less than cell by cell."""
    k, chance = _map(".?...\n.?...\n.?...\n.?...\n.?...")
    barrier = tuple((r, 1) for r in range(5))
    _route, best = proof_route(barrier, k, (0, 1), chance)
    cell_by_cell = expected_proof_m([(r, 1) for r in range(5)], barrier, k, (0, 1), chance)
    assert best <= cell_by_cell + 1e-9
    assert math.isclose(cell_by_cell, 100 * (0.5 + 0.25 + 0.125 + 0.0625))


def test_plan_proof_takes_the_likeliest_per_metre() -> None:
    """Two open barriers of one cell each, as far from the vehicle: the one whose cell is
    likelier complex is planned; no open barrier, no plan."""
    k, chance = _map(".?.?.\n#####\n#####\n#####\n#####")
    chance[0, 1], chance[0, 3] = 0.9, 0.1
    assert set(barrier_candidates(k, chance, (0, 2))) >= {((0, 3),)}
    plan = plan_proof(k, (0, 2), chance=chance)
    assert isinstance(plan, ProofPlan)
    assert plan.barrier == ((0, 3),)
    assert plan.holds == pytest.approx(0.9)
    flat_row = Knowledge(np.full((3, 3), CellState.FLAT, dtype=np.int8))
    assert plan_proof(flat_row, (0, 0)) is None


@pytest.mark.parametrize("weigh", ["odds", "expected"])
@pytest.mark.parametrize("seed", [0, 3, 7, 11])
def test_missions_with_expected_proofs_are_right_and_repeat(seed: int, weigh: str) -> None:
    """Seeded missions with proofs planned by expected distance (weighed at the odds or by
    expected distance) and a learning confidence: audited, right, and the same twice."""
    rng = np.random.default_rng(seed)
    sb = random_seabed(
        int(rng.integers(8, 13)), float(rng.uniform(0.4, 0.7)), float(rng.uniform(0.5, 2.5)), seed
    )
    cfg = MissionConfig(
        planner="heuristic",
        time_limit=1.0,
        seed=seed,
        barrier_route="expected",
        barrier_weigh=weigh,
        confidence_learning=0.5,
    )
    log = run_mission(sb, cfg)
    want = Outcome.CORRIDOR if flat_corridor_exists(sb) else Outcome.NO_PASSAGE
    assert log.outcome is want
    audit(log, sb)
    again = run_mission(sb, cfg)
    assert again.distance_m == log.distance_m


def test_an_expected_proof_ends_a_mission_without_a_corridor() -> None:
    """A seabed without a corridor (20 × 20, flat 0.55, correlation 1, seed 103): barrier
    checks planned by expected distance prove no passage, and their notes say so."""
    sb = random_seabed(20, 0.55, 1.0, 103)
    assert not flat_corridor_exists(sb)
    log = run_mission(sb, MissionConfig(barrier_route="expected", seed=103))
    assert log.outcome is Outcome.NO_PASSAGE
    checks = [r for r in log.rounds if r.status is RoundStatus.BARRIER]
    assert checks
    assert all(r.note.startswith("barrier check of") for r in checks)


def test_corridor_index_by_hand() -> None:
    """A straight corridor along row 0 of five 100 m cells, the vehicle at its west end, one
    unknown cell (chance 0.5) at the east end: flown from the west it costs 400 m, from the
    east 400 m of approach then nothing, so 400 m per chance 0.5 of confirming: 800."""
    k, chance = _map("....?\n#####\n#####\n#####\n#####")
    corridor = Corridor(((0, 0), (0, 4)), tuple((0, c) for c in range(5)), 0.8, 400.0)
    assert corridor_index(corridor, k, (0, 0), chance) == pytest.approx(800.0)
    chance[0, 4] = 0.0
    assert corridor_index(corridor, k, (0, 0), chance) == math.inf


@pytest.mark.parametrize(
    ("seed", "flat", "corr", "planner", "barrier_check"),
    [
        (7, 0.55, 1.0, "auto", True),
        (10, 0.55, 3.0, "greedy", False),
        (2, 0.45, 3.0, "greedy", True),
    ],
)
def test_committed_mission_study_rows_fly_again(
    seed: int, flat: float, corr: float, planner: str, barrier_check: bool
) -> None:
    """With the fixed barrier rules and legs flown to their ends (the loop of 0.2.0) the loop
    flies the mission study's committed rows again: the same distance to the micrometre."""
    pq = pytest.importorskip("pyarrow.parquet")
    path = Path(__file__).resolve().parents[2] / "experiments/results/mission_study/results.parquet"
    rows = [
        r
        for r in pq.read_table(path).to_pylist()
        if (r["seed"], r["flat"], r["corr"], r["planner"], r["barrier_check"])
        == (seed, flat, corr, planner, barrier_check)
        and r["baseline"] is None
    ]
    assert len(rows) == 1
    cfg = MissionConfig(
        planner=planner,
        barrier_check=barrier_check,
        seed=seed,
        leg_stop="end",
        **FIXED_BARRIER_RULES,
    )
    log = run_mission(random_seabed(20, flat, corr, seed), cfg)
    assert log.distance_m == pytest.approx(rows[0]["distance_m"], abs=1e-6)
