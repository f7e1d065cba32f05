"""The mission as one offline map page (SPEC §10.3): a self-contained HTML file, every asset
inside, that draws the area, the grid coloured by what was known, the legs by phase and vehicle,
each vehicle's plan, the waypoints and the corridor, with a slider over the mission's frames.

The page is drawn by its own small script in SVG (the template ``map_page.html`` beside this
module), not by a web-map library: such libraries fetch their code and their base-map tiles over
the network, and a page that must open on a ship's laptop offline would have to carry a copy of
one. The map is in longitude and latitude (WGS 84) scaled by the cosine of the area's latitude,
which over a few kilometres is true to shape; the features are those of the mission's GeoJSON
(:func:`~recon_opt.report.mission_files.mission_features`).

Frames are the mission's clock: the end of each round for one vehicle, even steps to the
decision and each rendezvous for a fleet (as :func:`~recon_opt.report.fleet_figures.fleet_frames`
draws them). At each frame a cell is unknown, flat or complex as the vehicles had observed it by
then; in the general world (SPEC §9) the frames tell seen from unseen cells, and the last frame
the mission's verdicts (cleared, blocked, undecided).
"""

from __future__ import annotations

import dataclasses
import itertools
import json
from importlib import resources
from typing import Any

import numpy as np

from recon_opt import __version__
from recon_opt.formats.globe import Globe
from recon_opt.mission.summaries import observed_by
from recon_opt.models import MissionLog, Seabed
from recon_opt.models.classes import MinedSeabed
from recon_opt.models.fleet import DEFAULT_SPEED_MPS, FleetLog
from recon_opt.models.grid import Knowledge
from recon_opt.report.figures import PHASE_COLOURS
from recon_opt.report.fleet_figures import FRAME_STEPS, VEHICLE_COLOURS, fleet_at
from recon_opt.report.mission_files import mission_features

__all__ = ["CELL_STATES", "map_page", "page_data"]

CELL_STATES = {
    "u": "unknown",
    "f": "flat (cleared)",
    "c": "complex (blocked)",
    "s": "seen, undecided",
    "x": "no-fly (exclusion zone)",
}
"""The letters a frame's cells are written in, one per cell, row-major from cell (0, 0)."""

_DIGITS = 7
"""Decimal places of a grid node's longitude and latitude: about a centimetre."""


def page_data(
    log: MissionLog | FleetLog, truth: Seabed | MinedSeabed, globe: Globe
) -> dict[str, Any]:
    """What the page draws: the title, the grid's nodes, the mission's features and its frames.

    Parameters
    ----------
    log
        The mission flown, by one vehicle or a fleet.
    truth
        The seabed it flew over (a general world's :class:`MinedSeabed`): what the vehicles
        observed of it is what the frames colour.
    globe
        Where the grid lies.

    Returns
    -------
    dict
        ``title``; ``n``; ``side_m``; ``nodes``, the ``(n + 1)²`` cell corners'
        ``[lon, lat]`` as cells are numbered (node ``(a, b)`` at ``a · (n + 1) + b``, ``a``
        from the north edge, ``b`` from the west: cell ``(r, c)`` has nodes ``(r, c)`` to
        ``(r + 1, c + 1)``); ``features``, the mission's GeoJSON features; ``frames``, each
        with ``t_s``, a ``label`` and ``cells`` (one letter of :data:`CELL_STATES` per cell);
        ``colours``; ``states``.
    """
    first = log.vehicles[0] if isinstance(log, FleetLog) else log
    n, side = first.n, first.side_m
    step = side / n
    nodes = [
        [round(v, _DIGITS) for v in globe.lonlat(b * step, (n - a) * step)]
        for a, b in itertools.product(range(n + 1), repeat=2)
    ]
    km = log.distance_m / 1000
    title = f"{log.method}: {log.outcome.value.replace('_', ' ')} after {km:.1f} km"
    return {
        "title": title,
        "version": __version__,
        "n": n,
        "side_m": side,
        "nodes": nodes,
        "features": mission_features(log, globe, _seabed(truth).no_fly_cells),
        "frames": _frames(log, truth),
        "colours": {"phase": PHASE_COLOURS, "vehicle": list(VEHICLE_COLOURS)},
        "states": CELL_STATES,
    }


