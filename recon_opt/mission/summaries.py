"""What a mission did, for people: the summary table and the knowledge at its end."""

from __future__ import annotations

import statistics
from collections.abc import Sequence

from recon_opt.formats.tables import table
from recon_opt.mission.certify import Certificate
from recon_opt.models import Cell, Knowledge, MissionLog, Outcome, Phase, RoundStatus, Seabed
from recon_opt.models.acoustic import MESSAGE_FATES
from recon_opt.models.fleet import FleetLog, Surfacing
from recon_opt.models.risk_report import RiskReport
from recon_opt.world.swath import Swath

__all__ = ["final_knowledge", "fleet_summary", "mission_summary", "observed_by", "risk_lines"]


def final_knowledge(log: MissionLog, seabed: Seabed) -> Knowledge:
    """What the vehicle knew at the end of ``log``: what was in view of its start and every
    cell its legs observed."""
    return observed_by([log], seabed)


def observed_by(
    logs: Sequence[MissionLog], seabed: Seabed, starts: Sequence[Cell] | None = None
) -> Knowledge:
    """What the vehicles of ``logs`` observed together: the no-fly cells (known from the
    launch), what was in view of their launch cells ``starts`` and every cell their legs
    observed.  Without ``starts``, each log's first
    leg's start (cell (0, 0), the single vehicle's launch, for a log without legs)."""
    if starts is None:
        starts = [log.legs[0].start if log.legs else (0, 0) for log in logs]
    cells: list[Cell] = list(seabed.no_fly_cells)
    for log, start in zip(logs, starts, strict=True):
        cells.extend(Swath.of(seabed, log.sonar_range_m).view(start))
        cells.extend(c for leg in log.legs for c in leg.observed)
    return Knowledge.unknown(seabed.n, seabed.side_m).observe(cells, seabed)


def counted(n: int, thing: str) -> str:
    """``n`` things, the word plural unless ``n`` is 1: ``1 replan``, ``7 corridor attempts``."""
    return f"{n} {thing}{'s' * (n != 1)}"


def _rounds(log: MissionLog) -> str:
    """How many rounds, and what the path search's were: ``7 planned``, or
    ``7 (6 barrier checks, 1 path attempt)``."""
    if not log.method.startswith("paths"):
        return f"{len(log.rounds)} planned"
    paths = sum(r.status is RoundStatus.PATH for r in log.rounds)
    checks = sum(r.status is RoundStatus.BARRIER for r in log.rounds)
    return (
        f"{len(log.rounds)} ({counted(checks, 'barrier check')}, {counted(paths, 'path attempt')})"
    )


def mission_summary(
    log: MissionLog, oracle: MissionLog | None = None, certified: Certificate | None = None
) -> str:
    """A readable account of a mission: outcome, distance (after a decision, its ratio to the
    oracle, said to be without phase 1 when it flew none, and, given ``certified``, to the
    certified lower bound), rounds, replans, planning
    time."""
    km = log.distance_m / 1000
    lines = [f"outcome     {log.outcome.value.replace('_', ' ')} ({log.method})"]
    ratio = ""
    decided = log.outcome in (Outcome.CORRIDOR, Outcome.NO_PASSAGE)
    if oracle is not None and oracle.distance_m > 0 and decided:
        times_oracle = log.distance_m / oracle.distance_m
        ratio = f", {times_oracle:.2f} × the oracle's {oracle.distance_m / 1000:.1f} km"
        if Phase.SURVEY.value not in oracle.distance_by_phase():
            ratio += " without phase 1"
    if certified is not None and decided:
        bound = certified.bound_distance_m
        ratio += f", {log.distance_m / bound:.2f} × the certified bound's {bound / 1000:.1f} km"
    lines.append(f"distance    {km:.2f} km{ratio}")
    if log.corridor:
        lines.append(
            f"corridor    {len(log.corridor_cells)} cells, {log.corridor_length_m / 1000:.2f} km, "
            f"from {log.corridor[0]} to {log.corridor[-1]}"
        )
    if log.known_corridor:
        lines.append(
            f"shortest    {log.known_corridor_length_m / 1000:.2f} km through cells known flat, "
            f"from {log.known_corridor[0]} to {log.known_corridor[-1]} "
            f"({len(log.known_corridor)} turning points)"
        )
    times = sorted(r.planning_time_s for r in log.rounds)
    if times:
        median = statistics.median(times)
        lines.append(
            f"rounds      {_rounds(log)}, {counted(len(log.replans), 'replan')}, "
            f"{counted(log.phase3_attempts, 'corridor attempt')}; "
            f"planning {log.planning_time_s:.1f} s "
            f"(median {median:.2f} s, max {times[-1]:.2f} s per round)"
        )
    lines.append(
        f"observed    {log.observed_fraction:.1%} of the area, sonar {log.sonar_range_m:g} m "
        f"each side; wall time {_seconds(log.wall_time_s)}"
    )
    if log.risk is not None:
        lines += risk_lines(log.risk, log.outcome)
    lines.append("")
    lines.append(
        table(
            ["phase", "km"], [[p, round(d / 1000, 2)] for p, d in log.distance_by_phase().items()]
        )
    )
    return "\n".join(lines)


