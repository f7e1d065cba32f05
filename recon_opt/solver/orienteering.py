"""The orienteering solver's front door: ``solve(problem, method, params, stop)``.

Three methods, each a recipe of stages (:mod:`recon_opt.solver.stages`):

- ``"heuristic"``: a quick path; the LP cut loop with the search between its
  rounds (three times the LP's time, :attr:`~SolveParams.search_share`); the
  search until it meets the bound or goes :attr:`~SolveParams.patience`
  perturbations without a better path.
- ``"auto"`` (default): the same start, with less search during the LP
  (:attr:`~SolveParams.exact_search_share`); the search until it stalls;
  then the MIP warm-started by it; then the search for whatever time the MIP
  leaves.
- ``"mip"``: as ``auto`` (the same short search before the MIP, so that its
  incumbent is never the greedy path alone), with HiGHS's own sub-MIP
  heuristics on small models.

Every path a method finds is checked and valued again by
:mod:`recon_opt.solver.objectives`; every bound is a proven one.  The time limit,
iterations, gap tolerance and a stop flag are stopping criteria
(:mod:`recon_opt.solver.stop`) that every loop asks.  SIGINT during a solve
in the main thread sets its stop flag: the solve returns within about a
second with status ``INTERRUPTED``.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable
from functools import partial
from typing import Any

from recon_opt.models import (
    Incumbent,
    Objective,
    OrienteeringProblem,
    ReconInputError,
    ReconInstance,
    SolveResult,
    SolveStatus,
)
from recon_opt.models.checks import check_seed
from recon_opt.solver.interrupt import sigint_sets
from recon_opt.solver.objectives import PlanError, check_plan, mf_value, plan_length, plan_value
from recon_opt.solver.params import Backend, SolveParams
from recon_opt.solver.run import Run
from recon_opt.solver.stages import (
    auto_stalled,
    expected_stalled,
    lp_phase,
    mf_bound_phase,
    mf_mip_phase,
    mf_search_spent,
    mip_phase,
    never,
    patience_spent,
    quick_phase,
    search_phase,
    team_lp_phase,
    team_mip_phase,
    team_quick_phase,
)
from recon_opt.solver.stop import (
    DEFAULT_TIME_LIMIT,
    GapReached,
    MaxIterations,
    MaxRuntime,
    Stop,
    StopFlag,
)

__all__ = ["DEFAULT_TIME_LIMIT", "METHODS", "SolveParams", "solve"]


def _heuristic(run: Run) -> None:
    quick_phase(run)
    lp_phase(run, share=run.params.search_share)
    search_phase(run, until=patience_spent)


def _exact(run: Run, *, sub_mips: bool) -> None:
    quick_phase(run)
    lp_phase(run, share=run.params.exact_search_share)
    search_phase(run, until=auto_stalled)
    mip_phase(run, sub_mips=sub_mips)
    search_phase(run, until=never)


def _team_heuristic(run: Run) -> None:
    team_quick_phase(run)
    search_phase(run, until=patience_spent)
    team_lp_phase(run)


def _team_exact(run: Run) -> None:
    team_quick_phase(run)
    search_phase(run, until=auto_stalled)
    team_lp_phase(run)
    team_mip_phase(run)
    search_phase(run, until=never)


def _mf_heuristic(run: Run) -> None:
    quick_phase(run)
    mf_bound_phase(run)
    search_phase(run, until=patience_spent)


def _mf_exact(run: Run) -> None:
    quick_phase(run)
    mf_bound_phase(run)
    search_phase(run, until=mf_search_spent)
    mf_mip_phase(run)
    search_phase(run, until=auto_stalled)


METHODS: dict[str, Callable[[Run], None]] = {
    "auto": partial(_exact, sub_mips=False),
    "mip": partial(_exact, sub_mips=True),
    "heuristic": _heuristic,
}
"""Each method's recipe of stages (for the coverage objective): ``mip`` is ``auto`` with
HiGHS's sub-MIP heuristics on."""

MF_METHODS: dict[str, Callable[[Run], None]] = {
    "auto": _mf_exact,
    "mip": _mf_exact,
    "heuristic": _mf_heuristic,
}
"""The recipes for the mf objective: its own model (:mod:`recon_opt.solver.mf_model`) gives
the bound and the MIP; the search values every move by the exact mf value."""


def _expected(run: Run, until: Callable[[Run], bool]) -> None:
    quick_phase(run)
    search_phase(run, until=until)


