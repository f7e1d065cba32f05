"""Micro-benchmark: export and check of a round with 360 waypoints (about 130,000 distance facts).

Run: ``python -m pytest experiments/benchmarks --benchmark-enable``.
"""

from __future__ import annotations

import pytest

from recon_opt.mission.loop import run_phase1
from recon_opt.pddl.check import check_texts
from recon_opt.pddl.export import domain_text, plan_text, problem_text
from recon_opt.solver.orienteering import solve
from recon_opt.world.seabed import random_seabed


@pytest.fixture(scope="module")
def big():  # type: ignore[no-untyped-def]
    inst = run_phase1(random_seabed(30, 0.5, 2.0, 5)).instance
    path = list(solve(inst, method="heuristic", time_limit=1.0).path)
    return inst, path


def test_export_300(benchmark, big) -> None:  # type: ignore[no-untyped-def]
    """Domain, problem and plan text of the coverage domain."""
    inst, path = big
    assert 300 <= inst.n_waypoints <= 400
    benchmark(
        lambda: (domain_text("coverage"), problem_text(inst, "coverage"), plan_text(inst, path))
    )


def test_check_300(benchmark, big) -> None:  # type: ignore[no-untyped-def]
    """The own checker on the same files."""
    inst, path = big
    texts = domain_text("coverage"), problem_text(inst, "coverage"), plan_text(inst, path)[0]
    assert benchmark(lambda: check_texts(*texts)).valid
