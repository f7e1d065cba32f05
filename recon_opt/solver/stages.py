"""The stages a method's recipe is made of; each ends on its own criterion or the solve's.

No stage reads the time limit to decide what to do: a limit only cuts a run
short, so a run with a longer limit does the same until the shorter one
would have stopped.  (The one place the time left matters is the start of a
large MIP, whose root LP HiGHS cannot interrupt: it starts only if it is
expected to end in time, and otherwise the search uses that time.)
"""

from __future__ import annotations

import contextlib
import math
import time
from collections.abc import Callable
from typing import Any, Protocol

import highspy
import numpy as np
from numpy.typing import NDArray

from recon_opt.solver.construction import construct_from_visits, construct_greedy
from recon_opt.solver.fixing import restrict_for_mip
from recon_opt.solver.highs import InterruptibleHighs
from recon_opt.solver.lp import CutAndPrice
from recon_opt.solver.mip import MipOutcome, MipStatus, solve_mip
from recon_opt.solver.model import ArcModel
from recon_opt.solver.params import Backend, OrderRows
from recon_opt.solver.run import Run
from recon_opt.solver.team_model import TeamModel
from recon_opt.solver.team_moves import construct_team

__all__ = [
    "auto_stalled",
    "lp_phase",
    "mf_bound_phase",
    "mf_mip_phase",
    "mf_search_spent",
    "mip_phase",
    "never",
    "patience_spent",
    "quick_phase",
    "search_phase",
    "team_lp_phase",
    "team_mip_phase",
    "team_quick_phase",
]


class _CompactModel(Protocol):
    """A model built whole on HiGHS (the mf model, the team model)."""

    engine: InterruptibleHighs

    @property
    def highs(self) -> Any: ...

    def set_integrality(self, integral: bool) -> None: ...


def quick_phase(run: Run) -> None:
    """A first incumbent at once: greedy construction and a descent to a local optimum."""
    route = construct_greedy(run.routes)
    run.search.start_from(route, run.search_stopped)
    run.mark("quick")


def _guided_start(run: Run, lp_seconds: float) -> None:
    """At doubling amounts of LP work (seconds, or rounds when the solve counts work) the
    search also starts from the path the LP's visits suggest so far: they improve as the LP
    does, and a few such starts cost little."""
    run.lp_work += 1.0 if run.stop.counts_work else lp_seconds
    lp = run.lp
    if lp is None or lp.best.arc_values is None or run.lp_work < run.next_guided:
        return
    first = run.params.first_guided_rounds if run.stop.counts_work else run.params.first_guided_s
    run.next_guided = max(2 * run.lp_work, first)
    route = construct_from_visits(run.routes, lp.best.visits)
    run.search.offer_start(route, run.search_stopped)


def _search_slice(run: Run, lp_seconds: float, share: float) -> None:
    """The search's turn after an LP round: at times a start from the LP's visits, then
    ``share`` times the round's seconds (paid as a debt, so short rounds add up), or a fixed
    number of perturbations when the solve counts work."""
    if not run.search_stopped():
        _guided_start(run, lp_seconds)
    if run.stop.counts_work:
        target = run.progress.perturbations + run.params.slice_perturbations
        run.search.run(
            lambda: run.search_stopped() or run.progress.perturbations >= target,
            run.search_stopped,
        )
        return
    run.search_debt += share * lp_seconds
    if run.search_debt <= 0:
        return
    before = run.search.clock
    run.search.run(
        lambda: run.search_stopped() or run.search.clock - before >= run.search_debt,
        run.search_stopped,
    )
    run.search_debt -= run.search.clock - before