EXPECTED_METHODS: dict[str, Callable[[Run], None]] = {
    "auto": partial(_expected, until=expected_stalled),
    "heuristic": partial(_expected, until=patience_spent),
}
"""The recipes for the expected objective: the search, valuing every move by the exact
expected value; no model gives it a bound yet (the result's bound is infinite), so there is
no ``mip``."""

TEAM_METHODS: dict[str, Callable[[Run], None]] = {
    "auto": _team_exact,
    "mip": _team_exact,
    "heuristic": _team_heuristic,
}
"""The recipes for a team (two or more vehicles): the search over one route per vehicle
(:mod:`recon_opt.solver.team_moves`) first, since the team's LP
(:mod:`recon_opt.solver.team_model`, every arc at once) takes seconds on 100 points; then the
LP bound and, for ``auto`` and ``mip``, the MIP warm-started by the search."""


def _criteria(
    stop: Stop | None, time_limit: float | None, iterations: int | None, gap: float | None
) -> Stop:
    """The solve's stopping criteria: a stop flag first (SIGINT sets it), then the given."""
    criteria = Stop(StopFlag()) | (stop or Stop())
    if time_limit is not None or not any(isinstance(c, MaxRuntime) for c in criteria.criteria):
        criteria |= MaxRuntime(DEFAULT_TIME_LIMIT if time_limit is None else time_limit)
    if iterations is not None:
        criteria |= MaxIterations(iterations)
    if gap is not None:
        criteria |= GapReached(gap)
    return criteria


def _result(run: Run, method: str, instance: ReconInstance | None) -> SolveResult:
    """The result of a finished run, valued again; a bound below the value is an error."""
    prob, inc = run.problem, run.incumbents
    best = inc.best()
    plan = ([best] if best is not None else None) if run.team is None else inc.best_plan()
    plan = plan or _least_plan(run)
    path = plan[0]
    value, bound = plan_value(prob, plan), inc.bound
    if bound < value - 1e-6 * max(1.0, abs(value)):
        run.error = f"bound {bound} below the value {value}" + (f"; {run.error}" * bool(run.error))
    run.stats["perturbations"] = run.progress.perturbations
    return SolveResult(
        status=run.status(),
        path=tuple(path),
        objective=value,
        bound=max(bound, value),
        length=plan_length(prob, plan),
        runtime=run.progress.elapsed(),
        method=method,
        trace=tuple(inc.trace),
        labels=tuple(prob.labels[v] for v in path),
        mf_objective=mf_value(prob, path)
        if instance is not None or prob.objective is Objective.MF
        else None,
        stats=run.stats,
        message=run.error,
        objective_kind=prob.objective.value,
        paths=tuple(tuple(p) for p in plan),
    )


def solve(
    problem: OrienteeringProblem | ReconInstance,
    method: str = "auto",
    params: SolveParams | None = None,
    stop: Stop | None = None,
    *,
    time_limit: float | None = None,
    iterations: int | None = None,
    gap_tolerance: float | None = None,
    seed: int = 0,
    on_best: Callable[[Incumbent], None] | None = None,
    objective: Objective | str | None = None,
    **settings: Any,
) -> SolveResult:
    """Solve an orienteering problem or a recon round (whose result carries the mf value too).

    ``objective`` (``"coverage"``, ``"mf"`` or ``"expected"``) replaces the problem's; ``method``
    is ``"auto"`` (default), ``"mip"`` (not for expected) or ``"heuristic"``; ``params`` the
    tunables (default :class:`SolveParams()`), and ``settings`` fields of it to change
    (``threads=2``, ``order_rows="flow"``, …).  The solve stops on ``stop``'s criteria
    (:mod:`recon_opt.solver.stop`) and on these: ``time_limit`` seconds of wall clock (default
    10 unless ``stop`` has a :class:`MaxRuntime`), ``iterations`` perturbations of the search
    (with a seed, a solve that ends before its time limit then repeats exactly), and a proof
    within ``gap_tolerance``.  ``seed`` seeds the search (default 0); ``on_best`` is called
    with each new incumbent.

    Examples
    --------
    >>> p = OrienteeringProblem.from_node_prizes(
    ...     [[0, 2, 2], [2, 0, 3], [2, 3, 0]], [0, 4, 5], budget=4)
    >>> r = solve(p, method="mip", time_limit=5)
    >>> r.status.value, r.path, r.objective
    ('OPTIMAL', (0, 2), 5.0)
    """
    if method not in METHODS:
        raise ReconInputError(f"method must be one of {', '.join(METHODS)}, got {method!r}")
    if params is not None and not isinstance(params, SolveParams):
        raise ReconInputError(
            f"params must be a SolveParams, got {params!r} (a time limit is time_limit=...)"
        )
    unknown = sorted(set(settings) - {f.name for f in dataclasses.fields(SolveParams)})
    if unknown:
        raise ReconInputError(f"unknown solver setting {unknown[0]!r}")
    params = dataclasses.replace(params or SolveParams(), **settings)
    check_seed(seed)
    instance = problem if isinstance(problem, ReconInstance) else None
    prob = _problem_of(problem, objective)
    recipe = _recipe(prob, method, params.backend)
    _load_kernels(prob)
    criteria = _criteria(stop, time_limit, iterations, gap_tolerance)
    flag = next(c for c in criteria.criteria if isinstance(c, StopFlag))
    with sigint_sets(flag.event):
        run = Run.start(prob, params, criteria, seed, on_best)
        _follow(run, recipe)
    if run.infeasible:
        return SolveResult(
            SolveStatus.INFEASIBLE, (), -math.inf, -math.inf, 0.0, 0.0, method, message=run.error
        )
    return _result(run, method, instance)


