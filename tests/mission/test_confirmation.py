"""Phase 3's orders: the nearer end, the end shorter in expectation, the least
certain cells first; each fails at the first complex corridor cell and flies a confirmed
corridor whole."""

from __future__ import annotations

import math

import numpy as np
import pytest

from recon_opt.cli import main
from recon_opt.fleet.flight import FleetConfig, audit_fleet, run_fleet_mission
from recon_opt.mission.audit import audit
from recon_opt.mission.confirmation import (
    END_ORDERS,
    PHASE3_ORDERS,
    expected_attempt_m,
    expected_end_first,
    nearer_end_first,
    traverse,
)
from recon_opt.mission.loop import MissionConfig, run_mission
from recon_opt.mission.vehicle import AUV
from recon_opt.models import CellState, Corridor, Knowledge, ReconInputError
from recon_opt.world.corridors import flat_corridor_exists
from recon_opt.world.seabed import random_seabed, seabed_from_ascii

CELL_M = 2000.0 / 7
ROW = tuple((3, c) for c in range(7))
CORRIDOR = Corridor(((3, 0), (3, 3), (3, 6)), ROW, 5 / 7, 6 * CELL_M)
"""Row 3 of a 7 × 7 area, in two legs; its cells (3, 5) and (3, 6) are left unknown."""
FLEET = FleetConfig.identical(2)


def _knowledge(complex_around_far_end: bool) -> Knowledge:
    """Row 3 known flat but for its last two cells; rows 0-2 and 4-6 known complex at the far
    end (columns 4-6) when asked, else flat: the far end is doubtful or likely flat."""
    state = np.full((7, 7), CellState.UNKNOWN, dtype=np.int8)
    state[3, :5] = CellState.FLAT
    far = CellState.COMPLEX if complex_around_far_end else CellState.FLAT
    for r in (1, 5):
        state[r, :4] = CellState.FLAT
        state[r, 4:] = far
    return Knowledge(state)


def _vehicle(truth: str, knowledge: Knowledge, pos: tuple[int, int]) -> AUV:
    v = AUV(seabed_from_ascii(truth), 1e6, start=pos)
    v.knowledge = knowledge
    return v


ALL_FLAT_ROW = "\n".join(["#######"] * 3 + ["......."] + ["#######"] * 3)
FAR_END_COMPLEX = "\n".join(["#######"] * 3 + ["......#"] + ["#######"] * 3)


def test_the_expected_distance_of_an_attempt_by_hand() -> None:
    """From (2, 0), each unknown cell flat with chance 0.5: by the nearer end, the unknown
    cells (3, 5) and (3, 6) are seen on the last leg only, so every leg is flown; by the far
    end, the approach sees both, and the two legs after it are flown with chance 0.25."""
    k = _knowledge(True)
    chance = np.full((7, 7), 0.5)
    near = expected_attempt_m([(2, 0), (3, 0), (3, 3), (3, 6)], CORRIDOR, k, chance)
    assert near == pytest.approx((1 + 3 + 3) * CELL_M)
    far = expected_attempt_m([(2, 0), (3, 6), (3, 3), (3, 0)], CORRIDOR, k, chance)
    assert far == pytest.approx((math.sqrt(37) + 0.25 * (3 + 3)) * CELL_M)


@pytest.mark.parametrize(
    ("chance_far", "pos", "first"),
    [
        (0.1, (2, 2), (3, 6)),  # the doubtful end is close enough: fail there early
        (0.95, (2, 2), (3, 0)),  # likely flat: the nearer end
        # at the nearer end, the approach to the other costs more than failing early saves
        (0.1, (3, 0), (3, 0)),
    ],
)
def test_the_end_shorter_in_expectation(chance_far: float, pos, first) -> None:  # type: ignore[no-untyped-def]
    chance = np.full((7, 7), chance_far)
    verts = expected_end_first(CORRIDOR, _knowledge(True), pos, chance)
    assert verts[0] == first
    assert sorted([verts[0], verts[-1]]) == [(3, 0), (3, 6)]


def test_with_nothing_unknown_every_order_is_the_nearer_end() -> None:
    state = np.full((7, 7), CellState.COMPLEX, dtype=np.int8)
    state[3, :] = CellState.FLAT
    k = Knowledge(state)
    chance = np.where(k.known_flat, 1.0, 0.0)
    assert expected_end_first(CORRIDOR, k, (3, 4), chance) == nearer_end_first(CORRIDOR, (3, 4))