def lp_phase(run: Run, share: float) -> None:
    """The LP cut-and-price loop to its end, each round followed by a slice of search; then
    the search also starts from the path the LP's visits suggest."""
    p = run.params
    began = time.perf_counter()
    model = run.model = ArcModel(run.problem, p.threads, p.neighbours, p.max_idle_rounds)
    lp = run.lp = CutAndPrice(model, p.max_new_arcs, p.ipm_first_lp_columns)
    run.stats.update(
        candidate_arcs=model.arcs.size, visit_nodes=model.n_visit, merged_sets=model.n_sets
    )

    def on_bound(bound: float) -> bool:
        run.incumbents.tighten(bound)
        return run.stopped()

    while not lp.done and not run.stopped():
        lp.step(run.deadline, run.stopped, on_bound)
        _search_slice(run, time.perf_counter() - began, share)
        began = time.perf_counter()
    best = lp.best
    run.stats.update(
        lp_bound=best.bound,
        lp_rounds=lp.rounds,
        lp_cuts=best.cuts,
        lp_complete=best.complete,
        lp_arcs=model.n_arcs,
        lp_first_ipm=lp.first_by_ipm,
    )
    run.mark("lp")
    if best.arc_values is not None and not run.search_stopped():
        run.search.start_from(construct_from_visits(run.routes, best.visits), run.search_stopped)


def search_phase(run: Run, until: Callable[[Run], bool]) -> None:
    """The search until ``until(run)`` holds or a criterion ends it."""
    run.search.run(lambda: run.search_stopped() or until(run), run.search_stopped)
    run.mark("search")


def never(run: Run) -> bool:
    """A search stage that only the solve's criteria end."""
    return False


def patience_spent(run: Run) -> bool:
    """The ``heuristic``'s end: :attr:`SolveParams.patience` perturbations without a better
    path."""
    return run.progress.since_improvement >= run.params.patience


def mf_search_spent(run: Run) -> bool:
    """The mf objective's search before its MIP: until it stalls when a MIP follows, else
    (the problem too large for the mf model) until its patience is spent."""
    return auto_stalled(run) if run.mf_model is not None else patience_spent(run)


def expected_stalled(run: Run) -> bool:
    """``auto``'s end under the expected objective, which no bound ends:
    :attr:`SolveParams.expected_patience` perturbations without a better path, or
    :func:`auto_stalled`."""
    return run.progress.since_improvement >= run.params.expected_patience or auto_stalled(run)


def _small_problem(run: Run) -> bool:
    return run.model is not None and run.model.arcs.size <= run.params.small_problem_arcs


def auto_stalled(run: Run) -> bool:
    """``auto``'s hand-over to the MIP: :attr:`SolveParams.auto_stall_s` of search without a
    better path (on small problems already after :attr:`SolveParams.small_stall_ratio` times
    as long as the search took to find its best, at least :attr:`SolveParams.min_stall_s`);
    when the solve counts work, patience instead."""
    p, search = run.params, run.search
    if run.stop.counts_work:
        return patience_spent(run)
    limit = p.auto_stall_s
    if _small_problem(run):
        limit = min(limit, max(p.min_stall_s, p.small_stall_ratio * search.found_at))
    return search.stalled_for >= limit


def _flow_rows(run: Run, stop_at: float) -> bool:
    """Whether the MIP orders its paths with flow rows (see :class:`OrderRows`)."""
    p, inc = run.params, run.incumbents
    if p.order_rows is not OrderRows.AUTO:
        return p.order_rows is OrderRows.FLOW
    return (
        not _small_problem(run)
        and inc.bound - inc.value > p.flow_rows_gap * abs(inc.value)
        and stop_at - time.perf_counter() >= p.flow_rows_min_s
    )


def _scip_once(run: Run, model: ArcModel) -> MipOutcome | None:
    """One MIP over the model as restricted on SCIP (which stops inside its root LP, so it
    needs no margin), or None if the solve is stopped already."""
    from recon_opt.solver.scip_mip import solve_scip_mip

    if run.stopped():
        return None
    inc = run.incumbents
    outcome, stats = solve_scip_mip(
        model,
        run.deadline,
        run.stopped,
        inc.offer,
        (inc.best(), inc.value),
        run.stop.gap_tolerance,
        _flow_rows(run, run.deadline),
        run.seed,
        run.params.threads,
    )
    run.stats.update(stats)
    return outcome


