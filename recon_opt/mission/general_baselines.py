"""The baselines in the general world (SPEC §9.6): full coverage and SeeByte's pattern flown
with the mission's sonar until every cell is decided, then the safest corridor; and the oracle,
which knows classes and mines and flies only the looks that certify its corridor.

- **full** and **seebyte** fly their pattern (:mod:`recon_opt.mission.baselines`), then the cells
  still undecided nearest first, one more pass each, until every cell is cleared or blocked
  (the area's class posteriors confident, as the pass cap decides every cell); then the safest
  corridor on what is known, flown from its nearer end and certified at ``r*`` as phase 3 does
  (:meth:`~recon_opt.mission.sensing.SensingAUV.certifies`), the next safest if a look blocks it,
  and "no corridor" once none is left.
- **oracle** flies the lawnmower (as the two-class oracle does), then the chain of cells without
  a mine that is cheapest to certify from where it is: the approach to the chain's nearer end,
  each cell's length, and two more for each pass beyond the traverse that quiet readings of its
  true class need to clear it on top of the passes it has had; the chain is flown and certified
  with the sonar's real readings, and when a reading blocks a cell, the next. Its readings are
  random, so it is near the limit, not a bound; it is not audited (it knows the truth).
"""

from __future__ import annotations

import math
import time

import numpy as np
from numpy.typing import NDArray

from recon_opt.mission.baselines import fly_pattern
from recon_opt.mission.general import audit_risk, risk_report
from recon_opt.mission.sensing import SensingAUV
from recon_opt.mission.vehicle import EnduranceSpentError
from recon_opt.models import (
    DEFAULT_SONAR_RANGE_M,
    Cell,
    CellState,
    Corridor,
    MissionLog,
    Outcome,
    Phase,
    ReconInputError,
)
from recon_opt.models.classes import N_CLASSES, MinedSeabed, SeabedClass
from recon_opt.models.evidence import Evidence, Look
from recon_opt.models.fleet import DEFAULT_ENDURANCE_M
from recon_opt.models.sensor import Sensing
from recon_opt.world.corridors import corners
from recon_opt.world.posterior import posterior
from recon_opt.world.risk import cheapest_chain, safest_corridor
from recon_opt.world.survey import check_phase1, phase1_route, route_length_m

__all__ = ["GENERAL_BASELINES", "passes_to_clear", "run_general_baseline"]

GENERAL_BASELINES = ("full", "seebyte", "oracle")


def passes_to_clear(sensing: Sensing, n: int) -> list[float]:
    """Per class, the passes that quiet readings of that class need to bring a cell's mine
    chance to the clear level from a uniform class prior (infinite beyond the pass cap, or
    where quiet passes cannot happen: a mine certain and certainly reported)."""
    tau = sensing.clear_level(n)
    prior = np.full((3, 3, N_CLASSES), 1.0 / N_CLASSES)
    out = []
    for cls in SeabedClass:
        ev, needed = Evidence.none(3), math.inf
        for k in range(1, sensing.pass_cap + 1):
            ev = ev.with_looks([Look((1, 1), cls, False)])
            try:
                mine = posterior(ev, sensing.sensor, sensing.mine_density, prior).mine[1, 1]
            except ReconInputError:  # quiet passes are impossible there: never cleared
                break
            if mine <= tau:
                needed = float(k)
                break
        out.append(needed)
    return out


def _fly_chain(v: SensingAUV, chain: tuple[Cell, ...]) -> bool:
    """Fly a chain of cells from its nearer end and certify it."""
    cells = list(chain)
    if math.dist(v.pos, cells[-1]) < math.dist(v.pos, cells[0]):
        cells.reverse()
    v.fly_route(corners(cells), Phase.CONFIRM)
    return v.certifies(chain)


def _corridor(chain: tuple[Cell, ...], v: SensingAUV) -> Corridor:
    verts = tuple(corners(list(chain)))  # a chain runs from column 0
    flat = float(np.mean([v.knowledge.at(c) is CellState.FLAT for c in chain]))
    return Corridor(verts, tuple(sorted(chain)), flat, route_length_m(list(chain), v.truth.cell_m))


def _safest_flown(v: SensingAUV) -> tuple[Outcome, tuple[Cell, ...] | None]:
    """The safest corridor through cells not blocked, flown and certified; the next while a
    look blocks one; no corridor when none is left."""
    while True:
        safest = safest_corridor(v.posterior().mine, v.knowledge.known_complex, v.evidence.seen)
        if safest is None:
            return Outcome.NO_PASSAGE, None
        if _fly_chain(v, safest.cells):
            return Outcome.CORRIDOR, safest.cells


