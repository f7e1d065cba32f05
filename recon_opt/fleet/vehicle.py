"""A fleet's vehicle: a simulated AUV with a clock, what it knows alone, and what it recorded.

Vehicles of a fleet share nothing between rendezvous, so each one's flight between two of
them can be simulated on its own; its clock says when each leg began, and a decision by
another vehicle at time ``t`` cuts what it did from ``t`` on (:meth:`FleetVehicle.cut_at`).
"""

from __future__ import annotations

import itertools
import threading
from collections.abc import Sequence

import numpy as np

from recon_opt.mission.loop import MissionConfig
from recon_opt.mission.vehicle import AUV, Decided
from recon_opt.models import (
    AnchorLayers,
    Cell,
    CellState,
    Corridor,
    Knowledge,
    Outcome,
    Phase,
    ReconInstance,
    Replan,
    RoundRecord,
    Seabed,
)
from recon_opt.models.fleet import Asset
from recon_opt.world.corridors import known_corridor
from recon_opt.world.hypotheses import build_instance
from recon_opt.world.swath import Swath

__all__ = ["ARRIVAL_MARGIN_S", "DecidedError", "FleetVehicle", "pool"]

ARRIVAL_MARGIN_S = 1.0
"""A vehicle plans to be at a rendezvous this long before its window closes (room for the
temporal LP's separation of dependent happenings)."""


class DecidedError(Exception):
    """What the vehicle has observed decides the mission: no passage exists, or a corridor
    whose every cell it has seen flat (``corridor``); it stops and reports."""

    def __init__(self, outcome: Outcome, corridor: Corridor | None = None):
        super().__init__(outcome.value)
        self.outcome, self.corridor = outcome, corridor


