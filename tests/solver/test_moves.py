"""Route invariants after every move: counts, length, distinct nodes, end rule, budget; and
what each move promises (more value, or the same value on a shorter route)."""

from __future__ import annotations

import numpy as np
import pytest

from recon_opt.models import OrienteeringProblem
from recon_opt.solver.construction import construct_from_visits, construct_greedy
from recon_opt.solver.moves import (
    best_drop,
    best_insert,
    best_swap,
    descend,
    or_opt,
    two_opt,
)
from recon_opt.solver.objectives import check_path, path_value
from recon_opt.solver.route import Route, Routes
from recon_opt.solver.search import IteratedLocalSearch, RouteNeighbourhood
from recon_opt.solver.stop import Progress
from tests.brute import brute_force
from tests.catalogue import random_problem
from tests.marks import fast_first


def assert_invariants(routes: Routes, route: Route) -> None:
    """The route is a feasible path whose counts and length match its nodes."""
    p = routes.problem
    path = routes.path(route)
    check_path(p, path)
    counts = np.zeros_like(route.counts)
    for v in set(route.nodes):
        counts[routes.covers[v]] += 1
    assert (counts == route.counts).all()
    assert route.length == pytest.approx(routes.length_of(route.nodes), abs=1e-9)
    assert routes.value(route) == pytest.approx(path_value(p, path), abs=1e-9)


def random_route(routes: Routes, rng: np.random.Generator) -> Route:
    """A random feasible route: random nodes inserted where they fit."""
    route = routes.route(routes.empty_path())
    for v in rng.permutation(routes.problem.n_nodes).tolist():
        if v in route.nodes:
            continue
        cost = routes.insertion_costs(route.nodes, np.array([v]))[:, 0]
        pos = int(rng.integers(0, cost.size))
        if route.length + cost[pos] <= routes.budget and rng.random() < 0.6:
            routes.insert(route, pos + 1, v, float(cost[pos]))
    return route


VALUE_MOVES = [best_insert, best_drop, best_swap]
LENGTH_MOVES = [two_opt, or_opt]


@pytest.mark.parametrize("seed", fast_first(range(0, 216, 4), 10))
def test_every_move_keeps_the_invariants(seed: int) -> None:
    """Each move, applied to random routes, keeps the invariants; insert, drop and swap raise
    the value when they act, 2-opt and or-opt keep the nodes and shorten the route."""
    problem = random_problem(seed)
    routes = Routes(problem)
    rng = np.random.default_rng(seed)
    try:
        check_path(problem, routes.empty_path())
    except ValueError:
        pytest.skip("no feasible path")
    for _ in range(5):
        base = random_route(routes, rng)
        assert_invariants(routes, base)
        for move in VALUE_MOVES:
            route = base.copy()
            before = routes.value(route)
            if move(routes, route):
                assert routes.value(route) > before
            assert_invariants(routes, route)
        for move in LENGTH_MOVES:
            route = base.copy()
            if move(routes, route):
                assert route.length < base.length
                assert sorted(route.nodes) == sorted(base.nodes)
            assert_invariants(routes, route)


@pytest.mark.parametrize("seed", fast_first(range(2, 216, 6), 6))
def test_constructions_and_search_stay_feasible(seed: int) -> None:
    """Greedy and LP-guided construction, the descent and the perturbations give feasible
    routes, never better than the brute-force optimum."""
    problem = random_problem(seed)
    best, path = brute_force(problem)
    if path is None:
        pytest.skip("no feasible path")
    routes = Routes(problem)
    rng = np.random.default_rng(seed)
    visits = rng.uniform(0, 1, problem.n_nodes)
    for route in (construct_greedy(routes), construct_from_visits(routes, visits)):
        assert_invariants(routes, route)
        descend(routes, route, lambda: False)
        assert_invariants(routes, route)
        assert routes.value(route) <= best + 1e-6
    found: list[list[int]] = []
    search = IteratedLocalSearch(RouteNeighbourhood(routes), rng, Progress(), found.append)
    search.start_from(construct_greedy(routes), lambda: False)
    for _ in range(30):
        search.step(lambda: False)
        assert search.current is not None
        assert_invariants(routes, search.current)
    assert all(path_value(problem, p) <= best + 1e-6 for p in found)


def test_two_opt_by_hand() -> None:
    """Four corners of a unit square visited 0 → 2 → 1 → 3 (a crossing): 2-opt reverses the
    middle to 0 → 1 → 2 → 3, saving 2√2 − 2."""
    xy = np.array([[0, 0], [0, 1], [1, 1], [1, 0]], dtype=float)
    d = np.sqrt(((xy[:, None] - xy[None]) ** 2).sum(-1))
    p = OrienteeringProblem.from_node_prizes(d, [0, 1, 1, 1], alpha=0.1)
    routes = Routes(p)
    route = routes.route([0, 2, 1, 3])
    assert two_opt(routes, route)
    assert route.nodes == [0, 1, 2, 3]
    assert route.length == pytest.approx(3.0)
