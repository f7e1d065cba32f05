"""The default search (``search="auto"``): the path search for one vehicle when one look
decides a cell and no setting asks for planned rounds, planned rounds otherwise."""

from __future__ import annotations

from dataclasses import fields
from typing import Any

import pytest

from recon_opt.cli import main
from recon_opt.fleet.flight import FleetConfig, run_fleet_mission
from recon_opt.mission.loop import PATH_SEARCH_SETTINGS, MissionConfig, run_mission
from recon_opt.models import RoundStatus
from recon_opt.models.sensor import Sensing, Sensor
from recon_opt.world.seabed import random_seabed
from recon_opt.world.terrain import random_mined_seabed

PLANNED_ROUNDS_ONLY: list[tuple[str, Any]] = [
    ("planner", "heuristic"),
    ("time_limit", 5.0),
    ("iterations", 100),
    ("lam", 0.5),
    ("beta", 2.0),
    ("confidence", 0.5),
    ("threads", 2),
    ("gap_tolerance", 0.01),
    ("barrier_first", False),
    ("objective", "mf"),
    ("horizon_m", 3000.0),
    ("replan", "better"),
    ("phase3_order", "nearer-end"),
    ("anchor_spacing_m", 200.0),
    ("barrier_route", "nearest"),
    ("barrier_weigh", "odds"),
    ("confidence_learning", 1.0),
    ("barrier_check", False),
]


def test_every_setting_keeps_the_path_search_or_asks_for_planned_rounds() -> None:
    """The table below names every setting that, away from its default, asks for planned
    rounds."""
    names = {f.name for f in fields(MissionConfig)}
    assert names == PATH_SEARCH_SETTINGS | {name for name, _ in PLANNED_ROUNDS_ONLY}


@pytest.mark.parametrize(("name", "value"), PLANNED_ROUNDS_ONLY)
def test_a_setting_of_the_planned_rounds_asks_for_them(name: str, value: Any) -> None:
    """A setting of the planned rounds (or the barrier check off, the paper's literal loop),
    away from its default, flies them, and is named as what asks for them."""
    assert MissionConfig().flies_paths()
    config = MissionConfig(**{name: value})
    assert not config.flies_paths()
    assert config.planned_round_settings() == [f"{name}={value!r}"]


@pytest.mark.parametrize(
    ("settings", "one_look_decides", "paths"),
    [
        ({}, True, True),
        ({}, False, False),
        ({"search": "plan"}, True, False),
        ({"search": "paths"}, False, True),
        ({"endurance_m": 30_000.0, "seed": 4, "leg_stop": "end"}, True, True),
        ({"sonar_range_m": 100.0, "phase1": "none"}, True, True),
    ],
)
def test_what_auto_flies(settings: dict[str, Any], one_look_decides: bool, paths: bool) -> None:
    """The path search's own settings keep it; a sonar that errs or ``plan`` does not."""
    assert MissionConfig(**settings).flies_paths(one_look_decides) is paths


def test_the_default_mission_is_the_path_search() -> None:
    """A default mission's rounds are path attempts and barrier checks, the method ``paths``."""
    log = run_mission(random_seabed(16, 0.55, 1.0, seed=2), MissionConfig(seed=2))
    assert log.method == "paths+barrier"
    assert {r.status for r in log.rounds} <= {RoundStatus.PATH, RoundStatus.BARRIER}


def test_a_sonar_that_errs_flies_planned_rounds() -> None:
    """In the general world with an imperfect sensor the default is planned rounds."""
    from recon_opt.mission.general import run_general_mission

    rho = (0.02,) * 4
    truth = random_mined_seabed(12, (0.5, 0.2, 0.1, 0.2), 2.0, 3, mine_density=rho)
    log = run_general_mission(truth, Sensing(Sensor.default(), rho), MissionConfig(seed=3))
    assert not log.method.startswith("paths")


def test_a_fleet_flies_planned_rounds_by_default() -> None:
    """A fleet plans its rounds as a team: the default search is no obstacle."""
    log = run_fleet_mission(random_seabed(10, seed=1), FleetConfig.identical(2), MissionConfig())
    assert log.outcome is not None


@pytest.mark.parametrize(
    ("argv", "method"),
    [
        ([], "(paths+barrier)"),
        (["--planner", "auto"], "(auto+barrier)"),
        (["--confidence", "0.5"], "(auto+barrier)"),
        (["--search", "plan"], "(auto+barrier)"),
        (["--no-barrier-check"], "(auto)"),
    ],
)
def test_the_command_line_names_the_search_flown(
    argv: list[str], method: str, capsys: pytest.CaptureFixture[str]
) -> None:
    """Naming a planner, or an option only planned rounds take, flies planned rounds; the
    summary names what flew."""
    assert main(["mission", "--n", "12", "--seed", "2", *argv]) == 0
    assert method in capsys.readouterr().out


def test_a_path_search_of_checks_alone_counts_them(capsys: pytest.CaptureFixture[str]) -> None:
    """A path-search mission decided by barrier checks alone says so, not "planned"."""
    assert main(["mission", "--seed", "2"]) == 0
    out = capsys.readouterr().out
    assert "(paths+barrier)" in out
    assert "planned" not in out.split("rounds", 1)[1].splitlines()[0]
