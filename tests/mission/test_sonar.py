"""Missions and baselines fly the sonar's swath: full coverage's rows a swath apart at any cell
size, what each leg observed re-checked, waypoints covering what is in view of them, and the
sonar's range in every log."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from recon_opt.fleet.flight import FleetConfig, run_fleet_mission
from recon_opt.mission.baselines import coverage_rows, run_baseline, seebyte_lanes
from recon_opt.mission.loop import MissionConfig, run_mission
from recon_opt.mission.summaries import final_knowledge
from recon_opt.models import AnchorLayers, CellState, Knowledge, MissionLog, Seabed
from recon_opt.models.fleet import Asset
from recon_opt.world.hypotheses import build_instance
from recon_opt.world.seabed import random_seabed
from recon_opt.world.survey import cells_along, lawnmower_route
from recon_opt.world.swath import Swath

FULL_20_M = 39_900.0
"""Full coverage of 20 × 20 cells of 100 m: 20 rows of 1.9 km and 19 steps of 100 m."""


@pytest.mark.parametrize("n", [40, 50])
def test_full_coverage_flies_as_far_at_finer_cells(n: int) -> None:
    """Rows a swath apart: 20 rows over 2 km whatever the cell, so as many metres as with
    100 m cells to within a row, and every cell observed."""
    sb = random_seabed(n, 0.3, 2.0, seed=4)
    log = run_baseline(sb, "full")
    row_m = (n - 1) * sb.cell_m
    assert len(coverage_rows(Swath.of(sb))) == 20
    assert abs(log.distance_by_phase()["coverage"] - FULL_20_M) <= row_m
    assert log.observed_fraction == 1.0


def test_coverage_rows_fill_in_what_a_narrow_sonar_leaves() -> None:
    """A sonar narrower than half a cell sees only the row it flies: every row is flown."""
    assert coverage_rows(Swath(20, 100.0, 20.0)) == list(range(20))
    assert coverage_rows(Swath(20, 100.0, 150.0)) == [1, 4, 7, 10, 13, 16, 19]


def test_seebyte_lanes_are_spaced_by_what_a_diagonal_observes() -> None:
    """Three cells with 100 m, 50 m and 40 m cells; five with 25 m cells."""
    for n, step in [(20, 3), (40, 3), (50, 3), (80, 5)]:
        lanes = seebyte_lanes(Swath(n, 2000 / n))
        offsets = sorted({c - r for (r, c), _ in lanes[::2]})
        assert {b - a for a, b in itertools.pairwise(offsets)} == {step}


def _recheck(log: MissionLog, sb: Seabed) -> None:
    """Every leg observed, for the first time, only cells its swath covers, and the start's
    view with the legs is what the mission says it observed."""
    swath = Swath.of(sb, log.sonar_range_m)
    seen = set(swath.view(log.legs[0].start))
    for leg in log.legs:
        covered = set(swath.leg(leg.start, leg.end))
        assert set(leg.observed) <= covered
        assert not set(leg.observed) & seen
        assert covered <= seen | set(leg.observed)
        seen |= set(leg.observed)
    assert len(seen) / sb.n**2 == pytest.approx(log.observed_fraction)
    assert final_knowledge(log, sb).observed_fraction == pytest.approx(log.observed_fraction)


@pytest.mark.parametrize("sonar", [50.0, 90.0])
def test_a_fine_grid_mission_flies_and_records_its_sonar(sonar: float) -> None:
    sb = random_seabed(16, 0.55, 1.5, seed=3, side_m=640.0)  # 40 m cells
    log = run_mission(sb, MissionConfig(planner="greedy", sonar_range_m=sonar))
    assert log.sonar_range_m == sonar
    _recheck(log, sb)


def test_a_wider_sonar_observes_more_of_the_lawnmower() -> None:
    sb = random_seabed(40, 0.5, 2.0, seed=1)
    narrow = run_baseline(sb, "oracle", sonar_range_m=20.0)
    wide = run_baseline(sb, "oracle")
    assert narrow.distance_by_phase()["survey"] == wide.distance_by_phase()["survey"]
    # narrower than half a cell: the cells the lawnmower's track touches
    surveyed = {(0, 0)} | {
        c for leg in narrow.legs if leg.phase.value == "survey" for c in leg.observed
    }
    assert surveyed == set(cells_along(lawnmower_route(40)))
    assert wide.observed_fraction > narrow.observed_fraction
    _recheck(wide, sb)


def test_a_waypoint_covers_the_hypotheses_in_view_of_it() -> None:
    """On 40 m cells a waypoint covers a hypothesis whose track passes the next cell, with an
    unknown cell there; with the track's cells alone it covers only its own."""
    n = 9
    state = np.full((n, n), CellState.UNKNOWN, dtype=np.int8)
    state[:, [0, 4, 8]] = CellState.COMPLEX
    state[3, [0, 4, 8]] = state[5, [0, 4, 8]] = CellState.FLAT
    kn = Knowledge(state, n * 40.0)
    layers = AnchorLayers.initial(n)
    wide = build_instance(kn, layers, (0, 0), swath=Swath.of(kn))
    narrow = build_instance(kn, layers, (0, 0))
    assert wide.waypoints == narrow.waypoints
    for w, cov in zip(narrow.waypoints, narrow.coverage, strict=True):
        assert all(w.cell in narrow.hypotheses[k].cells for k in cov)
    covered_wide = sum(len(c) for c in wide.coverage)
    covered_narrow = sum(len(c) for c in narrow.coverage)
    assert covered_wide > covered_narrow
    swath = Swath.of(kn)
    for w, cov in zip(wide.waypoints, wide.coverage, strict=True):
        view = {c for c in swath.view(w.cell) if kn.at(c) is CellState.UNKNOWN}
        for k in cov:
            assert view & set(wide.hypotheses[k].cells)


