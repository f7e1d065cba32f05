"""The fleet's path search: vehicles attempting at once from the corners, surfacing in place."""

from __future__ import annotations

import threading
from collections.abc import Callable

import numpy as np
import pytest

from recon_opt.fleet.flight import FleetConfig, run_fleet_mission
from recon_opt.fleet.general import run_general_fleet_mission
from recon_opt.fleet.path_search import Attempt, fly_attempt_by, launches
from recon_opt.fleet.vehicle import ARRIVAL_MARGIN_S, FleetVehicle
from recon_opt.mission.loop import MissionConfig, run_mission
from recon_opt.models import Outcome, Phase, ReconInputError, Seabed
from recon_opt.models.acoustic import Modem
from recon_opt.models.fleet import DEFAULT_SPEED_MPS, Asset
from recon_opt.models.sensor import Sensing, Sensor
from recon_opt.world.seabed import random_seabed, seabed_from_ascii
from recon_opt.world.terrain import random_mined_seabed

PATHS = MissionConfig(search="paths")


@pytest.mark.parametrize(
    ("n", "k", "cells"),
    [
        (20, 1, [(0, 0)]),
        (20, 2, [(0, 0), (19, 19)]),
        (10, 4, [(0, 0), (9, 9), (0, 9), (9, 0)]),
        (10, 5, [(0, 0), (9, 9), (0, 9), (9, 0), (0, 4)]),
    ],
)
def test_vehicles_are_launched_at_the_corners(n: int, k: int, cells: list[tuple[int, int]]) -> None:
    assert launches(n, k) == cells


@pytest.mark.parametrize("k", [1, 2, 3])
@pytest.mark.parametrize("loss", [0.0, 0.5])
@pytest.mark.parametrize("seed", range(4))
def test_random_seabeds_get_the_right_outcome_and_surface_in_place(
    seed: int, loss: float, k: int
) -> None:
    """The mission's audit checks the outcome against the truth and each vehicle where it
    surfaced, inside the window; each surfacing lists every vehicle's own place."""
    seabed = random_seabed(14, 0.55, 2.0, seed)
    fleet = FleetConfig.identical(k, comms_loss=loss)
    log = run_fleet_mission(seabed, fleet, MissionConfig(seed=seed, search="paths"))
    assert log.outcome in (Outcome.CORRIDOR, Outcome.NO_PASSAGE)
    assert log.method == "paths+barrier"
    for s in log.surfacings:
        assert len(s.places) == k
        assert s.window[0] == pytest.approx(s.time_s)


def _row_map(n: int = 10, row: int = 5) -> Seabed:
    """Complex everywhere but one flat row: the corridor."""
    flat = np.zeros((n, n), dtype=bool)
    flat[row, :] = True
    return Seabed(flat)


def test_two_vehicles_find_a_lone_corridor_sooner_than_one() -> None:
    seabed = _row_map()
    one = run_mission(seabed, PATHS)
    log = run_fleet_mission(seabed, FleetConfig.identical(2), PATHS)
    assert one.outcome is log.outcome is Outcome.CORRIDOR
    assert log.makespan_s < one.distance_m / DEFAULT_SPEED_MPS


def test_an_attempt_stops_by_the_deadline() -> None:
    """A leg that would end after the deadline is flown only as far as the time allows."""
    seabed = Seabed(np.ones((10, 10), dtype=bool))
    v = FleetVehicle(seabed, Asset("auv1"), (0, 0), threading.Event())
    route = ((0, 9),)
    attempt = Attempt(v, route, ((5, 5),), False, Phase.PLAN, "")
    deadline = 400.0
    steps = list(fly_attempt_by(attempt, deadline, barrier_check=True))
    assert len(steps) == 1
    assert v.clock <= deadline - ARRIVAL_MARGIN_S
    assert 0 < v.pos[1] < 9


def _general_fleet() -> object:
    truth = random_mined_seabed(12, (0.5, 0.2, 0.1, 0.2), 2.0, 3, mine_density=(0.01,) * 4)
    sensing = Sensing(Sensor.default(), (0.01,) * 4)
    return run_general_fleet_mission(truth, sensing, FleetConfig.identical(2), PATHS)


def _lawnmower_first() -> object:
    cfg = MissionConfig(search="paths", phase1="lawnmower")
    return run_fleet_mission(random_seabed(10, seed=1), FleetConfig.identical(2), cfg)


@pytest.mark.parametrize(
    ("run", "message"),
    [
        (_lawnmower_first, "a fleet's path search flies from the launch: phase 1 'none' or"),
        (_general_fleet, "a fleet whose sonar errs plans its rounds as a team"),
    ],
)
def test_bad_settings_are_refused(run: Callable[[], object], message: str) -> None:
    with pytest.raises(ReconInputError, match=message):
        run()


@pytest.mark.parametrize("seed", [17, 3, 5])
def test_a_modem_that_reaches_no_one_changes_nothing(seed: int) -> None:
    """Vehicles flown in the order of their clocks decide as vehicles flown one after another:
    a later vehicle's earlier decision is not lost to an earlier one's."""
    seabed = random_seabed(16, 0.55, 2.0, seed)
    cfg = MissionConfig(seed=seed)
    alone = run_fleet_mission(seabed, FleetConfig.identical(2), cfg)
    deaf = run_fleet_mission(seabed, FleetConfig.identical(2, modem=Modem(range_m=1e-3)), cfg)
    assert deaf.makespan_s == alone.makespan_s
    assert [v.legs for v in deaf.vehicles] == [v.legs for v in alone.vehicles]
    assert {m.fate for m in deaf.messages} <= {"out of range"}


def test_what_the_launch_pools_can_decide() -> None:
    """A zone across the area but for one complex cell, where a vehicle is launched: what the
    fleet knows at the launch proves no passage before any leg."""
    seabed = seabed_from_ascii("\n".join(["..X..."] * 5 + ["..#..."]))
    assets = (Asset("a"), Asset("b", start=(5, 2)))
    log = run_fleet_mission(seabed, FleetConfig(assets), PATHS)
    assert log.outcome is Outcome.NO_PASSAGE
    assert log.makespan_s == 0.0


@pytest.mark.parametrize("order", [("short", "long"), ("long", "short")])
def test_a_vehicle_out_of_endurance_leaves_the_others_flying(order: tuple[str, str]) -> None:
    seabed = random_seabed(20, 0.55, 2.0, 3)
    endurance = {"short": 1500.0, "long": 100_000.0}
    assets = tuple(Asset(name, endurance_m=endurance[name]) for name in order)
    log = run_fleet_mission(seabed, FleetConfig(assets), MissionConfig(seed=3))
    assert log.outcome in (Outcome.CORRIDOR, Outcome.NO_PASSAGE)
    long = log.vehicles[order.index("long")]
    assert long.distance_m > 1500.0


def test_many_vehicles_on_a_small_grid() -> None:
    """The path search needs no lawnmower to share out."""
    log = run_fleet_mission(random_seabed(4, 0.5, 1.0, 2), FleetConfig.identical(9), PATHS)
    assert log.outcome in (Outcome.CORRIDOR, Outcome.NO_PASSAGE)
