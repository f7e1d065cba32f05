"""The team's MIP: a two-index flow model per class of identical vehicles, on HiGHS.

Vehicles with the same start, end and budget form a class ``c`` of ``m_c``
vehicles; each class has its own arcs (its candidate arcs,
:class:`~recon_opt.solver.arcs.CandidateArcs`, without the other vehicles'
starts and ends) and, per arc, a binary ``x_a`` and a flow ``f_a``: the
distance travelled on arrival over it (Bianchessi, Mansini & Speranza 2018
give this formulation for the team orienteering problem; with one class it is
theirs, with several it is one copy per class, the three-index model's
symmetry reduced to the classes).

    maximise   Σ_m v_m z_m + Σ_i p_i y_i − α Σ_c Σ_a d_a x_a + const
    subject to out_c(s_c) = m_c,  in_c(t_c) = m_c,  in_c(i) = out_c(i)
               Σ_c in_c(i) = y_i ≤ 1                 (a node counts for one vehicle)
               f(δ⁺_c(i)) − f(δ⁻_c(i)) = Σ_{a ∈ δ⁺_c(i)} d_a x_a   (flow grows by each leg)
               (d(s_c, i) + d_ij) x_ij ≤ f_ij ≤ (B_c − d(j, t_c)) x_ij
               Σ_a d_a x_a ≤ m_c B_c,   z_m ≤ Σ_{i ∈ C_m} y_i

The flow makes every path from ``s_c`` within ``B_c`` and forbids cycles of
positive length, so every integer point with positive-length arcs is a plan;
a cycle of zero length (distinct points at one place) is not a plan and is
dropped when the point is read (:meth:`TeamModel.plan_from`), so the model's
optimum may exceed the best plan's value but never falls below it: its dual
bound is a bound.  The direct arc ``s_c → t_c`` takes up to ``m_c``
vehicles that stay put.
"""

from __future__ import annotations

import itertools
from collections import defaultdict
from dataclasses import dataclass

import highspy
import numpy as np
from numpy.typing import NDArray

from recon_opt.models import EndRule, OrienteeringProblem
from recon_opt.solver.arcs import CandidateArcs
from recon_opt.solver.cuts import Row, add_rows
from recon_opt.solver.highs import InterruptibleHighs
from recon_opt.solver.model import set_prizes

__all__ = ["TeamModel", "connectivity_rows", "vehicle_classes"]

_INF = highspy.kHighsInf


def vehicle_classes(problem: OrienteeringProblem) -> list[list[int]]:
    """The vehicles grouped by start, end and budget, in order of their first member."""
    groups: dict[tuple[object, ...], list[int]] = defaultdict(list)
    for k, v in enumerate(problem.vehicles):
        groups[(v.start, v.end, v.end_node, v.budget)].append(k)
    return list(groups.values())


@dataclass
class _Class:
    """One class of identical vehicles: its members, its arcs and their columns."""

    members: list[int]
    sub: OrienteeringProblem
    arcs: CandidateArcs
    keep: NDArray[np.int64]
    """The candidate arcs the class uses (none through another vehicle's start or end)."""
    x0: int
    """The column of the first kept arc's ``x``; its ``f`` is ``len(keep)`` further."""

    @property
    def tail(self) -> NDArray[np.int64]:
        return self.arcs.tail[self.keep]

    @property
    def head(self) -> NDArray[np.int64]:
        return self.arcs.head[self.keep]

    @property
    def length(self) -> NDArray[np.float64]:
        return self.arcs.length[self.keep]


