"""The three-phase mission (SPEC §6); the baselines it is compared with are in
:mod:`recon_opt.mission.baselines`.

Phase 1 flies the coarse lawnmower, or nothing before the path search
(:meth:`MissionConfig.flown_phase1`).  Phase 2 repeats rounds: hypotheses and
waypoints from what is known; if a candidate corridor is confident enough
(at least ``confidence`` of its cells known flat) go to phase 3, else check
a barrier if it is the quicker decision (the barrier check: by default the
barrier and route of least expected distance per chance of holding, weighed
against the candidate's attempt, :mod:`recon_opt.mission.proofs`; with
``barrier_first`` the barrier is weighed before the candidate's
confidence), else plan with a time bound and fly the plan leg by leg,
observing every cell a leg touches.  A planned waypoint found flat is a plan
failure: it becomes an anchor and the round is planned again.  Phase 3 flies from the vehicle to
the nearer end of the candidate and along it (or in another order, see
:mod:`recon_opt.mission.confirmation`); all flat ends the mission,
a complex cell sends it back to phase 2.  When no waypoint is left to
check, one more column is surveyed.  With ``search="paths"`` the rounds attempt the likeliest
paths instead of planning (:mod:`recon_opt.mission.paths`).  The mission also ends when no passage
is proven or the endurance would run out.  Every mission is audited
against the ground truth.
"""

from __future__ import annotations

import itertools
import math
import threading
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, fields

import numpy as np

from recon_opt.formats.tables import table
from recon_opt.mission.audit import AuditError, audit
from recon_opt.mission.baselines import BASELINES, run_baseline
from recon_opt.mission.confirmation import PHASE3_ORDERS, corridor_index, traverse
from recon_opt.mission.paths import SEARCHES, fly_attempt, path_step
from recon_opt.mission.proofs import BARRIER_ROUTES, BARRIER_WEIGHS, ProofPlan, plan_proof
from recon_opt.mission.summaries import final_knowledge, mission_summary
from recon_opt.mission.vehicle import AUV, EnduranceSpentError, StoppedError, check_leg_stop
from recon_opt.models import (
    DEFAULT_SONAR_RANGE_M,
    AnchorLayers,
    Cell,
    CellState,
    Corridor,
    Knowledge,
    MissionLog,
    OrienteeringProblem,
    Outcome,
    Phase,
    ReconInputError,
    ReconInstance,
    Replan,
    RoundRecord,
    RoundStatus,
    Seabed,
    SolveResult,
    anchor_spacing,
    waypoint_id,
)
from recon_opt.models.checks import check_positive, check_seed
from recon_opt.models.fleet import DEFAULT_ENDURANCE_M
from recon_opt.models.risk_report import RiskReport
from recon_opt.models.sonar import check_sonar_range
from recon_opt.solver.objectives import PlanError, check_path, path_value
from recon_opt.solver.orienteering import DEFAULT_TIME_LIMIT, solve
from recon_opt.solver.stop import Stop, StopFlag
from recon_opt.world.barrier import barrier_is_likelier, minimum_barrier
from recon_opt.world.corridors import (
    candidate_corridor,
    flat_corridor_exists,
    known_corridor,
)
from recon_opt.world.flat_chance import flat_chance
from recon_opt.world.hypotheses import (
    DEFAULT_BETA,
    DEFAULT_LAMBDA,
    HypothesisSet,
    build_instance,
    generate_hypotheses,
)
from recon_opt.world.survey import (
    check_phase1,
    lawnmower_route,
    observe_route,
    phase1_route,
    route_length_m,
)
from recon_opt.world.swath import Swath

__all__ = [
    "BASELINES",
    "PATH_SEARCH_SETTINGS",
    "PLANNERS",
    "AuditError",
    "MissionConfig",
    "Phase1Result",
    "SingleFlight",
    "audit",
    "check_confidence_learning",
    "final_knowledge",
    "flight_log",
    "mission_summary",
    "run_baseline",
    "run_mission",
    "run_phase1",
]

PLANNERS = ("auto", "mip", "heuristic", "greedy")
PATH_SEARCH_SETTINGS = frozenset(
    {"endurance_m", "seed", "search", "sonar_range_m", "leg_stop", "phase1"}
)
"""The :class:`MissionConfig` fields that leave ``search="auto"`` on the path search whatever
their values: every other, away from its default, asks for planned rounds (their own settings,
and the barrier check turned off, the paper's literal loop)."""
REPLAN_RULES = ("always", "better")
"""When a plan abandoned at a flat waypoint gives way to a new one: ``always``, or only when
the new one is ``better`` than the rest of the old one by more than the round's gap."""
DEFAULT_ROUND_GAP = 0.05
"""A round's plan is accepted once proven within this relative gap: plans are abandoned
after a leg or two about as often as not, so a proof to the last percent rarely pays."""
DEFAULT_CONFIDENCE = 0.25
"""Known-flat fraction of a candidate corridor's cells that starts phase 3."""
DEFAULT_ROUND_ITERATIONS = 200
"""Perturbations of the search per round at most: missions count the search's work, not its
seconds, so that one seed fixes a mission on any machine (a round that reaches its time
bound first is the exception, and its record says TIME_LIMIT).  On the quick start's
seabed 100 and 200 fly the same mission as a search bounded by the clock alone."""


