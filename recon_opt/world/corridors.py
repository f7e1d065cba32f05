"""Corridors: does one exist (truth), is "no passage" proven (knowledge), and the best candidate."""

from __future__ import annotations

import heapq
import itertools
import math
from collections import deque
from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from recon_opt.models import (
    AnchorLayers,
    Cell,
    Corridor,
    HypothesisStatus,
    Knowledge,
    Seabed,
)
from recon_opt.models.grid import supercover
from recon_opt.world.hypotheses import HypothesisSet
from recon_opt.world.survey import route_length_m

if TYPE_CHECKING:
    import networkx as nx

__all__ = [
    "candidate_corridor",
    "connects_sides",
    "corners",
    "corridor_through",
    "flat_corridor_exists",
    "known_corridor",
    "no_passage_proven",
    "shortest_corridor",
]

_FOUR = np.array([[0, 1, 0], [1, 1, 1], [0, 1, 0]])


def connects_sides(passable: NDArray[np.bool_]) -> bool:
    """Whether passable cells 4-connect column 0 to the last column."""
    from scipy.ndimage import label  # imported when first needed: a command starts faster

    labels, _ = label(passable, structure=_FOUR)
    left = set(labels[:, 0][labels[:, 0] > 0].tolist())
    return bool(left.intersection(labels[:, -1][labels[:, -1] > 0].tolist()))


def flat_corridor_exists(seabed: Seabed) -> bool:
    """Whether a safe corridor exists in truth: flat cells 4-connect column 0 to column n − 1."""
    return connects_sides(seabed.flat)


def no_passage_proven(knowledge: Knowledge) -> bool:
    """Whether "no passage" is proven: cells not known complex do not 4-connect the sides."""
    return not connects_sides(~knowledge.known_complex)


def shortest_corridor(passable: NDArray[np.bool_], cell_m: float = 1.0) -> Corridor | None:
    """A corridor with fewest cells through 4-connected passable cells, or None.

    Breadth-first search from every passable cell of column 0; ties are
    broken by scanning neighbours in the order up, down, left, right.
    """
    n = passable.shape[0]
    prev: dict[Cell, Cell | None] = {}
    queue: deque[Cell] = deque()
    for r in range(n):
        if passable[r, 0]:
            prev[(r, 0)] = None
            queue.append((r, 0))
    while queue:
        cell = queue.popleft()
        if cell[1] == n - 1:
            path = [cell]
            while (p := prev[path[-1]]) is not None:
                path.append(p)
            path.reverse()
            return Corridor(tuple(path), tuple(sorted(path)), 1.0, route_length_m(path, cell_m))
        r, c = cell
        for nb in ((r - 1, c), (r + 1, c), (r, c - 1), (r, c + 1)):
            if 0 <= nb[0] < n and 0 <= nb[1] < n and passable[nb] and nb not in prev:
                prev[nb] = cell
                queue.append(nb)
    return None


def candidate_corridor(
    knowledge: Knowledge, layers: AnchorLayers, hypotheses: HypothesisSet
) -> Corridor | None:
    """The candidate corridor with fewest unknown cells, or None if there is none.

    The anchor graph has the anchors as nodes, and as edges the
    hypotheses that are not discarded (confirmed segments included), the
    pairs of 4-adjacent anchors (a segment between them touches only
    the two flat cells) and consecutive anchors of a survey column with
    only flat cells between them (anchors spaced along a run).  A
    candidate corridor is a path in it from a column-0 anchor to a
    column-(n − 1) anchor; this one minimises the number of unknown cells
    along its edges, then its length.  Its ``known_flat_fraction`` is
    measured over the union of its cells.
    """
    import networkx as nx  # imported when first needed: a command starts faster

    n = knowledge.n
    anchors = layers.anchors(knowledge)
    unknown = knowledge.unknown_mask
    graph: nx.Graph[Cell] = nx.Graph()
    graph.add_nodes_from(anchors)

    def add_edge(a: Cell, b: Cell) -> None:
        cells = supercover(a, b)
        n_unknown = sum(1 for c in cells if unknown[c])
        length = float(np.hypot(a[0] - b[0], a[1] - b[1]))
        weight = n_unknown * 4.0 * n + length  # an unknown cell outweighs any detour
        if not graph.has_edge(a, b) or graph[a][b]["weight"] > weight:
            graph.add_edge(a, b, weight=weight)

    for h in hypotheses.hypotheses:
        if h.status is not HypothesisStatus.DISCARDED:
            add_edge(h.a, h.b)
    for r, c in anchors:
        for nb in ((r + 1, c), (r, c + 1)):
            if nb in anchors:
                add_edge((r, c), nb)
    flat = knowledge.known_flat
    for col in layers.survey_columns:  # anchors spaced along a run of flat cells
        column = layers.column_anchors(knowledge, col)
        for (ra, _), (rb, _) in itertools.pairwise(column):
            if rb - ra > 1 and flat[ra:rb, col].all():
                add_edge((ra, col), (rb, col))
    sources = [a for a in anchors if a[1] == 0]
    sink: Cell = (-1, -1)
    for a in anchors:
        if a[1] == n - 1:
            graph.add_edge(a, sink, weight=0.0)
    if not sources or sink not in graph:
        return None
    try:
        _, path = nx.multi_source_dijkstra(graph, sources, target=sink, weight="weight")
    except nx.NetworkXNoPath:
        return None
    return corridor_through(path[:-1], knowledge)


