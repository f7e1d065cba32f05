"""Phase-2 formulation: hypotheses, waypoints of interest, rewards → ReconInstance (SPEC §3)."""

from __future__ import annotations

import math
from collections import defaultdict
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from recon_opt.models import (
    AnchorLayers,
    Cell,
    CellState,
    Hypothesis,
    HypothesisStatus,
    Knowledge,
    ReconInputError,
    ReconInstance,
    Waypoint,
)
from recon_opt.seabed import supercover

__all__ = [
    "DEFAULT_BETA",
    "DEFAULT_LAMBDA",
    "HypothesisSet",
    "build_instance",
    "generate_hypotheses",
    "waypoints_of_interest",
]

DEFAULT_LAMBDA = 100.0
"""Default λ: metres of travel that disproving one unit of hypothesis weight is worth.

With 100 m cells, λ ≥ 200 makes the best plan a shortest path covering every
hypothesis and λ ≈ 20–50 trades reward against distance hard; 100 lies between:
a round visits the waypoints that disprove much and skips far, lone ones.
"""

DEFAULT_BETA = 1.0
"""Default β of ``weight(h) = 1 + β · known-flat fraction``."""


@dataclass(frozen=True, slots=True)
class HypothesisSet:
    """All hypotheses of one round, with the gap each lies in.

    Parameters
    ----------
    hypotheses
        Every hypothesis between anchors of neighbouring layers; ``hypotheses[k].id == k``.
    gaps
        ``gaps[k]`` is the index of the gap between survey columns that hypothesis ``k`` spans.
    """

    hypotheses: tuple[Hypothesis, ...]
    gaps: tuple[int, ...]

    def with_status(self, status: HypothesisStatus) -> tuple[Hypothesis, ...]:
        """The hypotheses that have ``status``."""
        return tuple(h for h in self.hypotheses if h.status is status)

    @property
    def open(self) -> tuple[Hypothesis, ...]:
        """Hypotheses still to be disproved."""
        return self.with_status(HypothesisStatus.OPEN)

    @property
    def confirmed(self) -> tuple[Hypothesis, ...]:
        """Confirmed segments: every cell known flat."""
        return self.with_status(HypothesisStatus.CONFIRMED)

    @property
    def discarded(self) -> tuple[Hypothesis, ...]:
        """Hypotheses that touch a known-complex cell."""
        return self.with_status(HypothesisStatus.DISCARDED)

    def __len__(self) -> int:
        return len(self.hypotheses)


def _status(cells: tuple[Cell, ...], knowledge: Knowledge) -> tuple[HypothesisStatus, float]:
    state = knowledge.state
    rows = [c[0] for c in cells]
    cols = [c[1] for c in cells]
    values = state[rows, cols]
    frac = float((values == CellState.FLAT).mean())
    if (values == CellState.COMPLEX).any():
        return HypothesisStatus.DISCARDED, frac
    return (HypothesisStatus.CONFIRMED if frac == 1.0 else HypothesisStatus.OPEN), frac


def _check_beta(beta: float) -> None:
    if not (isinstance(beta, int | float) and math.isfinite(beta) and beta >= 0):
        raise ReconInputError(f"beta must be finite and >= 0, got {beta!r}")


