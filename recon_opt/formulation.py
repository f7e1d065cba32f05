"""The arc formulation of the orienteering problem on HiGHS, its cuts and its arc pricing.

Variables: a binary ``y_i`` for each node that may be visited, a
continuous ``z_m ∈ [0, 1]`` for each set covered by two or more such nodes,
and a binary ``x_a`` for each arc.  A path runs from the start ``s`` to a
terminal ``t``: a dummy node joined from every node at no cost (free end),
a copy of the start (closed tour) or the end node (fixed end).

    maximise   Σ_m v_m z_m + Σ_i p_i y_i − α Σ_a d_a x_a + const
    subject to out(s) = 1,  in(t) = 1,  in(i) = out(i) = y_i,   Σ_a d_a x_a ≤ B,
               z_m ≤ x(δ⁻(S))  for S ⊇ C_m, s ∉ S   (a covered set must be reached)
               y_i ≤ x(δ⁻(S))  for S ∋ i, s ∉ S     (generalised subtour elimination)

Sets covered by a node that is always visited (the start, a fixed end)
are a constant; a set covered by one node only becomes a prize ``p_i``;
sets with the same covering nodes ``C_m`` are merged.  Nodes and arcs that
no path within the budget can use are left out (reach in shortest-path
distances), and with a budget two more families hold:

               y_i + y_j ≤ 1                  for pairs no path within B visits both
               u_j ≥ u_i + d_ij − M (1 − x_ij)  (MIP only; ``u`` the distance travelled)

or, instead of the last, flow rows on the distance travelled per arc (see
:meth:`ArcModel.add_order_rows`).

The connectivity rows are separated by maximum flow on fractional points
and by cycle search on integer ones (HiGHS has no lazy constraints: the
caller re-solves).  The LP starts on the arcs to each node's nearest
neighbours and prices the others with the row duals (column generation):
an arc with positive reduced cost enters, and the LP value plus the sum of
the positive reduced costs bounds the full LP at every round.  Reduced
costs also fix arcs that no path better than the incumbent can use.
"""

from __future__ import annotations

import ctypes
import heapq
import itertools
import os
import sys
import time
from collections import defaultdict
from collections.abc import Callable
from dataclasses import dataclass

import highspy
import numpy as np
from numpy.typing import NDArray

from recon_opt.flows import ResidualGraph
from recon_opt.models import EndRule, OrienteeringProblem
from recon_opt.shortest import shortest_distances

__all__ = ["ArcModel", "LpRelaxation", "Restriction", "new_highs"]

_EPS = 1e-6
_INF = highspy.kHighsInf

_quiet = False
_MAX_IDLE = 2
"""A cut whose slack stays basic for more LP solves than this is deleted."""


def new_highs() -> highspy.Highs:
    """A silent HiGHS instance (the first of a process prints a banner on fd 1: it is muted)."""
    global _quiet
    if _quiet:
        h = highspy.Highs()  # type: ignore[no-untyped-call]
    else:
        sys.stdout.flush()
        saved, devnull = os.dup(1), os.open(os.devnull, os.O_WRONLY)
        try:
            os.dup2(devnull, 1)
            h = highspy.Highs()  # type: ignore[no-untyped-call]
            ctypes.CDLL(None).fflush(None)
        finally:
            os.dup2(saved, 1)
            os.close(saved)
            os.close(devnull)
        _quiet = True
    h.setOptionValue("output_flag", False)
    return h


@dataclass
class LpRelaxation:
    """The LP relaxation after cuts and pricing: a bound, fractional visits, reduced costs."""

    bound: float
    """A valid upper bound on the optimum (the full LP's value, or above it)."""
    visits: NDArray[np.float64]
    """Fractional ``y`` per original node (1 for the start and a fixed end)."""
    rounds: int
    cuts: int
    complete: bool
    """Whether no violated cut and no arc with positive reduced cost was left."""
    arc_reduced_costs: NDArray[np.float64] | None = None
    """Reduced cost of every candidate arc at the LP of ``bound``."""
    arc_values: NDArray[np.float64] | None = None
    """Value of every candidate arc there (0 for arcs not in the LP)."""


@dataclass(frozen=True)
class Restriction:
    """What :meth:`ArcModel.restrict_for_mip` did."""

    fixed: int
    """Arcs in the model fixed to 0."""
    added: int
    """Arcs brought into the model."""
    outside_bound: float
    """A bound on every path that uses an arc left out by the cap (``-inf`` if the cap
    left out none that a path better than the incumbent may use)."""

    @property
    def capped(self) -> bool:
        """Whether the cap left out arcs that a better path might use."""
        return bool(np.isfinite(self.outside_bound))


