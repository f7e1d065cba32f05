"""The three-phase mission (SPEC §6) and the baselines it is compared with (SPEC §7).

Phase 1 flies the coarse lawnmower.  Phase 2 repeats rounds: hypotheses and
waypoints from what is known; if a candidate corridor is confident enough
(at least ``confidence`` of its cells known flat) go to phase 3, else plan
with a time bound and fly the plan leg by leg, observing every cell a leg
touches.  A planned waypoint found flat is a plan failure: it becomes an
anchor and the round is planned again.  Phase 3 flies from the vehicle to
the nearer end of the candidate and along it; all flat ends the mission,
a complex cell sends it back to phase 2.  When no waypoint is left to
check, one more column is surveyed.  The mission also ends when no passage
is proven or the endurance would run out.  Every mission is audited
against the ground truth.
"""

from __future__ import annotations

import itertools
import math
import statistics
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from recon_opt.barrier import barrier_is_likelier, minimum_barrier
from recon_opt.corridors import (
    candidate_corridor,
    flat_corridor_exists,
    no_passage_proven,
    shortest_corridor,
)
from recon_opt.hypotheses import (
    DEFAULT_BETA,
    DEFAULT_LAMBDA,
    HypothesisSet,
    build_instance,
    generate_hypotheses,
)
from recon_opt.models import (
    AnchorLayers,
    Cell,
    CellState,
    Corridor,
    Knowledge,
    Leg,
    MissionLog,
    Outcome,
    Phase,
    ReconInputError,
    ReconInstance,
    Replan,
    RoundRecord,
    RoundStatus,
    Seabed,
)
from recon_opt.orienteering import DEFAULT_TIME_LIMIT, solve
from recon_opt.seabed import supercover
from recon_opt.solver.stop import Stop, StopFlag
from recon_opt.survey import cells_along, lawnmower_route, observe_route, route_length_m
from recon_opt.tables import table

__all__ = [
    "BASELINES",
    "PLANNERS",
    "AuditError",
    "MissionConfig",
    "Phase1Result",
    "audit",
    "final_knowledge",
    "mission_summary",
    "run_baseline",
    "run_mission",
    "run_phase1",
]

PLANNERS = ("auto", "mip", "heuristic", "greedy")
BASELINES = ("full", "seebyte", "oracle")
DEFAULT_ROUND_GAP = 0.05
"""A round's plan is accepted once proven within this relative gap: plans are abandoned
after a leg or two about as often as not, so a proof to the last percent rarely pays."""
DEFAULT_CONFIDENCE = 0.75
"""Known-flat fraction of a candidate corridor's cells that starts phase 3."""
DEFAULT_ENDURANCE_M = 100_000.0
"""Distance a vehicle can travel, in metres."""


