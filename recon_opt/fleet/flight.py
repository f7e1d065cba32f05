"""A fleet mission (the paper's §7): several AUVs that share what they learn only when they
surface together inside a common time window.

A two-class fleet flies the path search by default (:func:`fleet_config`;
:mod:`~recon_opt.fleet.path_search`, surfacing in place, its first vehicle flying alone,
:mod:`~recon_opt.fleet.lead`); this module flies it, and team rounds after a shared lawnmower,
as follows.

Phase 1 is the lawnmower cut into one consecutive piece per vehicle, of lengths proportional
to their speeds (:func:`~recon_opt.world.survey.lawnmower_shares`), every second piece flown
backwards so that neighbours end where they meet; by default each vehicle is launched at the
start of its piece.  The first rendezvous is at the cell nearest the pieces' ends, in the
first window, which opens when the last vehicle can be there; until then each plans alone on
what it has seen.  The other windows open every period after it.

At each rendezvous the vehicles exchange what they know (lost with probability
``comms_loss``, seeded).  With the knowledge pooled, the fleet is planned centrally: no
passage proven ends the mission; a confident candidate corridor is traversed by the fastest
vehicle, in phase 3's order (from the nearer end, or the ``expected`` order's end; a fleet takes
no ``least-certain`` order, whose detours its task cannot time), and the next rendezvous is at
its far end; a barrier likelier than the candidate is checked by the fastest vehicle (weighed
before the candidate with ``barrier_first``); with no waypoint left it surveys one more column.
Every other vehicle gets its path of one team orienteering round
(:func:`~recon_opt.fleet.rendezvous.rendezvous_problem`) to the next rendezvous (the waypoint
nearest the centre of the search, :func:`~recon_opt.fleet.rendezvous.rendezvous_place`),
within what it can fly before that window closes: the first that opens at least half a period
later and that every vehicle's committed route fits.  With the exchange lost, by the fleet's
standing rule they meet again at the same place in the first window half a period later, and
each plans alone on its own knowledge.

Between rendezvous a vehicle flies its plan leg by leg; a planned waypoint found flat makes it
replan alone — a fixed-end orienteering from where it is to the rendezvous, within the time
left before the window closes, with the other vehicles' planned waypoints assumed complex — so
that it keeps its commitment.  The mission ends when a vehicle confirms a corridor or when
what a vehicle knows (alone, or pooled at a rendezvous) proves no passage; the other vehicles
stop then (a leg under way counts whole).  It also ends when a vehicle could not make the next
rendezvous on its endurance.  Time flows only while flying (planning is counted apart, as in
the single-vehicle mission).
"""

from __future__ import annotations

import math
import threading
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from recon_opt.fleet.lawnmower import first_place, fleet_shares
from recon_opt.fleet.lead import Lead, leads_alone
from recon_opt.fleet.log import audit_fleet, fleet_log
from recon_opt.fleet.path_search import fly_fleet_paths, launches
from recon_opt.fleet.planning import team_round
from recon_opt.fleet.rendezvous import next_window, rendezvous_place
from recon_opt.fleet.solo import fly_solo
from recon_opt.fleet.tasks import Task, check_in_order, fleet_tasks, task_alone
from recon_opt.fleet.vehicle import ARRIVAL_MARGIN_S, DecidedError, FleetVehicle, pool
from recon_opt.mission.audit import AuditError
from recon_opt.mission.confirmation import END_ORDERS, traverse
from recon_opt.mission.loop import MissionConfig, flat_cause
from recon_opt.mission.proofs import FIXED_BARRIER_RULES
from recon_opt.mission.vehicle import EnduranceSpentError, StoppedError
from recon_opt.models import (
    DEFAULT_SONAR_RANGE_M,
    Cell,
    Outcome,
    Phase,
    ReconInputError,
    ReconInstance,
    Replan,
    RoundRecord,
    Seabed,
    anchor_spacing,
)
from recon_opt.models.acoustic import Message, Modem
from recon_opt.models.fleet import (
    DEFAULT_ENDURANCE_M,
    Asset,
    Decision,
    FleetLog,
    Surfacing,
    default_period,
)
from recon_opt.models.waters import Waters
from recon_opt.world.survey import route_length_m

