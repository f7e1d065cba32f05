"""One solve in progress: its problem, settings and criteria, the best checked path and bound.

Every path any stage finds is offered to :class:`Incumbents`, which checks it
and values it again with :mod:`recon_opt.solver.objectives` (code the solver does
not share) before it can become the incumbent; every bound passes through
:meth:`Incumbents.tighten`, which keeps the least.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from recon_opt.models import Incumbent, OrienteeringProblem, SolveStatus
from recon_opt.solver.lp import CutAndPrice
from recon_opt.solver.mf_model import MfModel
from recon_opt.solver.model import ArcModel
from recon_opt.solver.objectives import PlanError, check_path, check_plan, path_value, plan_value
from recon_opt.solver.params import SolveParams
from recon_opt.solver.route import Routes
from recon_opt.solver.search import IteratedLocalSearch, RouteNeighbourhood
from recon_opt.solver.stop import Criterion, Progress, Stop
from recon_opt.solver.team_model import TeamModel
from recon_opt.solver.team_moves import TeamNeighbourhood, TeamRoutes

__all__ = ["Incumbents", "Run"]


class Incumbents:
    """The best checked path (or a team's plan) so far, the best proven bound, and the trace
    of improvements.

    Parameters
    ----------
    problem
        The problem the paths are checked against.
    progress
        The solve's progress, whose ``value`` and ``bound`` this keeps.
    on_best
        Called with each new incumbent.
    """

    def __init__(
        self,
        problem: OrienteeringProblem,
        progress: Progress,
        on_best: Callable[[Incumbent], None] | None = None,
    ):
        self.problem, self.progress, self.on_best = problem, progress, on_best
        self.path: list[int] | None = None
        self.plan: list[list[int]] | None = None
        self.trace: list[Incumbent] = []

    @property
    def value(self) -> float:
        """The incumbent's value (``-inf`` without one)."""
        return self.progress.value

    @property
    def bound(self) -> float:
        """The best proven upper bound (``inf`` without one)."""
        return self.progress.bound

    def offer(self, path: list[int]) -> bool:
        """Take ``path`` as the incumbent if it is feasible and better; returns whether it was."""
        try:
            check_path(self.problem, path)
        except PlanError:
            return False
        return self._take(path_value(self.problem, path), path=list(path))

    def _take(
        self, value: float, path: list[int] | None = None, plan: list[list[int]] | None = None
    ) -> bool:
        if value <= self.value + 1e-9 * max(1.0, abs(self.value)):
            return False
        self.path, self.plan, self.progress.value = path, plan, value
        point = Incumbent(self.progress.elapsed(), value, self.bound)
        self.trace.append(point)
        if self.on_best is not None:
            self.on_best(point)
        return True

    def best(self) -> list[int] | None:
        """The incumbent path, if any."""
        return self.path

    def offer_plan(self, plan: list[list[int]]) -> bool:
        """Take a team's ``plan`` (one path per vehicle) as the incumbent if it is feasible
        and better; returns whether it was."""
        try:
            check_plan(self.problem, plan)
        except PlanError:
            return False
        return self._take(plan_value(self.problem, plan), plan=[list(p) for p in plan])

    def best_plan(self) -> list[list[int]] | None:
        """The incumbent plan of a team, if any."""
        return self.plan

    def tighten(self, bound: float) -> None:
        """Take a new upper bound, rounded down to a value a path can have."""
        self.progress.bound = min(self.bound, self.problem.round_down(bound))


@dataclass
class Run:
    """The state one solve's stages share (see :mod:`recon_opt.solver.stages`).

    Built by :meth:`start`; ``model`` and ``lp`` exist once the LP stage began.
    """

    problem: OrienteeringProblem
    params: SolveParams
    stop: Stop
    progress: Progress
    incumbents: Incumbents
    routes: Routes
    search: IteratedLocalSearch[Any]
    team: TeamRoutes | None = None
    """A team's routes (one vehicle: None)."""
    team_model: TeamModel | None = None
    model: ArcModel | None = None
    lp: CutAndPrice | None = None
    mf_model: MfModel | None = None
    search_debt: float = 0.0
    """Seconds of search owed to the interleaving of the LP stage."""
    lp_work: float = 0.0
    """The LP stage's work so far: seconds, or rounds when the solve counts work."""
    next_guided: float = 0.0
    """The LP work at which the search next starts from the LP's visits."""
    error: str = ""
    infeasible: bool = False
    """Whether the least path breaks the budget: then no path is feasible."""
    ended_by: Criterion | None = None
    """The criterion that held when the stages ended (None: they ended on their own)."""
    stats: dict[str, Any] = field(default_factory=dict)
    seed: int = 0
    """The solve's seed (the search's generator; SCIP's random seed shift)."""

    @classmethod
    def start(
        cls,
        problem: OrienteeringProblem,
        params: SolveParams,
        stop: Stop,
        seed: int,
        on_best: Callable[[Incumbent], None] | None = None,
    ) -> Run:
        """A run at its start (the clock starts now)."""
        progress = Progress()
        incumbents = Incumbents(problem, progress, on_best)
        rng = np.random.default_rng(seed)
        slack, restart = params.record_slack, params.restart_after
        space: TeamNeighbourhood | RouteNeighbourhood
        offer: Callable[[Any], object]
        team = None
        if problem.n_vehicles > 1:
            team = TeamRoutes(problem, params.dense_incidence)
            routes = team.vehicles[0]
            space, offer = TeamNeighbourhood(team), incumbents.offer_plan
        else:
            routes = Routes(problem, params.dense_incidence)
            space, offer = RouteNeighbourhood(routes), incumbents.offer
        search: IteratedLocalSearch[Any] = IteratedLocalSearch(
            space, rng, progress, offer, slack, restart, space, params.population
        )
        stats: dict[str, Any] = {"nodes": problem.n_nodes, "sets": problem.n_sets}
        stats["phase_end_s"], stats["stages"] = {}, []
        parts = (problem, params, stop, progress, incumbents, routes, search, team)
        return cls(*parts, stats=stats, seed=seed)

    @property
    def deadline(self) -> float:
        """Wall-clock time (``time.perf_counter``) the solve must end by."""
        return self.progress.started + self.stop.time_limit

    def stopped(self) -> bool:
        """Whether the solve should stop (every loop but the search asks this)."""
        return self.stop(self.progress)

    def search_stopped(self) -> bool:
        """Whether the search should stop (the solve's criteria and the search's own)."""
        return self.stop(self.progress, search=True)

    def mark(self, stage: str) -> None:
        """Record the end of a stage (seconds since the start) in the stats: its last end in
        ``phase_end_s``, and every stage in order, ``[stage, end]``, in ``stages`` (a stage
        begins where the one before it ended)."""
        end = self.progress.elapsed()
        self.stats["phase_end_s"][stage] = end
        self.stats["stages"].append([stage, end])

    def remaining(self) -> float:
        """Seconds left until the deadline."""
        return self.deadline - time.perf_counter()

    def finish(self) -> None:
        """Note which criterion, if any, ended the stages."""
        self.ended_by = self.stop.first_holding(self.progress)

    def status(self) -> SolveStatus:
        """The status the run has earned: a proof, the criterion that stopped it, or
        FEASIBLE when its stages ended on their own."""
        if self.error:
            return SolveStatus.ERROR
        value, bound = self.incumbents.value, self.incumbents.bound
        if math.isfinite(bound) and bound - value <= 1e-6 * max(1.0, abs(value)):
            return SolveStatus.OPTIMAL
        return self.ended_by.status if self.ended_by is not None else SolveStatus.FEASIBLE

    def close(self) -> None:
        """Release HiGHS (SCIP's copies are released by the stage that made them)."""
        if self.model is not None:
            self.model.close()
        if self.mf_model is not None:
            self.mf_model.close()
        if self.team_model is not None:
            self.team_model.close()
