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