def _oracle_chain(v: SensingAUV, clear: NDArray[np.float64]) -> tuple[Cell, ...] | None:
    """The chain without a mine cheapest to certify from where the vehicle is: the approach to
    its nearer end, each cell's length, and two lengths for each pass beyond the traverse that
    quiet readings of its true class need on top of the passes it has had (``clear``: the
    passes each class needs); None if every chain meets a mine or a blocked cell."""
    truth, known = v.truth, v.knowledge
    more = np.maximum(clear[truth.classes] - v.evidence.passes, 1.0)
    cost = (2 * more - 1) * truth.cell_m
    cost = np.where(known.known_flat, truth.cell_m, cost)
    cost = np.where(truth.mines | known.known_complex, math.inf, cost)
    rows = np.arange(truth.n)
    best: tuple[float, tuple[Cell, ...]] | None = None
    for flip in (False, True):
        grid = cost[:, ::-1] if flip else cost
        end = truth.n - 1 if flip else 0
        entry = np.hypot(rows - v.pos[0], end - v.pos[1]) * truth.cell_m
        chain = cheapest_chain(grid, entry)
        if chain is None:
            continue
        if flip:
            chain = tuple((r, truth.n - 1 - c) for r, c in reversed(chain))
        start = chain[-1] if flip else chain[0]
        total = float(sum(cost[c] for c in chain)) + float(entry[start[0]])
        if best is None or total < best[0]:
            best = (total, chain)
    return None if best is None else best[1]


def _oracle_flown(
    v: SensingAUV, clear: NDArray[np.float64]
) -> tuple[Outcome, tuple[Cell, ...] | None]:
    """:func:`_oracle_chain`, flown and certified; the next while a reading blocks a cell."""
    while (chain := _oracle_chain(v, clear)) is not None:
        if _fly_chain(v, chain):
            return Outcome.CORRIDOR, chain
    return Outcome.NO_PASSAGE, None


def _survey_until_decided(v: SensingAUV, kind: str) -> None:
    fly_pattern(v, kind)
    while (undecided := np.argwhere(v.verdicts == CellState.UNKNOWN)).size:
        left = [(int(r), int(c)) for r, c in undecided]
        v.fly(min(left, key=lambda c: (math.dist(c, v.pos), c)), Phase.COVERAGE)


def run_general_baseline(
    truth: MinedSeabed,
    sensing: Sensing,
    kind: str,
    endurance_m: float = DEFAULT_ENDURANCE_M,
    sonar_range_m: float = DEFAULT_SONAR_RANGE_M,
    seed: int = 0,
    phase1: str = "lawnmower",
) -> MissionLog:
    """The baseline ``kind`` (one of :data:`GENERAL_BASELINES`) over a general seabed; its
    looks drawn from the stream of ``seed``; the oracle flies ``phase1`` first
    (:data:`~recon_opt.world.survey.PHASE1S`). Full coverage and SeeByte are audited as a
    mission is.

    Examples
    --------
    >>> from recon_opt.models.sensor import Sensor
    >>> from recon_opt.world.terrain import random_mined_seabed
    >>> truth = random_mined_seabed(10, (0.5, 0.2, 0.1, 0.2), 2.0, 1, mine_density=(0.02,) * 4)
    >>> sensing = Sensing(Sensor.default(), (0.02,) * 4)
    >>> [run_general_baseline(truth, sensing, k).outcome.value for k in GENERAL_BASELINES]
    ['corridor', 'corridor', 'corridor']
    """
    check_phase1(phase1)
    if kind not in GENERAL_BASELINES:
        names = ", ".join(GENERAL_BASELINES)
        raise ReconInputError(f"baseline must be one of {names} in the general world, got {kind!r}")
    t0 = time.perf_counter()
    v = SensingAUV(truth, sensing, endurance_m, sonar_range_m=sonar_range_m, seed=seed)
    chain: tuple[Cell, ...] | None = None
    try:
        if kind == "oracle":
            v.fly_route(list(phase1_route(truth.n, truth.no_fly, phase1))[1:], Phase.SURVEY)
            clear = np.array(passes_to_clear(sensing, truth.n))
            outcome, chain = _oracle_flown(v, clear)
        else:
            _survey_until_decided(v, kind)
            outcome, chain = _safest_flown(v)
    except EnduranceSpentError:
        outcome = Outcome.ENDURANCE
    corridor = None if chain is None else _corridor(chain, v)
    log = MissionLog(
        method=kind,
        flown_phase1=phase1 if kind == "oracle" else None,
        n=truth.n,
        side_m=truth.side_m,
        legs=tuple(v.legs),
        rounds=(),
        replans=(),
        outcome=outcome,
        corridor=corridor.vertices if corridor else (),
        corridor_cells=corridor.cells if corridor else (),
        corridor_length_m=corridor.length_m if corridor else 0.0,
        observed_fraction=v.knowledge.observed_fraction,
        sonar_range_m=v.swath.range_m,
        wall_time_s=time.perf_counter() - t0,
        risk=risk_report(v, truth, sensing, corridor),
    )
    if kind != "oracle":
        audit_risk(log, truth)
    return log
