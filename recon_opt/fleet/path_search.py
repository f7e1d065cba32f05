"""A fleet's path search: every vehicle attempts the likeliest paths as the single vehicle
does, all at once, and the fleet pools what it saw whenever it surfaces, each vehicle where it
is.

The single vehicle's path search (:mod:`recon_opt.mission.paths`) attempts one candidate
corridor, or checks one barrier, at a time.  A fleet flying it (``search="paths"``) does, per
round:

- every vehicle takes the single vehicle's round (:func:`~recon_opt.mission.paths.path_step`)
  from where it is, on the knowledge pooled at the last surfacing (each on its own after an
  exchange lost): an attempt flown along or probed, or a barrier check; vehicles at different
  places attempt different candidates, the likeliest paths being pulled towards each, and
  vehicles that chose the same one share its route out in pieces
  (:func:`~recon_opt.fleet.pieces.share_out`);
- each flies its attempt and, once the attempt fails (a cell of its corridor complex, of its
  barrier flat), takes its next round alone, on what it knows, as far as the time allows;
- every vehicle surfaces where it is when the middle of the round's first attempts would end
  flown whole (the later of two; the window's opening), those not yet done cut short there:
  vehicles on the surface talk by radio, and the exchange is lost with ``comms_loss``.  Kept,
  the pooled knowledge decides (a corridor of cells seen flat by the fleet, or no passage
  proven) or starts the next round, which takes up what was cut short.

By default the first vehicle flies alone (:mod:`~recon_opt.fleet.lead`): the rounds above are
then the others', the window opens at the end of the lead's first leg from the middle
attempt's end on, and the lead tells what it had seen by then.

A vehicle's own observations decide too, the moment they do, as in every fleet, and with a
modem (:mod:`~recon_opt.fleet.acoustic`) what reaches it by message.  The vehicles are launched
at the corners (:func:`launches`) and the fleet plans its first round at the launch, every
vehicle on the surface there.  Sharing one candidate among every vehicle each round was tried
and is slower (a failed piece is known to the others only at the next surfacing;
docs/studies/fleet_paths.md).
"""

from __future__ import annotations

import functools
import itertools
import math
import statistics
import time
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING

from recon_opt.fleet.acoustic import Channel
from recon_opt.fleet.lead import Lead, fly_lead, leads_alone
from recon_opt.fleet.pieces import share_out
from recon_opt.fleet.vehicle import ARRIVAL_MARGIN_S, DecidedError, FleetVehicle, pool
from recon_opt.mission.audit import AuditError
from recon_opt.mission.paths import path_step
from recon_opt.mission.vehicle import EnduranceSpentError, StoppedError
from recon_opt.models import Cell, CellState, Knowledge, Outcome, Phase, RoundRecord, RoundStatus
from recon_opt.models.fleet import Decision
from recon_opt.world.corridors import corners, known_corridor
from recon_opt.world.survey import cells_along

if TYPE_CHECKING:
    from recon_opt.fleet.flight import FleetFlight

__all__ = ["Attempt", "attempt_alone", "fly_attempt_by", "fly_fleet_paths", "launches"]


@dataclass(frozen=True, slots=True)
class Attempt:
    """What one vehicle flies in a round of the fleet's path search.

    Parameters
    ----------
    vehicle
        The vehicle.
    route
        The cells it flies to in turn.
    cells
        The candidate's cells: a corridor's (the attempt fails once one is seen complex) or a
        barrier's (``barrier``: once one is seen flat; a cell known when its turn comes is not
        flown to).
    barrier
        Whether the candidate is a barrier.
    phase
        The phase its legs are flown in.
    note
        What the round's record says of it.
    """

    vehicle: FleetVehicle
    route: tuple[Cell, ...]
    cells: tuple[Cell, ...]
    barrier: bool
    phase: Phase
    note: str

    @property
    def seconds(self) -> float:
        """Seconds to fly the whole route from where the vehicle is."""
        if not self.route:
            return 0.0
        return self.vehicle.seconds_to(self.route[-1], self.route[:-1])

    def failed(self, knowledge: Knowledge) -> bool:
        """Whether ``knowledge`` shows the candidate broken."""
        known = knowledge.known_flat if self.barrier else knowledge.known_complex
        return any(known[c] for c in self.cells)


