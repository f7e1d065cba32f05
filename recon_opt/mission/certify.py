"""The certifying oracle: the shortest flight, after the lawnmower, that observes a proof.

The oracle of :mod:`recon_opt.mission.baselines` knows the truth and flies to the corridor of
fewest cells; without a corridor it stops after the lawnmower, having observed no proof.
This oracle must still *observe* a certificate, as every mission must:

- with a corridor, every cell of some flat corridor (a 4-connected path of flat cells from
  column 0 to column n − 1);
- without, a barrier: complex cells that, known complex, leave no 4-connected passage through
  the other cells (by the duality of 4- and 8-connectivity on a square grid, an 8-connected
  path of complex cells from row 0 to row n − 1).

Both are *certificate paths*: a path in the graph of the cells of one kind (flat cells,
4-adjacent, from column 0 to column n − 1; or complex cells, 8-adjacent, from row 0 to row
n − 1).  After the lawnmower the vehicle is at its end, ``p0``, and knows what the lawnmower
observed; a route is a polyline through cell centres from ``p0`` and observes what
:class:`~recon_opt.world.swath.Swath` says each leg observes.

:func:`certify` returns a route that observes a certificate (its length is an upper bound on
the shortest such route) and a lower bound on the length of *any* such route.

**The bound.**  A leg observes a cell ``c`` only if its segment meets the cell's *region*
``O(c)``: its closed square, together with the closed disc of the sonar's range about its
centre (the supercover is the set of squares the segment meets; the rest of the swath the
centres within range).  Let ``d0(c)`` be the distance from ``p0`` to ``O(c)`` and ``d(a, b)``
the distance between ``O(a)`` and ``O(b)``.  A route that observes cells ``x₁, …, x_k``, in the
order it first meets their regions, is at least ``d0(x₁) + d(x₁, x₂) + … + d(x_{k−1}, x_k)``
long: the piece from ``p0`` to the first meeting point is at least ``d0(x₁)`` and the piece
between two meeting points at least the distance between the regions.  So a route observing
cells ``a``, ``b`` and ``c`` is at least ``g(a, b, c)``, the least of these sums over the six
orders, and at least ``d0(c)``.

Take any route that observes a certificate path ``P`` that the lawnmower had not already
observed whole.  Let ``a`` be the first cell of ``P`` the lawnmower left unknown and ``b`` the
last.  Then ``a`` is a *source frontier* cell: unknown after the lawnmower, of the
certificate's kind, and on the source side or adjacent to a cell of that kind known after the
lawnmower and joined to the source side through such known cells (the part of ``P`` before
``a``); likewise ``b`` on the sink side; and the part of ``P`` from ``a`` to ``b`` is a path in
the certificate graph.  Every unknown cell ``c`` of that part is observed by the route, so
the route is at least ``w_ab(c) = max(g(a, b, c), d0(c))`` long, for every such ``c``; hence
at least

    ``V(a, b) = max(g2(a, b), min over paths a → b of max over their unknown cells of w_ab)``

with ``g2(a, b) = max(d(a, b) + min(d0(a), d0(b)), d0(a), d0(b))`` (the two-cell case).  The
inner minimum is a bottleneck shortest path.  The route is therefore at least the least
``V(a, b)`` over source-frontier ``a`` and sink-frontier ``b`` in one component of the
certificate graph, which is the bound.  ``g2 ≤ V``, so the pairs are taken in increasing
``g2`` and the search stops once ``g2`` reaches the least ``V`` found; when a budget of
pairs runs out first, the least ``g2`` not yet taken still bounds every pair left, and the
bound is the smaller of it and the least ``V``.  The regions are exact sets of the plane and
the route's vertices could be anywhere, so the bound also holds for routes whose turning
points are not cell centres; it is below the route by the slack of touching a region's
edge instead of flying to a centre, about half a cell at each end of a sweep.

**The route.**  For a few candidate certificate paths (the cheapest paths in the
certificate graph with a cost per unknown cell of ``1 + λ·d0``, and the path of the pair
that gives the bound), the unknown cells in path order are flown from the end nearer
``p0``: each leg goes to the farthest pending cell such that the leg observes every pending
cell up to it; the route is then shortened by dropping turning points and moving them to
neighbouring centres while it still observes them all.  The shortest route of the
candidates is kept, and checked: what its legs observe, added to what the lawnmower
observed, must prove the outcome (:func:`~recon_opt.world.corridors.connects_sides`).

Phase 1 is the lawnmower unless the mission flies none (``phase1="none"``,
:data:`~recon_opt.world.survey.PHASE1S`); read "the lawnmower" above as that phase 1: the
proof uses nothing of it but its end ``p0`` and what it observed, which are then the launch
cell and what is in view of it.
"""

