"""Brute force over every feasible path of a small problem: the reference optimum."""

from __future__ import annotations

import itertools

import numpy as np

from recon_opt.models import EndRule, OrienteeringProblem


def brute_force(problem: OrienteeringProblem) -> tuple[float, list[int] | None]:
    """The best value and a best path, by enumerating every path (independent of the solvers)."""
    d = problem.distances
    s, n = problem.start, problem.n_nodes
    budget = np.inf if problem.budget is None else problem.budget * (1 + 1e-9) + 1e-12
    end = problem.end_node if problem.end is EndRule.FIXED else None
    inner = [v for v in range(n) if v != s and v != end]
    best: list[float | list[int] | None] = [-np.inf, None]

    def value(path: list[int]) -> float:
        covered = {k for v in path for k in problem.covers[v]}
        length = sum(d[a, b] for a, b in itertools.pairwise(path))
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
