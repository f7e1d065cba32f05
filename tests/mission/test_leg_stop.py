"""Where a leg that decides ends (``leg_stop``): at the find, a cell at a time along its line,
or at its end; the missions stay right, and what a leg flown whole observes is the same."""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable

import numpy as np
import pytest

from recon_opt.mission.confirmation import broken
from recon_opt.mission.loop import MissionConfig, check_barrier, run_mission
from recon_opt.mission.vehicle import AUV, Decided
from recon_opt.models import Cell, CellState, Knowledge, Outcome, Phase, ReconInputError
from recon_opt.models.grid import supercover
from recon_opt.world.corridors import corridor_through, flat_corridor_exists
from recon_opt.world.seabed import random_seabed, seabed_from_ascii
from recon_opt.world.survey import cells_along
from tests.conftest import mission_refusal

ROW = seabed_from_ascii("\n".join("####.####" if r == 2 else "#" * 9 for r in range(9)))
"""Complex but for cell (2, 4)."""


def _vehicle(leg_stop: str) -> AUV:
    return AUV(ROW, math.inf, start=(0, 0), leg_stop=leg_stop)


def _flat_at(cell: Cell) -> Decided:
    return lambda known: known.at(cell) is CellState.FLAT


@pytest.mark.parametrize(
    ("target", "stop"),
    [
        ((2, 8), (2, 4)),  # along row 2: the flat cell is met at its own centre
        ((0, 8), (0, 8)),  # along row 0: never seen, the leg flown whole
        ((3, 8), (3, 8)),  # a row away: out of the track's view
    ],
)
def test_a_leg_stops_where_the_find_is_seen(target: tuple[int, int], stop: tuple[int, int]) -> None:
    v = _vehicle("find")
    v.pos = (target[0], 0)
    v.fly(target, Phase.PLAN, _flat_at((2, 4)))
    assert v.pos == stop
    assert v.legs[-1].end == stop
    assert v.distance == pytest.approx(math.dist((target[0], 0), stop) * ROW.cell_m)


def test_a_diagonal_leg_stops_on_its_line_having_seen_only_its_view() -> None:
    """The stop is the cell nearest the line at each step; the cells observed are the leg's
    view that came in view, the find among them."""
    sb = seabed_from_ascii("\n".join("#" * 12 if r != 5 else "#####.######" for r in range(12)))
    v = AUV(sb, math.inf, start=(0, 0), leg_stop="find")
    v.fly((11, 10), Phase.PLAN, _flat_at((5, 5)))
    r, c = v.pos
    assert abs(c - r * 10 / 11) <= 0.5 + 1e-9  # on the line from (0, 0) to (11, 10)
    assert v.pos != (11, 10)
    observed = set(v.legs[-1].observed)
    assert (5, 5) in observed
    assert observed <= set(cells_along([(0, 0), (11, 10)], v.swath))


@pytest.mark.parametrize("seed", range(4))
def test_a_leg_flown_whole_observes_what_it_does_at_once(seed: int) -> None:
    """With a decision that no leg makes, ``find`` flies the legs of ``end`` and observes the
    same cells (in the order they come in view, a step at a time)."""
    sb = random_seabed(12, 0.5, 1.0, seed)
    flights = []
    for stop in ("find", "end"):
        v = AUV(sb, math.inf, leg_stop=stop)
        for target in [(11, 3), (2, 9), (7, 0), (0, 11)]:
            v.fly(target, Phase.PLAN, lambda known: False)
        legs = [(leg.start, leg.end, leg.length_m, sorted(leg.observed)) for leg in v.legs]
        flights.append((legs, v.knowledge))
    assert flights[0] == flights[1]


def test_a_barrier_check_stops_at_its_flat_cell() -> None:
    """The check flies towards the far cell of the barrier and stops where a flat one is
    seen; with ``end`` it flies on to the leg's end."""
    stops = {}
    for leg_stop in ("find", "end"):
        v = _vehicle(leg_stop)
        v.pos = (2, 0)
        v.knowledge = Knowledge.unknown(9, ROW.side_m)
        record = check_barrier(v, ((2, 4), (2, 8)), 0.0, route=[(2, 8), (2, 4)])
        stops[leg_stop] = (v.pos, record.plan)
    assert stops["find"] == ((2, 4), ((2, 0), (2, 4)))
    assert stops["end"][0] == (2, 8)


def test_an_attempt_stops_at_its_complex_cell() -> None:
    sb = seabed_from_ascii("\n".join("....#...." if r == 0 else "." * 9 for r in range(9)))
    corridor = corridor_through([(0, 0), (0, 8)], Knowledge.unknown(sb.n, sb.side_m))
    v = AUV(sb, math.inf, start=(0, 0), leg_stop="find")
    v.fly((0, 8), Phase.CONFIRM, broken(corridor))
    assert v.pos == (0, 4)


