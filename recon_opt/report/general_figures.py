"""The figure of a general-world mission (SPEC §9): the four classes and the mines in truth,
what the vehicle believes of each cell's class, and the chance of a mine it is left with.
Matplotlib (the ``plot`` extra) is imported when a figure is drawn."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from recon_opt.formats.extras import require
from recon_opt.models import MissionLog
from recon_opt.models.classes import MinedSeabed, SeabedClass
from recon_opt.models.evidence import Evidence
from recon_opt.models.fleet import FleetLog
from recon_opt.report.figures import CONFIRMED, cell_xy, draw_grid, draw_trajectory
from recon_opt.report.fleet_figures import draw_fleet
from recon_opt.world.posterior import Posterior, posterior

if TYPE_CHECKING:
    from matplotlib.axes import Axes

__all__ = ["CLASS_COLOURS", "general_figure", "mission_posterior"]

CLASS_COLOURS = ["#efe2bf", "#cdb77a", "#9c8a6a", "#5b4d41"]
"""Flat, rippled, mixed, complex: light to dark, as the seabed grades."""


def mission_posterior(log: MissionLog | FleetLog) -> tuple[Evidence, Posterior]:
    """The evidence and the posterior at the end of a general mission (a fleet's: what the
    deciding vehicle knew), from its looks."""
    report = log.risk
    if report is None:
        raise ValueError("the mission has no risk account: it flew the two-class world")
    evidence = Evidence.none(report.knowledge.n).with_looks(report.looks)
    s = report.sensing
    return evidence, posterior(evidence, s.sensor, s.mine_density)


def _corridor(ax: Axes, log: MissionLog, label: str) -> None:
    if log.corridor:
        x, y = cell_xy(log.corridor, log.n, log.side_m)
        ax.plot(x, y, color=CONFIRMED, linewidth=5, alpha=0.6, label=label, zorder=4)


def _mines(ax: Axes, truth: MinedSeabed, evidence: Evidence) -> None:
    mines = truth.mines
    found = mines & evidence.detected
    kinds: list[tuple[np.ndarray, dict[str, Any], str]] = [
        (found, {"marker": "P", "c": "#d62728", "edgecolors": "white"}, "mine, detected"),
        (
            mines & ~found,
            {"marker": "o", "c": "none", "edgecolors": "#d62728"},
            "mine, not detected",
        ),
        (evidence.detected & ~mines, {"marker": "+", "c": "#1f5fbf"}, "false alarm"),
    ]
    for mask, style, label in kinds:
        cells = [tuple(c) for c in np.argwhere(mask)]
        if cells:
            x, y = cell_xy(cells, truth.n, truth.side_m)
            ax.scatter(x, y, s=70, linewidths=1.6, zorder=7, label=label, **style)


def general_figure(log: MissionLog | FleetLog, truth: MinedSeabed) -> Any:
    """Three panels: the truth (classes, mines detected and missed, legs by phase, or a fleet's
    by vehicle with its rendezvous, the accepted corridor), the likeliest class per cell shaded
    by how sure the vehicle is (a fleet's deciding vehicle), and the chance of a mine per cell
    (log scale) with the contacts and the corridor's risk.

    Returns
    -------
    matplotlib.figure.Figure
    """
    require("figures")
    import matplotlib.pyplot as plt
    from matplotlib.colors import LogNorm

    report = log.risk
    evidence, post = mission_posterior(log)
    first = log.vehicles[0] if isinstance(log, FleetLog) else log
    n, side = first.n, first.side_m
    fig, (left, mid, right) = plt.subplots(1, 3, figsize=(20, 7.8), layout="constrained")
    draw_grid(left, np.asarray(truth.classes), CLASS_COLOURS, side, "Truth: classes, mines, legs")
    for cls in SeabedClass:
        left.fill([], [], color=CLASS_COLOURS[cls], edgecolor="#999999", label=cls.name.lower())
    if isinstance(log, FleetLog):
        draw_fleet(log, left)
    else:
        draw_trajectory(log, left)
    _corridor(left, first, "accepted corridor")
    _mines(left, truth, evidence)
    left.legend(loc="upper left", bbox_to_anchor=(0, -0.09), ncol=4, frameon=False, fontsize=8)

    likeliest = post.classes.argmax(axis=2)
    draw_grid(mid, likeliest, CLASS_COLOURS, side, "Believed class (faded: unsure)")
    white = np.ones((n, n, 4))
    white[..., 3] = np.clip((1 - post.certainty) / 0.75, 0, 1) * 0.85
    mid.imshow(white, extent=(0, side, 0, side), origin="upper", interpolation="nearest", zorder=2)
    seen = [tuple(c) for c in np.argwhere(evidence.seen)]
    if seen:
        x, y = cell_xy(seen, n, side)
        mid.scatter(x, y, s=3, c="black", alpha=0.5, zorder=3, label="looked at")
        mid.legend(loc="upper left", bbox_to_anchor=(0, -0.09), frameon=False, fontsize=8)

    floor = max(float(report.clear_level) / 10, 1e-6) if report else 1e-6
    image = right.imshow(
        np.clip(post.mine, floor, 1.0),
        norm=LogNorm(vmin=floor, vmax=1.0),
        cmap="magma_r",
        extent=(0, side, 0, side),
        origin="upper",
        interpolation="nearest",
    )
    right.set_title("Chance of a mine (what the vehicle knows)")
    right.set_aspect("equal")
    fig.colorbar(image, ax=right, shrink=0.75, label="chance of a mine")
    risk = "" if report is None or report.risk is None else f", risk {report.risk:.3f}"
    _corridor(right, first, f"accepted corridor{risk}")
    contacts = [tuple(c) for c in np.argwhere(evidence.detected)]
    if contacts:
        x, y = cell_xy(contacts, n, side)
        right.scatter(x, y, marker="x", s=46, c="#1f5fbf", zorder=7, label="contact reported")
    right.legend(loc="upper left", bbox_to_anchor=(0, -0.09), ncol=2, frameon=False, fontsize=8)
    r_star = "" if report is None else f" (r* {report.sensing.max_risk:g})"
    who, span = "", ""
    if isinstance(log, FleetLog):
        who, span = f"{len(log.assets)} vehicles, ", f"{log.makespan_s / 60:.0f} min, "
    fig.suptitle(
        f"{who}{log.method}: {log.outcome.value.replace('_', ' ')} after {span}"
        f"{log.distance_m / 1000:.1f} km, {len(log.rounds)} rounds{risk}{r_star}"
    )
    return fig
