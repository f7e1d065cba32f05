"""Polygons read from GeoJSON (RFC 7946: WGS 84, longitude first) with shapely, each checked:
a FeatureCollection of polygon features, every polygon valid (shapely says why one is not).
Classified seabed products and exclusion zones are read with it."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from recon_opt.formats.documents import read_text
from recon_opt.formats.extras import require
from recon_opt.models import ReconInputError

__all__ = ["check_polygon", "read_features", "read_geometries", "read_polygons"]

_UNREADABLE = (AttributeError, KeyError, TypeError, ValueError)
"""What shapely raises, besides its own errors, on a geometry it cannot read."""


def read_polygons(path: Path, what: str) -> list[tuple[Any, dict[str, Any]]]:
    """Each feature's polygon (a shapely Polygon or MultiPolygon, in longitude and latitude)
    and properties; errors are one line (without the file's name, which the caller adds).

    Parameters
    ----------
    path
        The GeoJSON FeatureCollection.
    what
        What the file is, for the message if it cannot be read (``"seabed product"``).
    """
    require("seabed products")
    out = read_geometries(path, what)
    for k, (geometry, _) in enumerate(out):
        if geometry.geom_type not in ("Polygon", "MultiPolygon"):
            raise ReconInputError(f"feature {k} is a {geometry.geom_type}, not a polygon")
        check_polygon(geometry, k)
    return out


def read_geometries(path: Path, what: str) -> list[tuple[Any, dict[str, Any]]]:
    """Each feature's geometry (shapely, in longitude and latitude) and properties, as
    :func:`read_polygons` reads them but of any type (shapely must be installed: the caller
    asks for its feature)."""
    import shapely

    out = []
    for k, feature in enumerate(read_features(path, what)):
        where = f"feature {k}"
        if not isinstance(feature, dict):
            raise ReconInputError(f"{where} is not a GeoJSON feature")
        try:
            geometry = shapely.geometry.shape(feature.get("geometry"))
        except (*_UNREADABLE, shapely.errors.ShapelyError) as exc:
            raise ReconInputError(f"{where} has no geometry shapely can read ({exc})") from None
        out.append((geometry, feature.get("properties") or {}))
    return out


def check_polygon(geometry: Any, k: int) -> None:
    """Refuse feature ``k``'s polygon if it is not valid, saying why (shapely)."""
    from shapely.validation import explain_validity

    if not geometry.is_valid:
        raise ReconInputError(f"feature {k} is not a valid polygon: {explain_validity(geometry)}")


def read_features(path: Path, what: str) -> list[Any]:
    """The features of a GeoJSON FeatureCollection in WGS 84 (a legacy ``crs`` member must
    say so)."""
    try:
        doc = json.loads(read_text(path, what))
    except json.JSONDecodeError as exc:
        raise ReconInputError(f"is not valid JSON: {exc.msg} at line {exc.lineno}") from None
    if not isinstance(doc, dict) or doc.get("type") != "FeatureCollection":
        raise ReconInputError("must be a GeoJSON FeatureCollection")
    if not isinstance(doc.get("features"), list):
        raise ReconInputError("must hold a list of features")
    crs = doc.get("crs")
    if crs is not None:
        name = str((crs.get("properties") or {}).get("name", "")) if isinstance(crs, dict) else ""
        if not any(tag in name.upper() for tag in ("CRS84", "EPSG::4326", "EPSG:4326")):
            raise ReconInputError(f"is in the CRS {name or crs!r}: GeoJSON must be WGS 84")
    features: list[Any] = doc["features"]
    return features
