"""Exclusion zones (SPEC §10.2): GeoJSON polygons no vehicle may enter, laid on the grid as its
no-fly cells.

A cell is no-fly when its square and a zone share area (shapely, in the grid's frame, where
pyproj and the area's :class:`~recon_opt.formats.globe.Globe` carry the zones): a leg that keeps
out of every no-fly cell's closed square (:class:`~recon_opt.models.waters.Waters`) keeps out of
every zone. A no-fly cell is complex, so no corridor passes it. Free cells the zones cut off from
the launch cell (:func:`~recon_opt.models.grid.launch_cell`) are out of reach: they are made
no-fly too, and said so (:class:`ZonesLaid`). A zone that shares no area with the grid is refused.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from recon_opt.formats.geojson import read_polygons
from recon_opt.formats.globe import Globe, transformed
from recon_opt.models import ReconInputError, Seabed
from recon_opt.models.classes import MinedSeabed, SeabedClass
from recon_opt.models.grid import cut_off

__all__ = ["ZonesLaid", "lay_zones", "read_zones", "zone_cells", "zones_line"]

_SHARED = 1e-9
"""The share of a cell's area below which a zone only touches it (a shared edge or corner)."""


@dataclass(frozen=True)
class ZonesLaid:
    """A seabed with its exclusion zones laid: the zones' own cells and those they cut off."""

    seabed: Seabed
    """The two-class seabed (the general truth's, for a general world)."""
    truth: MinedSeabed | None
    zone_cells: int
    """Cells a zone shares area with."""
    cut_off: int
    """Free cells the zones cut off from the launch cell, made no-fly as well."""

    def record(self, path: str | Path) -> dict[str, Any]:
        """What was laid, for the mission log: the zones' file, their cells, those cut off."""
        return {"file": str(path), "cells": self.zone_cells, "cut_off": self.cut_off}


def zones_line(record: dict[str, Any]) -> str:
    """One line for people from :meth:`ZonesLaid.record`: how many cells are no-fly, and why."""
    line = f"exclusion zones: {record['cells']} cells no-fly"
    if record["cut_off"]:
        line += (
            f"; the zones cut the area in two: {record['cut_off']} cells out of reach of the "
            "launch are not flown"
        )
    return line


def read_zones(path: str | Path) -> list[Any]:
    """The zones of a GeoJSON FeatureCollection of polygons in WGS 84 (shapely geometries)."""
    p = Path(path)
    try:
        return [geometry for geometry, _ in read_polygons(p, "zones file")]
    except ReconInputError as exc:
        raise ReconInputError(f"zones file {str(p)!r}: {exc}") from None


def zone_cells(
    zones: list[Any],
    n: int,
    side_m: float,
    globe: Globe,
    outside: NDArray[np.bool_] | None = None,
) -> NDArray[np.bool_]:
    """Which cells of the ``n × n`` grid of side ``side_m`` laid by ``globe`` share area with a
    zone (longitude and latitude polygons); a zone that shares none of the area's cells (those
    not ``outside`` it; default every cell) is refused."""
    import shapely

    to_crs = globe.transformer_to("EPSG:4326")
    size = side_m / n
    rows, cols = np.indices((n, n))
    boxes = shapely.box(cols * size, (n - rows - 1) * size, (cols + 1) * size, (n - rows) * size)
    boxes = boxes.ravel()
    tree = shapely.STRtree(boxes)
    out = np.zeros(n * n, dtype=bool)
    for k, zone in enumerate(zones):
        local = transformed(zone, lambda lon, lat: globe.grid_point(*_inverse(to_crs, lon, lat)))
        hit = tree.query(local, predicate="intersects")
        shared = shapely.area(shapely.intersection(boxes[hit], local)) > _SHARED * size**2
        if outside is not None:
            shared &= ~outside.ravel()[hit]
        if not shared.any():
            raise ReconInputError(f"zone {k} lies outside the area: it shares no cell with it")
        out[hit[shared]] = True
    return out.reshape(n, n)


def _inverse(to_wgs84: Any, lon: Any, lat: Any) -> tuple[Any, Any]:
    east, north = to_wgs84.transform(lon, lat, direction="INVERSE")
    return east, north


def lay_zones(
    seabed: Seabed | MinedSeabed,
    no_fly: NDArray[np.bool_],
    outside: NDArray[np.bool_] | None = None,
) -> ZonesLaid:
    """``seabed`` with the cells of ``no_fly`` and those ``outside`` the area (and any the
    seabed already had) no-fly, and the free cells they cut off from the launch cell with them:
    complex, and in a general world's truth free of mines.  The zones' count is of the cells of
    ``no_fly`` in the area.

    Raises
    ------
    ReconInputError
        If the zones cover every cell of column 0, where a vehicle is launched.
    """
    assert seabed.no_fly is not None
    area = np.ones_like(seabed.no_fly) if outside is None else ~np.asarray(outside, dtype=bool)
    zones = np.asarray(no_fly, dtype=bool) | seabed.no_fly
    cut = cut_off(zones | ~area)
    mask = zones | ~area | cut
    counts = int((zones & area).sum()), int(cut.sum())
    if isinstance(seabed, MinedSeabed):
        classes = np.where(mask, int(SeabedClass.COMPLEX), seabed.classes).astype(np.int8)
        truth = MinedSeabed(classes, seabed.mines & ~mask, seabed.side_m, mask)
        return ZonesLaid(truth.seabed, truth, *counts)
    return ZonesLaid(Seabed(seabed.flat & ~mask, seabed.side_m, mask), None, *counts)