@dataclass(frozen=True, slots=True)
class MissionConfig:
    """How a mission is flown.

    Parameters
    ----------
    planner
        ``auto`` (default), ``mip``, ``heuristic`` or ``greedy`` (the waypoint
        with the best reward per metre, one at a time).
    time_limit
        Planning time bound per round in seconds; default 10 (the paper's).
    iterations
        Perturbations of the search per round at most; default
        :data:`DEFAULT_ROUND_ITERATIONS` (None: only the clock bounds the
        search, and missions do not repeat exactly).  Rounds that end
        before their time bound repeat exactly, and so does the mission.
    endurance_m
        Distance the vehicle can travel; default 100 km.
    lam, beta
        λ and β of the rewards; defaults 100 and 1.
    confidence
        Known-flat fraction of a candidate corridor's cells needed to enter
        phase 3; default 0.25 (chosen by the README's shorter-missions study).
    seed
        Seed of the planners' random choices; default 0.
    threads
        HiGHS threads; default 1.
    gap_tolerance
        A round's plan is accepted once proven within this relative gap of
        the optimum; default :data:`DEFAULT_ROUND_GAP` (5 %).
    barrier_check
        Before planning a round, weigh a barrier (unknown cells that, all complex, prove no
        passage) against the candidate corridor as ``barrier_weigh`` says, and if it wins,
        fly to its cells as ``barrier_route`` says until it holds or one is found flat
        (SPEC §6: the loop runs until it concludes that no passage exists); default True.
        False gives the paper's literal loop.
    barrier_first
        With the barrier check, weigh the barrier before the candidate corridor's
        confidence: a likelier barrier is checked even when the candidate is confident
        enough for phase 3; default True (the same study's choice).  False: phase 3 first, the
        barrier weighed only against a candidate short of ``confidence``.  No effect without
        the check.
    objective
        What the rounds' plans maximise: ``"coverage"`` (default: each hypothesis disproved
        counts once), ``"mf"`` (the paper's decaying rewards, Figure 8) or ``"expected"``
        (coverage as the plan will be flown: each waypoint and the leg to it weighted by the
        chance that no waypoint before it is found flat, from
        :func:`~recon_opt.world.flat_chance.flat_chance` on what is known).
    horizon_m
        A receding horizon: each round's plan (by ``auto``, ``mip`` or ``heuristic``) is at
        most this long in metres (a round whose best plan is worth less than its distance
        still flies to the best reward per metre), and the next round is planned where it
        ends; default None (no horizon: the plan runs until a waypoint is found
        flat or it ends).
    replan
        After a plan is abandoned at a waypoint found flat, the next round's plan is flown
        ``"always"`` (default), or only when it is ``"better"``: worth more than the rest of the
        abandoned plan (its waypoints still of interest, in order, valued on the new round's
        problem) by more than ``gap_tolerance`` of its value; else the rest is flown on (replan
        only when what was learnt changes the best plan).
    phase3_order
        The order in which phase 3 flies a candidate corridor, one of
        :data:`~recon_opt.mission.confirmation.PHASE3_ORDERS`: ``"expected"`` (default: the
        end whose attempt is shorter in expectation), ``"nearer-end"`` (the end nearer the
        vehicle) or ``"least-certain"`` (its unknown cells first, least likely flat
        first); see :mod:`recon_opt.mission.confirmation`.
    sonar_range_m
        Metres each side of the track the vehicle's sonar observes (:mod:`recon_opt.world.swath`);
        default :data:`~recon_opt.models.DEFAULT_SONAR_RANGE_M` (50: with 100 m cells a leg
        observes the cells it touches).  A fleet's vehicles each carry their own
        (:class:`~recon_opt.models.fleet.Asset`).
    anchor_spacing_m
        The survey columns' anchors this far apart along runs of flat cells
        (:class:`~recon_opt.models.AnchorLayers`); default None, every flat cell (with 100 m
        cells, 100 m is the same).
    barrier_route
        How a barrier check chooses its barrier and flies it, one of
        :data:`~recon_opt.mission.proofs.BARRIER_ROUTES`: ``"expected"`` (default: the barrier
        of least expected distance to a decision per chance of holding, on the route of least
        expected distance; see :mod:`recon_opt.mission.proofs`) or ``"nearest"`` (the fewest
        cells, nearest first: the loop of 0.2.0 and a fleet's rule).  The check's timing is
        the same in both.
    barrier_weigh
        How the barrier check weighs the barrier against the candidate corridor, one of
        :data:`~recon_opt.mission.proofs.BARRIER_WEIGHS`: ``"expected"`` (default: the barrier
        of :func:`~recon_opt.mission.proofs.plan_proof` when its expected metres per chance of
        proving no passage are at most the candidate's attempt's per chance of confirming it,
        each cell's chance from :func:`~recon_opt.world.flat_chance.flat_chance`; the barrier
        then flies :func:`~recon_opt.mission.proofs.plan_proof`'s route) or ``"odds"`` (the
        fewest cells at least :data:`~recon_opt.world.barrier.BARRIER_ODDS` times likelier to
        hold, with the observed flat fraction for every cell: the loop of 0.2.0 and a fleet's
        rule).
    confidence_learning
        After ``k`` failed phase-3 attempts the confidence needed is
        ``1 − (1 − confidence) · confidence_learning^k``: each failure takes this share of the
        doubt allowed so far.  In (0, 1]; default 0.5 (1: the confidence never changes, the
        loop of 0.2.0 and a fleet's rule).
    search
        How phase 2 looks for a corridor, one of :data:`~recon_opt.mission.paths.SEARCHES`:
        ``"plan"`` (rounds planned on hypotheses by ``planner``, the paper's loop),
        ``"paths"`` (the likeliest paths attempted in turn, :mod:`recon_opt.mission.paths`;
        the planner and its limits, the objective and rewards, the confidence and its learning,
        the horizon, the replanning rule, phase 3's order, the anchor spacing and the barrier
        rules then play no part, the barrier check does) or ``"auto"`` (default: the path
        search where it is the shorter, planned rounds where it is not or where a setting
        asks for them; :meth:`flies_paths`).
    leg_stop
        Where a leg that makes its flight's decision ends, one of
        :data:`~recon_opt.mission.vehicle.LEG_STOPS`: ``"find"`` (default: where the decision
        is seen, a barrier check's flat cell or an attempt's complex one, the flight's later
        legs not flown) or ``"end"`` (every leg to its end, the loop of 0.2.0).
        A fleet, whose legs are timed for its rendezvous, flies every leg to its end.
    phase1
        What phase 1 flies, one of :data:`~recon_opt.world.survey.PHASE1_SETTINGS`:
        ``"lawnmower"`` (the coarse lawnmower of SPEC §2), ``"none"`` (the rounds start at the
        launch cell; the path search only, which needs no survey columns) or ``"auto"``
        (default: the phase 1 phase 2 needs, :meth:`flown_phase1`).  The oracles a mission is
        compared with fly the same phase 1.
    """

    planner: str = "auto"
    time_limit: float = DEFAULT_TIME_LIMIT
    iterations: int | None = DEFAULT_ROUND_ITERATIONS
    endurance_m: float = DEFAULT_ENDURANCE_M
    lam: float = DEFAULT_LAMBDA
    beta: float = DEFAULT_BETA
    confidence: float = DEFAULT_CONFIDENCE
    seed: int = 0
    threads: int = 1
    gap_tolerance: float = DEFAULT_ROUND_GAP
    barrier_check: bool = True
    barrier_first: bool = True
    objective: str = "coverage"
    horizon_m: float | None = None
    replan: str = "always"
    phase3_order: str = "expected"
    sonar_range_m: float = DEFAULT_SONAR_RANGE_M
    anchor_spacing_m: float | None = None
    barrier_route: str = "expected"
    barrier_weigh: str = "expected"
    confidence_learning: float = 0.5
    search: str = "auto"
    leg_stop: str = "find"
    phase1: str = "auto"

    def __post_init__(self) -> None:
        if self.planner not in PLANNERS:
            raise ReconInputError(
                f"planner must be one of {', '.join(PLANNERS)}, got {self.planner!r}"
            )
        if not (math.isfinite(self.time_limit) and self.time_limit > 0):
            raise ReconInputError(f"time limit must be positive seconds, got {self.time_limit!r}")
        if not (math.isfinite(self.endurance_m) and self.endurance_m > 0):
            raise ReconInputError(
                f"endurance must be a positive distance, got {self.endurance_m!r}"
            )
        if not 0.0 <= self.confidence <= 1.0:
            raise ReconInputError(f"confidence must lie in [0, 1], got {self.confidence!r}")
        check_seed(self.seed)
        if self.objective not in ("coverage", "mf", "expected"):
            raise ReconInputError(
                f"objective must be one of 'coverage', 'mf', 'expected', got {self.objective!r}"
            )
        if self.objective == "expected" and self.planner == "mip":
            raise ReconInputError("the expected objective is planned by auto or heuristic, not mip")
        check_positive(self.lam, "lam (λ)")
        if self.horizon_m is not None:
            check_positive(self.horizon_m, "horizon")
        if self.replan not in REPLAN_RULES:
            raise ReconInputError(
                f"replan must be one of {', '.join(REPLAN_RULES)}, got {self.replan!r}"
            )
        if self.phase3_order not in PHASE3_ORDERS:
            raise ReconInputError(
                f"phase3_order must be one of {', '.join(PHASE3_ORDERS)}, got {self.phase3_order!r}"
            )
        check_sonar_range(self.sonar_range_m)
        anchor_spacing(self.anchor_spacing_m, 1.0)
        if self.barrier_route not in BARRIER_ROUTES:
            raise ReconInputError(
                f"barrier_route must be one of {', '.join(BARRIER_ROUTES)}, "
                f"got {self.barrier_route!r}"
            )
        if self.barrier_weigh not in BARRIER_WEIGHS:
            raise ReconInputError(
                f"barrier_weigh must be one of {', '.join(BARRIER_WEIGHS)}, "
                f"got {self.barrier_weigh!r}"
            )
        check_confidence_learning(self.confidence_learning)
        if self.search not in SEARCHES:
            raise ReconInputError(
                f"search must be one of {', '.join(SEARCHES)}, got {self.search!r}"
            )
        if self.search == "paths" and (self.planner, self.objective) != ("auto", "coverage"):
            raise ReconInputError(
                "the path search plans no rounds: planner 'auto' and objective 'coverage', got "
                f"{self.planner!r} and {self.objective!r}"
            )
        check_leg_stop(self.leg_stop)
        check_phase1(self.phase1, setting=True)
        if self.phase1 == "none" and self.search == "plan":
            raise ReconInputError(
                "phase 1 'none' is flown by the path search (planned rounds need the survey "
                "columns): search 'paths' or 'auto', got 'plan'"
            )
        asking = self.planned_round_settings() if self.phase1 == "none" else []
        if self.search == "auto" and asking:
            raise ReconInputError(
                "phase 1 'none' is flown by the path search, and these settings ask for planned "
                f"rounds: {', '.join(asking)}"
            )
        it = self.iterations
        if it is not None and not (isinstance(it, int) and not isinstance(it, bool) and it >= 1):
            raise ReconInputError(f"iterations must be a whole number >= 1, got {it!r}")

    def flies_paths(self, one_look_decides: bool = True) -> bool:
        """Whether phase 2 of one vehicle is the path search: with ``search="paths"``, and with
        ``"auto"`` when one look decides a cell (``one_look_decides``: the two-class world, or
        a general one whose sensor is perfect) and no setting asks for planned rounds
        (:meth:`planned_round_settings`).  The path search is the shorter of the two on every
        block of two-class seabeds studied (docs/studies/legs.md); with a sonar that errs it
        certifies less often than planned rounds do (docs/studies/paths.md)."""
        if self.search != "auto":
            return self.search == "paths"
        return one_look_decides and not self.planned_round_settings()

    def flown_phase1(self, one_look_decides: bool) -> str:
        """What phase 1 flies (one of :data:`~recon_opt.world.survey.PHASE1S`): the setting,
        and with ``phase1="auto"`` the lawnmower before planned rounds, whose hypotheses join
        its columns' flat cells, and nothing before the path search where one look decides a
        cell (``one_look_decides``, as for :meth:`flies_paths`), which needs no columns and
        flies half the distance without them on every block of seabeds studied
        (docs/studies/phase1.md); a sonar that errs starts from the columns' looks."""
        if self.phase1 != "auto":
            return self.phase1
        paths = one_look_decides and self.flies_paths(one_look_decides)
        return "none" if paths else "lawnmower"

    def planned_round_settings(self) -> list[str]:
        """The settings that ask for planned rounds: every field away from its default (its
        value as given) but those of :data:`PATH_SEARCH_SETTINGS`, each as ``name=value``."""
        default = MissionConfig()
        return [
            f"{f.name}={getattr(self, f.name)!r}"
            for f in fields(self)
            if f.name not in PATH_SEARCH_SETTINGS
            and getattr(self, f.name) != getattr(default, f.name)
        ]


