"""Classified seabed products made in the tests: a GeoTIFF and GeoJSON polygons laid where a
grid lies, with known classes."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import rasterio
from rasterio.transform import from_origin

from recon_opt.formats.globe import Globe


def write_raster(
    path: Path, classes: np.ndarray, side_m: float, globe: Globe, pixel_m: float, **extra: object
) -> None:
    """A north-up GeoTIFF in the globe's CRS over the grid (and a margin), each pixel the code
    (class + 1) of the cell its centre lies in, found by turning the pixel back into the grid."""
    n = classes.shape[0]
    east0, north0 = globe.projected(0.0, 0.0)
    reach = side_m * math.sqrt(2) + 2 * pixel_m
    west, north = east0 - reach, north0 + reach
    count = int(2 * reach / pixel_m)
    cols, rows = np.meshgrid(np.arange(count), np.arange(count))
    east = west + (cols + 0.5) * pixel_m
    northing = north - (rows + 0.5) * pixel_m
    x, y = globe.grid_point(east, northing)
    c = np.clip(np.floor(x / (side_m / n)).astype(int), 0, n - 1)
    r = np.clip(n - 1 - np.floor(y / (side_m / n)).astype(int), 0, n - 1)
    data = (classes[r, c] + 1).astype(np.uint8)
    profile = {
        "driver": "GTiff",
        "height": count,
        "width": count,
        "count": 1,
        "dtype": "uint8",
        "crs": globe.crs.to_wkt(),
        "transform": from_origin(west, north, pixel_m, pixel_m),
        **extra,
    }
    with rasterio.open(path, "w", **profile) as ds:
        ds.write(data, 1)


def cell_polygons(classes: np.ndarray, side_m: float, globe: Globe, codes: list[str]) -> dict:
    n, size = classes.shape[0], side_m / classes.shape[0]
    features = []
    for r in range(n):
        for c in range(n):
            x0, y0 = c * size, (n - r - 1) * size
            ring = [(x0, y0), (x0 + size, y0), (x0 + size, y0 + size), (x0, y0 + size), (x0, y0)]
            coords = [list(globe.lonlat(x, y)) for x, y in ring]
            features.append(
                {
                    "type": "Feature",
                    "geometry": {"type": "Polygon", "coordinates": [coords]},
                    "properties": {"seabed": codes[classes[r, c]]},
                }
            )
    return {"type": "FeatureCollection", "features": features}