class TeamModel:
    """The team MIP of ``problem`` (see the module docstring) on a HiGHS instance.

    Parameters
    ----------
    problem
        A team problem (two or more vehicles, coverage objective).
    threads
        Threads HiGHS may use; default 1.
    flow
        With the flow columns and rows (default).  Without them the model keeps the degree,
        visit, budget (``Σ d x ≤ m_c B_c``), clique and connectivity rows only: a weaker
        relaxation whose LP takes a fraction of the time (100 points: 0.6 s against 7 s
        here), for a bound on large problems; its integer points need not be plans.
    """

    def __init__(self, problem: OrienteeringProblem, threads: int = 1, flow: bool = True):
        self.problem = p = problem
        self.flow = flow
        self.engine = InterruptibleHighs(threads)
        self.highs = self.engine.highs
        terminals = _terminals(p)
        self.classes = self.classes_of(p)
        visit = {int(v) for c in self.classes for v in c.arcs.visit_nodes} - terminals
        self.visit_nodes = np.array(sorted(visit), dtype=np.int64)
        self.constant, prize, self.merged = set_prizes(p, self.visit_nodes, set(terminals))
        self.y_of = {int(v): j for j, v in enumerate(self.visit_nodes)}
        self.n_visit = int(self.visit_nodes.size)
        self.z0 = self.n_visit
        self._build(prize)

    @staticmethod
    def classes_of(problem: OrienteeringProblem) -> list[_Class]:
        """The classes of ``problem``'s vehicles with their arcs (no column yet)."""
        terminals = _terminals(problem)
        classes = []
        for members in vehicle_classes(problem):
            sub = problem.vehicle_problem(members[0])
            arcs = CandidateArcs.of(sub)
            foreign = np.zeros(arcs.n_graph, dtype=bool)
            others = [v for v in terminals if v not in (sub.start, arcs.terminal)]
            foreign[np.array(others, dtype=np.int64)] = True
            keep = np.nonzero(~foreign[arcs.tail] & ~foreign[arcs.head])[0]
            classes.append(_Class(members, sub, arcs, keep, -1))
        return classes

    # ------------------------------------------------------------ structure
    def _build(self, prize: NDArray[np.float64]) -> None:
        h = self.highs
        values = np.array([v for _, v in self.merged])
        cost = np.concatenate([prize, values])
        h.addVars(cost.size, np.zeros(cost.size), np.ones(cost.size))
        h.changeColsCost(cost.size, np.arange(cost.size, dtype=np.int32), cost)
        h.changeObjectiveSense(highspy.ObjSense.kMaximize)
        h.changeObjectiveOffset(self.constant)
        rows: list[Row] = []
        # a node counts for one vehicle: Σ_c in_c(i) − y_i = 0 (arcs added below)
        visit_row = {v: len(rows) + j for v, j in self.y_of.items()}
        rows += [(0.0, 0.0, [j], [-1.0]) for j in range(self.n_visit)]
        for m, (members, _) in enumerate(self.merged):  # z_m − Σ y_i ≤ 0
            rows.append(
                (
                    -_INF,
                    0.0,
                    [self.z0 + m] + [self.y_of[v] for v in members],
                    [1.0] + [-1.0] * len(members),
                )
            )
        rows += self._clique_rows()
        add_rows(h, rows)
        for c in self.classes:
            self._add_class(c, visit_row)

    def _clique_rows(self) -> list[Row]:
        """``Σ_{i ∈ Q} y_i ≤ m`` for the sets ``Q`` of more than ``m`` nodes no two of which
        one path within its budget visits (``m`` the vehicles that may visit any of them),
        grown greedily from each node of the conflict graph, most conflicts first."""
        conflict = np.ones((self.n_visit, self.n_visit), dtype=bool)
        for c in self.classes:  # two nodes conflict if no vehicle visits both
            vs = np.array(
                [self.y_of[int(v)] for v in c.arcs.visit_nodes if int(v) in self.y_of],
                dtype=np.int64,
            )
            both = np.zeros_like(conflict)
            both[np.ix_(vs, vs)] = True
            for i, j in c.arcs.conflicts():
                a, b = (
                    self.y_of.get(int(c.arcs.visit_nodes[i])),
                    self.y_of.get(int(c.arcs.visit_nodes[j])),
                )
                if a is not None and b is not None:
                    both[a, b] = both[b, a] = False
            conflict &= ~both
        np.fill_diagonal(conflict, False)
        m = self.problem.n_vehicles
        degree = conflict.sum(axis=1)
        seen: set[tuple[int, ...]] = set()
        rows: list[Row] = []
        for first in np.argsort(-degree, kind="stable").tolist():
            if degree[first] < m:
                break
            clique = [first]
            cands = np.nonzero(conflict[first])[0]
            for v in cands[np.argsort(-degree[cands], kind="stable")].tolist():
                if conflict[v, clique].all():
                    clique.append(v)
            key = tuple(sorted(clique))
            if len(clique) > m and key not in seen:
                seen.add(key)
                rows.append((-_INF, float(m), list(key), [1.0] * len(key)))
        return rows

    def _add_class(self, c: _Class, visit_row: dict[int, int]) -> None:
        h, arcs, alpha = self.highs, c.arcs, self.problem.alpha
        s, t, m = c.sub.start, arcs.terminal, len(c.members)
        tail, head, length = c.tail, c.head, c.length
        n = tail.size
        first_row = int(h.getNumRow())
        nodes = sorted({int(v) for v in np.concatenate([tail, head])} - {s, t})
        bal = {v: first_row + 2 + 2 * k for k, v in enumerate(nodes)}  # in − out = 0
        flow = {v: first_row + 3 + 2 * k for k, v in enumerate(nodes)}  # f out − f in − d x
        budget_row = first_row + 2 + 2 * len(nodes)
        bound = np.inf if c.sub.budget is None else c.sub.budget * m
        rows: list[Row] = [(float(m), float(m), [], []), (float(m), float(m), [], [])]
        rows += [(0.0, 0.0, [], []) for _ in range(2 * len(nodes))]
        rows.append((-_INF, float(bound) if np.isfinite(bound) else _INF, [], []))
        add_rows(h, rows)
        c.x0 = int(h.getNumCol())
        # x columns: out(s), in(t), balance at both ends, visit row at the head, flow rows
        # (−d at the tail), the budget row
        x_entries = []
        for a in range(n):
            i, j, d = int(tail[a]), int(head[a]), float(length[a])
            entries = [(first_row, 1.0)] if i == s else [(bal[i], -1.0)]
            if i != s and self.flow:
                entries.append((flow[i], -d))
            if j == t:
                entries.append((first_row + 1, 1.0))
            else:
                entries += [(bal[j], 1.0), (visit_row[j], 1.0)]
            x_entries.append([*entries, (budget_row, d)])
        upper = np.where((tail == s) & (head == t), float(m), 1.0)
        _add_columns(h, -alpha * length, upper, x_entries)
        if not self.flow:
            return
        # f columns: +1 in the flow row of the tail, −1 in that of the head
        reach, to_end = arcs.reach[s], arcs.to_end
        f_min = reach[tail] + length
        f_max = np.maximum(
            np.minimum(arcs.budget - to_end[head], np.where(tail == s, length, np.inf)), f_min
        )
        f_entries = [
            [(flow[v], sign) for v, sign in ((int(i), 1.0), (int(j), -1.0)) if v in flow]
            for i, j in zip(tail, head, strict=True)
        ]
        f_upper = np.where(np.isfinite(f_max), f_max * upper, _INF)
        _add_columns(h, np.zeros(n), f_upper, f_entries)
        x, f = c.x0 + np.arange(n), c.x0 + n + np.arange(n)
        link: list[Row] = []
        for a in range(n):
            if np.isfinite(f_max[a]):
                link.append((-_INF, 0.0, [int(f[a]), int(x[a])], [1.0, -float(f_max[a])]))
            link.append((0.0, _INF, [int(f[a]), int(x[a])], [1.0, -float(f_min[a])]))
        add_rows(h, link)

    def separate(self, col_values: NDArray[np.float64], tolerance: float = 1e-3) -> int:
        """Add the connectivity rows an LP point breaks, ``x_c(δ⁻(S)) ≥ in_c(i)`` for a node
        ``i`` of a set ``S`` without the class's start (a vehicle that reaches ``i`` enters
        ``S``), one per node at most, from minimum cuts; returns how many were added."""
        rows = [
            row
            for c in self.classes
            for row in connectivity_rows(c, col_values[c.x0 : c.x0 + c.keep.size], tolerance)
        ]
        add_rows(self.highs, rows)
        return len(rows)

    def everything(self) -> float:
        """The value of visiting every node some vehicle can reach: a bound on every plan
        (with ``α`` = 0 or more), the one there is before the LP ends."""
        return self.constant + float(
            self.highs.getLp().col_cost_[: self.z0 + len(self.merged)].sum()
        )

    def set_integrality(self, integral: bool) -> None:
        """Make ``y`` and every ``x`` integer (MIP) or continuous (LP)."""
        cols = [np.arange(self.n_visit)]
        cols += [c.x0 + np.arange(c.keep.size) for c in self.classes]
        idx = np.concatenate(cols).astype(np.int32)
        kind = np.full(idx.size, 1 if integral else 0, dtype=np.uint8)
        self.highs.changeColsIntegrality(idx.size, idx, kind)

    @property
    def n_arcs(self) -> int:
        """The arcs of all classes."""
        return sum(c.keep.size for c in self.classes)

    def close(self) -> None:
        """Release HiGHS."""
        self.engine.close()

    # ------------------------------------------------------------ solutions
    def plan_from(self, col_values: NDArray[np.float64]) -> list[list[int]]:
        """One path per vehicle from an integer point (a zero-length cycle beside the paths
        is dropped; vehicles of a class in order, those that stay put last)."""
        plan: list[list[int]] = [[] for _ in range(self.problem.n_vehicles)]
        for c in self.classes:
            s, t, sub = c.sub.start, c.arcs.terminal, c.sub
            x = np.rint(col_values[c.x0 : c.x0 + c.keep.size]).astype(np.int64)
            succ: dict[int, int] = {}
            firsts: list[int] = []
            for a in np.nonzero(x > 0)[0].tolist():
                i, j = int(c.tail[a]), int(c.head[a])
                if i == s:
                    firsts += [j] * int(x[a])
                else:
                    succ[i] = j
            paths = []
            for j in firsts:
                path, seen = [s], {s}
                while j != t and j not in seen and len(path) <= self.problem.n_nodes:
                    path.append(j)
                    seen.add(j)
                    j = succ.get(j, t)
                paths.append(_convention(sub, path, t))
            paths.sort(key=len, reverse=True)
            for k, member in enumerate(c.members):
                plan[member] = paths[k] if k < len(paths) else _convention(sub, [s], t)
        return plan

    def columns_of(self, plan: list[list[int]]) -> NDArray[np.float64]:
        """The column values of a feasible plan (a MIP warm start)."""
        col = np.zeros(int(self.highs.getNumCol()))
        visited: set[int] = set()
        for c in self.classes:
            pairs = zip(c.tail.tolist(), c.head.tolist(), strict=True)
            index = {pair: a for a, pair in enumerate(pairs)}
            for member in c.members:
                nodes = _graph_nodes(c.sub, plan[member], c.arcs.terminal)
                travelled = 0.0
                for i, j in itertools.pairwise(nodes):
                    a = index[(i, j)]
                    travelled += float(c.length[a])
                    col[c.x0 + a] += 1.0
                    col[c.x0 + c.keep.size + a] += travelled
                visited |= set(nodes[1:-1])
        for v, j in self.y_of.items():
            col[j] = 1.0 if v in visited else 0.0
        for m, (cov, _) in enumerate(self.merged):
            col[self.z0 + m] = 1.0 if visited.intersection(cov) else 0.0
        return col