def launches(n: int, k: int) -> list[Cell]:
    """Default launch cells of ``k`` vehicles flying the path search: the corners, the first at
    the single vehicle's launch (0, 0) and the second opposite it, so that corridors (west to
    east) and barriers (north to south) are pulled towards either end; a fifth vehicle and
    more along row 0 between the corners.

    Examples
    --------
    >>> launches(20, 3)
    [(0, 0), (19, 19), (0, 19)]
    """
    last = n - 1
    out = [(0, 0), (last, last), (0, last), (last, 0)][:k]
    extra = k - len(out)
    return out + [(0, round(i * last / (extra + 1))) for i in range(1, extra + 1)]


def attempt_alone(v: FleetVehicle, barrier_check: bool) -> Attempt:
    """``v``'s round on what it knows: the single vehicle's round of the path search
    (:func:`~recon_opt.mission.paths.path_step`) from where it is."""
    step = path_step(v.knowledge, v.pos, v.swath, barrier_check)
    if step.proof is not None:
        proof = step.proof
        note = f"{v.asset.name}: barrier check of {len(proof.barrier)} cells"
        return Attempt(v, proof.route, proof.barrier, True, Phase.PLAN, note)
    attempt = step.attempt
    if attempt is None:
        raise AuditError(f"{v.asset.name}: no path is open, yet no passage is not proven")
    way = f"{attempt.probes} probed" if attempt.probes else "flown along"
    note = f"{v.asset.name}: path attempt, {way}, chance {attempt.chance:.2f}"
    phase = Phase.PLAN if attempt.probes else Phase.CONFIRM
    return Attempt(v, attempt.route, attempt.corridor.cells, False, phase, note)


def round_attempts(vehicles: Sequence[FleetVehicle], barrier_check: bool) -> list[Attempt]:
    """The round's attempts: each vehicle's own (:func:`attempt_alone`), and where several
    chose the same candidate, its route shared out among them
    (:func:`~recon_opt.fleet.pieces.share_out`); a vehicle left without a piece waits."""
    own = [attempt_alone(v, barrier_check) for v in vehicles]
    groups: dict[tuple[bool, tuple[Cell, ...]], list[int]] = {}
    for i, a in enumerate(own):
        groups.setdefault((a.barrier, a.cells), []).append(i)
    out = []
    for members in groups.values():
        base = own[members[0]]
        if len(members) == 1 or not base.route:
            out += [own[i] for i in members]
            continue
        along = base.phase is Phase.CONFIRM
        cells = _cells_on(base.route) if along else list(base.route)
        share = share_out(
            cells,
            [vehicles[i].pos for i in members],
            [vehicles[i].asset.speed_mps for i in members],
            vehicles[0].seabed.cell_m,
        )
        for i, piece in zip(members, share.pieces, strict=True):
            if piece:
                route = tuple(corners(list(piece))) if along else piece
                part = f", shared: {len(piece)} of its {len(cells)} cells"
                note = own[i].note + (part if len(piece) < len(cells) else "")
                out.append(replace(base, vehicle=vehicles[i], route=route, note=note))
    return out


def _cells_on(route: Sequence[Cell]) -> list[Cell]:
    """The cells a route's legs touch, in the order it touches them."""
    seen: dict[Cell, None] = {route[0]: None}
    for a, b in itertools.pairwise(route):
        for c in sorted(cells_along([a, b]), key=lambda c: math.dist(c, a)):
            seen.setdefault(c, None)
    return list(seen)