class AuditError(RuntimeError):
    """A mission's outcome disagrees with the ground truth: a bug, never a result."""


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
        Perturbations of the search per round at most (None: no bound, the
        default); with it, rounds that end before their time bound repeat
        exactly, and so does the mission.
    endurance_m
        Distance the vehicle can travel; default 100 km.
    lam, beta
        λ and β of the rewards; defaults 100 and 1.
    confidence
        Known-flat fraction of a candidate corridor's cells needed to enter
        phase 3; default 0.75.
    seed
        Seed of the planners' random choices; default 0.
    threads
        HiGHS threads; default 1.
    gap_tolerance
        A round's plan is accepted once proven within this relative gap of
        the optimum; default :data:`DEFAULT_ROUND_GAP` (5 %).
    barrier_check
        Before planning a round, weigh the smallest open barrier (the fewest
        unknown cells that, all complex, prove no passage) against the
        candidate corridor, and if the barrier is at least
        :data:`~recon_opt.barrier.BARRIER_ODDS` times likelier to hold, fly to
        its cells (nearest first) until it holds or one is found flat — an
        extension of SPEC §6 for seabeds without a corridor; default False
        (the mission of SPEC §6).
    """

    planner: str = "auto"
    time_limit: float = DEFAULT_TIME_LIMIT
    iterations: int | None = None
    endurance_m: float = DEFAULT_ENDURANCE_M
    lam: float = DEFAULT_LAMBDA
    beta: float = DEFAULT_BETA
    confidence: float = DEFAULT_CONFIDENCE
    seed: int = 0
    threads: int = 1
    gap_tolerance: float = DEFAULT_ROUND_GAP
    barrier_check: bool = False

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
        it = self.iterations
        if it is not None and not (isinstance(it, int) and not isinstance(it, bool) and it >= 1):
            raise ReconInputError(f"iterations must be a whole number >= 1, got {it!r}")


# --------------------------------------------------------------------- the vehicle
class _OutOfEnduranceError(Exception):
    pass


class _InterruptedError(Exception):
    pass


class _Vehicle:
    """The simulated AUV: where it is, what it knows, where it has been."""

    def __init__(
        self,
        seabed: Seabed,
        endurance_m: float,
        start: Cell = (0, 0),
        stop: threading.Event | None = None,
    ):
        self.seabed = seabed
        self.stop = stop or threading.Event()
        self.knowledge = Knowledge.unknown(seabed.n, seabed.side_m)
        self.knowledge = self.knowledge.observe([start], seabed)
        self.pos = start
        self.endurance_m = endurance_m
        self.legs: list[Leg] = []
        self.distance = 0.0
        self.round = 0

    def fly(self, target: Cell, phase: Phase) -> None:
        """Fly straight to ``target``, observing every cell the leg touches."""
        if self.stop.is_set():
            raise _InterruptedError
        if target == self.pos:
            return
        length = route_length_m([self.pos, target], self.seabed.cell_m)
        if self.distance + length > self.endurance_m + 1e-9:
            raise _OutOfEnduranceError
        cells = cells_along([self.pos, target])
        unknown = self.knowledge.unknown_mask
        new = tuple(c for c in cells if unknown[c])
        self.knowledge = self.knowledge.observe(new, self.seabed)
        self.legs.append(Leg(self.pos, target, length, phase, self.round, new))
        self.distance += length
        self.pos = target

    def fly_route(self, route: list[Cell], phase: Phase) -> None:
        for cell in route:
            self.fly(cell, phase)


def _traverse(vehicle: _Vehicle, corridor: Corridor) -> bool:
    """Phase 3: fly to the nearer end of ``corridor`` and along it; False at a complex cell."""
    verts = list(corridor.vertices)
    pos = vehicle.pos
    if math.dist(pos, verts[-1]) < math.dist(pos, verts[0]):
        verts.reverse()
    cells = set(corridor.cells)
    for v in verts:
        vehicle.fly(v, Phase.CONFIRM)
        complex_cells = vehicle.knowledge.known_complex
        if any(complex_cells[c] for c in cells):
            return False
    return True


def _check_barrier(vehicle: _Vehicle, barrier: tuple[Cell, ...], elapsed: float) -> RoundRecord:
    """Fly to the barrier's cells, nearest first, until one is found flat or all are known;
    the round's record has status :attr:`RoundStatus.BARRIER` and ``elapsed`` as planning time."""
    left = set(barrier)
    flown: list[Cell] = [vehicle.pos]
    while left:
        target = min(left, key=lambda c: (math.dist(c, vehicle.pos), c))
        vehicle.fly(target, Phase.PLAN)
        flown.append(target)
        known = vehicle.knowledge
        if any(known.at(c) is CellState.FLAT for c in barrier):
            break
        left = {c for c in left if known.at(c) is CellState.UNKNOWN}
    note = f"barrier check of {len(barrier)} cells, {len(flown) - 1} flown to"
    return RoundRecord(
        vehicle.round, 0, 0, RoundStatus.BARRIER, math.nan, None, None, elapsed, tuple(flown), note
    )


def _column_to_survey(layers: AnchorLayers) -> int | None:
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


