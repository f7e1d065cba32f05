"""The mf metric's compiled route arithmetic (solver/mf_kernel.py) against plain array
expressions, bit for bit, and its swap against the generic loop of the moves."""

from __future__ import annotations

import copy
import dataclasses

import numpy as np
import pytest

from recon_opt.mission.loop import run_phase1
from recon_opt.models import EndRule, Objective, OrienteeringProblem
from recon_opt.solver import moves
from recon_opt.solver.objectives import decay_factors
from recon_opt.solver.route import Routes
from recon_opt.world.seabed import random_seabed
from tests.catalogue import random_problem
from tests.marks import fast_first


def _contributions(problem: OrienteeringProblem, visits: list[int]) -> np.ndarray:
    rewards, factors = decay_factors(problem)
    seq = np.array(visits, dtype=np.int64)
    f = factors[np.ix_(seq, seq)]
    earlier = np.arange(seq.size)[:, None] < np.arange(seq.size)[None, :]
    return rewards[seq] * np.where(earlier, f, 1.0).prod(axis=0)


def _gains(problem: OrienteeringProblem, visits: list[int], cands: np.ndarray) -> np.ndarray:
    """Every position 0 … m of the visits (rows) for every candidate (columns)."""
    rewards, factors = decay_factors(problem)
    seq = np.array(visits, dtype=np.int64)
    c = _contributions(problem, visits)
    prefix = np.vstack([np.ones((1, cands.size)), np.cumprod(factors[np.ix_(seq, cands)], axis=0)])
    later = (factors[np.ix_(cands, seq)] - 1.0).T * c[:, None]
    suffix = np.vstack([np.cumsum(later[::-1], axis=0)[::-1], np.zeros((1, cands.size))])
    return rewards[cands][None, :] * prefix + suffix


def _visits(problem: OrienteeringProblem, nodes: list[int]) -> list[int]:
    closed = problem.end is EndRule.CLOSED
    return nodes[:-1] if closed and len(nodes) > 1 else nodes


def _random_route(problem: OrienteeringProblem, rng: np.random.Generator, size: int) -> list[int]:
    inner = [v for v in range(problem.n_nodes) if v not in (problem.start, problem.end_node)]
    chosen = [int(v) for v in rng.permutation(inner)[: min(size, len(inner))]]
    if problem.end is EndRule.FIXED:
        assert problem.end_node is not None
        return [problem.start, *chosen, problem.end_node]
    if problem.end is EndRule.CLOSED:
        return [problem.start, *chosen, problem.start]
    return [problem.start, *chosen]


def _cases() -> list[tuple[OrienteeringProblem, int]]:
    mf = Objective.MF
    small = [(dataclasses.replace(random_problem(seed), objective=mf), 12) for seed in range(60)]
    first = run_phase1(random_seabed(20, 0.5, 2.0, 1)).instance
    big = OrienteeringProblem.from_recon(first, "mf")
    return [*small, (big, 45)]


CASES = _cases()
CASE_PARAMS = fast_first(CASES, 10)
CASE_IDS = [f"case{i}" for i in range(len(CASES))]


@pytest.mark.parametrize(
    ("problem", "size"), fast_first(CASES, 10), ids=[f"case{i}" for i in range(len(CASES))]
)
def test_the_arithmetic_is_the_array_expressions_bit_for_bit(
    problem: OrienteeringProblem, size: int
) -> None:
    routes = Routes(problem)
    decay = routes.decay
    assert decay is not None
    rng = np.random.default_rng(size + problem.n_nodes)
    for _ in range(5):
        nodes = _random_route(problem, rng, int(rng.integers(0, size + 1)))
        visits = _visits(problem, nodes)
        c = _contributions(problem, visits)
        assert np.array_equal(decay.contributions(nodes), c)
        assert decay.reward(nodes) == float(c.sum())
        cands = routes.outside(routes.route(nodes))
        rows = slice(1, len(nodes) + int(problem.end is EndRule.FREE))
        want = _gains(problem, visits, cands)[rows]
        assert np.array_equal(decay.insertion_gains(nodes, cands), want)
        positions = routes.removable(routes.route(nodes))
        losses = decay.removal_losses(nodes, positions)
        for pos in positions:
            rest = nodes[:pos] + nodes[pos + 1 :]
            assert losses[pos] == float(c.sum()) - float(
                _contributions(problem, _visits(problem, rest)).sum()
            )


@pytest.mark.parametrize(
    ("problem", "size"), fast_first(CASES, 10), ids=[f"case{i}" for i in range(len(CASES))]
)
def test_the_compiled_swap_is_the_generic_loop(problem: OrienteeringProblem, size: int) -> None:
    """The same move from both, or none from both, on random routes within the budget."""
    routes = Routes(problem)
    generic = copy.copy(routes)
    generic.decay = None  # the loop of moves.best_swap over the (compiled) gains and losses
    rng = np.random.default_rng(7 * size + problem.n_nodes)
    for _ in range(8):
        nodes = _random_route(problem, rng, int(rng.integers(0, size + 1)))
        a, b = routes.route(nodes), generic.route(nodes)
        if a.length > routes.budget:
            continue
        assert moves.best_swap(routes, a) == moves.best_swap(generic, b)
        assert a.nodes == b.nodes


@pytest.mark.parametrize("n", [0, 1, 7, 8, 9, 16, 127, 128, 129, 255, 256, 1000, 4099])
def test_totals_are_numpys_sums_bit_for_bit(n: int) -> None:
    from recon_opt.solver.mf_kernel import _total

    rng = np.random.default_rng(n)
    for _ in range(20):
        x = rng.standard_normal(n) * 10.0 ** rng.uniform(-3, 5, n)
        assert _total(x) == float(x.sum())
