"""The certifying oracle: its route observes a certificate and its bound is below every route.

What a route observes and whether it proves the outcome are recomputed here by code of their
own (an exact rational segment–square test, a centre-to-segment distance, breadth-first
searches), and the bound is compared with a brute force over every route of a few legs
between cell centres on small grids.
"""

from __future__ import annotations

import itertools
import math
from collections import deque
from fractions import Fraction
from functools import cache

import numpy as np
import pytest

from recon_opt.mission.baselines import run_baseline
from recon_opt.mission.certify import Certificate, certify
from recon_opt.models import Outcome, ReconInputError, Seabed
from recon_opt.world.seabed import random_seabed, seabed_from_ascii
from recon_opt.world.survey import lawnmower_route

Cell = tuple[int, int]

HAND_MAPS = {
    "a straight row": ".#...\n.....\n.#.#.\n.#.#.\n.#.#.",
    "a bend": "##...\n.#.#.\n.#.#.\n...#.\n####.",
    "a barrier down the middle": "..#..\n..#..\n.#...\n.#...\n..#..",
    "a diagonal barrier": "#....\n.#...\n..#..\n...#.\n....#",
    "a long way round": ".....\n####.\n.....\n.####\n.....",
}


def _meets_square(p: Cell, q: Cell, cell: Cell) -> bool:
    """Whether the segment ``p``–``q`` meets the closed square of ``cell`` (Liang–Barsky
    clipping in rationals)."""
    lo, hi = Fraction(0), Fraction(1)
    for a, b, centre in ((p[0], q[0], cell[0]), (p[1], q[1], cell[1])):
        d = b - a
        for bound, sign in ((Fraction(2 * centre - 1, 2), -1), (Fraction(2 * centre + 1, 2), 1)):
            # inside: sign * (a + t d) <= sign * bound
            num, den = sign * (bound - a), sign * d
            if den == 0:
                if num < 0:
                    return False
            elif den > 0:
                hi = min(hi, num / den)
            else:
                lo = max(lo, num / den)
    return lo <= hi


def _centre_within(p: Cell, q: Cell, cell: Cell, reach: float) -> bool:
    """Whether the centre of ``cell`` lies within ``reach`` cells of the segment ``p``–``q``."""
    px, py, qx, qy, cx, cy = *p, *q, *cell
    dx, dy = qx - px, qy - py
    t = 0.0 if dx == dy == 0 else ((cx - px) * dx + (cy - py) * dy) / (dx * dx + dy * dy)
    t = min(1.0, max(0.0, t))
    return math.hypot(px + t * dx - cx, py + t * dy - cy) <= reach * (1 + 1e-9)


@cache
def _leg(p: Cell, q: Cell, n: int, reach: float) -> frozenset[Cell]:
    return frozenset(
        c
        for c in itertools.product(range(n), repeat=2)
        if _meets_square(p, q, c) or _centre_within(p, q, c, reach)
    )


def _seen(route: list[Cell], n: int, reach: float) -> set[Cell]:
    seen = set(_leg(route[0], route[0], n, reach))
    for p, q in itertools.pairwise(route):
        seen |= _leg(p, q, n, reach)
    return seen


def _joins(cells: set[Cell], n: int, eight: bool, rows: bool) -> bool:
    """Whether ``cells`` join side 0 to side n − 1 (columns, or rows with ``rows``)."""
    steps = [(dr, dc) for dr in (-1, 0, 1) for dc in (-1, 0, 1) if (dr, dc) != (0, 0)]
    steps = steps if eight else [(-1, 0), (1, 0), (0, -1), (0, 1)]
    axis = 0 if rows else 1
    queue = deque(c for c in cells if c[axis] == 0)
    seen = set(queue)
    while queue:
        cell = queue.popleft()
        if cell[axis] == n - 1:
            return True
        for dr, dc in steps:
            nb = (cell[0] + dr, cell[1] + dc)
            if nb in cells and nb not in seen:
                seen.add(nb)
                queue.append(nb)
    return False


def _proves(seabed: Seabed, seen: set[Cell]) -> bool:
    """Whether the observed cells prove the truth: known flat cells 4-join the columns, or
    the cells not known complex do not."""
    n, flat = seabed.n, seabed.flat
    if _joins({c for c in itertools.product(range(n), repeat=2) if flat[c]}, n, False, False):
        return _joins({c for c in seen if flat[c]}, n, False, False)
    open_cells = {c for c in itertools.product(range(n), repeat=2) if flat[c] or c not in seen}
    return not _joins(open_cells, n, False, False)


def _lawnmower_seen(n: int, reach: float) -> set[Cell]:
    return _seen(list(lawnmower_route(n)), n, reach)


def _brute_force(seabed: Seabed, reach: float, legs: int) -> float:
    """The shortest route of at most ``legs`` legs between centres from the lawnmower's end
    that, with the lawnmower, proves the truth (in cells; inf if none)."""
    n = seabed.n
    start = lawnmower_route(n)[-1]
    base = _lawnmower_seen(n, reach)
    if _proves(seabed, base):
        return 0.0
    points = list(itertools.product(range(n), repeat=2))
    best = math.inf
    for k in range(1, legs + 1):
        for rest in itertools.product(points, repeat=k):
            route = [start, *rest]
            length = sum(math.dist(p, q) for p, q in itertools.pairwise(route))
            if length < best - 1e-9 and _proves(seabed, base | _seen(route, n, reach)):
                best = length
    return best


