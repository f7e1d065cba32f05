"""The plan checker and the two objectives."""

from __future__ import annotations

import pytest

from recon_opt.models import AnchorLayers, EndRule, OrienteeringProblem
from recon_opt.solver.objectives import PlanError, check_path, mf_value, path_value
from recon_opt.world.hypotheses import build_instance
from tests.conftest import knowledge_from_text

D = [[0, 1, 2, 3], [1, 0, 1, 2], [2, 1, 0, 1], [3, 2, 1, 0]]


@pytest.mark.parametrize(
    ("end", "budget", "path", "message"),
    [
        (EndRule.FREE, None, [1, 2], "starts at 1"),
        (EndRule.FREE, None, [0, 2, 2], "visited twice"),
        (EndRule.FREE, None, [0, 7], "not a node"),
        (EndRule.FREE, 2.5, [0, 3], "over the budget"),
        (EndRule.FIXED, None, [0, 2], "not at the end node 1"),
        (EndRule.CLOSED, None, [0, 2, 3], "must end at the start"),
        (EndRule.CLOSED, None, [0, 0], "start alone"),
        (EndRule.FREE, None, [], "empty"),
    ],
)
def test_checker_rejects(end: EndRule, budget: float | None, path: list[int], message: str) -> None:
    """Each broken constraint is named."""
    p = OrienteeringProblem.from_node_prizes(
        D, [0, 1, 1, 1], budget=budget, end=end, end_node=1 if end is EndRule.FIXED else None
    )
    with pytest.raises(PlanError, match=message):
        check_path(p, path)


def test_coverage_counts_each_set_once() -> None:
    """Two nodes covering the same set earn it once; α charges the length."""
    p = OrienteeringProblem(D, 0, ((), (0, 1), (1,), ()), [10.0, 4.0], alpha=1.0)
    assert path_value(p, [0, 1, 2]) == pytest.approx(14 - 2)
    assert path_value(p, [0]) == 0.0


def test_mf_differs_from_coverage_with_three_overlapping_waypoints() -> None:
    """mf multiplies pairwise factors; with three waypoints sharing hypotheses it differs.

    ::

        .?.?#     waypoints (1,3), (2,3) share hypothesis (2,2)-(1,4); the left
        #?#?.     waypoints (0,1), (2,1) cover one hypothesis each
        .?.?#
        #?#?#
        #?#?#
    """
    kn = knowledge_from_text(".?.?#\n#?#?.\n.?.?#\n#?#?#\n#?#?#")
    inst = build_instance(kn, AnchorLayers.initial(5), start=(4, 4), lam=10.0)
    ids = [w.id for w in inst.nodes]
    a, b = ids.index("wp_r2_c3"), ids.index("wp_r1_c3")
    # (2,3) first: 15; then (1,3): 30 · mf((2,3), (1,3)) = 30 · 0.5 = 15
    d = inst.distances
    expected = 15 - d[0, a] + 15 - d[a, b]
    assert mf_value(inst, [0, a, b]) == pytest.approx(expected)
    coverage = OrienteeringProblem.from_recon(inst)
    assert path_value(coverage, [0, a, b]) == pytest.approx(30 - d[0, a] - d[a, b])
