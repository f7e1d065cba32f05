"""``recon-opt mission`` with a fleet: --vehicles, JSON, figures, frames, replays, fleet files
and bad fleet options."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from recon_opt.cli import main
from recon_opt.fleet.flight import FleetConfig, run_fleet_mission
from recon_opt.mission.loop import MissionConfig
from recon_opt.report.fleet_figures import FRAME_STEPS, fleet_at
from recon_opt.world.seabed import random_seabed

QUICK = MissionConfig(time_limit=0.5)


# -------------------------------------------------------------- the command line
def test_mission_vehicles_json_figure_and_replay(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """``--vehicles 2 --json`` prints the fleet's keys; its log flies again the same."""
    log, fig = tmp_path / "fleet.json", tmp_path / "fleet.png"
    argv = ["mission", "--n", "12", "--flat", "0.55", "--seed", "1", "--vehicles", "2"]
    argv += ["--time-limit", "0.5"]
    assert main([*argv, "--json", "--log", str(log), "--figure", str(fig)]) == 0
    doc = json.loads(capsys.readouterr().out)
    for key in ("outcome", "distance_m", "makespan_s", "vehicles", "rendezvous", "rounds"):
        assert key in doc
    assert [v["name"] for v in doc["vehicles"]] == ["auv1", "auv2"]
    assert set(doc["vehicles"][0]) == {"name", "distance_m", "legs", "replans", "idle_s"}
    assert all(0 <= v["idle_s"] <= doc["makespan_s"] for v in doc["vehicles"])
    assert doc["distance_m"] == pytest.approx(sum(v["distance_m"] for v in doc["vehicles"]))
    assert set(doc["rendezvous"][0]) >= {"time_s", "place", "who", "exchanged"}
    assert fig.read_bytes().startswith(b"\x89PNG")
    assert main(["mission", "--replay", str(log), "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["replay_matches"] is True


def test_a_fleet_of_paths_logs_where_each_vehicle_surfaced(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """``--vehicles 2 --search paths``: each rendezvous of the log has every vehicle's place,
    and the log flies again the same."""
    log = tmp_path / "fleet.json"
    argv = ["mission", "--n", "14", "--flat", "0.55", "--seed", "2", "--vehicles", "2"]
    assert main([*argv, "--search", "paths", "--json", "--log", str(log)]) == 0
    assert json.loads(capsys.readouterr().out)["outcome"] in ("corridor", "no_passage")
    meets = json.loads(log.read_text())["rendezvous"]
    assert meets
    assert all(len(m["places"]) == 2 for m in meets)
    assert main(["mission", "--replay", str(log), "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["replay_matches"] is True


@pytest.mark.slow
def test_fleet_frames(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """``--frames`` with a fleet: a PNG per step of its clock and per rendezvous, a GIF; each
    frame shows the fleet as it was then (legs finished, rendezvous held)."""
    argv = ["mission", "--n", "12", "--flat", "0.55", "--seed", "1", "--vehicles", "2"]
    frames = tmp_path / "frames"
    assert main([*argv, "--time-limit", "0.5", "--frames", str(frames), "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    steps = sorted(frames.glob("step_*.png"))
    assert FRAME_STEPS <= len(steps) <= FRAME_STEPS + len(doc["rendezvous"])
    assert (frames / "mission.gif").read_bytes().startswith(b"GIF")
    log = run_fleet_mission(
        random_seabed(n=12, flat_fraction=0.55, seed=1), FleetConfig.identical(2), QUICK
    )
    # a leg under way at the decision is kept whole (FleetVehicle.cut_at): it may end later
    ends = [
        start + leg.length_m / a.speed_mps
        for v, a, starts in zip(log.vehicles, log.assets, log.leg_starts, strict=True)
        for leg, start in zip(v.legs, starts, strict=True)
    ]
    assert fleet_at(log, max(ends)).distance_m == pytest.approx(log.distance_m)
    half = fleet_at(log, log.makespan_s / 2)
    assert 0 < half.distance_m < log.distance_m
    assert all(s.time_s <= log.makespan_s / 2 for s in half.surfacings)


def test_mission_fleet_file(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    fleet = tmp_path / "fleet.toml"
    fleet.write_text('[[vehicle]]\nname = "fast"\nspeed = 2.0\n[[vehicle]]\nname = "slow"\n')
    argv = ["mission", "--n", "10", "--fleet", str(fleet), "--time-limit", "0.5"]
    assert main(argv) == 0
    text = capsys.readouterr().out
    assert "2 vehicles: fast, slow" in text
    assert "makespan" in text


@pytest.mark.parametrize(
    ("extra", "message"),
    [
        (["--vehicles", "0"], "--vehicles must be at least 1"),
        (["--vehicles", "2", "--fleet", "f.toml"], "exclude each other"),
        (["--comms-loss", "0.3"], "--comms-loss needs a fleet"),
        (["--rendezvous-every", "600"], "--rendezvous-every needs a fleet"),
        (["--never-surface"], "--never-surface needs a fleet"),
        (["--vehicles", "2", "--never-surface", "--comms-loss", "0.3"], "no rendezvous: --comms"),
        (["--vehicles", "2", "--never-surface", "--window", "60"], "no rendezvous: --window"),
        (["--vehicles", "2", "--comms-loss", "2"], "comms loss must be a chance"),
        (["--vehicles", "2", "--window", "0"], "window must be"),
        (["--vehicles", "2", "--baseline", "oracle"], "--baseline flies one vehicle"),
        (["--vehicles", "2", "--planner", "greedy"], "planned as a team"),
        (["--vehicles", "2", "--objective", "mf"], "coverage objective"),
        (["--vehicles", "2", "--confidence-learning", "0.5"], "--confidence-learning 0.5 cannot"),
        (["--fleet", "missing.toml"], "fleet file 'missing.toml' does not exist"),
        (["--acoustic"], "--acoustic needs a fleet"),
        (["--vehicles", "2", "--modem-range", "900"], "--modem-range tunes the acoustic modem"),
        (["--vehicles", "2", "--acoustic", "--modem-range", "0"], "modem range (m) must be"),
        (
            ["--vehicles", "2", "--acoustic", "--modem-rate", "-1"],
            "modem messages per minute must be",
        ),
        (["--vehicles", "2", "--acoustic", "--modem-loss", "2"], "modem loss must be a chance"),
        (["--vehicles", "2", "--acoustic", "--never-surface"], "no rendezvous: --acoustic"),
        (["--vehicles", "2", "--acoustic", "--search", "plan"], "flown by the fleet's path"),
        (["--lead-alone"], "--lead-alone needs a fleet"),
        (["--vehicles", "2", "--lead-alone", "--never-surface"], "no rendezvous: --lead-alone"),
        (["--vehicles", "2", "--lead-alone", "--search", "plan"], "lead flying alone is a fleet"),
    ],
)
def test_bad_fleet_options(
    extra: list[str], message: str, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["mission", "--n", "8", *extra]) == 2
    assert message in capsys.readouterr().err


@pytest.mark.parametrize(
    ("extra", "search"),
    [
        ([], "paths"),
        (["--rendezvous-every", "900"], "auto"),
        (["--search", "plan"], "auto"),
        (["--phase1", "lawnmower"], "auto"),
    ],
)
def test_a_fleet_flies_the_path_search_unless_asked_for_team_rounds(
    extra: list[str], search: str, capsys: pytest.CaptureFixture[str]
) -> None:
    """``--rendezvous-every`` (the period of team rounds' windows), ``--search plan`` and the
    lawnmower ask for team rounds; a fleet's method names its search."""
    argv = ["mission", "--n", "8", "--seed", "2", "--vehicles", "2", "--time-limit", "0.2"]
    if search == "paths":
        argv = argv[:-2]
    assert main([*argv, *extra, "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["method"].startswith(search)
