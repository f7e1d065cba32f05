"""The exact MIP on HiGHS: a solve-and-cut loop over the arc formulation.

HiGHS has no lazy constraints, so integer solutions are checked here: a
solution with subtours gets the cuts that forbid them and the model is
solved again, warm-started from the best path known.  Every bound reported
is the dual bound of a relaxation of the problem (the LP with cuts, or the
MIP with fewer cuts than the full model), so it is a valid bound.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass

import highspy
import numpy as np

from recon_opt.formulation import ArcModel

__all__ = ["SMALL_MIP_ARCS", "STATUS_MAP", "MipOutcome", "is_small_mip", "solve_mip"]

SMALL_MIP_ARCS = 1500
"""Up to this many arcs, HiGHS keeps its sub-MIP heuristics (RINS, RENS, root reduced cost)
and reliability branching, and the MIP runs to the deadline without a stop margin."""

STATUS_MAP: dict[highspy.HighsModelStatus, str] = {
    highspy.HighsModelStatus.kOptimal: "OPTIMAL",
    highspy.HighsModelStatus.kInfeasible: "INFEASIBLE",
    highspy.HighsModelStatus.kTimeLimit: "TIME_LIMIT",
    highspy.HighsModelStatus.kInterrupt: "TIME_LIMIT",
    highspy.HighsModelStatus.kSolutionLimit: "TIME_LIMIT",
    highspy.HighsModelStatus.kIterationLimit: "TIME_LIMIT",
}
"""HiGHS model statuses as recon_opt statuses; any other is ``ERROR``."""


@dataclass
class MipOutcome:
    """What the solve-and-cut loop found."""

    bound: float
    proven: bool
    rounds: int
    status: str
    message: str = ""


def is_small_mip(model: ArcModel) -> bool:
    """Whether the model is small enough for HiGHS's defaults (its steps stay short)."""
    return model.n_arcs <= SMALL_MIP_ARCS


def solve_mip(
    model: ArcModel,
    deadline: float,
    offer: Callable[[list[int]], bool],
    best_path: Callable[[], list[int] | None],
    rel_gap: float = 0.0,
    sub_mips: bool = True,
    flow_rows: bool = False,
) -> MipOutcome:
    """Solve the model as a MIP with subtour cuts added until the optimum is a path.

    Parameters
    ----------
    model
        The arc model (its LP cuts, if any, are kept).
    deadline
        Wall-clock time (``time.perf_counter``) to stop at.
    offer
        Called with every path found (from HiGHS's incumbents, repaired by
        dropping subtours); returns whether it became the incumbent.
    best_path
        The best feasible path known, for warm starts.
    rel_gap
        Relative gap at which HiGHS may stop (at least 1e-7).
    sub_mips
        Whether HiGHS may run its sub-MIP heuristics on a small model (off
        when a local search has supplied the incumbent: they cost time there
        and rarely find better paths); default True.
    flow_rows
        Budget problems: order the path by flow rows rather than by
        distance-order rows (:meth:`ArcModel.add_order_rows`); default False.
    """
    p = model.problem
    h = model.highs
    model.add_order_rows(flow=flow_rows)
    model.set_integrality(True)
    h.setOptionValue("mip_rel_gap", max(1e-7, rel_gap))
    h.setOptionValue("mip_abs_gap", max(1e-6, (1 - 1e-6) * p.objective_step))
    # HiGHS does not poll its interrupt inside sub-MIPs or long strong branching (seconds
    # past the deadline on recon rounds of 5000 arcs): on large models, where our own search
    # supplies the incumbents, sub-MIP heuristics are off and pseudo-costs are trusted at
    # once; small models keep both (HiGHS's defaults: they find and prove optima there) and
    # are presolved (it drops the arcs fixed against the incumbent: Tsiligirides proofs took
    # 15 % less time; large models keep it off, as the LP re-solves do)
    small = is_small_mip(model)
    for heuristic in ("rins", "rens", "root_reduced_cost"):
        h.setOptionValue(f"mip_heuristic_run_{heuristic}", small and sub_mips)
    h.setOptionValue("mip_pscost_minreliable", 8 if small else 0)
    h.setOptionValue("presolve", "on" if small else "off")

    n_cols = [model.n_cols]

    def improving(event: object) -> None:
        sol = np.asarray(event.data_out.mip_solution)  # type: ignore[attr-defined]
        if sol.size == n_cols[0]:
            path, _ = model.path_from(sol)
            offer(path)

    h.cbMipImprovingSolution.subscribe(improving)
    bound, rounds, status_text = float("inf"), 0, "TIME_LIMIT"
    try:
        while time.perf_counter() < deadline:
            warm = best_path()
            if warm is not None:
                cols = model.columns_of(warm)
                h.setSolution(cols.size, np.arange(cols.size, dtype=np.int32), cols)
            n_cols[0] = model.n_cols
            status = model.run(deadline)
            rounds += 1
            info = h.getInfo()
            if status == highspy.HighsModelStatus.kInfeasible:
                # with arcs fixed against an incumbent: nothing beats the incumbent
                return MipOutcome(bound, False, rounds, "INFEASIBLE")
            dual = float(info.mip_dual_bound)
            if np.isfinite(dual):
                bound = min(bound, dual)
            status_text = STATUS_MAP.get(status, "ERROR")
            if status_text == "ERROR":
                return MipOutcome(bound, False, rounds, "ERROR", h.modelStatusToString(status))
            if info.primal_solution_status != 2:  # no feasible point
                break
            sol = np.asarray(h.getSolution().col_value)
            path, cycles = model.path_from(sol)
            offer(path)
            if cycles:
                model.add_cuts(model.cycle_cuts(cycles))
                continue
            if status == highspy.HighsModelStatus.kOptimal:
                return MipOutcome(bound, True, rounds, "OPTIMAL")
            break
    finally:
        h.cbMipImprovingSolution.unsubscribe(improving)
    return MipOutcome(bound, False, rounds, status_text)