def _load_kernels(problem: OrienteeringProblem) -> None:
    """Load the compiled arithmetic before the clock starts: the minimum cuts of the
    connectivity separation (every method's LP), and an order-dependent objective's
    kernels.  The first compiled kernel of a process takes numba most of a second to load
    (once), a cost of starting the process, not of the solve: inside it, a 1 s solve on the
    mf metric would spend all its second there and return the empty plan, and a fresh
    process's 1 s solve of a 24 × 24 recon round lost an LP round of its second to it."""
    from recon_opt.solver.mincut import load_kernel

    load_kernel()
    if problem.objective is Objective.MF:
        from recon_opt.solver.mf_kernel import load_kernels
    elif problem.objective is Objective.EXPECTED:
        from recon_opt.solver.expected_kernel import load_kernels
    else:
        return
    load_kernels()


def _recipe(problem: OrienteeringProblem, method: str, backend: Backend) -> Callable[[Run], None]:
    """The stages ``method`` runs on ``problem``; a backend whose MIP the recipe does not run
    is refused (the mf objective's MIP is on HiGHS only)."""
    if backend is Backend.SCIP and problem.objective is Objective.MF and method != "heuristic":
        raise ReconInputError(
            f"the mf objective's MIP runs on HiGHS only: use backend highs, or method "
            f"heuristic (no MIP), not {method} with backend scip"
        )
    recipes = METHODS
    if problem.n_vehicles > 1:
        recipes = TEAM_METHODS
    elif problem.objective is not Objective.COVERAGE:
        recipes = MF_METHODS if problem.objective is Objective.MF else EXPECTED_METHODS
    if method not in recipes:
        raise ReconInputError(
            f"the {problem.objective.value} objective has no {method} method: use "
            + " or ".join(recipes)
        )
    return recipes[method]


def _problem_of(
    problem: OrienteeringProblem | ReconInstance, objective: Objective | str | None
) -> OrienteeringProblem:
    """The problem to solve: a recon round as a problem, under ``objective`` if given."""
    if isinstance(problem, ReconInstance):
        return OrienteeringProblem.from_recon(problem, objective or Objective.COVERAGE)
    if objective is None:
        return problem
    return dataclasses.replace(problem, objective=objective)  # type: ignore[arg-type]


def _least_plan(run: Run) -> list[list[int]]:
    """Every vehicle on its least path."""
    vehicles = [run.routes] if run.team is None else run.team.vehicles
    return [routes.empty_path() for routes in vehicles]


def _follow(run: Run, recipe: Callable[[Run], None]) -> None:
    """Run a method's recipe from the least path; a failure is reported, not raised."""
    least = _least_plan(run)
    try:
        check_plan(run.problem, least)
    except PlanError as exc:
        run.infeasible, run.error = True, str(exc)
        return
    if run.team is None:
        run.incumbents.offer(least[0])
    else:
        run.incumbents.offer_plan(least)
    try:
        recipe(run)
    except Exception as exc:
        run.error = f"{type(exc).__name__}: {exc}"
    finally:
        run.finish()
        run.close()
