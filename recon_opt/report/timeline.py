"""A mission on its clock: one row per vehicle, its legs as bars coloured by phase, the time it
waited between legs, and the fleet's rendezvous windows and exchanges. Matplotlib (the ``plot``
extra) is imported when it is drawn."""

from __future__ import annotations

import itertools
from typing import TYPE_CHECKING, Any

from recon_opt.models import MissionLog
from recon_opt.models.fleet import FleetLog
from recon_opt.report.figures import PHASE_COLOURS
from recon_opt.report.mission_files import Track, tracks

if TYPE_CHECKING:
    from matplotlib.axes import Axes

__all__ = ["WAIT_COLOUR", "draw_timeline", "waits"]

WAIT_COLOUR = "#bbbbbb"
"""The colour of a vehicle's waiting time."""

_MIN = 60.0
_STILL_S = 1e-6
"""A gap between two legs shorter than this is the clock's rounding, not a wait."""


def waits(log: MissionLog | FleetLog) -> dict[str, float]:
    """Seconds each vehicle spent waiting between its first leg and its last (for the next
    leg's start, a rendezvous window), by name."""
    return {t.vehicle: sum(start - done for done, start in _gaps(t)) for t in tracks(log)}


def _gaps(track: Track) -> list[tuple[float, float]]:
    """When the vehicle of ``track`` stood still between two legs: (one ended, the next began)."""
    ends = [(begin, end) for _, begin, end in track.legs]
    pairs = itertools.pairwise(ends)
    return [(done, start) for (_, done), (start, _) in pairs if start > done + _STILL_S]


def draw_timeline(log: MissionLog | FleetLog, ax: Axes) -> Axes:
    """Each vehicle's legs over time, coloured by phase, its waits grey, and a fleet's
    rendezvous (the window shaded, the exchange a gold star, hollow where it was lost) and its
    decision (dashed: a leg under way then is drawn whole)."""
    rows = tracks(log)
    for y, t in enumerate(rows):
        spans = [(begin / _MIN, (end - begin) / _MIN) for _, begin, end in t.legs]
        colours = [PHASE_COLOURS.get(leg.phase.value, "#333333") for leg, _, _ in t.legs]
        ax.broken_barh(spans, (y - 0.3, 0.6), facecolors=colours)
        idle = [(done / _MIN, (start - done) / _MIN) for done, start in _gaps(t)]
        ax.broken_barh(idle, (y - 0.12, 0.24), facecolors=WAIT_COLOUR)
    surfacings = log.surfacings if isinstance(log, FleetLog) else ()
    for s in surfacings:
        ax.axvspan(s.window[0] / _MIN, s.window[1] / _MIN, color="gold", alpha=0.18, linewidth=0)
        face = "gold" if s.exchanged else "white"
        ax.scatter(
            [s.time_s / _MIN] * len(rows),
            range(len(rows)),
            marker="*",
            s=110,
            c=face,
            edgecolors="black",
            zorder=5,
        )
    ends = [t.legs[-1][2] for t in rows if t.legs]
    decided = log.makespan_s if isinstance(log, FleetLog) else max(ends, default=0.0)
    ax.axvline(decided / _MIN, color="black", linestyle="--", linewidth=1.2)
    _legend(ax, {leg.phase.value for t in rows for leg, _, _ in t.legs}, bool(surfacings))
    ax.set_yticks(range(len(rows)), [t.vehicle for t in rows])
    ax.set_ylim(len(rows) - 0.5, -0.5)
    ax.set_xlabel("time (min)")
    ax.set_title("Each vehicle's time: legs by phase, waits, rendezvous")
    return ax


def _legend(ax: Axes, phases: set[str], rendezvous: bool) -> None:
    """The legend: the phases flown, waits and a fleet's rendezvous."""
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    handles: list[Any] = [
        Patch(color=colour, label=f"{phase} legs")
        for phase, colour in PHASE_COLOURS.items()
        if phase in phases
    ]
    handles.append(Patch(color=WAIT_COLOUR, label="waiting"))
    handles.append(Line2D([], [], color="black", linestyle="--", label="decision"))
    if rendezvous:
        handles.append(Patch(color="gold", alpha=0.3, label="rendezvous window"))
        exchange = Line2D(
            [],
            [],
            linestyle="",
            marker="*",
            markersize=11,
            markerfacecolor="gold",
            color="black",
            label="exchange",
        )
        handles.append(exchange)
    ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.01, 1.0), frameon=False)
