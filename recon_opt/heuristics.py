"""The LP-backed anytime heuristic: LP-guided construction, then local search and perturbation.

The LP relaxation of :mod:`recon_opt.formulation` (with its subtour cuts)
gives a bound and fractional visits ``y*``.  Construction inserts the nodes
with ``y* ≥ ½`` by cheapest insertion and, separately, grows a path by the
best value per unit of added length; local search then applies the best of
insert, drop, swap, 2-opt and or-opt moves until none improves, and an
iterated local search (remove a random stretch, repair, search) runs until
the time bound or until the path meets the bound.  A perturbed path becomes
the current one when it improves on it or lies within 1 % of the best
(record-to-record travel); after 50 perturbations without an improvement
the walk returns to the best path.
"""

from __future__ import annotations

import itertools
import time
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray
from scipy.sparse import csr_matrix

from recon_opt.models import EndRule, OrienteeringProblem
from recon_opt.shortest import shortest_route

__all__ = ["LocalSearch", "Route"]

_TOL = 1e-9
_RECORD_SLACK = 0.01
"""A perturbed path within this fraction of the best value becomes the current one
(record-to-record travel; on 60-node prize paths it beat strict descent at 1 s)."""
_MIN_STALL = 0.1
"""Seconds without a better path after which a search with a stall ratio may end at the
earliest."""
_DENSE_INCIDENCE = 4_000_000
"""The node × set incidence is held dense up to this many entries."""


@dataclass
class Route:
    """A path with its covered-set counts, kept in step by the moves.

    ``nodes`` holds the start first, and the end node (FIXED) or the start
    again (CLOSED) last, so that every leg is a pair of neighbours.
    """

    nodes: list[int]
    counts: NDArray[np.int64]
    length: float


