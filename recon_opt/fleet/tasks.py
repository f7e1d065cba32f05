"""A fleet's tasks: committed routes that a vehicle flies instead of its part of the team
round — a confident corridor to traverse, a likelier barrier to check, a column to survey —
and how they are chosen, for the fleet at a rendezvous or for one vehicle alone between two.

A vehicle decides as the single vehicle does at each round (:func:`due_task`); alone, it takes
a task only when the task and the way on to the rendezvous fit before the window closes, and
otherwise, once between two rendezvous, as much of it as fits (:func:`task_alone`).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence
from dataclasses import dataclass

from recon_opt.fleet.vehicle import ARRIVAL_MARGIN_S, FleetVehicle
from recon_opt.mission.audit import AuditError
from recon_opt.mission.confirmation import end_first
from recon_opt.mission.loop import MissionConfig, column_to_survey, expected_step, round_step
from recon_opt.mission.proofs import plan_proof
from recon_opt.models import (
    AnchorLayers,
    Cell,
    CellState,
    Corridor,
    Knowledge,
    Phase,
    ReconInstance,
    RoundRecord,
    RoundStatus,
)
from recon_opt.world.corridors import candidate_corridor
from recon_opt.world.hypotheses import generate_hypotheses
from recon_opt.world.survey import cells_along

__all__ = ["Task", "check_in_order", "due_task", "fleet_tasks", "task_alone"]


@dataclass(frozen=True, slots=True)
class Task:
    """A committed route for one vehicle instead of its part of the team round."""

    vehicle: FleetVehicle
    kind: str
    """``confirm`` (a corridor), ``barrier`` (a barrier check) or ``survey`` (a column)."""
    route: tuple[Cell, ...]
    end: Cell | None = None
    corridor: Corridor | None = None
    barrier: tuple[Cell, ...] = ()
    whole: bool = True
    """False: only the beginning of it, as far as the time allows."""


def fleet_tasks(
    cfg: MissionConfig,
    vehicles: Sequence[FleetVehicle],
    knowledge: Knowledge,
    layers: AnchorLayers,
    instance: ReconInstance,
    here: Cell,
) -> list[Task]:
    """The fleet's tasks at ``here`` on the pooled knowledge: phase 3 or a barrier check for
    the fastest vehicle, if due; with no waypoint left, one more column for each vehicle
    (the fastest first) while columns are left."""
    fastest = max(vehicles, key=lambda v: v.asset.speed_mps)
    due = due_task(cfg, fastest, knowledge, layers, here)
    if due is not None:
        return [due]
    if instance.n_waypoints > 0:
        return []
    tasks = []
    for v in sorted(vehicles, key=lambda v: -v.asset.speed_mps):
        col = column_to_survey(layers)
        if col is None:
            break
        layers = layers.with_survey_column(col)
        tasks.append(_survey(v, col, here))
    if not tasks:
        raise AuditError("every column is surveyed, yet neither a corridor nor no passage")
    return tasks


def due_task(
    cfg: MissionConfig, v: FleetVehicle, knowledge: Knowledge, layers: AnchorLayers, here: Cell
) -> Task | None:
    """For ``v`` at ``here``, as the single vehicle decides at each round: a confident
    candidate corridor to traverse (its far end the task's end), else a barrier worth
    checking before the candidate (with the barrier check on; weighed and routed as
    ``cfg.barrier_weigh`` and ``cfg.barrier_route`` say), else None; with ``barrier_first``
    the barrier is weighed first."""
    hyps = generate_hypotheses(knowledge, layers, cfg.beta)
    cand = candidate_corridor(knowledge, layers, hyps)
    if cfg.barrier_weigh == "expected":
        step = expected_step(cfg, knowledge, here, v.swath, cand)
    else:
        step = round_step(cfg, knowledge, cand)
    if step.barrier:
        plan = step.proof
        if plan is None and cfg.barrier_route == "expected":
            plan = plan_proof(knowledge, here, v.swath)
        cells = plan.route if plan is not None else tuple(_nearest_first(here, step.barrier))
        barrier = plan.barrier if plan is not None else step.barrier
        return Task(v, "barrier", cells, barrier=barrier)
    if step.corridor is not None:
        verts = tuple(end_first(step.corridor, knowledge, here, cfg.phase3_order, v.swath))
        return Task(v, "confirm", verts, end=verts[-1], corridor=step.corridor)
    return None


def task_alone(cfg: MissionConfig, v: FleetVehicle, place: Cell, deadline: float) -> Task | None:
    """A confident corridor, a likelier barrier, or with no waypoint left a column to
    survey, for ``v`` on its own knowledge, if its route and the way on to ``place`` fit
    before ``deadline``; else once between rendezvous the part of it that fits."""
    task = due_task(cfg, v, v.knowledge, v.layers, v.pos)
    if task is None:
        instance = v.round_instance(cfg, v.pos, v.swath, v.assumed())
        col = column_to_survey(v.layers) if instance.n_waypoints == 0 else None
        if col is None:
            return None
        task = _survey(v, col, v.pos)
    if _fits(v, task.route, place, deadline):
        return task
    if v.scouted:
        return None
    # not the whole of it: as far along as the time allows, once between rendezvous
    v.scouted = True
    part = _part(v, task.route, place, deadline)
    return dataclasses.replace(task, route=part, whole=False) if part else None


def check_in_order(v: FleetVehicle, task: Task) -> RoundRecord:
    """Fly the task's route through the barrier's cells, skipping those known, until one is
    known flat (every one complex is the longest this can be: what the window was chosen
    for; a route cut short ends at a cell on the way); the record has status
    :attr:`RoundStatus.BARRIER`."""
    flown: list[Cell] = [v.pos]
    barrier = set(task.barrier)
    for cell in task.route:
        if any(v.knowledge.at(c) is CellState.FLAT for c in barrier):
            break
        if cell not in barrier or v.knowledge.at(cell) is CellState.UNKNOWN:
            v.fly(cell, Phase.PLAN)
            flown.append(cell)
    note = f"{v.asset.name}: barrier check of {len(task.barrier)} cells, {len(flown) - 1} flown to"
    return RoundRecord(
        v.round, 0, 0, RoundStatus.BARRIER, math.nan, None, None, 0.0, tuple(flown), note
    )


def _nearest_first(start: Cell, cells: Sequence[Cell]) -> list[Cell]:
    """``cells`` in the order the barrier check flies them when every one is complex."""
    left, here, order = set(cells), start, []
    while left:
        here = min(left, key=lambda c: (math.dist(c, here), c))
        left.discard(here)
        order.append(here)
    return order


def _survey(v: FleetVehicle, col: int, here: Cell) -> Task:
    """Column ``col`` for ``v``, from its end nearer ``here``."""
    ends = sorted([(0, col), (v.seabed.n - 1, col)], key=lambda c: math.dist(c, here))
    return Task(v, "survey", tuple(ends))


def _fits(v: FleetVehicle, route: Sequence[Cell], place: Cell, deadline: float) -> bool:
    """Whether ``v`` can fly ``route`` and on to ``place`` before ``deadline`` and within
    its endurance."""
    seconds = v.seconds_to(place, route)
    fits = v.clock + seconds <= deadline - 2 * ARRIVAL_MARGIN_S
    return fits and seconds * v.asset.speed_mps <= v.endurance_m - v.distance


def _part(v: FleetVehicle, route: Sequence[Cell], place: Cell, deadline: float) -> tuple[Cell, ...]:
    """The longest beginning of ``route`` (its turning points, then a free cell on the next
    leg) that ``v`` can fly and still reach ``place`` before ``deadline``."""
    best: tuple[Cell, ...] = ()
    done: list[Cell] = []
    here = v.pos
    for vertex in route:
        for cell in cells_along([here, vertex])[1:]:
            if not v.waters.flyable(cell):
                continue
            trial = (*done, cell)
            if not _fits(v, trial, place, deadline):
                return best
            best = trial
        done.append(vertex)
        here = vertex
    return best
