"""Team orienteering: several vehicles, every set counted once over their paths.

Optima are checked against brute force over every combination of paths
(``tests/brute.py``), plans against ``check_plan``, and the reader and the
problem against bad input.
"""

from __future__ import annotations

import json
import math
import re
from pathlib import Path

import numpy as np
import pytest

from recon_opt.cli import main
from recon_opt.formats.benchmarks import read_top
from recon_opt.models import EndRule, Objective, OrienteeringProblem, ReconInputError, Vehicle
from recon_opt.solver.objectives import PlanError, check_plan, plan_length, plan_value
from recon_opt.solver.orienteering import solve
from recon_opt.solver.team_model import TeamModel
from recon_opt.solver.team_moves import TeamNeighbourhood, TeamRoutes, construct_team
from tests import paths
from tests.brute import brute_force_team
from tests.marks import fast_first

DATA = paths.DATA / "team_orienteering"


def _points(rng: np.random.Generator, n: int) -> np.ndarray:
    xy = rng.uniform(0, 10, (n, 2))
    return np.sqrt(((xy[:, None] - xy[None]) ** 2).sum(-1))


def random_team(seed: int, k: int, kind: str) -> OrienteeringProblem:
    """A small team problem: ``kind`` says how its vehicles start and end."""
    rng = np.random.default_rng(seed)
    n = 7 if k == 2 else 6
    d = _points(rng, n)
    prizes = rng.integers(1, 10, n).astype(float)
    alpha = 0.0
    if kind == "coverage":  # sets shared by several nodes, and a length term
        covers = tuple(
            tuple(sorted({int(i % 4), int(rng.integers(0, 4))})) if i else () for i in range(n)
        )
        base = OrienteeringProblem(d, 0, covers, rng.integers(1, 9, 4).astype(float), alpha=0.3)
    else:
        prizes[0] = prizes[n - 1] = 0.0
        base = OrienteeringProblem.from_node_prizes(d, prizes, alpha=alpha)
    budget = float(rng.uniform(8, 16))
    if kind in ("fixed", "coverage"):
        vehicles = [Vehicle(0, EndRule.FIXED, n - 1, budget)] * k
    elif kind == "free":
        vehicles = [Vehicle(0, EndRule.FREE, None, budget)] * k
    elif kind == "closed":
        vehicles = [Vehicle(0, EndRule.CLOSED, None, budget)] * k
    else:  # mixed: own starts, ends and budgets
        ends = [EndRule.FIXED, EndRule.FREE, EndRule.CLOSED]
        vehicles = [
            Vehicle(
                j,
                ends[j % 3],
                n - 1 if ends[j % 3] is EndRule.FIXED else None,
                float(rng.uniform(5, 14)),
                f"auv{j}",
            )
            for j in range(k)
        ]
    return OrienteeringProblem.team(base, vehicles)


CASES = [
    (seed, k, kind)
    for k in (2, 3)
    for kind in ("fixed", "free", "closed", "mixed", "coverage")
    for seed in range(3)
]


@pytest.mark.parametrize(("seed", "k", "kind"), fast_first(CASES, 5))
def test_team_optimum_against_brute_force(seed: int, k: int, kind: str) -> None:
    problem = random_team(seed, k, kind)
    best, plan = brute_force_team(problem)
    assert plan is not None
    check_plan(problem, plan)
    r = solve(problem, "auto", time_limit=20)
    assert r.status.value == "OPTIMAL", r.message
    assert len(r.paths) == k
    assert r.path == r.paths[0]
    check_plan(problem, [list(p) for p in r.paths])
    assert r.objective == pytest.approx(plan_value(problem, [list(p) for p in r.paths]))
    assert r.objective == pytest.approx(best, abs=1e-6)
    assert r.bound >= best - 1e-6
    assert r.length == pytest.approx(plan_length(problem, [list(p) for p in r.paths]))


@pytest.mark.parametrize(("seed", "k", "kind"), fast_first(CASES[::3], 4))
def test_team_heuristic_plans_are_plans_and_bounds_are_bounds(seed: int, k: int, kind: str) -> None:
    problem = random_team(seed, k, kind)
    best, _ = brute_force_team(problem)
    r = solve(problem, "heuristic", time_limit=5, iterations=50)
    check_plan(problem, [list(p) for p in r.paths])
    assert r.objective <= best + 1e-6
    assert r.bound >= best - 1e-6


