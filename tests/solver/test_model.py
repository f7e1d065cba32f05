"""The model's columns and rows on tiny problems, worked by hand in each docstring."""

from __future__ import annotations

import highspy
import numpy as np
import pytest

from recon_opt.models import EndRule, OrienteeringProblem
from recon_opt.solver.arcs import CandidateArcs
from recon_opt.solver.model import ArcModel
from recon_opt.solver.order_rows import DistanceRows, FlowRows, add_order_rows

INF = highspy.kHighsInf


def rows_of(model: ArcModel) -> list[tuple[float, float, dict[str, float]]]:
    """Every row as (lower, upper, {column name: coefficient}), with columns named
    ``y<node>``, ``z<set>``, ``x<tail>_<head>`` or ``c<index>`` (order columns)."""
    names = {j: f"y{v}" for v, j in model.y_of.items()}
    names.update({model.z0 + m: f"z{m}" for m in range(model.n_sets)})
    for a in np.nonzero(model.arc_col >= 0)[0]:
        names[int(model.arc_col[a])] = f"x{model.arcs.tail[a]}_{model.arcs.head[a]}"
    lp = model.highs.getLp()
    matrix = lp.a_matrix_
    out: list[tuple[float, float, dict[str, float]]] = [
        (lp.row_lower_[r], lp.row_upper_[r], {}) for r in range(lp.num_row_)
    ]
    for col in range(lp.num_col_):
        for k in range(matrix.start_[col], matrix.start_[col + 1]):
            out[matrix.index_[k]][2][names.get(col, f"c{col}")] = matrix.value_[k]
    return out


def line_problem(end: EndRule = EndRule.FREE) -> OrienteeringProblem:
    """Three nodes on a line: 0 —2— 1 —3— 2, so d(0, 2) = 5; prizes 4 and 5; budget 4."""
    d = [[0, 2, 5], [2, 0, 3], [5, 3, 0]]
    end_node = 2 if end is EndRule.FIXED else None
    budget = 5.0 if end is EndRule.FIXED else 4.0
    return OrienteeringProblem.from_node_prizes(
        d, [0, 4, 5], budget=budget, end=end, end_node=end_node
    )


def test_candidate_arcs_free_end() -> None:
    """Free end: terminal 3 joined at no cost; node 2 is out of reach (d(0, 2) = 5 > 4), so
    the arcs are 0→1, 0→3 (the empty path) and 1→3."""
    arcs = CandidateArcs.of(line_problem())
    assert arcs.terminal == 3
    assert arcs.visit_nodes.tolist() == [1]
    assert sorted(zip(arcs.tail.tolist(), arcs.head.tolist(), strict=True)) == [
        (0, 1),
        (0, 3),
        (1, 3),
    ]
    assert arcs.conflicts() == []


def test_candidate_arcs_fixed_end() -> None:
    """Fixed end 2 and budget 5: 0→1→2 is 5 long, so 1 may be visited; 0→2 direct too."""
    arcs = CandidateArcs.of(line_problem(EndRule.FIXED))
    assert arcs.terminal == 2
    assert sorted(zip(arcs.tail.tolist(), arcs.head.tolist(), strict=True)) == [
        (0, 1),
        (0, 2),
        (1, 2),
    ]


def test_conflict_pairs() -> None:
    """Nodes 1 and 2 at 3 from the start on opposite sides (6 apart), budget 7: each alone
    fits, both do not: the pair conflicts."""
    d = [[0, 3, 3], [3, 0, 6], [3, 6, 0]]
    p = OrienteeringProblem.from_node_prizes(d, [0, 1, 1], budget=7)
    assert CandidateArcs.of(p).conflicts() == [(0, 1)]


def test_rows_free_end_by_hand() -> None:
    """Rows of the line problem:

    out(0) = 1:  x0_1 + x0_3 = 1;   in(3) = 1:  x0_3 + x1_3 = 1;
    in(1) = y1:  x0_1 − y1 = 0;     out(1) = y1:  x1_3 − y1 = 0;
    budget:      2 x0_1 ≤ 4 (arcs into the terminal cost nothing).
    The objective is 4 y1 (α = 0)."""
    model = ArcModel(line_problem(), neighbours=5)
    try:
        rows = rows_of(model)
        assert rows == [
            (1.0, 1.0, {"x0_1": 1.0, "x0_3": 1.0}),
            (1.0, 1.0, {"x0_3": 1.0, "x1_3": 1.0}),
            (0.0, 0.0, {"y1": -1.0, "x0_1": 1.0}),
            (0.0, 0.0, {"y1": -1.0, "x1_3": 1.0}),
            (-INF, 4.0, {"x0_1": 2.0}),
        ]
        lp = model.highs.getLp()
        assert lp.col_cost_[0] == 4.0
        assert model.constant == 0.0
    finally:
        model.close()