def _plan(
    instance: ReconInstance, config: MissionConfig, round_no: int, stop: threading.Event
) -> tuple[list[int], RoundRecord]:
    """Plan one round; returns node indices of the path (start first) and the round's record."""
    t = time.perf_counter()
    note = ""
    if config.planner == "greedy":
        path = [0, _greedy_target(instance)]
        status, objective, bound, gap = RoundStatus.FEASIBLE, float("nan"), None, None
    else:
        result = solve(
            instance,
            method=config.planner,
            stop=Stop(StopFlag(stop)),
            time_limit=config.time_limit,
            iterations=config.iterations,
            gap_tolerance=config.gap_tolerance,
            seed=config.seed + round_no,
            threads=config.threads,
        )
        path = list(result.path)
        status, objective = RoundStatus.of(result.status), result.objective
        bound = result.bound if math.isfinite(result.bound) else None
        gap = result.gap if math.isfinite(result.gap) else None
        if len(path) < 2:
            # nothing is worth its distance: take the best reward per metre, so the round learns
            path = [0, _greedy_target(instance)]
            note = "empty plan; flew to the best reward per metre"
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
    """

    seabed: Seabed
    route: tuple[Cell, ...]
    distance_m: float
    knowledge: Knowledge
    layers: AnchorLayers
    hypotheses: HypothesisSet
    instance: ReconInstance
    candidate: Corridor | None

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
            f"of the area, vehicle now at {inst.start.id}",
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
    seabed: Seabed, lam: float = DEFAULT_LAMBDA, beta: float = DEFAULT_BETA
) -> Phase1Result:
    """Fly the lawnmower over ``seabed`` and formulate the first planning round.

    Examples
    --------
    >>> from recon_opt.seabed import random_seabed
    >>> p1 = run_phase1(random_seabed(n=20, seed=0))
    >>> round(p1.distance_m), p1.instance.start.id
    (7600, 'wp_r19_c19')
    """
    n = seabed.n
    route = lawnmower_route(n)
    knowledge = observe_route(Knowledge.unknown(n, seabed.side_m), seabed, route)
    layers = AnchorLayers.initial(n)
    hypotheses = generate_hypotheses(knowledge, layers, beta)
    instance = build_instance(knowledge, layers, route[-1], lam, beta)
    return Phase1Result(
        seabed=seabed,
        route=route,
        distance_m=route_length_m(route, seabed.cell_m),
        knowledge=knowledge,
        layers=layers,
        hypotheses=hypotheses,
        instance=instance,
        candidate=candidate_corridor(knowledge, layers, hypotheses),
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
    >>> from recon_opt.seabed import seabed_from_ascii
    >>> sb = seabed_from_ascii("#####\\n.....\\n#####\\n#####\\n#####")
    >>> log = run_mission(sb, MissionConfig(planner="greedy"))
    >>> log.outcome.value, log.corridor[0], log.corridor[-1]
    ('corridor', (1, 0), (1, 4))
    """
    cfg = config or MissionConfig()
    t0 = time.perf_counter()
    flight = _Flight(seabed, cfg, on_round, stop or threading.Event())
    outcome, confirmed = flight.fly()
    v = flight.vehicle
    log = MissionLog(
        method=cfg.planner + ("+barrier" if cfg.barrier_check else ""),
        n=seabed.n,
        side_m=seabed.side_m,
        legs=tuple(v.legs),
        rounds=tuple(flight.rounds),
        replans=tuple(flight.replans),
        outcome=outcome,
        corridor=confirmed.vertices if confirmed else (),
        corridor_cells=confirmed.cells if confirmed else (),
        corridor_length_m=confirmed.length_m if confirmed else 0.0,
        observed_fraction=v.knowledge.observed_fraction,
        phase3_attempts=flight.attempts,
        wall_time_s=time.perf_counter() - t0,
    )
    audit(log, seabed)
    return log


