"""A fleet whose first vehicle flies alone: the lead flies exactly the single vehicle's mission,
so the fleet never decides later than one vehicle; the others surface with it at its legs'
ends.  The seabeds of the table are the fleet study's tail (docs/studies/fleet_paths.md):
without a passage, where the fleet sharing everything is slower than one vehicle; their
numbers are fixed, so that a change that moves them shows here."""

from __future__ import annotations

import json
import threading
from pathlib import Path

import numpy as np
import pytest

from recon_opt.cli import main
from recon_opt.fleet.flight import FleetConfig, run_fleet_mission
from recon_opt.fleet.lead import Lead
from recon_opt.fleet.vehicle import FleetVehicle
from recon_opt.mission.loop import MissionConfig, run_mission
from recon_opt.models import Cell, Outcome, Phase, ReconInputError, RoundRecord, Seabed
from recon_opt.models.acoustic import Modem
from recon_opt.models.fleet import DEFAULT_SPEED_MPS, Asset, Decision, FleetLog
from recon_opt.world.seabed import random_seabed

TAIL = {
    (22, 0.65, 1.0): (3349.5, {2: 6659.6, 3: 1763.0}, {2: 3349.5, 3: 3000.0}),
    (22, 0.45, 1.0): (2896.4, {2: 5500.3, 3: 4099.9}, {2: 2896.4, 3: 2896.4}),
    (28, 0.55, 1.0): (1682.8, {2: 2748.2, 3: 3509.2}, {2: 1682.9, 3: 1682.9}),
    (28, 0.45, 3.0): (1466.7, {2: 1746.2, 3: 3502.2}, {2: 1466.7, 3: 1466.7}),
    (26, 0.55, 1.0): (1765.7, {2: 1818.2, 3: 4017.3}, {2: 1765.7, 3: 1765.7}),
}
"""Per seabed (seed, flat, correlation; 20 × 20): one vehicle's makespan (s), the makespans of
the fleets sharing everything by size, and of the fleets whose lead flies alone."""


@pytest.mark.parametrize("seabed", sorted(TAIL))
def test_a_lead_alone_is_never_later_than_one_vehicle_on_the_tail(
    seabed: tuple[int, float, float],
) -> None:
    seed, flat, corr = seabed
    world = random_seabed(20, flat, corr, seed)
    alone, sharing, lead = TAIL[seabed]
    one = run_mission(world, MissionConfig(seed=seed))
    assert one.outcome is Outcome.NO_PASSAGE
    assert one.distance_m / DEFAULT_SPEED_MPS == pytest.approx(alone, abs=0.1)
    flown = [(leg.start, leg.end) for leg in one.legs]
    for k in (2, 3):
        cfg = MissionConfig(seed=seed)
        log = run_fleet_mission(world, FleetConfig.identical(k, lead_alone=False), cfg)
        assert log.makespan_s == pytest.approx(sharing[k], abs=0.1)
        log = run_fleet_mission(world, FleetConfig.identical(k), cfg)
        assert log.lead_alone
        assert log.outcome is Outcome.NO_PASSAGE
        assert log.makespan_s == pytest.approx(lead[k], abs=0.1)
        assert log.makespan_s <= alone + 0.5
        legs = [(leg.start, leg.end) for leg in log.vehicles[0].legs]
        assert legs == flown[: len(legs)]


def _lead_ends(log: FleetLog) -> list[float]:
    """When each of the lead's legs ended, by the log's times."""
    lead, starts = log.vehicles[0], log.leg_starts[0]
    return [t + leg.length_m / DEFAULT_SPEED_MPS for t, leg in zip(starts, lead.legs, strict=True)]


@pytest.mark.parametrize(("seed", "loss"), [(1, 0.0), (2, 0.0), (3, 0.3), (4, 0.0), (5, 0.3)])
def test_the_lead_flies_one_vehicles_mission_and_the_others_meet_it_at_its_legs_ends(
    seed: int, loss: float
) -> None:
    world = random_seabed(16, 0.55, 2.0, seed)
    one = run_mission(world, MissionConfig(seed=seed))
    fleet = FleetConfig.identical(3, comms_loss=loss)
    log = run_fleet_mission(world, fleet, MissionConfig(seed=seed))
    assert log.lead_alone
    assert log.outcome is one.outcome
    assert log.makespan_s <= one.distance_m / DEFAULT_SPEED_MPS + 0.5
    lead = log.vehicles[0]
    assert [leg.start for leg in lead.legs] == [leg.start for leg in one.legs[: len(lead.legs)]]
    ends = _lead_ends(log)
    for s in log.surfacings:
        flown = s.legs[0]
        assert flown >= 1
        assert s.time_s == pytest.approx(ends[flown - 1], abs=0.1)
        assert flown == len(ends) or ends[flown] > s.time_s