def test_merged_set_row_by_hand() -> None:
    """Nodes 1 and 2 both cover set 0 (worth 6), node 2 also set 1 (worth 2, its own prize):
    one column z0 with the row z0 ≤ x(δ⁻({1, 2})) = x0_1 + x0_2; y2 costs 2."""
    d = [[0, 1, 1], [1, 0, 1], [1, 1, 0]]
    p = OrienteeringProblem(np.array(d, float), 0, ((), (0,), (0, 1)), np.array([6.0, 2.0]))
    model = ArcModel(p, neighbours=5)
    try:
        assert model.merged == [((1, 2), 6.0)]
        lp = model.highs.getLp()
        assert list(lp.col_cost_[:3]) == [0.0, 2.0, 6.0]  # y1, y2, z0
        entering = rows_of(model)[model.cuts.rows[0]]
        assert entering == (0.0, INF, {"z0": -1.0, "x0_1": 1.0, "x0_2": 1.0})
    finally:
        model.close()


def test_arcs_entering_later_join_every_row() -> None:
    """An arc brought in after a cut gets its coefficient in the cut's row too."""
    p = line_problem()
    model = ArcModel(p, neighbours=0)  # only arcs from the start and into the terminal
    try:
        assert model.n_arcs == 3  # 0→1, 0→3, 1→3 are all such arcs here
        inside = np.zeros(model.n_graph, dtype=bool)
        inside[1] = True
        model.cuts.add([(inside, model.y_of[1])])
        assert rows_of(model)[-1] == (0.0, INF, {"y1": -1.0, "x0_1": 1.0})
    finally:
        model.close()


def test_distance_rows_by_hand() -> None:
    """Distance rows of the line problem: one column u1 ∈ [0, 4] (B − d(1, t) = 4 − 0), and
    from the start u1 − 2 x0_1 ≥ 0; no row into the terminal."""
    model = ArcModel(line_problem(), neighbours=5)
    try:
        add_order_rows(model)
        assert isinstance(model.order, DistanceRows)
        u = int(model.order.u_col[1])
        lp = model.highs.getLp()
        assert (lp.col_lower_[u], lp.col_upper_[u]) == (0.0, pytest.approx(4.0))
        assert rows_of(model)[-1] == (0.0, INF, {"x0_1": -2.0, f"c{u}": 1.0})
    finally:
        model.close()


def test_flow_rows_by_hand() -> None:
    """Flow rows of the line problem: a column f per arc; at the start f0_1 + f0_3 − 2 x0_1
    = 0 (flow out is the length out); at node 1 f1_3 − f0_1 = 0 (1→3 has length 0); and
    per arc (d(s, i) + d_ij) x ≤ f ≤ (B − d(j, t)) x, with f ≤ d_sj x from the start."""
    model = ArcModel(line_problem(), neighbours=5)
    try:
        add_order_rows(model, flow=True)
        assert isinstance(model.order, FlowRows)
        arcs = model.arcs
        f = {
            (int(arcs.tail[a]), int(arcs.head[a])): f"c{int(model.order.f_col[a])}"
            for a in range(arcs.size)
        }
        rows = rows_of(model)
        flow_rows = [rows[model.order.row_flow[v]] for v in (0, 1)]
        assert flow_rows[0] == (0.0, 0.0, {"x0_1": -2.0, f[(0, 1)]: 1.0, f[(0, 3)]: 1.0})
        assert flow_rows[1] == (0.0, 0.0, {f[(0, 1)]: -1.0, f[(1, 3)]: 1.0})
        a01 = model.arc_index[(0, 1)]
        assert model.order.f_min[a01] == 2.0
        assert model.order.f_max[a01] == 2.0  # from the start: exactly the arc's length
        a13 = model.arc_index[(1, 3)]
        assert model.order.f_min[a13] == 2.0  # d(0, 1) + 0
        assert model.order.f_max[a13] == pytest.approx(4.0)
    finally:
        model.close()
