"""Exclusion zones near a real harbour (the Solent off Portsmouth Harbour's mouth): the zones laid
on the grid, then every leg of the mission and of each baseline re-read from the GeoJSON and
checked against the zones' own polygons by independent geometry (pyproj into UTM 30N, shapely):
no leg meets a zone; the corridor avoids them and the audit holds; the solver's distances are
the legs flown."""

from __future__ import annotations

import json
import math

import numpy as np
import pyproj
import pytest
import shapely.geometry as shapely_geometry

from recon_opt.formats.globe import Globe
from recon_opt.formats.zones import lay_zones, zone_cells
from recon_opt.mission.audit import audit
from recon_opt.mission.baselines import run_baseline
from recon_opt.mission.general import run_general_mission
from recon_opt.mission.general_baselines import run_general_baseline
from recon_opt.mission.loop import MissionConfig, run_mission
from recon_opt.models import MissionLog, ReconInputError, Seabed
from recon_opt.models.classes import MinedSeabed
from recon_opt.models.placement import Placement
from recon_opt.models.sensor import Sensing, Sensor
from recon_opt.report.mission_files import mission_geojson
from recon_opt.world.hypotheses import build_instance
from recon_opt.world.seabed import random_seabed
from recon_opt.world.terrain import mined_seabed_from_ascii, random_mined_seabed

SOLENT = Placement(lat=50.755, lon=-1.13)
"""The area's south-west corner: the Solent, south of Portsmouth Harbour's mouth."""

ZONES = [
    shapely_geometry.Polygon(
        [
            (-1.1222, 50.7601),
            (-1.1158, 50.7596),
            (-1.1149, 50.7648),
            (-1.1190, 50.7668),
            (-1.1231, 50.7641),
        ]
    ),
    shapely_geometry.Polygon(
        [(-1.1098, 50.7638), (-1.1049, 50.7641), (-1.1062, 50.7703), (-1.1101, 50.7698)]
    ),
]
"""Two exclusion zones inside the area, in longitude and latitude."""

TO_UTM = pyproj.Transformer.from_crs("EPSG:4326", "EPSG:32630", always_xy=True)


def _utm(geometry: shapely_geometry.base.BaseGeometry) -> shapely_geometry.base.BaseGeometry:
    from shapely.ops import transform

    return transform(TO_UTM.transform, geometry)


@pytest.fixture(scope="module")
def seabed() -> Seabed:
    globe = Globe.of(SOLENT)
    laid = lay_zones(random_seabed(20, 0.6, 2.0, 1), zone_cells(ZONES, 20, 2000.0, globe))
    assert laid.zone_cells > 0
    assert laid.cut_off == 0
    return laid.seabed


def _legs_meeting_zones(log: MissionLog) -> list[dict]:
    doc = json.loads(mission_geojson(log, Globe.of(SOLENT)))
    zones = [_utm(z) for z in ZONES]
    out = []
    for f in doc["features"]:
        if f["properties"]["kind"] in ("leg", "corridor"):
            line = _utm(shapely_geometry.shape(f["geometry"]))
            if any(line.intersects(z) for z in zones):
                out.append(f["properties"])
    return out


def test_the_zones_cells_hold_the_zones(seabed: Seabed) -> None:
    """Every zone lies inside the union of the no-fly cells' squares."""
    globe = Globe.of(SOLENT)
    size = seabed.cell_m
    squares = []
    for r, c in seabed.no_fly_cells:
        x0, y0 = c * size, (seabed.n - r - 1) * size
        ring = [(x0, y0), (x0 + size, y0), (x0 + size, y0 + size), (x0, y0 + size)]
        squares.append(shapely_geometry.Polygon([globe.projected(x, y) for x, y in ring]))
    cells = shapely_geometry.MultiPolygon(squares).buffer(0)
    for zone in ZONES:
        assert cells.buffer(1e-6).contains(_utm(zone))


@pytest.mark.parametrize(
    ("seed", "search"), [(1, "plan"), (2, "plan"), (3, "plan"), (1, "paths"), (2, "paths")]
)
def test_no_leg_of_the_mission_meets_a_zone(seabed: Seabed, seed: int, search: str) -> None:
    log = run_mission(seabed, MissionConfig(seed=seed, time_limit=1.0, search=search))
    assert _legs_meeting_zones(log) == []
    audit(log, seabed)
    assert not set(log.corridor_cells) & set(seabed.no_fly_cells)