@pytest.mark.parametrize("order", PHASE3_ORDERS)
def test_a_flat_corridor_is_flown_whole(order: str) -> None:
    v = _vehicle(ALL_FLAT_ROW, _knowledge(True), (2, 2))
    assert traverse(v, CORRIDOR, order)
    assert all(v.knowledge.at(c) is CellState.FLAT for c in ROW)
    flown = [leg.end for leg in v.legs]
    ends = [i for i, c in enumerate(flown) if c in ((3, 0), (3, 6))]
    # the last two turning points are the corridor's vertices from one end to the other
    assert flown[ends[-2] :] in ([(3, 0), (3, 3), (3, 6)], [(3, 6), (3, 3), (3, 0)])


@pytest.mark.parametrize(
    ("order", "flown"),
    [
        ("nearer-end", [(3, 0), (3, 3), (3, 6)]),  # the whole corridor before its last cell
        ("expected", [(3, 6)]),  # the doubtful end first
        ("least-certain", [(3, 6)]),  # the least likely flat cell first
    ],
)
def test_a_failing_attempt_stops_at_the_first_complex_cell(order: str, flown) -> None:  # type: ignore[no-untyped-def]
    v = _vehicle(FAR_END_COMPLEX, _knowledge(True), (2, 2))
    assert not traverse(v, CORRIDOR, order)
    assert [leg.end for leg in v.legs] == flown
    assert v.knowledge.at((3, 6)) is CellState.COMPLEX


@pytest.mark.parametrize("order", PHASE3_ORDERS[1:])
def test_missions_in_every_order_are_audited_and_right(order: str) -> None:
    for seed in range(6):
        sb = random_seabed(n=10, flat_fraction=0.55, correlation=1.5, seed=seed)
        log = run_mission(sb, MissionConfig(planner="greedy", phase3_order=order, seed=seed))
        audit(log, sb)
        assert log.outcome.value == ("corridor" if flat_corridor_exists(sb) else "no_passage")


def test_the_expected_order_is_the_default_and_an_order_replays(tmp_path) -> None:  # type: ignore[no-untyped-def]
    assert MissionConfig().phase3_order == "expected"
    log = tmp_path / "m.json"
    argv = ["mission", "--n", "10", "--seed", "3", "--planner", "greedy"]
    assert main([*argv, "--phase3-order", "least-certain", "--log", str(log)]) == 0
    assert main(["mission", "--replay", str(log)]) == 0


@pytest.mark.parametrize(
    ("make", "message"),
    [
        (lambda: MissionConfig(phase3_order="far-end"), "phase3_order must be one of nearer-end"),
        (lambda: MissionConfig(phase3_order=""), "phase3_order must be one of"),
        (
            lambda: traverse(_vehicle(ALL_FLAT_ROW, _knowledge(True), (3, 0)), CORRIDOR, "x"),
            "phase 3 order must be one of",
        ),
    ],
)
def test_bad_orders(make, message: str) -> None:  # type: ignore[no-untyped-def]
    with pytest.raises(ReconInputError, match=message):
        make()


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["--phase3-order", "far-end"], "invalid choice"),
        (["--vehicles", "2", "--phase3-order", "least-certain"], "phase 3 order nearer-end or"),
    ],
)
def test_bad_options(argv: list[str], message: str, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["mission", "--n", "8", *argv]) == 2
    assert message in capsys.readouterr().err


@pytest.mark.slow
def test_a_fleet_flies_the_expected_order() -> None:
    """A fleet takes phase 3's ``expected`` order: audited, the right outcome on each seabed,
    and some of them flown otherwise than from the nearer end."""
    differs = 0
    for seed in range(4):
        sb = random_seabed(n=12, flat_fraction=0.55, correlation=1.5, seed=seed)
        logs = [
            run_fleet_mission(
                sb, FLEET, MissionConfig(time_limit=0.5, confidence=0.25, phase3_order=order)
            )
            for order in END_ORDERS
        ]
        for log in logs:
            audit_fleet(log, sb)
            assert log.outcome.value == ("corridor" if flat_corridor_exists(sb) else "no_passage")
        differs += logs[0].distance_m != logs[1].distance_m
    assert differs
