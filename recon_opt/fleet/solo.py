"""A fleet's vehicle flying the single-vehicle mission on what it alone observes: each vehicle
of the baseline that never surfaces, and the lead of a fleet whose first vehicle flies alone
(:mod:`~recon_opt.fleet.lead`)."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import replace
from typing import TYPE_CHECKING

from recon_opt.fleet.lawnmower import whole_lawnmower
from recon_opt.fleet.vehicle import DecidedError, FleetVehicle
from recon_opt.mission.loop import SingleFlight
from recon_opt.mission.vehicle import StoppedError
from recon_opt.models import Cell, Outcome, Replan, RoundRecord
from recon_opt.models.fleet import Decision

if TYPE_CHECKING:
    from recon_opt.fleet.flight import FleetFlight

__all__ = ["fly_solo"]


class _Solo(SingleFlight):
    """The single-vehicle mission of a fleet's vehicle, its rounds and replans kept on its
    clock."""

    def __init__(self, fleet: FleetFlight, v: FleetVehicle, lawnmower: Sequence[Cell]):
        super().__init__(fleet.seabed, fleet.cfg, None, fleet.stop, v, lawnmower)
        self.fleet, self.fleet_vehicle = fleet, v

    def _record(self, record: RoundRecord) -> None:
        note = f"{self.fleet_vehicle.asset.name}: {record.note}"
        self.fleet.record(replace(record, note=note), (self.fleet_vehicle,))

    def _replanned(self, replan: Replan) -> None:
        self.fleet_vehicle.replans.append((self.fleet_vehicle.clock, replan))


def fly_solo(fleet: FleetFlight, k: int) -> Decision | None:
    """Fly ``fleet``'s ``k``-th vehicle on a single-vehicle mission of its own, from its launch
    (its lawnmower piece and then the rest of the lawnmower first, unless the fleet flies the
    path search); its decision, or None if its endurance ran out first."""
    v = fleet.vehicles[k]
    flight = _Solo(fleet, v, () if fleet.paths else whole_lawnmower(fleet.shares, k))
    try:
        outcome, corridor = flight.fly()
    except DecidedError as decided:
        return Decision(v.clock, decided.outcome, k, decided.corridor)
    finally:
        v.attempts = flight.attempts
    if outcome is Outcome.INTERRUPTED:
        raise StoppedError
    if outcome is Outcome.ENDURANCE:
        return None
    return Decision(v.clock, outcome, k, corridor)
