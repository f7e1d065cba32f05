"""The mission in the general world (SPEC §9): the two-class loop flown on the view of a vehicle
whose sonar errs, a corridor accepted only at or below ``r*``, and the audit of every risk.

The loop is :class:`~recon_opt.mission.loop.SingleFlight`'s, on a
:class:`~recon_opt.mission.sensing.SensingAUV`: hypotheses, plans, barrier checks and phase 3
work on the cells it holds cleared, blocked or undecided. Phase 3 flies the candidate, then looks
again at its undecided cells until each is decided, then, while its posterior risk is above
``r*``, at its riskiest cell with passes left under the cap; a cell that is blocked ends the
attempt, and so does a risk that no pass left can bring to ``r*`` (its riskiest cell is then held
blocked). With a perfect sensor and today's mines every step is the two-class mission's.
"""

from __future__ import annotations

import math
import threading
import time
from collections.abc import Callable

import numpy as np

from recon_opt.mission.audit import AuditError
from recon_opt.mission.loop import (
    MissionConfig,
    Phase1Result,
    SingleFlight,
    flight_log,
    run_phase1,
)
from recon_opt.mission.sensing import SensingAUV
from recon_opt.models import (
    DEFAULT_SONAR_RANGE_M,
    Corridor,
    MissionLog,
    Outcome,
    Phase,
    RoundRecord,
)
from recon_opt.models.classes import MinedSeabed
from recon_opt.models.risk_report import RiskReport
from recon_opt.models.sensor import Sensing
from recon_opt.world.hypotheses import DEFAULT_BETA, DEFAULT_LAMBDA
from recon_opt.world.risk import corridor_risk, decide
from recon_opt.world.survey import lawnmower_route

__all__ = [
    "GeneralFlight",
    "audit_risk",
    "is_two_class",
    "risk_report",
    "run_general_mission",
    "run_general_phase1",
]


class GeneralFlight(SingleFlight):
    """One vehicle's mission in the general world: :class:`SingleFlight` on a
    :class:`SensingAUV`, whose corridors are certified at ``r*``."""

    vehicle: SensingAUV

    def __init__(
        self,
        truth: MinedSeabed,
        sensing: Sensing,
        cfg: MissionConfig,
        on_round: Callable[[RoundRecord], None] | None,
        stop: threading.Event,
    ):
        vehicle = SensingAUV(
            truth,
            sensing,
            cfg.endurance_m,
            stop=stop,
            sonar_range_m=cfg.sonar_range_m,
            seed=cfg.seed,
            leg_stop=cfg.leg_stop,
        )
        super().__init__(
            truth.seabed,
            cfg,
            on_round,
            stop,
            vehicle=vehicle,
            one_look_decides=sensing.sensor.is_perfect,
        )
        self.truth, self.sensing = truth, sensing


def is_two_class(truth: MinedSeabed, sensing: Sensing) -> bool:
    """Whether a general mission is the two-class world's (SPEC §9.6): flat and complex cells
    only, a perfect sensor and a mine counted on every complex cell, none elsewhere."""
    classes = set(np.unique(truth.classes).tolist())
    return (
        classes <= {0, 3}
        and sensing.sensor.is_perfect
        and sensing.mine_density[0] == 0.0
        and sensing.mine_density[3] == 1.0
    )


def run_general_phase1(
    truth: MinedSeabed,
    sensing: Sensing,
    lam: float = DEFAULT_LAMBDA,
    beta: float = DEFAULT_BETA,
    sonar_range_m: float = DEFAULT_SONAR_RANGE_M,
    anchor_spacing_m: float | None = None,
    seed: int = 0,
) -> Phase1Result:
    """The lawnmower flown over a general seabed with ``sensing`` (its looks from the stream of
    ``seed``) and the first planning round on the view it leaves (cleared cells are its flat
    ones): :func:`~recon_opt.mission.loop.run_phase1` in the general world."""
    v = SensingAUV(truth, sensing, math.inf, sonar_range_m=sonar_range_m, seed=seed)
    v.fly_route(list(lawnmower_route(truth.n, truth.no_fly))[1:], Phase.SURVEY)
    return run_phase1(truth.seabed, lam, beta, sonar_range_m, anchor_spacing_m, v.knowledge)