def corridor_through(vertices: Sequence[Cell], knowledge: Knowledge) -> Corridor:
    """The corridor through ``vertices``: every cell its legs touch, and the fraction of them
    ``knowledge`` knows flat."""
    cells = sorted(
        {c for a, b in itertools.pairwise(vertices) for c in supercover(a, b)} | {vertices[0]}
    )
    flat = knowledge.known_flat
    fraction = sum(1 for c in cells if flat[c]) / len(cells)
    return Corridor(
        tuple(vertices), tuple(cells), fraction, route_length_m(vertices, knowledge.cell_m)
    )


def corners(cells: list[Cell]) -> list[Cell]:
    """The turning points of a cell path (collinear runs merged into one leg)."""
    if len(cells) <= 2:
        return cells
    out = [cells[0]]
    for a, b, c in zip(cells, cells[1:], cells[2:], strict=False):
        if (b[0] - a[0], b[1] - a[1]) != (c[0] - b[0], c[1] - b[1]):
            out.append(b)
    out.append(cells[-1])
    return out


def known_corridor(knowledge: Knowledge, pos: Cell | None = None) -> Corridor | None:
    """A short corridor through cells known flat, or None if they do not join the sides.

    The least-length path over the cells known flat, moving to the 8 neighbours (a diagonal
    step only where both cells beside it are known flat too, as its segment touches them),
    then straightened: from each turning point the leg goes to the farthest later point of
    the path whose segment touches known-flat cells only.  Its cells are every cell its legs
    touch.

    With a vehicle's position ``pos``, the corridor to fly from there: of that one and the
    least-length paths from either side that start at the straight distance of their first
    cell from ``pos`` (straightened alike), the one of least approach (the straight line
    from ``pos`` to its nearer end) plus length; ties to the first.
    """
    flat = knowledge.known_flat
    path = _least_path(flat)
    if path is None:
        return None
    if pos is None:
        return _straightened(path, knowledge)
    n = knowledge.n
    rows = np.arange(n)
    west = _least_path(flat, np.hypot(rows - pos[0], pos[1]))
    east = _least_path(flat[:, ::-1], np.hypot(rows - pos[0], n - 1 - pos[1]))
    assert west is not None  # a path joins the sides, so one from each side does
    assert east is not None
    paths = (path, west, [(r, n - 1 - c) for r, c in reversed(east)])
    cell_m = knowledge.side_m / n

    def flown_m(corridor: Corridor) -> float:
        ends = corridor.vertices[0], corridor.vertices[-1]
        return min(math.dist(pos, e) for e in ends) * cell_m + corridor.length_m

    return min((_straightened(p, knowledge) for p in paths), key=flown_m)


def _straightened(path: list[Cell], knowledge: Knowledge) -> Corridor:
    """The corridor along ``path`` of cells known flat: from each turning point the leg goes
    to the farthest later point whose segment touches known-flat cells only."""
    flat = knowledge.known_flat
    legs = [path[0]]
    i = 0
    while i < len(path) - 1:
        j = next(
            j
            for j in range(len(path) - 1, i, -1)
            if j == i + 1 or all(flat[c] for c in supercover(path[i], path[j]))
        )
        legs.append(path[j])
        i = j
    return corridor_through(legs, knowledge)


def _least_path(
    passable: NDArray[np.bool_], start: NDArray[np.float64] | None = None
) -> list[Cell] | None:
    """The least-length 8-connected path of passable cells from column 0 to the last column
    (a diagonal step needs both cells beside it passable), by Dijkstra from every start; with
    ``start``, a path from row ``r`` of column 0 begins at length ``start[r]``."""
    n = passable.shape[0]
    dist: dict[Cell, float] = {}
    prev: dict[Cell, Cell | None] = {}
    heap: list[tuple[float, Cell]] = []
    for r in range(n):
        if passable[r, 0]:
            begin = 0.0 if start is None else float(start[r])
            dist[(r, 0)], prev[(r, 0)] = begin, None
            heap.append((begin, (r, 0)))
    heapq.heapify(heap)
    steps = [(dr, dc) for dr in (-1, 0, 1) for dc in (-1, 0, 1) if (dr, dc) != (0, 0)]
    while heap:
        d, (r, c) = heapq.heappop(heap)
        if d > dist[(r, c)]:
            continue
        if c == n - 1:
            out: list[Cell] = [(r, c)]
            while (p := prev[out[-1]]) is not None:
                out.append(p)
            return out[::-1]
        for dr, dc in steps:
            nr, nc = r + dr, c + dc
            if not (0 <= nr < n and 0 <= nc < n and passable[nr, nc]):
                continue
            if dr and dc and not (passable[r, nc] and passable[nr, c]):
                continue
            nd = d + math.hypot(dr, dc)
            if nd < dist.get((nr, nc), math.inf) - 1e-12:
                dist[(nr, nc)], prev[(nr, nc)] = nd, (r, c)
                heapq.heappush(heap, (nd, (nr, nc)))
    return None