class _Flight:
    """One mission in the air: the vehicle, its anchor layers, and the rounds so far."""

    def __init__(
        self,
        seabed: Seabed,
        cfg: MissionConfig,
        on_round: Callable[[RoundRecord], None] | None,
        stop: threading.Event,
    ):
        self.seabed, self.cfg, self.on_round, self.stop = seabed, cfg, on_round, stop
        self.vehicle = _Vehicle(seabed, cfg.endurance_m, stop=stop)
        self.layers = AnchorLayers.initial(seabed.n)
        self.rounds: list[RoundRecord] = []
        self.replans: list[Replan] = []
        self.attempts = 0

    def fly(self) -> tuple[Outcome, Corridor | None]:
        """Phase 1, then rounds until a decision, the endurance or the stop."""
        v = self.vehicle
        try:
            v.fly_route(list(lawnmower_route(self.seabed.n))[1:], Phase.SURVEY)
            while not no_passage_proven(v.knowledge):
                hyps = generate_hypotheses(v.knowledge, self.layers, self.cfg.beta)
                cand = candidate_corridor(v.knowledge, self.layers, hyps)
                v.round += 1
                if cand is not None and cand.known_flat_fraction >= self.cfg.confidence:
                    self.attempts += 1
                    if _traverse(v, cand):
                        return Outcome.CORRIDOR, cand
                elif not self._barrier_round(cand):
                    self._plan_round()
            return Outcome.NO_PASSAGE, None
        except _OutOfEnduranceError:
            return Outcome.ENDURANCE, None
        except _InterruptedError:
            return Outcome.INTERRUPTED, None

    def _record(self, record: RoundRecord) -> None:
        self.rounds.append(record)
        if self.on_round is not None:
            self.on_round(record)

    def _barrier_round(self, cand: Corridor | None) -> bool:
        """With the barrier check, check the smallest barrier if it is likelier than ``cand``;
        returns whether it did."""
        if not self.cfg.barrier_check:
            return False
        began = time.perf_counter()
        barrier = minimum_barrier(self.vehicle.knowledge)
        if not (barrier and barrier_is_likelier(self.vehicle.knowledge, barrier, cand)):
            return False
        self._record(_check_barrier(self.vehicle, barrier, time.perf_counter() - began))
        return True

    def _plan_round(self) -> None:
        """Plan a round and fly it until a planned waypoint is flat; with no waypoint left,
        survey one more column."""
        v, cfg = self.vehicle, self.cfg
        instance = build_instance(v.knowledge, self.layers, v.pos, cfg.lam, cfg.beta)
        if instance.n_waypoints == 0:
            col = _column_to_survey(self.layers)
            if col is None:
                raise AuditError("every column is surveyed, yet neither a corridor nor no passage")
            ends = sorted([(0, col), (self.seabed.n - 1, col)], key=lambda c: math.dist(c, v.pos))
            v.fly_route(ends, Phase.SURVEY)
            self.layers = self.layers.with_survey_column(col)
            return
        path, record = _plan(instance, cfg, v.round, self.stop)
        self._record(record)
        for node in path[1:]:
            cell = instance.nodes[node].cell
            seen_before = v.knowledge.at(cell) is not CellState.UNKNOWN
            if not seen_before:
                v.fly(cell, Phase.PLAN)
            if v.knowledge.at(cell) is CellState.FLAT:
                # the plan assumed it complex: a new anchor, and plan again
                self.layers = self.layers.with_anchor(cell)
                how = "seen flat on the way" if seen_before else "found flat"
                self.replans.append(Replan(v.round, f"{instance.nodes[node].id} {how}", cell))
                return
            # complex (found, or seen on the way): its hypotheses are disproved


# ---------------------------------------------------------------------- baselines
def boustrophedon_route(n: int) -> list[Cell]:
    """Every row in turn, alternating direction: full coverage with a 100 m swath."""
    route: list[Cell] = []
    for r in range(n):
        row = [(r, 0), (r, n - 1)]
        route.extend(row if r % 2 == 0 else row[::-1])
    return route