__all__ = [
    "FleetConfig",
    "FleetFlight",
    "audit_fleet",
    "fleet_config",
    "flown_log",
    "run_fleet_mission",
]


@dataclass(frozen=True, slots=True)
class FleetConfig:
    """A fleet and its rendezvous.

    Parameters
    ----------
    assets
        The vehicles, at least one, with distinct names.
    rendezvous_every_s
        Period of the surfacing windows (the first opens at the lawnmower's end); default
        (None) :func:`~recon_opt.models.fleet.default_period`: 1800 s per vehicle beyond the
        first.
    window_s
        How long a window stays open, shorter than the period; default (None) a sixth of the
        period.
    comms_loss
        Chance that a surfacing exchange fails, in [0, 1]; default 0.
    modem
        Acoustic messages between surfacings (:mod:`~recon_opt.fleet.acoustic`), for a fleet
        flying the path search; default None: vehicles share only on the surface.
    surfacing
        False: the baseline of vehicles that never surface together — each flies the
        single-vehicle mission on what it alone observes (with team rounds, its piece of the
        lawnmower and the rest of it first; with the path search, from its launch), and the
        first to decide ends the mission (no rendezvous; the period and window are not used);
        default True.
    lead_alone
        True: the first vehicle flies the single vehicle's mission from its launch on what it
        alone observes, hearing nothing, and the others the path search, surfacing with it at
        the ends of its legs to hear what it saw (:mod:`~recon_opt.fleet.lead`), so that the
        fleet decides no later than that one vehicle would; for a fleet of the path search
        that surfaces.  False: every vehicle plans on what the fleet knows.  Default (None):
        alone wherever the fleet flies the path search and surfaces
        (:func:`~recon_opt.fleet.lead.leads_alone`).
    """

    assets: tuple[Asset, ...]
    rendezvous_every_s: float | None = None
    window_s: float | None = None
    comms_loss: float = 0.0
    surfacing: bool = True
    modem: Modem | None = None
    lead_alone: bool | None = None

    def __post_init__(self) -> None:
        assets = tuple(self.assets)
        object.__setattr__(self, "assets", assets)
        if not assets or not all(isinstance(a, Asset) for a in assets):
            raise ReconInputError("a fleet needs at least one vehicle (an Asset each)")
        names = [a.name for a in assets]
        dup = next((x for x in names if names.count(x) > 1), None)
        if dup is not None:
            raise ReconInputError(f"vehicle name {dup!r} appears twice in the fleet")
        if self.rendezvous_every_s is None:
            object.__setattr__(self, "rendezvous_every_s", default_period(len(assets)))
        every = self.rendezvous_every_s
        if not (isinstance(every, int | float) and math.isfinite(every) and every > 0):
            raise ReconInputError(f"rendezvous every must be positive seconds, got {every!r}")
        if self.window_s is None:
            object.__setattr__(self, "window_s", every / 6)
        length, loss = self.window_s, self.comms_loss
        if not (isinstance(length, int | float) and 2 * ARRIVAL_MARGIN_S < length < every):
            raise ReconInputError(
                f"window must be more than {2 * ARRIVAL_MARGIN_S:g} s and shorter than the "
                f"rendezvous period {every:g} s, got {length!r}"
            )
        if not (isinstance(loss, int | float) and 0.0 <= loss <= 1.0):
            raise ReconInputError(f"comms loss must be a chance in [0, 1], got {loss!r}")
        if not isinstance(self.surfacing, bool):
            raise ReconInputError(f"surfacing must be true or false, got {self.surfacing!r}")
        if self.modem is not None and not (isinstance(self.modem, Modem) and self.surfacing):
            raise ReconInputError(
                f"acoustic messages need a Modem and a fleet that surfaces, got {self.modem!r}"
            )
        if not (self.lead_alone is None or isinstance(self.lead_alone, bool)):
            raise ReconInputError(f"lead alone must be true or false, got {self.lead_alone!r}")
        if self.lead_alone and not self.surfacing:
            raise ReconInputError(
                "a lead flying alone tells the others what it saw when they surface together: "
                "it takes a fleet that surfaces"
            )
        if not self.surfacing and loss > 0:
            raise ReconInputError(
                f"comms loss {loss!r} needs surfacing: vehicles that never surface exchange nothing"
            )

    @property
    def period(self) -> float:
        """The period of the surfacing windows in seconds."""
        assert self.rendezvous_every_s is not None
        return float(self.rendezvous_every_s)

    @property
    def window(self) -> float:
        """How long a window stays open in seconds."""
        assert self.window_s is not None
        return float(self.window_s)

    @classmethod
    def identical(
        cls,
        k: int,
        endurance_m: float | None = None,
        sonar_range_m: float = DEFAULT_SONAR_RANGE_M,
        **settings: Any,
    ) -> FleetConfig:
        """``k`` identical vehicles ``auv1`` … ``auvk`` (default speed; the endurance and sonar
        range given, or the defaults), with the other fields as ``settings``."""
        if isinstance(k, bool) or not isinstance(k, int) or k < 1:
            raise ReconInputError(f"vehicles must be a whole number >= 1, got {k!r}")
        endurance = DEFAULT_ENDURANCE_M if endurance_m is None else endurance_m
        assets = tuple(
            Asset(f"auv{i + 1}", endurance_m=endurance, sonar_range_m=sonar_range_m)
            for i in range(k)
        )
        return cls(assets, **settings)


