"""Seabed maps from real classified products (SPEC §10.3): a classified raster (GeoTIFF, read by
rasterio) or classified polygons (GeoJSON, tested by shapely), resampled to the mission's grid.

A small codes file (TOML) says which seabed class each of the product's codes stands for, and
how a cell is resampled::

    rule = "majority"     # or "hazard"
    property = "class"    # classified polygons: the feature property that holds the code
    [classes]
    1 = "flat"
    2 = "rippled"
    3 = "mixed"
    4 = "complex"

**Resampling.** Each cell is sampled at :data:`SAMPLES_PER_SIDE` × :data:`SAMPLES_PER_SIDE`
points, the centres of equal sub-squares of the cell in the grid's frame, carried to the
product's CRS through the area's :class:`~recon_opt.formats.globe.Globe`. A raster sample takes
the class of the pixel it falls in; a polygon sample the class of the polygon it lies in (on a
boundary, or where polygons overlap, the most hazardous of them). ``rule = "majority"`` gives a
cell the class most of its samples show (a tie to the more hazardous class), ``"hazard"`` the
most hazardous class any sample shows (for a planner who will not call a cell flat that has any
clutter in it). Hazard grows from flat to rippled, mixed and complex
(:class:`~recon_opt.models.classes.SeabedClass`).

A product whose codes are all flat or complex gives the two-class world's seabed; one that uses
rippled or mixed gives a general world's (SPEC §9), its mines drawn from the prior densities.
Errors are one line: a product with no CRS, one that does not cover the area (a sample outside
it or on its no-data), a code the codes file does not name, an invalid polygon.
"""

from __future__ import annotations

import math
import tomllib
import warnings
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from recon_opt.formats.documents import read_text
from recon_opt.formats.extras import require
from recon_opt.formats.geojson import read_polygons
from recon_opt.formats.globe import Globe
from recon_opt.models import ReconInputError
from recon_opt.models.classes import SeabedClass

__all__ = ["RULES", "SAMPLES_PER_SIDE", "ProductCodes", "read_codes", "read_product"]

SAMPLES_PER_SIDE = 4
"""Samples along each side of a cell: 16 a cell."""

RULES = ("majority", "hazard")
"""How a cell's samples make its class: the most frequent class, or the most hazardous."""

_CLASS_NAMES = {c.name.lower(): c for c in SeabedClass}


@dataclass(frozen=True)
class ProductCodes:
    """A product's codes and the seabed class each stands for, and the resampling rule.

    Parameters
    ----------
    classes
        Each code (as text: a raster's integer value, a polygon property's value) and its class.
    rule
        One of :data:`RULES`.
    property
        The feature property of classified polygons that holds the code.
    """

    classes: dict[str, SeabedClass]
    rule: str = "majority"
    property: str = "class"

    def __post_init__(self) -> None:
        if self.rule not in RULES:
            raise ReconInputError(f"rule must be one of {', '.join(RULES)}, got {self.rule!r}")
        if not self.classes:
            raise ReconInputError("classes must name at least one code")

    def class_of(self, code: str, where: str) -> SeabedClass:
        """The class of ``code``; an unknown code is an error naming ``where`` it was read."""
        try:
            return self.classes[code]
        except KeyError:
            known = ", ".join(sorted(self.classes))
            raise ReconInputError(f"code {code!r} {where} is not in the codes ({known})") from None


def read_codes(path: str | Path) -> ProductCodes:
    """Read a codes file (TOML: ``rule``, ``property``, a ``[classes]`` table)."""
    p = Path(path)
    where = f"codes file {str(p)!r}"
    try:
        doc = tomllib.loads(read_text(p, "codes file"))
    except tomllib.TOMLDecodeError as exc:
        raise ReconInputError(f"{where} is not valid TOML: {exc}") from None
    unknown = set(doc) - {"rule", "property", "classes"}
    if unknown:
        raise ReconInputError(f"{where}: unknown key {sorted(unknown)[0]!r}")
    table = doc.get("classes")
    if not isinstance(table, dict):
        raise ReconInputError(f'{where} must hold a [classes] table of code = "class"')
    classes = {}
    for code, name in table.items():
        if not isinstance(name, str) or name.lower() not in _CLASS_NAMES:
            names = ", ".join(_CLASS_NAMES)
            raise ReconInputError(f"{where}: code {code!r} names {name!r}, not one of {names}")
        classes[str(code)] = _CLASS_NAMES[name.lower()]
    rule, prop = doc.get("rule", "majority"), doc.get("property", "class")
    if not isinstance(prop, str) or not prop:
        raise ReconInputError(f"{where}: property must name a feature property, got {prop!r}")
    try:
        return ProductCodes(classes, rule, prop)
    except ReconInputError as exc:
        raise ReconInputError(f"{where}: {exc}") from None


def read_product(
    path: str | Path, codes: ProductCodes, n: int, side_m: float, globe: Globe
) -> NDArray[np.int8]:
    """The class of each cell of the ``n × n`` grid of side ``side_m`` laid by ``globe``, from a
    classified raster (GeoTIFF) or classified polygons (GeoJSON, ``.geojson`` or ``.json``).

    Returns
    -------
    numpy.ndarray
        ``(n, n)`` :class:`~recon_opt.models.classes.SeabedClass` values, row 0 the north.
    """
    p = Path(path)
    where = f"seabed product {str(p)!r}"
    if not p.is_file():
        raise ReconInputError(f"{where} does not exist")
    east, north = _sample_points(n, side_m, globe)
    try:
        if p.suffix.lower() in (".geojson", ".json"):
            samples = _polygon_samples(p, codes, east, north, globe)
        else:
            samples = _raster_samples(p, codes, east, north, globe)
    except ReconInputError as exc:
        raise ReconInputError(f"{where}: {exc}") from None
    return _resample(samples.reshape(n, n, SAMPLES_PER_SIDE**2), codes.rule)