def _mip_once(run: Run, model: ArcModel, fixed: int, sub_mips: bool) -> MipOutcome | None:
    """One MIP over the model as restricted, or None if its root LP would not end in time."""
    p = run.params
    if p.backend is Backend.SCIP:
        return _scip_once(run, model)
    small = model.n_arcs <= p.small_problem_arcs
    stop_at = run.deadline - (0.0 if small else _mip_margin(run))
    flow = _flow_rows(run, stop_at)
    factor = p.flow_root_lp_factor if flow else 1.0
    root_lp = 0.0 if small else p.root_lp_s_per_arc * factor * (model.n_arcs - fixed)
    if stop_at - time.perf_counter() <= root_lp:
        return None
    gap = run.stop.gap_tolerance
    inc = run.incumbents
    return solve_mip(model, stop_at, run.stopped, inc.offer, inc.best, gap, small, sub_mips, flow)


def mip_phase(run: Run, sub_mips: bool) -> None:
    """The MIP over the arcs reduced-cost fixing leaves, warm-started by the incumbent; a
    model capped to the arcs of highest LP value widens while it is proven and time is
    left.  ``sub_mips``: HiGHS's sub-MIP heuristics on small models."""
    model, lp, inc = run.model, run.lp, run.incumbents
    if model is None or lp is None:
        return
    cap, mip_arcs = lp.best.complete, run.params.max_mip_arcs
    while not run.stopped():
        restricted = restrict_for_mip(model, lp.best, inc.value, mip_arcs, cap=cap)
        if restricted is None:
            if cap:
                break  # too large, and without reduced costs to cap it by
            cap = True  # next, a MIP over the arcs of highest LP value only
            continue
        run.stats.update(
            arcs_fixed=restricted.fixed,
            arcs_added=restricted.added,
            mip_arcs=model.n_arcs - restricted.fixed,
            mip_arc_cap=restricted.capped,
        )
        outcome = _mip_once(run, model, restricted.fixed, sub_mips)
        if outcome is None:
            break
        run.stats.update(mip_rounds=outcome.rounds, cuts=model.cuts.n_added)
        # the restricted model holds the paths better than the incumbent that use only its
        # arcs; a path using an arc left out is worth at most the outside bound
        inside = inc.value if outcome.status is MipStatus.NO_BETTER else outcome.bound
        inc.tighten(max(inside, inc.value, restricted.outside_bound))
        if outcome.status is MipStatus.ERROR:
            run.error = outcome.message
            break
        settled = outcome.status in (MipStatus.OPTIMAL, MipStatus.NO_BETTER)
        if not (settled and restricted.capped):
            break
        mip_arcs *= 2  # the capped model is settled: widen it while time is left
    run.mark("mip")


def mf_bound_phase(run: Run) -> None:
    """The mf objective: the LP relaxation of the mf model (:mod:`~recon_opt.solver.mf_model`),
    whose value bounds the best exact mf value."""
    from recon_opt.solver.arcs import CandidateArcs
    from recon_opt.solver.mf_model import MfModel

    arcs = CandidateArcs.of(run.problem).size
    run.stats["candidate_arcs"] = arcs
    if arcs > run.params.max_mf_arcs or run.stopped():
        return  # no model, no bound: the search alone (a bound of inf is none)
    began = time.perf_counter()
    model = run.mf_model = MfModel(run.problem, run.params.threads)
    _lp_bound(run, model)
    run.stats.update(mf_pairs=len(model.pairs), mf_lp_s=time.perf_counter() - began)
    run.mark("lp")


def _lp_bound(run: Run, model: _CompactModel) -> None:
    """Solve a compact model's LP relaxation; its value bounds the best plan."""
    from recon_opt.solver.highs import HighsOutcome

    model.set_integrality(False)
    if model.engine.run(run.deadline, run.stopped) is HighsOutcome.OPTIMAL:
        run.incumbents.tighten(float(model.highs.getInfo().objective_function_value))


