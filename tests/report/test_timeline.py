"""The timeline: each vehicle's waits recomputed from its legs' start times, none for one
vehicle, and the drawing holds a bar per leg and a star per vehicle at each rendezvous."""

from __future__ import annotations

import pytest

from recon_opt.fleet.flight import FleetConfig, run_fleet_mission
from recon_opt.mission.loop import MissionConfig, run_mission
from recon_opt.models.fleet import FleetLog
from recon_opt.report.timeline import draw_timeline, waits
from recon_opt.world.seabed import random_seabed


@pytest.fixture(scope="module")
def fleet() -> FleetLog:
    seabed = random_seabed(14, 0.55, 2.0, 2)
    return run_fleet_mission(seabed, FleetConfig.identical(2), MissionConfig(time_limit=1.0))


def test_waits_are_the_gaps_between_legs(fleet: FleetLog) -> None:
    got = waits(fleet)
    for asset, v, starts in zip(fleet.assets, fleet.vehicles, fleet.leg_starts, strict=True):
        ends = [s + leg.length_m / asset.speed_mps for s, leg in zip(starts, v.legs, strict=True)]
        gaps = [b - a for a, b in zip(ends, starts[1:], strict=False) if b - a > 1e-6]
        assert got[asset.name] == pytest.approx(sum(gaps))


def test_one_vehicle_never_waits() -> None:
    log = run_mission(random_seabed(10, 0.55, 2.0, 1), MissionConfig(planner="greedy"))
    assert waits(log) == {"auv": 0.0}


def test_the_drawing(fleet: FleetLog) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots()
    draw_timeline(fleet, ax)
    bars = [c for c in ax.collections if type(c).__name__ == "PolyCollection"]
    legs = sum(len([leg for leg in v.legs if leg.length_m > 0]) for v in fleet.vehicles)
    assert sum(len(c.get_paths()) for c in bars) >= legs
    stars = sum(
        len(c.get_offsets()) for c in ax.collections if type(c).__name__ == "PathCollection"
    )
    assert stars == len(fleet.surfacings) * len(fleet.assets)
    assert [t.get_text() for t in ax.get_yticklabels()] == [a.name for a in fleet.assets]
    plt.close(fig)