def generate_hypotheses(
    knowledge: Knowledge, layers: AnchorLayers, beta: float = DEFAULT_BETA
) -> HypothesisSet:
    """Every hypothesis between anchors of neighbouring layers, with its status and weight.

    Between consecutive survey columns, every pair of their anchors; each
    discovered anchor in the gap between them is joined to every anchor of
    both columns.  A hypothesis touching a known-complex cell is discarded;
    one whose cells are all known flat is confirmed.

    Parameters
    ----------
    knowledge
        What is known.
    layers
        Survey columns and discovered anchors.
    beta
        β of ``weight(h) = 1 + β · (known-flat fraction of h's cells)``; default 1.
    """
    _check_beta(beta)
    if knowledge.n != layers.n:
        raise ReconInputError(f"knowledge has n={knowledge.n}, layers have n={layers.n}")
    cols = layers.survey_columns
    pairs: list[tuple[Cell, Cell, int]] = []
    for i in range(len(cols) - 1):
        left = layers.column_anchors(knowledge, cols[i])
        right = layers.column_anchors(knowledge, cols[i + 1])
        middle = layers.gap_anchors(knowledge, i)
        pairs.extend((a, b, i) for a in left for b in right)
        pairs.extend((a, g, i) for g in middle for a in left)
        pairs.extend((g, b, i) for g in middle for b in right)
    hyps: list[Hypothesis] = []
    for k, (a, b, _) in enumerate(pairs):
        cells = supercover(a, b)
        status, frac = _status(cells, knowledge)
        hyps.append(Hypothesis(k, a, b, cells, status, 1.0 + beta * frac))
    return HypothesisSet(tuple(hyps), tuple(p[2] for p in pairs))


def _first_per_group(groups: NDArray[np.int64], keys: NDArray[np.float64]) -> NDArray[np.intp]:
    """Positions of the smallest key within each group."""
    order = np.lexsort((keys, groups))
    first = np.ones(order.size, dtype=bool)
    first[1:] = groups[order][1:] != groups[order][:-1]
    return order[first]


def _interest_cells_of_gap(hyps: list[Hypothesis], n: int) -> set[Cell]:
    """Intersection, nearest-intersection midpoint and lone-midpoint cells of one gap's hypotheses.

    Exact integer arithmetic on half-cell coordinates (cell centres are odd).
    Intersections at a hypothesis's own ends and between parallel
    hypotheses are not counted.  A point on a cell border lies in the cell
    below/right of it.
    """
    ends = np.array(
        [[2 * h.a[1] + 1, 2 * h.a[0] + 1, 2 * h.b[1] + 1, 2 * h.b[0] + 1] for h in hyps],
        dtype=np.int64,
    )
    px, py = ends[:, 0], ends[:, 1]
    rx, ry = ends[:, 2] - px, ends[:, 3] - py
    # for the pair (i, j): P_i + (t/den) r_i = P_j + (u/den) r_j
    den = rx[:, None] * ry[None, :] - ry[:, None] * rx[None, :]
    qx = px[None, :] - px[:, None]
    qy = py[None, :] - py[:, None]
    t_num = qx * ry[None, :] - qy * rx[None, :]
    u_num = qx * ry[:, None] - qy * rx[:, None]
    sign = np.where(den < 0, -1, 1)
    den, t_num, u_num = den * sign, t_num * sign, u_num * sign
    hit = (den != 0) & (t_num > 0) & (t_num < den) & (u_num >= 0) & (u_num <= den)
    cells: set[Cell] = set()

    def add(x_num: NDArray[np.int64], y_num: NDArray[np.int64], d: NDArray[np.int64]) -> None:
        cs = np.clip(np.floor_divide(x_num, 2 * d), 0, n - 1)
        rs = np.clip(np.floor_divide(y_num, 2 * d), 0, n - 1)
        cells.update(zip(rs.tolist(), cs.tolist(), strict=True))

    ii, jj = np.nonzero(hit)
    if ii.size:
        d, t = den[ii, jj], t_num[ii, jj]
        add(px[ii] * d + t * rx[ii], py[ii] * d + t * ry[ii], d)
        tf = t / d
        # midpoint of end a and the intersection nearest it: a + (t/2) r
        s = _first_per_group(ii, tf)
        h, ds, ts = ii[s], d[s], t[s]
        add(2 * px[h] * ds + ts * rx[h], 2 * py[h] * ds + ts * ry[h], 2 * ds)
        # midpoint of end b and the intersection nearest it: a + ((1 + t)/2) r
        s = _first_per_group(ii, -tf)
        h, ds, ts = ii[s], d[s], t[s]
        add(2 * px[h] * ds + (ds + ts) * rx[h], 2 * py[h] * ds + (ds + ts) * ry[h], 2 * ds)
    lone = ~hit.any(axis=1)
    if lone.any():
        two = np.full(int(lone.sum()), 2, dtype=np.int64)
        add(2 * px[lone] + rx[lone], 2 * py[lone] + ry[lone], two)
    return cells


