"""Phase 3: confirming a candidate corridor by flying it, in one of three orders.

An attempt fails at the first corridor cell observed complex (the vehicle stops where it sees
it, with its ``leg_stop`` ``"find"``), so the order decides how far a failing attempt flies; a
confirmed corridor is flown whole in every order.

- ``nearer-end``: fly to the corridor's end nearer the vehicle and along it.
- ``expected`` (the default): fly along it from the end whose attempt is shorter in
  expectation: the approach, then each leg weighted by the chance that the
  attempt is still running when the leg begins, the product of the flat chances
  (:func:`~recon_opt.world.flat_chance.flat_chance`, taken as independent) of the corridor's unknown
  cells observed before it.  A corridor whose doubtful cells lie at its far end is flown from
  there, unless the approach costs more than the early failure saves.
- ``least-certain``: first fly straight to the corridor's unknown cells, the least likely
  to be flat first (the chances at the attempt's start; a cell seen on the way is not flown
  to), then along the corridor from its nearer end.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray

from recon_opt.mission.vehicle import AUV, Decided
from recon_opt.models import Cell, CellState, Corridor, Knowledge, Phase, ReconInputError
from recon_opt.world.flat_chance import flat_chance
from recon_opt.world.survey import cells_along
from recon_opt.world.swath import Swath

__all__ = [
    "END_ORDERS",
    "PHASE3_ORDERS",
    "broken",
    "corridor_index",
    "end_first",
    "expected_attempt_m",
    "expected_end_first",
    "fly_along",
    "nearer_end_first",
    "traverse",
]

PHASE3_ORDERS = ("nearer-end", "expected", "least-certain")
"""The orders in which phase 3 flies a candidate corridor (see the module's notes)."""


def nearer_end_first(corridor: Corridor, pos: Cell) -> list[Cell]:
    """The corridor's vertices from its end nearer to ``pos``."""
    verts = list(corridor.vertices)
    if math.dist(pos, verts[-1]) < math.dist(pos, verts[0]):
        verts.reverse()
    return verts


def expected_attempt_m(
    route: Sequence[Cell],
    corridor: Corridor,
    knowledge: Knowledge,
    chance: NDArray[np.float64],
    swath: Swath | None = None,
) -> float:
    """The expected distance in metres of an attempt flying ``route`` (from the vehicle's
    position, its first cell) that stops after the first leg observing a complex corridor cell,
    each unknown corridor cell flat with its ``chance``, independently; a leg observes what
    ``swath`` says (default: the cells it touches)."""
    on_corridor = set(corridor.cells)
    unknown = knowledge.unknown_mask
    seen: set[Cell] = set()
    running, expected = 1.0, 0.0
    for a, b in itertools.pairwise(route):
        expected += running * math.dist(a, b) * knowledge.cell_m
        for c in cells_along([a, b], swath):
            if c in on_corridor and unknown[c] and c not in seen:
                seen.add(c)
                running *= float(chance[c])
    return expected


def expected_end_first(
    corridor: Corridor,
    knowledge: Knowledge,
    pos: Cell,
    chance: NDArray[np.float64],
    swath: Swath | None = None,
) -> list[Cell]:
    """The corridor's vertices from the end whose attempt is shorter in expectation
    (:func:`expected_attempt_m`); a tie goes to the nearer end."""
    (near_m, first), (far_m, other) = _both_ends(corridor, knowledge, pos, chance, swath)
    return other if far_m < near_m else first


def _both_ends(
    corridor: Corridor,
    knowledge: Knowledge,
    pos: Cell,
    chance: NDArray[np.float64],
    swath: Swath | None,
) -> list[tuple[float, list[Cell]]]:
    """The corridor's vertices from each end, nearer end first, each with the expected metres
    of its attempt from ``pos`` (:func:`expected_attempt_m`)."""
    first = nearer_end_first(corridor, pos)
    return [
        (expected_attempt_m([pos, *v], corridor, knowledge, chance, swath), v)
        for v in (first, first[::-1])
    ]


def corridor_index(
    corridor: Corridor,
    knowledge: Knowledge,
    pos: Cell,
    chance: NDArray[np.float64],
    swath: Swath | None = None,
) -> float:
    """An attempt's expected metres per chance of confirming ``corridor``: the shorter
    :func:`expected_attempt_m` of its two ends from ``pos`` over the product of its unknown
    cells' flat ``chance`` (taken as independent); infinite when that product is 0."""
    cost = min(m for m, _ in _both_ends(corridor, knowledge, pos, chance, swath))
    unknown = knowledge.unknown_mask
    confirms = math.prod(float(chance[c]) for c in corridor.cells if unknown[c])
    return cost / confirms if confirms > 0 else math.inf


END_ORDERS = ("nearer-end", "expected")
"""The orders that fly a corridor along from one of its ends (all but ``least-certain``)."""


def end_first(
    corridor: Corridor, knowledge: Knowledge, pos: Cell, order: str, swath: Swath | None = None
) -> list[Cell]:
    """The corridor's vertices in the order ``order`` (one of :data:`END_ORDERS`) flies them
    from ``pos`` knowing ``knowledge``, with a sonar observing what ``swath`` says."""
    if order == "nearer-end":
        return nearer_end_first(corridor, pos)
    if order == "expected":
        return expected_end_first(corridor, knowledge, pos, flat_chance(knowledge), swath)
    orders = ", ".join(END_ORDERS)
    raise ReconInputError(f"an order from one end must be one of {orders}, got {order!r}")


def traverse(vehicle: AUV, corridor: Corridor, order: str) -> bool:
    """Phase 3: fly ``corridor`` in ``order`` (one of :data:`PHASE3_ORDERS`); False as soon as
    one of its cells is observed complex, True once it is flown whole."""
    if order in END_ORDERS:
        verts = end_first(corridor, vehicle.knowledge, vehicle.pos, order, vehicle.swath)
    elif order == "least-certain":
        chance = flat_chance(vehicle.knowledge)
        cells, test = corridor.cells, broken(corridor)
        while doubtful := [c for c in cells if vehicle.knowledge.at(c) is CellState.UNKNOWN]:
            pos = vehicle.pos
            target = min(doubtful, key=lambda c: (chance[c], math.dist(c, pos), c))
            vehicle.fly(target, Phase.CONFIRM, test)
            if test(vehicle.knowledge):
                return False
        verts = nearer_end_first(corridor, vehicle.pos)
    else:
        orders = ", ".join(PHASE3_ORDERS)
        raise ReconInputError(f"phase 3 order must be one of {orders}, got {order!r}")
    return fly_along(vehicle, corridor, verts)


def broken(corridor: Corridor) -> Decided:
    """The test of whether what a vehicle knows holds a cell of ``corridor`` complex: the
    decision of a flight that attempts it."""
    cells = corridor.cells

    def test(knowledge: Knowledge) -> bool:
        complex_cells = knowledge.known_complex
        return any(complex_cells[c] for c in cells)

    return test


def fly_along(vehicle: AUV, corridor: Corridor, verts: Sequence[Cell]) -> bool:
    """Fly to ``corridor``'s vertices ``verts`` in turn (phase 3); False as soon as one of its
    cells is observed complex (where it is seen, with the vehicle's ``leg_stop`` ``"find"``),
    True once all are flown."""
    test = broken(corridor)
    for v in verts:
        vehicle.fly(v, Phase.CONFIRM, test)
        if test(vehicle.knowledge):
            return False
    return True
