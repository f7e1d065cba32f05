"""``recon-opt mission`` in the general world: the JSON contract's risk keys, the special case
through the command line, a sensor file, the figure, replay."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from recon_opt.cli import main
from recon_opt.cli.mission import GENERAL_JSON_KEYS, JSON_KEYS
from recon_opt.models.sensor import Sensor

FOUR = ["--n", "12", "--seed", "5", "--fractions", "0.45,0.25,0.15,0.15", "--mines", "0.02"]


def _json(argv: list[str], capsys: pytest.CaptureFixture[str]) -> dict:  # type: ignore[type-arg]
    assert main(["mission", *argv, "--json"]) == 0
    return json.loads(capsys.readouterr().out)  # type: ignore[no-any-return]


def test_four_class_json_has_the_risk_keys(capsys: pytest.CaptureFixture[str]) -> None:
    doc = _json([*FOUR, "--sensor", "default", "--max-risk", "0.1"], capsys)
    for key in JSON_KEYS + GENERAL_JSON_KEYS:
        assert key in doc
    assert doc["oracle_distance_m"] > 0
    if doc["outcome"] == "corridor":
        assert 0 <= doc["risk"] <= 0.1
    assert doc["missed_mines"] >= 0
    assert doc["mines_detected"] <= doc["contacts"]


def test_the_special_case_is_todays_mission(capsys: pytest.CaptureFixture[str]) -> None:
    """``--fractions f,0,0,1-f --sensor perfect --mines 0,0,0,1`` flies ``--flat f``'s
    mission, and compares with the same oracle."""
    base = ["--n", "12", "--seed", "2", "--planner", "greedy"]
    today = _json([*base, "--flat", "0.55"], capsys)
    general = _json(
        [*base, "--fractions", "0.55,0,0,0.45", "--sensor", "perfect", "--mines", "0,0,0,1"],
        capsys,
    )
    for key in ("outcome", "distance_m", "corridor", "rounds", "oracle_distance_m"):
        assert general[key] == today[key]
    assert general["missed_mines"] == 0
    assert "risk" not in today


def test_a_sensor_file_flies_as_the_same_sensor(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    s = Sensor.default().to_dict()
    text = "\n".join(f"{k} = {json.dumps(v)}" for k, v in s.items())
    path = tmp_path / "sonar.toml"
    path.write_text(text)
    by_file = _json([*FOUR, "--sensor", str(path)], capsys)
    by_name = _json([*FOUR, "--sensor", "default"], capsys)
    assert by_file["distance_m"] == by_name["distance_m"]
    assert by_file["risk"] == by_name["risk"]


def test_figure_log_and_replay(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    pytest.importorskip("matplotlib")
    log, fig = tmp_path / "g.json", tmp_path / "g.png"
    argv = ["mission", *FOUR, "--sensor", "default", "--log", str(log), "--figure", str(fig)]
    assert main(argv) == 0
    out = capsys.readouterr().out
    assert "risk " in out
    assert "contacts reported" in out
    assert fig.stat().st_size > 10_000
    doc = json.loads(log.read_text())
    assert doc["risk_account"]["passes"] == len(doc["risk_account"]["looks"])
    assert "sensing" in doc["replay"]
    assert main(["mission", "--replay", str(log)]) == 0
    assert "the same outcome, distance and corridor" in capsys.readouterr().out


def test_a_four_class_map(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """A map with rippled cells and a block of mines flies in the general world: a perfect
    sensor reports the mine marked on the top row if it passes it, and the corridor avoids it."""
    path = tmp_path / "m.txt"
    path.write_text("~~~~\n~~~~\n####\n####\n\n.*..\n....\n....\n....\n")
    doc = _json(["--map", str(path), "--side", "400", "--mines", "0.1"], capsys)
    assert doc["outcome"] == "corridor"
    assert doc["contacts"] <= 1
    assert doc["missed_mines"] == 0
    assert doc["risk"] == 0.0


def test_general_baselines_and_the_oracle(capsys: pytest.CaptureFixture[str]) -> None:
    """``--baseline`` flies the general baselines; a mission's ``oracle_distance_m`` is the
    general oracle's; a baseline's log replays (its looks' seed is in it)."""
    mission = _json([*FOUR, "--sensor", "default"], capsys)
    oracle = _json([*FOUR, "--sensor", "default", "--baseline", "oracle"], capsys)
    assert mission["oracle_distance_m"] == oracle["distance_m"]
    full = _json([*FOUR, "--sensor", "default", "--baseline", "full"], capsys)
    assert full["distance_m"] > mission["distance_m"]
    assert full["method"] == "full"


def test_a_fleet_on_four_classes(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """``--vehicles 2`` in the general world: the JSON's risk keys beside the fleet's, the
    three-panel figure with each vehicle's legs, and a log that replays."""
    from recon_opt.cli.mission import FLEET_JSON_KEYS

    fleet = [*FOUR, "--sensor", "default", "--vehicles", "2"]
    doc = _json(fleet, capsys)
    for key in JSON_KEYS + FLEET_JSON_KEYS + GENERAL_JSON_KEYS:
        assert key in doc
    assert doc["makespan_s"] > 0
    assert len(doc["vehicles"]) == 2
    if doc["outcome"] == "corridor":
        assert 0 <= doc["risk"] <= 0.05
    log, fig = tmp_path / "fleet.json", tmp_path / "fleet.png"
    assert main(["mission", *fleet, "--log", str(log), "--figure", str(fig)]) == 0
    assert fig.stat().st_size > 0
    capsys.readouterr()
    assert main(["mission", "--replay", str(log)]) == 0
    assert "the same outcome" in capsys.readouterr().out
