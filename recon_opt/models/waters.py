"""Where a vehicle may go on the grid, and the legs it flies between cell centres (SPEC §10.2).

A cell an exclusion zone touches is *no-fly*. A straight segment between two cell centres is
*clear* when no cell whose closed square it meets (its :func:`~recon_opt.models.grid.supercover`)
is no-fly: a clear leg keeps out of every zone, its corners included. A leg whose straight line
is not clear is flown as the shortest path in a graph over the free cells' centres, pulled taut:

- the graph joins each free cell to its 8 neighbours where the segment between them is clear
  (a side step always is; a diagonal step when both cells beside it are free), and joins the
  cells at the zones' convex corners (a free cell diagonal to a no-fly one, both cells between
  them free) to each other where the segment between them is clear;
- the path Dijkstra finds in it (scipy) is pulled taut: from each turning point it goes
  straight to the farthest later one it sees clearly.

Every segment of the result is clear, and it is the length the solver values the leg at
(:attr:`~recon_opt.models.instance.ReconInstance.distances`) and the vehicle flies. It is not
always the shortest path among the free squares: it turns at cell centres, half a cell off a
zone's corner, which is the clearance a vehicle keeps from a zone's edge. Without no-fly cells
every leg is straight, as it always was.
"""

from __future__ import annotations

import functools
import itertools
import math
from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray

from recon_opt.models.errors import ReconInputError
from recon_opt.models.grid import Cell, supercover

__all__ = ["Waters"]

_STEPS = ((0, 1), (1, 0), (1, 1), (1, -1))
"""Half of a cell's 8 neighbours: the graph's edges go both ways."""