def risk_lines(report: RiskReport, outcome: Outcome) -> list[str]:
    """The general world's account of a mission, for people: the risk accepted (or the safest
    corridor's), the passes, the contacts, and what the truth says."""
    s = report.sensing
    if outcome is Outcome.NO_PASSAGE:
        risk = (
            f"risk        no corridor: every chain crosses a cell that no pass left under the cap "
            f"can clear to {report.clear_level:.2g}"
        )
    elif report.risk is not None:
        risk = f"risk        {report.risk:.4f} of an undetected mine on the corridor"
        risk += f" (r* {s.max_risk:g})"
    elif report.safest_risk is not None:
        risk = (
            f"risk        none accepted; the safest corridor known has {report.safest_risk:.4f} "
            f"(r* {s.max_risk:g}; the best passes left could bring it to "
            f"{report.best_case_risk:.4f})"
        )
    else:
        risk = (
            f"risk        none accepted; every corridor meets a reported mine (r* {s.max_risk:g})"
        )
    return [
        risk,
        f"passes      {len(report.looks)} looks, at most {s.pass_cap} a cell; cells cleared at "
        f"a mine chance of {report.clear_level:.2g}",
        f"mines       {report.contacts} contacts reported, {report.mines_detected} of them true "
        f"mines; {report.missed_mines} true mines on the accepted corridor (the truth)",
    ]


def _planned(log: FleetLog) -> int:
    """How many rounds the fleet planned: its rounds, and a lead's alone
    (:mod:`~recon_opt.fleet.lead`) besides."""
    if not log.lead_alone:
        return len({r.round for r in log.rounds})
    others = {r.round for v in log.vehicles[1:] for r in v.rounds}
    return len(log.vehicles[0].rounds) + len(others)


def fleet_summary(log: FleetLog, oracle: MissionLog | None = None) -> str:
    """A readable account of a fleet mission: outcome, makespan, each vehicle, each rendezvous."""
    first = log.vehicles[0]
    names = ", ".join(a.name for a in log.assets)
    names += "; the first flying alone" if log.lead_alone else ""
    lines = [
        f"outcome     {log.outcome.value.replace('_', ' ')} ({log.method}, "
        f"{len(log.assets)} vehicles: {names})"
    ]
    ratio = ""
    if oracle is not None and oracle.distance_m > 0 and log.outcome in _DECIDED:
        ratio = (
            f", {log.distance_m / oracle.distance_m:.2f} × the oracle's "
            f"{oracle.distance_m / 1000:.1f} km"
        )
    until = (
        "to the decision" if log.outcome in _DECIDED else f"until it ended ({log.outcome.value})"
    )
    lines.append(
        f"makespan    {log.makespan_s / 60:.1f} min {until}; "
        f"distance {log.distance_m / 1000:.2f} km over the fleet{ratio}"
    )
    if first.corridor:
        lines.append(
            f"corridor    {len(first.corridor_cells)} cells, "
            f"{first.corridor_length_m / 1000:.2f} km, "
            f"from {first.corridor[0]} to {first.corridor[-1]}"
        )
    if log.risk is not None:
        lines += risk_lines(log.risk, log.outcome)
    lost = sum(not s.exchanged for s in log.surfacings)
    lines.append(
        f"rounds      {_planned(log)} planned, "
        f"{counted(log.replans, 'replan')}; planning "
        f"{log.planning_time_s:.1f} s; {len(log.surfacings)} rendezvous ({lost} exchanges lost)"
    )
    if log.messages:
        fates = log.message_fates
        lines.append(
            "messages    acoustic: "
            + ", ".join(f"{fates[fate]} {fate}" for fate in MESSAGE_FATES)
            + " (counted at each receiver)"
        )
    lines.append(
        f"observed    {log.observed_fraction:.1%} of the area; "
        f"wall time {_seconds(log.wall_time_s)}"
    )
    rows = [
        [
            a.name,
            f"{a.speed_mps:g}",
            f"{a.sonar_range_m:g}",
            round(v.distance_m / 1000, 2),
            len(v.legs),
            len(v.replans),
            f"{idle / 60:.1f}",
        ]
        for a, v, idle in zip(log.assets, log.vehicles, log.idle_s, strict=True)
    ]
    head = ["vehicle", "m/s", "sonar m", "km", "legs", "replans", "idle min"]
    lines += ["", table(head, rows)]
    if log.surfacings:
        meets = [
            [f"{s.time_s / 60:.1f}", _where(s), "yes" if s.exchanged else "lost"]
            for s in log.surfacings
        ]
        lines += ["", table(["rendezvous (min)", "place", "exchanged"], meets)]
    return "\n".join(lines)


_DECIDED = (Outcome.CORRIDOR, Outcome.NO_PASSAGE)


def _seconds(t: float) -> str:
    """A measured duration, in milliseconds below a hundredth of a second (a baseline's few
    milliseconds are not "0.00 s").

    Examples
    --------
    >>> _seconds(2.345), _seconds(0.0042)
    ('2.35 s', '4.2 ms')
    """
    return f"{t:.2f} s" if t >= 0.01 else f"{t * 1000:.1f} ms"


def _where(s: Surfacing) -> str:
    """Where a rendezvous was: its place, or each vehicle's where they surfaced in place."""
    if not s.places:
        return str(list(s.place))
    return "in place: " + " ".join(str(list(c)) for c in s.places)
