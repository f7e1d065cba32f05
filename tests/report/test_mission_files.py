"""Mission files on the globe, re-read by independent code: shapely and pyproj for the GeoJSON,
an XML parser for the KML, the csv module for the waypoint list."""

from __future__ import annotations

import csv
import io
import json
import math
import xml.etree.ElementTree as ET
from pathlib import Path

import pyproj
import pytest
import shapely.geometry as shapely_geometry

from recon_opt.cli import main
from recon_opt.fleet.flight import FleetConfig, run_fleet_mission
from recon_opt.formats.globe import Globe
from recon_opt.mission.loop import MissionConfig, run_mission
from recon_opt.models import MissionLog, ReconInputError
from recon_opt.models.fleet import DEFAULT_SPEED_MPS, FleetLog
from recon_opt.models.placement import DEFAULT_ORIGIN, Placement
from recon_opt.report.mission_files import (
    CSV_COLUMNS,
    mission_csv,
    mission_geojson,
    mission_kml,
    tracks,
)
from recon_opt.world.seabed import random_seabed

KML = "{http://www.opengis.net/kml/2.2}"


@pytest.fixture(scope="module")
def mission() -> MissionLog:
    return run_mission(random_seabed(12, 0.55, 2.0, 1), MissionConfig(seed=1, time_limit=1.0))


@pytest.fixture(scope="module")
def fleet() -> FleetLog:
    return run_fleet_mission(
        random_seabed(12, 0.55, 2.0, 1), FleetConfig.identical(2), MissionConfig(time_limit=1.0)
    )


def _projected_lengths(doc: dict, crs: object) -> list[tuple[float, float]]:
    """Each leg's length recomputed in ``crs`` from its WGS 84 coordinates, and ours."""
    to_crs = pyproj.Transformer.from_crs("EPSG:4326", crs, always_xy=True)
    out = []
    for f in doc["features"]:
        if f["properties"]["kind"] == "leg":
            line = shapely_geometry.LineString(
                [to_crs.transform(*p) for p in f["geometry"]["coordinates"]]
            )
            out.append((line.length, f["properties"]["length_m"]))
    return out


@pytest.mark.parametrize(
    "placement",
    [
        Placement(),
        Placement(heading_deg=37.5),
        Placement(lat=-33.86, lon=151.21),
        Placement(lat=60.0, lon=5.0, crs="EPSG:3035"),
    ],
    ids=["default", "heading 37.5", "Sydney, UTM 56S", "Bergen, LAEA Europe"],
)
def test_geojson_geometries_are_valid_and_legs_keep_their_length(
    mission: MissionLog, placement: Placement
) -> None:
    """Every geometry is valid to shapely, every leg re-projected into the CRS is as long as
    the log says (within 0.1 %), and the area is the grid's square."""
    globe = Globe.of(placement)
    doc = json.loads(mission_geojson(mission, globe))
    for f in doc["features"]:
        assert shapely_geometry.shape(f["geometry"]).is_valid
    lengths = _projected_lengths(doc, globe.crs)
    assert len(lengths) == sum(1 for leg in mission.legs if leg.length_m > 0)
    for ours, theirs in lengths:
        assert ours == pytest.approx(theirs, rel=1e-3)
    to_crs = pyproj.Transformer.from_crs("EPSG:4326", globe.crs, always_xy=True)
    (area,) = [f for f in doc["features"] if f["properties"]["kind"] == "area"]
    ring = [to_crs.transform(*p) for p in area["geometry"]["coordinates"][0]]
    assert shapely_geometry.Polygon(ring).area == pytest.approx(mission.side_m**2, rel=1e-3)


def test_the_default_corner_and_a_heading_of_90() -> None:
    """Without a placement the south-west corner is the default origin; with heading 90 the
    grid's columns run east: the north-west corner lies east of the south-west one."""
    g = Globe.of(Placement())
    lon, lat = g.lonlat(0.0, 0.0)
    assert (lat, lon) == pytest.approx(DEFAULT_ORIGIN, abs=1e-7)
    east = Globe.of(Placement(heading_deg=90.0))
    e0, n0 = east.projected(0.0, 0.0)
    e1, n1 = east.projected(0.0, 2000.0)
    assert (e1 - e0, n1 - n0) == pytest.approx((2000.0, 0.0), abs=1e-6)


