"""The simulated AUV: where it is, what it knows, where it has been, and how far it may go.

A vehicle flies straight legs between cell centres and observes what its sonar's swath
covers (:mod:`recon_opt.world.swath`: the cells a leg touches, and those whose centres are
within the sonar's range of it); it refuses a leg past its endurance, and any leg once the stop flag
is set. Where exclusion zones make cells no-fly it knows them complex from the launch, and a
leg whose straight line would meet one is flown as the path around them
(:class:`~recon_opt.models.waters.Waters`), one straight leg per segment.
"""

from __future__ import annotations

import itertools
import threading
from collections.abc import Callable, Sequence

from recon_opt.models import (
    DEFAULT_SONAR_RANGE_M,
    Cell,
    CellState,
    Knowledge,
    Leg,
    Phase,
    ReconInputError,
    Seabed,
)
from recon_opt.models.grid import launch_cell, supercover
from recon_opt.models.waters import Waters
from recon_opt.world.corridors import no_passage_proven
from recon_opt.world.survey import cells_along, route_length_m
from recon_opt.world.swath import Swath

__all__ = ["AUV", "EnduranceSpentError", "StoppedError"]


class EnduranceSpentError(Exception):
    """The next leg would take the vehicle past its endurance."""


class StoppedError(Exception):
    """The stop flag was set: the vehicle flies no further leg."""


class AUV:
    """The simulated AUV: where it is, what it knows, where it has been.

    Parameters
    ----------
    seabed
        The ground truth.
    endurance_m
        Distance it can travel.
    start
        Its launch cell (observed with what is in view of it); default the seabed's
        :func:`~recon_opt.models.grid.launch_cell`, (0, 0) in open waters.
    stop
        The stop flag; default a new one.
    sonar_range_m
        Metres each side of its track its sonar observes; default
        :data:`~recon_opt.models.DEFAULT_SONAR_RANGE_M`.
    """

    def __init__(
        self,
        seabed: Seabed,
        endurance_m: float,
        start: Cell | None = None,
        stop: threading.Event | None = None,
        sonar_range_m: float = DEFAULT_SONAR_RANGE_M,
    ):
        if start is None:
            start = launch_cell(seabed.no_fly)
        self.seabed = seabed
        self.stop = stop or threading.Event()
        self.swath = Swath.of(seabed, sonar_range_m)
        self.waters = Waters.of(seabed.no_fly, seabed.n)
        if not self.waters.flyable(start):
            raise ReconInputError(f"the launch cell {start} is no-fly: it lies in a zone")
        unknown = Knowledge.unknown(seabed.n, seabed.side_m)
        self.knowledge = unknown.observe(seabed.no_fly_cells, seabed)
        self.round = 0
        self.observe(cells_along([start], self.swath))
        self.pos = start
        self.endurance_m = endurance_m
        self.legs: list[Leg] = []
        self.distance = 0.0

    def fly(self, target: Cell, phase: Phase) -> None:
        """Fly to ``target``, straight or around the no-fly cells, observing what the swath
        covers."""
        if self.stop.is_set():
            raise StoppedError
        if target == self.pos:
            return
        route = self.waters.path(self.pos, target)
        if self.distance + route_length_m(route, self.seabed.cell_m) > self.endurance_m + 1e-9:
            raise EnduranceSpentError
        for a, b in itertools.pairwise(route):
            length = route_length_m([a, b], self.seabed.cell_m)
            new = self.observe(cells_along([a, b], self.swath), a)
            self.legs.append(Leg(a, b, length, phase, self.round, new))
            self.distance += length
            self.pos = b

    def observe(self, cells: Sequence[Cell], leg_start: Cell | None = None) -> tuple[Cell, ...]:
        """Observe ``cells`` (in view of the vehicle; ``leg_start`` the cell of the leg's start,
        None at launch): the unknown ones take their true state. Returns the cells observed
        for the first time."""
        unknown = self.knowledge.unknown_mask
        new = tuple(c for c in cells if unknown[c])
        self.knowledge = self.knowledge.observe(new, self.seabed)
        return new

    def proves_no_passage(self) -> bool:
        """Whether what it knows proves that no passage exists: the cells known complex
        separate the sides."""
        return no_passage_proven(self.knowledge)

    def certifies(self, cells: Sequence[Cell], fits: Callable[[Cell], bool] | None = None) -> bool:
        """Whether a corridor of ``cells`` flown whole is a decision: with one look deciding a
        cell, it is (every cell of it was seen flat); a vehicle whose looks err looks again
        where ``fits`` allows (:class:`~recon_opt.mission.sensing.SensingAUV`)."""
        return True

    def fly_route(self, route: list[Cell], phase: Phase) -> None:
        """Fly through every cell of ``route`` in turn; a turning point that is no-fly is
        replaced by the free cell nearest it on the straight line from where the vehicle is
        (a lane ends at the zone)."""
        for target in self.as_flown(route):
            self.fly(target, phase)

    def as_flown(self, route: Sequence[Cell]) -> list[Cell]:
        """The turning points :meth:`fly_route` flies for ``route`` from where the vehicle is:
        each no-fly one replaced by the free cell nearest it on the line from the one before
        (a lane ends at the zone)."""
        out, here = [], self.pos
        for cell in route:
            if not self.waters.flyable(cell):
                free = [c for c in supercover(here, cell) if self.waters.flyable(c)]
                cell = min(free, key=lambda c: ((c[0] - cell[0]) ** 2 + (c[1] - cell[1]) ** 2, c))
            out.append(cell)
            here = cell
        return out

    def fly_plan(self, waypoints: Sequence[Cell]) -> tuple[Cell, bool] | None:
        """Fly to each of a plan's waypoints in turn, assumed complex, and stop at the first
        one that is flat: return it and whether it was seen flat on the way to another
        (a waypoint is not flown to once everything in view of it is known).  None when every
        one was complex."""
        for cell in waypoints:
            seen_before = self.knowledge.at(cell) is not CellState.UNKNOWN
            unknown = self.knowledge.unknown_mask
            if self.knowledge.at(cell) is not CellState.FLAT and any(
                unknown[c] for c in self.swath.view(cell)
            ):
                self.fly(cell, Phase.PLAN)
            if self.knowledge.at(cell) is CellState.FLAT:
                return cell, seen_before
        return None