class FleetFlight:
    """One fleet mission in the air: its vehicles, rendezvous and rounds so far."""

    def __init__(
        self,
        seabed: Seabed,
        fleet: FleetConfig,
        cfg: MissionConfig,
        on_round: Callable[[RoundRecord], None] | None,
        stop: threading.Event,
    ):
        n = seabed.n
        self.seabed, self.fleet, self.cfg = seabed, fleet, cfg
        self.on_round, self.stop = on_round, stop
        self.spacing = anchor_spacing(cfg.anchor_spacing_m, seabed.cell_m)
        self.paths = cfg.search == "paths"
        """Whether the fleet flies the path search (:mod:`~recon_opt.fleet.path_search`) from
        launches at the corners, else the lawnmower shared and team rounds."""
        self.shares = () if self.paths else fleet_shares(n, [a.speed_mps for a in fleet.assets])
        _check_fleet(fleet, n, self.paths)
        waters = Waters.of(seabed.no_fly, n)
        starts = launches(n, len(fleet.assets)) if self.paths else [s[0] for s in self.shares]
        self.vehicles = [
            self._vehicle(a, a.start or waters.nearest_flyable(start), k)
            for k, (a, start) in enumerate(zip(fleet.assets, starts, strict=True))
        ]
        self.narrowest = min((v.swath for v in self.vehicles), key=lambda w: w.range_m)
        """The narrowest sonar of the fleet: a team round's waypoint covers what any vehicle
        visiting it would observe."""
        self.comms = np.random.default_rng([cfg.seed, 13])
        self.surfacings: list[Surfacing] = []
        self.rounds: list[tuple[float, RoundRecord]] = []
        self.round = 0
        self.decision: Decision | None = None
        self.messages: list[Message] = []
        """The acoustic messages, at every receiver, in the order they were read."""
        self.origin = 0.0
        """When the first window opens (the lawnmower's end); the others follow every period."""

    def _vehicle(self, asset: Asset, start: Cell, k: int) -> FleetVehicle:
        """The fleet's ``k``-th vehicle, ``asset``, launched at ``start``."""
        leg_stop = self.cfg.leg_stop
        return FleetVehicle(self.seabed, asset, start, self.stop, self.spacing, leg_stop)

    # ----------------------------------------------------------------- the mission
    def fly(self) -> Outcome:
        """Phase 1, then rendezvous and the flights between them until a decision, the
        endurance or the stop."""
        try:
            if not self.fleet.surfacing:
                return _never_surface(self)
            if self.paths:
                fly_fleet_paths(self)
                assert self.decision is not None
                return self.decision.outcome
            place, window = self._lawnmower()
            while self.decision is None:
                self._meet(place, window)
                last = self.surfacings[-1]
                if any([v.proves_no_passage() for v in self.vehicles]):
                    self.decision = Decision(last.time_s, Outcome.NO_PASSAGE)
                    break
                place, window = self._central(place) if last.exchanged else self._alone(place)
            return self.decision.outcome
        except EnduranceSpentError:
            return Outcome.ENDURANCE
        except StoppedError:
            return Outcome.INTERRUPTED

    def _lawnmower(self) -> tuple[Cell, tuple[float, float]]:
        """Every vehicle flies its piece, then plans alone to the first rendezvous: the cell
        nearest the pieces' ends, when the last vehicle can be there (the windows' origin)."""
        place = self.vehicles[0].waters.nearest_flyable(first_place(self.shares))
        self.origin = max(
            v.seconds_to(place, s) for v, s in zip(self.vehicles, self.shares, strict=True)
        )
        window = self._window(place, [s for s in self.shares], lead=0.0)

        def lawnmower(v: FleetVehicle, share: tuple[Cell, ...]) -> None:
            v.fly_route(list(share), Phase.SURVEY)
            self._search(v, None, place, window, "after the lawnmower")

        for v, share in zip(self.vehicles, self.shares, strict=True):
            self.each(v, lawnmower, v, share)
        self.settle()
        return place, window

    def _window(
        self, place: Cell, routes: Sequence[Sequence[Cell]], lead: float
    ) -> tuple[float, float]:
        """The first window each vehicle can make along its committed route to ``place``."""
        now = max(v.clock for v in self.vehicles)
        needs = [
            v.clock - now + v.seconds_to(place, via) + 2 * ARRIVAL_MARGIN_S
            for v, via in zip(self.vehicles, routes, strict=True)
        ]
        f = self.fleet
        return next_window(now, needs, f.period, f.window, lead, self.origin)

    def _meet(self, place: Cell, window: tuple[float, float]) -> None:
        """Every vehicle on the surface at ``place`` together in ``window``, exchanging (or
        not)."""
        for v in self.vehicles:
            if v.pos != place or v.clock > window[1] - ARRIVAL_MARGIN_S + 1e-6:
                raise AuditError(f"{v.asset.name} missed the rendezvous at {place} in {window}")
        self.exchange(max(window[0], *(v.clock for v in self.vehicles)), place, window)

    def exchange(
        self,
        t: float,
        place: Cell,
        window: tuple[float, float],
        places: tuple[Cell, ...] = (),
        lead: Lead | None = None,
    ) -> bool:
        """Every vehicle on the surface at ``t`` in ``window``, at ``place`` or each at its own
        of ``places`` (a ``lead`` telling what it saw by ``t``); whether the exchange was kept."""
        others = self.vehicles if lead is None else self.vehicles[1:]
        for v in others:
            v.clock = t
        kept = len(self.vehicles) == 1 or bool(self.comms.random() >= self.fleet.comms_loss)
        if kept:
            pool(others, self.seabed, [] if lead is None else lead.seen_by(t))
        names = tuple(v.asset.name for v in self.vehicles)
        legs = tuple(len(v.legs) for v in others)
        legs = legs if lead is None else (lead.legs_by(t), *legs)
        self.surfacings.append(Surfacing(t, place, window, names, kept, legs, places))
        return kept

    def each(self, v: FleetVehicle, flight: Callable[..., None], *args: Any) -> None:
        """Fly one vehicle, ``flight(*args)``, until the next rendezvous or until what it
        knows decides the mission."""
        v.scouted = False
        try:
            flight(*args)
        except DecidedError as decided:
            k = self.vehicles.index(v)
            self.decide(Decision(v.clock, decided.outcome, k, decided.corridor))

    def decide(self, decision: Decision) -> None:
        if self.decision is None or decision.time_s < self.decision.time_s:
            self.decision = decision

    def settle(self) -> None:
        """After every vehicle has flown: with a decision, the others stop at its time."""
        if self.decision is not None:
            for v in self.vehicles:
                v.cut_at(self.decision.time_s)
            self.rounds = [(s, r) for s, r in self.rounds if s < self.decision.time_s]

    # ---------------------------------------------------------- between rendezvous
    def _central(self, here: Cell) -> tuple[Cell, tuple[float, float]]:
        """Plan the fleet on the pooled knowledge and fly until the next rendezvous."""
        cfg = self.cfg
        self.round += 1
        for v in self.vehicles:
            v.round = self.round
        first = self.vehicles[0]
        knowledge, layers = first.knowledge, first.layers
        instance = first.round_instance(cfg, here, self.narrowest)
        tasks = fleet_tasks(cfg, self.vehicles, knowledge, layers, instance, here)
        ends = [t.end for t in tasks if t.end is not None]
        place = ends[0] if ends else rendezvous_place(instance)
        routes = {id(t.vehicle): t.route for t in tasks}
        window = self._window(
            place, [routes.get(id(v), ()) for v in self.vehicles], self.fleet.period / 2
        )
        planners = [v for v in self.vehicles if id(v) not in routes]
        plans = self._plan(instance, place, planners, window[1], "team of ")
        for v in self.vehicles:
            v.others = {
                c for w, plan in zip(planners, plans, strict=True) if w is not v for c in plan
            }
        for task in tasks:
            self.each(task.vehicle, self._fly_task, task, place, window)
        for v, plan in zip(planners, plans, strict=True):
            self.each(v, self._search, v, plan, place, window, "")
        self.settle()
        return place, window

    def _alone(self, here: Cell) -> tuple[Cell, tuple[float, float]]:
        """The exchange was lost: each vehicle plans alone to meet again here, ``m`` periods
        later (less half of one) after the ``m``-th lost exchange in a row."""
        lost = 0
        for s in reversed(self.surfacings):
            if s.exchanged:
                break
            lost += 1
        every = self.fleet.period
        window = self._window(here, [() for _ in self.vehicles], (lost - 0.5) * every)

        def alone(v: FleetVehicle) -> None:
            v.others = set()
            self._search(v, None, here, window, "alone, exchange lost")

        for v in self.vehicles:
            self.each(v, alone, v)
        self.settle()
        return here, window

    def _fly_task(self, task: Task, place: Cell, window: tuple[float, float]) -> None:
        """Fly a task, then search alone on the way to ``place``."""
        if self._flown(task, place, window[1]):
            self._search(task.vehicle, None, place, window, f"{task.kind} done")

    def _flown(self, task: Task, place: Cell, deadline: float) -> bool:
        """Fly ``task``; False if it confirmed the corridor (the mission is decided).  Looks
        again at the corridor's cells are flown while the vehicle can still be at ``place``
        by ``deadline``."""
        v = task.vehicle
        if task.kind == "barrier":
            self.record(check_in_order(v, task), (v,))
        elif task.kind == "confirm" and task.whole:
            assert task.corridor is not None
            v.attempts += 1
            if traverse(v, task.corridor, self.cfg.phase3_order) and v.certifies(
                task.corridor.cells, lambda cell: v.can_look(cell, place, deadline)
            ):
                k = self.vehicles.index(v)
                self.decide(Decision(v.clock, Outcome.CORRIDOR, k, task.corridor))
                return False
        elif task.kind == "confirm":
            v.fly_route(list(task.route), Phase.CONFIRM)
        else:
            col = task.route[0][1]
            if not (task.whole and not v.knowledge.unknown_mask[:, col].any()):
                v.fly_route(list(task.route), Phase.SURVEY)
            if task.whole:
                v.layers = v.layers.with_survey_column(col)
        return True

    def _search(
        self,
        v: FleetVehicle,
        plan: list[Cell] | None,
        place: Cell,
        window: tuple[float, float],
        why: str,
    ) -> None:
        """Fly ``plan``'s waypoints (None: decide first, as below) and then to ``place``.  At
        a flat waypoint, decide alone on what it knows, as the single vehicle does at each
        round but within the time left before the window closes: traverse a confident
        candidate corridor, or check a likelier barrier, when it fits; else plan again."""
        while True:
            if plan is not None:
                found = v.fly_plan(plan)
                if found is None:
                    break
                cell, seen_before = found
                v.layers = v.layers.with_anchor(cell)
                v.replans.append((v.clock, Replan(v.round, flat_cause(cell, seen_before), cell)))
                why = f"after {list(cell)}"
            task = task_alone(self.cfg, v, place, window[1])
            if task is not None:
                if not self._flown(task, place, window[1]):
                    return
                plan = None
                continue
            plan = self._replan(v, place, window[1], why)
        v.fly(place, Phase.PLAN)

    # ------------------------------------------------------------------ planning
    def _replan(self, v: FleetVehicle, place: Cell, deadline: float, why: str) -> list[Cell]:
        """``v`` alone, on its own knowledge: waypoints from where it is to ``place`` by
        ``deadline``."""
        instance = v.round_instance(self.cfg, v.pos, v.swath, v.assumed())
        return self._plan(instance, place, [v], deadline, f"{why}: ")[0]

    def _plan(
        self,
        instance: ReconInstance,
        place: Cell,
        vehicles: Sequence[FleetVehicle],
        deadline: float,
        note: str,
    ) -> list[list[Cell]]:
        """One round for ``vehicles`` from the instance's start to ``place`` by ``deadline``:
        per vehicle, the waypoints to fly (the start and ``place`` left out)."""
        if not vehicles:
            return []
        budgets = [v.budget_until(deadline) for v in vehicles]
        direct = route_length_m([instance.start.cell, place], self.seabed.cell_m)
        if instance.n_waypoints == 0 or min(budgets) < direct + 1e-6:
            return [[] for _ in vehicles]
        self.round += 1
        for v in vehicles:
            v.round = self.round
        plans, record = team_round(
            instance, place, vehicles, budgets, self.cfg, self.round, self.stop, note
        )
        self.record(record, ())
        return plans

    def record(self, record: RoundRecord, vehicles: Sequence[FleetVehicle]) -> None:
        t = max((v.clock for v in vehicles), default=min(v.clock for v in self.vehicles))
        self.rounds.append((t, record))
        for v in vehicles:
            v.records.append((v.clock, record))
        if self.on_round is not None:
            self.on_round(record)