def fly_attempt_by(
    attempt: Attempt,
    deadline: float,
    barrier_check: bool,
    taken: Callable[[Attempt], None] = lambda _: None,
) -> Iterator[None]:
    """Fly ``attempt`` until it fails (where the failure is seen, with the vehicle's
    ``leg_stop`` ``"find"``); then the vehicle's next rounds alone (:func:`attempt_alone`,
    each passed to ``taken``) while time is left; each leg only as far as the vehicle can fly
    by ``deadline`` (less the margin).  A step after each leg flown."""
    v = attempt.vehicle
    while True:
        for target in attempt.route:
            if attempt.failed(v.knowledge):
                break
            if attempt.barrier and v.knowledge.at(target) is not CellState.UNKNOWN:
                continue
            arrived = _fly_by(v, target, attempt, deadline)
            yield
            if not arrived:
                return
        if not attempt.failed(v.knowledge) or v.clock >= deadline - 2 * ARRIVAL_MARGIN_S:
            return
        attempt = attempt_alone(v, barrier_check)
        taken(attempt)


def _fly_by(v: FleetVehicle, target: Cell, attempt: Attempt, deadline: float) -> bool:
    """Fly towards ``target`` as far as ``v`` can by ``deadline`` (less the margin); whether
    it got there."""
    room = deadline - ARRIVAL_MARGIN_S - v.clock
    if v.seconds_to(target) <= room:
        v.fly(target, attempt.phase, attempt.failed)
        return True
    on_way = sorted(
        (c for c in cells_along([v.pos, target]) if v.waters.flyable(c)),
        key=lambda c: math.dist(c, v.pos),
    )
    fits = [c for c in on_way if v.seconds_to(c) <= room]
    if fits and fits[-1] != v.pos:
        v.fly(fits[-1], attempt.phase, attempt.failed)
    return False


def fly_fleet_paths(flight: FleetFlight) -> None:
    """Rounds of the fleet's path search (the module's notes) until ``flight`` has its
    decision; with the lead alone, of every vehicle but the lead, flown first
    (:mod:`~recon_opt.fleet.lead`), its rounds shown as the others' clocks reach them and, if
    the fleet is stopped, its legs cut where the others stopped."""
    lead = fly_lead(flight) if leads_alone(flight.fleet, True) else None
    others = flight.vehicles if lead is None else flight.vehicles[1:]
    shown_to = math.inf
    try:
        _fly_rounds(flight, lead, others)
    except StoppedError:
        shown_to = max(v.clock for v in others)
        if lead is not None:
            lead.vehicle.cut_at(shown_to)
        raise
    finally:
        if lead is not None:
            done = flight.decision
            lead.show(flight, shown_to if done is None else done.time_s)


def _fly_rounds(flight: FleetFlight, lead: Lead | None, others: Sequence[FleetVehicle]) -> None:
    """The rounds of ``others``, the lead's decision deciding when it comes first."""
    vehicles = flight.vehicles
    check = flight.cfg.barrier_check
    modem = flight.fleet.modem
    channel = None if modem is None else Channel(modem, vehicles, flight.cfg.seed)
    if channel is not None:
        flight.messages = channel.log
        if lead is not None:
            channel.post_ahead(0)
    pool(others, flight.seabed, [] if lead is None else lead.seen_by(0.0))
    _pooled_decision(flight, others, 0.0)
    spent: set[int] = set()
    while flight.decision is None:
        flying = [v for k, v in enumerate(vehicles) if k not in spent and v in others]
        if not flying:
            _lead_decides(flight, lead)
            return
        flight.round += 1
        for v in vehicles:
            v.round = flight.round
        began = time.perf_counter()
        attempts = round_attempts(flying, check)
        elapsed = time.perf_counter() - began
        ends = [a.vehicle.clock + a.seconds for a in attempts]
        opens = statistics.median_high(ends) + 2 * ARRIVAL_MARGIN_S
        opens, lead_first = (opens, False) if lead is None else lead.meets(opens)
        before = [(int(v.knowledge.unknown_mask.sum()), len(v.legs)) for v in vehicles]
        if lead is not None:
            lead.show(flight, min(v.clock for v in flying) + 1e-9)
        for k, a in enumerate(attempts):
            _record(flight, a, elapsed if k == 0 else 0.0)
        alone = functools.partial(_record, flight, alone=True)
        steps = [(a.vehicle, fly_attempt_by(a, opens, check, alone)) for a in attempts]
        spent |= _interleaved(flight, channel, steps, lead)
        if lead_first:
            _lead_decides(flight, lead)
        flight.settle()
        if flight.decision is not None:
            return
        if before == [(int(v.knowledge.unknown_mask.sum()), len(v.legs)) for v in vehicles]:
            raise AuditError(f"round {flight.round} of the fleet's path search flew nothing")
        _surface(flight, others, (opens, opens + flight.fleet.window), channel, lead)


