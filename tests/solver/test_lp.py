"""The LP cut-and-price loop: its pricing bound is never below the LP over all arcs, and its
final bound never below the optimum; reduced-cost fixing keeps the optimum."""

from __future__ import annotations

import itertools
import math
import time

import numpy as np
import pytest

from recon_opt.mission.loop import run_phase1
from recon_opt.models import OrienteeringProblem
from recon_opt.solver.fixing import restrict_for_mip
from recon_opt.solver.lp import CutAndPrice
from recon_opt.solver.model import ArcModel
from recon_opt.world.seabed import random_seabed
from tests.brute import brute_force
from tests.catalogue import random_problem
from tests.marks import fast_first


def never() -> bool:
    return False


def first_round_bound(model: ArcModel) -> float:
    """The bound after one solve of the model as it stands (no cuts yet)."""
    lp = CutAndPrice(model)
    lp.step(math.inf, never, lambda bound: True)
    return lp.best.bound


def full_lp_value(problem: OrienteeringProblem) -> float:
    """The LP over every candidate arc with the rows of a fresh model (no cuts)."""
    model = ArcModel(problem, neighbours=problem.n_nodes + 1)
    try:
        model.add_arcs(np.arange(model.arcs.size))
        lp = CutAndPrice(model)
        lp.step(math.inf, never, lambda bound: True)
        return float(model.highs.getInfo().objective_function_value)
    finally:
        model.close()


@pytest.mark.parametrize("seed", fast_first(range(0, 216, 9), 6))
def test_pricing_bound_not_below_full_lp(seed: int) -> None:
    """On a model with a few arcs only, LP value + positive reduced costs ≥ the full LP."""
    problem = random_problem(seed)
    model = ArcModel(problem, neighbours=1)
    try:
        bound = first_round_bound(model)
    finally:
        model.close()
    assert bound >= full_lp_value(problem) - 1e-6


def recon_problem() -> OrienteeringProblem:
    return OrienteeringProblem.from_recon(run_phase1(random_seabed(10, 0.5, 1.5, 3)).instance)


def test_pricing_bound_on_a_recon_round() -> None:
    """The same on a 10 × 10 recon round, whose LP starts on 6 neighbours per node."""
    problem = recon_problem()
    model = ArcModel(problem)
    try:
        assert model.n_arcs < model.arcs.size
        bound = first_round_bound(model)
    finally:
        model.close()
    assert bound >= full_lp_value(problem) - 1e-6


def test_a_first_solve_by_interior_point_ends_at_the_same_bound() -> None:
    """A large LP's first solve is by the interior point method with crossover; the loop
    goes on from the basis it leaves, by the simplex, and ends complete at the same bound
    (the value of the LP with every connectivity row) as a loop solved by the simplex alone."""
    problem = recon_problem()
    bounds = []
    for ipm_first in (10**9, 1):
        model = ArcModel(problem)
        try:
            lp = CutAndPrice(model, ipm_first_columns=ipm_first)
            while not lp.done:
                lp.step(math.inf, never, lambda bound: False)
            assert lp.best.complete
            assert lp.rounds > 1
            assert lp.first_by_ipm is (ipm_first == 1)
            assert model.highs.getOptionValue("solver")[1] == "choose"
            bounds.append(lp.best.bound)
        finally:
            model.close()
    assert bounds[1] == pytest.approx(bounds[0], rel=1e-7)


@pytest.mark.parametrize("seed", fast_first(range(1, 216, 9), 6))
def test_loop_bound_and_fixing_keep_the_optimum(seed: int) -> None:
    """After the whole loop the bound is at least the brute-force optimum, and fixing arcs
    against a path worth less than the optimum leaves every arc of an optimal path free."""
    problem = random_problem(seed)
    best, path = brute_force(problem)
    if path is None:
        pytest.skip("no feasible path")
    model = ArcModel(problem, neighbours=2)
    try:
        lp = CutAndPrice(model)
        while not lp.done:
            lp.step(time.perf_counter() + 10, never, lambda bound: False)
        assert lp.best.bound >= best - 1e-6
        restriction = restrict_for_mip(model, lp.best, best - 1.0)
        assert restriction is not None
        nodes = list(path)
        if problem.end.value == "free":
            nodes.append(model.terminal)
        elif problem.end.value == "closed":
            nodes = [*(nodes[:-1] if len(nodes) > 1 else nodes), model.terminal]
        lp_model = model.highs.getLp()
        for a, b in itertools.pairwise(nodes):
            arc = model.arc_index[(a, b)]
            assert model.arc_col[arc] >= 0
            assert lp_model.col_upper_[model.arc_col[arc]] == 1.0
    finally:
        model.close()