def mf_mip_phase(run: Run) -> None:
    """The mf objective: the mf model as a MIP, warm-started by the incumbent; every path it
    finds is valued exactly, and its dual bound is a bound on the best exact mf value.  The
    product rows of the incumbent are added first; while a round solves its MIP to optimality
    and time is left, the product rows of the paths it found are added and the MIP solved
    again, until its optimal path brings no new row (each round's model is a relaxation, so
    each dual bound is a bound; once the rows of the optimal path are in, its value there is
    exact, and the round's optimum is the best exact value within the MIP's gap options)."""
    model, inc = run.mf_model, run.incumbents
    if model is None:
        return
    rounds = 0
    found: list[list[int]] = []

    def offer(sol: NDArray[np.float64]) -> None:
        path = model.path_from(sol)
        found.append(path)
        inc.offer(path)

    # a round after the first stops early by the large MIPs' margin: HiGHS overran its own
    # time limit by up to 0.4 s when solving again with new rows (7 × 7 rounds, 10 s)
    margin = _mip_margin(run)
    while _time_for_mip(run, "mf_lp_s") and (not rounds or run.remaining() > margin):
        warm = inc.best()
        if warm is not None:
            model.add_products(warm)
        found.clear()
        stop_at = run.deadline - (margin if rounds else 0.0)
        warm_cols = None if warm is None else model.columns_of(warm)
        _warm_mip(run, model, warm_cols, offer, stop_at=stop_at)
        rounds += 1
        if model.highs.getModelStatus() != highspy.HighsModelStatus.kOptimal or not found:
            break  # stopped by time or the user: no round after it
        new = model.add_products(found[-1])  # the optimal path: no new row, its value exact
        for path in found[:-1]:
            model.add_products(path)
        if not new:
            break
    run.stats.update(mf_mip_rounds=rounds, mf_products=len(model.products))


def _mip_margin(run: Run) -> float:
    """How early a large MIP stops before the deadline: HiGHS polls its interrupt only
    between steps."""
    p = run.params
    return min(p.mip_margin * run.stop.time_limit, p.max_mip_margin_s)


def _time_for_mip(run: Run, lp_seconds: str) -> bool:
    """Whether a compact model's MIP may start: not stopped, and at least twice its LP's
    seconds (the stat ``lp_seconds``) left, since HiGHS's presolve and root LP, which it does
    not interrupt, would overrun."""
    return not run.stopped() and run.remaining() >= 2 * run.stats.get(lp_seconds, 0.0)


def _warm_mip(
    run: Run,
    model: _CompactModel,
    warm: NDArray[np.float64] | None,
    offer: Callable[[NDArray[np.float64]], object],
    options: dict[str, Any] | None = None,
    stop_at: float | None = None,
) -> None:
    """A compact model as a MIP on HiGHS (with ``options``), warm-started at ``warm``, until
    ``stop_at`` (default: the run's deadline); ``offer`` reads and offers each integer point
    HiGHS finds, and its dual bound tightens the run's bound."""
    from recon_opt.solver.highs import HighsOutcome

    h, inc = model.highs, run.incumbents
    model.set_integrality(True)
    h.setOptionValue("mip_rel_gap", max(1e-7, run.stop.gap_tolerance))
    h.setOptionValue("mip_abs_gap", run.problem.step_gap)
    for name, value in (options or {}).items():
        h.setOptionValue(name, value)
    if warm is not None:
        h.setSolution(warm.size, np.arange(warm.size, dtype=np.int32), warm)

    def improving(event: object) -> None:
        # runs inside HiGHS: a point that cannot be read is not offered, nothing is raised
        with contextlib.suppress(Exception):
            offer(np.asarray(event.data_out.mip_solution))  # type: ignore[attr-defined]

    h.cbMipImprovingSolution.subscribe(improving)
    try:
        outcome = model.engine.run(run.deadline if stop_at is None else stop_at, run.stopped)
    finally:
        h.cbMipImprovingSolution.unsubscribe(improving)
    info = h.getInfo()
    if outcome is HighsOutcome.ERROR:
        run.error = h.modelStatusToString(h.getModelStatus())
    # a run that did not start (stopped before it) leaves the info of an earlier solve or of
    # none, whose dual bound (0 after rows were added) is not this model's
    ran = h.getModelStatus() != highspy.HighsModelStatus.kNotset
    if ran and outcome is not HighsOutcome.ERROR and np.isfinite(float(info.mip_dual_bound)):
        run.incumbents.tighten(max(float(info.mip_dual_bound), inc.value))
    if info.primal_solution_status == 2:
        offer(np.asarray(h.getSolution().col_value))
    run.mark("mip")