Row = tuple[float, float, list[int], list[float]]


class ArcModel:
    """The model of one problem on a HiGHS instance, kept for warm re-solves.

    Parameters
    ----------
    problem
        The problem.
    threads
        Threads HiGHS may use; default 1.
    neighbours
        Arcs to and from each node's this many nearest nodes start in the
        LP; the others enter by pricing. Default 6.
    """

    def __init__(self, problem: OrienteeringProblem, threads: int = 1, neighbours: int = 6):
        self.problem = problem
        self.deadline = float("inf")
        p, n, s = problem, problem.n_nodes, problem.start
        if p.end is EndRule.FIXED:
            assert p.end_node is not None
            t, d_graph = p.end_node, p.distances
        else:
            t = n
            d_graph = np.zeros((n + 1, n + 1))
            d_graph[:n, :n] = p.distances
            if p.end is EndRule.CLOSED:
                d_graph[:n, n] = p.distances[:, s]
        self.terminal, self.n_graph = t, d_graph.shape[0]
        budget = np.inf if p.budget is None else p.budget * (1 + 1e-9) + 1e-9
        # reach tests use shortest-path distances: a detour may be shorter than a direct
        # arc when the distances break the triangle inequality (rounded TSPLIB distances)
        reach = d_graph if p.budget is None else shortest_distances(d_graph)
        to_end = reach[:, t]
        visit = [i for i in range(n) if i not in (s, t) and reach[s, i] + to_end[i] <= budget]
        self.visit_nodes = np.array(visit, dtype=np.int64)
        vs = self.visit_nodes
        tails = [np.full(vs.size, s), np.array([s])]
        heads = [vs, np.array([t])]
        if vs.size:
            ti, hj = np.meshgrid(vs, vs, indexing="ij")
            off = ti != hj
            tails += [ti[off], vs]
            heads += [hj[off], np.full(vs.size, t)]
        tail = np.concatenate(tails).astype(np.int64)
        head = np.concatenate(heads).astype(np.int64)
        keep = reach[s, tail] + d_graph[tail, head] + to_end[head] <= budget
        self.tail, self.head = tail[keep], head[keep]
        self.arc_len = d_graph[self.tail, self.head]
        self.n_all_arcs = int(self.tail.size)
        self.arc_index = {
            (int(a), int(b)): i for i, (a, b) in enumerate(zip(self.tail, self.head, strict=True))
        }
        self.arc_col = np.full(self.n_all_arcs, -1, dtype=np.int64)
        # the order rows, once added: "distance" (a column u per node, the distance
        # travelled on arrival) or "flow" (a column f per arc, the same on arrival over it)
        self.order: str | None = None
        self.u_col = np.full(self.n_graph, -1, dtype=np.int64)
        self.u_max = budget - to_end
        self.f_col = np.full(self.n_all_arcs, -1, dtype=np.int64)
        self.f_min = reach[s, self.tail] + self.arc_len
        self.f_max = np.minimum(
            budget - to_end[self.head], np.where(self.tail == s, self.arc_len, np.inf)
        )
        self.row_flow: dict[int, int] = {}
        self.n_cuts = 0
        self.integral = False
        self._interrupt_subscribed = False
        self.highs = new_highs()
        self.highs.setOptionValue("threads", int(threads))
        self.highs.setOptionValue("presolve", "off")  # re-solves start from the last basis
        self._build_structure(reach, budget)
        self.add_arcs(self._initial_arcs(neighbours))

    # ------------------------------------------------------------------ model
    def _initial_arcs(self, k: int) -> NDArray[np.int64]:
        s, t = self.problem.start, self.terminal
        near = np.zeros(self.n_all_arcs, dtype=bool)
        near |= (self.tail == s) | (self.head == t)
        inner = np.nonzero(~near)[0]
        if inner.size:
            for ends in (self.tail, self.head):
                order = np.lexsort((self.arc_len[inner], ends[inner]))
                sorted_ends = ends[inner][order]
                rank = np.arange(order.size) - np.searchsorted(sorted_ends, sorted_ends)
                near[inner[order[rank < k]]] = True
        return np.nonzero(near)[0]

    def _build_structure(self, reach: NDArray[np.float64], budget: float) -> None:
        p, h = self.problem, self.highs
        always = {p.start} | (
            {p.end_node} if p.end is EndRule.FIXED and p.end_node is not None else set()
        )
        constant_sets = {k for v in always for k in p.covers[v]}
        self.constant = float(sum(p.set_values[k] for k in constant_sets))
        self.y_of = {int(v): j for j, v in enumerate(self.visit_nodes)}
        coverers: dict[int, list[int]] = defaultdict(list)
        for v in self.visit_nodes:
            for k in p.covers[int(v)]:
                if k not in constant_sets:
                    coverers[k].append(int(v))
        prize = np.zeros(self.visit_nodes.size)
        merged: dict[tuple[int, ...], float] = defaultdict(float)
        for k, nodes in coverers.items():
            if len(nodes) == 1:
                prize[self.y_of[nodes[0]]] += p.set_values[k]
            else:
                merged[tuple(sorted(nodes))] += float(p.set_values[k])
        self.merged = [(key, val) for key, val in merged.items() if val > 0]
        self.n_visit, self.n_sets = int(self.visit_nodes.size), len(self.merged)
        self.z0 = self.n_visit
        costs = np.concatenate([prize, np.array([v for _, v in self.merged])])
        if costs.size:
            h.addVars(costs.size, np.zeros(costs.size), np.ones(costs.size))
            h.changeColsCost(costs.size, np.arange(costs.size, dtype=np.int32), costs)
        h.changeObjectiveSense(highspy.ObjSense.kMaximize)
        h.changeObjectiveOffset(self.constant)
        # rows without arcs yet; arcs enter with their coefficients in every row
        rows: list[Row] = [(1.0, 1.0, [], []), (1.0, 1.0, [], [])]  # out(s), in(t)
        self.row_in = {v: 2 + 2 * j for v, j in self.y_of.items()}
        self.row_out = {v: 3 + 2 * j for v, j in self.y_of.items()}
        for j in range(self.n_visit):
            rows += [(0.0, 0.0, [j], [-1.0]), (0.0, 0.0, [j], [-1.0])]
        self.row_budget = -1
        if p.budget is not None:
            self.row_budget = len(rows)
            rows.append((-_INF, p.budget, [], []))
            rows += self._conflict_rows(reach, budget)
        self.n_rows = 0
        self._add_rows(rows)
        self.ent_rows: list[int] = []
        self.ent_masks: list[NDArray[np.bool_]] = []
        self.ent_idle: list[int] = []
        for m, (members, _) in enumerate(self.merged):
            inside = np.zeros(self.n_graph, dtype=bool)
            inside[list(members)] = True
            self._add_entering([(inside, self.z0 + m)])
        self.n_base_rows = self.n_rows

    def _conflict_rows(self, reach: NDArray[np.float64], budget: float) -> list[Row]:
        """Rows ``y_i + y_j <= 1`` for the node pairs no path within the budget visits both."""
        vs, s, t = self.visit_nodes, self.problem.start, self.terminal
        one_way = reach[s, vs][:, None] + reach[np.ix_(vs, vs)] + reach[vs, t][None, :]
        apart = np.triu(np.minimum(one_way, one_way.T) > budget, 1)
        return [(-_INF, 1.0, [i, j], [1.0, 1.0]) for i, j in np.argwhere(apart).tolist()]

    def _add_rows(self, rows: list[Row]) -> None:
        if not rows:
            return
        starts: list[int] = []
        index: list[int] = []
        value: list[float] = []
        for _, _, idx, val in rows:
            starts.append(len(index))
            index.extend(idx)
            value.extend(val)
        self.highs.addRows(
            len(rows),
            np.array([r[0] for r in rows], dtype=np.float64),
            np.array([r[1] for r in rows], dtype=np.float64),
            len(index),
            np.array(starts, dtype=np.int32),
            np.array(index, dtype=np.int32),
            np.array(value, dtype=np.float64),
        )
        self.n_rows += len(rows)

    def _add_entering(self, cuts: list[tuple[NDArray[np.bool_], int]]) -> None:
        """Add rows ``x(δ⁻(S)) − col ≥ 0`` over the arcs in the model."""
        active = np.nonzero(self.arc_col >= 0)[0]
        rows: list[Row] = []
        for inside, col in cuts:
            enter = active[~inside[self.tail[active]] & inside[self.head[active]]]
            rows.append(
                (0.0, _INF, [*self.arc_col[enter].tolist(), col], [1.0] * enter.size + [-1.0])
            )
            self.ent_rows.append(self.n_rows + len(rows) - 1)
            self.ent_masks.append(inside)
            self.ent_idle.append(0)
        self._add_rows(rows)

    def add_arcs(self, arcs: NDArray[np.int64]) -> None:
        """Bring candidate arcs into the model, with their coefficients in every row."""
        arcs = arcs[self.arc_col[arcs] < 0]
        if arcs.size == 0:
            return
        s, t = self.problem.start, self.terminal
        tl, hd = self.tail[arcs], self.head[arcs]
        pos = np.arange(arcs.size)
        row_in = np.full(self.n_graph, -1, dtype=np.int64)
        row_out = np.full(self.n_graph, -1, dtype=np.int64)
        row_in[list(self.row_in)] = list(self.row_in.values())
        row_out[list(self.row_out)] = list(self.row_out.values())
        parts_pos = [pos[tl == s], pos[hd == t], pos[row_in[hd] >= 0], pos[row_out[tl] >= 0]]
        parts_row = [
            np.zeros((tl == s).sum(), dtype=np.int64),
            np.ones((hd == t).sum(), dtype=np.int64),
            row_in[hd][row_in[hd] >= 0],
            row_out[tl][row_out[tl] >= 0],
        ]
        parts_val = [np.ones(p.size) for p in parts_pos]
        if self.row_budget >= 0:
            parts_pos.append(pos)
            parts_row.append(np.full(arcs.size, self.row_budget, dtype=np.int64))
            parts_val.append(self.arc_len[arcs])
        if self.ent_rows:
            masks = np.array(self.ent_masks, dtype=bool)
            ent_rows = np.array(self.ent_rows, dtype=np.int64)
            for lo in range(0, arcs.size, 2048):
                sl = slice(lo, lo + 2048)
                r, c = np.nonzero(masks[:, hd[sl]] & ~masks[:, tl[sl]])
                parts_pos.append(c + lo)
                parts_row.append(ent_rows[r])
                parts_val.append(np.ones(c.size))
        all_pos = np.concatenate(parts_pos)
        order = np.argsort(all_pos, kind="stable")
        index = np.concatenate(parts_row)[order]
        value = np.concatenate(parts_val)[order]
        starts = np.searchsorted(all_pos[order], pos)
        first = self.highs.getNumCol()
        self.highs.addCols(
            arcs.size,
            -self.problem.alpha * self.arc_len[arcs],
            np.zeros(arcs.size),
            np.ones(arcs.size),
            index.size,
            starts.astype(np.int32),
            index.astype(np.int32),
            value.astype(np.float64),
        )
        self.arc_col[arcs] = first + np.arange(arcs.size)
        if self.order is not None:
            self._add_order_rows(arcs)
        if self.integral:
            cols = self.arc_col[arcs].astype(np.int32)
            self.highs.changeColsIntegrality(cols.size, cols, np.ones(cols.size, dtype=np.uint8))

    def add_order_rows(self, flow: bool = False) -> None:
        """Budget problems: rows on the distance travelled that no cycle can satisfy, for the MIP.

        A cycle of positive length breaks them, so the MIP returns paths
        without re-solves.  They are added for the MIP only: the LP cut loop's
        pricing and cut deletion know the connectivity rows alone.

        Parameters
        ----------
        flow
            False (default): a column ``u_i`` in ``[0, B − d(i, t)]`` per
            node (distance travelled on arrival) and, per arc ``ij`` between
            visit nodes or from the start, ``u_j ≥ u_i + d_ij`` when
            ``x_ij = 1`` (big-M rows: they bind integer points only).  True:
            a column ``f_ij`` per arc, the distance travelled on arrival over
            it, with ``(d(s, i) + d_ij) x_ij ≤ f_ij ≤ (B − d(j, t)) x_ij``
            and at each node the flow out equal to the flow in plus the length
            out.  A fractional path that runs past the budget breaks these
            too, so their LP is stronger, at two rows and a column per arc.
        """
        if self.order is not None or self.problem.budget is None:
            return
        if flow:
            self.order = "flow"
            nodes = [self.problem.start, *self.visit_nodes.tolist()]
            self.row_flow = {v: self.n_rows + k for k, v in enumerate(nodes)}
            self._add_rows([(0.0, 0.0, [], []) for _ in nodes])
        else:
            self.order = "distance"
            first = self.highs.getNumCol()
            ub = np.maximum(self.u_max[self.visit_nodes], 0.0)
            self.highs.addVars(ub.size, np.zeros(ub.size), ub)
            self.u_col[self.visit_nodes] = first + np.arange(ub.size)
        self._add_order_rows(np.nonzero(self.arc_col >= 0)[0])

    def _add_order_rows(self, arcs: NDArray[np.int64]) -> None:
        if self.order == "flow":
            self._add_flow(arcs)
        else:
            self._add_distance_rows(arcs)

    def _add_distance_rows(self, arcs: NDArray[np.int64]) -> None:
        """Distance-order rows of ``arcs`` (whose ``x`` columns exist) into visit nodes."""
        s = self.problem.start
        rows: list[Row] = []
        for a in arcs[self.u_col[self.head[arcs]] >= 0].tolist():
            i, j, d = int(self.tail[a]), int(self.head[a]), float(self.arc_len[a])
            x, uj = int(self.arc_col[a]), int(self.u_col[j])
            if i == s:
                rows.append((0.0, _INF, [uj, x], [1.0, -d]))  # u_j ≥ d_sj x_sj
            else:  # u_j − u_i ≥ d_ij − M (1 − x_ij) with M = max u_i
                big = float(self.u_max[i])
                rows.append((-big, _INF, [uj, int(self.u_col[i]), x], [1.0, -1.0, -(d + big)]))
        self._add_rows(rows)

    def _add_flow(self, arcs: NDArray[np.int64]) -> None:
        """Flow columns of ``arcs`` (whose ``x`` columns exist) and their rows."""
        h, first = self.highs, self.highs.getNumCol()
        self.f_col[arcs] = first + np.arange(arcs.size)
        index: list[int] = []
        value: list[float] = []
        starts: list[int] = []
        for a in arcs.tolist():
            starts.append(len(index))
            for node, sign in ((int(self.tail[a]), 1.0), (int(self.head[a]), -1.0)):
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
            x, fa = int(self.arc_col[a]), int(self.f_col[a])
            h.changeCoeff(self.row_flow[int(self.tail[a])], x, -float(self.arc_len[a]))
            rows.append((-_INF, 0.0, [fa, x], [1.0, -float(self.f_max[a])]))
            rows.append((0.0, _INF, [fa, x], [1.0, -float(self.f_min[a])]))
        self._add_rows(rows)

    @property
    def n_arcs(self) -> int:
        """Number of arcs in the model now."""
        return int((self.arc_col >= 0).sum())

    @property
    def n_cols(self) -> int:
        """Number of columns."""
        return int(self.highs.getNumCol())

    # ------------------------------------------------------------ solutions
    def arc_values(self, col_values: NDArray[np.float64]) -> NDArray[np.float64]:
        """Value of every candidate arc (0 for those not in the model)."""
        x = np.zeros(self.n_all_arcs)
        active = self.arc_col >= 0
        x[active] = col_values[self.arc_col[active]]
        return x

    def visits_of(self, col_values: NDArray[np.float64]) -> NDArray[np.float64]:
        """Per original node, its ``y`` value (1 for nodes always visited)."""
        p = self.problem
        out = np.zeros(p.n_nodes)
        out[self.visit_nodes] = col_values[: self.n_visit]
        out[p.start] = 1.0
        if p.end is EndRule.FIXED and p.end_node is not None:
            out[p.end_node] = 1.0
        return out

    def path_from(self, col_values: NDArray[np.float64]) -> tuple[list[int], list[list[int]]]:
        """The path from the start in an integer solution, and the cycles beside it."""
        x = self.arc_values(col_values)
        chosen = np.nonzero(x > 0.5)[0]
        succ = {int(self.tail[a]): int(self.head[a]) for a in chosen}
        p = self.problem
        path, v, seen = [p.start], p.start, {p.start}
        while v in succ and succ[v] != self.terminal:
            v = succ[v]
            if v in seen:
                break
            path.append(v)
            seen.add(v)
        if p.end is EndRule.FIXED:
            path.append(self.terminal)
        elif p.end is EndRule.CLOSED and len(path) > 1:
            path.append(p.start)
        seen.add(self.terminal)
        cycles: list[list[int]] = []
        for u in list(succ):
            if u in seen:
                continue
            cyc, w = [], u
            while w not in seen:
                seen.add(w)
                cyc.append(w)
                w = succ.get(w, w)
            cycles.append(cyc)
        return path, cycles

    def columns_of(self, path: list[int]) -> NDArray[np.float64]:
        """The column values of a feasible path (for a warm start); its arcs enter the model."""
        p = self.problem
        nodes = list(path)
        if p.end is EndRule.FREE:
            nodes.append(self.terminal)
        elif p.end is EndRule.CLOSED:
            nodes = [*(nodes[:-1] if len(nodes) > 1 else nodes), self.terminal]
        arcs = np.array(
            [self.arc_index[(a, b)] for a, b in itertools.pairwise(nodes)], dtype=np.int64
        )
        self.add_arcs(arcs)
        col = np.zeros(self.n_cols)
        col[self.arc_col[arcs]] = 1.0
        travelled = np.cumsum(self.arc_len[arcs])
        if self.order == "distance":
            inner = self.u_col[self.head[arcs]] >= 0
            col[self.u_col[self.head[arcs]][inner]] = travelled[inner]
        elif self.order == "flow":
            col[self.f_col[arcs]] = travelled
        on = set(path)
        for v, j in self.y_of.items():
            col[j] = 1.0 if v in on else 0.0
        for m, (cov, _) in enumerate(self.merged):
            col[self.z0 + m] = 1.0 if on.intersection(cov) else 0.0
        return col

    # ----------------------------------------------------------------- cuts
    def fractional_cuts(
        self, col_values: NDArray[np.float64]
    ) -> list[tuple[NDArray[np.bool_], int]]:
        """Violated connectivity rows of a fractional point, by maximum flow from the start.

        For a node ``i``: ``x(δ⁻(S)) ≥ y_i`` for ``S ∋ i``; for a merged set
        ``m``: ``x(δ⁻(S)) ≥ z_m`` for ``S ⊇ C_m``.  Both hold for every path.
        """
        x = self.arc_values(col_values)
        y = col_values[: self.n_visit]
        z = col_values[self.z0 : self.z0 + self.n_sets]
        support = x > 1e-9
        tails, heads = self.tail[support], self.head[support]
        s = self.problem.start
        cuts: list[tuple[NDArray[np.bool_], int]] = []
        graph = ResidualGraph(self.n_graph, tails, heads, x[support])

        reach = self._widest_paths(tails, heads, x[support])
        node_reach = reach[self.visit_nodes]
        set_reach = np.array([reach[list(nodes)].max() for nodes, _ in self.merged])
        node_open = (y > _EPS) & (node_reach < y - _EPS)
        set_open = (z > _EPS) & (set_reach < z - _EPS) if self.n_sets else np.zeros(0, dtype=bool)
        set_members = self._set_members()

        def record(inside: NDArray[np.bool_], col: int) -> None:
            """Add the row of the target; nodes and sets the same S cuts off wait a round."""
            cuts.append((inside, col))
            enter = float(x[~inside[self.tail] & inside[self.head]].sum())
            node_open[node_open & inside[self.visit_nodes] & (y > enter + _EPS)] = False
            if self.n_sets:
                within = ~(set_members & ~inside[None, :]).any(axis=1)
                set_open[set_open & within & (z > enter + _EPS)] = False

        for j in np.argsort(-y, kind="stable"):
            if not node_open[j]:
                continue
            inside = graph.min_cut(s, [int(self.visit_nodes[j])], float(y[j]) - _EPS)
            node_open[j] = False
            if inside is not None:
                record(inside, int(j))
        for m in np.argsort(-z, kind="stable"):
            if not set_open[m]:
                continue
            inside = graph.min_cut(s, list(self.merged[m][0]), float(z[m]) - _EPS)
            set_open[m] = False
            if inside is not None:
                record(inside, self.z0 + int(m))
        return cuts

    def _set_members(self) -> NDArray[np.bool_]:
        if not hasattr(self, "_members"):
            members = np.zeros((self.n_sets, self.n_graph), dtype=bool)
            for m, (nodes, _) in enumerate(self.merged):
                members[m, list(nodes)] = True
            self._members = members
        return self._members

    def _widest_paths(
        self, tails: NDArray[np.int64], heads: NDArray[np.int64], caps: NDArray[np.float64]
    ) -> NDArray[np.float64]:
        """Bottleneck capacity of the widest path from the start to every node: a lower
        bound on its maximum flow, so a node it already serves needs no flow computed."""
        out: dict[int, list[tuple[int, float]]] = defaultdict(list)
        for a, b, c in zip(tails.tolist(), heads.tolist(), caps.tolist(), strict=True):
            out[a].append((b, c))
        width = np.zeros(self.n_graph)
        s = self.problem.start
        width[s] = np.inf
        heap = [(-np.inf, s)]
        done = np.zeros(self.n_graph, dtype=bool)
        while heap:
            w, v = heapq.heappop(heap)
            if done[v]:
                continue
            done[v] = True
            for u, c in out[v]:
                cand = min(-w, c)
                if cand > width[u]:
                    width[u] = cand
                    heapq.heappush(heap, (-cand, u))
        return width

    def cycle_cuts(self, cycles: list[list[int]]) -> list[tuple[NDArray[np.bool_], int]]:
        """Rows that cut off the given cycles of an integer solution."""
        cuts: list[tuple[NDArray[np.bool_], int]] = []
        for cyc in cycles:
            inside = np.zeros(self.n_graph, dtype=bool)
            inside[cyc] = True
            cuts.extend((inside, self.y_of[v]) for v in cyc if v in self.y_of)
        return cuts

    def add_cuts(self, cuts: list[tuple[NDArray[np.bool_], int]]) -> None:
        """Add connectivity rows to the model."""
        self._add_entering(cuts)
        self.n_cuts += len(cuts)

    def drop_idle_cuts(self, max_idle: int) -> int:
        """Delete the cuts whose slack has been basic for more than ``max_idle`` solves.

        Only rows with a basic slack go, so the basis stays valid; the LP
        stays a relaxation (every row left is valid) and a cut dropped too
        early is separated again.  Returns the number of rows deleted.
        """
        # entering rows: one per merged set (kept), then the cuts in rows n_base_rows, …
        first = self.n_sets
        if first == len(self.ent_rows):
            return 0
        basic = np.asarray(self.highs.getBasis().row_status) == highspy.HighsBasisStatus.kBasic
        idle = np.where(
            basic[self.n_base_rows : self.n_rows], np.array(self.ent_idle[first:]) + 1, 0
        )
        drop = np.nonzero(idle > max_idle)[0]
        self.ent_idle[first:] = idle.tolist()
        if drop.size == 0:
            return 0
        self.highs.deleteRows(drop.size, (self.n_base_rows + drop).astype(np.int32))
        keep = [*range(first), *(first + np.nonzero(idle <= max_idle)[0]).tolist()]
        self.ent_masks = [self.ent_masks[k] for k in keep]
        self.ent_idle = [self.ent_idle[k] for k in keep]
        self.n_rows -= int(drop.size)
        self.ent_rows = [*self.ent_rows[:first], *range(self.n_base_rows, self.n_rows)]
        return int(drop.size)

    # -------------------------------------------------------------- pricing
    def reduced_costs(self, row_duals: NDArray[np.float64]) -> NDArray[np.float64]:
        """Reduced cost ``c_a − Σ_r π_r A_ra`` of every candidate arc under the row duals ``π``."""
        s, t = self.problem.start, self.terminal
        pi = np.asarray(row_duals)
        dual_in = np.zeros(self.n_graph)
        dual_out = np.zeros(self.n_graph)
        for v, r in self.row_in.items():
            dual_in[v] = pi[r]
        for v, r in self.row_out.items():
            dual_out[v] = pi[r]
        price = dual_in[self.head] + dual_out[self.tail]
        price += np.where(self.tail == s, pi[0], 0.0) + np.where(self.head == t, pi[1], 0.0)
        if self.row_budget >= 0:
            price += pi[self.row_budget] * self.arc_len
        if self.ent_rows:
            masks = np.array(self.ent_masks, dtype=np.float64)
            w = pi[np.array(self.ent_rows)]
            into = w @ masks  # Σ_r π_r [j ∈ S_r]
            both = masks.T @ (w[:, None] * masks)  # Σ_r π_r [i ∈ S_r][j ∈ S_r]
            price += into[self.head] - both[self.tail, self.head]
        return np.asarray(-self.problem.alpha * self.arc_len - price, dtype=np.float64)

    # -------------------------------------------------------------- solving
    def _subscribe_interrupt(self) -> None:
        if self._interrupt_subscribed:
            return

        def stop(event: object) -> None:
            if time.perf_counter() > self.deadline:
                event.interrupt()  # type: ignore[attr-defined]

        for hook in (
            self.highs.cbSimplexInterrupt,
            self.highs.cbIpmInterrupt,
            self.highs.cbMipInterrupt,
        ):
            hook.subscribe(stop)
        self._stop = stop
        self._interrupt_subscribed = True

    def close(self) -> None:
        """Release HiGHS: its callbacks hold the model in a cycle the collector cannot see."""
        if self._interrupt_subscribed:
            for hook in (
                self.highs.cbSimplexInterrupt,
                self.highs.cbIpmInterrupt,
                self.highs.cbMipInterrupt,
            ):
                hook.unsubscribe(self._stop)
            self._interrupt_subscribed = False
        self.highs.clear()

    def set_integrality(self, integral: bool) -> None:
        """Make ``x`` and ``y`` integer (MIP) or continuous (LP)."""
        cols = np.concatenate([np.arange(self.n_visit), self.arc_col[self.arc_col >= 0]]).astype(
            np.int32
        )
        code = 1 if integral else 0  # HighsVarType: 0 continuous, 1 integer
        self.integral = integral
        self.highs.changeColsIntegrality(cols.size, cols, np.full(cols.size, code, dtype=np.uint8))

    def run(self, deadline: float) -> highspy.HighsModelStatus:
        """Solve the model as it stands, stopping at the wall-clock ``deadline``."""
        self.deadline = deadline
        self._subscribe_interrupt()
        # HiGHS polls its interrupt coarsely in places: its own limit is set a little earlier
        # and HiGHS measures its limit on a clock that runs on across re-solves
        remaining = deadline - time.perf_counter()
        own = max(remaining - min(0.1 * remaining, 1.0), 1e-3)
        self.highs.setOptionValue("time_limit", float(self.highs.getRunTime()) + own)
        self.highs.run()
        return self.highs.getModelStatus()

    def solve_lp(
        self,
        deadline: float,
        max_rounds: int = 10_000,
        max_new_arcs: int = 2000,
        good_enough: Callable[[float], bool] | None = None,
    ) -> LpRelaxation:
        """The LP relaxation, re-solved with cuts and priced arcs until none is left."""
        if self.order is not None:
            # pricing and idle-cut deletion know the connectivity rows only
            raise RuntimeError("the LP cut loop cannot run once the order rows are in the model")
        self.set_integrality(False)
        best = LpRelaxation(float("inf"), self.visits_of(np.ones(self.n_cols)), 0, 0, False)
        rounds = 0
        while rounds < max_rounds and time.perf_counter() < deadline:
            status = self.run(deadline)
            rounds += 1
            if status != highspy.HighsModelStatus.kOptimal:
                break
            solution = self.highs.getSolution()
            cols = np.array(solution.col_value)
            value = float(self.highs.getInfo().objective_function_value)
            rc = self.reduced_costs(np.array(solution.row_dual))
            positive = (self.arc_col < 0) & (rc > 1e-7)
            bound = value + float(rc[positive].sum())
            if bound <= best.bound:
                best = LpRelaxation(
                    bound,
                    self.visits_of(cols),
                    rounds,
                    self.n_cuts,
                    False,
                    rc,
                    self.arc_values(cols),
                )
            if good_enough is not None and good_enough(best.bound):
                break
            cuts = self.fractional_cuts(cols)
            self.drop_idle_cuts(_MAX_IDLE)
            if not cuts and not positive.any():
                best.complete = best.bound == bound
                break
            if positive.any():
                enter = np.nonzero(positive)[0]
                self.add_arcs(enter[np.argsort(-rc[enter])[:max_new_arcs]])
            self.add_cuts(cuts)
        best.rounds, best.cuts = rounds, self.n_cuts
        return best

    def restrict_for_mip(
        self, lp: LpRelaxation, incumbent: float, max_arcs: int | None = None, cap: bool = False
    ) -> Restriction | None:
        """Keep in the model only arcs a path better than ``incumbent`` may use.

        At the LP of ``lp.bound`` ``U`` (every candidate arc priced), raising
        an arc at 0 to 1 costs at least its reduced cost ``|r|``: a path
        using it is worth at most ``U + r``.  Arcs with ``U + r`` below the
        incumbent are fixed to 0 (in the model) or left out (not in it); the
        others are brought in.  If more than ``max_arcs`` would be left,
        returns None (the model unchanged), or with ``cap`` keeps the
        ``max_arcs`` arcs of highest ``U + r`` only: the highest ``U + r`` of
        the arcs left out then bounds every path that uses one of them
        (:attr:`Restriction.outside_bound`).
        """
        if lp.arc_reduced_costs is None or lp.arc_values is None or not np.isfinite(lp.bound):
            missing = np.nonzero(self.arc_col < 0)[0]
            if max_arcs is not None and self.n_all_arcs > max_arcs:
                return None
            self.add_arcs(missing)
            return Restriction(0, int(missing.size), -np.inf)
        margin = 1e-6 * max(1.0, abs(incumbent))
        if self.problem.objective_step:
            # an improving path is worth at least the incumbent + a step
            margin = -(1.0 - 1e-6) * self.problem.objective_step
        worth = np.where(lp.arc_values > 1e-9, np.inf, lp.bound + lp.arc_reduced_costs)
        useless = worth < incumbent - margin
        outside = -np.inf
        if max_arcs is not None and int((~useless).sum()) > max_arcs:
            if not cap:
                return None
            # the arcs the LP uses always stay, so the restricted model has its optimum
            keep = max(max_arcs, 2 * int(np.isinf(worth).sum()))
            order = np.argsort(-worth, kind="stable")
            if keep < order.size and worth[order[keep]] >= incumbent - margin:
                useless[order[:keep]] = False
                useless[order[keep:]] = True
                outside = float(worth[order[keep]])
        needed = np.nonzero(~useless & (self.arc_col < 0))[0]
        self.add_arcs(needed)
        fixed = self.arc_col[useless & (self.arc_col >= 0)]
        for cols, upper in (
            (fixed, 0.0),
            (self.arc_col[~useless & (self.arc_col >= 0)], 1.0),  # fixed by an earlier call
        ):
            self.highs.changeColsBounds(
                cols.size, cols.astype(np.int32), np.zeros(cols.size), np.full(cols.size, upper)
            )
        return Restriction(int(fixed.size), int(needed.size), outside)
