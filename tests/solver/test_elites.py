"""The search's population: which states it keeps, and what a restart from it finds."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from recon_opt.formats.benchmarks import read_op
from recon_opt.solver.elites import Elites
from recon_opt.solver.orienteering import solve
from recon_opt.solver.params import SolveParams
from tests.paths import DATA

A, B, C = frozenset(range(10)), frozenset(range(20, 30)), frozenset(range(40, 50))
NEAR_A = frozenset([*range(9), 99])  # 2 of 11 nodes not shared: not alike A (2/11 > 0.1)
ALIKE_A = frozenset(range(11))  # 1 of 11 not shared: alike A


@pytest.mark.parametrize(
    ("kept", "value", "nodes", "after"),
    [
        ([(5.0, A)], 9.0, A, [5.0]),  # the same nodes: not kept
        ([(5.0, A)], 9.0, ALIKE_A, [9.0]),  # alike and better: replaces it
        ([(5.0, A)], 4.0, ALIKE_A, [5.0]),  # alike and worse: not kept
        ([(5.0, A)], 1.0, NEAR_A, [5.0, 1.0]),  # different, room left: joins
        ([(5.0, A), (3.0, B)], 4.0, C, [5.0, 4.0]),  # full: replaces the worst if better
        ([(5.0, A), (3.0, B)], 2.0, C, [5.0, 3.0]),  # full and worse than every kept one
        ([(5.0, A), (3.0, B)], 4.0, ALIKE_A, [5.0, 3.0]),  # alike a better one: not kept
    ],
)
def test_what_the_population_keeps(
    kept: list[tuple[float, frozenset[int]]],
    value: float,
    nodes: frozenset[int],
    after: list[float],
) -> None:
    elites: Elites[str] = Elites(2)
    for v, n in kept:
        elites.admit(v, n, "state", str)
    elites.admit(value, nodes, "new", str)
    assert [v for v, _, _ in elites.kept] == after


def test_a_pair_needs_two() -> None:
    elites: Elites[str] = Elites(3)
    rng = np.random.default_rng(0)
    elites.admit(1.0, A, "a", str)
    assert elites.pair(rng) is None
    elites.admit(2.0, B, "b", str)
    assert sorted(elites.pair(rng) or ()) == ["a", "b"]


def test_restarts_from_the_population_leave_the_best_paths_region() -> None:
    """Chao's 66_1_015 (budget 15): restarting from the best path only, the search keeps a
    path of 95 on one side of the start and the end; fresh paths and children find the
    optimum, 120 (proven by the MIP), through none of its nodes."""
    p = read_op(DATA / "orienteering" / "chao" / "set66" / "chao_set_66_1_015.txt")
    walk = solve(p, method="heuristic", params=SolveParams(population=1), iterations=1000, seed=0)
    bred = solve(p, method="heuristic", iterations=1000, seed=0)
    assert (walk.objective, bred.objective) == (95.0, 120.0)
    assert len(set(walk.path) & set(bred.path)) == 2  # the start and the end alone


@pytest.mark.parametrize("seed", range(4))
def test_a_teams_fresh_states_and_children_keep_their_counts(seed: int) -> None:
    """A team's fresh state and child are within every vehicle's budget, visit each node once
    at most, and their shared set counts are the routes' own."""
    from recon_opt.formats.benchmarks import read_top
    from recon_opt.solver.team_moves import TeamNeighbourhood, TeamRoutes

    rs = TeamRoutes(read_top(DATA / "team_orienteering" / "p2.2.a.txt"))
    space, rng = TeamNeighbourhood(rs), np.random.default_rng(seed)
    a, b = space.fresh(rng), space.fresh(rng)
    for team in (a, b, space.recombine(a, b, rng)):
        again = rs.team(rs.plan(team))
        assert np.array_equal(team.counts, again.counts)
        inner = [v for route in team.routes for v in route.nodes[1:-1]]
        assert len(inner) == len(set(inner))
        for vehicle, route in zip(rs.vehicles, team.routes, strict=True):
            assert route.length <= vehicle.budget
            assert route.length == pytest.approx(vehicle.length_of(route.nodes))


@pytest.mark.parametrize("end", ["fixed", "free", "closed"])
@pytest.mark.parametrize("seed", range(3))
def test_fresh_paths_and_children_keep_their_counts(end: str, seed: int) -> None:
    """A fresh path and a child are within the budget, visit each node once, keep the start
    (and a fixed end), their counts and lengths are their nodes' own, and the parents are
    left as they were."""
    from recon_opt.models import EndRule
    from recon_opt.solver.route import Routes
    from recon_opt.solver.search import RouteNeighbourhood

    p = read_op(DATA / "orienteering" / "chao" / "set66" / "chao_set_66_1_030.txt")
    rule = {"fixed": EndRule.FIXED, "free": EndRule.FREE, "closed": EndRule.CLOSED}[end]
    p = dataclasses.replace(p, end=rule, end_node=p.end_node if rule is EndRule.FIXED else None)
    routes = Routes(p)
    space, rng = RouteNeighbourhood(routes), np.random.default_rng(seed)
    a, b = space.fresh(rng), space.fresh(rng)
    before = (list(a.nodes), list(b.nodes))
    child = space.recombine(a, b, rng)
    assert (list(a.nodes), list(b.nodes)) == before
    for route in (a, b, child):
        again = routes.route(routes.path(route))
        assert np.array_equal(route.counts, again.counts)
        assert route.length == pytest.approx(routes.length_of(route.nodes))
        assert space.fits(route)
        assert route.nodes[0] == p.start
        inner = route.nodes[1:-1]
        assert len(inner) == len(set(inner))
