"""``mission --product --product-codes``: a classified product laid under the grid is the seabed
the mission flies (the same flight as over that seabed's map), four classes fly the general
world, and bad combinations are one-line errors with exit 2."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from recon_opt.cli import main
from recon_opt.formats.globe import Globe
from recon_opt.models.placement import Placement
from recon_opt.world.seabed import random_seabed
from tests.products import cell_polygons, write_raster

PLACE = ["--origin", "50.7,-1.1", "--heading", "15"]
TWO_CODES = '[classes]\n1 = "flat"\n4 = "complex"\n'
FOUR_CODES = (
    'property = "seabed"\n[classes]\n1 = "flat"\n2 = "rippled"\n3 = "mixed"\n4 = "complex"\n'
)


@pytest.fixture(scope="module")
def product(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, np.ndarray]:
    """A 12 × 12 seabed as a GeoTIFF where ``PLACE`` lays the grid, and its ASCII map."""
    folder = tmp_path_factory.mktemp("product")
    seabed = random_seabed(12, 0.6, 2.0, 4, side_m=1200.0)
    classes = np.where(seabed.flat, 0, 3).astype(np.int8)
    globe = Globe.of(Placement(lat=50.7, lon=-1.1, heading_deg=15.0))
    write_raster(folder / "seabed.tif", classes, 1200.0, globe, pixel_m=12.0)
    (folder / "codes.toml").write_text(TWO_CODES)
    (folder / "seabed.txt").write_text(seabed.to_ascii() + "\n")
    return folder, classes


def _json(capsys: pytest.CaptureFixture[str]) -> dict:
    return json.loads(capsys.readouterr().out)


def test_a_raster_product_flies_as_its_map(
    product: tuple[Path, np.ndarray], capsys: pytest.CaptureFixture[str]
) -> None:
    folder, _ = product
    common = ["mission", "--seed", "3", "--planner", "greedy", "--side", "1200", "--json"]
    argv = [*common, "--n", "12", "--product", str(folder / "seabed.tif")]
    assert main([*argv, "--product-codes", str(folder / "codes.toml"), *PLACE]) == 0
    from_product = _json(capsys)
    assert main([*common, "--map", str(folder / "seabed.txt")]) == 0
    from_map = _json(capsys)
    for key in ("outcome", "distance_m", "corridor", "rounds"):
        assert from_product[key] == from_map[key]


def test_four_class_polygons_fly_the_general_world(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    classes = np.random.default_rng(2).choice(4, size=(10, 10), p=[0.6, 0.2, 0.1, 0.1])
    globe = Globe.of(Placement())
    doc = cell_polygons(classes.astype(np.int8), 1000.0, globe, ["1", "2", "3", "4"])
    (tmp_path / "seabed.geojson").write_text(json.dumps(doc))
    (tmp_path / "codes.toml").write_text(FOUR_CODES)
    argv = ["mission", "--n", "10", "--side", "1000", "--planner", "greedy", "--json"]
    argv += ["--product", str(tmp_path / "seabed.geojson")]
    assert main([*argv, "--product-codes", str(tmp_path / "codes.toml")]) == 0
    doc = _json(capsys)
    assert "risk" in doc


@pytest.mark.parametrize(
    ("extra", "message"),
    [
        (["--product", "{dir}/seabed.tif"], "--product needs --product-codes"),
        (["--product-codes", "{dir}/codes.toml"], "--product-codes needs --product"),
        (
            [
                "--product",
                "{dir}/seabed.tif",
                "--product-codes",
                "{dir}/codes.toml",
                "--flat",
                "0.3",
            ],
            "--flat cannot be given with --product",
        ),
        (
            [
                "--product",
                "{dir}/seabed.tif",
                "--product-codes",
                "{dir}/codes.toml",
                "--fractions",
                "0.5,0,0,0.5",
            ],
            "--fractions cannot be given with --product",
        ),
        (
            [
                "--product",
                "{dir}/seabed.tif",
                "--product-codes",
                "{dir}/codes.toml",
                "--map",
                "{dir}/seabed.txt",
            ],
            "--map and --product exclude each other",
        ),
        (
            ["--product", "{dir}/seabed.tif", "--product-codes", "{dir}/codes.toml"],
            "does not cover the area",
        ),
        (
            ["--product", "{dir}/none.tif", "--product-codes", "{dir}/codes.toml", *PLACE],
            "does not exist",
        ),
        (
            [
                "--product",
                "{dir}/seabed.tif",
                "--product-codes",
                "{dir}/codes.toml",
                "--origin",
                "95,0",
            ],
            "latitude must lie in",
        ),
    ],
    ids=[
        "no codes",
        "no product",
        "with --flat",
        "with --fractions",
        "with --map",
        "elsewhere",
        "missing",
        "latitude out of range",
    ],
)
def test_bad_product_options(
    product: tuple[Path, np.ndarray],
    extra: list[str],
    message: str,
    capsys: pytest.CaptureFixture[str],
) -> None:
    folder, _ = product
    argv = ["mission", "--n", "12", "--side", "1200"]
    assert main([*argv, *(a.format(dir=folder) for a in extra)]) == 2
    err = capsys.readouterr().err
    assert message in err
    assert err.count("\n") == 1, err
