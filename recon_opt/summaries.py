"""What a mission did, for people: the summary table and the knowledge at its end."""

from __future__ import annotations

import statistics

from recon_opt.models import Cell, Knowledge, MissionLog, Outcome, Seabed
from recon_opt.tables import table

__all__ = ["final_knowledge", "mission_summary"]


def final_knowledge(log: MissionLog, seabed: Seabed) -> Knowledge:
    """What the vehicle knew at the end of ``log``: the start and every cell its legs observed."""
    cells: list[Cell] = [log.legs[0].start] if log.legs else [(0, 0)]
    cells.extend(c for leg in log.legs for c in leg.observed)
    return Knowledge.unknown(seabed.n, seabed.side_m).observe(cells, seabed)


def mission_summary(log: MissionLog, oracle: MissionLog | None = None) -> str:
    """A readable account of a mission: outcome, distance, rounds, replans, planning time."""
    km = log.distance_m / 1000
    lines = [f"outcome     {log.outcome.value.replace('_', ' ')} ({log.method})"]
    ratio = ""
    decided = log.outcome in (Outcome.CORRIDOR, Outcome.NO_PASSAGE)
    if oracle is not None and oracle.distance_m > 0 and decided:
        times_oracle = log.distance_m / oracle.distance_m
        ratio = f", {times_oracle:.2f} × the oracle's {oracle.distance_m / 1000:.1f} km"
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
            f"rounds      {len(log.rounds)} planned, {len(log.replans)} replans, "
            f"{log.phase3_attempts} corridor attempts; planning {log.planning_time_s:.1f} s "
            f"(median {median:.2f} s, max {times[-1]:.2f} s per round)"
        )
    lines.append(
        f"observed    {log.observed_fraction:.1%} of the area; wall time {log.wall_time_s:.2f} s"
    )
    lines.append("")
    lines.append(
        table(
            ["phase", "km"], [[p, round(d / 1000, 2)] for p, d in log.distance_by_phase().items()]
        )
    )
    return "\n".join(lines)
