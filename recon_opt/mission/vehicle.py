"""The simulated AUV: where it is, what it knows, where it has been, and how far it may go.

A vehicle flies straight legs between cell centres and observes what its sonar's swath
covers (:mod:`recon_opt.world.swath`: the cells a leg touches, and those whose centres are
within the sonar's range of it); it refuses a leg past its endurance, and any leg once the stop flag
is set. Where exclusion zones make cells no-fly it knows them complex from the launch, and a
leg whose straight line would meet one is flown as the path around them
(:class:`~recon_opt.models.waters.Waters`), one straight leg per segment.

A flight made for a decision (a barrier check until one of its cells is flat, a corridor's
attempt until one of its cells is complex) passes the test of it to :meth:`AUV.fly`.  With
``leg_stop="find"`` the vehicle stops where the decision is seen: a leg is flown a step at a
time (:meth:`AUV.fly_until`), ends at the first step's cell centre (the one nearest its line) by
which it is made, and no further leg of the flight is flown; with ``"end"`` every leg is flown
to its end.
"""

from __future__ import annotations

import itertools
import math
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

__all__ = ["AUV", "LEG_STOPS", "Decided", "EnduranceSpentError", "StoppedError", "check_leg_stop"]

LEG_STOPS = ("find", "end")
"""Where a leg that makes its flight's decision ends: where it is seen, or at the leg's end."""

Decided = Callable[[Knowledge], bool]
"""The test of whether what a vehicle knows has made the decision a flight is for."""


def check_leg_stop(leg_stop: object) -> str:
    """``leg_stop`` if it is one of :data:`LEG_STOPS`; else a :class:`ReconInputError`."""
    if leg_stop not in LEG_STOPS:
        raise ReconInputError(f"leg_stop must be one of {', '.join(LEG_STOPS)}, got {leg_stop!r}")
    return str(leg_stop)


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
    leg_stop
        One of :data:`LEG_STOPS` (the module's notes); default ``"end"``.
    """

    def __init__(
        self,
        seabed: Seabed,
        endurance_m: float,
        start: Cell | None = None,
        stop: threading.Event | None = None,
        sonar_range_m: float = DEFAULT_SONAR_RANGE_M,
        leg_stop: str = "end",
    ):
        self.leg_stop = check_leg_stop(leg_stop)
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

    def fly(self, target: Cell, phase: Phase, until: Decided | None = None) -> None:
        """Fly to ``target``, straight or around the no-fly cells, observing what the swath
        covers; with ``until`` and :attr:`leg_stop` ``"find"``, only until ``until`` holds
        (:meth:`fly_until`)."""
        if self.stop.is_set():
            raise StoppedError
        if target == self.pos:
            return
        route = self.waters.path(self.pos, target)
        if self.distance + route_length_m(route, self.seabed.cell_m) > self.endurance_m + 1e-9:
            raise EnduranceSpentError
        stops = until if self.leg_stop == "find" else None
        for a, b in itertools.pairwise(route):
            if stops is None:
                end, new = b, self.observe(cells_along([a, b], self.swath), a)
            else:
                end, new = self.fly_until(a, b, stops)
            length = route_length_m([a, end], self.seabed.cell_m)
            self.legs.append(Leg(a, end, length, phase, self.round, new))
            self.distance += length
            self.pos = end
            if stops is not None and stops(self.knowledge):
                return

    def fly_until(self, a: Cell, b: Cell, until: Decided) -> tuple[Cell, tuple[Cell, ...]]:
        """Fly the leg from ``a`` towards ``b`` (a segment clear of the no-fly cells) a step
        at a time until ``until`` holds; returns where it stopped and the cells it observed
        for the first time.

        Each step goes to the cell centre nearest the leg's line at the next value of the
        coordinate that changes most, and observes the cells of the leg's swath, in the
        order the whole leg would, up to the first that has not yet come in view; so a leg
        flown to ``b`` observes what :meth:`fly` without ``until`` does, in the same order.
        The vehicle stops at the first step after which ``until`` holds whose segment from
        ``a`` is clear of the no-fly cells too (a step's centre can lie off the line)."""
        view = cells_along([a, b], self.swath)
        seen = 0
        new: list[Cell] = []
        steps = max(abs(b[0] - a[0]), abs(b[1] - a[1]))
        for k in range(1, steps):
            here = (_nearest(a[0], b[0], k / steps), _nearest(a[1], b[1], k / steps))
            near = set(cells_along([a, here], self.swath))
            first = seen
            while seen < len(view) and view[seen] in near:
                seen += 1
            new.extend(self.observe(view[first:seen], a))
            if until(self.knowledge) and self.waters.clear(a, here):
                return here, tuple(new)
        new.extend(self.observe(view[seen:], a))
        return b, tuple(new)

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


def _nearest(start: int, end: int, t: float) -> int:
    """The integer nearest the point ``t`` of the way from ``start`` to ``end`` (halves up)."""
    return math.floor(start + (end - start) * t + 0.5)
