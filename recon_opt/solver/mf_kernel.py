"""The paper's mf metric on routes: exact values, and the gains of insertions, incrementally.

A route's mf value is ``Σ_k c_k − α · length`` with contributions ``c_k = r_k Π_{j<k} f[n_j,
n_k]`` (:func:`recon_opt.solver.objectives.decay_factors`).  Putting node ``v`` at position ``p``
gives it ``r_v Π_{j<p} f[n_j, v]`` and multiplies the contribution of every later node ``n_k``
by ``f[v, n_k]``: the gain is ``r_v P[p, v] + Σ_{k≥p} c_k (f[v, n_k] − 1)``, prefix products
and suffix sums over the route, for every position and candidate.

The kernels are compiled (numba) and do their arithmetic in the order NumPy's array
expressions for the same values take — products and the suffix sums from the first and the
last node on, totals by NumPy's pairwise summation (:func:`_total`) — so that a search on the
mf metric takes the steps of the generic loop of the moves, bit for bit, only faster.  The
swap scan is shared with the expected objective (:mod:`~recon_opt.solver.swap_kernel`).
"""

from __future__ import annotations

import numpy as np
from numba import njit
from numpy.typing import NDArray

from recon_opt.models import EndRule, OrienteeringProblem
from recon_opt.solver.objectives import decay_factors
from recon_opt.solver.swap_kernel import best_insertion, removal_saving, without

__all__ = ["Decay", "load_kernels"]


@njit(cache=True)
def _block(a: NDArray[np.float64], lo: int, n: int) -> float:
    """The sum of ``a[lo : lo + n]``, ``n ≤ 128``, as NumPy's pairwise summation adds a block:
    sequentially below 8, else in eight running sums."""
    if n < 8:
        res = 0.0
        for i in range(lo, lo + n):
            res += a[i]
        return res
    r = a[lo : lo + 8].copy()
    i = 8
    while i < n - (n % 8):
        for j in range(8):
            r[j] += a[lo + i + j]
        i += 8
    res = float(((r[0] + r[1]) + (r[2] + r[3])) + ((r[4] + r[5]) + (r[6] + r[7])))
    while i < n:
        res += a[lo + i]
        i += 1
    return res


@njit(cache=True)
def _total(a: NDArray[np.float64]) -> float:
    """``a.sum()``, bit for bit: NumPy's pairwise summation, which splits a run longer than
    128 in halves (the first a multiple of 8) and adds their sums.  The halves are walked
    with a stack, not by recursion (numba's cache does not reload recursive functions)."""
    if a.size <= 128:
        return _block(a, 0, a.size)
    depth = 64
    los = np.empty(depth, dtype=np.int64)
    ns = np.empty(depth, dtype=np.int64)
    phase = np.zeros(depth, dtype=np.int64)
    sums = np.empty(depth)
    top, held = 0, 0
    los[0], ns[0] = 0, a.size
    while top >= 0:
        lo, n = los[top], ns[top]
        if n <= 128:
            sums[held] = _block(a, lo, n)
            held += 1
            top -= 1
            continue
        half = n // 2
        half -= half % 8
        if phase[top] == 0:  # the first half
            phase[top] = 1
            top += 1
            los[top], ns[top], phase[top] = lo, half, 0
        elif phase[top] == 1:  # then the second
            phase[top] = 2
            top += 1
            los[top], ns[top], phase[top] = lo + half, n - half, 0
        else:  # both summed: add them
            held -= 1
            sums[held - 1] = sums[held - 1] + sums[held]
            top -= 1
    return float(sums[0])


@njit(cache=True)
def _contributions(
    seq: NDArray[np.int64], rewards: NDArray[np.float64], factors: NDArray[np.float64]
) -> NDArray[np.float64]:
    """``c_k`` of each node of the visits ``seq``, in order."""
    m = seq.size
    c = np.empty(m)
    for k in range(m):
        decay = 1.0
        for j in range(k):
            decay *= factors[seq[j], seq[k]]
        c[k] = rewards[seq[k]] * decay
    return c


@njit(cache=True)
def _gains(
    seq: NDArray[np.int64],
    c: NDArray[np.float64],
    cands: NDArray[np.int64],
    rewards: NDArray[np.float64],
    factors: NDArray[np.float64],
) -> NDArray[np.float64]:
    """The reward gained by putting each candidate (columns) at each position ``p = 0 … m``
    (rows) of the visits ``seq`` whose contributions are ``c``."""
    m = seq.size
    gains = np.empty((m + 1, cands.size))
    for j in range(cands.size):
        v = cands[j]
        prefix = 1.0
        gains[0, j] = prefix
        for p in range(m):
            prefix *= factors[seq[p], v]
            gains[p + 1, j] = prefix
        suffix = 0.0
        gains[m, j] = rewards[v] * gains[m, j] + suffix
        for k in range(m - 1, -1, -1):
            suffix += (factors[v, seq[k]] - 1.0) * c[k]
            gains[k, j] = rewards[v] * gains[k, j] + suffix
    return gains


@njit(cache=True)
def _visits(nodes: NDArray[np.int64], closed: bool) -> NDArray[np.int64]:
    """The nodes a route visits, once each (a closed tour's return is not a visit)."""
    return nodes[:-1] if closed and nodes.size > 1 else nodes


@njit(cache=True)
def _reward(
    nodes: NDArray[np.int64],
    closed: bool,
    rewards: NDArray[np.float64],
    factors: NDArray[np.float64],
) -> float:
    """The decayed rewards of the route ``nodes``."""
    return _total(_contributions(_visits(nodes, closed), rewards, factors))


