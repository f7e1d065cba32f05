"""Reduced-cost fixing: the arcs that no path better than the incumbent can use.

At the LP of bound ``U`` (every candidate arc priced), raising an arc at 0
to 1 costs at least its reduced cost ``|r|``: a path using it is worth at
most ``U + r``.  Arcs with ``U + r`` below the incumbent are fixed to 0 (in
the model) or left out (not in it).  When more arcs than the MIP can take
are left, the arcs of highest ``U + r`` are kept, and the highest ``U + r``
of those left out bounds every path that uses one of them.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from recon_opt.solver.lp import LpRelaxation
from recon_opt.solver.model import ArcModel

__all__ = ["Restriction", "restrict_for_mip"]


@dataclass(frozen=True)
class Restriction:
    """What :func:`restrict_for_mip` did."""

    fixed: int
    """Arcs in the model fixed to 0."""
    added: int
    """Arcs brought into the model."""
    outside_bound: float
    """A bound on every path that uses an arc left out by the cap (``-inf`` if the cap
    left out none that a path better than the incumbent may use)."""

    @property
    def capped(self) -> bool:
        """Whether the cap left out arcs that a better path might use."""
        return bool(np.isfinite(self.outside_bound))


def restrict_for_mip(
    model: ArcModel,
    lp: LpRelaxation,
    incumbent: float,
    max_arcs: int | None = None,
    cap: bool = False,
) -> Restriction | None:
    """Keep in ``model`` only arcs a path better than ``incumbent`` may use.

    If more than ``max_arcs`` would be left, returns None (the model
    unchanged), or with ``cap`` keeps the ``max_arcs`` arcs of highest ``U +
    r`` only (see :attr:`Restriction.outside_bound`).  Without reduced costs
    (the LP never solved), every arc enters if they fit.
    """
    if lp.arc_reduced_costs is None or lp.arc_values is None or not np.isfinite(lp.bound):
        missing = np.nonzero(model.arc_col < 0)[0]
        if max_arcs is not None and model.arcs.size > max_arcs:
            return None
        model.add_arcs(missing)
        return Restriction(0, int(missing.size), -np.inf)
    margin = 1e-6 * max(1.0, abs(incumbent))
    if model.problem.objective_step:
        # an improving path is worth at least the incumbent + a step
        margin = -model.problem.step_gap
    worth = np.where(lp.arc_values > 1e-9, np.inf, lp.bound + lp.arc_reduced_costs)
    useless = worth < incumbent - margin
    outside = -np.inf
    if max_arcs is not None and int((~useless).sum()) > max_arcs:
        if not cap:
            return None
        # the arcs the LP uses always stay, so the restricted model has its optimum
        keep = max(max_arcs, 2 * int(np.isinf(worth).sum()))
        order = np.argsort(-worth, kind="stable")
        if keep < order.size and worth[order[keep]] >= incumbent - margin:
            useless[order[:keep]] = False
            useless[order[keep:]] = True
            outside = float(worth[order[keep]])
    needed = np.nonzero(~useless & (model.arc_col < 0))[0]
    model.add_arcs(needed)
    fixed = model.arc_col[useless & (model.arc_col >= 0)]
    for cols, upper in (
        (fixed, 0.0),
        (model.arc_col[~useless & (model.arc_col >= 0)], 1.0),  # fixed by an earlier call
    ):
        model.highs.changeColsBounds(
            cols.size, cols.astype(np.int32), np.zeros(cols.size), np.full(cols.size, upper)
        )
    return Restriction(int(fixed.size), int(needed.size), outside)
