"""The MIP loop: HiGHS's branch-and-cut on the arc model, with subtour cuts added between solves.

HiGHS has no lazy constraints, so integer solutions are checked here: one
with subtours gets the rows that forbid them and the model is solved again,
warm-started from the best path known.  Every bound reported is the dual
bound of a relaxation of the problem (the MIP with fewer rows than the full
model, over the arcs reduced-cost fixing left), so it is a valid bound on
the paths that use only those arcs.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from enum import Enum

import numpy as np

from recon_opt.solver.highs import HighsOutcome
from recon_opt.solver.model import ArcModel
from recon_opt.solver.order_rows import add_order_rows
from recon_opt.solver.separation import cycle_cuts
from recon_opt.solver.solutions import columns_of, path_from

__all__ = ["MipOutcome", "MipStatus", "solve_mip"]


class MipStatus(Enum):
    """How the MIP loop ended."""

    OPTIMAL = "optimal"
    """The restricted model's optimum is proven (its bound is met)."""
    NO_BETTER = "no_better"
    """The restricted model, whose arcs were fixed against the incumbent, has no point:
    nothing in it beats the incumbent."""
    STOPPED = "stopped"
    """A stopping criterion or the deadline ended it."""
    ERROR = "error"
    """HiGHS failed."""


@dataclass(frozen=True)
class MipOutcome:
    """What the MIP loop found."""

    status: MipStatus
    bound: float
    """The best dual bound of the restricted model (``inf`` if none)."""
    rounds: int
    message: str = ""


_OUTCOME_STATUS = {
    HighsOutcome.OPTIMAL: MipStatus.OPTIMAL,
    HighsOutcome.INFEASIBLE: MipStatus.NO_BETTER,
    HighsOutcome.STOPPED: MipStatus.STOPPED,
    HighsOutcome.ERROR: MipStatus.ERROR,
}


def _configure(
    model: ArcModel, rel_gap: float, small: bool, sub_mips: bool, flow_rows: bool
) -> None:
    """Order rows, integrality and HiGHS's MIP options for this model."""
    h = model.highs
    add_order_rows(model, flow=flow_rows)
    model.set_integrality(True)
    h.setOptionValue("mip_rel_gap", max(1e-7, rel_gap))
    h.setOptionValue("mip_abs_gap", model.problem.step_gap)
    # HiGHS does not poll its interrupt inside sub-MIPs or long strong branching (seconds
    # past the deadline on recon rounds of 5000 arcs): on large models, where our own search
    # supplies the incumbents, sub-MIP heuristics are off and pseudo-costs are trusted at
    # once; small models keep both (HiGHS's defaults: they find and prove optima there) and
    # are presolved (it drops the arcs fixed against the incumbent: Tsiligirides proofs take
    # 15 % less time; large models keep it off, as the LP re-solves do)
    for heuristic in ("rins", "rens", "root_reduced_cost"):
        h.setOptionValue(f"mip_heuristic_run_{heuristic}", small and sub_mips)
    h.setOptionValue("mip_pscost_minreliable", 8 if small else 0)
    h.setOptionValue("presolve", "on" if small else "off")


def solve_mip(
    model: ArcModel,
    deadline: float,
    should_stop: Callable[[], bool],
    offer: Callable[[list[int]], bool],
    best_path: Callable[[], list[int] | None],
    rel_gap: float = 0.0,
    small: bool = True,
    sub_mips: bool = True,
    flow_rows: bool = False,
) -> MipOutcome:
    """Solve the model as a MIP with subtour cuts added until the optimum is a path.

    HiGHS runs until ``deadline`` (``time.perf_counter``) or until ``should_stop()``,
    which it polls, holds.  Every path found — HiGHS's incumbents, and the path of each
    integer solution beside its cycles — goes to ``offer``; ``best_path()`` gives the warm
    start of each solve.  ``rel_gap`` is the relative gap at which HiGHS may stop (at least
    1e-7).  ``small``: HiGHS's defaults fit the model (:func:`_configure`); ``sub_mips``:
    its sub-MIP heuristics may run on a small model (off when a search has supplied the
    incumbent: they cost time there and rarely find better paths); ``flow_rows``: budget
    problems order paths by flow rows, not distance rows (:mod:`~recon_opt.solver.order_rows`).
    """
    h = model.highs
    _configure(model, rel_gap, small, sub_mips, flow_rows)
    n_cols = [model.n_cols]

    def improving(event: object) -> None:
        # runs inside HiGHS: a failure here must not propagate
        try:
            sol = np.asarray(event.data_out.mip_solution)  # type: ignore[attr-defined]
            if sol.size == n_cols[0]:
                offer(path_from(model, sol)[0])
        except Exception:
            pass

    h.cbMipImprovingSolution.subscribe(improving)
    bound, rounds, status = math.inf, 0, MipStatus.STOPPED
    try:
        while not should_stop():
            warm = best_path()
            if warm is not None:
                cols = columns_of(model, warm)
                h.setSolution(cols.size, np.arange(cols.size, dtype=np.int32), cols)
            n_cols[0] = model.n_cols
            status = _OUTCOME_STATUS[model.run(deadline, should_stop)]
            rounds += 1
            if status is MipStatus.NO_BETTER:
                return MipOutcome(status, bound, rounds)
            info = h.getInfo()
            if math.isfinite(float(info.mip_dual_bound)):
                bound = min(bound, float(info.mip_dual_bound))
            if status is MipStatus.ERROR:
                return MipOutcome(status, bound, rounds, h.modelStatusToString(h.getModelStatus()))
            if info.primal_solution_status != 2:  # no feasible point
                break
            path, cycles = path_from(model, np.asarray(h.getSolution().col_value))
            offer(path)
            if cycles:
                model.cuts.add(cycle_cuts(model, cycles))
                status = MipStatus.STOPPED
                continue
            break
    finally:
        h.cbMipImprovingSolution.unsubscribe(improving)
    return MipOutcome(status, bound, rounds)
