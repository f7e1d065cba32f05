"""The fleet study's tail: seabeds without a passage (seeds 11 and 12, flat 0.55, correlation
2) where a fleet of team rounds was slower than one vehicle, flown with the single vehicle's
barrier rules. Their numbers are fixed: a change that moves them shows here. Team rounds
(``search="plan"``) are compared with one vehicle after the lawnmower, as they fly; the path
search's fleet (its first vehicle flying alone, the default), from the launch, with one
vehicle on the defaults (no phase 1), which team rounds after the lawnmower do not beat."""

from __future__ import annotations

import pytest

from recon_opt.fleet.flight import FleetConfig, run_fleet_mission
from recon_opt.mission.loop import MissionConfig, run_mission
from recon_opt.models import Outcome
from recon_opt.models.fleet import DEFAULT_SPEED_MPS
from recon_opt.world.seabed import random_seabed

TAIL = {
    ("plan", 11): (6505.6, {2: 4649.6, 3: 4439.0}, 0.75),
    ("plan", 12): (7144.1, {2: 4952.9, 3: 4200.5}, 0.75),
    ("paths", 11): (3206.7, {2: 2418.6, 3: 1388.6}, 0.8),
    ("paths", 12): (4877.6, {2: 3850.2, 3: 1682.9}, 0.8),
}
"""Per search and seed: one vehicle's makespan (s), the fleets' by size, and the fraction of
one vehicle's makespan every fleet beats."""


@pytest.mark.parametrize(
    ("search", "seed"),
    [
        pytest.param(*key, marks=pytest.mark.slow) if key[0] == "plan" else key
        for key in sorted(TAIL)
    ],
)
def test_a_fleet_is_faster_than_one_vehicle_on_the_tail(search: str, seed: int) -> None:
    seabed = random_seabed(20, 0.55, 2.0, seed)
    alone, fleets, fraction = TAIL[search, seed]
    phase1 = "lawnmower" if search == "plan" else "auto"
    one = run_mission(seabed, MissionConfig(seed=seed, phase1=phase1))
    assert one.outcome is Outcome.NO_PASSAGE
    assert one.distance_m / DEFAULT_SPEED_MPS == pytest.approx(alone, abs=0.1)
    for k, makespan in fleets.items():
        cfg = MissionConfig(seed=seed, search=search)
        log = run_fleet_mission(seabed, FleetConfig.identical(k), cfg)
        assert log.outcome is Outcome.NO_PASSAGE
        assert log.makespan_s == pytest.approx(makespan, abs=0.1)
        assert log.makespan_s < fraction * alone
