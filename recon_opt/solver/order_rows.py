"""Rows on the distance travelled that order a path: no cycle of positive length satisfies them.

With them the MIP returns paths without re-solves for subtours.  They are
added for the MIP only (budget problems): the LP cut loop's pricing and cut
deletion know the connectivity rows alone.  Two kinds:

- **distance rows** (:class:`DistanceRows`): a column ``u_i ∈ [0, B − d(i, t)]``
  per node, the distance travelled on arrival, and per arc ``ij`` into a
  visit node ``u_j ≥ u_i + d_ij − M (1 − x_ij)`` (``u_j ≥ d_sj x_sj`` from the
  start): big-M rows that bind integer points only;
- **flow rows** (:class:`FlowRows`): a column ``f_ij`` per arc, the distance
  travelled on arrival over it, ``(d(s, i) + d_ij) x_ij ≤ f_ij ≤ (B − d(j, t)) x_ij``,
  and at each node the flow out equal to the flow in plus the length out.  A
  fractional path that runs past the budget breaks these too, so their LP is
  stronger, at two rows and a column per arc.
"""

from __future__ import annotations

import highspy
import numpy as np
from numpy.typing import NDArray

from recon_opt.solver.cuts import Row
from recon_opt.solver.model import ArcModel

__all__ = ["DistanceRows", "FlowRows", "add_order_rows"]

_INF = highspy.kHighsInf


class DistanceRows:
    """Distance-order rows of a model (see the module docstring)."""

    def __init__(self, model: ArcModel):
        self.model = model
        arcs = model.arcs
        self.u_max = arcs.budget - arcs.to_end
        self.u_col = np.full(arcs.n_graph, -1, dtype=np.int64)
        first = model.highs.getNumCol()
        vs = model.visit_nodes
        ub = np.maximum(self.u_max[vs], 0.0)
        model.highs.addVars(ub.size, np.zeros(ub.size), ub)
        self.u_col[vs] = first + np.arange(ub.size)

    def extend(self, arcs: NDArray[np.int64]) -> None:
        """Rows of ``arcs`` (whose ``x`` columns exist) into visit nodes."""
        m, c = self.model, self.model.arcs
        s = m.problem.start
        rows: list[Row] = []
        for a in arcs[self.u_col[c.head[arcs]] >= 0].tolist():
            i, j, d = int(c.tail[a]), int(c.head[a]), float(c.length[a])
            x, uj = int(m.arc_col[a]), int(self.u_col[j])
            if i == s:
                rows.append((0.0, _INF, [uj, x], [1.0, -d]))  # u_j ≥ d_sj x_sj
            else:  # u_j − u_i ≥ d_ij − M (1 − x_ij) with M = max u_i
                big = float(self.u_max[i])
                rows.append((-big, _INF, [uj, int(self.u_col[i]), x], [1.0, -1.0, -(d + big)]))
        m.add_rows(rows)

    def warm(self, col: NDArray[np.float64], arcs: NDArray[np.int64]) -> None:
        """The distance travelled on arrival at each node of a path over ``arcs``."""
        travelled = np.cumsum(self.model.arcs.length[arcs])
        u = self.u_col[self.model.arcs.head[arcs]]
        col[u[u >= 0]] = travelled[u >= 0]


class FlowRows:
    """Flow rows of a model (see the module docstring)."""

    def __init__(self, model: ArcModel):
        self.model = model
        c = model.arcs
        s = model.problem.start
        self.f_col = np.full(c.size, -1, dtype=np.int64)
        self.f_min = c.reach[s, c.tail] + c.length
        self.f_max = np.minimum(
            c.budget - c.to_end[c.head], np.where(c.tail == s, c.length, np.inf)
        )
        nodes = [s, *model.visit_nodes.tolist()]
        self.row_flow = {v: model.n_rows + k for k, v in enumerate(nodes)}
        model.add_rows([(0.0, 0.0, [], []) for _ in nodes])

    def extend(self, arcs: NDArray[np.int64]) -> None:
        """Flow columns of ``arcs`` (whose ``x`` columns exist) and their rows."""
        m, c = self.model, self.model.arcs
        h, first = m.highs, m.highs.getNumCol()
        self.f_col[arcs] = first + np.arange(arcs.size)
        index: list[int] = []
        value: list[float] = []
        starts: list[int] = []
        for a in arcs.tolist():
            starts.append(len(index))
            for node, sign in ((int(c.tail[a]), 1.0), (int(c.head[a]), -1.0)):
                if node in self.row_flow:
                    index.append(self.row_flow[node])
                    value.append(sign)
        h.addCols(
            arcs.size,
            np.zeros(arcs.size),
            np.zeros(arcs.size),
            np.maximum(self.f_max[arcs], 0.0),
            len(index),
            np.array(starts, dtype=np.int32),
            np.array(index, dtype=np.int32),
            np.array(value, dtype=np.float64),
        )
        rows: list[Row] = []
        for a in arcs.tolist():
            x, fa = int(m.arc_col[a]), int(self.f_col[a])
            h.changeCoeff(self.row_flow[int(c.tail[a])], x, -float(c.length[a]))
            rows.append((-_INF, 0.0, [fa, x], [1.0, -float(self.f_max[a])]))
            rows.append((0.0, _INF, [fa, x], [1.0, -float(self.f_min[a])]))
        m.add_rows(rows)

    def warm(self, col: NDArray[np.float64], arcs: NDArray[np.int64]) -> None:
        """The distance travelled on arrival over each arc of a path over ``arcs``."""
        col[self.f_col[arcs]] = np.cumsum(self.model.arcs.length[arcs])


def add_order_rows(model: ArcModel, flow: bool = False) -> None:
    """Give a budget problem's model its order rows (once; flow rows if ``flow``)."""
    if model.order is not None or model.problem.budget is None:
        return
    order = FlowRows(model) if flow else DistanceRows(model)
    order.extend(np.nonzero(model.arc_col >= 0)[0])
    model.order = order
