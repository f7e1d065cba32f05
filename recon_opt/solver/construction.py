"""Construction: first paths, by value per length or guided by the LP's fractional visits."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from recon_opt.solver.moves import best_insert
from recon_opt.solver.route import Route, Routes

__all__ = ["construct_from_visits", "construct_greedy"]


def construct_greedy(routes: Routes) -> Route:
    """Grow a path from the least one by the best value per unit of added length."""
    route = routes.route(routes.empty_path())
    while best_insert(routes, route, ratio=True):
        pass
    return route


def construct_from_visits(
    routes: Routes, visits: NDArray[np.float64], threshold: float = 0.5
) -> Route:
    """Cheapest insertion of the nodes with LP value ``y* ≥ threshold``, highest first, while
    the budget allows."""
    route = routes.route(routes.empty_path())
    for v in np.argsort(-visits, kind="stable").tolist():
        if visits[v] < threshold:
            break
        if v in route.nodes:
            continue
        cost = routes.insertion_costs(route.nodes, np.array([v]))[:, 0]
        pos = int(np.argmin(cost))
        if route.length + cost[pos] <= routes.budget:
            routes.insert(route, pos + 1, int(v), float(cost[pos]))
    return route
