"""The baselines a mission is compared with (SPEC §7): full coverage, SeeByte, the oracle, and
the certifying oracle (:mod:`recon_opt.mission.certify`)."""

from __future__ import annotations

import math
import time

import numpy as np

from recon_opt.mission.audit import audit
from recon_opt.mission.certify import certify
from recon_opt.mission.vehicle import AUV, EnduranceSpentError
from recon_opt.models import (
    DEFAULT_SONAR_RANGE_M,
    Cell,
    MissionLog,
    Outcome,
    Phase,
    ReconInputError,
    Seabed,
)
from recon_opt.models.fleet import DEFAULT_ENDURANCE_M
from recon_opt.world.corridors import corners, known_corridor, shortest_corridor
from recon_opt.world.survey import cells_along, check_phase1, phase1_route, route_length_m
from recon_opt.world.swath import Swath

__all__ = [
    "BASELINES",
    "boustrophedon_route",
    "coverage_rows",
    "fly_pattern",
    "run_baseline",
    "seebyte_lanes",
]

BASELINES = ("full", "seebyte", "oracle", "certify")


def coverage_rows(swath: Swath) -> list[int]:
    """The rows full coverage flies: the swath's centre lines side by side (the first half a
    swath from the north edge, each a swath below the last) as far as the area goes, each on
    the row nearest to it, and any row they leave unobserved.

    With 100 m cells and the 50 m sonar, every row.

    Examples
    --------
    >>> coverage_rows(Swath(20, 100.0))[:4], len(coverage_rows(Swath(20, 100.0)))
    ([0, 1, 2, 3], 20)
    >>> coverage_rows(Swath(50, 40.0))[:6], len(coverage_rows(Swath(50, 40.0)))
    ([1, 3, 6, 8, 11, 13], 20)
    """
    n, side = swath.n, swath.n * swath.cell_m
    lines = (swath.range_m + swath.width_m * k for k in range(math.ceil(side / swath.width_m)))
    rows = sorted({min(n - 1, math.floor(y / swath.cell_m)) for y in lines})
    seen = {r for row in rows for r, _ in swath.leg((row, 0), (row, n - 1))}
    return sorted({*rows, *(r for r in range(n) if r not in seen)})


def boustrophedon_route(swath: Swath) -> list[Cell]:
    """Full coverage: the rows of :func:`coverage_rows` in turn, alternating direction."""
    route: list[Cell] = []
    last = swath.n - 1
    for k, r in enumerate(coverage_rows(swath)):
        row = [(r, 0), (r, last)]
        route.extend(row if k % 2 == 0 else row[::-1])
    return route


def seebyte_lanes(swath: Swath) -> list[list[Cell]]:
    """Diagonal lanes of the SeeByte scheme, in flying order: d1, d2, then both shifted by
    the width of what a diagonal observes (three cells with 100 m cells)."""
    n = swath.n
    step = 1 + 2 * max(abs(c - r) for r, c in swath.leg((0, 0), (n - 1, n - 1)))
    lanes: list[list[Cell]] = []
    for k in sorted(range(-(n - 1), n, step), key=lambda k: (abs(k), -k)):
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


def fly_pattern(v: AUV, kind: str, phase1: str = "lawnmower") -> None:
    """What the baseline ``kind`` flies before its corridor: every row a swath apart (full),
    SeeByte's lanes then any cell left unseen (seebyte), or ``phase1`` (oracle: the lawnmower,
    or nothing)."""
    if kind == "full":
        v.fly_route(boustrophedon_route(v.swath), Phase.COVERAGE)
    elif kind == "seebyte":
        for lane in seebyte_lanes(v.swath):
            if not v.knowledge.unknown_mask.any():
                break
            cover = set(cells_along(lane, v.swath))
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
        v.fly_route(list(phase1_route(v.seabed.n, v.seabed.no_fly, phase1))[1:], Phase.SURVEY)