class Waters:
    """The cells of an ``n × n`` grid a vehicle may go to, and its legs between their centres.

    Parameters
    ----------
    no_fly
        Boolean array ``(n, n)``, ``True`` where no vehicle may go.

    Examples
    --------
    >>> import numpy as np
    >>> zone = np.zeros((5, 5), dtype=bool)
    >>> zone[1:4, 2] = True
    >>> w = Waters(zone)
    >>> w.clear((2, 0), (2, 4)), w.path((2, 0), (2, 4))
    (False, ((2, 0), (4, 1), (4, 3), (2, 4)))
    >>> round(w.length((2, 0), (2, 4)), 3)
    6.472
    """

    def __init__(self, no_fly: NDArray[np.bool_]):
        self.no_fly = np.array(no_fly, dtype=bool)
        self.no_fly.setflags(write=False)
        self.n = int(self.no_fly.shape[0])
        self.open = not self.no_fly.any()
        """Whether every cell may be flown: every leg is straight."""
        self._paths: dict[tuple[Cell, Cell], tuple[Cell, ...]] = {}
        self._graph: Any = None if self.open else self._build_graph()

    @classmethod
    def of(cls, no_fly: NDArray[np.bool_] | None, n: int) -> Waters:
        """The waters of a no-fly mask (None: an ``n × n`` grid with none), made once per mask."""
        mask = np.zeros((n, n), dtype=bool) if no_fly is None else np.asarray(no_fly, dtype=bool)
        return _waters(mask.tobytes(), mask.shape[0])

    def flyable(self, cell: Cell) -> bool:
        """Whether a vehicle may go to ``cell``."""
        return not self.no_fly[cell]

    def nearest_flyable(self, cell: Cell) -> Cell:
        """``cell`` if a vehicle may go there, else the free cell nearest it (the first in
        row-major order among the nearest)."""
        if self.flyable(cell):
            return cell
        free = np.argwhere(~self.no_fly)
        gap = ((free - np.array(cell)) ** 2).sum(axis=1)
        r, c = free[int(np.argmin(gap))]
        return (int(r), int(c))

    def clear(self, a: Cell, b: Cell) -> bool:
        """Whether the straight segment between the centres of ``a`` and ``b`` keeps out of every
        no-fly cell (its closed square)."""
        return self.open or not any(self.no_fly[c] for c in supercover(a, b))

    def path(self, a: Cell, b: Cell) -> tuple[Cell, ...]:
        """The turning points of the leg from ``a`` to ``b``, both ends included: ``(a, b)``
        when the straight segment is clear.

        Raises
        ------
        ReconInputError
            If an end is no-fly or no free path joins them.
        """
        if a == b or self.clear(a, b):
            return (a, b)
        key = (a, b) if a <= b else (b, a)
        if key not in self._paths:
            self._paths[key] = self._taut(self._graph_path(*key))
        found = self._paths[key]
        return found if key == (a, b) else found[::-1]

    def length(self, a: Cell, b: Cell) -> float:
        """The length of the leg from ``a`` to ``b``, in cells."""
        return sum(math.dist(p, q) for p, q in itertools.pairwise(self.path(a, b)))

    def distances(self, cells: Sequence[Cell]) -> NDArray[np.float64]:
        """The legs' lengths between every two of ``cells``, in cells (symmetric)."""
        xy = np.array(cells, dtype=np.float64).reshape(-1, 2)
        out: NDArray[np.float64] = np.sqrt(((xy[:, None, :] - xy[None, :, :]) ** 2).sum(axis=2))
        if not self.open:
            for i, j in itertools.combinations(range(len(cells)), 2):
                if not self.clear(cells[i], cells[j]):
                    out[i, j] = out[j, i] = self.length(cells[i], cells[j])
        return out

    def _build_graph(self) -> Any:
        from scipy.sparse import coo_matrix

        n, free = self.n, ~self.no_fly
        edges: dict[tuple[int, int], float] = {}
        for r, c in np.argwhere(free):
            p = (int(r), int(c))
            for dr, dc in _STEPS:
                q = (p[0] + dr, p[1] + dc)
                if 0 <= q[0] < n and 0 <= q[1] < n and free[q] and self.clear(p, q):
                    edges[p[0] * n + p[1], q[0] * n + q[1]] = math.hypot(dr, dc)
        for p, q in itertools.combinations(self._corners(), 2):
            key = (p[0] * n + p[1], q[0] * n + q[1])
            if key not in edges and key[::-1] not in edges and self.clear(p, q):
                edges[key] = math.dist(p, q)
        ends = np.array(list(edges), dtype=np.int64).reshape(-1, 2)
        graph = coo_matrix((list(edges.values()), (ends[:, 0], ends[:, 1])), shape=(n * n,) * 2)
        return (graph + graph.T).tocsr()

    def _corners(self) -> list[Cell]:
        """The free cells at the zones' convex corners: diagonal to a no-fly cell, with both
        cells between them free."""
        n, zone = self.n, self.no_fly
        out: set[Cell] = set()
        for r, c in np.argwhere(zone):
            for dr, dc in ((1, 1), (1, -1), (-1, 1), (-1, -1)):
                p = (int(r) + dr, int(c) + dc)
                inside = 0 <= p[0] < n and 0 <= p[1] < n
                if inside and not zone[p] and not zone[p[0], c] and not zone[r, p[1]]:
                    out.add(p)
        return sorted(out)

    def _graph_path(self, a: Cell, b: Cell) -> list[Cell]:
        from scipy.sparse.csgraph import dijkstra

        for end in (a, b):
            if self.no_fly[end]:
                raise ReconInputError(f"cell {end} is no-fly: no leg goes there")
        n = self.n
        _, before = dijkstra(self._graph, indices=a[0] * n + a[1], return_predecessors=True)
        node, path = b[0] * n + b[1], []
        while node >= 0:
            path.append((int(node // n), int(node % n)))
            node = before[node]
        if path[-1] != a:
            raise ReconInputError(f"no free path joins {a} and {b}: the zones cut them apart")
        return path[::-1]

    def _taut(self, path: list[Cell]) -> tuple[Cell, ...]:
        """``path`` pulled taut: from each kept point, straight to the farthest later point it
        sees clearly."""
        out, i = [path[0]], 0
        while i < len(path) - 1:
            j = next(j for j in range(len(path) - 1, i, -1) if self.clear(path[i], path[j]))
            out.append(path[j])
            i = j
        return tuple(out)


@functools.lru_cache(maxsize=8)
def _waters(mask: bytes, n: int) -> Waters:
    return Waters(np.frombuffer(mask, dtype=bool).reshape(n, n))
