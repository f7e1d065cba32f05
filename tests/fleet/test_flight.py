"""Fleet missions: hand-made and random seabeds, the timeline, lost exchanges, plan failures that
keep their rendezvous, vehicles that never surface, the audit, bad fleets and endurance."""

from __future__ import annotations

import dataclasses
import math
import threading

import numpy as np
import pytest

from recon_opt.fleet.flight import FleetConfig, audit_fleet, run_fleet_mission
from recon_opt.mission.loop import AuditError, MissionConfig
from recon_opt.models import Outcome, ReconInputError, Seabed
from recon_opt.models.fleet import Asset, FleetLog
from recon_opt.world.corridors import flat_corridor_exists
from recon_opt.world.seabed import random_seabed, seabed_from_ascii
from recon_opt.world.survey import cells_along, lawnmower_route, lawnmower_shares, route_length_m
from tests.mission.test_loop import HAND_MAPS

QUICK = MissionConfig(time_limit=0.5)


def _right(log: FleetLog, seabed: Seabed) -> bool:
    want = Outcome.CORRIDOR if flat_corridor_exists(seabed) else Outcome.NO_PASSAGE
    return log.outcome is want


# ------------------------------------------------------------------ bad input
@pytest.mark.parametrize(
    ("make", "message"),
    [
        (lambda: Asset(""), "name must be a non-empty text"),
        (lambda: Asset("a", speed_mps=0), "vehicle 'a': speed must be a positive number"),
        (lambda: Asset("a", endurance_m=math.inf), "endurance must be a positive number"),
        (lambda: Asset("a", start=(1, -2)), "start must be a cell"),
        (lambda: FleetConfig(()), "at least one vehicle"),
        (lambda: FleetConfig((Asset("a"), Asset("a"))), "name 'a' appears twice"),
        (lambda: FleetConfig((Asset("a"),), rendezvous_every_s=-1), "rendezvous every"),
        (lambda: FleetConfig((Asset("a"),), window_s=1800), "window must be"),
        (lambda: FleetConfig((Asset("a"),), comms_loss=1.5), "comms loss must be"),
        (lambda: FleetConfig((Asset("a"),), surfacing=1), "surfacing must be true or false"),
        (
            lambda: FleetConfig((Asset("a"),), comms_loss=0.3, surfacing=False),
            "comms loss 0.3 needs surfacing",
        ),
        (lambda: FleetConfig.identical(0), "vehicles must be a whole number"),
        (
            lambda: run_fleet_mission(
                random_seabed(n=8), FleetConfig.identical(2), MissionConfig(planner="greedy")
            ),
            "planned as a team",
        ),
        (
            lambda: run_fleet_mission(
                random_seabed(n=8), FleetConfig.identical(2), MissionConfig(objective="mf")
            ),
            "coverage objective",
        ),
        (
            lambda: run_fleet_mission(random_seabed(n=8), FleetConfig((Asset("a", start=(9, 0)),))),
            "start \\[9, 0\\] is outside the 8x8 grid",
        ),
    ],
)
def test_bad_fleets(make, message: str) -> None:  # type: ignore[no-untyped-def]
    with pytest.raises(ReconInputError, match=message):
        make()


# --------------------------------------------------------------- fleet missions
@pytest.mark.parametrize("loss", [0.0, 1.0])
@pytest.mark.parametrize("k", [2, 3])
@pytest.mark.parametrize("name", sorted(HAND_MAPS))
def test_hand_made_maps(name: str, k: int, loss: float) -> None:
    """Maps with known answers give them, with every exchange kept or every one lost."""
    sb = seabed_from_ascii(HAND_MAPS[name])
    log = run_fleet_mission(sb, FleetConfig.identical(k, comms_loss=loss), QUICK)
    assert _right(log, sb), name
    assert all(s.exchanged is (loss == 0.0) for s in log.surfacings)


@pytest.mark.parametrize("seed", range(4))
def test_random_seabeds_and_the_timeline(seed: int) -> None:
    """Right outcomes; each vehicle's legs follow one another in time; every rendezvous has
    every vehicle at its place at one time inside its window; no leg begins after the
    decision."""
    sb = random_seabed(n=12, flat_fraction=0.55, seed=seed)
    fleet = FleetConfig.identical(2 + seed % 2, rendezvous_every_s=900.0, window_s=120.0)
    log = run_fleet_mission(sb, fleet, QUICK)
    assert _right(log, sb)
    assert log.distance_m == pytest.approx(sum(v.distance_m for v in log.vehicles))
    for v, a, starts in zip(log.vehicles, log.assets, log.leg_starts, strict=True):
        assert len(starts) == len(v.legs)
        for leg, began, nxt in zip(v.legs, starts, starts[1:], strict=False):
            assert nxt >= began + leg.length_m / a.speed_mps - 1e-6
        assert all(began < log.makespan_s for began in starts)
    for s in log.surfacings:
        assert s.window[0] <= s.time_s <= s.window[1]
        for v, flown in zip(log.vehicles, s.legs, strict=True):
            assert v.legs[flown - 1].end == s.place


def test_one_seed_fixes_a_fleet_mission() -> None:
    sb = random_seabed(n=12, seed=5)
    fleet = FleetConfig.identical(2, comms_loss=0.5)
    a, b = (run_fleet_mission(sb, fleet, QUICK) for _ in range(2))
    assert [v.legs for v in a.vehicles] == [v.legs for v in b.vehicles]
    assert a.surfacings == b.surfacings
    assert a.makespan_s == b.makespan_s