def _lead_decides(flight: FleetFlight, lead: Lead | None) -> None:
    """The lead's decision, if it has one, decides ``flight`` (unless an earlier one has);
    without it, the endurance of every vehicle is spent."""
    if lead is None or lead.decision is None:
        raise EnduranceSpentError
    flight.decide(lead.decision)
    flight.settle()


def _record(flight: FleetFlight, a: Attempt, seconds: float = 0.0, alone: bool = False) -> None:
    """Keep ``a`` as a round's record of its vehicle (``alone``: taken after its round's
    attempt failed), planned in ``seconds``."""
    status = RoundStatus.BARRIER if a.barrier else RoundStatus.PATH
    note = f"{a.note}, alone after a failure" if alone else a.note
    plan = (a.vehicle.pos, *a.route)
    record = RoundRecord(flight.round, 0, 0, status, math.nan, None, None, seconds, plan, note)
    flight.record(record, (a.vehicle,))


def _interleaved(
    flight: FleetFlight,
    channel: Channel | None,
    steps: list[tuple[FleetVehicle, Iterator[None]]],
    lead: Lead | None = None,
) -> set[int]:
    """Fly every vehicle's steps in the order of their clocks, each merging the messages sent
    to it before its next leg (with a ``channel``) and sending what it observed, until all are
    done, or each has reached the earliest decision (a vehicle's, the others then cut at its
    time by :meth:`FleetFlight.settle`); a ``lead``'s rounds shown as the clocks reach them.
    The vehicles whose endurance is spent (they fly no more)."""
    index = {id(v): k for k, v in enumerate(flight.vehicles)}
    active, spent = list(steps), set()
    while active:
        v, step = min(active, key=lambda s: s[0].clock)
        decided = flight.decision
        if decided is not None and v.clock >= decided.time_s:
            break
        k = index[id(v)]
        if lead is not None:
            lead.show(flight, v.clock)
        try:
            if channel is not None:
                channel.deliver(k)
            next(step)
        except StopIteration:
            active.remove((v, step))
        except EnduranceSpentError:
            active.remove((v, step))
            spent.add(k)
        except DecidedError as found:
            active.remove((v, step))
            flight.decide(Decision(v.clock, found.outcome, k, found.corridor))
        if channel is not None:
            channel.post(k)
    return spent


def _pooled_decision(flight: FleetFlight, knowers: Sequence[FleetVehicle], t: float) -> None:
    """Decide at ``t`` if what the first of ``knowers`` knows (the pooled knowledge) holds a
    corridor seen flat, or if any of theirs proves no passage."""
    if (corridor := known_corridor(knowers[0].knowledge)) is not None:
        flight.decide(Decision(t, Outcome.CORRIDOR, None, corridor))
    elif any(v.proves_no_passage() for v in knowers):
        flight.decide(Decision(t, Outcome.NO_PASSAGE))


def _surface(
    flight: FleetFlight,
    others: Sequence[FleetVehicle],
    window: tuple[float, float],
    channel: Channel | None,
    lead: Lead | None,
) -> None:
    """Every vehicle on the surface where it is at the window's opening (the lead where its
    leg ended), exchanging by radio (or not), and the pooled knowledge's decision, if any; a
    kept exchange leaves the messages not yet read with nothing to tell."""
    t = window[0]
    places = tuple(v.pos for v in flight.vehicles)
    if lead is not None:
        places = (lead.place_by(t), *places[1:])
    if flight.exchange(t, places[0], window, places, lead) and channel is not None:
        channel.pooled(t)
    _pooled_decision(flight, others, t)
