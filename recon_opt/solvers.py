"""One entry point for every method: ``solve(problem, method=...)`` → :class:`SolveResult`.

``"heuristic"`` runs the LP-backed anytime heuristic, ``"mip"`` the HiGHS
solve-and-cut loop, ``"auto"`` the heuristic and then the MIP warm-started
by it, all inside one wall-clock bound.  Every path a method returns is
checked and valued again by :mod:`recon_opt.objectives`.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable

import numpy as np

from recon_opt.formulation import ArcModel
from recon_opt.heuristics import LocalSearch
from recon_opt.models import (
    Incumbent,
    OrienteeringProblem,
    ReconInputError,
    ReconInstance,
    SolveResult,
    SolveStatus,
)
from recon_opt.objectives import PlanError, check_path, mf_value, path_length, path_value
from recon_opt.orienteering import SMALL_MIP_ARCS, is_small_mip, solve_mip

__all__ = ["METHODS", "solve"]

_FLOW_ROWS_GAP = 0.02
"""``order_rows="auto"`` takes flow rows on large problems above this relative gap..."""
_FLOW_ROWS_TIME = 3.0
"""...when at least this many seconds are left for the MIP: HiGHS does not interrupt its root
LP, which the flow rows make larger (0.7 s on a Chao instance of 2500 arcs)."""

_ROOT_LP_PER_ARC = 1e-4
"""Seconds per arc that HiGHS's root LP of a large MIP takes from scratch, uninterrupted (0.5 s
for 5000 arcs on the machine of the studies, some took more; flow rows count three times): a
MIP starts only when it fits."""

METHODS = ("auto", "mip", "heuristic")


class _Incumbents:
    """The best checked path so far, and the trace of improvements."""

    def __init__(
        self,
        problem: OrienteeringProblem,
        start: float,
        on_best: Callable[[Incumbent], None] | None,
    ):
        self.problem, self.start, self.on_best = problem, start, on_best
        self.path: list[int] | None = None
        self.value = -math.inf
        self.bound = math.inf
        self.trace: list[Incumbent] = []

    def offer(self, path: list[int]) -> bool:
        try:
            check_path(self.problem, path)
        except PlanError:
            return False
        value = path_value(self.problem, path)
        if value <= self.value + 1e-9 * max(1.0, abs(self.value)):
            return False
        self.path, self.value = list(path), value
        point = Incumbent(time.perf_counter() - self.start, value, self.bound)
        self.trace.append(point)
        if self.on_best is not None:
            self.on_best(point)
        return True

    def best(self) -> list[int] | None:
        return self.path

    def tighten(self, bound: float) -> None:
        """Take a new upper bound, rounded down to a value a path can have."""
        self.bound = min(self.bound, self.problem.round_down(bound))


def _check_args(method: str, time_limit: float, threads: int) -> None:
    if method not in METHODS:
        raise ReconInputError(f"method must be one of {', '.join(METHODS)}, got {method!r}")
    if not (isinstance(time_limit, int | float) and math.isfinite(time_limit) and time_limit > 0):
        raise ReconInputError(
            f"time limit must be a positive number of seconds, got {time_limit!r}"
        )
    if not (isinstance(threads, int) and threads >= 1):
        raise ReconInputError(f"threads must be an integer >= 1, got {threads!r}")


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
) -> SolveResult:
    """Solve an orienteering problem or a recon round within ``time_limit`` seconds of wall clock.

    Parameters
    ----------
    problem
        The problem; a :class:`ReconInstance` is converted with
        :meth:`OrienteeringProblem.from_recon` and its result also carries
        the mf value.
    method
        ``"auto"`` (default), ``"mip"`` or ``"heuristic"``.
    time_limit
        Wall-clock bound in seconds, > 0; default 10.
    seed
        Seed of the heuristic's random choices; default 0.
    threads
        Threads HiGHS may use; default 1.
    on_best
        Called with each new incumbent.
    max_mip_arcs
        The MIP runs only once reduced-cost fixing leaves at most this many
        arcs (a larger one would not pay within the bound); until then the
        LP cut loop goes on. Default 5000.
    gap_tolerance
        Stop once the relative gap is at most this (status FEASIBLE if it is
        not 0); default 0: run until optimal or out of time.
    order_rows
        Budget problems: the rows that order the MIP's paths,
        ``"distance"`` (big-M rows on the distance travelled per node),
        ``"flow"`` (the distance travelled as a flow on the arcs: a stronger
        LP at two rows and a column per arc) or ``"auto"`` (default): flow
        rows when ``method`` is ``"auto"`` (the gap is then to a searched
        incumbent), the problem has more than :data:`SMALL_MIP_ARCS` candidate
        arcs, the gap before the MIP exceeds 2 % and at least 3 s are left
        (HiGHS does not interrupt the MIP's root LP), where they paid on
        Chao's instances; distance rows otherwise.

    Examples
    --------
    >>> p = OrienteeringProblem.from_node_prizes(
    ...     [[0, 2, 2], [2, 0, 3], [2, 3, 0]], [0, 4, 5], budget=4)
    >>> r = solve(p, method="mip", time_limit=5)
    >>> r.status.value, r.path, r.objective
    ('OPTIMAL', (0, 2), 5.0)
    """
    _check_args(method, time_limit, threads)
    if order_rows not in ("auto", "distance", "flow"):
        raise ReconInputError(
            f"order rows must be 'auto', 'distance' or 'flow', got {order_rows!r}"
        )
    if not (isinstance(gap_tolerance, int | float) and 0 <= gap_tolerance < 1):
        raise ReconInputError(f"gap tolerance must lie in [0, 1), got {gap_tolerance!r}")
    instance = problem if isinstance(problem, ReconInstance) else None
    prob = (
        OrienteeringProblem.from_recon(problem) if isinstance(problem, ReconInstance) else problem
    )
    start = time.perf_counter()
    deadline = start + time_limit
    inc = _Incumbents(prob, start, on_best)
    stats: dict[str, object] = {"nodes": prob.n_nodes, "sets": prob.n_sets}
    ls = LocalSearch(prob, np.random.default_rng(seed))
    empty = ls.empty_path()
    try:
        check_path(prob, empty)
    except PlanError as exc:
        return SolveResult(
            SolveStatus.INFEASIBLE,
            (),
            -math.inf,
            -math.inf,
            0.0,
            time.perf_counter() - start,
            method,
            message=str(exc),
        )
    inc.offer(empty)
    status = SolveStatus.TIME_LIMIT
    message = ""
    model: ArcModel | None = None
    try:
        model = ArcModel(prob, threads)
        stats.update(
            candidate_arcs=model.n_all_arcs, visit_nodes=model.n_visit, merged_sets=model.n_sets
        )
        # a small problem (its candidate arcs, not the arcs in the model now) proves fast
        small_problem = model.n_all_arcs <= SMALL_MIP_ARCS
        # a first incumbent at once: greedy construction and local search, no perturbation
        quick = ls.improve(ls.construct_greedy(), start + min(0.05 * time_limit, 0.5))
        inc.offer(ls.path(quick))
        phases: dict[str, float] = {"quick": time.perf_counter() - start}
        stats["phase_end_s"] = phases
        lp_share = {"heuristic": 0.5, "auto": 0.65, "mip": 0.8}[method]

        def good_enough(bound: float) -> bool:
            bound = prob.round_down(bound)
            return bound - inc.value <= gap_tolerance * abs(inc.value) + 1e-9 * max(1.0, abs(bound))

        lp = model.solve_lp(start + lp_share * time_limit, good_enough=good_enough)
        phases["lp"] = time.perf_counter() - start
        inc.tighten(lp.bound)
        stats.update(
            lp_bound=lp.bound,
            lp_rounds=lp.rounds,
            lp_cuts=lp.cuts,
            lp_complete=lp.complete,
            lp_arcs=model.n_arcs,
        )
        if method in ("heuristic", "auto"):
            h_end = (
                deadline
                if method == "heuristic"
                else min(deadline, time.perf_counter() + max(0.15 * time_limit, 0.05))
            )
            best = inc.best()
            path = ls.search(
                h_end,
                lp.visits,
                inc.bound,
                inc.offer,
                (best,) if best is not None else (),
                tolerance=gap_tolerance,
                # auto: the MIP takes over once the search stalls for 5 % of the time limit,
                # or on a small problem (which HiGHS proves fast) for as long as the search
                # took to find its best path, if that is shorter
                stall=np.inf if method == "heuristic" else max(0.05, 0.05 * time_limit),
                stall_ratio=(1.0 if method == "auto" and small_problem else np.inf),
            )
            inc.offer(path)
            phases["heuristic"] = time.perf_counter() - start
            status = SolveStatus.FEASIBLE
        decided = good_enough(inc.bound)
        cap, mip_arcs = lp.complete, max_mip_arcs
        mip_margin = min(0.1 * time_limit, 1.0)
        while method in ("mip", "auto") and time.perf_counter() < deadline and not decided:
            restricted = model.restrict_for_mip(lp, inc.value, mip_arcs, cap=cap)
            if restricted is None:
                # the MIP would be too large to pay: the cut loop tightens the bound meanwhile
                more = model.solve_lp(deadline, good_enough=good_enough)
                if more.bound < lp.bound:
                    lp = more
                inc.tighten(lp.bound)
                phases["lp"] = time.perf_counter() - start
                decided = good_enough(inc.bound)
                cap = True  # next, a MIP over the arcs of highest LP value only
                continue
            stats.update(
                arcs_fixed=restricted.fixed,
                arcs_added=restricted.added,
                mip_arcs=model.n_arcs - restricted.fixed,
                mip_arc_cap=restricted.capped,
            )
            phases["restrict"] = time.perf_counter() - start
            # HiGHS's MIP polls its interrupt only between steps (its root LP solve, from
            # scratch, took up to 1.5 s on 250-node recon rounds): a large MIP is stopped a
            # margin early, and starts only if its root LP is likely to end in time; a small
            # one's steps are short
            small = is_small_mip(model)
            stop = deadline - (0.0 if small else mip_margin)
            flow = order_rows == "flow" or (
                order_rows == "auto"
                and method == "auto"  # the gap to a searched incumbent, not to a quick one
                and not small_problem
                and inc.bound - inc.value > _FLOW_ROWS_GAP * abs(inc.value)
                and stop - time.perf_counter() >= _FLOW_ROWS_TIME
            )
            root_lp = (
                0.0
                if small
                else _ROOT_LP_PER_ARC * (3 if flow else 1) * (model.n_arcs - restricted.fixed)
            )
            if stop - time.perf_counter() <= root_lp:
                break
            outcome = solve_mip(
                model,
                stop,
                inc.offer,
                inc.best,
                gap_tolerance,
                sub_mips=method == "mip",
                flow_rows=flow,
            )
            phases["mip"] = time.perf_counter() - start
            stats.update(mip_rounds=outcome.rounds, cuts=model.n_cuts)
            # the restricted model holds the paths better than the incumbent that use only
            # its arcs; a path using an arc left out is worth at most the outside bound
            outside = restricted.outside_bound
            inside = inc.value if outcome.status == "INFEASIBLE" else outcome.bound
            inside = max(inside, inc.value)  # tighten() rounds it down to a path's value
            inc.tighten(max(inside, outside))
            if outcome.status == "ERROR":
                status, message = SolveStatus.ERROR, outcome.message
            elif outcome.status == "INFEASIBLE" or outcome.proven:
                if not restricted.capped or outside <= inc.value + 1e-9 * max(1.0, abs(inc.value)):
                    status = SolveStatus.OPTIMAL
                else:
                    mip_arcs *= 2  # the capped model is settled: widen it while time is left
                    decided = good_enough(inc.bound)
                    continue
            else:
                status = SolveStatus.TIME_LIMIT
            break
        if method in ("mip", "auto") and status is SolveStatus.FEASIBLE:
            status = SolveStatus.TIME_LIMIT
    except Exception as exc:  # a solver failure is reported, not raised
        status, message = SolveStatus.ERROR, f"{type(exc).__name__}: {exc}"
    finally:
        if model is not None:
            model.close()
    path = inc.best() or empty
    value = path_value(prob, path)
    bound = inc.bound
    tol = 1e-6 * max(1.0, abs(value))
    if bound < value - tol:
        message = (message + "; " if message else "") + f"bound {bound} below the value {value}"
        status = SolveStatus.ERROR
    bound = max(bound, value)
    if status is not SolveStatus.ERROR and bound - value <= tol:
        status = SolveStatus.OPTIMAL
    elif status is not SolveStatus.ERROR and bound - value <= gap_tolerance * abs(value):
        status = SolveStatus.FEASIBLE
    return SolveResult(
        status=status,
        path=tuple(path),
        objective=value,
        bound=bound,
        length=path_length(prob.distances, path),
        runtime=time.perf_counter() - start,
        method=method,
        trace=tuple(inc.trace),
        labels=tuple(prob.labels[v] for v in path),
        mf_objective=mf_value(instance, path) if instance is not None else None,
        stats=stats,
        message=message,
    )