def test_kml_parses_with_one_placemark_per_feature(mission: MissionLog) -> None:
    globe = Globe.of(Placement())
    doc = json.loads(mission_geojson(mission, globe))
    root = ET.fromstring(mission_kml(mission, globe))
    marks = root.findall(f"{KML}Document/{KML}Placemark")
    assert len(marks) == len(doc["features"])
    for mark, f in zip(marks, doc["features"], strict=True):
        text = mark.find(f".//{KML}coordinates").text  # type: ignore[union-attr]
        points = [tuple(map(float, p.split(",")))[:2] for p in text.split()]  # type: ignore[union-attr]
        coords = f["geometry"]["coordinates"]
        want = {"Point": [coords], "LineString": coords, "Polygon": coords[0]}
        assert points == [tuple(p) for p in want[f["geometry"]["type"]]]


def test_csv_round_trips_with_times_at_the_speed(mission: MissionLog) -> None:
    """The waypoint list reads back with its columns; a single vehicle's times are its
    distance over its speed, and its last waypoint is the end of its last leg."""
    globe = Globe.of(Placement())
    rows = list(csv.DictReader(io.StringIO(mission_csv(mission, globe))))
    assert tuple(rows[0]) == CSV_COLUMNS
    flown = [leg for leg in mission.legs if leg.length_m > 0]
    assert len(rows) == len(flown) + 1
    assert float(rows[-1]["time_s"]) == pytest.approx(
        mission.distance_m / DEFAULT_SPEED_MPS, abs=1e-3
    )
    for row, leg in zip(rows[1:], flown, strict=True):
        assert row["waypoint"] == f"wp_r{leg.end[0]}_c{leg.end[1]}"
        assert row["phase"] == leg.phase.value
        assert -90 <= float(row["lat"]) <= 90
        assert -180 <= float(row["lon"]) <= 180


def test_a_fleets_legs_start_when_its_temporal_lp_says(fleet: FleetLog) -> None:
    """Each vehicle's track has its own legs, started at the fleet log's times."""
    for track, vehicle, starts in zip(tracks(fleet), fleet.vehicles, fleet.leg_starts, strict=True):
        timed = [(leg, s) for leg, s in zip(vehicle.legs, starts, strict=True) if leg.length_m > 0]
        assert [(leg, begin) for leg, begin, _ in track.legs] == timed
        for leg, begin, end in track.legs:
            assert end - begin == pytest.approx(leg.length_m / track.speed_mps)
    rows = list(csv.DictReader(io.StringIO(mission_csv(fleet, Globe.of(Placement())))))
    assert {r["vehicle"] for r in rows} == {a.name for a in fleet.assets}


@pytest.mark.parametrize(
    ("fields", "message"),
    [
        ({"lat": 91.0}, "latitude must lie in [-80, 84] degrees, got 91.0"),
        ({"lat": -85.0}, "latitude must lie in [-80, 84] degrees"),
        ({"lat": math.nan}, "latitude must lie in"),
        ({"lon": 200.0}, "longitude must lie in [-180, 180] degrees, got 200.0"),
        ({"lon": math.inf}, "longitude must lie in"),
        ({"heading_deg": 360.0}, "heading must be a bearing in [0, 360) degrees, got 360.0"),
        ({"heading_deg": -1.0}, "heading must be a bearing"),
        ({"crs": " "}, "crs must name a coordinate reference system"),
    ],
)
def test_bad_placements(fields: dict, message: str) -> None:
    with pytest.raises(ReconInputError) as err:
        Placement(**fields)
    assert message in str(err.value)


@pytest.mark.parametrize(
    ("crs", "message"),
    [
        ("EPSG:4326", "crs 'EPSG:4326' must be projected, in metres"),
        ("no such crs", "crs 'no such crs' is not a coordinate reference system"),
        ("EPSG:2227", "crs 'EPSG:2227' must be projected, in metres"),
        ("EPSG:3857", "crs 'EPSG:3857' distorts distances at the corner 50.62, -0.95 by 57.6%"),
        ("EPSG:3031", "crs 'EPSG:3031' is not meant for the corner 50.62, -0.95"),
        ("EPSG:27700@0,0", "crs 'EPSG:27700' is not meant for the corner 0.0, 0.0"),
    ],
)
def test_bad_crs(crs: str, message: str) -> None:
    """A CRS must be projected in metres, meant for the corner and true to scale there."""
    name, _, at = crs.partition("@")
    where = dict(zip(("lat", "lon"), map(float, at.split(",")), strict=True)) if at else {}
    with pytest.raises(ReconInputError) as err:
        Globe.of(Placement(crs=name, **where))
    assert message in str(err.value)