from __future__ import annotations

import heapq
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from recon_opt.mission.vehicle import AUV
from recon_opt.models import (
    DEFAULT_SONAR_RANGE_M,
    Cell,
    Knowledge,
    Phase,
    ReconInputError,
    Seabed,
)
from recon_opt.world.corridors import connects_sides
from recon_opt.world.survey import cells_along, phase1_route, route_length_m
from recon_opt.world.swath import Swath

__all__ = ["PAIR_BUDGET", "Certificate", "certificate_holds", "certify"]

PAIR_BUDGET = 400
"""How many frontier pairs the bound's bottleneck search evaluates at most; past it the
bound is the least two-cell bound of the pairs left (still valid, possibly lower)."""

_TOLERANCE = 1e-9
_LAMBDAS = (0.0, 0.1, 0.3, 1.0)
"""The weights on the distance from the start in the candidate paths' cost per unknown cell."""
_FOUR = ((-1, 0), (1, 0), (0, -1), (0, 1))
_EIGHT = tuple((dr, dc) for dr in (-1, 0, 1) for dc in (-1, 0, 1) if (dr, dc) != (0, 0))


@dataclass(frozen=True, slots=True)
class Certificate:
    """What the certifying oracle flies after phase 1, and the bound it proves.

    Parameters
    ----------
    kind
        ``corridor`` (every cell of a flat corridor observed) or ``barrier`` (a barrier of
        complex cells observed).
    cells
        The certificate path whose unknown cells the route observes: a flat corridor's cells
        from column 0 to column n − 1, or a barrier's complex cells from row 0 to row n − 1.
    route
        The route's turning points, from phase 1's end (its first point) on; that end alone
        when phase 1 observed a certificate already.
    route_m
        The route's length in metres: an upper bound on the shortest route that observes a
        certificate.
    bound_m
        A lower bound in metres on the length of any route from phase 1's end that
        observes a certificate.
    phase1_m
        Phase 1's length in metres (the lawnmower's, or 0), flown first by every mission it
        bounds.
    """

    kind: str
    cells: tuple[Cell, ...]
    route: tuple[Cell, ...]
    route_m: float
    bound_m: float
    phase1_m: float

    @property
    def distance_m(self) -> float:
        """The certifying oracle's mission: phase 1 and the route."""
        return self.phase1_m + self.route_m

    @property
    def bound_distance_m(self) -> float:
        """A lower bound on any mission that flies the same phase 1 and observes a certificate:
        phase 1 and the bound."""
        return self.phase1_m + self.bound_m

    @property
    def exact(self) -> bool:
        """Whether the route's length equals the bound: then it is the shortest route."""
        return self.route_m <= self.bound_m * (1 + _TOLERANCE) + _TOLERANCE


@dataclass(frozen=True, slots=True)
class _Problem:
    """The certificate graph on the truth and what the lawnmower left unknown."""

    n: int
    swath: Swath
    start: Cell
    member: NDArray[np.bool_]
    """The certificate's kind of cell: flat (corridor) or complex (barrier)."""
    eight: bool
    """Whether the certificate graph is 8-connected (a barrier) or 4-connected."""
    known: NDArray[np.bool_]
    """Cells the lawnmower observed."""
    d0: NDArray[np.float64]
    """Distance from the start to each cell's region, in cells."""

    @property
    def steps(self) -> tuple[tuple[int, int], ...]:
        return _EIGHT if self.eight else _FOUR

    def sides(self) -> tuple[NDArray[np.bool_], NDArray[np.bool_]]:
        """The source and sink sides: columns 0 and n − 1, or rows 0 and n − 1."""
        source = np.zeros((self.n, self.n), dtype=bool)
        sink = np.zeros_like(source)
        if self.eight:
            source[0, :], sink[-1, :] = True, True
        else:
            source[:, 0], sink[:, -1] = True, True
        return source, sink

    def neighbours(self, cell: Cell) -> list[Cell]:
        """The cell's neighbours in the certificate graph."""
        r, c = cell
        n, member = self.n, self.member
        out = []
        for dr, dc in self.steps:
            rr, cc = r + dr, c + dc
            if 0 <= rr < n and 0 <= cc < n and member[rr, cc]:
                out.append((rr, cc))
        return out

    def region_distances(self, cell: Cell) -> NDArray[np.float64]:
        """The distance from ``cell``'s region to every cell's region, in cells."""
        rows, cols = np.indices((self.n, self.n))
        dr, dc = np.abs(rows - cell[0]), np.abs(cols - cell[1])
        rho = self.swath.reach
        squares = np.hypot(np.maximum(dr - 1, 0), np.maximum(dc - 1, 0))
        square_disc = np.hypot(np.maximum(dr - 0.5, 0), np.maximum(dc - 0.5, 0)) - rho
        discs = np.hypot(dr, dc) - 2 * rho
        return np.asarray(np.maximum(np.minimum(np.minimum(squares, square_disc), discs), 0.0))