def test_a_fleet_flies_each_vehicles_sonar() -> None:
    sb = random_seabed(16, 0.55, 1.5, seed=2, side_m=800.0)  # 50 m cells
    fleet = FleetConfig((Asset("wide", sonar_range_m=75.0), Asset("narrow", sonar_range_m=25.0)))
    log = run_fleet_mission(sb, fleet, MissionConfig(time_limit=1.0))
    assert [v.sonar_range_m for v in log.vehicles] == [75.0, 25.0]
    for v in log.vehicles:
        if v.legs:
            swath = Swath.of(sb, v.sonar_range_m)
            for leg in v.legs:
                assert set(leg.observed) <= set(swath.leg(leg.start, leg.end))
    same = FleetConfig.identical(2, sonar_range_m=60.0)
    assert {a.sonar_range_m for a in same.assets} == {60.0}


def test_a_plan_flies_to_a_known_waypoint_while_its_view_holds_unknown_cells() -> None:
    """A waypoint seen complex on the way is flown to when cells in view of it are still
    unknown (they are what the plan counted on), and skipped once all are known."""
    from recon_opt.mission.vehicle import AUV
    from recon_opt.models import Phase
    from recon_opt.world.seabed import seabed_from_ascii

    sb = seabed_from_ascii("\n".join(["#" * 9] * 9), side_m=9 * 40.0)  # 40 m cells
    v = AUV(sb, 10_000.0, start=(4, 0))
    v.fly((4, 3), Phase.PLAN)
    assert v.knowledge.at((4, 4)) is CellState.COMPLEX  # one past the end, 40 m away
    assert v.knowledge.at((3, 4)) is CellState.UNKNOWN  # √2 cells, 57 m from the end
    assert v.fly_plan([(4, 4)]) is None
    assert v.pos == (4, 4)
    flown = len(v.legs)
    assert v.fly_plan([(4, 3)]) is None
    assert len(v.legs) == flown
