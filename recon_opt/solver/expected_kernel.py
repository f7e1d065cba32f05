"""The expected objective on routes: exact values, and the gains of insertions, incrementally.

A route ``n_0`` (the start), ``n_1, …, n_{m−1}`` is worth ``E = Σ_k s_k (R_k − α d_k)`` in
expectation (:attr:`~recon_opt.models.Objective.EXPECTED`): ``R_k`` the value of the sets
node ``n_k`` covers first, ``d_k`` the leg to it (``d_0 = 0``), and ``s_k = Π_{0<j<k} q_j``
the chance that the route still runs when it sets out for it, ``q_j = 1 − abandon_chance``
of ``n_j`` (``s_0 = s_1 = 1``).

Putting ``v`` before index ``p`` (``p = m``: after the last node) gives ``v`` the chance
``s_p``, the value ``R_v^p`` of its sets that no node before ``p`` covers and the leg from
``n_{p−1}``; every node from ``p`` on has its chance times ``q_v`` and loses ``L_k(v)``, the
value of what it covered first that ``v`` covers; the leg into ``n_p`` becomes ``d(v, n_p)``:

    ΔE = s_p (R_v^p − α d(n_{p−1}, v)) + Σ_{k≥p} s_k [(q_v − 1)(R_k − α d_k) − q_v L_k(v)]
         − α s_p q_v (d(v, n_p) − d_p),

with ``R_v^p = R_v − Σ_{j<p} L_j(v)``: per candidate, ``L`` from the sets it covers and
the node that covers each first, then prefix sums of ``L`` and suffix sums of the bracket
over the route, in one compiled pass (numba) over the candidates.  Values and gains are given
to :class:`~recon_opt.solver.route.Routes` *before* its ``α · length`` term, as the mf
metric's are (plus ``α`` times the true length, or the length an insertion adds), so that the
moves, which take that term off, value each move by its exact change of ``E``.  The swap scan
is shared with the mf metric (:mod:`~recon_opt.solver.swap_kernel`).
"""

from __future__ import annotations

import numpy as np
from numba import njit
from numpy.typing import NDArray

from recon_opt.models import EndRule, OrienteeringProblem
from recon_opt.solver.swap_kernel import best_insertion, removal_saving, without

__all__ = ["Discount", "load_kernels"]


_Data = tuple[
    NDArray[np.int64],
    NDArray[np.int64],
    NDArray[np.float64],
    NDArray[np.float64],
    NDArray[np.float64],
    float,
]
"""What the kernels read of a problem (:attr:`Discount.data`): the covers as index pointers
and sets, the set values, each node's chance of going on, the distances and ``α``."""
_Terms = tuple[NDArray[np.int64], NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]
"""A route's terms (:func:`_route_terms`): per set the position of the node that covers it
first, per node ``R_k − α d_k``, the chances ``s_0 … s_m`` and the legs ``d_0 … d_{m−1}``."""


@njit(cache=True)
def _route_terms(seq: NDArray[np.int64], data: _Data) -> _Terms:
    """For the route ``seq``: per set the position of the node that covers it first (−1:
    none); per node ``R_k − α d_k``; the chances ``s_0 … s_m``; the legs ``d_0 … d_{m−1}``."""
    indptr, sets, values, keep, d, alpha = data
    m = seq.size
    owner = np.full(values.size, -1, dtype=np.int64)
    terms = np.zeros(m)
    legs = np.zeros(m)
    running = np.ones(m + 1)
    for k in range(m):
        v = seq[k]
        for t in range(indptr[v], indptr[v + 1]):
            if owner[sets[t]] < 0:
                owner[sets[t]] = k
                terms[k] += values[sets[t]]
        if k > 0:
            legs[k] = d[seq[k - 1], v]
            terms[k] -= alpha * legs[k]
            running[k + 1] = running[k] * keep[v]
    return owner, terms, running, legs