def _check_fleet(fleet: FleetConfig, n: int, paths: bool) -> None:
    """Refuse a start outside the ``n`` × ``n`` grid, and acoustic messages and a lead alone
    for a fleet of team rounds (``paths`` False)."""
    for a in fleet.assets:
        if a.start is not None and not (a.start[0] < n and a.start[1] < n):
            raise ReconInputError(
                f"vehicle {a.name!r}: start {list(a.start)} is outside the {n}x{n} grid"
            )
    paths_only = (
        (fleet.lead_alone, "a lead flying alone is a fleet of the path search"),
        (fleet.modem is not None, "acoustic messages are flown by the fleet's path search"),
    )
    for asked, what in paths_only:
        if asked and not paths:
            raise ReconInputError(
                f"{what}, and this fleet flies team rounds: search 'plan', phase 1 'lawnmower' "
                "or a setting that asks for planned rounds"
            )


def _never_surface(fleet: FleetFlight) -> Outcome:
    """The baseline without rendezvous: each vehicle flies a single-vehicle mission of its own
    (:func:`~recon_opt.fleet.solo.fly_solo`); the first decision ends the fleet."""
    for k in range(len(fleet.vehicles)):
        if (decision := fly_solo(fleet, k)) is not None:
            fleet.decide(decision)
    fleet.settle()
    return Outcome.ENDURANCE if fleet.decision is None else fleet.decision.outcome


