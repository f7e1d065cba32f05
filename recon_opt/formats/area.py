"""Operating areas (SPEC §10.1): a polygon in WGS 84 laid under the grid, its corridor between
two of its edges.

An area file is a GeoJSON FeatureCollection holding one polygon (the area) and, if the corridor
is to join two named edges, LineString features along its boundary, each with a ``name``. The
grid is laid in a metric projection (the UTM zone of the area's centroid, or a CRS named) and
turned so that the corridor runs along its rows: with named edges, from the start edge's
midpoint towards the end edge's; without, west to east (or along a heading given). The grid
spans the area from end to end along its rows, so the area's first and last columns are its two
ends and a corridor joins them, as on every grid; the area must fit the grid across (it may be
no wider than it is long) and its cells must not be wider than the sonar's swath. A cell is in
the area when its centre is (shapely); the others are no-fly.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from recon_opt.formats.extras import require
from recon_opt.formats.geojson import check_polygon, read_geometries
from recon_opt.formats.globe import transformed
from recon_opt.models import ReconInputError
from recon_opt.models.placement import Placement

__all__ = ["Area", "AreaLaid", "area_line", "lay_area", "read_area"]

_ON_BOUNDARY_M = 1.0
"""How far (metres) a named edge's vertices may lie from the area's boundary."""


@dataclass(frozen=True)
class Area:
    """An operating area: its polygon and its named edges (shapely, longitude and latitude)."""

    polygon: Any
    edges: dict[str, Any]


@dataclass(frozen=True)
class AreaLaid:
    """An area laid under an ``n × n`` grid: where the grid lies, its side, the cells outside."""

    placement: Placement
    side_m: float
    outside: NDArray[np.bool_]
    """Cells whose centre is outside the area: not flown, no part of a corridor."""
    polygon: Any
    """The area in longitude and latitude."""

    def record(self, path: str | Path, edges: tuple[str, str] | None) -> dict[str, Any]:
        """What was laid, for the mission log: the file, the edges, the grid's side and heading,
        the cells in the area."""
        return {
            "file": str(path),
            "edges": list(edges) if edges else ["west", "east"],
            "side_m": self.side_m,
            "heading_deg": self.placement.heading_deg,
            "cells": int((~self.outside).sum()),
        }


def area_line(record: dict[str, Any]) -> str:
    """One line for people from :meth:`AreaLaid.record`."""
    start, end = record["edges"]
    return (
        f"area: {record['cells']} cells of the grid, {record['side_m']:,.0f} m from "
        f"{start} to {end} (heading {record['heading_deg']:.1f}°)"
    )


def read_area(path: str | Path) -> Area:
    """The area of a GeoJSON file: one polygon in WGS 84 and its named LineString edges."""
    p = Path(path)
    try:
        return _area(p)
    except ReconInputError as exc:
        raise ReconInputError(f"area file {str(p)!r}: {exc}") from None


def _area(path: Path) -> Area:
    require("operating areas")
    polygons, edges = [], {}
    for k, (geometry, properties) in enumerate(read_geometries(path, "area file")):
        _check_degrees(geometry, k)
        if geometry.geom_type == "Polygon":
            check_polygon(geometry, k)
            polygons.append(geometry)
        elif geometry.geom_type == "LineString":
            name = properties.get("name")
            if not isinstance(name, str) or not name.strip() or name in edges:
                raise ReconInputError(f"feature {k}: an edge needs a name of its own")
            edges[name] = geometry
        else:
            raise ReconInputError(f"feature {k} is a {geometry.geom_type}: an area is a Polygon")
    if len(polygons) != 1:
        raise ReconInputError(f"must hold one polygon (the area), got {len(polygons)}")
    return Area(polygons[0], edges)


def _check_degrees(geometry: Any, k: int) -> None:
    import shapely

    lon, lat = shapely.get_coordinates(geometry).T
    if not (np.all(np.abs(lon) <= 180) and np.all(np.abs(lat) <= 90)):
        raise ReconInputError(
            f"feature {k} has a point outside longitude [-180, 180] or latitude [-90, 90]"
        )


def lay_area(
    area: Area,
    n: int,
    sonar_range_m: float,
    edges: tuple[str, str] | None = None,
    heading_deg: float | None = None,
    crs: str | None = None,
) -> AreaLaid:
    """Lay ``area`` under an ``n × n`` grid (see the module's docstring), refusing an area too
    large for the grid (cells wider than the sonar's swath of ``2 · sonar_range_m``), wider
    than it is long, or whose named edges are not its two ends.

    Parameters
    ----------
    area
        The area and its named edges.
    n
        Cells along each side of the grid.
    sonar_range_m
        The sonar's range each side of the track, metres.
    edges
        The names of the start and end edges; default None: west to east.
    heading_deg
        The grid columns' bearing when no edges are named; default 0.
    crs
        A projected CRS; default the UTM zone of the area's centroid.
    """
    import shapely
    from pyproj import Transformer

    if edges is not None and heading_deg is not None:
        raise ReconInputError("--heading cannot be given with --edges: the edges set it")
    centre = area.polygon.centroid
    crs = crs or f"EPSG:{Placement(lat=centre.y, lon=centre.x).utm_epsg}"
    to_crs = Transformer.from_crs("EPSG:4326", crs, always_xy=True).transform
    lines = _named(area, edges)
    projected = [transformed(g, to_crs) for g in (area.polygon, *lines)]
    heading = _heading(projected[1:]) if lines else heading_deg or 0.0
    frame = [shapely.affinity.rotate(g, heading, origin=(0, 0)) for g in projected]
    x0, y0, x1, y1 = frame[0].bounds
    side = x1 - x0
    if y1 - y0 > side:
        raise ReconInputError(
            f"the area is {(y1 - y0) / 1000:.2f} km across but {side / 1000:.2f} km from end to "
            "end: the grid spans it along its rows, so it may be no wider than it is long"
        )
    cell = side / n
    if cell > 2 * sonar_range_m:
        need = math.ceil(side / (2 * sonar_range_m))
        raise ReconInputError(
            f"the area is too large for the grid: {n} cells over {side:,.0f} m are {cell:.0f} m "
            f"wide, more than the sonar's {2 * sonar_range_m:g} m swath (give --n {need} or more)"
        )
    corner = (x0, y0 - (side - (y1 - y0)) / 2)  # the area centred across the grid
    local = [shapely.affinity.translate(g, -corner[0], -corner[1]) for g in frame]
    outside = _outside(local[0], n, cell)
    if edges is not None:
        _check_ends(local[0], local[1:], edges, side, cell)
    for col, end in ((0, "first"), (n - 1, "last")):
        if outside[:, col].all():
            raise ReconInputError(
                f"no cell of the area's {end} column has its centre in the area: its end there "
                f"is narrower than a {cell:.0f} m cell"
            )
    east, north = _unturn(corner, heading)
    lon, lat = Transformer.from_crs(crs, "EPSG:4326", always_xy=True).transform(east, north)
    return AreaLaid(Placement(lat, lon, heading % 360, crs), side, outside, area.polygon)


def _named(area: Area, edges: tuple[str, str] | None) -> list[Any]:
    if edges is None:
        return []
    missing = [e for e in edges if e not in area.edges]
    if missing:
        known = ", ".join(repr(e) for e in area.edges) or "none"
        raise ReconInputError(f"the area has no edge named {missing[0]!r} (its edges: {known})")
    if edges[0] == edges[1]:
        raise ReconInputError(f"--edges names {edges[0]!r} twice: a corridor joins two edges")
    return [area.edges[e] for e in edges]


def _heading(lines: list[Any]) -> float:
    """The grid columns' bearing (degrees) that makes its rows run from the first line's
    midpoint towards the second's."""
    a, b = (line.interpolate(0.5, normalized=True) for line in lines)
    bearing = math.degrees(math.atan2(b.x - a.x, b.y - a.y))
    return (bearing - 90.0) % 360.0


def _unturn(point: tuple[float, float], heading: float) -> tuple[float, float]:
    """Easting and northing of a point of the turned frame: the frame turned back."""
    h = math.radians(heading)
    x, y = point
    return x * math.cos(h) + y * math.sin(h), -x * math.sin(h) + y * math.cos(h)


def _outside(polygon: Any, n: int, cell: float) -> NDArray[np.bool_]:
    """Cells whose centre the polygon (in the grid's frame) does not contain."""
    import shapely

    rows, cols = np.indices((n, n))
    inside = shapely.contains_xy(polygon, (cols + 0.5) * cell, (n - rows - 0.5) * cell)
    return np.asarray(~inside, dtype=bool)


def _check_ends(
    polygon: Any, lines: list[Any], names: tuple[str, str], side: float, cell: float
) -> None:
    """Refuse named edges off the area's boundary, or not at its two ends (within a cell)."""
    import shapely

    for line, name, (low, high) in zip(
        lines, names, ((0.0, cell), (side - cell, side)), strict=True
    ):
        vertices = shapely.get_coordinates(line)
        if shapely.distance(polygon.exterior, shapely.points(vertices)).max() > _ON_BOUNDARY_M:
            raise ReconInputError(f"the edge {name!r} does not run along the area's boundary")
        if vertices[:, 0].min() < low - 1e-6 or vertices[:, 0].max() > high + 1e-6:
            raise ReconInputError(
                f"the edge {name!r} is not an end of the area: the grid runs from the start "
                "edge to the end edge, and each must lie within a cell of its end"
            )