def waypoints_of_interest(hypotheses: HypothesisSet, knowledge: Knowledge) -> tuple[Cell, ...]:
    """The unknown cells worth visiting (SPEC §3), sorted by (row, col).

    For each hypothesis that is not discarded: the cells of its
    intersections with the other such hypotheses, the cells of the
    midpoints between each of its ends and the intersection nearest that
    end, and, if it crosses none, the cell of its midpoint.  Hypotheses in
    different gaps meet only at anchors, so intersections are computed per gap.
    """
    by_gap: dict[int, list[Hypothesis]] = defaultdict(list)
    for h, gap in zip(hypotheses.hypotheses, hypotheses.gaps, strict=True):
        if h.status is not HypothesisStatus.DISCARDED:
            by_gap[gap].append(h)
    cells: set[Cell] = set()
    for gap in sorted(by_gap):
        cells |= _interest_cells_of_gap(by_gap[gap], knowledge.n)
    unknown = knowledge.unknown_mask
    return tuple(sorted(c for c in cells if unknown[c]))


def build_instance(
    knowledge: Knowledge,
    layers: AnchorLayers,
    start: Cell,
    lam: float = DEFAULT_LAMBDA,
    beta: float = DEFAULT_BETA,
    budget: float | None = None,
) -> ReconInstance:
    """The recon orienteering instance of a round, from what is known and where the vehicle is.

    Parameters
    ----------
    knowledge
        What is known.
    layers
        Survey columns and discovered anchors.
    start
        The vehicle's cell.
    lam
        λ in metres per unit of hypothesis weight; default :data:`DEFAULT_LAMBDA` (100).
    beta
        β of the weights; default 1.
    budget
        Optional bound on the plan's length in metres; default none.

    Returns
    -------
    ReconInstance
        Waypoints are the unknown waypoints of interest; the hypotheses are
        the open ones that some waypoint covers, renumbered from 0.

    Examples
    --------
    >>> from recon_opt.seabed import random_seabed
    >>> from recon_opt.survey import lawnmower_route, observe_route
    >>> sb = random_seabed(n=12, flat_fraction=0.5, seed=3)
    >>> kn = observe_route(Knowledge.unknown(12), sb, lawnmower_route(12))
    >>> inst = build_instance(kn, AnchorLayers.initial(12), start=(11, 11))
    >>> inst.start.id, inst.n_waypoints > 0
    ('wp_r11_c11', True)
    """
    n = knowledge.n
    if not (0 <= start[0] < n and 0 <= start[1] < n):
        raise ReconInputError(f"start {start} is outside the {n}x{n} grid")
    hset = generate_hypotheses(knowledge, layers, beta)
    cells = [c for c in waypoints_of_interest(hset, knowledge) if c != start]
    where = {c: i for i, c in enumerate(cells)}
    covers: list[list[int]] = [[] for _ in cells]
    used: dict[int, int] = {}
    for h in hset.open:
        for c in h.cells:
            i = where.get(c)
            if i is not None:
                covers[i].append(used.setdefault(h.id, len(used)))
    kept = sorted(used, key=used.__getitem__)
    hyps = tuple(
        Hypothesis(used[k], h.a, h.b, h.cells, h.status, h.weight)
        for k in kept
        for h in (hset.hypotheses[k],)
    )
    side = knowledge.side_m
    return ReconInstance(
        start=Waypoint.of_cell(start, n, side),
        waypoints=tuple(Waypoint.of_cell(c, n, side) for c in cells),
        hypotheses=hyps,
        coverage=tuple(tuple(cov) for cov in covers),
        lam=float(lam),
        n=n,
        side_m=side,
        budget=budget,
        beta=float(beta),
    )
