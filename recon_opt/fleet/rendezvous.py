"""Rounds that end at a rendezvous: where a fleet meets next, and the recon round for vehicles
that leave one cell together and must be at another within their budgets."""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence

import numpy as np

from recon_opt.models import (
    Cell,
    EndRule,
    OrienteeringProblem,
    ReconInputError,
    ReconInstance,
    Vehicle,
    Waypoint,
)

__all__ = ["next_window", "rendezvous_place", "rendezvous_problem"]


def rendezvous_place(instance: ReconInstance) -> Cell:
    """The waypoint nearest the reward-weighted centre of a round's waypoints (the start
    when there is none): the place where the search is, for the next rendezvous.

    Examples
    --------
    >>> from recon_opt.mission.loop import run_phase1
    >>> from recon_opt.world.seabed import random_seabed
    >>> rendezvous_place(run_phase1(random_seabed(n=20, seed=0)).instance)
    (10, 12)
    """
    if instance.n_waypoints == 0:
        return instance.start.cell
    rewards = np.array([instance.reward(i) for i in range(1, instance.n_waypoints + 1)])
    cells = np.array([w.cell for w in instance.waypoints], dtype=np.float64)
    weights = rewards if rewards.sum() > 0 else np.ones_like(rewards)
    centre = (cells * weights[:, None]).sum(axis=0) / weights.sum()
    nearest = int(np.argmin(((cells - centre) ** 2).sum(axis=1)))
    return instance.waypoints[nearest].cell


def rendezvous_problem(
    instance: ReconInstance, end: Cell, budgets: Sequence[float], names: Sequence[str] = ()
) -> tuple[OrienteeringProblem, tuple[Cell, ...]]:
    """The round ``instance`` for vehicles that all leave its start and must end at ``end``,
    each path at most its budget long (one budget: a single vehicle's problem).

    Returns the problem and the cell of each of its nodes: the instance's, and ``end``
    appended (covering nothing) when it is not one of them.

    Examples
    --------
    >>> from recon_opt.mission.loop import run_phase1
    >>> from recon_opt.world.seabed import random_seabed
    >>> inst = run_phase1(random_seabed(n=20, seed=0)).instance
    >>> p, cells = rendezvous_problem(inst, (0, 0), [3000.0, 3000.0])
    >>> p.n_vehicles, p.vehicles[0].end.value, cells[p.vehicles[0].end_node]
    (2, 'fixed', (0, 0))
    """
    if not budgets:
        raise ReconInputError("a rendezvous round needs at least one vehicle's budget")
    n = instance.n
    if not (0 <= end[0] < n and 0 <= end[1] < n):
        raise ReconInputError(f"rendezvous cell {end} is outside the {n}x{n} grid")
    problem = OrienteeringProblem.from_recon(instance)
    cells = [w.cell for w in instance.nodes]
    if end in cells:
        e = cells.index(end)
    else:
        e = len(cells)
        meet = Waypoint.of_cell(end, n, instance.side_m)
        problem = dataclasses.replace(
            problem,
            distances=instance.leg_lengths([*cells, end]),
            covers=(*problem.covers, ()),
            labels=(*problem.labels, meet.id),
        )
        cells.append(end)
    for b in budgets:
        if not (math.isfinite(b) and b >= 0):
            raise ReconInputError(f"a rendezvous budget must be finite and >= 0, got {b}")
    labels = list(names) or [str(k) for k in range(len(budgets))]
    vehicles = [
        Vehicle(0, EndRule.CLOSED, budget=b, name=label)
        if e == 0
        else Vehicle(0, EndRule.FIXED, e, budget=b, name=label)
        for b, label in zip(budgets, labels, strict=True)
    ]
    return OrienteeringProblem.team(problem, vehicles), tuple(cells)


def next_window(
    now: float,
    needs: Sequence[float],
    every: float,
    length: float,
    lead: float = 0.0,
    origin: float = 0.0,
) -> tuple[float, float]:
    """The first surfacing window ``[origin + k·every, origin + k·every + length]`` (k ≥ 0)
    that opens at least ``lead`` seconds after ``now`` and that each vehicle can make:
    ``needs`` are the seconds each must fly at least, and it must be there by the window's
    close.

    Examples
    --------
    >>> next_window(100.0, [500.0, 2500.0], every=1800.0, length=300.0, lead=900.0)
    (3600.0, 3900.0)
    >>> next_window(100.0, [10.0], every=1800.0, length=300.0, origin=2533.0)
    (2533.0, 2833.0)
    """
    k = max(0, math.ceil((now + lead - origin) / every - 1e-9))
    latest = max(needs, default=0.0)
    k = max(k, math.ceil((now + latest - length - origin) / every - 1e-9))
    opens = origin + k * every
    return opens, opens + length
