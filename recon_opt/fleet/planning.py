"""A fleet's planning round: one team orienteering round for vehicles that leave one cell and
must be at the rendezvous within their budgets, solved as the mission's config says, and its
record kept by each vehicle."""

from __future__ import annotations

import threading
import time
from collections.abc import Sequence

from recon_opt.fleet.rendezvous import rendezvous_problem
from recon_opt.fleet.vehicle import FleetVehicle
from recon_opt.mission.loop import MissionConfig, finite_or_none, solve_round
from recon_opt.models import Cell, ReconInstance, RoundRecord, RoundStatus, SolveStatus

__all__ = ["team_round"]


def team_round(
    instance: ReconInstance,
    place: Cell,
    vehicles: Sequence[FleetVehicle],
    budgets: Sequence[float],
    cfg: MissionConfig,
    round_no: int,
    stop: threading.Event,
    note: str,
) -> tuple[list[list[Cell]], RoundRecord]:
    """Round ``round_no`` for ``vehicles``, each within its budget in metres, from the
    instance's start to ``place``.

    Returns
    -------
    plans
        Per vehicle, the waypoints to fly (the start and ``place`` left out); every one
        empty when the round found no plan for them all.
    record
        The round's record with the first vehicle's path (the planning time counted there);
        each vehicle keeps its own, with its path, in its records.
    """
    names = [v.asset.name for v in vehicles]
    problem, cells = rendezvous_problem(instance, place, budgets, names)
    began = time.perf_counter()
    result = solve_round(problem, cfg, round_no, stop)
    elapsed = time.perf_counter() - began
    paths = result.paths if result.status is not SolveStatus.INFEASIBLE else ()
    if len(paths) != len(vehicles):
        paths = tuple((0,) for _ in vehicles)
    bound, gap = finite_or_none(result.bound), finite_or_none(result.gap)
    status = RoundStatus.of(result.status)
    shared = (round_no, instance.n_waypoints, len(instance.hypotheses), status)
    plans, records = [], []
    for k, (v, path) in enumerate(zip(vehicles, paths, strict=True)):
        route = tuple(cells[i] for i in path)
        time_s = elapsed if k == 0 else 0.0
        record = RoundRecord(
            *shared, result.objective, bound, gap, time_s, route, note + ", ".join(names)
        )
        v.records.append((v.clock, record))
        records.append(record)
        plans.append([c for c in route[1:] if c != place])
    return plans, records[0]
