"""The expected objective (plans valued as they will be flown): its value against the sum
over where the plan is abandoned, the search's insertion gains against exact differences, the
search against brute force over every order, bad input, and a mission planned with it."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from recon_opt.cli import main
from recon_opt.mission.loop import MissionConfig, run_mission
from recon_opt.mission.proofs import FIXED_BARRIER_RULES
from recon_opt.models import EndRule, Objective, OrienteeringProblem, ReconInputError, Vehicle
from recon_opt.solver.objectives import coverage_value, expected_value, path_length
from recon_opt.solver.orienteering import solve
from recon_opt.solver.route import Routes
from recon_opt.world.seabed import random_seabed
from tests.marks import fast_first


def _problem(
    seed: int, n: int = 7, fixed: bool = False, budget: float | None = 4.0
) -> OrienteeringProblem:
    rng = np.random.default_rng(seed)
    pts = rng.random((n, 2)) * 3
    d = np.linalg.norm(pts[:, None] - pts[None], axis=2)
    covers = tuple(
        () if i == 0 else tuple(sorted(set(rng.integers(0, 5, size=2).tolist()))) for i in range(n)
    )
    end = dict(end=EndRule.FIXED, end_node=n - 1) if fixed else {}
    return OrienteeringProblem(
        d,
        0,
        covers,
        rng.random(5) * 3,
        alpha=0.5,
        budget=budget,
        objective="expected",
        abandon_chance=rng.random(n) * 0.6,
        **end,  # type: ignore[arg-type]
    )


def _by_outcomes(p: OrienteeringProblem, path: list[int]) -> float:
    """The expectation written out: over the node where the plan is abandoned (or none), its
    chance times what the plan flown to there is worth."""
    assert p.abandon_chance is not None
    total, reach = 0.0, 1.0
    for k in range(1, len(path) + 1):
        flown = path[:k]
        worth = coverage_value(p, flown) - p.alpha * path_length(p.distances, flown)
        stop = 1.0 if k == len(path) else float(p.abandon_chance[path[k - 1]]) if k > 1 else 0.0
        if k == len(path):
            total += reach * worth
        elif k > 1:
            total += reach * stop * worth
            reach *= 1.0 - stop
    return total


@pytest.mark.parametrize("seed", fast_first(range(20), 5))
def test_the_value_is_the_sum_over_where_the_plan_is_abandoned(seed: int) -> None:
    p = _problem(seed)
    rng = np.random.default_rng(seed)
    path = [0, *rng.permutation(np.arange(1, p.n_nodes))[: int(rng.integers(0, p.n_nodes))]]
    assert expected_value(p, [int(v) for v in path]) == pytest.approx(
        _by_outcomes(p, [int(v) for v in path])
    )


@pytest.mark.parametrize("fixed", [False, True])
@pytest.mark.parametrize("seed", fast_first(range(15), 4))
def test_insertions_and_removals_are_the_exact_differences(seed: int, fixed: bool) -> None:
    """Every insertion and removal the search weighs changes the value by what its gain or
    loss says."""
    p = _problem(seed, n=8, fixed=fixed, budget=None)
    routes = Routes(p)
    rng = np.random.default_rng(seed)
    inner = [
        int(v) for v in rng.permutation(np.arange(1, 7 if fixed else 8))[: int(rng.integers(0, 6))]
    ]
    nodes = [0, *inner, *([7] if fixed else [])]
    route = routes.route(nodes)
    assert routes.value(route) == pytest.approx(expected_value(p, nodes))
    cands = routes.outside(route)
    gains = routes.insertion_gains(route.nodes, route.counts, cands)
    gains -= p.alpha * routes.insertion_costs(route.nodes, cands)
    for r, j in itertools.product(range(gains.shape[0]), range(cands.size)):
        moved = [*nodes[: r + 1], int(cands[j]), *nodes[r + 1 :]]
        assert gains[r, j] == pytest.approx(expected_value(p, moved) - expected_value(p, nodes))
    losses = routes.removal_losses(route) - p.alpha * np.array(
        [0.0, *(routes.removal_saving(nodes, k) for k in range(1, len(nodes)))]
    )
    for k in routes.removable(route):
        rest = nodes[:k] + nodes[k + 1 :]
        assert losses[k] == pytest.approx(expected_value(p, nodes) - expected_value(p, rest))


def _brute_force(p: OrienteeringProblem, value) -> tuple[float, list[int]]:  # type: ignore[no-untyped-def]
    best: tuple[float, list[int]] = (-np.inf, [0])
    for k in range(p.n_nodes):
        for perm in itertools.permutations(range(1, p.n_nodes), k):
            path = [0, *perm]
            if path_length(p.distances, path) <= (p.budget or np.inf):
                best = max(best, (value(path), path))
    return best


@pytest.mark.slow
def test_the_search_against_brute_force_over_every_order() -> None:
    """On 24 rounds of 7 nodes the plans of ``heuristic`` and of ``auto`` (which stops after
    25 perturbations without a better plan) are worth what their exact value says, never more
    than the best order, and reach it (within the millionth the search ignores) on every one;
    on several of them the best plan by
    coverage is worth less in expectation (the objectives differ)."""
    reached, differ = 0, 0
    for seed in range(24):
        p = _problem(100 + seed)
        best, _ = _brute_force(p, lambda path, p=p: expected_value(p, path))
        for method in ("heuristic", "auto"):
            r = solve(p, method=method, seed=0, iterations=300)
            assert r.objective == pytest.approx(expected_value(p, list(r.path)))
            assert r.objective <= best + 1e-9
            assert r.bound == np.inf
            reached += r.objective >= best - 1e-6 * abs(best)
        _, by_coverage = _brute_force(
            p, lambda path, p=p: coverage_value(p, path) - p.alpha * path_length(p.distances, path)
        )
        differ += expected_value(p, by_coverage) < best - 1e-9
    assert reached == 48
    assert differ >= 5


@pytest.mark.parametrize(
    ("make", "message"),
    [
        (
            lambda: _problem(0).__class__(
                np.zeros((2, 2)), 0, ((), ()), np.ones(0), objective="expected"
            ),
            "needs abandon_chance per node",
        ),
        (lambda: _with(abandon_chance=np.array([0.0] * 6)), "abandon_chance has 6 entries for 7"),
        (lambda: _with(abandon_chance=np.array([0.0] * 6 + [1.5])), r"abandon_chance\[6\] = 1.5"),
        (lambda: _with(end=EndRule.CLOSED), "open paths, not closed tours"),
        (
            lambda: OrienteeringProblem.team(_problem(0), [Vehicle(0), Vehicle(0)]),
            "coverage objective",
        ),
        (lambda: solve(_problem(0), method="mip"), "the expected objective has no mip method"),
        (lambda: MissionConfig(objective="expected", planner="mip"), "auto or heuristic, not mip"),
        (
            lambda: OrienteeringProblem.from_recon(_round(), "expected"),
            "chance of being found flat, which a mission estimates",
        ),
    ],
)
def test_bad_input(make, message: str) -> None:  # type: ignore[no-untyped-def]
    with pytest.raises(ReconInputError, match=message):
        make()


def _round():  # type: ignore[no-untyped-def]
    from recon_opt.mission.loop import run_phase1

    return run_phase1(random_seabed(n=8, seed=0)).instance


def _with(**change: object) -> OrienteeringProblem:
    import dataclasses

    return dataclasses.replace(_problem(0), **change)  # type: ignore[arg-type]


def test_a_mission_planned_on_the_expected_objective(capsys: pytest.CaptureFixture[str]) -> None:
    sb = random_seabed(n=12, flat_fraction=0.55, seed=3)
    log = run_mission(sb, MissionConfig(objective="expected", time_limit=1.0))
    assert log.method == "auto+barrier+expected"
    assert log.outcome.value in ("corridor", "no_passage")
    assert main(["solve", "missing.json", "--objective", "expected"]) == 2
    assert "does not exist" in capsys.readouterr().err
    assert Objective.EXPECTED.value == "expected"


def test_a_receding_horizon_bounds_every_plan() -> None:
    """With a horizon each round's plan is at most that long (but the fallback of a round
    whose plan is worth less than its distance: the best reward per metre, wherever it is);
    the mission still decides."""
    from recon_opt.world.survey import route_length_m

    sb = random_seabed(n=12, flat_fraction=0.55, seed=1)
    # confidence 0.75, phase 3 not after the barrier, fixed barrier rules: settings that plan
    # rounds here
    cfg = MissionConfig(
        horizon_m=500.0,
        time_limit=1.0,
        confidence=0.75,
        barrier_first=False,
        **FIXED_BARRIER_RULES,
    )
    log = run_mission(sb, cfg)
    planned = [r for r in log.rounds if r.status.value != "BARRIER" and not r.note]
    assert planned
    assert all(route_length_m(list(r.plan), sb.cell_m) <= 500.0 + 1e-6 for r in planned)
    assert log.outcome.value in ("corridor", "no_passage")


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["--horizon", "0"], "horizon must be"),
        (["--horizon", "-5"], "horizon must be"),
        (["--vehicles", "2", "--horizon", "500"], "it takes no horizon"),
        (["--objective", "expected", "--planner", "mip"], "auto or heuristic, not mip"),
    ],
)
def test_bad_mission_options(
    argv: list[str], message: str, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["mission", "--n", "8", *argv]) == 2
    assert message in capsys.readouterr().err
