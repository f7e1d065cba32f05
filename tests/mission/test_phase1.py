"""Phase 1 as a setting (``phase1``): with ``none`` the path search starts at the launch, its
missions are right and repeat, the oracles fly the same (the certified bound stays a bound),
logs replay it, and what flies planned rounds refuses it; ``auto`` (the default) flies none
before the path search and the lawnmower before planned rounds."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from recon_opt.cli import main
from recon_opt.fleet.flight import FleetConfig, run_fleet_mission
from recon_opt.mission.baselines import run_baseline
from recon_opt.mission.certify import certify
from recon_opt.mission.loop import MissionConfig, run_mission
from recon_opt.models import Outcome, Phase, ReconInputError
from recon_opt.world.corridors import flat_corridor_exists
from recon_opt.world.seabed import random_seabed
from recon_opt.world.survey import phase1_route
from tests.conftest import mission_refusal
from tests.marks import fast_first

NONE = MissionConfig(phase1="none")
SEABEDS = [
    (n, f, c, s) for n, f, c in ((12, 0.5, 1.0), (20, 0.55, 2.0), (20, 0.6, 1.0)) for s in range(4)
]


@pytest.mark.parametrize(("n", "flat", "corr", "seed"), fast_first(SEABEDS, 4))
def test_no_phase1_flies_from_the_launch_to_the_right_outcome(
    n: int, flat: float, corr: float, seed: int
) -> None:
    """No survey leg; the first leg leaves the launch cell; the audited outcome is the truth's;
    the same mission twice; never shorter than the certified bound of the same phase 1."""
    sb = random_seabed(n, flat, corr, seed)
    cfg = MissionConfig(seed=seed, phase1="none")
    log = run_mission(sb, cfg)
    assert log.outcome is (Outcome.CORRIDOR if flat_corridor_exists(sb) else Outcome.NO_PASSAGE)
    assert all(leg.phase is not Phase.SURVEY for leg in log.legs)
    assert log.legs[0].start == (0, 0)
    assert run_mission(sb, cfg).legs == log.legs
    bound = certify(sb, phase1="none").bound_distance_m
    assert log.distance_m >= bound - 1e-6


@pytest.mark.parametrize("kind", ["oracle", "certify"])
def test_the_oracles_fly_the_same_phase1(kind: str) -> None:
    """Without phase 1 an oracle flies no survey leg and no more than with the lawnmower."""
    sb = random_seabed(16, 0.55, 2.0, 3)
    none = run_baseline(sb, kind, phase1="none")
    lawnmower = run_baseline(sb, kind)
    assert all(leg.phase is not Phase.SURVEY for leg in none.legs)
    assert any(leg.phase is Phase.SURVEY for leg in lawnmower.legs)
    assert none.distance_m < lawnmower.distance_m
    assert none.outcome is lawnmower.outcome


def test_the_certified_bound_without_phase1_is_at_most_its_route() -> None:
    """The bound from the launch is below the route it certifies with, on seabeds with and
    without a corridor, and phase 1 adds nothing to it."""
    for seed in range(6):
        sb = random_seabed(12, (0.45, 0.65)[seed % 2], 1.0, seed)
        c = certify(sb, phase1="none")
        assert c.phase1_m == 0.0
        assert c.bound_m <= c.route_m + 1e-6
        assert c.route[0] == (0, 0)


def test_phase1_route() -> None:
    assert phase1_route(20) == ((0, 0), (19, 0), (19, 10), (0, 10), (0, 19), (19, 19))
    assert phase1_route(20, phase1="none") == ((0, 0),)


@pytest.mark.parametrize(
    ("settings", "message"),
    [
        ({"phase1": "grid"}, "phase1 must be one of auto, lawnmower, none, got 'grid'"),
        ({"phase1": None}, "phase1 must be one of auto, lawnmower, none, got None"),
        ({"phase1": "none", "search": "plan"}, "phase 1 'none' is flown by the path search"),
    ],
)
def test_bad_settings_are_refused(settings: dict[str, object], message: str) -> None:
    with pytest.raises(ReconInputError) as info:
        MissionConfig(**settings)  # type: ignore[arg-type]
    assert message in str(info.value)


@pytest.mark.parametrize(
    ("settings", "named"),
    [
        ({"planner": "heuristic"}, "planner='heuristic'"),
        ({"confidence": 0.5}, "confidence=0.5"),
        ({"threads": 2, "time_limit": 5.0}, "time_limit=5.0, threads=2"),
        ({"barrier_check": False}, "barrier_check=False"),
    ],
)
def test_settings_that_ask_for_planned_rounds_refuse_it(
    settings: dict[str, object], named: str
) -> None:
    """Refused as the config is made, the settings named."""
    with pytest.raises(ReconInputError) as info:
        MissionConfig(phase1="none", **settings)  # type: ignore[arg-type]
    assert "phase 1 'none' is flown by the path search, and these settings ask" in str(info.value)
    assert named in str(info.value)


def test_a_sonar_that_errs_refuses_it() -> None:
    """In the general world with an imperfect sensor, planned rounds: refused as it flies."""
    from recon_opt.mission.general import run_general_mission
    from recon_opt.models.sensor import Sensing, Sensor
    from recon_opt.world.terrain import random_mined_seabed

    rho = (0.02,) * 4
    truth = random_mined_seabed(12, (0.5, 0.2, 0.1, 0.2), 2.0, 3, mine_density=rho)
    for cfg in (NONE, MissionConfig(phase1="none", search="paths")):
        with pytest.raises(ReconInputError, match="a sonar that errs flies the lawnmower first"):
            run_general_mission(truth, Sensing(Sensor.default(), rho), cfg)


def test_a_fleet_flies_it_with_the_path_search() -> None:
    """A fleet flies no lawnmower before its path search; team rounds need the columns."""
    log = run_fleet_mission(random_seabed(10, seed=1), FleetConfig.identical(2), NONE)
    assert log.method.startswith("paths")
    assert all(leg.phase is not Phase.SURVEY for v in log.vehicles for leg in v.legs)


BAD_ARGV = [
    (["--phase1", "grid"], "invalid choice: 'grid'"),
    (["--phase1", "none", "--search", "plan"], "--phase1 none cannot be given with --search plan"),
    (["--phase1", "none", "--planner", "auto"], "--phase1 none cannot be given with --planner"),
    (["--phase1", "none", "--objective", "mf"], "--phase1 none cannot be given with --objective"),
    (
        ["--phase1", "none", "--time-limit", "5"],
        "these settings ask for planned rounds: time_limit",
    ),
    (["--phase1", "none", "--sensor", "default"], "a sonar that errs flies the lawnmower first"),
]


@pytest.mark.parametrize(("argv", "message"), BAD_ARGV)
def test_bad_options_exit_2(
    argv: list[str], message: str, capsys: pytest.CaptureFixture[str]
) -> None:
    assert message in mission_refusal(argv, capsys)


def test_the_command_line_compares_with_the_oracles_of_its_phase1(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """The summary's oracle and bound fly no lawnmower; the log records phase 1 and flies
    again; a baseline takes it too."""
    log = tmp_path / "none.json"
    argv = ["mission", "--n", "12", "--seed", "3", "--phase1", "none"]
    assert main([*argv, "--log", str(log)]) == 0
    out = capsys.readouterr().out
    oracle = run_baseline(random_seabed(12, seed=3), "oracle", phase1="none")
    assert f"the oracle's {oracle.distance_m / 1000:.1f} km" in out
    doc = json.loads(log.read_text())
    assert doc["replay"]["phase1"] == "none"
    assert doc["replay"]["config"]["phase1"] == "none"
    assert main(["mission", "--replay", str(log)]) == 0
    assert "the same outcome, distance and corridor" in capsys.readouterr().out
    baseline = ["--baseline", "oracle", "--json"]
    assert main([*argv, *baseline]) == 0
    assert json.loads(capsys.readouterr().out)["distance_m"] == pytest.approx(oracle.distance_m)


def test_logs_without_phase1_replay_with_the_lawnmower() -> None:
    from recon_opt.options.replay import PREDATED_SETTINGS

    assert PREDATED_SETTINGS["phase1"] == "lawnmower"


def test_the_general_world_special_case_flies_it_leg_for_leg() -> None:
    """Two classes and a perfect sensor without phase 1: the two-class mission, leg for leg."""
    from recon_opt.mission.general import run_general_mission
    from recon_opt.models.sensor import Sensing
    from recon_opt.world.terrain import random_mined_seabed

    truth = random_mined_seabed(16, (0.55, 0.0, 0.0, 0.45), 1.0, 4)
    cfg = MissionConfig(seed=4, phase1="none")
    general = run_general_mission(truth, Sensing(), cfg)
    assert general.legs == run_mission(random_seabed(16, 0.55, 1.0, 4), cfg).legs


@pytest.mark.parametrize(
    ("settings", "one_look_decides", "flown"),
    [
        ({}, True, "none"),
        ({"search": "paths"}, True, "none"),
        ({}, False, "lawnmower"),
        ({"search": "paths"}, False, "lawnmower"),
        ({"search": "plan"}, True, "lawnmower"),
        ({"planner": "heuristic"}, True, "lawnmower"),
        ({"barrier_check": False}, True, "lawnmower"),
        ({"phase1": "lawnmower"}, True, "lawnmower"),
        ({"phase1": "none"}, True, "none"),
    ],
)
def test_auto_flies_the_phase1_its_search_needs(
    settings: dict[str, object], one_look_decides: bool, flown: str
) -> None:
    """Nothing before the path search where one look decides a cell; the lawnmower before
    planned rounds and before a sonar that errs."""
    cfg = MissionConfig(**settings)  # type: ignore[arg-type]
    assert cfg.flown_phase1(one_look_decides) == flown


def test_the_default_mission_flies_no_phase1_and_its_oracle_neither() -> None:
    """The default mission starts at the launch; its spec's oracles fly no lawnmower, nor do a
    fleet's of the path search; a baseline's and a fleet of team rounds' do."""
    from recon_opt.options.replay import MissionSpec

    sb = random_seabed(12, 0.55, 2.0, 5)
    log = run_mission(sb, MissionConfig(seed=5))
    assert log.legs == run_mission(sb, MissionConfig(seed=5, phase1="none")).legs
    assert MissionSpec(sb, MissionConfig()).flown_phase1 == "none"
    assert MissionSpec(sb, MissionConfig(search="plan")).flown_phase1 == "lawnmower"
    assert MissionSpec(sb, baseline="oracle").flown_phase1 == "lawnmower"
    fleet = MissionSpec(sb, MissionConfig(), fleet=FleetConfig.identical(2))
    assert fleet.flown_phase1 == "none"
    team = MissionSpec(sb, MissionConfig(search="plan"), fleet=FleetConfig.identical(2))
    assert team.flown_phase1 == "lawnmower"


def test_a_general_sonar_that_errs_flies_the_lawnmower_by_default() -> None:
    from recon_opt.mission.general import run_general_mission
    from recon_opt.models.sensor import Sensing, Sensor
    from recon_opt.world.terrain import random_mined_seabed

    rho = (0.02,) * 4
    truth = random_mined_seabed(12, (0.5, 0.2, 0.1, 0.2), 2.0, 3, mine_density=rho)
    log = run_general_mission(truth, Sensing(Sensor.default(), rho), MissionConfig(search="paths"))
    assert log.legs[0].phase is Phase.SURVEY


@pytest.mark.parametrize(
    ("argv", "flown"),
    [([], "none"), (["--search", "plan"], "lawnmower"), (["--phase1", "lawnmower"], "lawnmower")],
)
def test_the_json_and_the_log_say_which_phase1_flew(
    argv: list[str], flown: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    log = tmp_path / "m.json"
    assert main(["mission", "--n", "12", "--seed", "2", *argv, "--json", "--log", str(log)]) == 0
    assert json.loads(capsys.readouterr().out)["flown_phase1"] == flown
    assert json.loads(log.read_text())["flown_phase1"] == flown