@pytest.mark.parametrize(("search", "seed"), [("plan", 2), ("plan", 5), ("paths", 2), ("paths", 7)])
def test_missions_stopping_at_finds_are_right(search: str, seed: int) -> None:
    """Right outcome (the mission's audit) with either stop; the two fly the same survey."""
    sb = random_seabed(16, 0.55, 1.0, seed)
    logs = {s: run_mission(sb, MissionConfig(search=search, leg_stop=s)) for s in ("find", "end")}
    for log in logs.values():
        assert (log.outcome is Outcome.CORRIDOR) == flat_corridor_exists(sb)
    survey = [[leg for leg in log.legs if leg.phase is Phase.SURVEY] for log in logs.values()]
    assert survey[0] == survey[1]


def test_logs_without_the_leg_stop_replay_with_whole_legs() -> None:
    from recon_opt.options.replay import PREDATED_SETTINGS

    assert PREDATED_SETTINGS["leg_stop"] == "end"


@pytest.mark.parametrize(
    ("make", "message"),
    [
        (
            lambda: MissionConfig(leg_stop="middle"),
            "leg_stop must be one of find, end, got 'middle'",
        ),
        (
            lambda: MissionConfig(leg_stop=None),  # type: ignore[arg-type]
            "leg_stop must be one of find, end, got None",
        ),
        (lambda: AUV(ROW, 1e4, leg_stop="Find"), "leg_stop must be one of find, end, got 'Find'"),
    ],
)
def test_bad_leg_stops_are_refused(make: Callable[[], object], message: str) -> None:
    with pytest.raises(ReconInputError) as info:
        make()
    assert message in str(info.value)


def test_a_bad_leg_stop_exits_2(capsys: pytest.CaptureFixture[str]) -> None:
    assert "invalid choice: 'middle'" in mission_refusal(["--leg-stop", "middle"], capsys)


@pytest.mark.parametrize("seed", range(6))
def test_a_leg_cut_short_keeps_out_of_the_zones(seed: int) -> None:
    """The cell nearest the line at a step can put the segment from the leg's start across a
    no-fly cell's corner: a leg stops only where that segment is clear, on a cell its line
    meets, and having observed only cells of its swath."""
    rng = np.random.default_rng(seed)
    rows = ["".join("X" if rng.random() < 0.08 else "." for _ in range(14)) for _ in range(14)]
    sb = seabed_from_ascii("\n".join(rows))
    v = AUV(sb, math.inf, start=next(c for c in np.ndindex(14, 14) if rows[c[0]][c[1]] == "."))
    v.leg_stop = "find"
    free = [c for c in np.ndindex(14, 14) if rows[c[0]][c[1]] == "."]
    for _ in range(25):
        target = free[int(rng.integers(len(free)))]
        route = v.waters.path(v.pos, target)
        view = {c for a, b in itertools.pairwise(route) for c in cells_along([a, b])}
        find = sorted(view)[int(rng.integers(len(view)))] if view else target
        legs = len(v.legs)
        v.fly(target, Phase.PLAN, _flat_at(find))
        for leg, (a, b) in zip(v.legs[legs:], itertools.pairwise(route), strict=False):
            assert leg.start == a
            assert v.waters.clear(leg.start, leg.end)
            assert leg.end in supercover(a, b)
            assert set(leg.observed) <= set(cells_along([a, b]))


@pytest.mark.parametrize("seed", range(3))
def test_a_general_leg_flown_whole_looks_as_at_once(seed: int) -> None:
    """The general world's vehicle, a sonar that errs: with a decision that no leg makes,
    ``find`` draws the same looks in the same order and decides the same verdicts as
    ``end``."""
    from recon_opt.mission.sensing import SensingAUV
    from recon_opt.models.sensor import Sensing, Sensor
    from recon_opt.world.terrain import random_mined_seabed

    rho = (0.02, 0.02, 0.02, 0.02)
    truth = random_mined_seabed(12, (0.45, 0.25, 0.15, 0.15), 2.0, seed, mine_density=rho)
    sensing = Sensing(Sensor.default(), rho, 0.08)
    flights = []
    for stop in ("find", "end"):
        v = SensingAUV(truth, sensing, math.inf, seed=seed, leg_stop=stop)
        for target in [(11, 3), (2, 9), (7, 0), (0, 11)]:
            v.fly(target, Phase.PLAN, lambda known: False)
        flights.append((v.legs, v.looks, v.verdicts.tolist(), v.knowledge))
    assert flights[0] == flights[1]
