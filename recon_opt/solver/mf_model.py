"""The paper's mf metric as a MIP on HiGHS: a relaxation that bounds it, exact in a common case.

The mf value of a path is ``Σ_k r_k Π_{j<k} f[n_j, n_k] − α · length``.  The product of the
factors of the nodes visited before ``k`` is at most each of them, so with a precedence binary
``p_jk`` (``j`` visited before ``k``) for every ordered pair whose factor is below 1, the
decayed reward ``ρ_k`` of a node is bounded by

    ρ_k ≤ r_k y_k,        ρ_k ≤ r_k (y_k − (1 − f[j, k]) p_jk)   for each such j,

and the model maximises ``Σ ρ_k − α Σ d_a x_a``.  Its value at a path is the path's rewards
each decayed by its *strongest* earlier factor only: at least the exact mf value, and equal to
it when no node has two earlier visited nodes that overlap it.  So the MIP's optimum and its
dual bound are upper bounds on the best exact mf value (the bound a solve reports), and the
paths it finds are valued exactly afterwards.  The order is kept by positions ``u``
(``u_j ≥ u_i + 1`` on a chosen arc, ``u_k ≥ u_j + 1`` when ``p_jk``), and
``p_jk + p_kj ≥ y_j + y_k − 1`` orders every overlapping pair that is visited.

Those rows bite only where the visits and orders are near 0 or 1; in the LP relaxation, with
them fractional, a node keeps most of its reward and a hypothesis counts almost once per node
that covers it.  So each set ``C`` of the nodes covering one hypothesis gets the row

    Σ_{k∈C} (ρ_k − r_k g_k y_k) ≤ max_{k∈C} r_k (1 − g_k),   g_k = max_{j∈C, j≠k} f[j, k]:

of the visited nodes of ``C`` only the first can keep more than ``r_k g_k``, since every later
one has a node of ``C`` before it (and its precedence binary is then 1).

The strongest factor alone is far from the product where a node has several earlier
overlapping nodes (on the first 8 × 8 round of seed 3 the model's optimum is 6608 and that
path's exact value 2361).  :meth:`MfModel.add_products` adds, for a node ``k`` and the set
``S`` of overlapping nodes a path visits before it, the row

    ρ_k ≤ r_k (y_k − (1 − Π_{j∈S} f[j, k]) (Σ_{j∈S} p_jk − (|S| − 1) y_k)),

which is the whole product when every node of ``S`` comes before ``k`` and at most
``r_k y_k`` otherwise.  A path's exact point (its ``ρ`` the exact decayed rewards) keeps every
row, so the model's optimum stays an upper bound on the best exact mf value; once the rows of
the model's own optimal path are in, that optimum is exact.
"""

from __future__ import annotations

import itertools

import highspy
import numpy as np
from numpy.typing import NDArray

from recon_opt.models import EndRule, OrienteeringProblem
from recon_opt.solver.arcs import CandidateArcs
from recon_opt.solver.cuts import Row, add_rows
from recon_opt.solver.highs import InterruptibleHighs
from recon_opt.solver.objectives import decay_factors

__all__ = ["MfModel"]

_INF = highspy.kHighsInf
_OVERLAP = 1.0 - 1e-12
"""A factor below this makes a pair overlap (and get its precedence binary)."""