@njit(cache=True)
def _removal_losses(
    nodes: NDArray[np.int64],
    first: int,
    stop: int,
    closed: bool,
    rewards: NDArray[np.float64],
    factors: NDArray[np.float64],
) -> NDArray[np.float64]:
    """The rewards lost by taking out the node at each position ``first … stop − 1``."""
    losses = np.zeros(nodes.size)
    whole = _reward(nodes, closed, rewards, factors)
    for pos in range(first, stop):
        losses[pos] = whole - _reward(without(nodes, pos), closed, rewards, factors)
    return losses


@njit(cache=True)
def _best_swap(
    nodes: NDArray[np.int64],
    outside: NDArray[np.int64],
    open_end: bool,
    closed: bool,
    length: float,
    budget: float,
    min_gain: float,
    rewards: NDArray[np.float64],
    factors: NDArray[np.float64],
    d: NDArray[np.float64],
    alpha: float,
) -> tuple[float, int, int, int]:
    """The best swap of :func:`~recon_opt.solver.moves.best_swap` (a node out, one from
    ``outside`` in, within ``budget``), weighed as its loop over positions weighs them: its
    gain, the position out, the position in (in the route without it) and the node in, if it
    gains more than ``min_gain``; else ``min_gain`` and −1s."""
    n = nodes.size
    last = n if open_end else n - 1
    losses = _removal_losses(nodes, 1, last, closed, rewards, factors)
    best = (min_gain, -1, -1, -1)
    for pos in range(1, last):
        loss = losses[pos]
        saving = removal_saving(nodes, pos, d)
        rest = without(nodes, pos)
        visits = _visits(rest, closed)
        gains = _gains(visits, _contributions(visits, rewards, factors), outside, rewards, factors)
        rows = rest.size - 1 + int(open_end)
        floor = loss - alpha * saving + min_gain
        useful = np.zeros(outside.size, dtype=np.bool_)
        for j in range(outside.size):
            for r in range(rows):
                useful[j] = useful[j] or gains[r + 1, j] > floor
        best = best_insertion(
            rest,
            gains[1:],
            outside,
            useful,
            rows,
            pos,
            loss,
            saving,
            length,
            budget,
            d,
            alpha,
            best,
        )
    return best


def load_kernels() -> None:
    """Call every kernel once on a tiny route, so that numba has loaded (or compiled) them."""
    nodes, cands = np.array([0, 1], dtype=np.int64), np.array([2], dtype=np.int64)
    rewards, factors = np.ones(3), np.ones((3, 3))
    _removal_losses(nodes, 1, 2, False, rewards, factors)
    _gains(nodes, _contributions(nodes, rewards, factors), cands, rewards, factors)
    _best_swap(nodes, cands, True, False, 1.0, 10.0, 1e-9, rewards, factors, factors, 1.0)


class Decay:
    """The mf metric of one problem's routes (routes as :class:`~recon_opt.solver.route.Route`
    holds them: the start first, a fixed end or the start again last)."""

    def __init__(self, problem: OrienteeringProblem):
        self.rewards, self.factors = decay_factors(problem)
        self.closed = problem.end is EndRule.CLOSED
        self.open_end = problem.end is EndRule.FREE
        self.d = np.ascontiguousarray(problem.distances, dtype=np.float64)
        self.alpha = float(problem.alpha)

    def contributions(self, nodes: list[int]) -> NDArray[np.float64]:
        """``c_k`` of each visited node, in order."""
        seq = _visits(np.array(nodes, dtype=np.int64), self.closed)
        return _contributions(seq, self.rewards, self.factors)

    def reward(self, nodes: list[int]) -> float:
        """The decayed rewards of a route (its mf value before the length term)."""
        return _reward(np.array(nodes, dtype=np.int64), self.closed, self.rewards, self.factors)

    def removal_losses(self, nodes: list[int], positions: range) -> NDArray[np.float64]:
        """The rewards lost by taking out the node at each of ``positions`` (others 0)."""
        seq = np.array(nodes, dtype=np.int64)
        return _removal_losses(
            seq, positions.start, positions.stop, self.closed, self.rewards, self.factors
        )

    def insertion_gains(self, nodes: list[int], cands: NDArray[np.int64]) -> NDArray[np.float64]:
        """Reward gained by putting each candidate (columns) at each position (rows: before
        index 1, 2, …, and after the last node on an open path), as the insertion costs of
        :meth:`~recon_opt.solver.route.Routes.insertion_costs` are laid out."""
        seq = _visits(np.array(nodes, dtype=np.int64), self.closed)
        c = _contributions(seq, self.rewards, self.factors)
        gains = _gains(
            seq, c, np.ascontiguousarray(cands, dtype=np.int64), self.rewards, self.factors
        )
        # before index 1 .. len(nodes) − 1 (for a closed tour the last is the return, which
        # is the end of the visits), then on an open path after the last node
        return gains[1 : len(nodes) + int(self.open_end)]

    def best_swap(
        self,
        nodes: list[int],
        outside: NDArray[np.int64],
        length: float,
        budget: float,
        min_gain: float,
    ) -> tuple[int, int, int] | None:
        """The swap that adds most value, as :func:`~recon_opt.solver.moves.best_swap` weighs
        them: the position out, the position in (in the route without it) and the node in;
        None if none adds more than ``min_gain``."""
        _, out_at, in_at, node = _best_swap(
            np.array(nodes, dtype=np.int64),
            np.ascontiguousarray(outside, dtype=np.int64),
            self.open_end,
            self.closed,
            length,
            budget,
            min_gain,
            self.rewards,
            self.factors,
            self.d,
            self.alpha,
        )
        return None if out_at < 0 else (out_at, in_at, node)
