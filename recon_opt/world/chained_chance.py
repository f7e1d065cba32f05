"""The chance that several unknown cells are all flat, or all complex, each conditioned on the
ones before it.

:func:`~recon_opt.world.flat_chance.flat_chance` gives each cell's chance alone; taken as
independent, a corridor of ``k`` unknown cells at ``p`` each holds with ``p^k``.  On a seabed
whose flat patches are wide that is far too low: once the first cells of a run are flat, the
next are likelier flat too.  The chain rule on the kernel estimate conditions each cell on the
earlier ones having come out as wished, by counting them among the observed cells:

    p(u_i flat | u_1 … u_{i−1} flat) = (w₀ f + F(u_i) + K_i) / (w₀ + S(u_i) + K_i),
    p(u_i complex | u_1 … u_{i−1} complex) = 1 − (w₀ f + F(u_i)) / (w₀ + S(u_i) + K_i),

with ``F`` and ``S`` the kernel-weighted counts of observed flat and observed cells around
``u_i`` (:func:`~recon_opt.world.flat_chance.kernel_sums`), ``K_i = c Σ_{j<i} k(u_i, u_j)`` and
``w₀``, ``f`` and the correlation length ``ℓ`` as the single-cell estimate's.  An earlier cell
counts ``c`` times, the *chain weight*: ``ℓ`` is chosen on the survey's lines and is shorter
than a smooth seabed's patches, so with ``c = 1`` a chain of cells holds far more often than
it predicts.  :func:`fit_chain_weight` chooses ``c`` as the length is chosen, by the
leave-one-out log-likelihood of observed cells: each observed cell beside an observed flat one
predicted from the others, that neighbour counted ``c`` times.  A cell with no earlier one
near it keeps its own chance; a run of cells close together holds about as often as its first
cell.  The product of these conditionals is the chance that every cell comes out as
wished, in the order the route observes them.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Iterable, Sequence

import numpy as np
from numpy.typing import NDArray

from recon_opt.models import Cell, Knowledge, ReconInputError
from recon_opt.world.flat_chance import check_kernel, fit_length, kernel_factor, kernel_sums
from recon_opt.world.survey import cells_along
from recon_opt.world.swath import Swath

__all__ = ["CHAIN_WEIGHTS", "ChainedChance", "fit_chain_weight"]

CHAIN_WEIGHTS: tuple[float, ...] = (1.0, 2.0, 4.0, 8.0, 16.0)
"""The chain weights among which :func:`fit_chain_weight` chooses."""
_CLIP = 1e-3
"""Chances are kept in [_CLIP, 1 − _CLIP] when scored, so that one surprise is not −∞."""


def fit_chain_weight(
    knowledge: Knowledge,
    length: float,
    prior_weight: float = 1.0,
    weights: tuple[float, ...] = CHAIN_WEIGHTS,
) -> float:
    """The chain weight among ``weights`` that predicts best each observed cell beside an
    observed flat cell (4-adjacent) from all the other observed cells, that neighbour counted
    ``c`` times (leave-one-out log-likelihood; ties go to the smaller); the smallest weight when
    no such pair is observed."""
    return _fitted_weight(knowledge, kernel_sums(knowledge, length), length, prior_weight, weights)


def _fitted_weight(
    knowledge: Knowledge,
    sums: tuple[NDArray[np.float64], NDArray[np.float64], float],
    length: float,
    prior_weight: float,
    weights: tuple[float, ...],
) -> float:
    """:func:`fit_chain_weight` from the knowledge's kernel ``sums`` at ``length``."""
    near_flat, near_seen, f = sums
    flat, seen = knowledge.known_flat, knowledge.known_flat | knowledge.known_complex
    pair = math.exp(-1.0 / (2.0 * length * length))  # the kernel between 4-adjacent cells
    scores = np.zeros(len(weights))
    n = knowledge.n
    for dr, dc in ((0, 1), (1, 0), (0, -1), (-1, 0)):
        a = (slice(max(0, -dr), n - max(0, dr)), slice(max(0, -dc), n - max(0, dc)))
        b = (slice(max(0, dr), n + min(0, dr)), slice(max(0, dc), n + min(0, dc)))
        both = flat[a] & seen[b]
        if not both.any():
            continue
        b_flat = flat[b][both]
        rest_flat = prior_weight * f + near_flat[b][both] - b_flat - pair
        rest_seen = prior_weight + near_seen[b][both] - 1.0 - pair
        for i, c in enumerate(weights):
            p = np.clip((rest_flat + c * pair) / (rest_seen + c * pair), _CLIP, 1.0 - _CLIP)
            scores[i] += float(np.log(np.where(b_flat, p, 1.0 - p)).sum())
    return weights[int(np.argmax(scores))]