class MfModel:
    """The relaxation of the mf metric for one problem, over every candidate arc.

    Parameters
    ----------
    problem
        A problem whose objective is mf.
    threads
        Threads HiGHS may use.
    """

    def __init__(self, problem: OrienteeringProblem, threads: int = 1):
        self.problem = problem
        self.arcs = CandidateArcs.of(problem)
        self.engine = InterruptibleHighs(threads)
        self.highs = self.engine.highs
        rewards, factors = decay_factors(problem)
        s, t = problem.start, self.arcs.terminal
        nodes = self.arcs.visit_nodes.tolist()
        if problem.end is EndRule.FIXED:
            nodes.append(t)  # always visited: a reward that earlier nodes decay
        self.nodes = nodes
        self.index = {v: k for k, v in enumerate(nodes)}
        """Each node's place in :attr:`nodes` (its columns' offset)."""
        # the start is visited first: its reward counts whole and its factor decays the rest
        self.rewards = rewards[nodes] * factors[s, nodes] if nodes else np.zeros(0)
        self.constant = float(rewards[s])
        self.factors = factors
        self.products: set[tuple[int, frozenset[int]]] = set()
        self._build(factors)

    def _build(self, factors: NDArray[np.float64]) -> None:
        p, h, arcs = self.problem, self.highs, self.arcs
        n_nodes = len(self.nodes)
        index = self.index
        fixed_end = p.end is EndRule.FIXED
        # columns: y per node, rho per node, u per node, x per arc, then precedences
        y0, r0, u0, x0 = 0, n_nodes, 2 * n_nodes, 3 * n_nodes
        self.y0, self.r0, self.u0, self.x0 = y0, r0, u0, x0
        big = float(n_nodes + 1)
        lower = np.zeros(3 * n_nodes + arcs.size)
        upper = np.concatenate(
            [np.ones(n_nodes), self.rewards, np.full(n_nodes, big), np.ones(arcs.size)]
        )
        if fixed_end:
            lower[y0 + n_nodes - 1] = 1.0
        cost = np.concatenate(
            [np.zeros(n_nodes), np.ones(n_nodes), np.zeros(n_nodes), -p.alpha * arcs.length]
        )
        h.addVars(lower.size, lower, upper)
        h.changeColsCost(cost.size, np.arange(cost.size, dtype=np.int32), cost)
        h.changeObjectiveSense(highspy.ObjSense.kMaximize)
        h.changeObjectiveOffset(self.constant)
        rows: list[Row] = []
        s, t = p.start, arcs.terminal
        out_s = [x0 + a for a in range(arcs.size) if arcs.tail[a] == s]
        in_t = [x0 + a for a in range(arcs.size) if arcs.head[a] == t]
        rows += [(1.0, 1.0, out_s, [1.0] * len(out_s)), (1.0, 1.0, in_t, [1.0] * len(in_t))]
        for v, k in index.items():
            into = [x0 + a for a in np.nonzero(arcs.head == v)[0].tolist()]
            rows.append((0.0, 0.0, [*into, y0 + k], [1.0] * len(into) + [-1.0]))
            if v != t:
                out = [x0 + a for a in np.nonzero(arcs.tail == v)[0].tolist()]
                rows.append((0.0, 0.0, [*out, y0 + k], [1.0] * len(out) + [-1.0]))
            rows.append((-_INF, 0.0, [r0 + k, y0 + k], [1.0, -float(self.rewards[k])]))
        if p.budget is not None:
            rows.append((-_INF, p.budget, list(range(x0, x0 + arcs.size)), arcs.length.tolist()))
        for a in range(arcs.size):  # positions along chosen arcs (no subtour survives them)
            i, j = int(arcs.tail[a]), int(arcs.head[a])
            if j in index:
                uj = u0 + index[j]
                if i == s:
                    rows.append((0.0, _INF, [uj, x0 + a], [1.0, -1.0]))
                else:
                    rows.append((1.0 - big, _INF, [uj, u0 + index[i], x0 + a], [1.0, -1.0, -big]))
        # both orders of every pair that overlaps either way (an order must be chosen for
        # each visited pair, or the maximisation would leave every decay out)
        overlap = factors[np.ix_(self.nodes, self.nodes)] < _OVERLAP
        overlap = overlap | overlap.T
        pairs = [(j, k) for j, k in itertools.permutations(range(n_nodes), 2) if overlap[j, k]]
        first = h.getNumCol()
        h.addVars(len(pairs), np.zeros(len(pairs)), np.ones(len(pairs)))
        self.pairs = {pair: first + m for m, pair in enumerate(pairs)}
        for (j, k), col in self.pairs.items():
            loss = 1.0 - float(factors[self.nodes[j], self.nodes[k]])
            rk = float(self.rewards[k])
            if loss > 0 and rk > 0:  # ρ_k ≤ r_k (y_k − loss · p_jk)
                rows.append((-_INF, 0.0, [r0 + k, y0 + k, col], [1.0, -rk, rk * loss]))
            rows.append((-_INF, 0.0, [col, y0 + j], [1.0, -1.0]))
            rows.append((-_INF, 0.0, [col, y0 + k], [1.0, -1.0]))
            rows.append((1.0 - big, _INF, [u0 + k, u0 + j, col], [1.0, -1.0, -big]))
            if (k, j) in self.pairs and j < k:
                back = self.pairs[(k, j)]
                rows.append((-1.0, _INF, [col, back, y0 + j, y0 + k], [1.0, 1.0, -1.0, -1.0]))
        rows += self._first_visit_rows(factors, r0, y0)
        add_rows(h, rows)
        binaries = [*range(y0, y0 + n_nodes), *range(x0, x0 + arcs.size), *self.pairs.values()]
        cols = np.array(binaries, dtype=np.int32)
        self.binaries = cols
        self.highs.setOptionValue("presolve", "on")

    def _first_visit_rows(self, factors: NDArray[np.float64], r0: int, y0: int) -> list[Row]:
        """One row per distinct set of two nodes or more that cover one hypothesis: of them,
        only the first visited keeps more than its reward decayed by the weakest of the
        others' factors (the module's docstring)."""
        p = self.problem
        members: dict[int, list[int]] = {}
        for k, v in enumerate(self.nodes):
            for h in sorted(set(p.covers[v])):
                if p.set_values[h] > 0:
                    members.setdefault(h, []).append(k)
        rows: list[Row] = []
        for ks in sorted({tuple(ks) for ks in members.values() if len(ks) > 1}):
            at = np.array([self.nodes[k] for k in ks])
            kept = factors[np.ix_(at, at)].max(axis=0)  # g_k (the diagonal is 0)
            r = self.rewards[list(ks)]
            spare = float(np.max(r * (1.0 - kept)))
            cols = [r0 + k for k in ks] + [y0 + k for k in ks]
            rows.append((-_INF, spare, cols, [1.0] * len(ks) + (-r * kept).tolist()))
        return rows

    def add_products(self, path: list[int]) -> int:
        """Add the product rows (the module's docstring) of every node of ``path`` that has two
        overlapping nodes or more before it on the path; returns how many were new."""
        order = [self.index[v] for v in self._visits(path)]
        rows: list[Row] = []
        for pos, k in enumerate(order):
            earlier = frozenset(j for j in order[:pos] if (j, k) in self.pairs)
            rk = float(self.rewards[k])
            if len(earlier) < 2 or rk <= 0 or (k, earlier) in self.products:
                continue
            self.products.add((k, earlier))
            at = [self.nodes[j] for j in earlier]
            loss = 1.0 - float(np.prod(self.factors[at, self.nodes[k]]))
            cols = [self.r0 + k, self.y0 + k, *(self.pairs[(j, k)] for j in earlier)]
            vals = [1.0, -rk - rk * loss * (len(earlier) - 1), *([rk * loss] * len(earlier))]
            rows.append((-_INF, 0.0, cols, vals))
        add_rows(self.highs, rows)
        return len(rows)

    def set_integrality(self, integral: bool) -> None:
        """Binaries integer (MIP) or continuous (the LP relaxation)."""
        code = 1 if integral else 0
        cols = self.binaries
        self.highs.changeColsIntegrality(cols.size, cols, np.full(cols.size, code, dtype=np.uint8))

    def path_from(self, col_values: NDArray[np.float64]) -> list[int]:
        """The path of an integer point (positions order it; the problem's convention)."""
        arcs, p = self.arcs, self.problem
        chosen = [a for a in range(arcs.size) if col_values[self.x0 + a] > 0.5]
        succ = {int(arcs.tail[a]): int(arcs.head[a]) for a in chosen}
        path, v = [p.start], p.start
        while v in succ and succ[v] != arcs.terminal and len(path) <= len(self.nodes) + 1:
            v = succ[v]
            path.append(v)
        if p.end is EndRule.FIXED:
            path.append(arcs.terminal)
        elif p.end is EndRule.CLOSED and len(path) > 1:
            path.append(p.start)
        return path

    def columns_of(self, path: list[int]) -> NDArray[np.float64]:
        """The point of a feasible path (a warm start): arcs, visits, positions, precedences,
        and each node's exact decayed reward (which keeps every row)."""
        col = np.zeros(self.highs.getNumCol())
        seq = self._sequence(path)
        index = self.arcs.index()
        for a, b in itertools.pairwise(seq):
            col[self.x0 + index[(a, b)]] = 1.0
        order = self._visits(path)
        where = {v: self.index[v] for v in order}
        for pos, v in enumerate(order, start=1):
            col[self.y0 + where[v]] = 1.0
            col[self.u0 + where[v]] = float(pos)
        for k_pos, v in enumerate(order):
            k = where[v]
            kept = float(np.prod(self.factors[order[:k_pos], v])) if k_pos else 1.0
            col[self.r0 + k] = float(self.rewards[k]) * min(1.0, kept)
            for w in order[:k_pos]:
                if (where[w], k) in self.pairs:
                    col[self.pairs[(where[w], k)]] = 1.0
        return col

    def _sequence(self, path: list[int]) -> list[int]:
        """A path of the problem's convention as the model's: from the start to the
        terminal."""
        p, seq = self.problem, list(path)
        if p.end is EndRule.FREE:
            seq.append(self.arcs.terminal)
        elif p.end is EndRule.CLOSED:
            seq = [*(seq[:-1] if len(seq) > 1 else seq), self.arcs.terminal]
        return seq

    def _visits(self, path: list[int]) -> list[int]:
        """The model's nodes a path visits, in order."""
        return [v for v in self._sequence(path)[1:] if v in self.index]

    def close(self) -> None:
        """Release HiGHS."""
        self.engine.close()
