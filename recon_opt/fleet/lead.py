"""A fleet whose first vehicle flies alone: the lead flies the single vehicle's mission on what
it alone observes, and the others fly the fleet's path search with what it tells them.

A fleet sharing everything takes the single vehicle's rule on pooled knowledge, and that greedy
rule is not shorter on every seabed with more knowledge: on some seabeds without a passage the
single vehicle's order of attempts is the luckier (docs/studies/fleet_paths.md).  With
``lead_alone`` the first vehicle hears nothing and flies exactly the mission one vehicle would
fly from the same launch, so the fleet decides no later than one vehicle would; the others
(:mod:`~recon_opt.fleet.path_search`) surface with it at the end of one of its legs, where they
learn what it has seen and pool what they saw, and decide the mission earlier when what they
know together does.

The lead's mission does not depend on the others, so it is flown first, whole
(:func:`fly_lead`); the others' surfacings then read what it had seen by then
(:class:`Lead`).
"""

from __future__ import annotations

import bisect
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from recon_opt.fleet.solo import fly_solo
from recon_opt.fleet.vehicle import FleetVehicle
from recon_opt.models import Cell
from recon_opt.models.fleet import Decision

if TYPE_CHECKING:
    from recon_opt.fleet.flight import FleetConfig, FleetFlight

__all__ = ["Lead", "fly_lead", "leads_alone"]


@dataclass(slots=True)
class Lead:
    """The lead's mission, flown whole.

    Parameters
    ----------
    vehicle
        The lead, its legs and their start times flown.
    decision
        Its mission's decision, or None if its endurance ran out first.
    launch_seen
        The cells it observed at its launch, before its first leg.
    shown
        How many of its rounds have been shown (:meth:`show`).
    """

    vehicle: FleetVehicle
    decision: Decision | None
    launch_seen: tuple[Cell, ...]
    shown: int = 0

    @property
    def ends(self) -> list[float]:
        """When each of its legs ended, in seconds."""
        v, speed = self.vehicle, self.vehicle.asset.speed_mps
        return [t + leg.length_m / speed for t, leg in zip(v.leg_clock, v.legs, strict=True)]

    def legs_by(self, t: float) -> int:
        """How many of its legs had ended by time ``t``."""
        return bisect.bisect_right(self.ends, t + 1e-9)

    def seen_by(self, t: float) -> list[Cell]:
        """The cells it had observed by time ``t``."""
        legs = self.vehicle.legs[: self.legs_by(t)]
        return [*self.launch_seen, *(c for leg in legs for c in leg.observed)]

    def place_by(self, t: float) -> Cell:
        """Where its last leg ended by time ``t`` had taken it."""
        flown = self.legs_by(t)
        return self.vehicle.legs[flown - 1].end if flown else self.vehicle.launch

    def meets(self, t: float) -> tuple[float, bool]:
        """When, from ``t`` on, the others can surface with it: at the end of its next leg
        (at ``t`` itself once its endurance has run out and it waits on the surface); or when
        its mission decides, if that is no later (and True)."""
        ends = self.ends
        i = bisect.bisect_left(ends, t - 1e-9)
        at = ends[i] if i < len(ends) else t
        if self.decision is not None and self.decision.time_s <= at + 1e-9:
            return self.decision.time_s, True
        return at, False

    def show(self, flight: FleetFlight, t: float) -> None:
        """Pass its rounds begun before ``t`` and not yet shown to ``flight``'s ``on_round``:
        flown ahead, it shows them as the others' clocks reach them."""
        records = self.vehicle.records
        while self.shown < len(records) and records[self.shown][0] < t:
            if flight.on_round is not None:
                flight.on_round(records[self.shown][1])
            self.shown += 1


def leads_alone(fleet: FleetConfig, paths: bool) -> bool:
    """Whether ``fleet``'s first vehicle flies alone: where the fleet flies the path search
    (``paths``) and surfaces, with two vehicles or more, unless its ``lead_alone`` is False
    (one vehicle flies as a fleet of one whatever it says)."""
    asked = fleet.lead_alone is not False
    return asked and paths and fleet.surfacing and len(fleet.assets) > 1


def fly_lead(flight: FleetFlight) -> Lead:
    """Fly ``flight``'s first vehicle on the single vehicle's mission from its launch
    (:func:`~recon_opt.fleet.solo.fly_solo`) and keep it as the :class:`Lead`, its rounds not
    yet shown."""
    v = flight.vehicles[0]
    launch_seen = tuple((int(r), int(c)) for r, c in np.argwhere(~v.knowledge.unknown_mask))
    shown, flight.on_round = flight.on_round, None
    try:
        decision = fly_solo(flight, 0)
    finally:
        flight.on_round = shown
    return Lead(v, decision, launch_seen)
