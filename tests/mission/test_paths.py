"""The path search (``search="paths"``): right outcomes, attempts that are corridors and fly as
valued, the barrier check beside them, the log and replay, and the settings it refuses."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from recon_opt.cli import main
from recon_opt.mission.loop import MissionConfig, run_mission
from recon_opt.mission.paths import attempts_of, fly_attempt, path_corridor, path_step, plan_attempt
from recon_opt.mission.vehicle import AUV
from recon_opt.models import Outcome, Phase, ReconInputError, RoundStatus
from recon_opt.world.chained_chance import ChainedChance
from recon_opt.world.corridors import flat_corridor_exists
from recon_opt.world.flat_chance import flat_chance
from recon_opt.world.seabed import random_seabed
from recon_opt.world.survey import cells_along, lawnmower_route
from tests.conftest import knowledge_from_text, mission_refusal
from tests.marks import fast_first

PATHS = MissionConfig(search="paths")
RHO = (0.02, 0.02, 0.02, 0.02)

SEABEDS = [
    (n, flat, corr, seed)
    for n, flat, corr in ((12, 0.5, 1.0), (16, 0.6, 2.0), (20, 0.55, 1.0), (20, 0.45, 3.0))
    for seed in range(5)
]


@pytest.mark.parametrize(("n", "flat", "corr", "seed"), fast_first(SEABEDS, 6))
def test_the_path_search_reaches_the_right_outcome(
    n: int, flat: float, corr: float, seed: int
) -> None:
    """Corridor or no passage as the truth says (the mission's audit), a confirmed corridor
    flown whole, every round a path attempt or a barrier check."""
    sb = random_seabed(n, flat, corr, seed)
    log = run_mission(sb, MissionConfig(search="paths", seed=seed))
    assert (log.outcome is Outcome.CORRIDOR) == flat_corridor_exists(sb)
    assert {r.status for r in log.rounds} <= {RoundStatus.PATH, RoundStatus.BARRIER}
    assert log.method == "paths+barrier"
    assert log.phase3_attempts == sum(r.status is RoundStatus.PATH for r in log.rounds)
    if log.outcome is Outcome.CORRIDOR:
        flown = {c for leg in log.legs for c in cells_along([leg.start, leg.end])}
        assert set(log.corridor_cells) <= flown


def _after_lawnmower(seed: int, flat: float = 0.6, corr: float = 1.0) -> AUV:
    v = AUV(random_seabed(20, flat, corr, seed), 1e6)
    v.fly_route(lawnmower_route(20)[1:], Phase.SURVEY)
    return v


@pytest.mark.parametrize("seed", range(4))
def test_an_attempt_flies_as_valued(seed: int) -> None:
    """The attempt chosen is a corridor from side to side, its way the one of fewest expected
    metres; flying it goes as far as its route up to the leg that first observes a complex
    corridor cell (all of it when none is), as its value counts it."""
    v = _after_lawnmower(seed)
    chained = ChainedChance(v.knowledge)
    chance = flat_chance(v.knowledge, chained.length)
    best = plan_attempt(v.knowledge, v.pos, chance, chained, v.swath)
    assert best is not None
    corridor = best.corridor
    assert {corridor.vertices[0][1], corridor.vertices[-1][1]} == {0, 19}
    ways = attempts_of(corridor, v.knowledge, v.pos, chained, v.swath)
    assert min(ways, key=lambda a: a.expected_m) == best
    cells, truth = set(corridor.cells), v.seabed.flat
    flown, here = 0.0, v.pos
    for target in best.route:
        flown += math.dist(here, target) * v.seabed.cell_m
        seen = cells_along([here, target], v.swath)
        here = target
        if any(c in cells and not truth[c] for c in seen):
            break
    start = v.distance
    fly_attempt(v, best)
    assert v.distance - start == pytest.approx(flown)


def test_a_cheap_barrier_is_checked_before_a_path() -> None:
    """One unknown cell closes a wall of complex cells, and the vehicle is beside it: checking
    it costs one leg per chance of holding, the corridor through it the whole row per chance of
    confirming; the barrier is checked."""
    k = knowledge_from_text(
        """
        ..#..
        ..#..
        ..?..
        ..#..
        ..#..
        """
    )
    step = path_step(k, (2, 1), None, barrier_check=True)
    assert step.proof is not None
    assert step.proof.barrier == ((2, 2),)
    assert path_step(k, (2, 1), None, barrier_check=False).attempt is not None


def test_a_known_corridor_is_flown_whole() -> None:
    """A path of known flat cells is the corridor: a round flies it and confirms it."""
    k = knowledge_from_text("....\n####\n????\n????")
    corridor = path_corridor([(0, c) for c in range(4)], k)
    assert corridor.vertices == ((0, 0), (0, 3))
    assert corridor.known_flat_fraction == 1.0


def test_missions_repeat_and_replay(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """The same seed flies the same mission; the log records the search and flies again."""
    sb = random_seabed(16, 0.55, 1.0, 0)
    a, b = run_mission(sb, PATHS), run_mission(sb, PATHS)
    assert a.legs == b.legs
    assert len(a.rounds) > 1
    assert [(r.status, r.plan, r.note) for r in a.rounds] == [
        (r.status, r.plan, r.note) for r in b.rounds
    ]
    log = tmp_path / "paths.json"
    argv = ["mission", "--n", "16", "--flat", "0.55", "--corr", "1", "--seed", "0"]
    assert main([*argv, "--search", "paths", "--log", str(log)]) == 0
    err = capsys.readouterr().err
    assert "path attempt:" in err
    assert main(["mission", "--replay", str(log)]) == 0


def test_logs_without_the_search_replay_with_planning() -> None:
    """A log written before the search was a setting flew planned rounds: it replays so."""
    from recon_opt.options.replay import PREDATED_SETTINGS

    assert PREDATED_SETTINGS["search"] == "plan"


BAD_ARGV = [
    (["--search", "dijkstra"], "invalid choice: 'dijkstra'"),
    (["--search", "paths", "--baseline", "full"], "--search paths cannot be given with --baseline"),
    (["--search", "paths", "--planner", "mip"], "--search paths cannot be given with --planner"),
    (["--search", "paths", "--objective", "mf"], "--search paths cannot be given with --objective"),
    (
        ["--search", "paths", "--vehicles", "2", "--max-risk", "0.05"],
        "--search paths cannot be given with a fleet in the general world",
    ),
]


@pytest.mark.parametrize(("argv", "message"), BAD_ARGV)
def test_bad_options_exit_2(
    argv: list[str], message: str, capsys: pytest.CaptureFixture[str]
) -> None:
    """A search not in the list, or the path search with what it does not fly: exit 2, one
    line, no traceback."""
    err = mission_refusal(argv, capsys)
    assert message in err
    assert len(err.strip().splitlines()) == 1


@pytest.mark.parametrize(
    ("settings", "message"),
    [
        ({"search": "path"}, "search must be one of auto, plan, paths, got 'path'"),
        ({"search": None}, "search must be one of auto, plan, paths, got None"),
        ({"search": "paths", "planner": "mip"}, "the path search plans no rounds: planner 'auto'"),
        ({"search": "paths", "objective": "mf"}, "and objective 'coverage', got 'auto' and 'mf'"),
    ],
)
def test_bad_settings_are_refused(settings: dict[str, object], message: str) -> None:
    """A search not in the list."""
    with pytest.raises(ReconInputError) as info:
        MissionConfig(**settings)  # type: ignore[arg-type]
    assert message in str(info.value)


@pytest.mark.parametrize("seed", range(3))
def test_the_general_world_flies_the_path_search(seed: int) -> None:
    """The general world's loop is the same flight: with the path search an accepted
    corridor's risk is within r* and every corridor cell was seen, as the mission's own audit
    of its risks checks."""
    from recon_opt.mission.general import run_general_mission
    from recon_opt.models.sensor import Sensing, Sensor
    from recon_opt.world.terrain import random_mined_seabed

    truth = random_mined_seabed(16, (0.45, 0.25, 0.15, 0.15), 2.0, seed, mine_density=RHO)
    sensing = Sensing(Sensor.default(), RHO, 0.08)
    log = run_general_mission(truth, sensing, MissionConfig(seed=seed, search="paths"))
    assert log.outcome in (Outcome.CORRIDOR, Outcome.NO_PASSAGE, Outcome.ENDURANCE)
    assert log.risk is not None
    if log.outcome is Outcome.CORRIDOR:
        assert log.risk.risk is not None
        assert log.risk.risk <= sensing.max_risk


@pytest.mark.parametrize(("seed", "leg_stop"), [(2, "end"), (3, "find")])
def test_a_proof_stands_when_cells_off_the_barrier_reopen(seed: int, leg_stop: str) -> None:
    """Blocked cells the neighbours' prior has made clearable are undecided again before a
    proof; where the cells still blocked separate the sides, no passage is proven (the path
    search has no path to attempt there) and the mission ends right."""
    from recon_opt.mission.general import run_general_mission
    from recon_opt.models.sensor import Sensing, Sensor
    from recon_opt.world.terrain import random_mined_seabed

    rho = (0.02, 0.02, 0.02, 0.02)
    truth = random_mined_seabed(20, (0.3, 0.2, 0.2, 0.3), 2.0, seed, mine_density=rho)
    sensing = Sensing(Sensor.default(), rho, 0.05)
    cfg = MissionConfig(seed=seed, search="paths", leg_stop=leg_stop)
    log = run_general_mission(truth, sensing, cfg)
    assert log.outcome is Outcome.NO_PASSAGE


def test_a_corridor_without_unknown_cells_is_not_probed() -> None:
    """With nothing to probe, only the two ways along are offered."""
    k = knowledge_from_text("....\n####\n????\n????")
    corridor = path_corridor([(0, c) for c in range(4)], k)
    ways = attempts_of(corridor, k, (3, 0), ChainedChance(k))
    assert len(ways) == 2
    assert all(w.probes == 0 and w.route for w in ways)
