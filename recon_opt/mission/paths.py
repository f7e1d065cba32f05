"""Phase 2 by the likeliest paths: attempt the corridor of least expected metres per chance of
confirming it, and choose again after every failure.

The paper's phase 2 (``search="plan"``) plans rounds on hypotheses, straight segments between
the flat cells of neighbouring survey columns, and enters phase 3 once a candidate built from
them is confident enough.  On rough seabeds few such segments are flat, and the loop observes
most of the area before a candidate is.  The path search (``search="paths"``) replaces those
rounds.  Each round:

- a corridor of cells known flat, if one joins the sides, is flown whole from its nearer end
  (phase 3), which confirms it: the one of least approach plus length
  (:func:`~recon_opt.world.corridors.known_corridor` from the vehicle);
- else the candidates are the likeliest paths (:func:`~recon_opt.world.likeliest.likeliest_path`)
  for every weight of :data:`WEIGHTS` and pull of :data:`~recon_opt.mission.proofs.PULLS`.  A
  candidate can be attempted three ways: flown along from either end (phase 3: a success is
  the corridor flown whole), or *probed*: its unknown cells flown to nearest first, a cell seen
  on the way not flown to (phase 2); when all are flat the next round flies the corridor known
  flat of least approach plus length (valued as the candidate flown from the end nearer the
  last probe).  Each way is valued by the expected metres
  of its route up to the first complex cell of the corridor, and the chance that none is, with
  the chances chained (:class:`~recon_opt.world.chained_chance.ChainedChance`); a candidate's
  attempt is its way of fewest expected metres.  The attempt flown is the one of least
  expected metres per chance of confirming (the rule for searching boxes in turn, each with a
  cost and a chance of success);
- with the barrier check, :func:`~recon_opt.mission.proofs.plan_proof`'s barrier is checked
  instead when its expected metres per chance of holding, chained the same way, are no more.

An attempt that fails has observed its first complex cell, and the next round's paths go round
it: the search re-plans from where the vehicle is rather than demanding more confidence.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from recon_opt.mission.confirmation import broken, fly_along, nearer_end_first
from recon_opt.mission.proofs import PULLS, ProofPlan, plan_proof
from recon_opt.mission.vehicle import AUV
from recon_opt.models import Cell, Corridor, Knowledge, Phase
from recon_opt.world.chained_chance import ChainedChance
from recon_opt.world.corridors import corners, corridor_through
from recon_opt.world.flat_chance import flat_chance
from recon_opt.world.likeliest import likeliest_path
from recon_opt.world.survey import cells_along
from recon_opt.world.swath import Swath

__all__ = [
    "SEARCHES",
    "WEIGHTS",
    "PathAttempt",
    "PathStep",
    "attempts_of",
    "fly_attempt",
    "path_corridor",
    "path_step",
    "plan_attempt",
    "probe_tour",
    "proof_cost_per_chance",
]

SEARCHES = ("auto", "plan", "paths")
"""How phase 2 looks for a corridor: rounds planned on hypotheses (``plan``, the paper's), the
likeliest paths attempted in turn (``paths``, this module), or the path search where it is the
shorter and no setting asks for planned rounds (``auto``,
:meth:`~recon_opt.mission.loop.MissionConfig.flies_paths`)."""

WEIGHTS: tuple[float, ...] = (1.0, 4.0)
"""Weights of a cell's doubt ``−log p`` against its length in the likeliest paths' costs."""


@dataclass(frozen=True, slots=True)
class PathAttempt:
    """A way to attempt a candidate corridor.

    Parameters
    ----------
    corridor
        The candidate.
    route
        The cells to fly to in turn from the vehicle: the corridor's vertices from one end, or
        (probed) its unknown cells nearest first.
    probes
        How many cells of ``route`` are probes of unknown cells (0: the corridor is flown
        along from an end).
    expected_m
        The expected metres of the attempt up to the first complex cell of the corridor:
        ``route``, and (probed) then the corridor from the end nearer the last probe.
    chance
        The chance that every unknown cell of the corridor is flat (chained).
    """

    corridor: Corridor
    route: tuple[Cell, ...]
    probes: int
    expected_m: float
    chance: float

    @property
    def cost_per_chance(self) -> float:
        """Expected metres per unit chance of confirming the corridor."""
        return self.expected_m / max(self.chance, 1e-300)


@dataclass(frozen=True, slots=True)
class PathStep:
    """A round of the path search: an attempt, or a barrier check (exactly one)."""

    attempt: PathAttempt | None = None
    proof: ProofPlan | None = None


def path_corridor(path: Sequence[Cell], knowledge: Knowledge) -> Corridor:
    """The corridor through ``path``'s turning points (collinear runs merged), with every cell
    its legs touch."""
    return corridor_through(corners(list(path)), knowledge)


def probe_tour(cells: Sequence[Cell], pos: Cell, swath: Swath | None = None) -> list[Cell]:
    """The tour from ``pos`` that flies always to the nearest of ``cells`` not yet observed,
    each leg observing what ``swath`` says (default: the cells it touches)."""
    tour, here, left = [], pos, set(cells)
    while left:
        target = min(left, key=lambda c: (math.dist(c, here), c))
        left.difference_update(cells_along([here, target], swath))
        left.discard(target)
        tour.append(target)
        here = target
    return tour


def attempts_of(
    corridor: Corridor,
    knowledge: Knowledge,
    pos: Cell,
    chained: ChainedChance,
    swath: Swath | None = None,
) -> list[PathAttempt]:
    """The ways to attempt ``corridor`` from ``pos``: along from the nearer end, along from
    the other, and probed (the module's notes) when it has unknown cells."""
    first = nearer_end_first(corridor, pos)
    mask = knowledge.unknown_mask
    unknown = [c for c in corridor.cells if mask[c]]
    tour = probe_tour(unknown, pos, swath)
    last = tour[-1] if tour else pos
    along, back = tuple(first), tuple(first[::-1])
    ways = [(along, along, 0), (back, back, 0)]
    if tour:
        ways.append((tuple(tour), (*tour, *nearer_end_first(corridor, last)), len(tour)))
    out = []
    for route, valued, probes in ways:
        expected, chance = chained.along([pos, *valued], corridor.cells, True, swath)
        out.append(PathAttempt(corridor, route, probes, expected, chance))
    return out


def plan_attempt(
    knowledge: Knowledge,
    pos: Cell,
    chance: NDArray[np.float64],
    chained: ChainedChance,
    swath: Swath | None = None,
) -> PathAttempt | None:
    """The attempt of least expected metres per chance among the likeliest paths' (the module's
    notes), each cell's chance to be flat ``chance`` in the paths' costs and ``chained`` in the
    attempts' values; None if no path is open.  Ties go to the first candidate found."""
    best: PathAttempt | None = None
    seen: set[tuple[Cell, ...]] = set()
    for weight in WEIGHTS:
        for pull in PULLS:
            path = likeliest_path(knowledge, chance, weight, pos, pull)
            if path is None or tuple(path) in seen:
                continue
            seen.add(tuple(path))
            corridor = path_corridor(path, knowledge)
            attempt = min(
                attempts_of(corridor, knowledge, pos, chained, swath), key=lambda a: a.expected_m
            )
            if best is None or attempt.cost_per_chance < best.cost_per_chance:
                best = attempt
    return best


def proof_cost_per_chance(
    proof: ProofPlan, pos: Cell, chained: ChainedChance, swath: Swath | None = None
) -> float:
    """A barrier check's expected metres per chance of holding, its cells' chances to be
    complex chained along its route."""
    expected, holds = chained.along([pos, *proof.route], proof.barrier, False, swath)
    return expected / max(holds, 1e-300)


def path_step(
    knowledge: Knowledge, pos: Cell, swath: Swath | None, barrier_check: bool
) -> PathStep:
    """The path search's round for a vehicle at ``pos`` knowing ``knowledge`` whose sonar
    observes ``swath`` (None: the cells a leg touches): the attempt of :func:`plan_attempt`, or
    with ``barrier_check`` the planned proof when its expected metres per chance are no more
    than the attempt's."""
    chained = ChainedChance(knowledge)
    chance = flat_chance(knowledge, chained.length, chained.prior_weight)
    attempt = plan_attempt(knowledge, pos, chance, chained, swath)
    if barrier_check:
        proof = plan_proof(knowledge, pos, swath, chance)
        if proof is not None and (
            attempt is None
            or proof_cost_per_chance(proof, pos, chained, swath) <= attempt.cost_per_chance
        ):
            return PathStep(proof=proof)
    return PathStep(attempt=attempt)


def fly_attempt(vehicle: AUV, attempt: PathAttempt) -> bool:
    """Fly ``attempt``: one along its corridor in phase 3, True once the corridor is flown
    whole; a probed one its probes in phase 2, then nothing more (False: if no probe failed
    its corridor is in general known flat, and the next round then flies the corridor known
    flat of least approach plus length; a cell left unknown, seen on no leg of a detour round
    a zone or undecided by its look, leaves the next round to choose again). Either stops as
    soon as a cell of the corridor is observed complex (where it is seen, with the vehicle's
    ``leg_stop`` ``"find"``)."""
    if not attempt.probes:
        return fly_along(vehicle, attempt.corridor, attempt.route)
    test = broken(attempt.corridor)
    for target in attempt.route:
        vehicle.fly(target, Phase.PLAN, test)
        if test(vehicle.knowledge):
            break
    return False