@njit(cache=True)
def _value(route: _Terms, alpha: float) -> float:
    """``E`` from a route's terms, before the routes' length term (plus ``α`` × its length)."""
    _, terms, s, legs = route
    value = 0.0
    for k in range(terms.size):
        value += s[k] * terms[k] + alpha * legs[k]
    return value


@njit(cache=True)
def _removal_losses(
    seq: NDArray[np.int64], first: int, stop: int, data: _Data
) -> NDArray[np.float64]:
    """``E`` of the route less ``E`` of the route without the node at each position
    ``first … stop − 1`` (others 0), both before the routes' length term."""
    alpha = data[5]
    whole = _value(_route_terms(seq, data), alpha)
    losses = np.zeros(seq.size)
    for pos in range(first, stop):
        losses[pos] = whole - _value(_route_terms(without(seq, pos), data), alpha)
    return losses


@njit(cache=True)
def _gains(seq: NDArray[np.int64], cands: NDArray[np.int64], data: _Data) -> NDArray[np.float64]:
    """ΔE of each candidate (columns) before each index p = 1 … m (rows; p = m: after the
    last node), as the module docstring derives it, plus ``α`` times the length it adds."""
    return _gains_on(seq, _route_terms(seq, data), cands, data)


@njit(cache=True)
def _gains_on(
    seq: NDArray[np.int64], route: _Terms, cands: NDArray[np.int64], data: _Data
) -> NDArray[np.float64]:
    """:func:`_gains` given the route's terms (:func:`_route_terms`)."""
    owner, terms, s, legs = route
    indptr, sets, values, keep, d, alpha = data
    m = seq.size
    gains = np.empty((m, cands.size))
    lost = np.zeros(m)
    suffix = np.zeros(m + 1)
    for j in range(cands.size):
        v = cands[j]
        q = keep[v]
        lost[:] = 0.0
        reward = 0.0
        for t in range(indptr[v], indptr[v + 1]):
            reward += values[sets[t]]
            k = owner[sets[t]]
            if k >= 0:
                lost[k] += values[sets[t]]
        suffix[m] = 0.0
        for k in range(m - 1, -1, -1):
            suffix[k] = suffix[k + 1] + s[k] * ((q - 1.0) * terms[k] - q * lost[k])
        own = reward
        for p in range(1, m + 1):
            own -= lost[p - 1]  # R_v^p: less what the nodes before p cover first
            into = d[seq[p - 1], v]
            gain = s[p] * (own - alpha * into) + suffix[p] + alpha * into
            if p < m:  # the leg into n_p now leaves from v, at the chance s_p q_v
                gain -= alpha * s[p] * q * (d[v, seq[p]] - legs[p])
                gain += alpha * (d[v, seq[p]] - legs[p])
            gains[p - 1, j] = gain
    return gains


@njit(cache=True)
def _best_swap(
    seq: NDArray[np.int64],
    outside: NDArray[np.int64],
    open_end: bool,
    length: float,
    budget: float,
    min_gain: float,
    data: _Data,
) -> tuple[float, int, int, int]:
    """The best swap of :func:`~recon_opt.solver.moves.best_swap` (a node out, a node from
    ``outside`` or the same one in anywhere, within ``budget``): its gain, the position out,
    the position in (in the route without it) and the node in, if it gains more than
    ``min_gain``; else ``min_gain`` and −1s."""
    d, alpha = data[4], data[5]
    m = seq.size
    whole = _value(_route_terms(seq, data), alpha)
    best = (min_gain, -1, -1, -1)
    cands = np.empty(outside.size + 1, dtype=np.int64)
    cands[: outside.size] = outside
    every = np.ones(cands.size, dtype=np.bool_)
    rows = m - 1 if open_end else m - 2
    for pos in range(1, m if open_end else m - 1):
        rest = without(seq, pos)
        # the rest's terms once: for its value (the loss) and for the insertions into it
        terms = _route_terms(rest, data)
        loss = whole - _value(terms, alpha)
        cands[outside.size] = seq[pos]
        gains = _gains_on(rest, terms, cands, data)
        saving = removal_saving(seq, pos, d)
        best = best_insertion(
            rest, gains, cands, every, rows, pos, loss, saving, length, budget, d, alpha, best
        )
    return best