def _flown_lead(seabed: Seabed, targets: list[Cell], decided: bool) -> Lead:
    """A lead flown by hand from (0, 0) to each of ``targets``, deciding at its last leg's end
    or (``decided`` False) out of endurance there."""
    v = FleetVehicle(seabed, Asset("auv1"), (0, 0), threading.Event())
    seen = tuple((int(r), int(c)) for r, c in np.argwhere(~v.knowledge.unknown_mask))
    for target in targets:
        v.fly(target, Phase.PLAN)
    decision = Decision(v.clock, Outcome.NO_PASSAGE, 0) if decided else None
    return Lead(v, decision, seen)


def test_what_the_lead_had_seen_and_where_it_was_at_each_moment() -> None:
    seabed = random_seabed(8, 1.0, 1.0, 1)
    lead = _flown_lead(seabed, [(0, 4), (4, 4), (4, 0)], decided=True)
    cell_s = seabed.cell_m / DEFAULT_SPEED_MPS
    ends = [4 * cell_s, 8 * cell_s, 12 * cell_s]
    assert lead.ends == pytest.approx(ends)
    assert [lead.legs_by(t) for t in (0.0, ends[0] - 1, ends[0], ends[2] + 1)] == [0, 0, 1, 3]
    assert set(lead.seen_by(0.0)) == set(lead.launch_seen)
    assert (0, 3) in lead.seen_by(ends[0])
    assert (2, 4) not in lead.seen_by(ends[0])
    assert (2, 4) in lead.seen_by(ends[1])
    assert [lead.place_by(t) for t in (0.0, ends[0], ends[1] + 1)] == [(0, 0), (0, 4), (4, 4)]
    assert lead.meets(1.0) == (pytest.approx(ends[0]), False)
    assert lead.meets(ends[0]) == (pytest.approx(ends[0]), False)
    assert lead.meets(ends[1] + 1.0) == (pytest.approx(ends[2]), True)
    assert lead.meets(ends[2] + 50.0) == (pytest.approx(ends[2]), True)
    spent = _flown_lead(seabed, [(0, 4)], decided=False)
    assert spent.meets(ends[0] + 50.0) == (pytest.approx(ends[0] + 50.0), False)


def test_a_stopped_fleet_cuts_its_lead_where_the_others_stopped() -> None:
    world = random_seabed(20, 0.55, 2.0, 22)
    stop, seen = threading.Event(), []

    def on_round(record: RoundRecord) -> None:
        seen.append(record.note)
        if sum(note.startswith("auv2") for note in seen) >= 2:
            stop.set()

    fleet = FleetConfig.identical(2)
    log = run_fleet_mission(world, fleet, MissionConfig(seed=22), on_round=on_round, stop=stop)
    assert log.outcome is Outcome.INTERRUPTED
    others_end = max(
        t + leg.length_m / DEFAULT_SPEED_MPS
        for t, leg in zip(log.leg_starts[1], log.vehicles[1].legs, strict=True)
    )
    assert log.leg_starts[0][-1] < others_end
    assert any(note.startswith("auv1") for note in seen)


def test_one_vehicle_flies_as_a_fleet_of_one_whatever_lead_alone_says() -> None:
    world = random_seabed(12, 0.55, 2.0, 3)
    log = run_fleet_mission(world, FleetConfig.identical(1, lead_alone=True), MissionConfig())
    assert not log.lead_alone


@pytest.mark.parametrize(
    ("settings", "message"),
    [
        ({"lead_alone": "yes"}, "lead alone must be true or false, got 'yes'"),
        ({"lead_alone": True, "surfacing": False}, "it takes a fleet that surfaces"),
    ],
)
def test_bad_lead_alone_fleets(settings: dict[str, object], message: str) -> None:
    with pytest.raises(ReconInputError, match=message):
        FleetConfig.identical(2, **settings)


def test_a_lead_alone_refuses_team_rounds() -> None:
    fleet = FleetConfig.identical(2, lead_alone=True)
    with pytest.raises(ReconInputError, match="lead flying alone is a fleet of the path search"):
        run_fleet_mission(random_seabed(8, seed=1), fleet, MissionConfig(search="plan"))


def test_lead_alone_on_the_command_line_flies_again_from_its_log(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    log = tmp_path / "lead.json"
    argv = ["mission", "--n", "14", "--seed", "2", "--vehicles", "2", "--lead-alone"]
    assert main([*argv, "--json", "--log", str(log)]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["outcome"] in ("corridor", "no_passage")
    assert main(["mission", "--replay", str(log), "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["replay_matches"] is True


def test_a_lead_alone_sends_acoustic_messages_and_hears_none() -> None:
    """With a modem, each of the lead's messages (posted ahead, as it flew first) is of a cell it
    had observed by the message's time; it reads none."""
    world = random_seabed(14, 0.55, 2.0, 2)
    log = run_fleet_mission(world, FleetConfig.identical(3, modem=Modem()), MissionConfig(seed=2))
    assert log.lead_alone
    lead, ends = log.vehicles[0], _lead_ends(log)
    sent = [m for m in log.messages if m.sender == "auv1"]
    assert sent
    assert "auv1" not in {m.receiver for m in log.messages}
    for m in sent:
        by = [leg for leg, end in zip(lead.legs, ends, strict=True) if end <= m.time_s + 0.1]
        assert m.cell in {c for leg in by for c in leg.observed}
