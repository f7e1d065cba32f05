"""A flown mission as files a mission planner's tools read (SPEC §10.3): GeoJSON, KML and CSV.

Every vehicle's legs with their phase, round and times, its waypoints in flight order, each
round's plan, the area and the confirmed corridor, in WGS 84 longitude and latitude through a
:class:`~recon_opt.formats.globe.Globe`. A single vehicle cruises at
:data:`~recon_opt.models.fleet.DEFAULT_SPEED_MPS` without waiting, so its times are its distance
over its speed (what the temporal LP gives a plan with no windows); a fleet's legs start when
its temporal LP scheduled them (:attr:`~recon_opt.models.fleet.FleetLog.leg_starts`).

The KML is written with :mod:`xml.etree.ElementTree`: it is four kinds of element (a document,
placemarks, lines and points, a polygon) for which a KML library would add a dependency and no
checking that the tests do not do.
"""

from __future__ import annotations

import csv
import io
import itertools
import json
import math
import xml.etree.ElementTree as ET
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from recon_opt.formats.globe import Globe
from recon_opt.models import Cell, Leg, MissionLog, RoundRecord, cell_centre, waypoint_id
from recon_opt.models.fleet import DEFAULT_SPEED_MPS, FleetLog

__all__ = [
    "CSV_COLUMNS",
    "Track",
    "mission_csv",
    "mission_features",
    "mission_geojson",
    "mission_kml",
    "tracks",
]

_DIGITS = 7
"""Decimal places of a longitude or latitude: about a centimetre."""


@dataclass(frozen=True)
class Track:
    """One vehicle's flight: its name, its speed, and its legs each with start and end times."""

    vehicle: str
    speed_mps: float
    legs: tuple[tuple[Leg, float, float], ...]


def tracks(log: MissionLog | FleetLog) -> tuple[Track, ...]:
    """Each vehicle's legs (of positive length) with their start and end times in seconds."""
    if isinstance(log, FleetLog):
        return tuple(
            Track(a.name, a.speed_mps, _timed(v.legs, a.speed_mps, starts))
            for a, v, starts in zip(log.assets, log.vehicles, log.leg_starts, strict=True)
        )
    return (Track("auv", DEFAULT_SPEED_MPS, _timed(log.legs, DEFAULT_SPEED_MPS, None)),)


def _timed(
    legs: Sequence[Leg], speed: float, starts: Sequence[float] | None
) -> tuple[tuple[Leg, float, float], ...]:
    out, clock = [], 0.0
    for k, leg in enumerate(legs):
        begin = starts[k] if starts is not None else clock
        clock = begin + leg.length_m / speed
        if leg.length_m > 0:
            out.append((leg, begin, clock))
    return tuple(out)


def _point(globe: Globe, log: MissionLog, cell: Cell) -> list[float]:
    lon, lat = globe.lonlat(*cell_centre(cell, log.n, log.side_m))
    return [round(lon, _DIGITS), round(lat, _DIGITS)]


def _first(log: MissionLog | FleetLog) -> MissionLog:
    """The single vehicle's log, or a fleet's first vehicle's (whose grid, corridor and
    outcome are the fleet's)."""
    return log.vehicles[0] if isinstance(log, FleetLog) else log


def _rounds(log: MissionLog | FleetLog) -> list[tuple[RoundRecord, ...]]:
    """Each vehicle's own rounds (a fleet's vehicle logs hold the plans each flew)."""
    return [v.rounds for v in log.vehicles] if isinstance(log, FleetLog) else [log.rounds]


def mission_features(
    log: MissionLog | FleetLog, globe: Globe, no_fly: Sequence[Cell] = ()
) -> list[dict[str, Any]]:
    """The area, its ``no_fly`` cells, every leg, every waypoint, each round's plan and the
    corridor, as GeoJSON features (dictionaries); each one's ``kind`` property says which."""
    first = _first(log)
    n, side = first.n, first.side_m
    if globe.outline is not None:
        area = [[round(v, _DIGITS) for v in p] for p in globe.outline.exterior.coords]
    else:
        ring = [(0.0, 0.0), (side, 0.0), (side, side), (0.0, side), (0.0, 0.0)]
        area = [[round(v, _DIGITS) for v in globe.lonlat(x, y)] for x, y in ring]
    out = [_feature("Polygon", [area], kind="area", n=n, side_m=side, crs=globe.crs.to_string())]
    out.extend(_no_fly_features(no_fly, n, side, globe))
    for t in tracks(log):
        if t.legs:
            start = t.legs[0][0].start
            out.append(_waypoint(first, globe, t, start, 0, t.legs[0][1], "start"))
        for k, (leg, begin, end) in enumerate(t.legs, start=1):
            line = [_point(globe, first, leg.start), _point(globe, first, leg.end)]
            props = {"vehicle": t.vehicle, "phase": leg.phase.value, "round": leg.round}
            times = {"start_s": round(begin, 3), "end_s": round(end, 3)}
            out.append(
                _feature("LineString", line, kind="leg", **props, **times, length_m=leg.length_m)
            )
            out.append(_waypoint(first, globe, t, leg.end, k, end, leg.phase.value))
    for t, rounds in zip(tracks(log), _rounds(log), strict=True):
        for seq, r in enumerate(rounds):
            if len(r.plan) >= 2:
                line = [_point(globe, first, c) for c in r.plan]
                where = {"vehicle": t.vehicle, "round": r.round, "seq": seq}
                out.append(_feature("LineString", line, kind="plan", **where))
    if first.corridor:
        size = side / n
        length = sum(math.dist(a, b) for a, b in itertools.pairwise(first.corridor)) * size
        line = [_point(globe, first, c) for c in first.corridor]
        cells = len(first.corridor_cells)
        out.append(_feature("LineString", line, kind="corridor", cells=cells, length_m=length))
    return out


