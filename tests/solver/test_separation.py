"""Separation against brute force: every cut returned is violated, and when none is returned no
connectivity row is violated by more than the tolerance (checked over every node set)."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from recon_opt.solver.model import ArcModel
from recon_opt.solver.separation import cycle_cuts, fractional_cuts, widest_paths
from recon_opt.solver.solutions import path_from
from tests.catalogue import random_problem
from tests.marks import fast_first

TOL = 1e-6


def random_point(model: ArcModel, rng: np.random.Generator) -> np.ndarray:
    """A random fractional point: arc values in [0, 1] on the model's arcs, y and z in [0, 1]."""
    col = np.zeros(model.n_cols)
    col[: model.n_visit + model.n_sets] = rng.uniform(0, 1, model.n_visit + model.n_sets)
    active = model.arc_col[model.arc_col >= 0]
    col[active] = rng.uniform(0, 1, active.size) * (rng.uniform(0, 1, active.size) < 0.6)
    return col


def worst_violation(model: ArcModel, col: np.ndarray) -> float:
    """The most any row x(δ⁻(S)) ≥ y_i (i ∈ S) or ≥ z_m (C_m ⊆ S) is violated, over every
    node set S without the start (brute force)."""
    x = model.arc_values(col)
    tail, head = model.arcs.tail, model.arcs.head
    others = [v for v in range(model.n_graph) if v != model.problem.start]
    worst = 0.0
    for k in range(1, len(others) + 1):
        for subset in itertools.combinations(others, k):
            inside = np.zeros(model.n_graph, dtype=bool)
            inside[list(subset)] = True
            enter = float(x[~inside[tail] & inside[head]].sum())
            for v, j in model.y_of.items():
                if inside[v]:
                    worst = max(worst, col[j] - enter)
            for m, (members, _) in enumerate(model.merged):
                if inside[list(members)].all():
                    worst = max(worst, col[model.z0 + m] - enter)
    return worst


def violation_of(model: ArcModel, col: np.ndarray, inside: np.ndarray, target: int) -> float:
    x = model.arc_values(col)
    enter = float(x[~inside[model.arcs.tail] & inside[model.arcs.head]].sum())
    return float(col[target] - enter)


@pytest.mark.parametrize("seed", fast_first(range(60), 10))
def test_fractional_cuts_against_brute_force(seed: int) -> None:
    """On a random fractional point every cut returned is violated and leaves the start out;
    a row violated by more than 1e-5 (found by brute force over every node set) means that
    some cut is returned."""
    problem = random_problem(seed)
    model = ArcModel(problem, neighbours=3)
    try:
        if model.n_graph > 9:
            pytest.skip("brute force over node sets is for small graphs")
        col = random_point(model, np.random.default_rng(seed))
        cuts = fractional_cuts(model, col)
        for inside, target in cuts:
            assert not inside[problem.start]
            assert violation_of(model, col, inside, target) > TOL
        if worst_violation(model, col) > 10 * TOL:
            assert cuts
    finally:
        model.close()


@pytest.mark.parametrize("seed", fast_first(range(0, 60, 3), 5))
def test_no_cut_on_a_mix_of_paths(seed: int) -> None:
    """A convex combination of two feasible paths' points violates no connectivity row:
    separation returns no cut."""
    from recon_opt.solver.solutions import columns_of
    from tests.brute import brute_force

    problem = random_problem(seed)
    _, best = brute_force(problem)
    if best is None:
        pytest.skip("no feasible path")
    model = ArcModel(problem, neighbours=3)
    try:
        empty = [problem.start] + ([problem.end_node] if problem.end_node is not None else [])
        if problem.end.value == "closed":
            empty = [problem.start]
        try:
            a = columns_of(model, best)
            b = columns_of(model, empty)
        except KeyError:
            pytest.skip("a path over an arc the reach test removed")
        a = np.concatenate([a, np.zeros(model.n_cols - a.size)])
        mix = 0.6 * a + 0.4 * b
        assert fractional_cuts(model, mix) == []
    finally:
        model.close()


def test_widest_paths_is_a_flow_lower_bound() -> None:
    """The widest path to each node is at most its maximum flow (two parallel routes of
    width 0.5 and 0.4 into node 3: widest 0.5, flow 0.9)."""
    tails = np.array([0, 1, 0, 2])
    heads = np.array([1, 3, 2, 3])
    caps = np.array([0.5, 0.5, 0.4, 0.4])
    assert widest_paths(4, 0, tails, heads, caps).tolist() == [np.inf, 0.5, 0.4, 0.5]


def test_cycle_cuts_cut_off_the_cycle() -> None:
    """An integer point with a path 0→t and a cycle 1→2→1 gives the rows x(δ⁻({1, 2})) ≥ y1
    and ≥ y2, which the point violates."""
    from recon_opt.models import OrienteeringProblem

    d = np.array([[0, 1, 1, 2], [1, 0, 1, 1], [1, 1, 0, 1], [2, 1, 1, 0]], dtype=float)
    problem = OrienteeringProblem.from_node_prizes(d, [0, 3, 3, 3], alpha=0.5)
    model = ArcModel(problem, neighbours=8)
    try:
        a, b = 1, 2
        col = np.zeros(model.n_cols)
        for pair in ((problem.start, model.terminal), (a, b), (b, a)):
            arc = model.arc_index[pair]
            model.add_arcs(np.array([arc]))
            col = np.concatenate([col, np.zeros(model.n_cols - col.size)])
            col[model.arc_col[arc]] = 1.0
        col[model.y_of[a]] = col[model.y_of[b]] = 1.0
        path, cycles = path_from(model, col)
        assert path[0] == problem.start
        assert sorted(cycles[0]) == sorted([a, b])
        cuts = cycle_cuts(model, cycles)
        assert {t for _, t in cuts} == {model.y_of[a], model.y_of[b]}
        for inside, target in cuts:
            assert violation_of(model, col, inside, target) == pytest.approx(1.0)
    finally:
        model.close()