@dataclass
class LocalSearch:
    """Moves and evaluation for one problem.

    Parameters
    ----------
    problem
        The problem.
    rng
        The random generator of the perturbations.
    """

    problem: OrienteeringProblem
    rng: np.random.Generator
    incidence: csr_matrix | NDArray[np.float64] = field(init=False, repr=False)
    covers: list[NDArray[np.int64]] = field(init=False, repr=False)
    d: NDArray[np.float64] = field(init=False, repr=False)

    def __post_init__(self) -> None:
        p = self.problem
        rows = [i for i, cov in enumerate(p.covers) for _ in cov]
        cols = [k for cov in p.covers for k in cov]
        incidence = csr_matrix(
            (np.ones(len(rows)), (rows, cols)), shape=(p.n_nodes, max(p.n_sets, 1))
        )
        # row lookups on a sparse matrix cost far more than the arithmetic: a dense
        # matrix when it is small, and each node's sets as an index array
        small = p.n_nodes * max(p.n_sets, 1) <= _DENSE_INCIDENCE
        self.incidence = incidence.toarray() if small else incidence
        self.covers = [np.array(sorted(set(cov)), dtype=np.int64) for cov in p.covers]
        self.d = p.distances
        self.values = np.zeros(max(p.n_sets, 1))
        self.values[: p.n_sets] = p.set_values
        self.budget = np.inf if p.budget is None else p.budget * (1 + 1e-12)
        self.open_end = p.end is EndRule.FREE

    # ------------------------------------------------------------ basics
    def route(self, path: list[int]) -> Route:
        """A route over a feasible path in the problem's convention."""
        p = self.problem
        nodes = list(path)
        if p.end is EndRule.CLOSED and len(nodes) == 1:
            nodes = [p.start, p.start]
        counts = np.zeros(self.values.size, dtype=np.int64)
        for v in set(nodes):
            counts[self.covers[v]] += 1
        length = float(sum(self.d[a, b] for a, b in itertools.pairwise(nodes)))
        return Route(nodes, counts, length)

    def path(self, route: Route) -> list[int]:
        """The route as a path in the problem's convention."""
        if self.problem.end is EndRule.CLOSED and len(route.nodes) == 2:
            return [route.nodes[0]]
        return list(route.nodes)

    def value(self, route: Route) -> float:
        """The route's objective."""
        return float(self.values[route.counts > 0].sum()) - self.problem.alpha * route.length

    def _gains(self, counts: NDArray[np.int64], cands: NDArray[np.int64]) -> NDArray[np.float64]:
        return np.asarray(self.incidence[cands] @ (self.values * (counts == 0)), dtype=np.float64)

    def _loss(self, counts: NDArray[np.int64], v: int) -> float:
        sets = self.covers[v]
        return float(self.values[sets][counts[sets] == 1].sum())

    def _add(self, route: Route, pos: int, v: int, delta_len: float) -> None:
        route.nodes.insert(pos, v)
        route.counts[self.covers[v]] += 1
        route.length += delta_len

    def _remove(self, route: Route, pos: int) -> None:
        v = route.nodes.pop(pos)
        route.counts[self.covers[v]] -= 1
        route.length = float(
            sum(self.d[a, b] for a, b in zip(route.nodes, route.nodes[1:], strict=False))
        )

    def _outside(self, route: Route) -> NDArray[np.int64]:
        inside = np.zeros(self.problem.n_nodes, dtype=bool)
        inside[route.nodes] = True
        return np.nonzero(~inside)[0]

    def _insertion_costs(self, nodes: list[int], cands: NDArray[np.int64]) -> NDArray[np.float64]:
        """Added length of each candidate (columns) at each position (rows: before index 1..)."""
        a = np.array(nodes[:-1], dtype=np.int64)
        b = np.array(nodes[1:], dtype=np.int64)
        cost = self.d[np.ix_(a, cands)] + self.d[np.ix_(cands, b)].T - self.d[a, b][:, None]
        if self.open_end:
            cost = np.vstack([cost, self.d[nodes[-1], cands][None, :]])
        return cost

    def _removable(self, route: Route) -> range:
        last = len(route.nodes) if self.open_end else len(route.nodes) - 1
        return range(1, last)

    def _removal_saving(self, nodes: list[int], pos: int) -> float:
        v = nodes[pos]
        if pos == len(nodes) - 1:
            return float(self.d[nodes[pos - 1], v])
        return float(
            self.d[nodes[pos - 1], v]
            + self.d[v, nodes[pos + 1]]
            - self.d[nodes[pos - 1], nodes[pos + 1]]
        )

    # ------------------------------------------------------------- moves
    def best_insert(self, route: Route, ratio: bool = False) -> bool:
        """Insert where value (or value per length) grows most; False if nothing helps."""
        cands = self._outside(route)
        if cands.size == 0:
            return False
        gains = self._gains(route.counts, cands)
        useful = gains > _TOL
        if not useful.any():
            return False
        cands, gains = cands[useful], gains[useful]
        cost = self._insertion_costs(route.nodes, cands)
        feasible = route.length + cost <= self.budget
        if ratio:
            score = gains[None, :] / (cost + 1e-9 * (1 + cost.max(initial=0)))
            score = np.where(
                feasible & (gains[None, :] - self.problem.alpha * cost > _TOL), score, -np.inf
            )
        else:
            score = np.where(feasible, gains[None, :] - self.problem.alpha * cost, -np.inf)
            score = np.where(score > _TOL, score, -np.inf)
        if not np.isfinite(score).any():
            return False
        pos, j = np.unravel_index(int(np.argmax(score)), score.shape)
        self._add(route, int(pos) + 1, int(cands[j]), float(cost[pos, j]))
        return True

    def best_drop(self, route: Route) -> bool:
        """Drop the node whose removal adds most value; False if none helps."""
        best, where = _TOL, -1
        for pos in self._removable(route):
            delta = self.problem.alpha * self._removal_saving(route.nodes, pos) - self._loss(
                route.counts, route.nodes[pos]
            )
            if delta > best:
                best, where = delta, pos
        if where < 0:
            return False
        self._remove(route, where)
        return True

    def two_opt(self, route: Route) -> bool:
        """Reverse the stretch that shortens the route most; False if none does."""
        nodes = np.array(route.nodes, dtype=np.int64)
        m = nodes.size
        last = m if self.open_end else m - 1  # stretches lie within nodes[1:last]
        if last - 1 < 2:
            return False
        d = self.d
        i = np.arange(1, last - 1)[:, None]
        j = np.arange(2, last)[None, :]
        nxt = np.minimum(j + 1, m - 1)
        has_next = j + 1 < m
        old = d[nodes[i - 1], nodes[i]] + np.where(has_next, d[nodes[j], nodes[nxt]], 0.0)
        new = d[nodes[i - 1], nodes[j]] + np.where(has_next, d[nodes[i], nodes[nxt]], 0.0)
        gain = np.where(j > i, old - new, -np.inf)
        k = int(np.argmax(gain))
        r, c = np.unravel_index(k, gain.shape)
        if gain[r, c] <= 1e-9 * max(1.0, route.length):
            return False
        a, b = int(i[r, 0]), int(j[0, c])
        route.nodes[a : b + 1] = route.nodes[a : b + 1][::-1]
        route.length -= float(gain[r, c])
        return True

    def or_opt(self, route: Route) -> bool:
        """Move one to three nodes (either way round) to where the route gets shortest."""
        nodes = np.array(route.nodes, dtype=np.int64)
        d, m = self.d, nodes.size
        step = d[nodes[:-1], nodes[1:]]  # edge k joins nodes k and k + 1
        csum = np.concatenate([[0.0], np.cumsum(step)])
        k = np.arange(m - 1)[None, :]
        best, move = 1e-9 * max(1.0, route.length), None
        end = m if self.open_end else m - 1  # a piece ends at most here
        for seg in (1, 2, 3):
            i = np.array(self._removable(route), dtype=np.int64)
            i = i[i + seg <= end]
            j = i + seg  # the piece is nodes[i:j]
            if i.size == 0:
                break
            inner = csum[j - 1] - csum[i]
            has_next = j < m
            after = nodes[np.minimum(j, m - 1)]
            cut = d[nodes[i - 1], nodes[i]] + inner
            cut += np.where(has_next, d[nodes[j - 1], after] - d[nodes[i - 1], after], 0.0)
            # edges of the route that stay: before the piece's left edge or after its right one
            stays = (k < (i - 1)[:, None]) | (k >= j[:, None])
            tail = np.where(has_next, nodes[m - 1], nodes[i - 1])  # last node once it is out
            for rev in (False, True):
                first, last = (nodes[j - 1], nodes[i]) if rev else (nodes[i], nodes[j - 1])
                add = (
                    d[np.ix_(nodes[:-1], first)].T
                    + inner[:, None]
                    + d[np.ix_(last, nodes[1:])]
                    - step[None, :]
                )
                gain = np.where(stays, cut[:, None] - add, -np.inf)
                if self.open_end:  # or after the last node
                    gain = np.hstack([gain, (cut - d[tail, first] - inner)[:, None]])
                r, c = np.unravel_index(int(np.argmax(gain)), gain.shape)
                if gain[r, c] > best:
                    # the position in the route without the piece to insert it at
                    q = m - seg if c == m - 1 else (c + 1 if c < i[r] - 1 else c - seg + 1)
                    best, move = float(gain[r, c]), (int(i[r]), int(j[r]), int(q), rev)
        if move is None:
            return False
        a, b, q, rev = move
        piece = route.nodes[a:b][::-1] if rev else route.nodes[a:b]
        kept = route.nodes[:a] + route.nodes[b:]
        route.nodes[:] = kept[:q] + piece + kept[q:]
        route.length = self._path_len(route.nodes)
        return True

    def best_swap(self, route: Route) -> bool:
        """Replace one node of the route by one outside it where that adds most value."""
        cands = self._outside(route)
        if cands.size == 0:
            return False
        best, move = _TOL, None
        alpha = self.problem.alpha
        for pos in self._removable(route):
            v = route.nodes[pos]
            counts = route.counts.copy()
            counts[self.covers[v]] -= 1
            loss = self._loss(route.counts, v)
            saving = self._removal_saving(route.nodes, pos)
            gains = self._gains(counts, cands)
            useful = gains > loss - alpha * saving + _TOL
            if not useful.any():
                continue
            sub = cands[useful]
            rest = route.nodes[:pos] + route.nodes[pos + 1 :]
            cost = self._insertion_costs(rest, sub)
            new_len = route.length - saving + cost
            delta = gains[useful][None, :] - loss - alpha * (cost - saving)
            delta = np.where(new_len <= self.budget, delta, -np.inf)
            k = int(np.argmax(delta))
            r, c = np.unravel_index(k, delta.shape)
            if delta[r, c] > best:
                best, move = float(delta[r, c]), (pos, int(r) + 1, int(sub[c]))
        if move is None:
            return False
        pos, at, w = move
        self._remove(route, pos)
        cost = self._insertion_costs(route.nodes, np.array([w]))[at - 1, 0]
        self._add(route, at, w, float(cost))
        return True

    def _path_len(self, nodes: list[int]) -> float:
        return float(sum(self.d[a, b] for a, b in itertools.pairwise(nodes)))

    # ------------------------------------------------------ compositions
    def improve(self, route: Route, deadline: float) -> Route:
        """Apply improving moves until none helps or the deadline passes."""
        moves: list[Callable[[Route], bool]] = [
            self.two_opt,
            self.or_opt,
            self.best_insert,
            self.best_drop,
            self.best_swap,
        ]
        improved = True
        while improved and time.perf_counter() < deadline:
            improved = False
            for move in moves:
                while time.perf_counter() < deadline and move(route):
                    improved = True
        return route

    def construct_from_visits(self, visits: NDArray[np.float64], threshold: float = 0.5) -> Route:
        """Cheapest insertion of the nodes with LP value ≥ ``threshold``, highest first."""
        route = self.route(self.empty_path())
        order = np.argsort(-visits, kind="stable")
        for v in order:
            if visits[v] < threshold:
                break
            if v in route.nodes:
                continue
            cost = self._insertion_costs(route.nodes, np.array([v]))[:, 0]
            pos = int(np.argmin(cost))
            if route.length + cost[pos] <= self.budget:
                self._add(route, pos + 1, int(v), float(cost[pos]))
        return route

    def construct_greedy(self) -> Route:
        """Grow a path by the best value per unit of added length."""
        route = self.route(self.empty_path())
        while self.best_insert(route, ratio=True):
            pass
        return route

    def empty_path(self) -> list[int]:
        """The least path: the start alone, or a shortest path to the fixed end.

        That is the direct leg unless the distances break the triangle
        inequality and a detour is shorter (then no path at all is within a
        budget that the detour exceeds).
        """
        p = self.problem
        if p.end is EndRule.FIXED:
            assert p.end_node is not None
            return shortest_route(p.distances, p.start, p.end_node)
        return [p.start]

    def perturb(self, route: Route) -> Route:
        """Remove a random stretch of the route, then repair by insertion."""
        out = Route(list(route.nodes), route.counts.copy(), route.length)
        removable = list(self._removable(out))
        if removable:
            size = int(self.rng.integers(1, max(2, len(removable) // 4 + 2)))
            first = int(self.rng.integers(0, len(removable)))
            for pos in sorted(removable[first : first + size], reverse=True):
                self._remove(out, pos)
        while self.best_insert(out, ratio=bool(self.rng.random() < 0.5)):
            pass
        return out

    @staticmethod
    def _stall_limit(stall: float, ratio: float, time_to_best: float) -> float:
        if not np.isfinite(ratio):
            return stall
        return min(stall, max(_MIN_STALL, ratio * time_to_best))

    def search(
        self,
        deadline: float,
        visits: NDArray[np.float64] | None,
        bound: float,
        on_best: Callable[[list[int]], object],
        initial: tuple[list[int], ...] = (),
        patience: int = 400,
        tolerance: float = 0.0,
        stall: float = np.inf,
        stall_ratio: float = np.inf,
    ) -> list[int]:
        """Construct, improve and perturb until ``deadline``, until the value meets ``bound``,
        until ``patience`` perturbations in a row found nothing better, or until ``stall``
        seconds passed without a better path, or ``stall_ratio`` times as long as the search
        took to find its best path (but at least 0.1 s).  The value meets the bound when it
        is within ``tolerance`` (relative) of it.  Each new best path is passed to
        ``on_best``."""
        starts = [self.construct_greedy()]
        if visits is not None:
            starts.append(self.construct_from_visits(visits))
        starts.extend(self.route(path) for path in initial)
        best: Route | None = None
        best_val = -np.inf
        begun = found_at = time.perf_counter()

        def consider(r: Route) -> None:
            nonlocal best, best_val, found_at
            val = self.value(r)
            if (
                best is None
                or val > best_val + 1e-9 * max(1.0, abs(best_val))
                or (
                    abs(val - best_val) <= 1e-9 * max(1.0, abs(best_val))
                    and r.length < best.length - 1e-9
                )
            ):
                best, best_val = Route(list(r.nodes), r.counts.copy(), r.length), val
                found_at = time.perf_counter()
                on_best(self.path(best))

        for r in starts:
            consider(self.improve(r, deadline))
        assert best is not None
        current = Route(list(best.nodes), best.counts.copy(), best.length)
        stale, since_best = 0, 0
        while (
            time.perf_counter() < deadline
            and best_val < bound - max(1e-7 * max(1.0, abs(bound)), tolerance * abs(best_val))
            and since_best < patience
            and time.perf_counter() - found_at
            < self._stall_limit(stall, stall_ratio, found_at - begun)
        ):
            before = best_val
            cand = self.improve(self.perturb(current), deadline)
            val, current_val = self.value(cand), self.value(current)
            if val > current_val + _TOL:
                current, stale = cand, 0
            elif val > best_val - _RECORD_SLACK * abs(best_val) and val != current_val:
                current, stale = cand, stale + 1  # a walk near the record, not a descent
            else:
                stale += 1
            consider(cand)
            since_best = 0 if best_val > before else since_best + 1
            if stale > 50:
                current, stale = Route(list(best.nodes), best.counts.copy(), best.length), 0
        return self.path(best)