def load_kernels() -> None:
    """Call every kernel once on a tiny route, so that numba has loaded (or compiled) them."""
    seq, cands = np.array([0, 1], dtype=np.int64), np.array([2], dtype=np.int64)
    data: _Data = (
        np.array([0, 1, 2, 3], dtype=np.int64),
        np.array([0, 1, 2], dtype=np.int64),
        np.ones(3),
        np.ones(3),
        np.ones((3, 3)),
        1.0,
    )
    _removal_losses(seq, 1, 2, data)
    _gains(seq, cands, data)
    _best_swap(seq, cands, True, 1.0, 10.0, 1e-9, data)


class Discount:
    """The expected objective of one problem's routes (the start first, a fixed end last)."""

    def __init__(self, problem: OrienteeringProblem):
        assert problem.abandon_chance is not None
        covers = [sorted(set(c)) for c in problem.covers]
        self.open_end = problem.end is EndRule.FREE
        self.alpha = float(problem.alpha)
        self.data: _Data = (
            np.cumsum([0, *(len(c) for c in covers)]).astype(np.int64),
            np.array([k for c in covers for k in c], dtype=np.int64),
            np.ascontiguousarray(problem.set_values, dtype=np.float64),
            np.ascontiguousarray(1.0 - problem.abandon_chance),
            np.ascontiguousarray(problem.distances),
            self.alpha,
        )
        """What the kernels read: the covers as index pointers and sets, the set values, each
        node's chance of going on (``1 − abandon_chance``), the distances and ``α``."""

    def reward(self, nodes: list[int]) -> float:
        """The route's expected value before the routes' length term: plus ``α`` times its
        true length (the routes take that off again)."""
        seq = np.array(nodes, dtype=np.int64)
        return float(_value(_route_terms(seq, self.data), self.alpha))

    def removal_losses(self, nodes: list[int], positions: range) -> NDArray[np.float64]:
        """The expected value lost, before the routes' length term, by taking out the node at
        each of ``positions`` (others 0), in one compiled pass."""
        seq = np.array(nodes, dtype=np.int64)
        return _removal_losses(seq, positions.start, positions.stop, self.data)

    def insertion_gains(self, nodes: list[int], cands: NDArray[np.int64]) -> NDArray[np.float64]:
        """The change of the expected value from putting each candidate (columns) before each
        position (rows: index 1, 2, …, and after the last node on an open path, as
        :meth:`~recon_opt.solver.route.Routes.insertion_costs` lays them out), before the
        routes' length term (plus ``α`` times the length the insertion adds)."""
        seq = np.array(nodes, dtype=np.int64)
        gains = _gains(seq, np.ascontiguousarray(cands, dtype=np.int64), self.data)
        return gains if self.open_end else gains[:-1]

    def best_swap(
        self,
        nodes: list[int],
        outside: NDArray[np.int64],
        length: float,
        budget: float,
        min_gain: float,
    ) -> tuple[int, int, int] | None:
        """The swap (or relocation) that adds most expected value, as
        :func:`~recon_opt.solver.moves.best_swap` weighs them: the position out, the position
        in (in the route without it) and the node in; None if none adds more than
        ``min_gain``."""
        seq = np.array(nodes, dtype=np.int64)
        cands = np.ascontiguousarray(outside, dtype=np.int64)
        _, out_at, in_at, node = _best_swap(
            seq, cands, self.open_end, length, budget, min_gain, self.data
        )
        return None if out_at < 0 else (out_at, in_at, node)
