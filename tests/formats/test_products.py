"""Seabed maps from classified products: rasters and polygons made here with known classes, laid
where a grid lies, read back into that grid; the resampling rules; bad products and codes files
as a table, each a one-line error."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
import rasterio

from recon_opt.formats.globe import Globe
from recon_opt.formats.products import ProductCodes, read_codes, read_product
from recon_opt.models import ReconInputError
from recon_opt.models.classes import SeabedClass
from recon_opt.models.placement import Placement
from tests.products import cell_polygons, write_raster

CODES = """rule = "{rule}"
[classes]
1 = "flat"
2 = "rippled"
3 = "mixed"
4 = "complex"
"""


def _classes(n: int, seed: int) -> np.ndarray:
    return np.random.default_rng(seed).integers(0, 4, size=(n, n)).astype(np.int8)


@pytest.mark.parametrize(
    "placement",
    [Placement(), Placement(heading_deg=30.0), Placement(lat=-33.86, lon=151.21, heading_deg=77)],
    ids=["default", "heading 30", "Sydney, heading 77"],
)
@pytest.mark.parametrize("rule", ["majority", "hazard"])
def test_a_raster_reads_back_into_the_grid_it_came_from(
    tmp_path: Path, placement: Placement, rule: str
) -> None:
    globe = Globe.of(placement)
    classes = _classes(10, 3)
    write_raster(tmp_path / "seabed.tif", classes, 1000.0, globe, pixel_m=10.0)
    (tmp_path / "codes.toml").write_text(CODES.format(rule=rule))
    codes = read_codes(tmp_path / "codes.toml")
    got = read_product(tmp_path / "seabed.tif", codes, 10, 1000.0, globe)
    assert np.array_equal(got, classes)


def test_classified_polygons_read_back_with_named_codes(tmp_path: Path) -> None:
    """Polygons, one per cell, each with a code by name in the property the codes file names."""
    globe = Globe.of(Placement(heading_deg=12.0))
    classes = _classes(8, 5)
    names = ["sand", "ripples", "gravel", "rock"]
    doc = cell_polygons(classes, 800.0, globe, names)
    (tmp_path / "seabed.geojson").write_text(json.dumps(doc))
    codes = ProductCodes(dict(zip(names, SeabedClass, strict=True)), "majority", "seabed")
    got = read_product(tmp_path / "seabed.geojson", codes, 8, 800.0, globe)
    assert np.array_equal(got, classes)


def test_the_rules_on_a_cell_half_flat_half_complex(tmp_path: Path) -> None:
    """A raster whose west half of every cell is flat and east half complex: the majority rule
    gives the tie to complex, and so does the hazard rule; a quarter complex is flat by
    majority, complex by hazard."""
    globe = Globe.of(Placement())
    n, side = 4, 400.0
    fine = np.zeros((n * 4, n * 4), dtype=np.int8)
    fine[:, 3::4] = 3  # one column of four in each cell is complex
    # the raster at a quarter of a cell, its codes the fine grid's classes + 1
    write_raster(tmp_path / "quarter.tif", fine, side, globe, pixel_m=5.0)
    majority = ProductCodes({"1": SeabedClass.FLAT, "4": SeabedClass.COMPLEX}, "majority")
    hazard = ProductCodes({"1": SeabedClass.FLAT, "4": SeabedClass.COMPLEX}, "hazard")
    path = tmp_path / "quarter.tif"
    assert (read_product(path, majority, n, side, globe) == 0).all()
    assert (read_product(path, hazard, n, side, globe) == 3).all()
    fine[:, 2::4] = 3
    write_raster(tmp_path / "half.tif", fine, side, globe, pixel_m=5.0)
    assert (read_product(tmp_path / "half.tif", majority, n, side, globe) == 3).all()


def _bad_raster(tmp_path: Path, case: str) -> Path:
    globe = Globe.of(Placement())
    path = tmp_path / "bad.tif"
    classes = _classes(5, 1)
    if case == "no crs":
        profile = {"driver": "GTiff", "height": 4, "width": 4, "count": 1, "dtype": "uint8"}
        with rasterio.open(path, "w", **profile) as ds:
            ds.write(np.ones((4, 4), dtype=np.uint8), 1)
    elif case == "elsewhere":
        write_raster(path, classes, 500.0, Globe.of(Placement(lat=51.0)), pixel_m=10.0)
    elif case == "no-data":
        write_raster(path, classes, 500.0, globe, pixel_m=10.0, nodata=2)
    elif case == "unknown code":
        write_raster(path, classes, 500.0, globe, pixel_m=10.0)
    else:
        path.write_text("not a raster")
    return path


@pytest.mark.parametrize(
    ("case", "codes", "message"),
    [
        ("no crs", CODES, "has no CRS"),
        ("elsewhere", CODES, "does not cover the area"),
        ("no-data", CODES, "does not cover the area"),
        ("unknown code", '[classes]\n1 = "flat"\n4 = "complex"\n', "code '2' at cell"),
        ("text", CODES, "is not a raster rasterio can read"),
    ],
)
def test_bad_rasters(tmp_path: Path, case: str, codes: str, message: str) -> None:
    path = _bad_raster(tmp_path, case)
    (tmp_path / "codes.toml").write_text(codes.format(rule="majority"))
    with pytest.raises(ReconInputError, match=message) as info:
        read_product(path, read_codes(tmp_path / "codes.toml"), 5, 500.0, Globe.of(Placement()))
    assert "\n" not in str(info.value)
    assert str(path) in str(info.value)


BOW_TIE = [[0, 0], [1, 1], [1, 0], [0, 1], [0, 0]]


@pytest.mark.parametrize(
    ("doc", "message"),
    [
        ({"type": "Feature"}, "must be a GeoJSON FeatureCollection"),
        ({"type": "FeatureCollection"}, "must hold a list of features"),
        (
            {
                "type": "FeatureCollection",
                "features": [{"geometry": {"type": "Polygon", "coordinates": [BOW_TIE]}}],
            },
            "feature 0 is not a valid polygon: Self-intersection",
        ),
        (
            {"type": "FeatureCollection", "features": [{"geometry": {"type": "Point"}}]},
            "feature 0 has no geometry shapely can read",
        ),
        (
            {
                "type": "FeatureCollection",
                "crs": {"type": "name", "properties": {"name": "EPSG:32630"}},
                "features": [],
            },
            "GeoJSON must be WGS 84",
        ),
        (
            {
                "type": "FeatureCollection",
                "features": [
                    {
                        "geometry": {
                            "type": "Polygon",
                            "coordinates": [BOW_TIE[:2] + [[1, 0]] * 2],
                        },
                        "properties": {},
                    }
                ],
            },
            "feature 0 has no property 'class'",
        ),
        (
            {
                "type": "FeatureCollection",
                "features": [
                    {
                        "geometry": {
                            "type": "Polygon",
                            "coordinates": [[[0, 0], [1, 0], [0, 1], [0, 0]]],
                        },
                        "properties": {"class": 9},
                    }
                ],
            },
            "code '9' of feature 0 is not in the codes",
        ),
        (
            {
                "type": "FeatureCollection",
                "features": [
                    {
                        "geometry": {
                            "type": "Polygon",
                            "coordinates": [[[0, 0], [1, 0], [0, 1], [0, 0]]],
                        },
                        "properties": {"class": 1},
                    }
                ],
            },
            "does not cover the area: 400 of its samples lie outside every polygon",
        ),
    ],
    ids=[
        "a feature",
        "no features",
        "self-intersecting",
        "no polygon",
        "projected",
        "no code",
        "unknown code",
        "elsewhere",
    ],
)
def test_bad_polygon_products(tmp_path: Path, doc: dict, message: str) -> None:
    path = tmp_path / "bad.geojson"
    path.write_text(json.dumps(doc))
    codes = ProductCodes({"1": SeabedClass.FLAT, "4": SeabedClass.COMPLEX})
    with pytest.raises(ReconInputError, match=message) as info:
        read_product(path, codes, 5, 500.0, Globe.of(Placement()))
    assert "\n" not in str(info.value)


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("rule = [", "is not valid TOML"),
        ('rule = "majority"\n', "must hold a \\[classes\\] table"),
        ('[classes]\n1 = "sand"\n', "code '1' names 'sand', not one of flat, rippled"),
        ('rule = "mean"\n[classes]\n1 = "flat"\n', "rule must be one of majority, hazard"),
        ('property = ""\n[classes]\n1 = "flat"\n', "property must name a feature property"),
        ("[classes]\n", "classes must name at least one code"),
        ('colour = 1\n[classes]\n1 = "flat"\n', "unknown key 'colour'"),
    ],
)
def test_bad_codes_files(tmp_path: Path, text: str, message: str) -> None:
    path = tmp_path / "codes.toml"
    path.write_text(text)
    with pytest.raises(ReconInputError, match=message):
        read_codes(path)


def test_a_missing_product_or_codes_file(tmp_path: Path) -> None:
    with pytest.raises(ReconInputError, match=r"codes file .* does not exist"):
        read_codes(tmp_path / "none.toml")
    codes = ProductCodes({"1": SeabedClass.FLAT})
    with pytest.raises(ReconInputError, match=r"seabed product .* does not exist"):
        read_product(tmp_path / "none.tif", codes, 5, 500.0, Globe.of(Placement()))