@dataclass(frozen=True, slots=True)
class RoundStep:
    """What a round of phase 2 does before any planning: check ``barrier`` (its cells),
    traverse ``corridor`` (phase 3), or, both None, plan the round."""

    barrier: tuple[Cell, ...] | None = None
    corridor: Corridor | None = None
    proof: ProofPlan | None = None
    """The barrier's planned proof, when the step weighed it by expected distance."""


def check_confidence_learning(learn: object) -> None:
    """Refuse a confidence learning outside (0, 1] (:attr:`MissionConfig.confidence_learning`)."""
    if isinstance(learn, bool) or not isinstance(learn, int | float) or not 0 < learn <= 1:
        raise ReconInputError(f"confidence learning must lie in (0, 1], got {learn!r}")


def confidence_needed(cfg: MissionConfig, failed: int) -> float:
    """The known-flat fraction a candidate needs for phase 3 after ``failed`` failed attempts:
    ``1 − (1 − cfg.confidence) · cfg.confidence_learning^failed``."""
    if cfg.confidence_learning == 1.0 or failed <= 0:
        return cfg.confidence
    return 1.0 - (1.0 - cfg.confidence) * cfg.confidence_learning**failed


def round_step(
    cfg: MissionConfig, knowledge: Knowledge, cand: Corridor | None, failed: int = 0
) -> RoundStep:
    """The round's step for a vehicle knowing ``knowledge``, with candidate corridor ``cand``,
    after ``failed`` failed phase-3 attempts.

    The candidate is traversed if it is confident (known flat fraction at least
    :func:`confidence_needed`); with the barrier check, the smallest open barrier is checked
    instead if it is likelier than the candidate, weighed for every candidate with
    ``cfg.barrier_first`` and only for one short of the confidence without.  One rule for
    the single vehicle and the fleet.
    """
    needed = confidence_needed(cfg, failed)
    confident = cand is not None and cand.known_flat_fraction >= needed
    if cfg.barrier_check and (cfg.barrier_first or not confident):
        barrier = minimum_barrier(knowledge)
        if barrier and barrier_is_likelier(knowledge, barrier, cand):
            return RoundStep(barrier=barrier)
    return RoundStep(corridor=cand if confident else None)


