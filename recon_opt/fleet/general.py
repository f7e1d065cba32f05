"""A fleet in the general world (SPEC §9): the fleet mission of :mod:`recon_opt.fleet.flight`
flown by vehicles whose sonar errs.

Each vehicle is a :class:`~recon_opt.mission.sensing.SensingAUV` with a fleet vehicle's clock:
its looks are drawn from a stream of its own (the seed sequence ``(seed, 2, k)`` for the
``k``-th vehicle), and it decides its cells from the exact posterior of every look it knows.
At a rendezvous it hears the looks the others made that it has not yet heard: a vehicle's own
looks only ever grow, so what another knows of them is a prefix, and the merged evidence is
the sum of every look counted once (a product of likelihoods, no look twice). The cells the
others hold blocked are held blocked by it too.

Phase 3 flies a candidate corridor and then certifies it at ``r*``, looking again while the
vehicle can still make the next rendezvous. A corridor through cells already cleared, within
``r*``, decides the mission the moment it is known, as one seen flat does in the two-class
world (with a perfect sensor the two are the same). "No corridor" needs blocked cells that
separate the sides and that no pass left could clear.
"""

from __future__ import annotations

import threading
import time
from collections.abc import Callable, Sequence
from dataclasses import replace

from recon_opt.fleet.flight import FleetConfig, FleetFlight, fleet_config, flown_log
from recon_opt.fleet.log import audit_timing
from recon_opt.fleet.vehicle import FleetVehicle
from recon_opt.mission.general import audit_risk, risk_report
from recon_opt.mission.loop import MissionConfig
from recon_opt.mission.sensing import LOOK_STREAM, SensingAUV
from recon_opt.mission.vehicle import Decided
from recon_opt.models import Cell, Corridor, Knowledge, Phase, ReconInputError, RoundRecord
from recon_opt.models.classes import MinedSeabed
from recon_opt.models.evidence import Look
from recon_opt.models.fleet import Asset, FleetLog
from recon_opt.models.sensor import Sensing
from recon_opt.world.corridors import known_corridor
from recon_opt.world.risk import corridor_risk

__all__ = ["SensingFleetVehicle", "audit_general_fleet", "run_general_fleet_mission"]


class SensingFleetVehicle(SensingAUV, FleetVehicle):
    """A fleet's vehicle whose sonar errs.

    Parameters
    ----------
    truth
        The ground truth: classes and mines.
    sensing
        The sensor, the prior mine densities, ``r*`` and the pass cap.
    asset, start, stop, spacing
        As :class:`~recon_opt.fleet.vehicle.FleetVehicle`'s.
    stream
        The seed sequence of its looks.
    """

    def __init__(
        self,
        truth: MinedSeabed,
        sensing: Sensing,
        asset: Asset,
        start: Cell,
        stop: threading.Event,
        spacing: int,
        stream: Sequence[int],
    ):
        self.start_sensing(truth, sensing, stream)
        self.own: list[Look] = []
        """The looks it made itself, in order."""
        self.heard: dict[str, int] = {}
        """How many of each other vehicle's own looks it has heard."""
        FleetVehicle.__init__(self, truth.seabed, asset, start, stop, spacing)

    def _look(self, cells: Sequence[Cell], decide: Sequence[Cell] | None = None) -> None:
        known = len(self.looks)
        super()._look(cells, decide)
        self.own.extend(self.looks[known:])

    def fly(self, target: Cell, phase: Phase, until: Decided | None = None) -> None:
        """Fly to ``target`` as a fleet's routes were timed: flying to the cell it is over is
        no leg (a pass over it again is flown only to certify a corridor, where the time
        allows)."""
        FleetVehicle.fly(self, target, phase, until)

    def seen_corridor(self) -> Corridor | None:
        """A corridor through cells it has cleared whose risk is within ``r*``, which decides
        the mission as a corridor seen flat does in the two-class world (None if there is
        none; a corridor through cells not yet cleared is phase 3's to certify)."""
        cleared = Knowledge(self.verdicts, self.knowledge.side_m)
        corridor = known_corridor(cleared)
        if corridor is None:
            return None
        risk = corridor_risk(corridor.cells, self.posterior().mine)
        return corridor if risk <= self.sensing.max_risk else None

    def hear(self, vehicles: Sequence[FleetVehicle]) -> None:
        """Learn the looks of ``vehicles`` it has not heard yet, and hold blocked what any of
        them holds blocked."""
        others = [w for w in vehicles if isinstance(w, SensingFleetVehicle) and w is not self]
        new: list[Look] = []
        for w in others:
            name = w.asset.name
            new += w.own[self.heard.get(name, 0) :]
            self.heard[name] = len(w.own)
        self.learn(new)
        for cell in set().union(*(w.held for w in others)) - self.held:
            self.block(cell)


