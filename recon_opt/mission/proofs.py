"""Proofs of no passage planned for the distance they cost: which barrier, and in what order.

A barrier check (:func:`recon_opt.mission.loop.check_barrier`) flies to a barrier's unknown
cells until one is found flat (the proof fails) or all are complex (no passage is proven).
What it costs is the distance flown before that decision, and with each unknown cell ``c``
flat with chance ``p_c`` (:func:`~recon_opt.world.flat_chance.flat_chance`, taken as
independent) a route through the barrier's cells costs in expectation

    E = Σ_k ℓ_k Π_{c seen before leg k} (1 − p_c),

each leg ``ℓ_k`` counted only while every barrier cell seen so far is complex; a leg observes
its whole swath, so a leg along a barrier's line sees many of its cells.  The barrier holds
with ``H = Π (1 − p_c)``.  Barriers tried one after another until one holds cost least in
expectation when each is the one of least ``E / H`` (the rule for searching boxes in turn,
each with a cost and a chance of success), so :func:`plan_proof` takes several minimum cuts
— the fewest cells, the likeliest to hold (capacities ``−log(1 − p_c)``), and the likeliest
with a pull towards the vehicle — routes each by :func:`proof_route`, and keeps the least
``E / H``.

The ``barrier_route`` setting of :class:`~recon_opt.mission.loop.MissionConfig` chooses between
``nearest`` (the fewest cells, nearest first) and ``expected`` (this module).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from recon_opt.mission.proof_kernel import improve_route, route_cost
from recon_opt.models import Cell, Knowledge
from recon_opt.world.barrier import minimum_barrier
from recon_opt.world.flat_chance import flat_chance
from recon_opt.world.swath import Swath, leg_sightings

__all__ = [
    "BARRIER_ROUTES",
    "BARRIER_WEIGHS",
    "FIXED_BARRIER_RULES",
    "PULLS",
    "ProofPlan",
    "barrier_candidates",
    "expected_proof_m",
    "plan_proof",
    "proof_route",
]

BARRIER_ROUTES = ("nearest", "expected")
"""How a barrier check chooses its barrier and flies it: the fewest cells, nearest first
(``nearest``), or by expected distance to a decision (``expected``, :func:`plan_proof`)."""

BARRIER_WEIGHS = ("odds", "expected")
"""How the barrier is weighed against the candidate corridor: the fewest cells against the
candidate's unknown ones at :data:`~recon_opt.world.barrier.BARRIER_ODDS` (``odds``), or
:func:`plan_proof`'s expected metres per chance of holding against the candidate attempt's
per chance of confirming it (``expected``)."""

FIXED_BARRIER_RULES: dict[str, Any] = {
    "barrier_route": "nearest",
    "barrier_weigh": "odds",
    "confidence_learning": 1.0,
}
"""The :class:`~recon_opt.mission.loop.MissionConfig` settings of barriers checked at fixed
odds, nearest first, against a fixed confidence: the loop of package 0.2.0
(``MissionConfig(**FIXED_BARRIER_RULES)``); a fleet takes its fixed confidence (its tasks
weigh every candidate as if none had failed)."""

PULLS: tuple[float, ...] = (0.0, 1.0, 3.0)
"""Weights of the pull towards the vehicle in the likeliest barriers' capacities: each cell's
``−log(1 − p_c)`` plus the pull times its distance from the vehicle over the grid's side."""

_SCALE = 1000
"""Capacities are whole numbers: weights times this, rounded, at least 1."""
_CHANCE_CAP = 0.999
"""Chances are clipped below this, so that a cell all but sure flat still has a finite weight."""
_MOVES = 4000
"""Routes tried by one local search at most (bounds a round's planning on long barriers)."""


@dataclass(frozen=True, slots=True)
class ProofPlan:
    """A barrier to check and the route that checks it.

    Parameters
    ----------
    barrier
        The barrier's unknown cells, by row then column.
    route
        The cells to fly to in turn (a cell already seen when its turn comes is not flown to).
    expected_m
        The route's expected distance in metres to a decision (:func:`expected_proof_m`).
    holds
        The chance that every cell of the barrier is complex.
    """

    barrier: tuple[Cell, ...]
    route: tuple[Cell, ...]
    expected_m: float
    holds: float

    @property
    def cost_per_chance(self) -> float:
        """Expected metres per unit chance of proving no passage, ``E / H``."""
        return self.expected_m / max(self.holds, 1e-300)