def run_fleet_mission(
    seabed: Seabed,
    fleet: FleetConfig,
    config: MissionConfig | None = None,
    on_round: Callable[[RoundRecord], None] | None = None,
    stop: threading.Event | None = None,
) -> FleetLog:
    """Fly a fleet mission over ``seabed`` and audit it.

    Parameters
    ----------
    seabed
        The ground truth.
    fleet
        The vehicles and their rendezvous.
    config
        How the rounds are planned (planner, time limit, λ, β, confidence, seed, …); its
        endurance and sonar range are not used (each vehicle has its own), nor its confidence
        learning (a fleet's tasks weigh every candidate at the fixed confidence); default
        :class:`MissionConfig()`.
    on_round
        Called after each round is planned.
    stop
        Once set, the fleet stops before its next leg (outcome ``INTERRUPTED``).

    Examples
    --------
    >>> from recon_opt.world.seabed import random_seabed
    >>> log = run_fleet_mission(random_seabed(n=12, seed=3), FleetConfig.identical(2))
    >>> log.outcome.value, len(log.vehicles), log.makespan_s > 0
    ('corridor', 2, True)
    """
    began = time.perf_counter()
    flight = FleetFlight(seabed, fleet, fleet_config(config), on_round, stop or threading.Event())
    log = flown_log(flight, began)
    audit_fleet(log, seabed)
    return log


