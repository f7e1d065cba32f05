"""A mission over a real-shaped area: the approach to Portsmouth Harbour, from its mouth to the
open Solent, with two exclusion zones (a wreck and a spoil ground). Every leg of the mission
and of each baseline is re-read from the GeoJSON and checked by independent geometry (pyproj
into UTM 30N, shapely): no leg meets a zone, every leg keeps within the area (within half a
cell's diagonal of its outline: a cell is in the area when its centre is), the corridor joins
the mouth to the sea and the audit holds; a fleet's too; then the same from the command line."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pyproj
import pytest
import shapely
import shapely.geometry as shapely_geometry

from recon_opt.cli import main
from recon_opt.fleet.flight import FleetConfig, run_fleet_mission
from recon_opt.fleet.log import audit_fleet
from recon_opt.formats.area import lay_area, read_area
from recon_opt.formats.globe import Globe
from recon_opt.formats.zones import lay_zones, read_zones, zone_cells
from recon_opt.mission.audit import audit
from recon_opt.mission.baselines import run_baseline
from recon_opt.mission.loop import MissionConfig, run_mission
from recon_opt.models import MissionLog, Outcome, Seabed
from recon_opt.models.fleet import FleetLog
from recon_opt.report.mission_files import mission_geojson
from recon_opt.world.seabed import random_seabed

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
AREA, ZONES = EXAMPLES / "portsmouth-approach.geojson", EXAMPLES / "portsmouth-zones.geojson"
EDGES = ("harbour mouth", "open sea")
TO_UTM = pyproj.Transformer.from_crs("EPSG:4326", "EPSG:32630", always_xy=True).transform


def _utm(geometry: shapely.Geometry) -> shapely.Geometry:
    """``geometry`` (longitude, latitude) in UTM zone 30N metres."""
    return shapely.transform(geometry, lambda xy: np.column_stack(TO_UTM(xy[:, 0], xy[:, 1])))


def _laid(seed: int) -> tuple[Seabed, Globe]:
    area = lay_area(read_area(AREA), 20, 50.0, EDGES)
    globe = Globe.of(area.placement, area.polygon)
    zones = zone_cells(read_zones(ZONES), 20, area.side_m, globe, area.outside)
    laid = lay_zones(random_seabed(20, 0.6, 2.0, seed, area.side_m), zones, area.outside)
    assert laid.zone_cells > 0
    return laid.seabed, globe


def _check_flown(log: MissionLog | FleetLog, seabed: Seabed, globe: Globe) -> None:
    doc = json.loads(mission_geojson(log, globe))
    zones = [_utm(z) for z in read_zones(ZONES)]
    outline = _utm(read_area(AREA).polygon)
    margin = seabed.cell_m * math.sqrt(2) / 2 + 1e-6
    lines = [
        (f["properties"], _utm(shapely_geometry.shape(f["geometry"])))
        for f in doc["features"]
        if f["properties"]["kind"] in ("leg", "corridor")
    ]
    assert lines
    for props, line in lines:
        assert not any(line.intersects(z) for z in zones), props
        assert outline.buffer(margin).contains(line), props
    first = log.vehicles[0] if isinstance(log, FleetLog) else log
    assert not set(first.corridor_cells) & set(seabed.no_fly_cells)


@pytest.mark.parametrize("seed", [13, 14, 15])
def test_a_mission_over_the_harbour_approach(seed: int) -> None:
    seabed, globe = _laid(seed)
    log = run_mission(seabed, MissionConfig(seed=seed, time_limit=1.0))
    _check_flown(log, seabed, globe)
    audit(log, seabed)
    if log.outcome is Outcome.CORRIDOR:
        ends = {log.corridor[0][1], log.corridor[-1][1]}
        assert ends == {0, 19}, "from the mouth's column to the sea's"


@pytest.mark.parametrize("kind", ["full", "seebyte", "oracle"])
def test_the_baselines_over_the_harbour_approach(kind: str) -> None:
    seabed, globe = _laid(13)
    log = run_baseline(seabed, kind)
    _check_flown(log, seabed, globe)
    assert log.outcome is Outcome.CORRIDOR


def test_a_fleet_over_the_harbour_approach() -> None:
    """Two vehicles launch, meet and fly in the area and out of the zones, and the fleet's
    audit holds."""
    seabed, globe = _laid(13)
    log = run_fleet_mission(
        seabed, FleetConfig.identical(2), MissionConfig(seed=13, time_limit=1.0)
    )
    _check_flown(log, seabed, globe)
    audit_fleet(log, seabed)
    assert not {s.place for s in log.surfacings} & set(seabed.no_fly_cells)


def test_the_harbour_mission_from_the_command_line(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """The command line flies what Python flies, its GeoJSON's area is the outline, and its
    log flies again the same."""
    out, log = tmp_path / "m.geojson", tmp_path / "log.json"
    argv = ["mission", "--seed", "13", "--time-limit", "1", "--area", str(AREA)]
    argv += ["--edges", ",".join(EDGES), "--zones", str(ZONES), "--geojson", str(out)]
    assert main([*argv, "--log", str(log)]) == 0
    err = capsys.readouterr().err
    assert "area: 219 cells of the grid, 1,980 m from harbour mouth to open sea" in err
    doc = json.loads(out.read_text())
    (area,) = [f for f in doc["features"] if f["properties"]["kind"] == "area"]
    outline = read_area(AREA).polygon
    assert shapely_geometry.shape(area["geometry"]).equals_exact(outline, 1e-6)
    seabed, _ = _laid(13)
    python = run_mission(seabed, MissionConfig(seed=13, time_limit=1.0))
    flown = json.loads(log.read_text())
    assert flown["distance_m"] == pytest.approx(python.distance_m)
    assert main(["mission", "--replay", str(log)]) == 0
    assert "the same outcome, distance and corridor" in capsys.readouterr().out


@pytest.mark.parametrize(
    ("extra", "message"),
    [
        (["--origin", "50.7,-1.1"], "--origin cannot be given with --area"),
        (["--side", "3000"], "--side cannot be given with --area"),
        (
            ["--n", "10", "--edges", ",".join(EDGES)],
            "too large for the grid: 10 cells over 1,980 m",
        ),
        (["--edges", "harbour mouth"], "--edges must be START,END"),
        (["--edges", "harbour mouth,quay"], "the area has no edge named 'quay'"),
        (["--edges", "harbour mouth,open sea", "--heading", "10"], "--heading cannot be given"),
        ([], "no wider than it is long"),
    ],
    ids=["origin", "side", "too large", "one edge", "unknown edge", "heading", "no edges"],
)
def test_bad_area_options(
    extra: list[str], message: str, capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    figure = tmp_path / "m.png"
    argv = ["mission", "--area", str(AREA), "--figure", str(figure), *extra]
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert message in err
    assert len(err.strip().splitlines()) == 1
    assert not figure.exists()


def test_edges_need_an_area(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["mission", "--edges", "a,b"]) == 2
    assert "--edges names edges of an area: give --area" in capsys.readouterr().err
