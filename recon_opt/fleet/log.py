"""What a fleet flew, timed by the temporal LP, and its audit against the truth.

Every vehicle's legs are scheduled in order with each rendezvous a zero-length surfacing
happening: a window on each vehicle's surfacing and the surfacings simultaneous
(:func:`~recon_opt.solver.temporal_lp.schedule`, earliest start times).  The simulation's clock
is one such schedule (the LP's separation of dependent happenings aside), so the LP finding
none is a bug, never a result.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

from recon_opt.fleet.vehicle import FleetVehicle
from recon_opt.mission.audit import AuditError, audit
from recon_opt.mission.loop import MissionConfig
from recon_opt.mission.summaries import observed_by
from recon_opt.models import (
    Happening,
    MissionLog,
    Outcome,
    Rendezvous,
    RoundRecord,
    Schedule,
    Seabed,
    SolveStatus,
    Window,
)
from recon_opt.models.fleet import Decision, FleetLog, Surfacing
from recon_opt.solver.temporal_lp import schedule
from recon_opt.world.corridors import known_corridor

__all__ = ["audit_fleet", "audit_timing", "fleet_log", "fleet_schedule"]


def fleet_schedule(
    vehicles: Sequence[tuple[str, float, Sequence[float]]], surfacings: Sequence[Surfacing]
) -> tuple[Schedule, list[dict[str, int]]]:
    """The earliest schedule of a fleet's legs and rendezvous.

    Parameters
    ----------
    vehicles
        Per vehicle, its name, its speed in m/s and the lengths of its legs in metres.
    surfacings
        The rendezvous, each with the number of legs every vehicle had flown before it.

    Returns
    -------
    The schedule (a zero-length leg for each surfacing), and per surfacing the index of each
    vehicle's surfacing leg in it.
    """
    durations: dict[str, list[float]] = {name: [] for name, _, _ in vehicles}
    marks: list[dict[str, int]] = []
    flown = [0] * len(vehicles)
    for s in surfacings:
        at = {}
        for k, (name, speed, lengths) in enumerate(vehicles):
            durations[name] += [m / speed for m in lengths[flown[k] : s.legs[k]]]
            flown[k] = s.legs[k]
            at[name] = len(durations[name])
            durations[name].append(0.0)
        marks.append(at)
    for k, (name, speed, lengths) in enumerate(vehicles):
        durations[name] += [m / speed for m in lengths[flown[k] :]]
    windows, meets = [], []
    names = [name for name, _, _ in vehicles]
    for s, at in zip(surfacings, marks, strict=True):
        opens, closes = s.window
        windows += [Window(name, at[name], Happening.START, opens, closes) for name in names]
        first = (names[0], at[names[0]], Happening.START)
        meets += [
            Rendezvous(first, (name, at[name], Happening.START), opens, closes, max_apart=0.0)
            for name in names[1:]
        ]
    return schedule(durations, windows=windows, rendezvous=meets), marks


def fleet_log(
    vehicles: Sequence[FleetVehicle],
    surfacings: Sequence[Surfacing],
    rounds: Sequence[RoundRecord],
    decision: Decision | None,
    outcome: Outcome,
    cfg: MissionConfig,
    wall_time_s: float,
) -> FleetLog:
    """The log of a fleet's flight, its legs timed by :func:`fleet_schedule`."""
    seabed = vehicles[0].seabed
    timed = [(v.asset.name, v.asset.speed_mps, [leg.length_m for leg in v.legs]) for v in vehicles]
    plan, marks = fleet_schedule(timed, surfacings)
    if plan.status is not SolveStatus.OPTIMAL:
        raise AuditError(f"the fleet's legs cannot be scheduled: {', '.join(plan.conflicts)}")
    starts = []
    for name, _, _ in timed:
        surfacing = {at[name] for at in marks}
        starts.append(tuple(t for i, t in enumerate(plan.starts[name]) if i not in surfacing))
    if decision is not None and decision.vehicle is not None:
        name = timed[decision.vehicle][0]
        decided = plan.starts[name][-1] + plan.durations[name][-1] if plan.starts[name] else 0.0
    elif decision is not None:
        first = timed[0][0]
        decided = plan.starts[first][marks[-1][first]] if marks else decision.time_s
    else:
        decided = plan.makespan if math.isfinite(plan.makespan) else 0.0
    corridor = decision.corridor if decision is not None else None
    method = ("paths" if cfg.search == "paths" else cfg.planner) + (
        "+barrier" if cfg.barrier_check else ""
    )
    alone = tuple(
        MissionLog(
            method,
            seabed.n,
            seabed.side_m,
            tuple(v.legs),
            (),
            (),
            outcome,
            sonar_range_m=v.swath.range_m,
        )
        for v in vehicles
    )
    pooled = observed_by(alone, seabed)
    shortest = known_corridor(pooled) if outcome is Outcome.CORRIDOR else None
    logs = tuple(
        MissionLog(
            method=method,
            n=seabed.n,
            side_m=seabed.side_m,
            legs=tuple(v.legs),
            rounds=tuple(r for _, r in v.records),
            replans=tuple(r for _, r in v.replans),
            outcome=outcome,
            corridor=corridor.vertices if corridor else (),
            corridor_cells=corridor.cells if corridor else (),
            corridor_length_m=corridor.length_m if corridor else 0.0,
            observed_fraction=observed_by([log], seabed).observed_fraction,
            phase3_attempts=v.attempts,
            known_corridor=shortest.vertices if shortest else (),
            known_corridor_length_m=shortest.length_m if shortest else 0.0,
            sonar_range_m=v.swath.range_m,
        )
        for v, log in zip(vehicles, alone, strict=True)
    )
    return FleetLog(
        method=method,
        assets=tuple(v.asset for v in vehicles),
        vehicles=logs,
        rounds=tuple(rounds),
        leg_starts=tuple(starts),
        surfacings=tuple(surfacings),
        outcome=outcome,
        makespan_s=float(decided),
        observed_fraction=pooled.observed_fraction,
        wall_time_s=wall_time_s,
    )


def audit_fleet(log: FleetLog, seabed: Seabed) -> None:
    """Check a fleet mission against the truth: its outcome (as
    :func:`~recon_opt.mission.audit.audit` does for one vehicle), and its clock
    (:func:`audit_timing`)."""
    audit(log.vehicles[0], seabed)
    audit_timing(log)


def audit_timing(log: FleetLog) -> None:
    """Check a fleet's clock: every vehicle where it surfaced at each rendezvous, inside its
    window, and every leg's start time a schedule of the legs in order."""
    for s in log.surfacings:
        if not s.window[0] - 1e-6 <= s.time_s <= s.window[1] + 1e-6:
            raise AuditError(f"the rendezvous at {s.time_s:.1f} s is outside its window {s.window}")
        for v, asset, flown, place in zip(log.vehicles, log.assets, s.legs, s.where, strict=True):
            at = v.legs[flown - 1].end if flown else None
            if at is not None and at != place:
                raise AuditError(f"{asset.name} was at {at}, not where it surfaced, {place}")
    for v, asset, starts in zip(log.vehicles, log.assets, log.leg_starts, strict=True):
        for leg, began, nxt in zip(v.legs, starts, starts[1:], strict=False):
            if nxt < began + leg.length_m / asset.speed_mps - 1e-6:
                raise AuditError(f"{asset.name}'s legs overlap in time at {began:.1f} s")