@pytest.mark.parametrize(("seed", "k", "kind"), fast_first(CASES, 5))
def test_team_perturbations_keep_plans(seed: int, k: int, kind: str) -> None:
    """A perturbation (stretches removed, a random node put in, repair) and its descent
    leave a plan: no node but the starts and ends on two routes, every budget kept."""
    problem = random_team(seed, k, kind)
    space = TeamNeighbourhood(TeamRoutes(problem))
    rng = np.random.default_rng(seed)
    team = space.descend(construct_team(space.routes), lambda: False)
    for _ in range(30):
        team = space.descend(space.perturb(team, rng), lambda: False)
        plan = space.plan(team)
        check_plan(problem, plan)
        assert space.value(team) == pytest.approx(plan_value(problem, plan))


def test_model_columns_and_plans_round_trip() -> None:
    problem = random_team(1, 3, "mixed")
    _, plan = brute_force_team(problem)
    assert plan is not None
    model = TeamModel(problem)
    try:
        again = model.plan_from(model.columns_of(plan))
    finally:
        model.close()
    assert plan_value(problem, again) == pytest.approx(plan_value(problem, plan))
    check_plan(problem, again)


def test_one_vehicle_has_one_path() -> None:
    p = OrienteeringProblem.from_node_prizes([[0, 2, 2], [2, 0, 3], [2, 3, 0]], [0, 4, 5], budget=4)
    r = solve(p, "mip", time_limit=5)
    assert r.paths == (r.path,) == ((0, 2),)
    one = OrienteeringProblem.team(p, [Vehicle(0, budget=4)])
    assert (one.vehicles, one.n_vehicles, one.budget, one.start) == ((), 1, 4, 0)


def test_a_chao_top_instance_is_solved_and_proven() -> None:
    """p2.2.a: 21 points, 2 vehicles, budget 7.5; its optimum 90 is published (Boussier,
    Feillet & Gendreau 2007) and proven here."""
    problem = read_top(DATA / "p2.2.a.txt")
    assert (problem.n_nodes, problem.n_vehicles, problem.budget) == (21, 2, 7.5)
    r = solve(problem, "auto", time_limit=20)
    assert (r.status.value, r.objective) == ("OPTIMAL", 90.0)
    for path in r.paths:
        assert path[0] == 0
        assert path[-1] == 20


def test_solve_json_prints_one_path_per_vehicle(capsys: pytest.CaptureFixture[str]) -> None:
    args = ["solve", str(DATA / "p2.2.a.txt"), "--format", "top", "--time-limit", "20", "--json"]
    assert main(args) == 0
    out = json.loads(capsys.readouterr().out)
    assert len(out["paths"]) == 2
    assert out["objective"] == 90.0
    assert all(p[0] == 0 and p[-1] == 20 for p in out["paths"])
    assert out["path"] == out["paths"][0]
    assert main(args[:-1]) == 0
    text = capsys.readouterr().out
    assert "vehicle 0" in text
    assert "vehicle 1" in text


def test_the_op_reader_says_to_read_a_top_file_as_top(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["solve", str(DATA / "p2.2.a.txt"), "--time-limit", "1"]) == 2
    assert "--format top" in capsys.readouterr().err


def _base() -> OrienteeringProblem:
    return OrienteeringProblem.from_node_prizes(
        np.ones((4, 4)) - np.eye(4), [0, 3, 4, 0], budget=3, end=EndRule.FIXED, end_node=3
    )


BAD_TEAMS = [
    ([Vehicle(0, budget=1), Vehicle(7, budget=1)], "vehicle 1 (1): start 7 is not a node"),
    ([Vehicle(0, budget=1), Vehicle(0, budget=-2)], "budget must be finite and >= 0"),
    ([Vehicle(0), Vehicle(0, EndRule.FIXED)], "end node None is not a node"),
    ([Vehicle(0), Vehicle(1, EndRule.FREE, 2)], "end_node is only for a FIXED end"),
    ([Vehicle(0), "auv"], "vehicles[1] must be a Vehicle"),
    ([], "a team needs at least one vehicle"),
]


@pytest.mark.parametrize(("vehicles", "message"), BAD_TEAMS)
def test_bad_teams_are_refused(vehicles: list[Vehicle], message: str) -> None:
    with pytest.raises(ReconInputError, match=re.escape(message)):
        OrienteeringProblem.team(_base(), vehicles)


def test_a_team_is_planned_on_coverage() -> None:
    team = OrienteeringProblem.team(_base(), [Vehicle(0), Vehicle(1)])
    with pytest.raises(ReconInputError, match="coverage objective, not mf"):
        solve(team, objective=Objective.MF)