def _problem(seabed: Seabed, swath: Swath, knowledge: Knowledge, start: Cell) -> _Problem:
    """The certificate graph of ``seabed``'s outcome and the distances from phase 1's end,
    ``start``."""
    n = seabed.n
    corridor = connects_sides(seabed.flat)
    rows, cols = np.indices((n, n))
    dr, dc = np.abs(rows - start[0]), np.abs(cols - start[1])
    square = np.hypot(np.maximum(dr - 0.5, 0), np.maximum(dc - 0.5, 0))
    disc = np.maximum(np.hypot(dr, dc) - swath.reach, 0)
    return _Problem(
        n=n,
        swath=swath,
        start=start,
        member=seabed.flat.copy() if corridor else ~seabed.flat,
        eight=not corridor,
        known=~knowledge.unknown_mask,
        d0=np.minimum(square, disc),
    )


def certificate_holds(knowledge: Knowledge, kind: str) -> bool:
    """Whether ``knowledge`` proves the outcome: known flat cells 4-connect column 0 to column
    n − 1 (``corridor``), or the cells not known complex do not (``barrier``)."""
    if kind == "corridor":
        return connects_sides(knowledge.known_flat)
    return not connects_sides(~knowledge.known_complex)


def certify(
    seabed: Seabed, sonar_range_m: float = DEFAULT_SONAR_RANGE_M, phase1: str = "lawnmower"
) -> Certificate:
    """The certifying oracle on ``seabed``: after phase 1, a route that observes a
    certificate of the truth, and a lower bound on every such route (the module's docstring
    proves it).

    Parameters
    ----------
    seabed
        The truth.
    sonar_range_m
        Metres each side of the track the sonar observes.
    phase1
        What is flown first (:data:`~recon_opt.world.survey.PHASE1S`): the lawnmower (default),
        or nothing, the route then starting at the launch cell with what is in view of it.

    Returns
    -------
    Certificate
        The route, its length, the bound and phase 1's length.

    Examples
    --------
    >>> from recon_opt.world.seabed import seabed_from_ascii
    >>> c = certify(seabed_from_ascii(".#..\\n....\\n.#..\\n.#.."))
    >>> c.kind, c.route, round(c.route_m, 1), round(c.bound_m, 1)
    ('corridor', ((3, 3), (1, 1)), 1414.2, 1060.7)
    """
    if seabed.no_fly_cells:
        raise ReconInputError(
            "the certifying oracle's bound is proved for open waters: it does not take an "
            "area with exclusion zones"
        )
    v = AUV(seabed, math.inf, sonar_range_m=sonar_range_m)
    first = list(phase1_route(seabed.n, phase1=phase1))
    v.fly_route(first[1:], Phase.SURVEY)
    problem = _problem(seabed, v.swath, v.knowledge, v.pos)
    kind = "barrier" if problem.eight else "corridor"
    phase1_m = route_length_m(first, seabed.cell_m)
    if certificate_holds(v.knowledge, kind):
        path = _cheapest_path(problem, lambda c: 1.0)
        return Certificate(kind, tuple(path), (problem.start,), 0.0, 0.0, phase1_m)
    bound, pair_path = _lower_bound(problem)
    route, path = _best_route(problem, pair_path)
    observed = v.knowledge.observe(cells_along(route, v.swath), seabed)
    if not certificate_holds(observed, kind):
        raise AssertionError(f"the certifying route {route} observes no {kind}")
    length = route_length_m(route, 1.0)
    if bound > length * (1 + _TOLERANCE) + _TOLERANCE:
        raise AssertionError(f"the bound {bound} exceeds the route's {length}")
    cell_m = seabed.cell_m
    return Certificate(
        kind, tuple(path), tuple(route), length * cell_m, min(bound, length) * cell_m, phase1_m
    )


