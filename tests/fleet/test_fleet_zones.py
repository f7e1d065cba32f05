"""Fleets among the exclusion zones off Portsmouth Harbour's mouth: no leg of any vehicle meets
a zone (independent geometry, as for one vehicle), every rendezvous is in free water, and a
fleet that never surfaces keeps out of them too; in both worlds."""

from __future__ import annotations

import pytest

from recon_opt.fleet.flight import FleetConfig, run_fleet_mission
from recon_opt.fleet.general import run_general_fleet_mission
from recon_opt.mission.loop import MissionConfig
from recon_opt.models import Seabed
from recon_opt.models.classes import MinedSeabed
from tests.mission.test_zones import SENSING, _legs_meeting_zones, general_truth, seabed

__all__ = ["general_truth", "seabed"]  # the fixtures, shared with the single vehicle's tests


@pytest.mark.parametrize(
    ("vehicles", "surfacing"), [(2, True), (3, True), (2, False)], ids=["2", "3", "2 alone"]
)
def test_a_fleet_keeps_out_of_the_zones(seabed: Seabed, vehicles: int, surfacing: bool) -> None:
    fleet = FleetConfig.identical(vehicles, surfacing=surfacing)
    log = run_fleet_mission(seabed, fleet, MissionConfig(seed=2, time_limit=1.0))
    assert _legs_meeting_zones(log) == []
    zones = set(seabed.no_fly_cells)
    assert not {s.place for s in log.surfacings} & zones
    assert not set(log.vehicles[0].corridor_cells) & zones


def test_a_general_fleet_keeps_out_of_the_zones(general_truth: MinedSeabed) -> None:
    log = run_general_fleet_mission(
        general_truth, SENSING, FleetConfig.identical(2), MissionConfig(seed=4, time_limit=1.0)
    )
    assert _legs_meeting_zones(log) == []
    assert log.risk is not None
    assert not {look.cell for look in log.risk.looks} & set(general_truth.no_fly_cells)