def connectivity_rows(c: _Class, x: NDArray[np.float64], tolerance: float) -> list[Row]:
    """The connectivity rows of class ``c`` that its arc values ``x`` break by more than
    ``tolerance`` (see :meth:`TeamModel.separate`)."""
    tail, head, n_graph = c.tail, c.head, c.arcs.n_graph
    support = np.nonzero(x > 1e-9)[0]
    from recon_opt.solver.mincut import ResidualGraph  # numba, imported when first needed

    graph = ResidualGraph(n_graph, tail[support], head[support], x[support])
    inflow = np.bincount(head[support], weights=x[support], minlength=n_graph)
    covered = np.zeros(n_graph, dtype=bool)
    rows: list[Row] = []
    for i in np.argsort(-inflow).tolist():
        if inflow[i] <= tolerance or i == c.arcs.terminal or covered[i]:
            continue
        side = graph.min_cut(c.sub.start, [i], float(inflow[i]) - tolerance)
        if side is None:
            continue
        covered |= side
        coef: dict[int, float] = defaultdict(float)
        for a in np.nonzero(side[head] & ~side[tail])[0].tolist():
            coef[c.x0 + a] += 1.0
        for a in np.nonzero(head == i)[0].tolist():
            coef[c.x0 + a] -= 1.0
        cols = [k for k, v in coef.items() if v != 0.0]
        rows.append((0.0, _INF, cols, [coef[k] for k in cols]))
    return rows