def _frontier(problem: _Problem, side: NDArray[np.bool_]) -> list[Cell]:
    """The unknown cells of the certificate's kind a certificate path can reach first from
    ``side``: on it, or adjacent to a known cell of the kind joined to it through such
    cells."""
    member, known = problem.member, problem.known
    seen = side & member & known
    stack = [(int(r), int(c)) for r, c in np.argwhere(seen)]
    out = {(int(r), int(c)) for r, c in np.argwhere(side & member & ~known)}
    while stack:
        cell = stack.pop()
        for nb in problem.neighbours(cell):
            if known[nb]:
                if not seen[nb]:
                    seen[nb] = True
                    stack.append(nb)
            else:
                out.add(nb)
    return sorted(out)


def _components(problem: _Problem) -> dict[Cell, int]:
    """The component of every cell of the certificate graph."""
    label: dict[Cell, int] = {}
    for r, c in np.argwhere(problem.member):
        cell = (int(r), int(c))
        if cell in label:
            continue
        k = len(label)
        label[cell] = k
        stack = [cell]
        while stack:
            for nb in problem.neighbours(stack.pop()):
                if nb not in label:
                    label[nb] = k
                    stack.append(nb)
    return label


def _pairs(problem: _Problem) -> list[tuple[float, Cell, Cell]]:
    """Every source-frontier and sink-frontier pair of one component with its two-cell
    bound ``g2``, least first."""
    source, sink = problem.sides()
    first, last = _frontier(problem, source), _frontier(problem, sink)
    label = _components(problem)
    d0 = problem.d0
    out = []
    for a in first:
        dist = problem.region_distances(a)
        for b in last:
            if label[a] != label[b]:
                continue
            g2 = max(dist[b] + min(d0[a], d0[b]), d0[a], d0[b])
            out.append((float(g2), a, b))
    out.sort()
    return out


def _three_cell_bound(problem: _Problem, a: Cell, b: Cell) -> NDArray[np.float64]:
    """``w_ab(c) = max(g(a, b, c), d0(c))`` for every cell ``c``: the least length of a route
    from the start that meets the regions of ``a``, ``b`` and ``c``, over the six orders."""
    d0 = problem.d0
    da, db = problem.region_distances(a), problem.region_distances(b)
    dab = float(da[b])
    orders = np.minimum.reduce(
        [
            d0[a] + dab + db,  # a, b, c
            d0[a] + da + db,  # a, c, b
            d0[b] + dab + da,  # b, a, c
            d0[b] + db + da,  # b, c, a
            d0 + da + dab,  # c, a, b
            d0 + db + dab,  # c, b, a
        ]
    )
    return np.asarray(np.maximum(orders, d0))


def _bottleneck(
    problem: _Problem, a: Cell, b: Cell, weight: NDArray[np.float64], cap: float
) -> tuple[float, dict[Cell, Cell]]:
    """The least, over paths ``a → b`` of the certificate graph, of the largest weight of
    their unknown cells (known cells weigh nothing), and the paths' predecessors; a value of
    at least ``cap`` is returned as soon as it is certain."""
    known = problem.known
    start = 0.0 if known[a] else float(weight[a])
    best = {a: start}
    prev: dict[Cell, Cell] = {}
    heap = [(start, a)]
    while heap:
        key, cell = heapq.heappop(heap)
        if key > best[cell]:
            continue
        if key >= cap or cell == b:
            return key, prev
        for nb in problem.neighbours(cell):
            k = key if known[nb] else max(key, float(weight[nb]))
            if k < best.get(nb, math.inf):
                best[nb] = k
                prev[nb] = cell
                heapq.heappush(heap, (k, nb))
    return math.inf, prev


def _lower_bound(problem: _Problem) -> tuple[float, list[Cell]]:
    """The bound in cells (the least ``V(a, b)``, see the module's docstring) and the path
    ``a → b`` of the pair that gives it (empty when the budget ran out first)."""
    pairs = _pairs(problem)
    best, best_path = math.inf, list[Cell]()
    for k, (g2, a, b) in enumerate(pairs):
        if g2 >= best:
            return best, best_path
        if k >= PAIR_BUDGET:
            return g2, []
        weight = _three_cell_bound(problem, a, b)
        value, prev = _bottleneck(problem, a, b, weight, best)
        value = max(value, g2)
        if value < best:
            best, best_path = value, _walk_back(prev, a, b)
    return best, best_path