def expected_step(
    cfg: MissionConfig,
    knowledge: Knowledge,
    pos: Cell,
    swath: Swath,
    cand: Corridor | None,
    failed: int = 0,
) -> RoundStep:
    """The round's step weighed by expected distance (``cfg.barrier_weigh == "expected"``)
    for a vehicle at ``pos`` knowing ``knowledge`` whose sonar observes ``swath``: the planned
    proof (:func:`~recon_opt.mission.proofs.plan_proof`) is checked when its expected metres
    per chance of holding are at most those of an attempt on ``cand`` per chance of confirming
    it (:func:`~recon_opt.mission.confirmation.corridor_index`), weighed for every candidate
    with ``cfg.barrier_first`` and only for one short of the confidence without; else the
    candidate if confident, else a planning round.  One rule for the single vehicle and the
    fleet."""
    needed = confidence_needed(cfg, failed)
    confident = cand is not None and cand.known_flat_fraction >= needed
    if cfg.barrier_check and (cfg.barrier_first or not confident):
        chance = flat_chance(knowledge)
        proof = plan_proof(knowledge, pos, swath, chance)
        if proof is not None:
            against = (
                math.inf if cand is None else corridor_index(cand, knowledge, pos, chance, swath)
            )
            if proof.cost_per_chance <= against:
                return RoundStep(barrier=proof.barrier, proof=proof)
    return RoundStep(corridor=cand if confident else None)