def run_baseline(
    seabed: Seabed,
    kind: str,
    endurance_m: float = DEFAULT_ENDURANCE_M,
    sonar_range_m: float = DEFAULT_SONAR_RANGE_M,
    phase1: str = "lawnmower",
) -> MissionLog:
    """A baseline mission: ``full`` (boustrophedon), ``seebyte`` (diagonal / side / diagonal)
    or ``oracle`` (knows the seabed), each followed by the shortest flat corridor, or
    ``certify`` (knows the seabed, observes a proof), with a sonar of ``sonar_range_m``
    metres each side; the two oracles fly ``phase1`` first (the lawnmower, or nothing: the
    limits of a mission that flies the same, :class:`~recon_opt.mission.loop.MissionConfig`).

    Full coverage flies rows a swath apart (:func:`coverage_rows`; every row with 100 m
    cells).  SeeByte's scheme (paper §1, Figure 2) is
    read as: fly diagonal d1, a leg to the next lane along the side, diagonal
    d2, and so on with lanes shifted by the width of what a diagonal observes (its
    supercover is three cells wide), skipping lanes with nothing new; cells the lanes
    left unseen are then visited nearest first, until every cell is
    classified.  Both then fly from where they are to the nearer end of
    the shortest flat corridor (fewest cells, 4-connected) and along it.  The
    oracle flies the lawnmower, then the corridor: nearly a lower bound, not a
    competitor (a mission that confirms a corridor with a shorter approach can
    fly a little less).  Without a corridor, full and SeeByte end with "no passage"
    once all is classified; the oracle after the lawnmower.  The certifying oracle flies the
    lawnmower, then the route of :func:`~recon_opt.mission.certify.certify`, which observes
    a flat corridor or a barrier of complex cells: its log reports that corridor, and "no
    passage" once the barrier is observed.
    """
    if kind not in BASELINES:
        raise ReconInputError(f"baseline must be one of {', '.join(BASELINES)}, got {kind!r}")
    check_phase1(phase1)
    if kind == "certify":
        return _certified(seabed, endurance_m, sonar_range_m, phase1)
    t0 = time.perf_counter()
    n = seabed.n
    v = AUV(seabed, endurance_m, sonar_range_m=sonar_range_m)
    outcome = Outcome.ENDURANCE
    corridor = shortest_corridor(seabed.flat, seabed.cell_m)
    try:
        fly_pattern(v, kind, phase1)
        if corridor is None:
            outcome = Outcome.NO_PASSAGE
        else:
            verts = list(corridor.vertices)
            if math.dist(v.pos, verts[-1]) < math.dist(v.pos, verts[0]):
                verts.reverse()
            v.fly_route(corners(verts), Phase.CONFIRM)
            outcome = Outcome.CORRIDOR
    except EnduranceSpentError:
        outcome = Outcome.ENDURANCE
    known = known_corridor(v.knowledge) if outcome is Outcome.CORRIDOR else None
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
        known_corridor=known.vertices if known else (),
        known_corridor_length_m=known.length_m if known else 0.0,
        sonar_range_m=v.swath.range_m,
        wall_time_s=time.perf_counter() - t0,
        flown_phase1=phase1 if kind == "oracle" else None,
    )
    if kind != "oracle":
        audit(log, seabed)
    return log


def _certified(seabed: Seabed, endurance_m: float, sonar_range_m: float, phase1: str) -> MissionLog:
    """The certifying oracle's mission: ``phase1``, then the route that observes a
    certificate (:func:`~recon_opt.mission.certify.certify`), audited."""
    t0 = time.perf_counter()
    found = certify(seabed, sonar_range_m, phase1)
    v = AUV(seabed, endurance_m, sonar_range_m=sonar_range_m)
    corridor = found.kind == "corridor"
    try:
        fly_pattern(v, "oracle", phase1)
        v.fly_route(list(found.route[1:]), Phase.CONFIRM)
        outcome = Outcome.CORRIDOR if corridor else Outcome.NO_PASSAGE
    except EnduranceSpentError:
        outcome = Outcome.ENDURANCE
    cells = list(found.cells) if corridor and outcome is Outcome.CORRIDOR else []
    known = known_corridor(v.knowledge) if cells else None
    log = MissionLog(
        method="certify",
        flown_phase1=phase1,
        n=seabed.n,
        side_m=seabed.side_m,
        legs=tuple(v.legs),
        rounds=(),
        replans=(),
        outcome=outcome,
        corridor=tuple(corners(cells)),
        corridor_cells=tuple(sorted(set(cells))),
        corridor_length_m=route_length_m(cells, seabed.cell_m),
        observed_fraction=v.knowledge.observed_fraction,
        known_corridor=known.vertices if known else (),
        known_corridor_length_m=known.length_m if known else 0.0,
        sonar_range_m=v.swath.range_m,
        wall_time_s=time.perf_counter() - t0,
    )
    audit(log, seabed)
    return log
