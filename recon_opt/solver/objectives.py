"""What a plan is worth, and whether it is a plan at all: the one place that says so.

Every solver result passes through :func:`check_path` and :func:`path_value`.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence

import numpy as np

from recon_opt.models import EndRule, Objective, OrienteeringProblem, ReconInstance

__all__ = [
    "PlanError",
    "check_path",
    "check_plan",
    "coverage_value",
    "decay_factors",
    "expected_value",
    "mf_rewards",
    "mf_value",
    "path_length",
    "path_value",
    "plan_length",
    "plan_value",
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
    """The exact value of ``path`` under the problem's objective: the covered value minus
    ``alpha`` times the length, the mf value (:func:`mf_value`) or the expected value
    (:func:`expected_value`).

    Examples
    --------
    >>> p = OrienteeringProblem.from_node_prizes([[0, 3], [3, 0]], [0, 5], alpha=1.0)
    >>> path_value(p, [0, 1])
    2.0
    """
    if problem.objective is Objective.MF:
        return mf_value(problem, path)
    if problem.objective is Objective.EXPECTED:
        return expected_value(problem, path)
    return coverage_value(problem, path) - problem.alpha * path_length(problem.distances, path)


def decay_factors(problem: OrienteeringProblem) -> tuple[np.ndarray, np.ndarray]:
    """Each node's reward ``r_w`` (the value of the sets it covers) and the factors
    ``mf[v, w] = 1 − value(C(v) ∩ C(w)) / r_w`` (``mf[w, w] = 0``; 1 where ``r_w = 0``)."""
    n, values = problem.n_nodes, problem.set_values
    incidence = np.zeros((n, max(problem.n_sets, 1)))
    for i, cov in enumerate(problem.covers):
        incidence[i, sorted(set(cov))] = 1.0
    weighted = incidence * np.concatenate([values, np.zeros(incidence.shape[1] - values.size)])
    rewards = weighted.sum(axis=1)
    shared = incidence @ weighted.T  # shared[v, w] = value(C(v) ∩ C(w))
    with np.errstate(divide="ignore", invalid="ignore"):
        factors = np.where(rewards[None, :] > 0, 1.0 - shared / rewards[None, :], 1.0)
    np.fill_diagonal(factors, 0.0)
    return rewards, np.clip(factors, 0.0, 1.0)


def _visits(problem: OrienteeringProblem, path: Sequence[int]) -> list[int]:
    """The nodes a path visits, in order, once each (a closed tour's return is not a visit)."""
    nodes = list(path)
    if problem.end is EndRule.CLOSED and len(nodes) > 1 and nodes[-1] == nodes[0]:
        nodes = nodes[:-1]
    return nodes


def mf_value(problem: OrienteeringProblem | ReconInstance, path: Sequence[int]) -> float:
    """The paper's order-dependent metric (SPEC §4, Figure 8) of a path of node indices.

    ``Σ_k [rewardof_k(w_k) − α · d(w_{k−1}, w_k)]`` with ``rewardof_k(x) =
    rewardof(x) · Π_{j<k} mf(w_j, x)``, the product over the nodes visited before (the
    start's reward counts too; a recon round's start covers nothing).  A recon instance is
    valued as its problem (:meth:`OrienteeringProblem.from_recon`).

    Examples
    --------
    >>> p = OrienteeringProblem(np.zeros((3, 3)), 0, ((), (0, 1), (1,)), np.array([2.0, 4.0]))
    >>> mf_value(p, [0, 1, 2])  # node 2's reward 4 decays by 1 − 4/4: it adds nothing
    6.0
    >>> mf_value(p, [0, 2, 1])  # node 1's reward 6 decays by 1 − 4/6
    6.0
    """
    if isinstance(problem, ReconInstance):
        problem = OrienteeringProblem.from_recon(problem)
    rewards = mf_rewards(problem, _visits(problem, path))
    return rewards - problem.alpha * path_length(problem.distances, path)


def mf_rewards(problem: OrienteeringProblem, visits: Sequence[int]) -> float:
    """The mf metric's rewards ``Σ_k rewardof(w_k) · Π_{j<k} mf(w_j, w_k)`` of ``visits`` in
    the order they happen: one path's nodes, or a team's visits merged by the time each
    vehicle reaches them (the factors decay a reward whoever visited before).

    Examples
    --------
    >>> p = OrienteeringProblem(np.zeros((3, 3)), 0, ((), (0, 1), (1,)), np.array([2.0, 4.0]))
    >>> mf_rewards(p, [0, 2, 1])
    6.0
    """
    rewards, factors = decay_factors(problem)
    nodes = list(visits)
    return float(
        sum(
            float(rewards[w]) * math.prod(float(factors[nodes[j], w]) for j in range(k))
            for k, w in enumerate(nodes)
        )
    )


def expected_value(problem: OrienteeringProblem, path: Sequence[int]) -> float:
    """What ``path`` is expected to be worth when it is abandoned at the first node where it
    stops (:attr:`Objective.EXPECTED`): the start's sets, then for each later node ``w_k``
    the value of the sets it covers first along the path less ``α · d(w_{k−1}, w_k)``,
    times ``Π_{j<k} (1 − abandon_chance[w_j])`` over the nodes after the start before it.

    Examples
    --------
    >>> d = np.ones((3, 3)) - np.eye(3)
    >>> p = OrienteeringProblem(d, 0, ((), (0,), (0, 1)), np.array([2.0, 4.0]), alpha=1.0,
    ...     objective="expected", abandon_chance=np.array([0.0, 0.5, 0.25]))
    >>> expected_value(p, [0, 1, 2])  # (2 − 1) + 0.5 · (4 − 1)
    2.5
    >>> expected_value(p, [0, 2, 1])  # (6 − 1) + 0.75 · (0 − 1)
    4.25
    """
    chance = problem.abandon_chance
    if chance is None:
        raise PlanError("the expected objective needs the problem's abandon_chance")
    covered: set[int] = set(problem.covers[path[0]])
    total = float(problem.set_values[sorted(covered)].sum())
    running = 1.0
    for a, b in itertools.pairwise(path):
        new = set(problem.covers[b]) - covered
        covered |= new
        first = float(problem.set_values[sorted(new)].sum()) if new else 0.0
        total += running * (first - problem.alpha * float(problem.distances[a, b]))
        running *= 1.0 - float(chance[b])
    return total


def check_plan(problem: OrienteeringProblem, paths: Sequence[Sequence[int]]) -> None:
    """Raise :class:`PlanError` unless ``paths`` is a feasible plan of ``problem``'s team:
    one path per vehicle, each feasible for its vehicle (:func:`check_path`), and no node
    visited by two vehicles other than their starts and ends (which they may share)."""
    if len(paths) != problem.n_vehicles:
        raise PlanError(f"{len(paths)} paths for a team of {problem.n_vehicles} vehicles")
    owner: dict[int, int] = {}
    for k, path in enumerate(paths):
        sub = problem.vehicle_problem(k)
        try:
            check_path(sub, path)
        except PlanError as exc:
            raise PlanError(f"vehicle {k}: {exc}") from None
        for v in _visits(sub, path):
            if v in _terminals(problem):
                continue
            if v in owner:
                raise PlanError(f"node {v} is visited by vehicles {owner[v]} and {k}")
            owner[v] = k


def _terminals(problem: OrienteeringProblem) -> set[int]:
    """The nodes vehicles start or end at."""
    if not problem.vehicles:
        return set()
    return {v.start for v in problem.vehicles} | {
        v.end_node for v in problem.vehicles if v.end_node is not None
    }


def plan_length(problem: OrienteeringProblem, paths: Sequence[Sequence[int]]) -> float:
    """The total length of a team's paths."""
    return sum(path_length(problem.distances, path) for path in paths)


def plan_value(problem: OrienteeringProblem, paths: Sequence[Sequence[int]]) -> float:
    """The exact value of a team's plan: the sets covered by any of its paths, each counted
    once, minus ``alpha`` times their total length (one path: :func:`path_value`).

    Examples
    --------
    >>> from recon_opt.models import Vehicle
    >>> p = OrienteeringProblem.from_node_prizes(np.ones((3, 3)) - np.eye(3), [0, 4, 5])
    >>> team = OrienteeringProblem.team(p, [Vehicle(0), Vehicle(0)])
    >>> plan_value(team, [[0, 1], [0, 2]])
    9.0
    """
    if len(paths) == 1:
        return path_value(problem, paths[0])
    return coverage_value(problem, [v for path in paths for v in path]) - (
        problem.alpha * plan_length(problem, paths)
    )