def _check(seabed: Seabed, found: Certificate, reach: float) -> None:
    """The route starts at the lawnmower's end, proves the truth with the lawnmower, and its
    length and the bound are in order."""
    n, cell_m = seabed.n, seabed.cell_m
    assert found.route[0] == lawnmower_route(n)[-1]
    route = list(found.route)
    assert _proves(seabed, _lawnmower_seen(n, reach) | _seen(route, n, reach))
    length = sum(math.dist(p, q) for p, q in itertools.pairwise(route)) * cell_m
    assert found.route_m == pytest.approx(length)
    assert 0.0 <= found.bound_m <= found.route_m + 1e-6


def _small_seabeds() -> list[tuple[str, Seabed]]:
    out = [(name, seabed_from_ascii(text, side_m=500.0)) for name, text in HAND_MAPS.items()]
    for seed in range(12):
        n = 5 if seed < 8 else 6
        out.append((f"random {n}x{n} seed {seed}", random_seabed(n, 0.55, 1.0, seed, 100.0 * n)))
    return out


@pytest.mark.parametrize(("name", "seabed"), _small_seabeds(), ids=lambda x: str(x)[:30])
def test_the_bound_is_below_every_route_of_three_legs(name: str, seabed: Seabed) -> None:
    """On 5 × 5 and 6 × 6 seabeds of 100 m cells: the route proves the truth, and the bound
    is at most the shortest route of up to three legs that does (which is at least it)."""
    found = certify(seabed)
    _check(seabed, found, 0.5)
    best = _brute_force(seabed, 0.5, 3) * seabed.cell_m
    assert found.bound_m <= best + 1e-6, name
    if found.exact:
        assert best >= found.route_m - 1e-6


@pytest.mark.parametrize("seed", range(6))
def test_the_bound_holds_with_a_swath_wider_than_a_cell(seed: int) -> None:
    """With 50 m cells and the 50 m sonar (a leg observes three cells across), on 5 × 5
    seabeds: the same checks, routes of up to two legs."""
    seabed = random_seabed(5, 0.55, 1.0, seed, 250.0)
    found = certify(seabed, 50.0)
    _check(seabed, found, 1.0)
    assert found.bound_m <= _brute_force(seabed, 1.0, 2) * seabed.cell_m + 1e-6


def test_seven_by_seven_seabeds_against_routes_of_two_legs() -> None:
    """7 × 7 seabeds: the bound is at most the shortest proving route of up to two legs."""
    for seed in range(3):
        seabed = random_seabed(7, 0.6, 1.5, seed, 700.0)
        found = certify(seabed)
        _check(seabed, found, 0.5)
        assert found.bound_m <= _brute_force(seabed, 0.5, 2) * seabed.cell_m + 1e-6


@pytest.mark.parametrize("seed", range(10))
def test_the_certifying_baseline_flies_the_route(seed: int) -> None:
    """``run_baseline(..., "certify")``: the lawnmower and the route, the truth's outcome,
    what its legs observed proves it, and its distance is the certificate's."""
    seabed = random_seabed(20, 0.55, 2.0, seed)
    found = certify(seabed)
    log = run_baseline(seabed, "certify")
    assert log.method == "certify"
    assert log.distance_m == pytest.approx(found.distance_m)
    assert log.distance_m >= found.bound_distance_m - 1e-6
    assert log.outcome is (Outcome.CORRIDOR if found.kind == "corridor" else Outcome.NO_PASSAGE)
    seen = {c for leg in log.legs for c in leg.observed} | {(0, 0)}
    assert _proves(seabed, seen)
    _check(seabed, found, 0.5)


def test_a_certificate_the_lawnmower_observed_costs_nothing() -> None:
    """A flat corridor along the lawnmower's track, or a complex middle column: nothing to
    fly."""
    corridor = seabed_from_ascii("##...\n##.##\n##.##\n##.##\n...##", side_m=500.0)
    barrier = seabed_from_ascii("..#..\n..#..\n..#..\n..#..\n..#..", side_m=500.0)
    for seabed, kind in ((corridor, "corridor"), (barrier, "barrier")):
        found = certify(seabed)
        assert (found.kind, found.route_m, found.bound_m, found.exact) == (kind, 0.0, 0.0, True)
        assert found.route == (lawnmower_route(5)[-1],)


def test_a_straight_row_is_proven_optimal_or_near() -> None:
    """One flat row across a complex 20 × 20 seabed: the route sweeps it (up to the row's
    right end, along it to column 1), and the bound is within 1.6 cells of it (the slack of
    touching a cell's edge at each end instead of flying to its centre)."""
    grid = np.zeros((20, 20), dtype=bool)
    grid[10, :] = True
    from recon_opt.world.seabed import seabed_from_array

    found = certify(seabed_from_array(grid))
    assert found.kind == "corridor"
    assert found.route_m == pytest.approx(100 * (math.hypot(9, 1) + 17))
    assert found.route_m - found.bound_m <= 160.0


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"sonar_range_m": 0.0}, "sonar range must be a finite number"),
        ({"sonar_range_m": -5.0}, "sonar range must be a finite number"),
        ({"sonar_range_m": math.nan}, "sonar range must be a finite number"),
        ({"sonar_range_m": True}, "sonar range must be a finite number"),
        ({"sonar_range_m": "50"}, "sonar range must be a finite number"),
    ],
)
def test_bad_sonar_ranges_are_refused(kwargs: dict[str, object], message: str) -> None:
    with pytest.raises(ReconInputError, match=message):
        certify(random_seabed(8, 0.5, 2.0, 0), **kwargs)  # type: ignore[arg-type]


@pytest.mark.parametrize("kind", ["certified", "Certify", "", "oracle+certify"])
def test_unknown_baselines_are_refused(kind: str) -> None:
    with pytest.raises(ReconInputError, match="baseline must be one of"):
        run_baseline(random_seabed(8, 0.5, 2.0, 0), kind)