def _seebyte_lanes(n: int) -> list[list[Cell]]:
    """Diagonal lanes of the SeeByte scheme, in flying order: d1, d2, then both shifted by 3."""
    lanes: list[list[Cell]] = []
    for k in sorted(range(-(n - 1), n, 3), key=lambda k: (abs(k), -k)):
        # parallel to d1 (top-left to bottom-right): cells with c − r = k
        r0 = max(0, -k)
        r1 = min(n - 1, n - 1 - k)
        lanes.append([(r0, r0 + k), (r1, r1 + k)])
        # parallel to d2 (bottom-left to top-right): cells with r + c = n − 1 + k
        s = n - 1 + k
        c0 = max(0, s - (n - 1))
        c1 = min(n - 1, s)
        lanes.append([(s - c0, c0), (s - c1, c1)])
    return lanes


def run_baseline(seabed: Seabed, kind: str, endurance_m: float = 100_000.0) -> MissionLog:
    """A baseline mission: ``full`` (boustrophedon), ``seebyte`` (diagonal / side / diagonal)
    or ``oracle`` (knows the seabed), each followed by the shortest flat corridor.

    Full coverage flies every row.  SeeByte's scheme (paper §1, Figure 2) is
    read as: fly diagonal d1, a leg to the next lane along the side, diagonal
    d2, and so on with lanes shifted by three cells (a diagonal's supercover
    is three cells wide), skipping lanes with nothing new; cells the lanes
    left unseen are then visited nearest first, until every cell is
    classified.  Both then fly from where they are to the nearer end of
    the shortest flat corridor (fewest cells, 4-connected) and along it.  The
    oracle flies the lawnmower, then the corridor: a lower bound, not a
    competitor.  Without a corridor, full and SeeByte end with "no passage"
    once all is classified; the oracle after the lawnmower.
    """
    if kind not in BASELINES:
        raise ReconInputError(f"baseline must be one of {', '.join(BASELINES)}, got {kind!r}")
    t0 = time.perf_counter()
    n = seabed.n
    v = _Vehicle(seabed, endurance_m)
    outcome = Outcome.ENDURANCE
    corridor = shortest_corridor(seabed.flat, seabed.cell_m)
    try:
        if kind == "full":
            v.fly_route(boustrophedon_route(n)[1:], Phase.COVERAGE)
        elif kind == "seebyte":
            for lane in _seebyte_lanes(n):
                if not v.knowledge.unknown_mask.any():
                    break
                cover = set(cells_along(lane))
                if not any(v.knowledge.unknown_mask[c] for c in cover):
                    continue
                if math.dist(v.pos, lane[1]) < math.dist(v.pos, lane[0]):
                    lane = lane[::-1]
                v.fly_route(lane, Phase.COVERAGE)
            # cells the lanes' ends left unseen, nearest first
            while v.knowledge.unknown_mask.any():
                left = [(int(r), int(c)) for r, c in np.argwhere(v.knowledge.unknown_mask)]
                v.fly(min(left, key=lambda c: math.dist(c, v.pos)), Phase.COVERAGE)
        else:
            v.fly_route(list(lawnmower_route(n))[1:], Phase.SURVEY)
        if corridor is None:
            outcome = Outcome.NO_PASSAGE
        else:
            verts = list(corridor.vertices)
            if math.dist(v.pos, verts[-1]) < math.dist(v.pos, verts[0]):
                verts.reverse()
            v.fly_route(_corners(verts), Phase.CONFIRM)
            outcome = Outcome.CORRIDOR
    except _OutOfEnduranceError:
        outcome = Outcome.ENDURANCE
    log = MissionLog(
        method=kind,
        n=n,
        side_m=seabed.side_m,
        legs=tuple(v.legs),
        rounds=(),
        replans=(),
        outcome=outcome,
        corridor=corridor.vertices if corridor and outcome is Outcome.CORRIDOR else (),
        corridor_cells=corridor.cells if corridor and outcome is Outcome.CORRIDOR else (),
        corridor_length_m=corridor.length_m if corridor and outcome is Outcome.CORRIDOR else 0.0,
        observed_fraction=v.knowledge.observed_fraction,
        wall_time_s=time.perf_counter() - t0,
    )
    if kind != "oracle":
        audit(log, seabed)
    return log