def _no_fly_features(
    no_fly: Sequence[Cell], n: int, side: float, globe: Globe
) -> list[dict[str, Any]]:
    """One square polygon per no-fly cell, named as a waypoint of that cell would be."""
    size, out = side / n, []
    for row, col in no_fly:
        x0, y0 = col * size, (n - row - 1) * size
        square = [(x0, y0), (x0 + size, y0), (x0 + size, y0 + size), (x0, y0 + size), (x0, y0)]
        corners = [[round(v, _DIGITS) for v in globe.lonlat(x, y)] for x, y in square]
        out.append(_feature("Polygon", [corners], kind="no_fly", name=waypoint_id((row, col))))
    return out


def _waypoint(
    first: MissionLog,
    globe: Globe,
    t: Track,
    cell: Cell,
    seq: int,
    time_s: float,
    phase: str,
) -> dict[str, Any]:
    return _feature(
        "Point",
        _point(globe, first, cell),
        kind="waypoint",
        vehicle=t.vehicle,
        seq=seq,
        name=waypoint_id(cell),
        time_s=round(time_s, 3),
        speed_mps=t.speed_mps,
        phase=phase,
    )


def _feature(geometry_type: str, coordinates: Any, **properties: Any) -> dict[str, Any]:
    geometry = {"type": geometry_type, "coordinates": coordinates}
    return {"type": "Feature", "geometry": geometry, "properties": properties}


def mission_geojson(log: MissionLog | FleetLog, globe: Globe, no_fly: Sequence[Cell] = ()) -> str:
    """The mission as one GeoJSON FeatureCollection (RFC 7946: WGS 84, longitude first); each
    feature's ``kind`` is ``area``, ``no_fly`` (a cell of ``no_fly``), ``leg``, ``waypoint``,
    ``plan`` or ``corridor``."""
    doc = {"type": "FeatureCollection", "features": mission_features(log, globe, no_fly)}
    return json.dumps(doc, indent=1) + "\n"


def mission_kml(log: MissionLog | FleetLog, globe: Globe, no_fly: Sequence[Cell] = ()) -> str:
    """The mission as a KML document: one placemark per feature of :func:`mission_geojson`."""
    kml = ET.Element("kml", xmlns="http://www.opengis.net/kml/2.2")
    doc = ET.SubElement(kml, "Document")
    ET.SubElement(doc, "name").text = f"recon_opt mission ({log.method}, {log.outcome.value})"
    for f in mission_features(log, globe, no_fly):
        mark = ET.SubElement(doc, "Placemark")
        p = f["properties"]
        ET.SubElement(mark, "name").text = str(p.get("name") or p["kind"])
        data = ET.SubElement(mark, "ExtendedData")
        for key, value in p.items():
            ET.SubElement(ET.SubElement(data, "Data", name=key), "value").text = str(value)
        geometry, coords = f["geometry"]["type"], f["geometry"]["coordinates"]
        if geometry == "Polygon":
            outer = ET.SubElement(ET.SubElement(mark, "Polygon"), "outerBoundaryIs")
            ET.SubElement(ET.SubElement(outer, "LinearRing"), "coordinates").text = _kml(coords[0])
        elif geometry == "LineString":
            ET.SubElement(ET.SubElement(mark, "LineString"), "coordinates").text = _kml(coords)
        else:
            ET.SubElement(ET.SubElement(mark, "Point"), "coordinates").text = _kml([coords])
    ET.indent(kml)
    return '<?xml version="1.0" encoding="UTF-8"?>\n' + ET.tostring(kml, encoding="unicode") + "\n"


def _kml(points: Sequence[Sequence[float]]) -> str:
    return " ".join(f"{lon},{lat},0" for lon, lat in points)


CSV_COLUMNS = ("vehicle", "seq", "waypoint", "lat", "lon", "time_s", "speed_mps", "phase")
"""The waypoint list's columns: one row per waypoint each vehicle reaches, in flight order
(``seq`` 0 is its start; ``phase`` is that of the leg that reaches it)."""


def mission_csv(log: MissionLog | FleetLog, globe: Globe, no_fly: Sequence[Cell] = ()) -> str:
    """The waypoint list of every vehicle, in flight order, as CSV with :data:`CSV_COLUMNS`
    (``no_fly`` is taken for the same call as the other files' and lists no waypoint)."""
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(CSV_COLUMNS)
    for f in mission_features(log, globe):
        p = f["properties"]
        if p["kind"] == "waypoint":
            lon, lat = f["geometry"]["coordinates"]
            row = (p["vehicle"], p["seq"], p["name"], lat, lon, p["time_s"], p["speed_mps"])
            writer.writerow((*row, p["phase"]))
    return buffer.getvalue()