def test_a_lost_exchange_keeps_knowledge_apart_and_the_place() -> None:
    """Exchanges fail as the seeded draws say; after a lost one each vehicle plans alone on
    what it saw, and the fleet meets again at the same place."""
    sb = random_seabed(n=12, flat_fraction=0.55, seed=1)
    fleet = FleetConfig.identical(2, rendezvous_every_s=900.0, window_s=120.0, comms_loss=0.5)
    cfg = dataclasses.replace(QUICK, seed=3)
    log = run_fleet_mission(sb, fleet, cfg)
    draws = np.random.default_rng([cfg.seed, 13]).random(len(log.surfacings))
    assert [s.exchanged for s in log.surfacings] == list(draws >= 0.5)
    lost = [i for i, s in enumerate(log.surfacings) if not s.exchanged]
    assert lost, "the seed was chosen to lose an exchange"
    for i in lost:
        if i + 1 < len(log.surfacings):
            assert log.surfacings[i + 1].place == log.surfacings[i].place
    notes = [r.note for v in log.vehicles for r in v.rounds]
    assert any(note.startswith("alone, exchange lost") for note in notes)


def test_a_plan_failure_keeps_its_rendezvous() -> None:
    """A flat cell planted at a waypoint of a vehicle's team plan: that vehicle replans alone
    at it, and is still at the next rendezvous inside its window."""
    base = random_seabed(n=12, flat_fraction=0.55, seed=1)
    fleet = FleetConfig.identical(2)
    log = run_fleet_mission(base, fleet, QUICK)
    k, record = next(
        (k, r)
        for k, v in enumerate(log.vehicles)
        for r in v.rounds
        if r.note.startswith("team of") and len(r.plan) > 2 and not base.flat[r.plan[1]]
    )
    cell = record.plan[1]
    flat = np.array(base.flat)
    flat[cell] = True
    planted = Seabed(flat, base.side_m)
    log2 = run_fleet_mission(planted, fleet, QUICK)
    mine = log2.vehicles[k]
    replan = next(r for r in mine.replans if r.cell == cell)
    assert replan.cause == f"wp_r{cell[0]}_c{cell[1]} found flat"
    after = [s for s in log2.surfacings if s.legs[k] > 0]
    met = next(s for s in after if mine.legs[s.legs[k] - 1].round >= replan.round)
    assert mine.legs[met.legs[k] - 1].end == met.place
    assert met.window[0] <= met.time_s <= met.window[1]


def test_a_set_stop_flag_interrupts_the_fleet() -> None:
    stop = threading.Event()
    stop.set()
    log = run_fleet_mission(random_seabed(n=10), FleetConfig.identical(2), QUICK, stop=stop)
    assert log.outcome is Outcome.INTERRUPTED
    assert log.distance_m == 0


@pytest.mark.parametrize("k", [2, 3])
@pytest.mark.parametrize("name", sorted(HAND_MAPS))
def test_vehicles_that_never_surface_on_hand_made_maps(name: str, k: int) -> None:
    """The baseline without rendezvous gives the known answers, and has no rendezvous."""
    sb = seabed_from_ascii(HAND_MAPS[name])
    log = run_fleet_mission(sb, FleetConfig.identical(k, surfacing=False), QUICK)
    assert _right(log, sb), name
    assert log.surfacings == ()


@pytest.mark.parametrize("seed", range(3))
def test_vehicles_that_never_surface_fly_missions_of_their_own(seed: int) -> None:
    """Each vehicle flies its lawnmower piece first and then the rest of the lawnmower, on
    what it alone sees; the first decision ends the fleet: no leg begins after it, and it is
    when the decider's last leg ends."""
    sb = random_seabed(n=12, flat_fraction=0.55, seed=seed)
    log = run_fleet_mission(sb, FleetConfig.identical(2, surfacing=False), QUICK)
    assert _right(log, sb)
    shares = [s[::-1] if k % 2 else s for k, s in enumerate(lawnmower_shares(12, [1, 1]))]
    observed = set(cells_along(list(lawnmower_route(12))))
    for v, share, starts in zip(log.vehicles, shares, log.leg_starts, strict=True):
        assert all(began < log.makespan_s for began in starts)
        seen = {share[0]} | {c for leg in v.legs for c in leg.observed}
        if v.distance_m >= route_length_m(lawnmower_route(12), sb.cell_m):
            assert observed <= seen
        assert set(cells_along(list(share))) & seen
    ends = [
        starts[-1] + v.legs[-1].length_m / a.speed_mps
        for v, a, starts in zip(log.vehicles, log.assets, log.leg_starts, strict=True)
    ]
    assert any(end == pytest.approx(log.makespan_s) for end in ends)


def test_the_audit_catches_a_missed_rendezvous() -> None:
    sb = random_seabed(n=12, flat_fraction=0.55, seed=0)
    log = run_fleet_mission(sb, FleetConfig.identical(2, rendezvous_every_s=900.0), QUICK)
    assert log.surfacings
    moved = dataclasses.replace(log.surfacings[0], place=(11, 11))
    with pytest.raises(AuditError, match="not where it surfaced"):
        audit_fleet(dataclasses.replace(log, surfacings=(moved, *log.surfacings[1:])), sb)
    late = dataclasses.replace(log.surfacings[0], time_s=log.surfacings[0].window[1] + 5)
    with pytest.raises(AuditError, match="outside its window"):
        audit_fleet(dataclasses.replace(log, surfacings=(late, *log.surfacings[1:])), sb)


def test_endurance_ends_a_fleet_mission() -> None:
    """Vehicles that can fly little past their pieces of the lawnmower run out of endurance
    before a decision, and none flies past it."""
    sb = random_seabed(n=20, seed=0)
    log = run_fleet_mission(sb, FleetConfig.identical(2, endurance_m=4200.0), QUICK)
    assert log.outcome is Outcome.ENDURANCE
    assert all(v.distance_m <= 4200.0 + 1e-6 for v in log.vehicles)