def _corners(cells: list[Cell]) -> list[Cell]:
    """The turning points of a cell path (collinear runs merged into one leg)."""
    if len(cells) <= 2:
        return cells
    out = [cells[0]]
    for a, b, c in zip(cells, cells[1:], cells[2:], strict=False):
        if (b[0] - a[0], b[1] - a[1]) != (c[0] - b[0], c[1] - b[1]):
            out.append(b)
    out.append(cells[-1])
    return out


# -------------------------------------------------------------------------- audit
def audit(log: MissionLog, seabed: Seabed) -> None:
    """Check a mission's outcome against the ground truth; raise :class:`AuditError` if it is wrong.

    A confirmed corridor must join column 0 to column n − 1 and every cell
    its segments touch must be flat in truth; "no passage" must be true.
    """
    n = seabed.n
    if log.outcome is Outcome.CORRIDOR:
        verts = log.corridor
        if not verts or {verts[0][1], verts[-1][1]} != {0, n - 1}:
            raise AuditError(f"the corridor does not join column 0 to column {n - 1}: {verts}")
        touched = {c for a, b in itertools.pairwise(verts) for c in supercover(a, b)}
        touched.add(verts[0])
        bad = sorted(c for c in touched if not seabed.flat[c])
        if bad:
            raise AuditError(f"the confirmed corridor touches complex cells {bad[:5]}")
    elif log.outcome is Outcome.NO_PASSAGE and flat_corridor_exists(seabed):
        raise AuditError("the mission reported no passage, but a flat corridor exists")


def final_knowledge(log: MissionLog, seabed: Seabed) -> Knowledge:
    """What the vehicle knew at the end of ``log``: the start and every cell its legs observed."""
    cells: list[Cell] = [log.legs[0].start] if log.legs else [(0, 0)]
    cells.extend(c for leg in log.legs for c in leg.observed)
    return Knowledge.unknown(seabed.n, seabed.side_m).observe(cells, seabed)


def mission_summary(log: MissionLog, oracle: MissionLog | None = None) -> str:
    """A readable account of a mission: outcome, distance, rounds, replans, planning time."""
    km = log.distance_m / 1000
    lines = [f"outcome     {log.outcome.value.replace('_', ' ')} ({log.method})"]
    ratio = ""
    decided = log.outcome in (Outcome.CORRIDOR, Outcome.NO_PASSAGE)
    if oracle is not None and oracle.distance_m > 0 and decided:
        times_oracle = log.distance_m / oracle.distance_m
        ratio = f", {times_oracle:.2f} × the oracle's {oracle.distance_m / 1000:.1f} km"
    lines.append(f"distance    {km:.2f} km{ratio}")
    if log.corridor:
        lines.append(
            f"corridor    {len(log.corridor_cells)} cells, {log.corridor_length_m / 1000:.2f} km, "
            f"from {log.corridor[0]} to {log.corridor[-1]}"
        )
    times = sorted(r.planning_time_s for r in log.rounds)
    if times:
        median = statistics.median(times)
        lines.append(
            f"rounds      {len(log.rounds)} planned, {len(log.replans)} replans, "
            f"{log.phase3_attempts} corridor attempts; planning {log.planning_time_s:.1f} s "
            f"(median {median:.2f} s, max {times[-1]:.2f} s per round)"
        )
    lines.append(
        f"observed    {log.observed_fraction:.1%} of the area; wall time {log.wall_time_s:.1f} s"
    )
    lines.append("")
    lines.append(
        table(
            ["phase", "km"], [[p, round(d / 1000, 2)] for p, d in log.distance_by_phase().items()]
        )
    )
    return "\n".join(lines)
