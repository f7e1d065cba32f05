"""The fleet study's tail for a fleet of team rounds (``search="plan"``): seabeds where a fleet
was slower than one vehicle (seed 11 and 12, flat 0.55, correlation 2, no passage), flown with
the single vehicle's barrier rules (weighed and routed by expected distance). Their numbers are
fixed: a change that moves them shows here. The one vehicle flies the lawnmower first, as this
fleet does (it plans its rounds on the survey's hypotheses); the path-search fleet from the
launch is in tests/fleet/test_path_search.py."""

from __future__ import annotations

import pytest

from recon_opt.fleet.flight import FleetConfig, run_fleet_mission
from recon_opt.mission.loop import MissionConfig, run_mission
from recon_opt.models import Outcome
from recon_opt.models.fleet import DEFAULT_SPEED_MPS
from recon_opt.world.seabed import random_seabed

TAIL = {
    11: (6505.6, {2: 4649.6, 3: 4439.0}),
    12: (7144.1, {2: 4952.9, 3: 4200.5}),
}
"""Per seed: one vehicle's makespan (s), and the fleets' by size."""


@pytest.mark.slow
@pytest.mark.parametrize("seed", sorted(TAIL))
def test_a_fleet_is_faster_than_one_vehicle_on_the_tail(seed: int) -> None:
    seabed = random_seabed(20, 0.55, 2.0, seed)
    alone, fleets = TAIL[seed]
    one = run_mission(seabed, MissionConfig(seed=seed, phase1="lawnmower"))
    assert one.outcome is Outcome.NO_PASSAGE
    assert one.distance_m / DEFAULT_SPEED_MPS == pytest.approx(alone, abs=0.1)
    for k, makespan in fleets.items():
        cfg = MissionConfig(seed=seed, search="plan")
        log = run_fleet_mission(seabed, FleetConfig.identical(k), cfg)
        assert log.outcome is Outcome.NO_PASSAGE
        assert log.makespan_s == pytest.approx(makespan, abs=0.1)
        assert log.makespan_s < 0.75 * alone
