"""Local search: insert, drop, swap, 2-opt and or-opt, each applying its best move in place.

Every move returns whether it changed the route; 2-opt and or-opt price
every move of a pass in one array expression.  :func:`descend` applies
them until none improves.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from recon_opt.solver.route import TOL, Route, Routes

__all__ = [
    "MOVES",
    "Insertion",
    "best_drop",
    "best_insert",
    "best_insertion",
    "best_swap",
    "descend",
    "or_opt",
    "two_opt",
]


@dataclass(frozen=True)
class Insertion:
    """An insertion :func:`best_insertion` found: ``node`` at position ``pos``, adding
    ``cost`` to the length, with its ``score`` (value, or value per added length)."""

    score: float
    pos: int
    node: int
    cost: float


def best_insertion(routes: Routes, route: Route, ratio: bool = False) -> Insertion | None:
    """The insertion where value (or, with ``ratio``, value per added length) grows most,
    within the budget; None if none adds value."""
    cands = routes.outside(route)
    if cands.size == 0:
        return None
    gains = routes.insertion_gains(route.nodes, route.counts, cands)
    tol = routes.min_gain(route)
    useful = (gains > tol).any(axis=0)
    if not useful.any():
        return None
    cands, gains = cands[useful], gains[:, useful]
    cost = routes.insertion_costs(route.nodes, cands)
    feasible = route.length + cost <= routes.budget
    net = gains - routes.alpha * cost
    if ratio:
        score = gains / (cost + 1e-9 * (1 + cost.max(initial=0)))
        score = np.where(feasible & (net > tol), score, -np.inf)
    else:
        score = np.where(feasible & (net > tol), net, -np.inf)
    pos, j = np.unravel_index(int(np.argmax(score)), score.shape)
    if not np.isfinite(score[pos, j]):
        return None
    return Insertion(float(score[pos, j]), int(pos) + 1, int(cands[j]), float(cost[pos, j]))


def best_insert(routes: Routes, route: Route, ratio: bool = False) -> bool:
    """Make the :func:`best_insertion`; returns whether there was one."""
    found = best_insertion(routes, route, ratio)
    if found is None:
        return False
    routes.insert(route, found.pos, found.node, found.cost)
    return True


def best_drop(routes: Routes, route: Route) -> bool:
    """Drop the node whose removal adds most value."""
    best, where = routes.min_gain(route), -1
    losses = routes.removal_losses(route)
    for pos in routes.removable(route):
        saving = routes.removal_saving(route.nodes, pos)
        delta = routes.alpha * saving - float(losses[pos])
        if delta > best:
            best, where = delta, pos
    if where < 0:
        return False
    routes.remove(route, where)
    return True


def two_opt(routes: Routes, route: Route) -> bool:
    """Reverse the stretch that shortens the route most."""
    nodes = np.array(route.nodes, dtype=np.int64)
    m = nodes.size
    last = m if routes.open_end else m - 1  # stretches lie within nodes[1:last]
    if last - 1 < 2:
        return False
    d = routes.d
    i = np.arange(1, last - 1)[:, None]
    j = np.arange(2, last)[None, :]
    nxt = np.minimum(j + 1, m - 1)
    has_next = j + 1 < m
    old = d[nodes[i - 1], nodes[i]] + np.where(has_next, d[nodes[j], nodes[nxt]], 0.0)
    new = d[nodes[i - 1], nodes[j]] + np.where(has_next, d[nodes[i], nodes[nxt]], 0.0)
    gain = np.where(j > i, old - new, -np.inf)
    r, c = np.unravel_index(int(np.argmax(gain)), gain.shape)
    if gain[r, c] <= 1e-9 * max(1.0, route.length):
        return False
    a, b = int(i[r, 0]), int(j[0, c])
    nodes_after = route.nodes[:a] + route.nodes[a : b + 1][::-1] + route.nodes[b + 1 :]
    if not _keeps_value(routes, route, nodes_after, float(gain[r, c])):
        return False
    route.nodes[:] = nodes_after
    route.length -= float(gain[r, c])
    return True


def _keeps_value(routes: Routes, route: Route, nodes: list[int], shorter_by: float) -> bool:
    """Whether reordering ``route`` into ``nodes`` (``shorter_by`` shorter) does not lower
    its value: always under coverage, checked exactly under an order-dependent objective."""
    if routes.ordered is None:
        return True
    before = routes.reward(route.nodes, route.counts) - routes.alpha * route.length
    after = routes.reward(nodes, route.counts) - routes.alpha * (route.length - shorter_by)
    return after >= before - TOL * max(1.0, abs(before))


def or_opt(routes: Routes, route: Route) -> bool:
    """Move one to three nodes (either way round) to where the route gets shortest."""
    nodes = np.array(route.nodes, dtype=np.int64)
    d, m = routes.d, nodes.size
    step = d[nodes[:-1], nodes[1:]]  # edge k joins nodes k and k + 1
    csum = np.concatenate([[0.0], np.cumsum(step)])
    k = np.arange(m - 1)[None, :]
    best, move = 1e-9 * max(1.0, route.length), None
    end = m if routes.open_end else m - 1  # a piece ends at most here
    for seg in (1, 2, 3):
        i = np.array(routes.removable(route), dtype=np.int64)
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
                d[nodes[:-1][None, :], first[:, None]]
                + inner[:, None]
                + d[last[:, None], nodes[1:][None, :]]
                - step[None, :]
            )
            gain = np.where(stays, cut[:, None] - add, -np.inf)
            if routes.open_end:  # or after the last node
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
    nodes_after = kept[:q] + piece + kept[q:]
    if not _keeps_value(routes, route, nodes_after, best):
        return False
    route.nodes[:] = nodes_after
    route.length = routes.length_of(route.nodes)
    return True


def best_swap(routes: Routes, route: Route) -> bool:
    """Replace one node of the route by one outside it where that adds most value; under the
    expected objective, whose value depends on the order, the node may also come back in
    elsewhere (a relocation)."""
    outside = routes.outside(route)
    compiled = routes.discount or routes.decay  # an order-dependent objective's own kernel
    if compiled is not None:
        move = compiled.best_swap(
            route.nodes, outside, route.length, routes.budget, routes.min_gain(route)
        )
        return move is not None and _swap(routes, route, move)
    if outside.size == 0:
        return False
    best, move = TOL, None
    losses = routes.removal_losses(route)
    for pos in routes.removable(route):
        v = route.nodes[pos]
        cands = outside
        counts = route.counts.copy()
        counts[routes.covers[v]] -= 1
        loss = float(losses[pos])
        saving = routes.removal_saving(route.nodes, pos)
        rest = route.nodes[:pos] + route.nodes[pos + 1 :]
        gains = routes.insertion_gains(rest, counts, cands)
        useful = (gains > loss - routes.alpha * saving + TOL).any(axis=0)
        if not useful.any():
            continue
        sub = cands[useful]
        cost = routes.insertion_costs(rest, sub)
        delta = gains[:, useful] - loss - routes.alpha * (cost - saving)
        delta = np.where(route.length - saving + cost <= routes.budget, delta, -np.inf)
        r, c = np.unravel_index(int(np.argmax(delta)), delta.shape)
        if delta[r, c] > best:
            best, move = float(delta[r, c]), (pos, int(r) + 1, int(sub[c]))
    return move is not None and _swap(routes, route, move)


def _swap(routes: Routes, route: Route, move: tuple[int, int, int]) -> bool:
    """Take out the node at ``move[0]`` and put node ``move[2]`` at ``move[1]``."""
    pos, at, w = move
    routes.remove(route, pos)
    cost = routes.insertion_costs(route.nodes, np.array([w]))[at - 1, 0]
    routes.insert(route, at, w, float(cost))
    return True


MOVES: tuple[Callable[[Routes, Route], bool], ...] = (
    two_opt,
    or_opt,
    best_insert,
    best_drop,
    best_swap,
)
"""The moves of a descent, in the order it applies them."""


def descend(routes: Routes, route: Route, should_stop: Callable[[], bool]) -> Route:
    """Apply improving moves until none helps or ``should_stop()`` holds; returns ``route``."""
    improved = True
    while improved and not should_stop():
        improved = False
        for move in MOVES:
            while not should_stop() and move(routes, route):
                improved = True
    return route