def fleet_config(config: MissionConfig | None, one_look_decides: bool = True) -> MissionConfig:
    """The config a fleet flies: ``config`` (default :class:`MissionConfig()`) at the fixed
    confidence.  The path search (:mod:`~recon_opt.fleet.path_search`) where the single vehicle
    would fly it (:meth:`MissionConfig.flies_paths`, ``one_look_decides`` as there) and phase 1
    allows, from the launch; else team rounds, every leg flown to its end (its legs are timed
    for its rendezvous), the lawnmower first (its rounds are planned on the survey's
    hypotheses).  A rule a fleet cannot take is a :class:`ReconInputError`."""
    fixed = FIXED_BARRIER_RULES["confidence_learning"]
    config = config or MissionConfig()
    auto = config.search == "auto" and config.phase1 != "lawnmower"
    if auto and config.flies_paths(one_look_decides):
        config = replace(config, search="paths")
    if config.search == "paths":
        if config.phase1 == "lawnmower":
            raise ReconInputError(
                "a fleet's path search flies from the launch: phase 1 'none' or 'auto', got "
                "'lawnmower'"
            )
        return replace(config, confidence_learning=fixed, phase1="none")
    if config.phase1 == "none":
        raise ReconInputError(
            f"a fleet flies the lawnmower first (its rounds are planned): phase 1 {config.phase1!r}"
        )
    cfg = replace(config, confidence_learning=fixed, leg_stop="end", phase1="lawnmower")
    if cfg.planner == "greedy":
        raise ReconInputError("a fleet is planned as a team: planner auto, mip or heuristic")
    if cfg.horizon_m is not None:
        raise ReconInputError("a fleet's rounds end at its rendezvous: it takes no horizon")
    if cfg.replan != "always":
        raise ReconInputError(
            "a fleet's vehicles replan alone to keep their rendezvous: it takes no replan rule"
        )
    if cfg.phase3_order not in END_ORDERS:
        raise ReconInputError(
            "a fleet's corridor is flown along from one end, as its task says: phase 3 order "
            f"{' or '.join(END_ORDERS)}, got {cfg.phase3_order!r}"
        )
    if cfg.objective != "coverage":
        raise ReconInputError(
            f"a fleet is planned on the coverage objective, got objective {cfg.objective!r}"
        )
    return cfg


def flown_log(flight: FleetFlight, began: float) -> FleetLog:
    """Fly ``flight`` and return its log (not yet audited); ``began`` is when it was set up
    (:func:`time.perf_counter`)."""
    outcome = flight.fly()
    log = fleet_log(
        flight.vehicles,
        flight.surfacings,
        [r for _, r in sorted(flight.rounds, key=lambda tr: tr[0])],
        flight.decision,
        outcome,
        flight.cfg,
        time.perf_counter() - began,
    )
    end = flight.decision.time_s if flight.decision is not None else math.inf
    messages = tuple(m for m in flight.messages if m.time_s <= end)
    return replace(log, messages=messages, lead_alone=leads_alone(flight.fleet, flight.paths))
