"""Random small problems of every kind, the same for MIP and heuristic tests."""

from __future__ import annotations

import numpy as np

from recon_opt.models import EndRule, OrienteeringProblem


def random_problem(seed: int) -> OrienteeringProblem:
    """A random problem with n ≤ 8 nodes: node or coverage prizes, with or without a budget,
    free end, fixed end or closed tour, α ∈ {0, 0.3, 1} (α > 0 when there is no budget);
    every fifth has symmetric distances that break the triangle inequality; node prizes are
    whole numbers, multiples of 5 in every fourth problem (an objective step above 1)."""
    rng = np.random.default_rng(seed)
    n = int(rng.integers(2, 9))
    xy = rng.uniform(0, 10, size=(n, 2))
    d = np.sqrt(((xy[:, None] - xy[None]) ** 2).sum(-1))
    if seed % 5 == 4:  # distances that break the triangle inequality: detours can be shorter
        stretch = rng.uniform(0.3, 3.0, size=(n, n))
        d = d * np.triu(stretch, 1) + (d * np.triu(stretch, 1)).T
    end = [EndRule.FREE, EndRule.FIXED, EndRule.CLOSED][seed % 3]
    end_node = 1 if end is EndRule.FIXED else None
    budget = float(rng.uniform(5, 40)) if (seed // 3) % 2 == 0 else None
    alpha = (
        float(rng.choice([0.0, 0.3, 1.0])) if budget is not None else float(rng.choice([0.3, 1.0]))
    )
    if (seed // 6) % 2 == 0:
        prizes = (rng.integers(0, 20, size=n) * (5 if seed % 4 == 1 else 1)).astype(float)
        return OrienteeringProblem.from_node_prizes(
            d, prizes, 0, alpha=alpha, budget=budget, end=end, end_node=end_node
        )
    k = int(rng.integers(1, 8))
    covers = tuple(
        tuple(sorted(set(rng.integers(0, k, size=int(rng.integers(0, 4))).tolist())))
        for _ in range(n)
    )
    return OrienteeringProblem(
        d, 0, covers, rng.uniform(1, 15, size=k), alpha, budget, end, end_node
    )
