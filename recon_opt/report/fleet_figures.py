"""The fleet figure and frames: each vehicle's legs in its own colour, its surfacing points,
the corridor."""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING, Any

from recon_opt.formats.extras import require
from recon_opt.mission.summaries import observed_by
from recon_opt.models import Seabed
from recon_opt.models.fleet import FleetLog
from recon_opt.report.figures import (
    CONFIRMED,
    barrier_cells,
    cell_xy,
    draw_barrier,
    draw_knowledge,
    draw_seabed,
    write_frames,
)

if TYPE_CHECKING:
    from matplotlib.axes import Axes

__all__ = ["draw_fleet", "fleet_at", "fleet_figure", "fleet_frames"]

FRAME_STEPS = 24
"""Frames of a fleet mission between its start and its decision, besides one per rendezvous."""

VEHICLE_COLOURS = ("#1f5fbf", "#d95f02", "#7570b3", "#e7298a", "#1b9e77", "#a6761d")
"""One colour per vehicle, in fleet order (repeating after six)."""


def draw_fleet(log: FleetLog, ax: Axes) -> Axes:
    """Every vehicle's legs in its colour (survey legs thinner), launch cells as circles and
    the rendezvous as stars (hollow where the exchange was lost)."""
    from matplotlib.collections import LineCollection

    first = log.vehicles[0]
    n, side = first.n, first.side_m
    for k, (asset, v) in enumerate(zip(log.assets, log.vehicles, strict=True)):
        colour = VEHICLE_COLOURS[k % len(VEHICLE_COLOURS)]
        for survey in (True, False):
            segs = [
                list(zip(*cell_xy([leg.start, leg.end], n, side), strict=True))
                for leg in v.legs
                if (leg.phase.value == "survey") == survey
            ]
            if segs:
                ax.add_collection(
                    LineCollection(
                        segs,
                        colors=colour,
                        linewidths=1.2 if survey else 2.2,
                        alpha=0.7 if survey else 1.0,
                        label=None if survey else f"{asset.name}",
                    )
                )
        if v.legs:
            x, y = cell_xy([v.legs[0].start], n, side)
            ax.scatter(x, y, marker="o", s=60, c=colour, edgecolors="black", zorder=8)
    for s in log.surfacings:
        x, y = cell_xy(list(dict.fromkeys(s.where)), n, side)
        face = "gold" if s.exchanged else "white"
        ax.scatter(x, y, marker="*", s=260, c=face, edgecolors="black", zorder=7)
    ax.scatter([], [], marker="*", s=160, c="gold", edgecolors="black", label="rendezvous")
    if any(not s.exchanged for s in log.surfacings):
        ax.scatter([], [], marker="*", s=160, c="white", edgecolors="black", label="exchange lost")
    return ax


def fleet_figure(log: FleetLog, seabed: Seabed) -> Any:
    """The fleet figure: the truth with every vehicle's legs, the rendezvous and the corridor
    (or the barrier); what the fleet observed; below, each vehicle's time
    (:func:`~recon_opt.report.timeline.draw_timeline`).

    Returns
    -------
    matplotlib.figure.Figure
    """
    require("figures")
    import matplotlib.pyplot as plt

    from recon_opt.report.timeline import draw_timeline

    first = log.vehicles[0]
    n, side = first.n, first.side_m
    fig, axes = plt.subplot_mosaic(
        [["left", "right"], ["time", "time"]],
        figsize=(13, 10.2),
        layout="constrained",
        height_ratios=[4.6, 0.6 + 0.3 * len(log.assets)],
    )
    left, right = axes["left"], axes["right"]
    draw_timeline(log, axes["time"])
    draw_seabed(seabed, left, title="Truth, each vehicle's legs and the rendezvous")
    draw_fleet(log, left)
    known = observed_by(log.vehicles, seabed)
    if first.corridor:
        x, y = cell_xy(first.corridor, n, side)
        left.plot(x, y, color=CONFIRMED, linewidth=5, alpha=0.55, label="confirmed corridor")
    if log.outcome.value == "no_passage":
        draw_barrier(barrier_cells(known), n, side, left)
    left.legend(loc="upper left", bbox_to_anchor=(0, -0.09), ncol=4, frameon=False)
    draw_knowledge(known, right, title=f"Observed by the fleet ({log.observed_fraction:.0%})")
    draw_fleet(log, right)
    fig.suptitle(
        f"{len(log.assets)} vehicles, {log.method}: {log.outcome.value.replace('_', ' ')} after "
        f"{log.makespan_s / 60:.0f} min, {log.distance_m / 1000:.1f} km in all, "
        f"{len(log.surfacings)} rendezvous"
    )
    return fig


def fleet_at(log: FleetLog, t: float) -> FleetLog:
    """The fleet as it was at time ``t``: each vehicle's legs finished by then, the
    rendezvous held by then."""
    vehicles = tuple(
        dataclasses.replace(
            v,
            legs=tuple(
                leg
                for leg, began in zip(v.legs, starts, strict=True)
                if began + leg.length_m / a.speed_mps <= t + 1e-6
            ),
        )
        for v, a, starts in zip(log.vehicles, log.assets, log.leg_starts, strict=True)
    )
    held = tuple(s for s in log.surfacings if s.time_s <= t + 1e-6)
    return dataclasses.replace(log, vehicles=vehicles, surfacings=held)


def fleet_frames(
    log: FleetLog,
    seabed: Seabed,
    directory: str | Path,
    should_stop: Callable[[], bool] = lambda: False,
    on_frame: Callable[[int, int], None] | None = None,
) -> list[Path] | None:
    """Frames of the fleet on its clock (``step_000.png`` …): at :data:`FRAME_STEPS` even steps
    to the decision and at each rendezvous, what the fleet had observed by then with each
    vehicle's legs finished by then and the rendezvous held; and ``mission.gif``, written as
    :func:`~recon_opt.report.figures.write_frames` does."""
    require("figures")
    end = log.makespan_s
    times = sorted(
        {
            *(end * k / FRAME_STEPS for k in range(1, FRAME_STEPS + 1)),
            *(s.time_s for s in log.surfacings),
        }
    )

    launches = [v.legs[0].start if v.legs else (0, 0) for v in log.vehicles]

    def draw(ax: Axes, k: int) -> None:
        then = fleet_at(log, times[k])
        known = observed_by(then.vehicles, seabed, launches)
        km = then.distance_m / 1000
        title = f"{times[k] / 60:.0f} min: {km:.1f} km flown, {len(then.surfacings)} rendezvous"
        draw_knowledge(known, ax, title=title)
        draw_fleet(then, ax)

    return write_frames(
        directory, len(times) if end > 0 else 0, draw, "step", should_stop, on_frame
    )