class FleetVehicle(AUV):
    """A simulated AUV of a fleet, with its clock, its own anchor layers and records.

    Parameters
    ----------
    seabed
        The ground truth.
    asset
        Its name, speed, endurance and sonar range.
    start
        Its launch cell.
    stop
        The stop flag.
    spacing
        Its survey columns' anchors this many cells apart along runs of flat cells.
    leg_stop
        As :class:`~recon_opt.mission.vehicle.AUV`'s: ``"find"`` stops a leg where what it
        flies for is decided; default ``"end"`` (team rounds time every leg whole).
    """

    def __init__(
        self,
        seabed: Seabed,
        asset: Asset,
        start: Cell,
        stop: threading.Event,
        spacing: int = 1,
        leg_stop: str = "end",
    ):
        super().__init__(seabed, asset.endurance_m, start, stop, asset.sonar_range_m, leg_stop)
        self.asset = asset
        self.launch = start
        self.clock = 0.0
        self.leg_clock: list[float] = []
        self.layers = AnchorLayers.initial(seabed.n, spacing)
        self.records: list[tuple[float, RoundRecord]] = []
        self.replans: list[tuple[float, Replan]] = []
        self.attempts = 0
        self.scouted = False
        """Whether it has flown part of a task too long for the time left, since the last
        rendezvous (once between two)."""
        self.others: set[Cell] = set()
        """The waypoints of the other vehicles' plans since the last exchange, assumed complex
        when it replans alone (plans assume every search fails)."""

    def fly(self, target: Cell, phase: Phase, until: Decided | None = None) -> None:
        """Fly a leg and advance the clock; raise :class:`DecidedError` once what it knows
        proves no passage or holds a corridor of cells seen flat."""
        flown = len(self.legs)
        super().fly(target, phase, until)
        if len(self.legs) == flown:
            return
        for leg in self.legs[flown:]:
            self.leg_clock.append(self.clock)
            self.clock += leg.length_m / self.asset.speed_mps
        self.decide_on([c for leg in self.legs[flown:] for c in leg.observed])

    def decide_on(self, learnt: Sequence[Cell]) -> None:
        """Raise :class:`DecidedError` if what it knows, ``learnt`` just come to be known,
        proves no passage or holds a corridor of cells seen flat (a complex cell learnt can
        only do the first, a flat one the second)."""
        seen = {self.knowledge.at(c) for c in learnt}
        if CellState.COMPLEX in seen and self.proves_no_passage():
            raise DecidedError(Outcome.NO_PASSAGE)
        if CellState.FLAT in seen and (corridor := self.seen_corridor()) is not None:
            raise DecidedError(Outcome.CORRIDOR, corridor)

    def seen_corridor(self) -> Corridor | None:
        """A corridor whose every cell it has seen flat, which decides the mission the moment
        it is seen (None if there is none)."""
        return known_corridor(self.knowledge)

    def hear(self, vehicles: Sequence[FleetVehicle]) -> None:
        """Learn at a rendezvous what any of ``vehicles`` has observed."""
        known = np.logical_or.reduce([~v.knowledge.unknown_mask for v in vehicles])
        new = np.argwhere(known & self.knowledge.unknown_mask)
        self.knowledge = self.knowledge.observe([(int(r), int(c)) for r, c in new], self.seabed)

    def can_look(self, cell: Cell, place: Cell, deadline: float) -> bool:
        """Whether it can fly a pass over ``cell`` (out to a neighbour and back if need be)
        and still be at ``place`` by ``deadline``, less the margin."""
        spare = 2 * self.seabed.cell_m / self.asset.speed_mps
        return self.clock + self.seconds_to(place, [cell]) + spare + ARRIVAL_MARGIN_S <= deadline

    def assumed(self) -> Knowledge:
        """What it knows, with the unknown waypoints of the others' plans taken as complex."""
        cells = [c for c in self.others if self.knowledge.at(c) is CellState.UNKNOWN]
        if not cells:
            return self.knowledge
        state = np.array(self.knowledge.state, copy=True)
        for c in cells:
            state[c] = CellState.COMPLEX
        return Knowledge(state, self.knowledge.side_m)

    def round_instance(
        self,
        cfg: MissionConfig,
        start: Cell,
        swath: Swath,
        knowledge: Knowledge | None = None,
    ) -> ReconInstance:
        """A round's instance from ``start`` on ``knowledge`` (default what it knows) with its
        survey columns, waypoints covering what ``swath`` observes, legs around the no-fly
        cells."""
        return build_instance(
            self.knowledge if knowledge is None else knowledge,
            self.layers,
            start,
            cfg.lam,
            cfg.beta,
            swath=swath,
            no_fly=self.seabed.no_fly_cells,
        )

    def seconds_to(self, cell: Cell, via: Sequence[Cell] = ()) -> float:
        """Seconds to fly from here through ``via`` to ``cell``, as :meth:`fly_route` would
        (around the no-fly cells)."""
        route = [self.pos, *self.as_flown([*via, cell])]
        cells = sum(self.waters.length(a, b) for a, b in itertools.pairwise(route))
        return cells * self.seabed.cell_m / self.asset.speed_mps

    def budget_until(self, deadline: float) -> float:
        """Metres it can fly before ``deadline`` (less the margin) and within its endurance."""
        metres = self.asset.speed_mps * (deadline - ARRIVAL_MARGIN_S - self.clock)
        return max(0.0, min(metres, self.endurance_m - self.distance))

    def cut_at(self, t: float) -> None:
        """Forget what it did from time ``t`` on: legs begun at ``t`` or later, rounds and
        replans from ``t`` (a leg under way at ``t`` is kept whole).  Its knowledge is left
        as it was: a fleet's log rebuilds what was observed from the legs."""
        keep = sum(1 for s in self.leg_clock if s < t)
        if keep == len(self.legs):
            return
        self.legs = self.legs[:keep]
        self.leg_clock = self.leg_clock[:keep]
        self.records = [(s, r) for s, r in self.records if s < t]
        self.replans = [(s, r) for s, r in self.replans if s < t]
        self.distance = sum(leg.length_m for leg in self.legs)
        self.pos = self.legs[-1].end if self.legs else self.launch
        last = self.leg_clock[-1] + self.legs[-1].length_m / self.asset.speed_mps if keep else 0.0
        self.clock = last


def pool(vehicles: Sequence[FleetVehicle], seabed: Seabed, told: Sequence[Cell] = ()) -> None:
    """Every vehicle learns what any of them knows (cells, anchors and survey columns) and the
    classes of the cells ``told`` by a vehicle not among them."""
    columns = sorted({c for v in vehicles for c in v.layers.survey_columns})
    discovered = frozenset().union(*(v.layers.discovered for v in vehicles))
    layers = AnchorLayers(seabed.n, tuple(columns), discovered, vehicles[0].layers.spacing)
    for v in vehicles:
        v.hear(vehicles)
        v.layers = layers
        if told:
            mask = v.knowledge.unknown_mask
            v.knowledge = v.knowledge.observe([c for c in told if mask[c]], seabed)
