"""The solver's earlier home, kept so that ``from recon_opt.solvers import solve`` and calls
written for it (``solve(problem, "auto", 10.0)``) go on working.

Everything lives in :mod:`recon_opt.orienteering` now; new code calls that ``solve``.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from recon_opt.models import Incumbent, OrienteeringProblem, ReconInstance, SolveResult
from recon_opt.orienteering import METHODS
from recon_opt.orienteering import solve as _solve

__all__ = ["METHODS", "solve"]


def solve(
    problem: OrienteeringProblem | ReconInstance,
    method: str = "auto",
    time_limit: float = 10.0,
    seed: int = 0,
    threads: int = 1,
    on_best: Callable[[Incumbent], None] | None = None,
    max_mip_arcs: int = 5000,
    gap_tolerance: float = 0.0,
    order_rows: str = "auto",
    **keywords: Any,
) -> SolveResult:
    """:func:`recon_opt.orienteering.solve` with the earlier positional signature (the
    ``keywords`` are the newer ones of that function: ``iterations``, ``stop``, ``objective``,
    ``params`` and the settings of :class:`~recon_opt.solver.params.SolveParams`).

    Examples
    --------
    >>> p = OrienteeringProblem.from_node_prizes(
    ...     [[0, 2, 2], [2, 0, 3], [2, 3, 0]], [0, 4, 5], budget=4)
    >>> solve(p, "mip", 5.0).objective
    5.0
    """
    return _solve(
        problem,
        method,
        time_limit=time_limit,
        seed=seed,
        on_best=on_best,
        gap_tolerance=gap_tolerance,
        threads=threads,
        max_mip_arcs=max_mip_arcs,
        order_rows=order_rows,
        **keywords,
    )