@pytest.mark.parametrize("kind", ["full", "seebyte", "oracle"])
def test_no_leg_of_a_baseline_meets_a_zone(seabed: Seabed, kind: str) -> None:
    log = run_baseline(seabed, kind)
    assert _legs_meeting_zones(log) == []
    assert not set(log.corridor_cells) & set(seabed.no_fly_cells)


def test_the_solver_values_a_leg_at_the_path_flown(seabed: Seabed) -> None:
    """A round's instance prices each pair of nodes at the length of the legs the vehicle flies
    between them, which is at least the straight distance and more where a zone is between."""
    from recon_opt.mission.vehicle import AUV
    from recon_opt.models import AnchorLayers, Phase

    v = AUV(seabed, math.inf)
    v.fly_route([(19, 0), (19, 10), (0, 10), (0, 19), (19, 19)], Phase.SURVEY)
    instance = build_instance(
        v.knowledge, AnchorLayers.initial(20), v.pos, swath=v.swath, no_fly=seabed.no_fly_cells
    )
    nodes = [w.cell for w in instance.nodes]
    straight = np.array([[math.dist(a, b) for b in nodes] for a in nodes]) * seabed.cell_m
    assert (instance.distances >= straight - 1e-6).all()
    assert (instance.distances > straight + 1).any(), "some pair goes round a zone"
    for j in range(1, len(nodes)):
        flier = AUV(seabed, math.inf)
        flier.pos = nodes[0]
        flier.fly(nodes[j], Phase.PLAN)
        assert flier.distance == pytest.approx(instance.distances[0, j])


@pytest.fixture(scope="module")
def general_truth() -> MinedSeabed:
    rho = (0.0, 0.01, 0.03, 0.2)
    truth = random_mined_seabed(20, (0.5, 0.15, 0.1, 0.25), 2.0, 4, mine_density=rho)
    laid = lay_zones(truth, zone_cells(ZONES, 20, 2000.0, Globe.of(SOLENT)))
    assert laid.truth is not None
    return laid.truth


SENSING = Sensing(Sensor.default(), (0.0, 0.01, 0.03, 0.2))


@pytest.mark.parametrize("kind", ["mission", "full", "seebyte", "oracle"])
def test_the_general_world_keeps_out_of_the_zones(general_truth: MinedSeabed, kind: str) -> None:
    """In the general world too no leg meets a zone, the no-fly cells are never looked at,
    and neither the accepted nor the safest corridor passes one."""
    if kind == "mission":
        log = run_general_mission(general_truth, SENSING, MissionConfig(seed=4, time_limit=1.0))
    else:
        log = run_general_baseline(general_truth, SENSING, kind, seed=4)
    assert _legs_meeting_zones(log) == []
    assert log.risk is not None
    zones = set(general_truth.no_fly_cells)
    assert not {look.cell for look in log.risk.looks} & zones
    assert not set(log.corridor_cells) & zones
    assert not set(log.risk.safest) & zones


def test_a_four_class_map_keeps_its_no_fly_cells(general_truth: MinedSeabed) -> None:
    text = general_truth.to_ascii() + "\n\n" + general_truth.mines_ascii()
    assert "X" in text
    assert mined_seabed_from_ascii(text) == general_truth


def test_a_zone_outside_the_area_or_over_column_0() -> None:
    globe = Globe.of(SOLENT)
    far = shapely_geometry.box(-1.0, 50.0, -0.99, 50.01)
    with pytest.raises(ReconInputError, match="zone 0 lies outside the area"):
        zone_cells([far], 20, 2000.0, globe)
    column = shapely_geometry.box(-1.1300, 50.7540, -1.1290, 50.7740)
    with pytest.raises(ReconInputError, match="every cell of column 0 is no-fly"):
        lay_zones(random_seabed(20, 0.6, 2.0, 1), zone_cells([column], 20, 2000.0, globe))


def test_a_zone_that_cuts_off_a_pocket_says_so() -> None:
    """A ring of zone cells around the north-east corner: the cells inside are out of reach,
    made no-fly, and counted."""
    mask = np.zeros((10, 10), dtype=bool)
    mask[3, 6:] = True
    mask[:3, 6] = True
    laid = lay_zones(random_seabed(10, 0.6, 2.0, 1, side_m=1000.0), mask)
    assert laid.cut_off == 9
    assert laid.seabed.no_fly is not None
    assert laid.seabed.no_fly[:3, 7:].all()