def _sample_points(n: int, side_m: float, globe: Globe) -> tuple[NDArray[Any], NDArray[Any]]:
    """The samples' eastings and northings in the globe's CRS, ``(n · n · k²,)`` each, cell by
    cell in row-major order."""
    k, size = SAMPLES_PER_SIDE, side_m / n
    r, c, i, j = np.meshgrid(np.arange(n), np.arange(n), np.arange(k), np.arange(k), indexing="ij")
    x = (c + (i + 0.5) / k) * size
    y = (n - r - 1 + (j + 0.5) / k) * size
    return globe.projected(x.ravel(), y.ravel())  # type: ignore[arg-type,return-value]


def _raster_samples(
    path: Path, codes: ProductCodes, east: NDArray[Any], north: NDArray[Any], globe: Globe
) -> NDArray[np.int8]:
    require("seabed products")
    import rasterio
    from rasterio.errors import NotGeoreferencedWarning, RasterioIOError

    try:
        with warnings.catch_warnings():  # a raster with no CRS is refused below, in words
            warnings.simplefilter("ignore", NotGeoreferencedWarning)
            dataset = rasterio.open(path)
    except RasterioIOError as exc:
        raise ReconInputError(f"is not a raster rasterio can read ({exc})") from None
    with dataset:
        if dataset.crs is None:
            raise ReconInputError("has no CRS: georeference it (e.g. gdal_edit.py -a_srs)")
        band = dataset.read(1, masked=True)
        x, y = globe.transformer_to(dataset.crs.to_wkt()).transform(east, north)
        inverse = ~dataset.transform
    x, y = np.asarray(x), np.asarray(y)
    cols = np.floor(inverse.a * x + inverse.b * y + inverse.c).astype(int)
    rows = np.floor(inverse.d * x + inverse.e * y + inverse.f).astype(int)
    inside = (rows >= 0) & (rows < band.shape[0]) & (cols >= 0) & (cols < band.shape[1])
    values = band[np.clip(rows, 0, band.shape[0] - 1), np.clip(cols, 0, band.shape[1] - 1)]
    covered = inside & ~np.ma.getmaskarray(values)
    _check_covered(covered, "on its no-data or outside it")
    distinct, first, which = np.unique(
        np.ma.getdata(values), return_index=True, return_inverse=True
    )
    classes = np.empty(len(distinct), dtype=np.int8)
    for k, (value, index) in enumerate(zip(distinct.tolist(), first.tolist(), strict=True)):
        code = str(int(value)) if float(value).is_integer() else str(value)
        classes[k] = int(codes.class_of(code, _cell_of(index, len(east))))
    out: NDArray[np.int8] = classes[np.ravel(which)]
    return out


def _polygon_samples(
    path: Path, codes: ProductCodes, east: NDArray[Any], north: NDArray[Any], globe: Globe
) -> NDArray[np.int8]:
    import shapely

    geometries, classes = [], []
    for k, (geometry, properties) in enumerate(read_polygons(path, "seabed product")):
        if codes.property not in properties:
            raise ReconInputError(f"feature {k} has no property {codes.property!r}")
        code = properties[codes.property]
        codes_text = str(int(code)) if isinstance(code, float) and code.is_integer() else str(code)
        geometries.append(geometry)
        classes.append(int(codes.class_of(codes_text, f"of feature {k}")))
    lon, lat = globe.transformer_to("EPSG:4326").transform(east, north)
    points = shapely.points(np.asarray(lon), np.asarray(lat))
    hits = shapely.STRtree(geometries).query(points, predicate="intersects")
    out = np.full(len(points), -1, dtype=np.int8)
    np.maximum.at(out, hits[0], np.asarray(classes, dtype=np.int8)[hits[1]])
    _check_covered(out >= 0, "outside every polygon")
    return out


def _check_covered(covered: NDArray[np.bool_], how: str) -> None:
    if not covered.all():
        first = int(np.argmin(covered))
        raise ReconInputError(
            f"does not cover the area: {int((~covered).sum())} of its samples lie {how}, "
            f"the first {_cell_of(first, len(covered))}"
        )


def _cell_of(index: int, samples: int) -> str:
    """Where sample ``index`` of ``samples`` lies, for a message: its cell (row, column)."""
    n = math.isqrt(samples // SAMPLES_PER_SIDE**2)
    cell = index // SAMPLES_PER_SIDE**2
    return f"at cell ({cell // n}, {cell % n})"


def _resample(samples: NDArray[np.int8], rule: str) -> NDArray[np.int8]:
    """Each cell's class from its samples (last axis) by ``rule``."""
    if rule == "hazard":
        worst: NDArray[np.int8] = samples.max(axis=2).astype(np.int8)
        return worst
    counts = np.stack([(samples == c).sum(axis=2) for c in SeabedClass], axis=2)
    # the last of the largest counts: a tie goes to the more hazardous class
    last: NDArray[np.intp] = np.argmax(counts[:, :, ::-1], axis=2)
    return (len(SeabedClass) - 1 - last).astype(np.int8)