def check_barrier(
    vehicle: AUV,
    barrier: tuple[Cell, ...],
    elapsed: float,
    route: Sequence[Cell] | None = None,
) -> RoundRecord:
    """Fly to the barrier's cells, nearest first (or in the order of ``route``, skipping cells
    already known), until one is found flat (where it is seen, with the vehicle's ``leg_stop``
    ``"find"``) or all are known; the round's record has status :attr:`RoundStatus.BARRIER`,
    the cells flown to (the last where the vehicle stopped) and ``elapsed`` as planning
    time."""
    left = set(barrier)
    flown: list[Cell] = [vehicle.pos]
    queue = list(route) if route is not None else None

    def holes(known: Knowledge) -> bool:
        flat = known.known_flat
        return any(flat[c] for c in barrier)

    while left:
        if queue is None:
            target = min(left, key=lambda c: (math.dist(c, vehicle.pos), c))
        else:
            queue = [c for c in queue if c in left]
            if not queue:
                break
            target = queue.pop(0)
        vehicle.fly(target, Phase.PLAN, holes)
        flown.append(vehicle.pos)
        known = vehicle.knowledge
        if holes(known):
            break
        left = {c for c in left if known.at(c) is CellState.UNKNOWN}
    note = f"barrier check of {len(barrier)} cells, {len(flown) - 1} flown to"
    return RoundRecord(
        vehicle.round, 0, 0, RoundStatus.BARRIER, math.nan, None, None, elapsed, tuple(flown), note
    )


def column_to_survey(layers: AnchorLayers) -> int | None:
    """The middle column of the widest gap between survey columns, or None if none is left."""
    cols = layers.survey_columns
    widths = [(b - a, a, b) for a, b in itertools.pairwise(cols) if b - a >= 2]
    if not widths:
        return None
    _, a, b = max(widths)
    return (a + b) // 2


def _greedy_target(instance: ReconInstance) -> int:
    """The waypoint with the best reward per metre from the start."""
    rewards = np.array([instance.reward(i) for i in range(1, instance.n_waypoints + 1)])
    dist = np.maximum(instance.distances[0, 1:], 1e-9)
    return int(np.argmax(rewards / dist)) + 1


def _rest_kept(
    problem: OrienteeringProblem,
    instance: ReconInstance,
    rest: Sequence[Cell],
    new_value: float,
    tolerance: float,
) -> tuple[list[int], float] | None:
    """The path of ``rest``'s cells that are still waypoints of ``instance`` (start first) and
    its value on ``problem``, if it is feasible and worth at least the new plan's value less
    ``tolerance`` of it; else None."""
    node_of = {w.cell: i for i, w in enumerate(instance.nodes)}
    path = [0, *(node_of[c] for c in rest if c in node_of and node_of[c] != 0)]
    if len(path) < 2:
        return None
    try:
        check_path(problem, path)
    except PlanError:
        return None
    value = path_value(problem, path)
    return (path, value) if value >= new_value - tolerance * abs(new_value) else None


def solve_round(
    problem: ReconInstance | OrienteeringProblem,
    config: MissionConfig,
    round_no: int,
    stop: threading.Event,
) -> SolveResult:
    """Round ``round_no``'s problem solved as ``config`` says (planner, time limit, iterations,
    gap, threads, objective), seeded by the round, stopping once ``stop`` is set."""
    return solve(
        problem,
        method=config.planner,
        stop=Stop(StopFlag(stop)),
        time_limit=config.time_limit,
        iterations=config.iterations,
        gap_tolerance=config.gap_tolerance,
        seed=config.seed + round_no,
        threads=config.threads,
        objective=config.objective,
    )


def finite_or_none(value: float) -> float | None:
    """``value`` if it is finite, else None (a round's bound or gap that is not known)."""
    return value if math.isfinite(value) else None


def _plan(
    instance: ReconInstance,
    config: MissionConfig,
    round_no: int,
    stop: threading.Event,
    knowledge: Knowledge,
    rest: Sequence[Cell] = (),
) -> tuple[list[int], RoundRecord]:
    """Plan one round on what is known; returns node indices of the path (start first) and the
    round's record.  ``rest`` is what was left of an abandoned plan: under the ``better``
    replanning rule it is flown on unless the new plan is worth more by more than the gap."""
    t = time.perf_counter()
    note = ""
    if config.planner == "greedy":
        path = [0, _greedy_target(instance)]
        status, objective, bound, gap = RoundStatus.FEASIBLE, float("nan"), None, None
    else:
        problem: ReconInstance | OrienteeringProblem = instance
        if config.objective == "expected":
            chance = flat_chance(knowledge)
            at = [chance[w.cell] for w in instance.nodes]
            problem = OrienteeringProblem.from_recon(instance, "expected", at)
        result = solve_round(problem, config, round_no, stop)
        path = list(result.path)
        status, objective = RoundStatus.of(result.status), result.objective
        bound, gap = finite_or_none(result.bound), finite_or_none(result.gap)
        if len(path) < 2:
            # nothing is worth its distance: take the best reward per metre, so the round learns
            path = [0, _greedy_target(instance)]
            note = "empty plan; flew to the best reward per metre"
        elif config.replan == "better" and rest:
            valued = (
                problem
                if isinstance(problem, OrienteeringProblem)
                else OrienteeringProblem.from_recon(instance, config.objective)
            )
            kept = _rest_kept(valued, instance, rest, objective, config.gap_tolerance)
            if kept is not None:
                note = f"flew on the rest of the last plan: {kept[1]:,.1f} against {objective:,.1f}"
                path, objective, gap = kept[0], kept[1], None
    elapsed = time.perf_counter() - t
    cells = tuple(instance.nodes[i].cell for i in path)
    record = RoundRecord(
        round_no,
        instance.n_waypoints,
        len(instance.hypotheses),
        status,
        objective,
        bound,
        gap,
        elapsed,
        cells,
        note,
    )
    return path, record


