"""Operating areas: the approach to Portsmouth Harbour laid under the grid, checked by
independent geometry (shapely on the cell centres' longitude and latitude, which pyproj gives),
and bad area files and options as one-line errors."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
import shapely.geometry as shapely_geometry

from recon_opt.formats.area import Area, lay_area, read_area
from recon_opt.formats.globe import Globe
from recon_opt.models import ReconInputError

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
APPROACH = EXAMPLES / "portsmouth-approach.geojson"
EDGES = ("harbour mouth", "open sea")


def test_the_grid_spans_the_area_from_the_mouth_to_the_sea() -> None:
    area = read_area(APPROACH)
    laid = lay_area(area, 20, 50.0, EDGES)
    globe = Globe.of(laid.placement)
    n, cell = 20, laid.side_m / 20
    for r in range(n):
        for c in range(n):
            lon, lat = globe.lonlat((c + 0.5) * cell, (n - r - 0.5) * cell)
            assert laid.outside[r, c] == (
                not area.polygon.contains(shapely_geometry.Point(lon, lat))
            )
    to_crs = globe.transformer_to("EPSG:4326")
    for name, (low, high) in zip(
        EDGES, ((0, cell), (laid.side_m - cell, laid.side_m)), strict=True
    ):
        for lon, lat in area.edges[name].coords:
            x, _ = globe.grid_point(*to_crs.transform(lon, lat, direction="INVERSE"))
            assert low - 1e-6 <= x <= high + 1e-6
    assert 1950 < laid.side_m < 2000  # the mouth to the sea, about 2 km
    assert not laid.outside[:, 0].all()
    assert not laid.outside[:, -1].all()


def test_without_edges_an_area_runs_west_to_east_or_along_a_heading() -> None:
    area = read_area(APPROACH)
    with pytest.raises(ReconInputError, match="no wider than it is long"):
        lay_area(area, 20, 50.0)
    turned = lay_area(area, 21, 50.0, heading_deg=90.0)
    assert turned.placement.heading_deg == 90.0
    with pytest.raises(ReconInputError, match="--heading cannot be given with --edges"):
        lay_area(area, 20, 50.0, EDGES, heading_deg=90.0)


RING = [(-1.11, 50.78), (-1.09, 50.78), (-1.09, 50.79), (-1.11, 50.79), (-1.11, 50.78)]


def _doc(*features: dict) -> dict:
    return {"type": "FeatureCollection", "features": list(features)}


def _feature(kind: str, coordinates: object, **props: object) -> dict:
    return {
        "type": "Feature",
        "properties": props,
        "geometry": {"type": kind, "coordinates": coordinates},
    }


SQUARE = _feature("Polygon", [RING])


@pytest.mark.parametrize(
    ("doc", "message"),
    [
        (
            _doc(
                _feature(
                    "Polygon",
                    [
                        [
                            (-1.11, 50.78),
                            (-1.09, 50.79),
                            (-1.09, 50.78),
                            (-1.11, 50.79),
                            (-1.11, 50.78),
                        ]
                    ],
                )
            ),
            "not a valid polygon: Self-intersection",
        ),
        (
            _doc(
                _feature(
                    "Polygon", [[(-1.11, 95.0), (-1.09, 50.78), (-1.09, 50.79), (-1.11, 95.0)]]
                )
            ),
            "outside longitude \\[-180, 180\\] or latitude \\[-90, 90\\]",
        ),
        (_doc(SQUARE, SQUARE), "must hold one polygon \\(the area\\), got 2"),
        (_doc(), "must hold one polygon \\(the area\\), got 0"),
        (_doc(_feature("Point", (-1.1, 50.78))), "feature 0 is a Point: an area is a Polygon"),
        (
            _doc(SQUARE, _feature("LineString", RING[:2])),
            "feature 1: an edge needs a name of its own",
        ),
        ({"type": "Feature"}, "must be a GeoJSON FeatureCollection"),
        (_doc({"type": "Feature", "properties": {}}), "feature 0 has no geometry shapely can read"),
    ],
    ids=[
        "self-intersecting",
        "latitude",
        "two polygons",
        "no polygon",
        "a point",
        "unnamed edge",
        "not a collection",
        "no geometry",
    ],
)
def test_bad_area_files(tmp_path: Path, doc: dict, message: str) -> None:
    path = tmp_path / "area.geojson"
    path.write_text(json.dumps(doc))
    with pytest.raises(ReconInputError, match=f"area file '.*area.geojson': .*{message}"):
        read_area(path)


def _square(*edges: tuple[str, list[tuple[float, float]]]) -> Area:
    return Area(
        shapely_geometry.Polygon(RING),
        {name: shapely_geometry.LineString(line) for name, line in edges},
    )


@pytest.mark.parametrize(
    ("area", "n", "edges", "message"),
    [
        (
            _square(),
            10,
            None,
            "too large for the grid: 10 cells over 1,4.. m are 14. m wide, more than the "
            "sonar's 100 m swath \\(give --n 15 or more\\)",
        ),
        (
            _square(("w", RING[3::-3]), ("e", RING[1:3])),
            20,
            ("w", "x"),
            "no edge named 'x' \\(its edges: 'w', 'e'\\)",
        ),
        (_square(("w", RING[3::-3])), 20, ("w", "w"), "names 'w' twice"),
        (
            _square(("w", RING[3::-3]), ("s", RING[:2])),
            20,
            ("w", "s"),
            "the edge 'w' is not an end of the area",
        ),
        (
            _square(("w", [(-1.10, 50.781), (-1.10, 50.789)]), ("e", RING[1:3])),
            20,
            ("w", "e"),
            "the edge 'w' does not run along the area's boundary",
        ),
    ],
    ids=["too large", "unknown edge", "one edge twice", "not an end", "off the boundary"],
)
def test_bad_areas(area: Area, n: int, edges: tuple[str, str] | None, message: str) -> None:
    with pytest.raises(ReconInputError, match=message):
        lay_area(area, n, 50.0, edges)


def test_an_area_pointed_at_an_end_has_no_cell_there() -> None:
    """A triangle whose west tip lies between two rows of cell centres: no centre of column 0
    is inside it."""
    triangle = Area(
        shapely_geometry.Polygon([(-1.11, 50.7852), (-1.09, 50.78), (-1.09, 50.79)]), {}
    )
    with pytest.raises(ReconInputError, match="no cell of the area's first column"):
        lay_area(triangle, 20, 50.0)
