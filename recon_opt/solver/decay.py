"""The paper's mf metric on routes: exact values, and the gains of insertions, incrementally.

A route's mf value is ``Σ_k c_k − α · length`` with contributions ``c_k = r_k Π_{j<k} f[n_j,
n_k]`` (:func:`recon_opt.objectives.decay_factors`).  Putting node ``v`` at position ``p``
gives it ``r_v Π_{j<p} f[n_j, v]`` and multiplies the contribution of every later node ``n_k``
by ``f[v, n_k]``: the gain is ``r_v P[p, v] + Σ_{k≥p} c_k (f[v, n_k] − 1)``, prefix products
and suffix sums over the route, for every position and candidate in one array expression.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from recon_opt.models import EndRule, OrienteeringProblem
from recon_opt.objectives import decay_factors

__all__ = ["Decay"]


class Decay:
    """The mf metric of one problem's routes (routes as :class:`~recon_opt.solver.route.Route`
    holds them: the start first, a fixed end or the start again last)."""

    def __init__(self, problem: OrienteeringProblem):
        self.rewards, self.factors = decay_factors(problem)
        self.closed = problem.end is EndRule.CLOSED
        self.open_end = problem.end is EndRule.FREE

    def visits(self, nodes: list[int]) -> list[int]:
        """The nodes a route visits, once each (a closed tour's return is not a visit)."""
        return nodes[:-1] if self.closed and len(nodes) > 1 else nodes

    def contributions(self, nodes: list[int]) -> NDArray[np.float64]:
        """``c_k`` of each visited node, in order."""
        seq = np.array(self.visits(nodes), dtype=np.int64)
        f = self.factors[np.ix_(seq, seq)]
        earlier = np.arange(seq.size)[:, None] < np.arange(seq.size)[None, :]
        return np.asarray(self.rewards[seq] * np.where(earlier, f, 1.0).prod(axis=0))

    def reward(self, nodes: list[int]) -> float:
        """The decayed rewards of a route (its mf value before the length term)."""
        return float(self.contributions(nodes).sum())

    def removal_losses(self, nodes: list[int], positions: range) -> NDArray[np.float64]:
        """The rewards lost by taking out the node at each of ``positions`` (others 0)."""
        losses = np.zeros(len(nodes))
        whole = self.reward(nodes)
        for pos in positions:
            losses[pos] = whole - self.reward(nodes[:pos] + nodes[pos + 1 :])
        return losses

    def insertion_gains(self, nodes: list[int], cands: NDArray[np.int64]) -> NDArray[np.float64]:
        """Reward gained by putting each candidate (columns) at each position (rows: before
        index 1, 2, …, and after the last node on an open path), as the insertion costs of
        :meth:`~recon_opt.solver.route.Routes.insertion_costs` are laid out."""
        seq = np.array(self.visits(nodes), dtype=np.int64)
        c = self.contributions(nodes)
        f_in = self.factors[np.ix_(seq, cands)]  # f[n_j, v]
        prefix = np.vstack([np.ones((1, cands.size)), np.cumprod(f_in, axis=0)])  # P[p, v]
        later = (self.factors[np.ix_(cands, seq)] - 1.0).T * c[:, None]  # c_k (f[v, n_k] − 1)
        suffix = np.vstack([np.cumsum(later[::-1], axis=0)[::-1], np.zeros((1, cands.size))])
        gains = self.rewards[cands][None, :] * prefix + suffix  # position p = 0 .. len(seq)
        # before index 1 .. len(nodes) − 1 (for a closed tour the last is the return, which
        # is the end of the visits), then on an open path after the last node
        return np.asarray(gains[1 : len(nodes) + int(self.open_end)])