@pytest.mark.parametrize(
    ("extra", "message"),
    [
        (["--origin", "50.7"], "--origin must be LAT,LON in degrees, got '50.7'"),
        (["--origin", "a,b"], "--origin must be LAT,LON in degrees"),
        (["--origin", "95,0"], "latitude must lie in [-80, 84] degrees, got 95.0"),
        (["--heading", "400"], "heading must be a bearing in [0, 360) degrees"),
        (["--crs", "EPSG:4326"], "crs 'EPSG:4326' must be projected, in metres"),
        (["--geojson", "-"], "--geojson writes a file: '-' (standard output) is not one"),
        (["--kml", "{tmp}/same", "--frames", "{tmp}/same"], "--kml and --frames both name"),
    ],
)
def test_bad_globe_options(
    extra: list[str], message: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """Bad options are one-line errors before any flight, and no file is written."""
    out = tmp_path / "m.geojson"
    extra = [a.replace("{tmp}", str(tmp_path)) for a in extra]
    assert main(["mission", "--n", "8", "--geojson", str(out), *extra]) == 2
    err = capsys.readouterr().err
    assert message in err
    assert "Traceback" not in err
    assert not out.exists()


@pytest.mark.parametrize(
    "placing", [["--origin", "51,1"], ["--heading", "30"], ["--crs", "EPSG:32631"]]
)
def test_a_placement_needs_a_file_to_place(
    placing: list[str], capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["mission", "--n", "8", *placing]) == 2
    err = capsys.readouterr().err
    assert (
        "places the area: give --area, --product, --zones, --geojson, --kml, --csv or --html" in err
    )


def test_plans_and_the_corridor(mission: MissionLog, fleet: FleetLog) -> None:
    """Each plan feature names its vehicle, its round and its place among the vehicle's plans
    (a fleet's vehicles plan apart, and replan within a round); the corridor counts its cells,
    not its turning points."""
    globe = Globe.of(Placement())
    for log in (mission, fleet):
        doc = json.loads(mission_geojson(log, globe))
        plans = [f["properties"] for f in doc["features"] if f["properties"]["kind"] == "plan"]
        keys = [(p["vehicle"], p["seq"]) for p in plans]
        assert len(keys) == len(set(keys)) > 0
        for v in {p["vehicle"] for p in plans}:
            rounds = [p["round"] for p in plans if p["vehicle"] == v]
            assert rounds == sorted(rounds)
        corridor = [f for f in doc["features"] if f["properties"]["kind"] == "corridor"]
        first = log.vehicles[0] if isinstance(log, FleetLog) else log
        assert [f["properties"]["cells"] for f in corridor] == (
            [len(first.corridor_cells)] if first.corridor else []
        )


def test_mission_files_from_the_command_line(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """``mission --geojson --kml --csv`` writes all three; an existing file is kept unless
    ``--force``."""
    paths = {k: tmp_path / f"m.{k}" for k in ("geojson", "kml", "csv")}
    argv = ["mission", "--n", "10", "--seed", "2", "--time-limit", "1"]
    argv += [a for k, p in paths.items() for a in (f"--{k}", str(p))]
    assert main([*argv, "--origin", "51.0,1.5", "--heading", "30"]) == 0
    out = capsys.readouterr().out
    for key, path in paths.items():
        assert f"{key:<11} written to {path}" in out
    doc = json.loads(paths["geojson"].read_text())
    assert {f["properties"]["kind"] for f in doc["features"]} >= {"area", "leg", "waypoint"}
    ET.fromstring(paths["kml"].read_text())
    before = paths["csv"].read_text()
    assert main(argv) == 2
    assert "exists; pass --force" in capsys.readouterr().err
    assert paths["csv"].read_text() == before
    assert main([*argv, "--force"]) == 0