def map_page(log: MissionLog | FleetLog, truth: Seabed | MinedSeabed, globe: Globe) -> str:
    """The mission as one self-contained HTML page (no network needed, nothing fetched)."""
    template = resources.files("recon_opt.report").joinpath("map_page.html").read_text("utf-8")
    data = json.dumps(page_data(log, truth, globe), separators=(",", ":"))
    # inside a <script> element only "</" could end it early
    return template.replace("/*MISSION_DATA*/null", data.replace("</", "<\\/"))


def _seabed(truth: Seabed | MinedSeabed) -> Seabed:
    return truth.seabed if isinstance(truth, MinedSeabed) else truth


def _frames(log: MissionLog | FleetLog, truth: Seabed | MinedSeabed) -> list[dict[str, Any]]:
    """The page's frames on the mission's clock, each with the cells known by then."""
    seabed = _seabed(truth)
    logs = list(log.vehicles) if isinstance(log, FleetLog) else [log]
    launches = [v.legs[0].start if v.legs else (0, 0) for v in logs]
    ends = _frame_times(log)
    frames = []
    for k, (t, label) in enumerate(ends):
        then = fleet_at(log, t).vehicles if isinstance(log, FleetLog) else [_single_at(log, t)]
        known = observed_by(then, seabed, launches)
        last = k == len(ends) - 1
        letters = _letters(known, log, last, seabed.no_fly)
        frames.append({"t_s": round(t, 3), "label": label, "cells": letters})
    return frames


def _frame_times(log: MissionLog | FleetLog) -> list[tuple[float, str]]:
    """The frames' times and labels: one vehicle's round ends, a fleet's steps and rendezvous."""
    if isinstance(log, FleetLog):
        end = log.makespan_s
        times = sorted(
            {*(end * k / FRAME_STEPS for k in range(1, FRAME_STEPS + 1))}
            | {s.time_s for s in log.surfacings}
        )
        held = {s.time_s for s in log.surfacings}
        return [(t, f"{t / 60:.0f} min" + (", rendezvous" if t in held else "")) for t in times]
    out: dict[int, float] = {}
    clock = 0.0
    for leg in log.legs:
        clock += leg.length_m / DEFAULT_SPEED_MPS
        out[leg.round] = clock
    return [(t, f"round {r}: {t / 60:.0f} min") for r, t in out.items()] or [(0.0, "start")]


def _single_at(log: MissionLog, t: float) -> MissionLog:
    """The mission as it was at time ``t``: the legs finished by then (one vehicle cruises
    without waiting, as :func:`~recon_opt.report.mission_files.tracks` times it)."""
    ends = np.cumsum([leg.length_m / DEFAULT_SPEED_MPS for leg in log.legs])
    upto = int(np.searchsorted(ends, t + 1e-6, side="right"))
    return dataclasses.replace(log, legs=log.legs[:upto])


def _letters(known: Knowledge, log: MissionLog | FleetLog, last: bool, no_fly: Any) -> str:
    """One letter per cell: what was known of it (no-fly cells as such); the general world's
    verdicts at the end."""
    risk = log.risk
    seen = ~known.unknown_mask
    grid = np.full(known.state.shape, "u")
    if risk is None:
        grid[known.known_flat] = "f"
        grid[known.known_complex] = "c"
    elif not last:
        grid[seen] = "s"
    else:
        verdict = risk.knowledge
        grid[seen] = "s"
        grid[verdict.known_flat] = "f"
        grid[verdict.known_complex] = "c"
    grid[no_fly] = "x"
    return "".join(grid.ravel().tolist())
