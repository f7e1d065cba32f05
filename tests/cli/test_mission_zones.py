"""``mission --zones``: the zones near Portsmouth Harbour's mouth from the command line, in the
GeoJSON out and on the map page, a replay that flies the same, and bad zones or combinations as
one-line errors with exit 2."""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest
import shapely.geometry as shapely_geometry

from recon_opt.cli import main
from tests.mission.test_zones import ZONES

PLACE = ["--origin", "50.755,-1.13"]


def _collection(*polygons: object) -> dict:
    features = [
        {"type": "Feature", "properties": {}, "geometry": shapely_geometry.mapping(p)}
        for p in polygons
    ]
    return {"type": "FeatureCollection", "features": features}


@pytest.fixture
def zones(tmp_path: Path) -> Path:
    path = tmp_path / "zones.geojson"
    path.write_text(json.dumps(_collection(*ZONES)))
    return path


def test_zones_from_the_command_line(
    zones: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """The mission says how many cells are no-fly, its GeoJSON and its map page hold them, and
    its log flies again the same."""
    out = {k: tmp_path / f"m.{k}" for k in ("geojson", "html")}
    log = tmp_path / "log.json"
    argv = ["mission", "--seed", "2", "--time-limit", "1", "--zones", str(zones), *PLACE]
    argv += ["--geojson", str(out["geojson"]), "--html", str(out["html"]), "--log", str(log)]
    assert main(argv) == 0
    err = capsys.readouterr().err
    assert "exclusion zones:" in err
    assert "cells no-fly" in err
    doc = json.loads(out["geojson"].read_text())
    no_fly = [f for f in doc["features"] if f["properties"]["kind"] == "no_fly"]
    assert no_fly
    assert all(shapely_geometry.shape(f["geometry"]).is_valid for f in no_fly)
    page = re.search(r"const MISSION = (\{.*?\});\n", out["html"].read_text())
    assert page is not None
    frames = json.loads(page.group(1))["frames"]
    assert frames[-1]["cells"].count("x") == len(no_fly)
    recorded = json.loads(log.read_text())
    assert "X" in "".join(recorded["replay"]["seabed"]["rows"])
    assert main(["mission", "--replay", str(log)]) == 0
    assert "the same outcome, distance and corridor" in capsys.readouterr().out


BOW_TIE = shapely_geometry.Polygon(
    [(-1.12, 50.76), (-1.11, 50.77), (-1.11, 50.76), (-1.12, 50.77), (-1.12, 50.76)]
)


@pytest.mark.parametrize(
    ("zone_doc", "extra", "message"),
    [
        (_collection(shapely_geometry.box(-1.0, 50.0, -0.99, 50.01)), [], "lies outside the area"),
        (
            {
                "type": "FeatureCollection",
                "features": [
                    {
                        "type": "Feature",
                        "properties": {},
                        "geometry": {
                            "type": "Polygon",
                            "coordinates": [list(BOW_TIE.exterior.coords)],
                        },
                    }
                ],
            },
            [],
            "feature 0 is not a valid polygon: Self-intersection",
        ),
        (
            _collection(shapely_geometry.box(-1.1300, 50.7540, -1.1290, 50.7740)),
            [],
            "every cell of column 0 is no-fly",
        ),
        (_collection(*ZONES), ["--baseline", "certify"], "proved for open waters"),
        ({"type": "Feature"}, [], "must be a GeoJSON FeatureCollection"),
        (_collection(*ZONES), ["--origin", "50.755,200"], "longitude must lie in"),
    ],
    ids=[
        "outside",
        "self-intersecting",
        "over column 0",
        "certify",
        "not a collection",
        "longitude out of range",
    ],
)
def test_bad_zones(
    tmp_path: Path,
    zone_doc: dict,
    extra: list[str],
    message: str,
    capsys: pytest.CaptureFixture[str],
) -> None:
    path = tmp_path / "zones.geojson"
    path.write_text(json.dumps(zone_doc))
    assert main(["mission", "--zones", str(path), *PLACE, *extra]) == 2
    err = capsys.readouterr().err
    assert message in err
    assert err.count("\n") == 1, err


def test_a_missing_zones_file(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["mission", "--zones", str(tmp_path / "none.geojson"), *PLACE]) == 2
    assert "zones file" in capsys.readouterr().err


@pytest.mark.parametrize(
    "extra",
    [["--fractions", "0.5,0.15,0.1,0.25", "--sensor", "default"], ["--vehicles", "2"]],
    ids=["general world", "fleet"],
)
def test_zones_in_the_general_world_and_for_a_fleet(
    zones: Path, extra: list[str], capsys: pytest.CaptureFixture[str]
) -> None:
    argv = ["mission", "--seed", "3", "--time-limit", "1", "--zones", str(zones), *PLACE]
    assert main([*argv, *extra, "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["outcome"] in ("corridor", "no_passage")