# ------------------------------------------------------------------------ phase 1
@dataclass(frozen=True, slots=True)
class Phase1Result:
    """What the vehicle knows and has to plan after the lawnmower.

    Parameters
    ----------
    seabed
        The ground truth surveyed.
    route
        The lawnmower's turning points.
    distance_m
        Length of the lawnmower in metres.
    knowledge
        What is known after it.
    layers
        The initial anchor layers.
    hypotheses
        Every hypothesis between the layers.
    instance
        The first phase-2 planning problem, from the vehicle's final cell.
    candidate
        The best candidate corridor in the anchor graph, if any.
    sonar_range_m
        Metres each side of the track the sonar observed.
    """

    seabed: Seabed
    route: tuple[Cell, ...]
    distance_m: float
    knowledge: Knowledge
    layers: AnchorLayers
    hypotheses: HypothesisSet
    instance: ReconInstance
    candidate: Corridor | None
    sonar_range_m: float = DEFAULT_SONAR_RANGE_M

    def summary(self) -> str:
        """A readable account of the survey and the first planning round."""
        sb, inst, hs = self.seabed, self.instance, self.hypotheses
        layers = self.layers.anchors_by_layer(self.knowledge)
        exists = flat_corridor_exists(sb)
        observed = self.knowledge.observed_fraction
        lines = [
            f"seabed      {sb.n}x{sb.n} cells of {sb.cell_m:.0f} m, {sb.flat_fraction:.0%} flat; "
            f"a flat corridor {'exists' if exists else 'does not exist'} in truth",
            f"lawnmower   {self.distance_m / 1000:.2f} km, observed {observed:.1%} "
            f"of the area (sonar {self.sonar_range_m:g} m each side), vehicle now at "
            f"{inst.start.id}",
            "",
            table(["layer", "anchors"], [[name, len(cells)] for name, cells in layers.items()]),
            "",
            table(
                ["hypotheses", "count"],
                [
                    ["open", len(hs.open)],
                    ["confirmed", len(hs.confirmed)],
                    ["discarded", len(hs.discarded)],
                    ["in the instance", len(inst.hypotheses)],
                ],
            ),
            "",
            f"waypoints   {inst.n_waypoints} of interest; total reward {inst.total_reward:,.1f} "
            f"(λ = {inst.lam:g} m per unit weight, β = {inst.beta:g})",
        ]
        if self.candidate is not None:
            c = self.candidate
            lines.append(
                f"candidate   corridor through {len(c.vertices)} anchors, "
                f"{c.length_m / 1000:.2f} km, "
                f"{c.known_flat_fraction:.0%} of its {len(c.cells)} cells known flat"
            )
        else:
            lines.append("candidate   no candidate corridor in the anchor graph")
        return "\n".join(lines)


def run_phase1(
    seabed: Seabed,
    lam: float = DEFAULT_LAMBDA,
    beta: float = DEFAULT_BETA,
    sonar_range_m: float = DEFAULT_SONAR_RANGE_M,
    anchor_spacing_m: float | None = None,
    knowledge: Knowledge | None = None,
) -> Phase1Result:
    """Fly the lawnmower over ``seabed`` with a sonar of ``sonar_range_m`` metres each side and
    formulate the first planning round, its anchors ``anchor_spacing_m`` apart (None: every
    flat cell of the survey columns); ``knowledge`` is what the lawnmower left known where a
    sonar that errs flew it (default: every cell it observes, as it is).

    Examples
    --------
    >>> from recon_opt.world.seabed import random_seabed
    >>> p1 = run_phase1(random_seabed(n=20, seed=0))
    >>> round(p1.distance_m), p1.instance.start.id
    (7600, 'wp_r19_c19')
    """
    n = seabed.n
    route = lawnmower_route(n, seabed.no_fly)
    swath = Swath.of(seabed, sonar_range_m)
    if seabed.no_fly_cells:  # the lawnmower as flown around the zones
        vehicle = AUV(seabed, math.inf, sonar_range_m=sonar_range_m)
        vehicle.fly_route(list(route[1:]), Phase.SURVEY)
        route = (route[0], *(leg.end for leg in vehicle.legs))
    if knowledge is None:
        knowledge = observe_route(Knowledge.unknown(n, seabed.side_m), seabed, route, swath)
        knowledge = knowledge.observe(seabed.no_fly_cells, seabed)
    layers = AnchorLayers.initial(n, anchor_spacing(anchor_spacing_m, seabed.cell_m))
    hypotheses = generate_hypotheses(knowledge, layers, beta)
    instance = build_instance(
        knowledge, layers, route[-1], lam, beta, swath=swath, no_fly=seabed.no_fly_cells
    )
    return Phase1Result(
        seabed=seabed,
        route=route,
        distance_m=route_length_m(route, seabed.cell_m),
        knowledge=knowledge,
        layers=layers,
        hypotheses=hypotheses,
        instance=instance,
        candidate=candidate_corridor(knowledge, layers, hypotheses),
        sonar_range_m=swath.range_m,
    )