class _Legs:
    """The legs between the vehicle and a barrier's cells: their lengths and which of the
    barrier's cells each observes, for the compiled route costs
    (:mod:`recon_opt.mission.proof_kernel`)."""

    def __init__(
        self,
        pos: Cell,
        cells: Sequence[Cell],
        chance: NDArray[np.float64],
        cell_m: float,
        swath: Swath | None,
    ):
        nodes = [pos, *cells]
        self.stay = np.array([1.0 - float(chance[c]) for c in cells])
        self.length = np.array([[math.dist(a, b) * cell_m for b in nodes] for a in nodes])
        at = np.array(nodes, dtype=np.int64)
        reach = 0.0 if swath is None else swath.reach
        # a route never flies from a node to itself: the diagonal's sightings go unread
        seen_start, seen_cells = leg_sightings(at, at[1:], reach)
        self.arrays = (self.length, seen_start, seen_cells, self.stay)
        """The kernel's arguments after the order: lengths, each leg's cells seen, chances."""

    def cost(self, order: Sequence[int]) -> float:
        """Expected metres of flying to ``cells[i]`` for ``i`` in ``order`` in turn."""
        return float(route_cost(np.asarray(order, dtype=np.int64), *self.arrays))

    def improve(self, order: Sequence[int]) -> tuple[list[int], float]:
        """``order`` improved by local search (at most :data:`_MOVES` routes;
        :func:`~recon_opt.mission.proof_kernel.improve_route`), and its cost."""
        found, cost = improve_route(np.asarray(order, dtype=np.int64), *self.arrays, _MOVES)
        return [int(i) for i in found], float(cost)


def _greedy(legs: _Legs, m: int, key: str) -> list[int]:
    """An order of the ``m`` cells built one at a time: the nearest (``distance``) or the one
    of least distance per chance of a flat find (``ratio``)."""
    order: list[int] = []
    left, at = set(range(m)), 0
    while left:
        if key == "distance":
            nxt = min(left, key=lambda i: (legs.length[at][i + 1], i))
        else:
            nxt = min(left, key=lambda i: (legs.length[at][i + 1] / (1.05 - legs.stay[i]), i))
        order.append(nxt)
        left.discard(nxt)
        at = nxt + 1
    return order


def proof_route(
    barrier: Sequence[Cell],
    knowledge: Knowledge,
    pos: Cell,
    chance: NDArray[np.float64],
    swath: Swath | None = None,
) -> tuple[tuple[Cell, ...], float]:
    """The route through ``barrier``'s unknown cells from ``pos`` of least expected distance
    to a decision found (nearest first, least distance per chance of a flat find, each
    improved by local search), and that distance in metres."""
    mask = knowledge.unknown_mask
    cells = sorted(c for c in barrier if mask[c])
    if not cells:
        return (), 0.0
    legs = _Legs(pos, cells, chance, knowledge.cell_m, swath)
    best: tuple[list[int], float] | None = None
    for key in ("distance", "ratio"):
        found = legs.improve(_greedy(legs, len(cells), key))
        if best is None or found[1] < best[1] - 1e-9:
            best = found
    assert best is not None
    return tuple(cells[i] for i in best[0]), best[1]


def expected_proof_m(
    route: Sequence[Cell],
    barrier: Sequence[Cell],
    knowledge: Knowledge,
    pos: Cell,
    chance: NDArray[np.float64],
    swath: Swath | None = None,
) -> float:
    """The expected metres of a barrier check flying ``route`` from ``pos`` (the module's
    ``E``), each unknown cell of ``barrier`` flat with its ``chance``, independently."""
    cells = sorted(c for c in barrier if knowledge.unknown_mask[c])
    index = {c: i for i, c in enumerate(cells)}
    legs = _Legs(pos, cells, chance, knowledge.cell_m, swath)
    return legs.cost([index[c] for c in route if c in index])


def barrier_candidates(
    knowledge: Knowledge, chance: NDArray[np.float64], pos: Cell
) -> list[tuple[Cell, ...]]:
    """Distinct open barriers worth weighing: the fewest cells, and for each pull of
    :data:`PULLS` the likeliest to hold with that pull towards ``pos`` (a minimum cut with
    capacities ``−log(1 − p_c)`` plus the pull times the distance over the side)."""
    found: list[tuple[Cell, ...]] = []
    fewest = minimum_barrier(knowledge)
    if not fewest:
        return found
    found.append(fewest)
    n = knowledge.n
    weight = -np.log1p(-np.minimum(chance, _CHANCE_CAP))
    rows, cols = np.indices((n, n))
    away = np.hypot(rows - pos[0], cols - pos[1]) / n
    for pull in PULLS:
        capacity = np.maximum(np.rint((weight + pull * away) * _SCALE), 1).astype(np.int64)
        barrier = minimum_barrier(knowledge, capacity)
        if barrier and barrier not in found:
            found.append(barrier)
    return found


def plan_proof(
    knowledge: Knowledge,
    pos: Cell,
    swath: Swath | None = None,
    chance: NDArray[np.float64] | None = None,
) -> ProofPlan | None:
    """The barrier of least expected metres per chance of holding among
    :func:`barrier_candidates`, with its :func:`proof_route`; None if no barrier is open.

    ``chance`` is each cell's chance to be flat (default :func:`flat_chance` of
    ``knowledge``); ties go to the fewer cells, then to the cells in order.
    """
    if chance is None:
        chance = flat_chance(knowledge)
    plans, mask = [], knowledge.unknown_mask
    for barrier in barrier_candidates(knowledge, chance, pos):
        route, expected = proof_route(barrier, knowledge, pos, chance, swath)
        holds = math.prod(1.0 - float(chance[c]) for c in barrier if mask[c])
        plans.append(ProofPlan(barrier, route, expected, holds))
    if not plans:
        return None
    return min(plans, key=lambda p: (p.cost_per_chance, len(p.barrier), p.barrier))