class _GeneralFleetFlight(FleetFlight):
    """A fleet mission whose vehicles' sonar errs."""

    def __init__(
        self,
        truth: MinedSeabed,
        sensing: Sensing,
        fleet: FleetConfig,
        cfg: MissionConfig,
        on_round: Callable[[RoundRecord], None] | None,
        stop: threading.Event,
    ):
        self.truth, self.sensing = truth, sensing
        super().__init__(truth.seabed, fleet, cfg, on_round, stop)

    def _vehicle(self, asset: Asset, start: Cell, k: int) -> FleetVehicle:
        stream = (self.cfg.seed, LOOK_STREAM, k)
        return SensingFleetVehicle(
            self.truth, self.sensing, asset, start, self.stop, self.spacing, stream
        )


def run_general_fleet_mission(
    truth: MinedSeabed,
    sensing: Sensing,
    fleet: FleetConfig,
    config: MissionConfig | None = None,
    on_round: Callable[[RoundRecord], None] | None = None,
    stop: threading.Event | None = None,
) -> FleetLog:
    """Fly a fleet over a general seabed with ``sensing`` and audit every risk it reports;
    otherwise as :func:`~recon_opt.fleet.flight.run_fleet_mission`.

    Examples
    --------
    >>> from recon_opt.models.sensor import Sensor
    >>> from recon_opt.world.terrain import random_mined_seabed
    >>> truth = random_mined_seabed(12, (0.5, 0.2, 0.1, 0.2), 2.0, 3, mine_density=(0.01,) * 4)
    >>> sensing = Sensing(Sensor.default(), (0.01,) * 4)
    >>> log = run_general_fleet_mission(truth, sensing, FleetConfig.identical(2))
    >>> log.outcome.value, log.risk.risk <= 0.05
    ('corridor', True)
    """
    began = time.perf_counter()
    if config is not None and config.search == "paths":
        raise ReconInputError(
            "a fleet whose sonar errs plans its rounds as a team: search 'plan' or 'auto', got "
            "'paths'"
        )
    cfg = fleet_config(config, one_look_decides=False)
    flight = _GeneralFleetFlight(truth, sensing, fleet, cfg, on_round, stop or threading.Event())
    log = flown_log(flight, began)
    decision = flight.decision
    k = decision.vehicle if decision is not None and decision.vehicle is not None else 0
    decider = flight.vehicles[k]
    assert isinstance(decider, SensingFleetVehicle)
    corridor = decision.corridor if decision is not None else None
    log = replace(log, risk=risk_report(decider, truth, sensing, corridor))
    audit_general_fleet(log, truth, k)
    return log


def audit_general_fleet(log: FleetLog, truth: MinedSeabed, decider: int = 0) -> None:
    """Check a general fleet mission: its clock (:func:`~recon_opt.fleet.log.audit_timing`)
    and its risk account as the ``decider``-th vehicle's
    (:func:`~recon_opt.mission.general.audit_risk`)."""
    from recon_opt.mission.audit import AuditError

    audit_timing(log)
    if log.risk is None:
        raise AuditError("a general fleet mission's log has no risk account")
    audit_risk(replace(log.vehicles[decider], risk=log.risk), truth)
