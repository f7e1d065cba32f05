"""Brute force over every feasible path of a small problem: the reference optimum."""

from __future__ import annotations

import itertools

import numpy as np

from recon_opt.models import EndRule, Objective, OrienteeringProblem


def mf_reward(problem: OrienteeringProblem, path: list[int]) -> float:
    """The paper's decayed rewards of a path, computed set by set (independent of the
    package's evaluator): node ``w`` is worth the value of its sets, times, for each node ``v``
    before it, one minus the value they share over its own."""
    nodes = list(path)
    if problem.end is EndRule.CLOSED and len(nodes) > 1 and nodes[-1] == nodes[0]:
        nodes = nodes[:-1]
    total = 0.0
    for k, w in enumerate(nodes):
        own = set(problem.covers[w])
        reward = sum(problem.set_values[h] for h in own)
        factor = 1.0
        for v in nodes[:k]:
            shared = sum(problem.set_values[h] for h in own & set(problem.covers[v]))
            factor *= 1.0 - shared / reward if reward > 0 else 1.0
        total += reward * factor
    return total


def brute_force(problem: OrienteeringProblem) -> tuple[float, list[int] | None]:
    """The best value and a best path, by enumerating every path (independent of the solvers)."""
    d = problem.distances
    s, n = problem.start, problem.n_nodes
    budget = np.inf if problem.budget is None else problem.budget * (1 + 1e-9) + 1e-12
    end = problem.end_node if problem.end is EndRule.FIXED else None
    inner = [v for v in range(n) if v != s and v != end]
    best: list[float | list[int] | None] = [-np.inf, None]

    def value(path: list[int]) -> float:
        length = sum(d[a, b] for a, b in itertools.pairwise(path))
        if problem.objective is Objective.MF:
            return mf_reward(problem, path) - problem.alpha * length
        covered = {k for v in path for k in problem.covers[v]}
        return sum(problem.set_values[k] for k in covered) - problem.alpha * length

    def close(path: list[int], length: float) -> None:
        if problem.end is EndRule.FIXED:
            assert end is not None
            full, total = [*path, end], length + d[path[-1], end]
        elif problem.end is EndRule.CLOSED and len(path) > 1:
            full, total = [*path, s], length + d[path[-1], s]
        else:
            full, total = path, length
        if total <= budget:
            v = value(full)
            if v > best[0]:  # type: ignore[operator]
                best[0], best[1] = v, full

    def grow(path: list[int], length: float) -> None:
        close(path, length)
        for v in inner:
            if v not in path:
                add = length + d[path[-1], v]
                if add <= budget:
                    grow([*path, v], add)

    grow([s], 0.0)
    return float(best[0]), best[1]  # type: ignore[arg-type, return-value]
