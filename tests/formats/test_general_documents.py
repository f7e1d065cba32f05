"""The general world's documents: four-class seabeds with mines, sensor files, the sensing of
a replay; round trips and bad documents."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from recon_opt.formats.general import (
    is_four_class,
    mined_seabed_from_dict,
    mined_seabed_to_dict,
    read_mined_seabed,
    read_sensor,
    sensing_from_dict,
)
from recon_opt.formats.risk_documents import sensing_to_dict
from recon_opt.models import ReconInputError
from recon_opt.models.sensor import Sensing, Sensor
from recon_opt.world.terrain import random_mined_seabed


def test_round_trips(tmp_path: Path) -> None:
    truth = random_mined_seabed(9, (0.3, 0.3, 0.2, 0.2), 1.0, 2, 900.0, (0.2,) * 4)
    doc = mined_seabed_to_dict(truth)
    assert mined_seabed_from_dict(json.loads(json.dumps(doc))) == truth
    path = tmp_path / "s.json"
    path.write_text(json.dumps(doc))
    assert read_mined_seabed(path) == truth
    assert is_four_class(path)
    sensing = Sensing(Sensor.default(), (0.01, 0.02, 0.03, 0.04), 0.1, 3, 2500.0)
    assert sensing_from_dict(json.loads(json.dumps(sensing_to_dict(sensing)))) == sensing
    older = {k: v for k, v in sensing_to_dict(sensing).items() if k != "look_worth_m"}
    assert sensing_from_dict(older).look_worth_m == 0.0  # a log without it: no look worth


def test_which_maps_are_four_class(tmp_path: Path) -> None:
    cases = {"a.txt": ("..#\n...\n#..", False), "b.txt": (".~#\n...\n#..", True)}
    cases["c.txt"] = ("...\n...\n...\n\n*..\n...\n...", True)
    for name, (text, four) in cases.items():
        (tmp_path / name).write_text(text)
        assert is_four_class(tmp_path / name) is four


@pytest.mark.parametrize(
    ("doc", "message"),
    [
        ({"schema": "recon_opt.seabed", "version": 1, "side_m": "x", "rows": ["..."]}, "side_m"),
        ({"schema": "recon_opt.seabed", "version": 1, "side_m": 9, "rows": [1, 2]}, "strings"),
        ({"schema": "recon_opt.seabed", "version": 1, "side_m": 9, "rows": []}, "non-empty"),
        ({"schema": "recon_opt.seabed", "version": 1, "side_m": 9, "rows": ["..", ".."]}, "n >= 3"),
    ],
)
def test_bad_seabed_documents(doc: dict, message: str) -> None:  # type: ignore[type-arg]
    with pytest.raises(ReconInputError, match=message):
        mined_seabed_from_dict(doc)


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("confusion = 1", "missing key 'detection'"),
        ("[x]\n", "unknown key 'x'"),
        ("= 1", "not valid TOML"),
    ],
)
def test_bad_sensor_files(tmp_path: Path, text: str, message: str) -> None:
    path = tmp_path / "s.toml"
    path.write_text(text)
    with pytest.raises(ReconInputError, match=message):
        read_sensor(path)


@pytest.mark.parametrize(
    "doc",
    [
        None,
        {},
        {"sensor": {}, "mine_density": [0] * 4, "max_risk": 0.1, "pass_cap": 2},
        {
            "sensor": Sensor.default().to_dict(),
            "mine_density": [0] * 4,
            "max_risk": 0.1,
            "pass_cap": 2,
            "look_worth_m": -1,
        },
        {
            "sensor": Sensor.default().to_dict(),
            "mine_density": [0] * 4,
            "max_risk": 0.1,
            "pass_cap": 2,
            "extra": 1,
        },
    ],
)
def test_bad_sensing(doc: object) -> None:
    with pytest.raises(ReconInputError, match="sensing"):
        sensing_from_dict(doc)