# ------------------------------------------------------------------- the mission
def run_mission(
    seabed: Seabed,
    config: MissionConfig | None = None,
    on_round: Callable[[RoundRecord], None] | None = None,
    stop: threading.Event | None = None,
) -> MissionLog:
    """Fly the three-phase mission over ``seabed`` and audit it.

    Parameters
    ----------
    seabed
        The ground truth.
    config
        How to fly; default :class:`MissionConfig()`.
    on_round
        Called after each round is planned (for progress displays).
    stop
        Once set (by a signal handler, another thread), the mission stops
        before its next leg — a round being planned stops within about a
        second — with the outcome :attr:`Outcome.INTERRUPTED`.

    Examples
    --------
    >>> from recon_opt.world.seabed import seabed_from_ascii
    >>> sb = seabed_from_ascii("#####\\n.....\\n#####\\n#####\\n#####")
    >>> log = run_mission(sb, MissionConfig(planner="greedy"))
    >>> log.outcome.value, log.corridor[0], log.corridor[-1]
    ('corridor', (1, 0), (1, 4))
    """
    cfg = config or MissionConfig()
    t0 = time.perf_counter()
    flight = SingleFlight(seabed, cfg, on_round, stop or threading.Event())
    outcome, confirmed = flight.fly()
    log = flight_log(flight, outcome, confirmed, t0)
    audit(log, seabed)
    return log


def flight_log(
    flight: SingleFlight,
    outcome: Outcome,
    confirmed: Corridor | None,
    t0: float,
    risk: RiskReport | None = None,
) -> MissionLog:
    """The log of a flight flown since ``t0`` (a ``time.perf_counter`` reading) that ended in
    ``outcome`` with ``confirmed`` its corridor, ``risk`` its risk account in the general
    world."""
    cfg, v = flight.cfg, flight.vehicle
    known = known_corridor(v.knowledge) if outcome is Outcome.CORRIDOR else None
    return MissionLog(
        method=("paths" if flight.paths else cfg.planner)
        + ("+barrier" if cfg.barrier_check else "")
        + ("" if cfg.objective == "coverage" else f"+{cfg.objective}"),
        n=flight.seabed.n,
        side_m=flight.seabed.side_m,
        legs=tuple(v.legs),
        rounds=tuple(flight.rounds),
        replans=tuple(flight.replans),
        outcome=outcome,
        corridor=confirmed.vertices if confirmed else (),
        corridor_cells=confirmed.cells if confirmed else (),
        corridor_length_m=confirmed.length_m if confirmed else 0.0,
        observed_fraction=v.knowledge.observed_fraction,
        phase3_attempts=flight.attempts,
        flown_phase1=flight.phase1,
        known_corridor=known.vertices if known else (),
        known_corridor_length_m=known.length_m if known else 0.0,
        sonar_range_m=v.swath.range_m,
        wall_time_s=time.perf_counter() - t0,
        risk=risk,
    )


