"""What a plan is worth, and whether it is a plan at all: the one place that says so.

Every solver result passes through :func:`check_path` and :func:`path_value`.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence

import numpy as np

from recon_opt.models import EndRule, OrienteeringProblem, ReconInstance

__all__ = [
    "PlanError",
    "check_path",
    "coverage_value",
    "mf_value",
    "path_length",
    "path_value",
]


class PlanError(ValueError):
    """A path that breaks a constraint of its problem; the message says which."""


def path_length(distances: np.ndarray, path: Sequence[int]) -> float:
    """Sum of the distances of consecutive nodes of ``path``."""
    return float(sum(distances[a, b] for a, b in itertools.pairwise(path)))


def _budget_tolerance(budget: float) -> float:
    return 1e-9 * max(1.0, budget)


def check_path(problem: OrienteeringProblem, path: Sequence[int]) -> None:
    """Raise :class:`PlanError` unless ``path`` is feasible for ``problem``.

    A path starts at the start, visits distinct nodes, ends at the end node
    (FIXED) or back at the start (CLOSED; the lone start is the empty
    tour), and is no longer than the budget (to a relative 1e-9).
    """
    n = problem.n_nodes
    if not path:
        raise PlanError("the path is empty; it must at least hold the start")
    for v in path:
        if not (isinstance(v, int | np.integer) and 0 <= v < n):
            raise PlanError(f"node {v!r} is not a node of the instance (0..{n - 1})")
    if path[0] != problem.start:
        raise PlanError(f"the path starts at {path[0]}, not at the start {problem.start}")
    body = list(path)
    if problem.end is EndRule.CLOSED and len(body) > 1:
        if body[-1] != problem.start:
            raise PlanError(f"a closed tour must end at the start {problem.start}, not {body[-1]}")
        body = body[:-1]
        if len(body) == 1:
            raise PlanError("a closed tour of the start alone is written as the start alone")
    if len(set(body)) != len(body):
        dup = next(v for v in body if body.count(v) > 1)
        raise PlanError(f"node {dup} is visited twice")
    if problem.end is EndRule.FIXED and path[-1] != problem.end_node:
        raise PlanError(f"the path ends at {path[-1]}, not at the end node {problem.end_node}")
    if problem.budget is not None:
        length = path_length(problem.distances, path)
        if length > problem.budget + _budget_tolerance(problem.budget):
            raise PlanError(f"the path is {length:.6f} long, over the budget {problem.budget}")


def coverage_value(problem: OrienteeringProblem, path: Sequence[int]) -> float:
    """Total value of the sets the nodes of ``path`` cover, each counted once."""
    covered = {k for v in path for k in problem.covers[v]}
    return float(problem.set_values[sorted(covered)].sum()) if covered else 0.0


def path_value(problem: OrienteeringProblem, path: Sequence[int]) -> float:
    """The exact objective: covered value minus ``alpha`` times the length.

    Examples
    --------
    >>> p = OrienteeringProblem.from_node_prizes([[0, 3], [3, 0]], [0, 5], alpha=1.0)
    >>> path_value(p, [0, 1])
    2.0
    """
    return coverage_value(problem, path) - problem.alpha * path_length(problem.distances, path)


def mf_value(instance: ReconInstance, path: Sequence[int]) -> float:
    """The paper's order-dependent metric (SPEC §4, Figure 8) of a path of node indices.

    ``Σ_k [rewardof_k(w_k) − d(w_{k−1}, w_k)]`` with ``rewardof_k(x) =
    rewardof(x) · Π_{j<k} mf(w_j, x)``, the product over the waypoints
    visited before (the start included, whose factor is 1 as it covers
    nothing).
    """
    total = 0.0
    for k in range(1, len(path)):
        w = path[k]
        factor = math.prod(instance.mf(path[j], w) for j in range(1, k))
        total += instance.reward(w) * factor - float(instance.distances[path[k - 1], w])
    return total
