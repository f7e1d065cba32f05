"""``recon-opt mission``: the JSON contract, the baselines, the barrier check."""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path

import pytest

from recon_opt.cli import main


def test_mission_json_contract(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """`mission --json` prints the named keys; the log, figure and frames are written."""
    log, fig, frames = tmp_path / "m.json", tmp_path / "m.png", tmp_path / "frames"
    argv = [
        "mission",
        "--n",
        "10",
        "--seed",
        "3",
        "--planner",
        "greedy",
        "--json",
        "--log",
        str(log),
        "--figure",
        str(fig),
        "--frames",
        str(frames),
    ]
    assert main(argv) == 0
    doc = json.loads(capsys.readouterr().out)
    for key in (
        "outcome",
        "distance_m",
        "rounds",
        "replans",
        "corridor",
        "planning_time_s",
        "observed_fraction",
    ):
        assert key in doc
    from recon_opt.world.corridors import flat_corridor_exists
    from recon_opt.world.seabed import random_seabed

    truth = flat_corridor_exists(random_seabed(10, 0.5, 2.0, 3))
    assert doc["outcome"] == ("corridor" if truth else "no_passage")
    assert (doc["corridor"] != []) is truth
    # one vehicle has a fleet's keys too, to compare K = 1 with a fleet's
    assert doc["makespan_s"] == pytest.approx(doc["distance_m"] / 1.5)
    assert doc["rendezvous"] == []
    [vehicle] = doc["vehicles"]
    assert vehicle["distance_m"] == doc["distance_m"]
    assert vehicle["replans"] == doc["replans"]
    assert json.loads(log.read_text())["schema"] == "recon_opt.mission"
    assert fig.read_bytes().startswith(b"\x89PNG")
    assert (frames / "mission.gif").exists()


@pytest.mark.parametrize("baseline", ["full", "seebyte", "oracle", "certify"])
def test_mission_baselines(baseline: str, capsys: pytest.CaptureFixture[str]) -> None:
    """`mission --baseline` flies the baseline and prints its summary, with its ratio to the
    oracle and to the certified bound."""
    assert main(["mission", "--n", "10", "--seed", "1", "--baseline", baseline]) == 0
    out = capsys.readouterr().out
    assert f"({baseline})" in out
    assert "× the oracle's" in out
    assert "× the certified bound's" in out


def test_mission_barrier_check(capsys: pytest.CaptureFixture[str]) -> None:
    """`mission --barrier-check` shows its barrier rounds and names the method in the JSON."""
    argv = ["mission", "--seed", "0", "--planner", "greedy", "--barrier-check"]
    assert main(argv) == 0
    captured = capsys.readouterr()
    assert "barrier check of" in captured.err
    assert "no passage (greedy+barrier)" in captured.out
    assert main([*argv, "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["method"] == "greedy+barrier"
    assert doc["outcome"] == "no_passage"


def test_a_fine_grid_mission_reports_its_sonar_and_replays(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """A 50 × 50 grid of 40 m cells: the sonar's range is in the JSON, the log and the
    summary, and the log flies the same mission again."""
    log = tmp_path / "m.json"
    argv = ["mission", "--n", "50", "--seed", "2", "--baseline", "full", "--sonar-range", "60"]
    assert main([*argv, "--json", "--log", str(log)]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["sonar_range_m"] == 60.0
    recorded = json.loads(log.read_text())
    assert recorded["sonar_range_m"] == 60.0
    assert recorded["replay"]["sonar_range_m"] == 60.0
    assert main(["mission", "--replay", str(log), "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["replay_matches"] is True
    planned = ["mission", "--n", "12", "--side", "480", "--planner", "greedy"]
    assert main([*planned, "--sonar-range", "70", "--log", str(tmp_path / "p.json")]) == 0
    assert "sonar 70 m each side" in capsys.readouterr().out
    replay = json.loads((tmp_path / "p.json").read_text())["replay"]
    assert replay["config"]["sonar_range_m"] == 70.0
    assert main(["mission", "--replay", str(tmp_path / "p.json")]) == 0


@pytest.mark.parametrize("name", ["full_n10_40m.json", "greedy_n12_40m.json"])
def test_a_fine_grid_log_without_a_sonar_range_replays(
    name: str, capsys: pytest.CaptureFixture[str]
) -> None:
    """Logs of 40 m cells written before the sonar's range was a setting fly again as they
    flew (each leg observing the cells it touches), not with the 50 m sonar."""
    from recon_opt.options.replay import fly, spec_from_dict
    from tests.paths import DATA

    log = DATA / "logs" / name
    recorded = json.loads(log.read_text())
    assert "sonar_range_m" not in recorded["replay"]
    assert main(["mission", "--replay", str(log), "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["replay_matches"] is True
    spec = spec_from_dict(recorded)
    assert spec.sonar_range_m == 20.0
    config = spec.config and dataclasses.replace(spec.config, sonar_range_m=50.0)
    wide = dataclasses.replace(spec, sonar_range_m=50.0, config=config)
    assert fly(wide).distance_m != recorded["distance_m"]


def test_the_default_sonar_flies_areas_narrower_than_its_swath(
    capsys: pytest.CaptureFixture[str],
) -> None:
    """On an 80 m area the default 50 m sonar sees the whole width: nothing to refuse, unless
    the range is given."""
    argv = ["mission", "--n", "8", "--side", "80", "--seed", "1", "--planner", "greedy"]
    assert main(argv) == 0
    assert "sonar 50 m each side" in capsys.readouterr().out
    assert main([*argv, "--sonar-range", "50"]) == 2
    assert "--sonar-range must be at most 40 m" in capsys.readouterr().err