class ChainedChance:
    """Chances of sets of unknown cells, each cell conditioned on the earlier ones.

    Parameters
    ----------
    knowledge
        What is known: the observed cells the estimate counts.
    length
        The kernel's correlation length in cells; default :func:`fit_length`'s choice.
    weight
        The chain weight ``c``, at least 0 (0: the cells independent); default
        :func:`fit_chain_weight`'s choice.
    prior_weight
        The prior's weight ``w₀``, as :func:`~recon_opt.world.flat_chance.flat_chance`'s.

    Examples
    --------
    >>> import numpy as np
    >>> from recon_opt.models import CellState
    >>> state = np.zeros((6, 6), dtype=np.int8)
    >>> state[:, 0] = CellState.FLAT; state[:3, 5] = CellState.COMPLEX
    >>> chain = ChainedChance(Knowledge(state), length=2.0, weight=4.0)
    >>> row = [(4, c) for c in range(1, 5)]
    >>> alone = [chain.conditional(c, [], True) for c in row]
    >>> chained = chain.chance(row, True)
    >>> bool(chained > float(np.prod(alone)))
    True
    """

    def __init__(
        self,
        knowledge: Knowledge,
        length: float | None = None,
        weight: float | None = None,
        prior_weight: float = 1.0,
    ):
        self.knowledge = knowledge
        self.length = fit_length(knowledge, prior_weight=prior_weight) if length is None else length
        check_kernel(self.length, prior_weight)
        if weight is not None and not (math.isfinite(weight) and weight >= 0):
            raise ReconInputError(f"chain weight must be a number >= 0, got {weight!r}")
        sums = kernel_sums(knowledge, self.length)
        self.weight = (
            _fitted_weight(knowledge, sums, self.length, prior_weight, CHAIN_WEIGHTS)
            if weight is None
            else weight
        )
        self.near_flat, self.near_seen, self.flat_fraction = sums
        self.prior_weight = prior_weight
        self._g = kernel_factor(knowledge.n, self.length)
        self._rows: list[list[float]] = self._g.tolist()
        self._flat, self._complex = knowledge.known_flat, knowledge.known_complex
        self._unknown = knowledge.unknown_mask

    def conditional(self, cell: Cell, earlier: Iterable[Cell], flat: bool) -> float:
        """The chance that ``cell`` is flat (``flat``) or complex, given that every cell of
        ``earlier`` is; 1 or 0 for an observed cell."""
        if self._flat[cell] or self._complex[cell]:
            return float(self._flat[cell] == flat)
        rows, cols = self._rows[cell[0]], self._rows[cell[1]]
        near = self.weight * sum(rows[r] * cols[c] for r, c in earlier)
        prior = self.prior_weight * self.flat_fraction + float(self.near_flat[cell])
        seen = self.prior_weight + float(self.near_seen[cell]) + near
        return (prior + near) / seen if flat else 1.0 - prior / seen

    def chance(self, cells: Sequence[Cell], flat: bool) -> float:
        """The chance that every cell of ``cells`` is flat (``flat``) or complex, conditioned in
        their order."""
        total, earlier = 1.0, list[Cell]()
        for cell in cells:
            total *= self.conditional(cell, earlier, flat)
            if self._unknown[cell]:
                earlier.append(cell)
        return total

    def along(
        self, route: Sequence[Cell], cells: Iterable[Cell], flat: bool, swath: Swath | None = None
    ) -> tuple[float, float]:
        """The expected metres of flying ``route`` until one of ``cells`` is observed not to be
        flat (``flat``) or complex, and the chance that all of them are; a leg observes what
        ``swath`` says (default: the cells it touches).  Cells the route does not observe count
        in the chance after those it does."""
        pending = {c for c in cells if self._unknown[c]}
        earlier: list[Cell] = []
        running, expected = 1.0, 0.0
        for a, b in itertools.pairwise(route):
            expected += running * math.dist(a, b) * self.knowledge.cell_m
            for c in cells_along([a, b], swath):
                if c in pending:
                    pending.discard(c)
                    running *= self.conditional(c, earlier, flat)
                    earlier.append(c)
        for c in sorted(pending):
            running *= self.conditional(c, earlier, flat)
            earlier.append(c)
        return expected, running
