"""Phase-2 formulation: hypotheses, waypoints of interest, rewards → ReconInstance (SPEC §3)."""

from __future__ import annotations

import math
from collections import defaultdict
from collections.abc import Sequence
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
from recon_opt.models.checks import check_positive
from recon_opt.models.grid import supercover
from recon_opt.world.sizes import check_hypotheses_fit, check_waypoints_fit
from recon_opt.world.swath import Swath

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


def _states(
    cell_sets: list[tuple[Cell, ...]], knowledge: Knowledge
) -> tuple[list[HypothesisStatus], NDArray[np.float64]]:
    """Status and known-flat fraction of each cell set, in one pass over the grid."""
    sizes = np.fromiter(map(len, cell_sets), dtype=np.int64, count=len(cell_sets))
    cells = np.array([c for cs in cell_sets for c in cs], dtype=np.int64).reshape(-1, 2)
    values = knowledge.state[cells[:, 0], cells[:, 1]]
    starts = np.concatenate(([0], np.cumsum(sizes)[:-1]))
    flat = np.add.reduceat((values == CellState.FLAT).astype(np.int64), starts)
    complex_ = np.add.reduceat((values == CellState.COMPLEX).astype(np.int64), starts)
    status = [
        HypothesisStatus.DISCARDED
        if c
        else (HypothesisStatus.CONFIRMED if f == s else HypothesisStatus.OPEN)
        for c, f, s in zip(complex_.tolist(), flat.tolist(), sizes.tolist(), strict=True)
    ]
    return status, flat / sizes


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
    gaps = [
        (
            layers.column_anchors(knowledge, cols[i]),
            layers.column_anchors(knowledge, cols[i + 1]),
            layers.gap_anchors(knowledge, i),
        )
        for i in range(len(cols) - 1)
    ]
    check_hypotheses_fit(
        [len(a) * len(b) + len(g) * (len(a) + len(b)) for a, b, g in gaps], knowledge.n
    )
    pairs: list[tuple[Cell, Cell, int]] = []
    for i, (left, right, middle) in enumerate(gaps):
        pairs.extend((a, b, i) for a in left for b in right)
        pairs.extend((a, g, i) for g in middle for a in left)
        pairs.extend((g, b, i) for g in middle for b in right)
    if not pairs:
        return HypothesisSet((), ())
    cell_sets = [supercover(a, b) for a, b, _ in pairs]
    status, frac = _states(cell_sets, knowledge)
    weights = (1.0 + beta * frac).tolist()
    hyps = [
        Hypothesis(k, a, b, cells, s, w)
        for k, ((a, b, _), cells, s, w) in enumerate(
            zip(pairs, cell_sets, status, weights, strict=True)
        )
    ]
    return HypothesisSet(tuple(hyps), tuple(p[2] for p in pairs))


def _interest_cells_of_gap(hyps: list[Hypothesis], n: int) -> NDArray[np.int64]:
    """Intersection, nearest-intersection midpoint and lone-midpoint cells of one gap's
    hypotheses (:func:`~recon_opt.world.crossings.interest_cells`), as sorted flat indices."""
    from recon_opt.world.crossings import interest_cells  # numba, imported when first needed

    ends = np.array(
        [[2 * h.a[1] + 1, 2 * h.a[0] + 1, 2 * h.b[1] + 1, 2 * h.b[0] + 1] for h in hyps],
        dtype=np.int64,
    ).reshape(-1, 4)
    return interest_cells(ends, n)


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
    n = knowledge.n
    flat = [_interest_cells_of_gap(by_gap[gap], n) for gap in sorted(by_gap)]
    if not flat:
        return ()
    cells = np.unique(np.concatenate(flat))
    cells = cells[knowledge.unknown_mask.ravel()[cells]]
    return tuple(zip((cells // n).tolist(), (cells % n).tolist(), strict=True))


def _waypoints_in_view(
    cells: list[Cell], knowledge: Knowledge, swath: Swath | None
) -> dict[Cell, list[int]]:
    """Per unknown cell, the waypoints (indices into ``cells``) in whose view it lies."""
    if swath is None:
        return {c: [i] for i, c in enumerate(cells)}
    unknown = knowledge.unknown_mask
    in_view: dict[Cell, list[int]] = defaultdict(list)
    for i, w in enumerate(cells):
        for c in swath.view(w):
            if unknown[c]:
                in_view[c].append(i)
    return in_view


def _coverage(
    hset: HypothesisSet, cells: list[Cell], in_view: dict[Cell, list[int]]
) -> tuple[list[list[int]], dict[int, int]]:
    """Per waypoint, the open hypotheses it covers, numbered from 0 in the order first
    covered; and those numbers by the hypotheses' ids."""
    covers: list[list[int]] = [[] for _ in cells]
    used: dict[int, int] = {}
    for h in hset.open:
        for i in dict.fromkeys(i for c in h.cells for i in in_view.get(c, ())):
            covers[i].append(used.setdefault(h.id, len(used)))
    return covers, used


def build_instance(
    knowledge: Knowledge,
    layers: AnchorLayers,
    start: Cell,
    lam: float = DEFAULT_LAMBDA,
    beta: float = DEFAULT_BETA,
    budget: float | None = None,
    hypotheses: HypothesisSet | None = None,
    swath: Swath | None = None,
    no_fly: Sequence[Cell] = (),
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
    hypotheses
        The round's hypotheses if already generated (``generate_hypotheses(knowledge,
        layers, beta)``); default: generated here.
    swath
        What the vehicle's sonar observes: a waypoint covers every open hypothesis with an
        unknown cell in view of it (:meth:`Swath.view`); default None, the waypoint's own cell
        (the same as the paper's sonar over 100 m cells).
    no_fly
        The cells no vehicle may go to: the legs around them are the instance's distances.

    Returns
    -------
    ReconInstance
        Waypoints are the unknown waypoints of interest; the hypotheses are
        the open ones that some waypoint covers, renumbered from 0.

    Examples
    --------
    >>> from recon_opt.world.seabed import random_seabed
    >>> from recon_opt.world.survey import lawnmower_route, observe_route
    >>> sb = random_seabed(n=12, flat_fraction=0.5, seed=3)
    >>> kn = observe_route(Knowledge.unknown(12), sb, lawnmower_route(12))
    >>> inst = build_instance(kn, AnchorLayers.initial(12), start=(11, 11))
    >>> inst.start.id, inst.n_waypoints > 0
    ('wp_r11_c11', True)
    """
    n = knowledge.n
    if not (0 <= start[0] < n and 0 <= start[1] < n):
        raise ReconInputError(f"start {start} is outside the {n}x{n} grid")
    check_positive(lam, "lam (λ)")
    check_waypoints_fit(int(knowledge.unknown_mask.sum()))
    hset = generate_hypotheses(knowledge, layers, beta) if hypotheses is None else hypotheses
    cells = [c for c in waypoints_of_interest(hset, knowledge) if c != start]
    covers, used = _coverage(hset, cells, _waypoints_in_view(cells, knowledge, swath))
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
        no_fly=tuple(no_fly),
    )
