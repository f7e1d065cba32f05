"""A fleet in the general world: the two-class fleet as its exact special case, knowledge merged
at a rendezvous as every look counted once, corridors certified at r* within the rendezvous
commitments, and the audit of the risk the fleet reports."""

from __future__ import annotations

import dataclasses
import threading

import numpy as np
import pytest

from recon_opt.fleet.flight import FleetConfig, run_fleet_mission
from recon_opt.fleet.general import (
    SensingFleetVehicle,
    audit_general_fleet,
    run_general_fleet_mission,
)
from recon_opt.mission.audit import AuditError
from recon_opt.mission.loop import MissionConfig
from recon_opt.models import Outcome, Phase
from recon_opt.models.classes import TODAYS_MINES
from recon_opt.models.evidence import Evidence
from recon_opt.models.fleet import Asset
from recon_opt.models.sensor import Sensing, Sensor
from recon_opt.report.general_figures import mission_posterior
from recon_opt.world.risk import corridor_risk
from recon_opt.world.terrain import random_mined_seabed
from tests.marks import fast_first

RHO = (0.03, 0.03, 0.03, 0.03)
MIX = (0.45, 0.25, 0.15, 0.15)


@pytest.mark.parametrize(("seed", "k"), fast_first([(s, k) for s in range(4) for k in (2, 3)], 2))
def test_the_two_class_fleet_flies_as_before(seed: int, k: int) -> None:
    """Two classes, a perfect sensor and today's mines: every vehicle flies the two-class
    fleet's legs (of team rounds, as a general fleet plans), to the same outcome at the same
    time."""
    truth = random_mined_seabed(14, (0.55, 0.0, 0.0, 0.45), 2.0, seed, mine_density=TODAYS_MINES)
    cfg = MissionConfig(seed=seed, search="plan")
    today = run_fleet_mission(truth.seabed, FleetConfig.identical(k), cfg)
    general = run_general_fleet_mission(
        truth, Sensing(Sensor.perfect(), TODAYS_MINES), FleetConfig.identical(k), cfg
    )
    assert general.outcome is today.outcome
    assert general.makespan_s == today.makespan_s
    assert [v.legs for v in general.vehicles] == [v.legs for v in today.vehicles]
    assert general.risk is not None
    assert general.risk.missed_mines == 0


def _vehicles(seed: int = 5) -> list[SensingFleetVehicle]:
    truth = random_mined_seabed(12, MIX, 2.0, seed, mine_density=RHO)
    sensing = Sensing(Sensor.default(), RHO)
    return [
        SensingFleetVehicle(
            truth, sensing, Asset(f"auv{k + 1}"), start, threading.Event(), 1, (seed, 2, k)
        )
        for k, start in enumerate([(0, 0), (11, 11)])
    ]


def test_a_rendezvous_counts_every_look_once() -> None:
    """After each hearing, every vehicle's evidence is the sum of all the vehicles' own looks,
    and hearing again adds nothing."""
    a, b = _vehicles()
    a.fly_route([(0, 11), (2, 11), (2, 0)], Phase.SURVEY)
    b.fly_route([(11, 0), (9, 0), (9, 11)], Phase.SURVEY)
    for _ in range(2):
        for v in (a, b):
            v.hear([a, b])
            expected = Evidence.none(12).with_looks([*a.own, *b.own])
            assert np.array_equal(v.evidence.passes, expected.passes)
            assert np.array_equal(v.evidence.readings, expected.readings)
            assert np.array_equal(v.evidence.detected, expected.detected)
            assert len(v.looks) == len(a.own) + len(b.own)
    a.fly_route([(5, 5), (5, 11)], Phase.PLAN)
    b.hear([a, b])
    assert len(b.looks) == len(a.own) + len(b.own)


def test_a_cell_held_blocked_by_one_is_blocked_for_all() -> None:
    a, b = _vehicles()
    a.fly_route([(0, 11)], Phase.SURVEY)
    a.block((0, 5))
    b.hear([a, b])
    assert (0, 5) in b.held
    assert b.knowledge.at((0, 5)).name == "COMPLEX"


@pytest.mark.parametrize("seed", fast_first(range(6), 2))
def test_a_four_class_fleet_certifies_its_corridor_and_keeps_its_rendezvous(seed: int) -> None:
    """Every rendezvous kept (the audit), the corridor's risk within r* recomputed from the
    deciding vehicle's looks, and the mission the same on a second flight."""
    truth = random_mined_seabed(16, MIX, 2.0, seed, mine_density=RHO)
    sensing = Sensing(Sensor.default(), RHO)
    cfg = MissionConfig(seed=seed)
    log = run_general_fleet_mission(truth, sensing, FleetConfig.identical(2), cfg)
    assert log.outcome in (Outcome.CORRIDOR, Outcome.NO_PASSAGE)
    assert log.risk is not None
    if log.outcome is Outcome.CORRIDOR:
        assert log.risk.risk is not None
        assert log.risk.risk <= sensing.max_risk
    again = run_general_fleet_mission(truth, sensing, FleetConfig.identical(2), cfg)
    assert [v.legs for v in again.vehicles] == [v.legs for v in log.vehicles]
    assert again.risk == log.risk


def test_lost_exchanges_and_vehicles_that_never_surface_fly_the_general_world() -> None:
    truth = random_mined_seabed(14, MIX, 2.0, 2, mine_density=RHO)
    sensing = Sensing(Sensor.default(), RHO)
    for fleet in (
        FleetConfig.identical(2, comms_loss=0.5),
        FleetConfig.identical(2, surfacing=False),
    ):
        log = run_general_fleet_mission(truth, sensing, fleet, MissionConfig(seed=2))
        assert log.outcome in (Outcome.CORRIDOR, Outcome.NO_PASSAGE)


def test_the_audit_rejects_a_risk_reported_too_low() -> None:
    truth = random_mined_seabed(14, MIX, 2.0, 0, mine_density=RHO)
    sensing = Sensing(Sensor.default(), RHO)
    log = run_general_fleet_mission(truth, sensing, FleetConfig.identical(2), MissionConfig())
    assert log.outcome is Outcome.CORRIDOR
    assert log.risk is not None
    assert log.risk.risk
    mine = mission_posterior(log)[1].mine
    assert corridor_risk(log.vehicles[0].corridor_cells, mine) == pytest.approx(log.risk.risk)
    low = dataclasses.replace(log, risk=dataclasses.replace(log.risk, risk=log.risk.risk / 2))
    with pytest.raises(AuditError, match="risk"):
        audit_general_fleet(low, truth)