class SingleFlight:
    """One vehicle's mission in the air: the vehicle, its anchor layers, and the rounds so
    far.

    Parameters
    ----------
    seabed, cfg, on_round, stop
        As :func:`run_mission`'s.
    vehicle
        The vehicle to fly; default a new one at the lawnmower's start with the
        configuration's endurance.
    lawnmower
        The turning points of phase 1 from the vehicle (every survey column of
        :meth:`AnchorLayers.initial` flown whole); default the configuration's phase 1 from its
        start (:func:`~recon_opt.world.survey.phase1_route`).
    one_look_decides
        Whether one look decides a cell (the two-class world's vehicle, and a perfect sensor's
        in the general world): with ``search="auto"``, whether the path search may fly
        (:meth:`MissionConfig.flies_paths`).
    """

    def __init__(
        self,
        seabed: Seabed,
        cfg: MissionConfig,
        on_round: Callable[[RoundRecord], None] | None,
        stop: threading.Event,
        vehicle: AUV | None = None,
        lawnmower: Sequence[Cell] | None = None,
        one_look_decides: bool = True,
    ):
        self.seabed, self.cfg, self.on_round, self.stop = seabed, cfg, on_round, stop
        self.paths = cfg.flies_paths(one_look_decides)
        """Whether phase 2 is the path search, else planned rounds."""
        self.phase1 = cfg.flown_phase1(one_look_decides)
        """What phase 1 flies (:meth:`MissionConfig.flown_phase1`)."""
        if self.phase1 == "none" and not (self.paths and one_look_decides):
            raise ReconInputError(
                "phase 1 'none' is flown by the path search where one look decides a cell: a "
                "sonar that errs flies the lawnmower first"
            )
        self.vehicle = vehicle or AUV(
            seabed,
            cfg.endurance_m,
            stop=stop,
            sonar_range_m=cfg.sonar_range_m,
            leg_stop=cfg.leg_stop,
        )
        route = (
            phase1_route(seabed.n, seabed.no_fly, self.phase1)[1:]
            if lawnmower is None
            else lawnmower
        )
        self.lawnmower = tuple(route)
        self.layers = AnchorLayers.initial(
            seabed.n, anchor_spacing(cfg.anchor_spacing_m, seabed.cell_m)
        )
        self.rounds: list[RoundRecord] = []
        self.replans: list[Replan] = []
        self.attempts = 0
        self.rest: tuple[Cell, ...] = ()
        """What is left of the last plan, abandoned at a waypoint found flat."""

    def fly(self) -> tuple[Outcome, Corridor | None]:
        """Phase 1, then rounds until a decision, the endurance or the stop."""
        v = self.vehicle
        try:
            v.fly_route(list(self.lawnmower), Phase.SURVEY)
            while not self.proven():
                if self.paths:
                    if (found := self._path_round()) is not None:
                        return Outcome.CORRIDOR, found
                    continue
                hyps = generate_hypotheses(v.knowledge, self.layers, self.cfg.beta)
                cand = candidate_corridor(v.knowledge, self.layers, hyps)
                v.round += 1
                began = time.perf_counter()
                if self.cfg.barrier_weigh == "expected":
                    step = expected_step(self.cfg, v.knowledge, v.pos, v.swath, cand, self.attempts)
                else:
                    step = round_step(self.cfg, v.knowledge, cand, self.attempts)
                if step.barrier:
                    self._record(self._check(step, began))
                    self.rest = ()
                elif step.corridor is not None:
                    self.attempts, self.rest = self.attempts + 1, ()
                    if traverse(v, step.corridor, self.cfg.phase3_order) and self.certified(
                        step.corridor
                    ):
                        return Outcome.CORRIDOR, step.corridor
                else:
                    self._plan_round(hyps)
            return Outcome.NO_PASSAGE, None
        except EnduranceSpentError:
            return Outcome.ENDURANCE, None
        except StoppedError:
            return Outcome.INTERRUPTED, None

    def proven(self) -> bool:
        """Whether no passage is proven on what the vehicle knows."""
        return self.vehicle.proves_no_passage()

    def certified(self, corridor: Corridor) -> bool:
        """Whether a corridor flown whole is a decision, the vehicle's looks again at it
        included."""
        return self.vehicle.certifies(corridor.cells)

    def _check(self, step: RoundStep, began: float) -> RoundRecord:
        """The step's barrier check: its planned proof's barrier and route when it has one, else
        the barrier and route :func:`~recon_opt.mission.proofs.plan_proof` plans
        (``cfg.barrier_route == "expected"``), else its barrier nearest first."""
        v = self.vehicle
        plan = step.proof
        if plan is None and self.cfg.barrier_route == "expected":
            plan = plan_proof(v.knowledge, v.pos, v.swath)
        if plan is not None:
            return check_barrier(v, plan.barrier, time.perf_counter() - began, plan.route)
        assert step.barrier is not None
        return check_barrier(v, step.barrier, time.perf_counter() - began)

    def _record(self, record: RoundRecord) -> None:
        self.rounds.append(record)
        if self.on_round is not None:
            self.on_round(record)

    def _replanned(self, replan: Replan) -> None:
        self.replans.append(replan)

    def _path_round(self) -> Corridor | None:
        """A round of the path search (:mod:`recon_opt.mission.paths`): fly a corridor known
        flat whole, check a barrier, or fly an attempt; the corridor confirmed, if any."""
        v = self.vehicle
        known = known_corridor(v.knowledge, v.pos)
        if known is not None:
            traverse(v, known, "nearer-end")
            return known if self.certified(known) else None
        v.round += 1
        began = time.perf_counter()
        step = path_step(v.knowledge, v.pos, v.swath, self.cfg.barrier_check)
        if (proof := step.proof) is not None:
            self._record(check_barrier(v, proof.barrier, time.perf_counter() - began, proof.route))
            return None
        attempt = step.attempt
        assert attempt is not None  # no path open is no passage proven
        corridor = attempt.corridor
        mask = v.knowledge.unknown_mask
        unknown = sum(1 for c in corridor.cells if mask[c])
        way = f"{attempt.probes} probed" if attempt.probes else "flown along"
        note = f"path attempt: {unknown} unknown cells, {way}, chance {attempt.chance:.2f}"
        plan = (v.pos, *attempt.route)
        elapsed = time.perf_counter() - began
        self._record(
            RoundRecord(v.round, 0, 0, RoundStatus.PATH, math.nan, None, None, elapsed, plan, note)
        )
        self.attempts += 1
        if fly_attempt(v, attempt) and self.certified(corridor):
            return corridor
        return None

    def _plan_round(self, hyps: HypothesisSet) -> None:
        """Plan a round on its hypotheses ``hyps`` and fly it until a planned waypoint is
        flat; with no waypoint left, survey one more column (flown unless already all known)."""
        v, cfg = self.vehicle, self.cfg
        instance = build_instance(
            v.knowledge,
            self.layers,
            v.pos,
            cfg.lam,
            cfg.beta,
            cfg.horizon_m,
            hyps,
            v.swath,
            self.seabed.no_fly_cells,
        )
        if instance.n_waypoints == 0:
            col = column_to_survey(self.layers)
            if col is None:
                raise AuditError("every column is surveyed, yet neither a corridor nor no passage")
            if v.knowledge.unknown_mask[:, col].any():  # a wide swath may have seen it all
                ends = sorted(
                    [(0, col), (self.seabed.n - 1, col)], key=lambda c: math.dist(c, v.pos)
                )
                v.fly_route(ends, Phase.SURVEY)
            self.layers = self.layers.with_survey_column(col)
            return
        path, record = _plan(instance, cfg, v.round, self.stop, v.knowledge, self.rest)
        self._record(record)
        cells = [instance.nodes[node].cell for node in path[1:]]
        found = v.fly_plan(cells)
        self.rest = ()
        if found is not None:
            # the plan assumed it complex: a new anchor, and plan again
            cell, seen_before = found
            self.rest = tuple(cells[cells.index(cell) + 1 :])
            self.layers = self.layers.with_anchor(cell)
            self._replanned(Replan(v.round, flat_cause(cell, seen_before), cell))


def flat_cause(cell: Cell, seen_before: bool) -> str:
    """Why a plan was abandoned at ``cell``, for its :class:`Replan`."""
    return f"{waypoint_id(cell)} {'seen flat on the way' if seen_before else 'found flat'}"