def _walk_back(prev: dict[Cell, Cell], a: Cell, b: Cell) -> list[Cell]:
    """The path ``a → b`` of a search's predecessors."""
    path = [b]
    while path[-1] != a:
        path.append(prev[path[-1]])
    return path[::-1]


def _cheapest_path(problem: _Problem, cost: Callable[[Cell], float]) -> list[Cell]:
    """The certificate path from the source side to the sink side of least total cost, a
    cell's cost being ``cost(cell)`` when the lawnmower left it unknown and a thousandth
    when it is known."""
    source, sink = problem.sides()
    known = problem.known

    def price(cell: Cell) -> float:
        return 1e-3 if known[cell] else cost(cell)

    dist: dict[Cell, float] = {}
    prev: dict[Cell, Cell] = {}
    heap = []
    for r, c in np.argwhere(source & problem.member):
        cell = (int(r), int(c))
        dist[cell] = price(cell)
        heap.append((dist[cell], cell))
    heapq.heapify(heap)
    while heap:
        d, cell = heapq.heappop(heap)
        if d > dist[cell]:
            continue
        if sink[cell]:
            path = [cell]
            while path[-1] in prev:
                path.append(prev[path[-1]])
            return path[::-1]
        for nb in problem.neighbours(cell):
            nd = d + price(nb)
            if nd < dist.get(nb, math.inf):
                dist[nb], prev[nb] = nd, cell
                heapq.heappush(heap, (nd, nb))
    raise AssertionError("the certificate graph joins no source to a sink")


def _best_route(problem: _Problem, pair_path: list[Cell]) -> tuple[list[Cell], list[Cell]]:
    """The shortest route over the candidate certificate paths, and its path."""
    d0 = problem.d0

    def weighted(lam: float) -> Callable[[Cell], float]:
        return lambda c: 1.0 + lam * float(d0[c])

    candidates = [_cheapest_path(problem, weighted(lam)) for lam in _LAMBDAS]
    if pair_path:
        candidates.append(pair_path)
    best: tuple[float, list[Cell], list[Cell]] | None = None
    for path in candidates:
        pending = [c for c in dict.fromkeys(path) if not problem.known[c]]
        for order in (pending, pending[::-1]):
            route = _shorten(problem.swath, _straighten(problem.swath, problem.start, order), order)
            length = route_length_m(route, 1.0)
            if best is None or length < best[0] - _TOLERANCE:
                best = (length, route, path)
    assert best is not None
    return best[1], best[2]


def _straighten(swath: Swath, start: Cell, order: Sequence[Cell]) -> list[Cell]:
    """A route from ``start`` observing every cell of ``order``: each leg to the farthest
    pending cell such that the leg observes every pending cell up to it."""
    route, pending = [start], list(order)
    while pending:
        pos = route[-1]
        for j in range(len(pending) - 1, -1, -1):
            seen = set(swath.leg(pos, pending[j]))
            if all(c in seen for c in pending[: j + 1]):
                break
        route.append(pending[j])
        pending = [c for c in pending if c not in seen]
    return route


def _shorten(swath: Swath, route: list[Cell], required: Sequence[Cell]) -> list[Cell]:
    """``route`` shortened while it observes every cell of ``required``: turning points
    dropped, or moved to a neighbouring centre, while either makes it shorter."""
    need = set(required)
    n = swath.n

    def observes(r: list[Cell]) -> bool:
        return need <= set(cells_along(r, swath))

    length = route_length_m(route, 1.0)
    improved = True
    while improved:
        improved = False
        for i in range(len(route) - 1, 0, -1):
            options = [route[:i] + route[i + 1 :]]
            r0, c0 = route[i]
            for dr, dc in _EIGHT:
                if 0 <= r0 + dr < n and 0 <= c0 + dc < n:
                    options.append([*route[:i], (r0 + dr, c0 + dc), *route[i + 1 :]])
            for option in options:
                shorter = route_length_m(option, 1.0)
                if shorter < length - _TOLERANCE and observes(option):
                    route, length, improved = option, shorter, True
                    break
    return [c for k, c in enumerate(route) if k == 0 or c != route[k - 1]]