BAD_PLANS = [
    ([[0, 1, 3]], "1 paths for a team of 2 vehicles"),
    ([[0, 1, 3], [0, 1, 3]], "node 1 is visited by vehicles 0 and 1"),
    ([[0, 1, 2, 3], [0, 3]], "vehicle 0: the path is 3.000000 long, over the budget 2"),
    ([[0, 3], [1, 3]], "vehicle 1: the path starts at 1, not at the start 0"),
    ([[0, 1, 3], [0, 2]], "vehicle 1: the path ends at 2, not at the end node 3"),
]


@pytest.mark.parametrize(("plan", "message"), BAD_PLANS)
def test_bad_plans_are_named(plan: list[list[int]], message: str) -> None:
    team = OrienteeringProblem.team(_base(), [Vehicle(0, EndRule.FIXED, 3, 2.0)] * 2)
    with pytest.raises(PlanError, match=message):
        check_plan(team, plan)


BAD_TOP = [
    ("m 2\ntmax 5\n0 0 0\n1 1 0\n", "line 1: expected 'n <number>'"),
    ("n 2\ntmax 5\n0 0 0\n1 1 0\n", "line 2: expected 'm <number>'"),
    ("n 2\nm 2\n0 0 0\n1 1 0\n", "line 3: expected 'tmax <number>'"),
    ("n 3\nm 2\ntmax 5\n0 0 0\n1 1 0\n", "n = 3 points announced, 2 given"),
    ("n 2\nm 0\ntmax 5\n0 0 0\n1 1 0\n", "m must be a whole number >= 1, got 0"),
    ("n 2\nm 2\ntmax -1\n0 0 0\n1 1 0\n", "tmax must be >= 0"),
    ("n 2\nm 2\ntmax x\n0 0 0\n1 1 0\n", "line 3: 'x' is not a number"),
    ("n 2\nm 2\ntmax 5\n0 0 0\n1 1\n", "line 5: expected 'x y score'"),
    ("n 1.5\nm 2\ntmax 5\n0 0 0\n1 1 0\n", "n must be a whole number >= 2"),
]


@pytest.mark.parametrize(("text", "message"), BAD_TOP)
def test_bad_top_files_are_named(tmp_path: Path, text: str, message: str) -> None:
    f = tmp_path / "bad.txt"
    f.write_text(text)
    with pytest.raises(ReconInputError, match=message):
        read_top(f)


def test_unused_vehicles_stay_put() -> None:
    """Four vehicles and one customer within reach: three take the direct arc."""
    d = _points(np.random.default_rng(4), 4)
    base = OrienteeringProblem.from_node_prizes(d, [0, 5, 0, 0])
    reach = d[0, 1] + d[1, 3]
    team = OrienteeringProblem.team(base, [Vehicle(0, EndRule.FIXED, 3, reach)] * 4)
    r = solve(team, "auto", time_limit=5)
    assert r.objective == 5.0
    assert r.status.value == "OPTIMAL"
    assert sorted(map(len, r.paths)) == [2, 2, 2, 3]
    assert math.isclose(r.length, reach + 3 * d[0, 3])


@pytest.mark.slow
def test_ctrl_c_stops_a_team_solve(tmp_path: Path) -> None:
    """SIGINT two seconds into a 30-second team solve of 80 points: exit 130 within the
    interrupt tests' time, status INTERRUPTED with one checked path per vehicle and a bound
    that is a bound (or null)."""
    from tests.cli.test_interrupts import STOP_WITHIN_S, interrupt_once

    rng = np.random.default_rng(11)
    xy = rng.uniform(0, 100, (80, 2))
    lines = ["n 80", "m 3", "tmax 90"]
    lines += [
        f"{x:.3f}\t{y:.3f}\t{0 if i in (0, 79) else rng.integers(1, 30)}"
        for i, (x, y) in enumerate(xy)
    ]
    (tmp_path / "team.txt").write_text("\n".join(lines) + "\n")
    argv = ["solve", "team.txt", "--format", "top", "--time-limit", "30", "--json"]
    code, out, err, took = interrupt_once(argv, 2.0, tmp_path)
    assert code == 130, err
    assert "Traceback" not in err
    assert took <= STOP_WITHIN_S
    doc = json.loads(out)
    assert doc["status"] == "INTERRUPTED"
    assert len(doc["paths"]) == 3
    problem = read_top(tmp_path / "team.txt")
    check_plan(problem, doc["paths"])
    assert doc["bound"] is None or doc["bound"] >= doc["objective"]