def team_quick_phase(run: Run) -> None:
    """A team's first plan: the best insertion of any vehicle while one adds value, and a
    descent."""
    assert run.team is not None
    run.search.start_from(construct_team(run.team), run.search_stopped)
    run.mark("quick")


def team_lp_phase(run: Run) -> None:
    """A team's LP bound: on small problems the flow model's
    (:mod:`~recon_opt.solver.team_model`), kept for the MIP; on large ones (more arcs than
    :attr:`SolveParams.small_problem_arcs`) the model without flow, whose LP ends in time."""
    from recon_opt.solver.team_model import TeamModel

    if run.stopped():
        return
    began = time.perf_counter()
    n_arcs = sum(c.keep.size for c in TeamModel.classes_of(run.problem))
    small = n_arcs <= run.params.small_problem_arcs
    model = TeamModel(run.problem, run.params.threads, flow=small)
    if small:
        run.team_model = model
    run.incumbents.tighten(model.everything())  # a bound before any LP: every node visited
    cuts = rounds = 0
    try:
        while not run.stopped():
            _lp_bound(run, model)
            rounds += 1
            if model.highs.getModelStatus() != highspy.HighsModelStatus.kOptimal:
                break
            added = model.separate(np.asarray(model.highs.getSolution().col_value))
            cuts += added
            if added == 0 or rounds >= run.params.team_cut_rounds:
                break
    finally:
        if not small:
            model.close()
    run.stats.update(
        candidate_arcs=n_arcs, team_lp_s=time.perf_counter() - began, lp_rounds=rounds, lp_cuts=cuts
    )
    run.mark("lp")


def team_mip_phase(run: Run) -> None:
    """A team's model as a MIP, warm-started by the incumbent plan."""
    model, inc = run.team_model, run.incumbents
    if model is not None and _time_for_mip(run, "team_lp_s"):
        warm = inc.best_plan()
        warm_cols = None if warm is None else model.columns_of(warm)
        if run.params.backend is Backend.SCIP:
            _team_scip(run, model, warm_cols)
            return
        # the search supplies incumbents: HiGHS's own heuristics off (p2.2.k: 8.5 s, not 14)
        options = {"mip_heuristic_effort": 0.0}
        _warm_mip(run, model, warm_cols, lambda sol: inc.offer_plan(model.plan_from(sol)), options)


def _team_scip(run: Run, model: TeamModel, warm: NDArray[np.float64] | None) -> None:
    """A team's model as a MIP on SCIP, started at the incumbent plan's columns ``warm``; its
    dual bound, if it ran, tightens the run's bound."""
    from recon_opt.solver.scip_team import solve_team_scip

    inc = run.incumbents
    outcome, stats = solve_team_scip(
        model,
        run.deadline,
        run.stopped,
        lambda sol: inc.offer_plan(model.plan_from(sol)),
        (warm, inc.value),
        run.stop.gap_tolerance,
        run.seed,
        run.params.threads,
    )
    run.stats.update(stats)
    if outcome.status is MipStatus.ERROR:
        run.error = outcome.message
    elif outcome.status is MipStatus.NO_BETTER:
        inc.tighten(inc.value)
    elif math.isfinite(outcome.bound):
        inc.tighten(max(outcome.bound, inc.value))
    run.mark("mip")