def run_general_mission(
    truth: MinedSeabed,
    sensing: Sensing | None = None,
    config: MissionConfig | None = None,
    on_round: Callable[[RoundRecord], None] | None = None,
    stop: threading.Event | None = None,
) -> MissionLog:
    """Fly the mission over a general seabed with ``sensing`` (default: the two-class world's)
    and audit every risk it reports; otherwise as :func:`~recon_opt.mission.loop.run_mission`.

    Examples
    --------
    >>> from recon_opt.models.sensor import Sensor
    >>> from recon_opt.world.terrain import random_mined_seabed
    >>> truth = random_mined_seabed(12, (0.5, 0.2, 0.1, 0.2), 2.0, 3, mine_density=(0.01,) * 4)
    >>> log = run_general_mission(truth, Sensing(Sensor.default(), (0.01,) * 4))
    >>> log.outcome.value, log.risk.risk <= 0.05
    ('corridor', True)
    """
    sensing = sensing or Sensing()
    cfg = config or MissionConfig()
    t0 = time.perf_counter()
    flight = GeneralFlight(truth, sensing, cfg, on_round, stop or threading.Event())
    outcome, confirmed = flight.fly()
    report = risk_report(flight.vehicle, truth, sensing, confirmed)
    log = flight_log(flight, outcome, confirmed, t0, report)
    audit_risk(log, truth)
    return log


def risk_report(
    v: SensingAUV, truth: MinedSeabed, sensing: Sensing, confirmed: Corridor | None
) -> RiskReport:
    """The risk account of a flight of ``v`` over ``truth`` that accepted ``confirmed``."""
    post = v.posterior()
    decision = decide(post, v.evidence, sensing, truth.no_fly)
    contacts = v.evidence.detected
    safest = decision.safest
    missed = 0 if confirmed is None else int(sum(truth.mines[c] for c in confirmed.cells))
    return RiskReport(
        sensing=sensing,
        clear_level=sensing.clear_level(truth.n),
        risk=None if confirmed is None else corridor_risk(confirmed.cells, post.mine),
        safest=() if safest is None else safest.cells,
        safest_risk=None if safest is None else safest.risk,
        best_case_risk=decision.best_case,
        looks=tuple(v.looks),
        knowledge=v.knowledge,
        contacts=int(contacts.sum()),
        mines_detected=int((contacts & truth.mines).sum()),
        missed_mines=missed,
    )


def _risk_by_looks(report: RiskReport, cells: tuple[tuple[int, int], ...], n: int) -> float:
    """The corridor's risk recomputed pass by pass from the log's looks: each cell's joint
    posterior over (class, mine) as the prior times one likelihood factor per look."""
    from recon_opt.models.evidence import Evidence
    from recon_opt.world.posterior import class_prior

    s = report.sensing
    sensor, rho = s.sensor, s.mine_density
    prior = class_prior(Evidence.none(n).with_looks(report.looks), sensor)
    safe = 1.0
    for cell in cells:
        joint = np.array(
            [[prior[cell][i] * (1 - rho[i]), prior[cell][i] * rho[i]] for i in range(4)]
        )
        for look in report.looks:
            if look.cell == cell:
                for i in range(4):
                    p_mine, p_none = sensor.detection[i], sensor.false_alarm[i]
                    joint[i] *= sensor.confusion[i, look.reading]
                    joint[i, 1] *= p_mine if look.detected else 1 - p_mine
                    joint[i, 0] *= p_none if look.detected else 1 - p_none
        safe *= 1 - joint[:, 1].sum() / joint.sum()
    return 1 - safe


def audit_risk(log: MissionLog, truth: MinedSeabed) -> None:
    """Check a general mission's risk account; raise :class:`AuditError` if it is wrong.

    An accepted corridor joins the sides through cells every one of which was seen, none with
    a reported mine, and its risk, recomputed pass by pass from the looks, is the one reported
    and at most ``r*``. "No corridor" needs the blocked cells of the final view to separate the
    sides. With a perfect sensor and today's mines, the two-class audit holds as well.
    """
    from recon_opt.mission.audit import audit
    from recon_opt.world.corridors import no_passage_proven

    report = log.risk
    if report is None:
        raise AuditError("a general mission's log has no risk account")
    s = report.sensing
    if is_two_class(truth, s):
        audit(log, truth.seabed)
    if log.outcome is Outcome.CORRIDOR:
        cells = log.corridor_cells
        if not log.corridor or {log.corridor[0][1], log.corridor[-1][1]} != {0, truth.n - 1}:
            raise AuditError(f"the accepted corridor does not join the sides: {log.corridor}")
        seen = {look.cell for look in report.looks}
        contacts = {look.cell for look in report.looks if look.detected}
        if bad := sorted(c for c in cells if c not in seen or c in contacts):
            raise AuditError(f"the accepted corridor has cells unseen or with a contact: {bad[:5]}")
        again = _risk_by_looks(report, cells, truth.n)
        if report.risk is None or not math.isclose(again, report.risk, rel_tol=1e-9, abs_tol=1e-12):
            raise AuditError(f"the corridor's risk is {again!r}, reported {report.risk!r}")
        if again > s.max_risk + 1e-12:
            raise AuditError(
                f"the accepted corridor's risk {again:.4g} is above r* = {s.max_risk:g}"
            )
    elif log.outcome is Outcome.NO_PASSAGE and not no_passage_proven(report.knowledge):
        raise AuditError(
            "no corridor was reported, but the blocked cells do not separate the sides"
        )