def _add_columns(
    h: highspy.Highs,
    cost: NDArray[np.float64],
    upper: NDArray[np.float64],
    entries: list[list[tuple[int, float]]],
) -> None:
    """Columns from 0 to ``upper`` with their ``(row, value)`` entries, in one call."""
    starts = np.cumsum([0] + [len(e) for e in entries])[:-1].astype(np.int32)
    index = np.array([r for e in entries for r, _ in e], dtype=np.int32)
    value = np.array([v for e in entries for _, v in e], dtype=np.float64)
    n = len(entries)
    h.addCols(n, cost, np.zeros(n), upper, index.size, starts, index, value)


def _terminals(problem: OrienteeringProblem) -> set[int]:
    """The nodes the vehicles start or (fixed) end at."""
    return {v.start for v in problem.vehicles} | {
        v.end_node for v in problem.vehicles if v.end is EndRule.FIXED and v.end_node is not None
    }


def _convention(sub: OrienteeringProblem, path: list[int], terminal: int) -> list[int]:
    """A path of the graph (start to before the terminal) in the problem's convention."""
    if sub.end is EndRule.FIXED:
        return [*path, terminal]
    if sub.end is EndRule.CLOSED and len(path) > 1:
        return [*path, sub.start]
    return path


def _graph_nodes(sub: OrienteeringProblem, path: list[int], terminal: int) -> list[int]:
    """A path in the problem's convention as nodes of the graph, the terminal last."""
    if sub.end is EndRule.FIXED:
        return list(path)
    body = path[:-1] if sub.end is EndRule.CLOSED and len(path) > 1 else list(path)
    return [*body, terminal]
