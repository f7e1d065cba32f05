"""PDDL export: the exports check valid with the metric of our objectives; each domain declares
what it uses."""

from __future__ import annotations

import pytest

from recon_opt.pddl.check import check_texts
from recon_opt.pddl.export import (
    DOMAINS,
    domain_text,
    expected_metric,
    plan_text,
    problem_text,
)
from recon_opt.solver.orienteering import solve
from tests.marks import fast_first
from tests.pddl.rounds import round_instance


@pytest.mark.parametrize("block", fast_first(range(5), 1))
def test_exports_check_valid_with_our_metric(block: int) -> None:
    """120 random rounds and solver plans, three domains each: valid, and the metric is the
    coverage value, λ·(total weight) minus it, or the mf value, to 1e-6 relative."""
    for seed in range(block * 24, block * 24 + 24):
        inst = round_instance(seed)
        if inst.n_waypoints == 0:
            continue
        path = list(solve(inst, method="heuristic", time_limit=0.05, seed=seed).path)
        for kind in DOMAINS:
            plan, _ = plan_text(inst, path, planner_goal=seed % 2 == 0)
            res = check_texts(
                domain_text(kind, seed % 2 == 0), problem_text(inst, kind, seed % 2 == 0), plan
            )
            assert res.valid, (seed, kind, res.summary())
            want = expected_metric(inst, path, kind)
            assert res.metric == pytest.approx(want, rel=1e-6, abs=1e-6), (seed, kind)


@pytest.mark.parametrize(
    ("kind", "needs"),
    [
        ("recon", ":equality"),
        ("coverage-numeric", ":conditional-effects"),
        ("coverage", ":equality"),
    ],
)
def test_domains_declare_what_they_use(kind: str, needs: str) -> None:
    """Each domain declares the requirements it uses (= needs :equality, forall effects
    :conditional-effects)."""
    assert needs in domain_text(kind).split(":types")[0]


@pytest.mark.parametrize("seed", range(6))
def test_fine_grid_rounds_cover_what_the_swath_sees_and_check_valid(seed: int) -> None:
    """Rounds on 40 m cells with the 50 m sonar: a waypoint covers exactly the hypotheses with
    an unknown cell whose centre is within 50 m of it (recomputed here from distances), the
    problem's ``covers`` facts are that coverage, and the export checks valid with our metric."""
    import math

    from recon_opt.mission.loop import run_phase1
    from recon_opt.models import CellState
    from recon_opt.world.seabed import random_seabed

    n = 10 + seed % 3
    p1 = run_phase1(random_seabed(n, 0.55, 1.5, seed, side_m=40.0 * n), sonar_range_m=50.0)
    inst, known = p1.instance, p1.knowledge
    for k, w in enumerate(inst.waypoints):
        want = {
            j
            for j, h in enumerate(inst.hypotheses)
            if any(
                known.at(c) is CellState.UNKNOWN and 40.0 * math.dist(c, w.cell) <= 50.0
                for c in h.cells
            )
        }
        assert set(inst.coverage[k]) == want, (seed, w.id)
    problem = problem_text(inst, "coverage", False)
    facts = sum(len(c) for c in inst.coverage)
    assert problem.count("(covers ") == facts
    path = list(solve(inst, method="heuristic", time_limit=0.05, seed=seed).path)
    plan, _ = plan_text(inst, path, planner_goal=False)
    res = check_texts(domain_text("coverage", False), problem, plan)
    assert res.valid, res.summary()
    assert res.metric == pytest.approx(expected_metric(inst, path, "coverage"), rel=1e-6)
