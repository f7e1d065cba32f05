"""Acoustic messages between surfacings, on hand-made maps: range, losses, merging, timing."""

from __future__ import annotations

import threading

import numpy as np
import pytest

from recon_opt.fleet.acoustic import Channel, position_at
from recon_opt.fleet.flight import FleetConfig, run_fleet_mission
from recon_opt.fleet.vehicle import FleetVehicle
from recon_opt.mission.loop import MissionConfig
from recon_opt.models import CellState, Outcome, Phase, ReconInputError, Seabed
from recon_opt.models.acoustic import Modem
from recon_opt.models.fleet import Asset
from recon_opt.world.seabed import random_seabed


def _pair(start_b: tuple[int, int]) -> tuple[FleetVehicle, FleetVehicle]:
    """Two vehicles over an all-flat 10 x 10 area of 200 m cells: one at (0, 0) that flies
    east along row 0, one at ``start_b`` that waits."""
    seabed = Seabed(np.ones((10, 10), dtype=bool), side_m=2000.0)
    stop = threading.Event()
    a = FleetVehicle(seabed, Asset("a"), (0, 0), stop)
    b = FleetVehicle(seabed, Asset("b"), start_b, stop)
    a.fly((0, 3), Phase.PLAN)
    return a, b


@pytest.mark.parametrize(
    ("start_b", "modem", "fates"),
    [
        ((1, 0), Modem(range_m=1000.0), {"received"}),
        ((9, 9), Modem(range_m=1000.0), {"out of range"}),
        ((1, 0), Modem(range_m=1000.0, loss=1.0), {"lost"}),
    ],
)
def test_a_message_is_received_only_in_range_and_unlost(
    start_b: tuple[int, int], modem: Modem, fates: set[str]
) -> None:
    a, b = _pair(start_b)
    channel = Channel(modem, [a, b], seed=0)
    channel.post(0)
    b.clock = 10_000.0
    channel.deliver(1)
    assert {m.fate for m in channel.log} == fates
    assert len(channel.log) == len(a.legs[0].observed)
    heard = fates == {"received"}
    assert all((b.knowledge.at(c) is CellState.FLAT) == heard for c in a.legs[0].observed)


def test_messages_go_one_per_slot_and_only_once_sent() -> None:
    """Cells observed on a leg are sent from its end, one slot apart; a receiver whose clock is
    earlier than a message has not heard it yet."""
    a, b = _pair((1, 0))
    modem = Modem(range_m=5000.0, per_minute=6.0)
    channel = Channel(modem, [a, b], seed=0)
    channel.post(0)
    times = [t for t, _ in channel.sent[0]]
    assert times[0] == pytest.approx(a.clock)
    assert np.diff(times) == pytest.approx([modem.interval_s] * (len(times) - 1))
    b.clock = times[1]
    channel.deliver(1)
    assert len(channel.log) == 2


def test_the_position_along_a_leg_is_interpolated() -> None:
    a, _ = _pair((1, 0))
    half = a.leg_clock[0] + a.legs[0].length_m / a.asset.speed_mps / 2
    assert position_at(a, half) == pytest.approx((0.0, 1.5))
    assert position_at(a, -1.0) == (0.0, 0.0)
    assert position_at(a, 1e9) == (0.0, 3.0)


@pytest.mark.parametrize("k", [2, 3])
@pytest.mark.parametrize("seed", range(4))
def test_a_fleet_with_messages_gets_the_right_outcome(seed: int, k: int) -> None:
    """The mission's audit checks the outcome; every message is logged with its fate, none
    after the decision."""
    seabed = random_seabed(14, 0.55, 2.0, seed)
    fleet = FleetConfig.identical(k, modem=Modem(range_m=800.0, loss=0.2))
    log = run_fleet_mission(seabed, fleet, MissionConfig(seed=seed))
    assert log.outcome in (Outcome.CORRIDOR, Outcome.NO_PASSAGE)
    assert log.messages
    assert all(m.time_s <= log.makespan_s + 1e-6 for m in log.messages)
    assert sum(log.message_fates.values()) == len(log.messages)


@pytest.mark.parametrize(
    ("settings", "message"),
    [
        ({"range_m": 0.0}, "modem range (m) must be a positive number"),
        ({"per_minute": float("inf")}, "modem messages per minute must be a positive number"),
        ({"loss": 1.5}, "modem loss must be a chance in [0, 1]"),
        ({"loss": True}, "modem loss must be a chance in [0, 1]"),
    ],
)
def test_bad_modems_are_refused(settings: dict[str, float], message: str) -> None:
    with pytest.raises(ReconInputError) as info:
        Modem(**settings)
    assert message in str(info.value)


def test_messages_need_the_path_search_and_surfacing() -> None:
    with pytest.raises(ReconInputError, match="need a Modem and a fleet that surfaces"):
        FleetConfig.identical(2, modem=Modem(), surfacing=False)
    with pytest.raises(ReconInputError, match="flown by the fleet's path search"):
        run_fleet_mission(
            random_seabed(10, seed=1),
            FleetConfig.identical(2, modem=Modem()),
            MissionConfig(search="plan"),
        )
