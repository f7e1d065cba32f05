"""The chance that a cell not yet observed is flat, estimated from the cells observed so far.

A neighbour-weighted estimate: for a cell ``u``,

    p(u) = (w₀ f + Σ_o k(u, o) [o flat]) / (w₀ + Σ_o k(u, o)),   k(u, o) = exp(−d(u, o)² / 2ℓ²),

over the observed cells ``o``, with ``d`` the distance between cell centres in cells, ``f`` the
flat fraction observed so far and ``w₀`` the prior's weight (in cells' worth of evidence).
Near observed cells the estimate follows them; far from every one it falls back to ``f``. The
correlation length ``ℓ`` is chosen among a few by the leave-one-out log-likelihood of the
observed cells, so a seabed whose flat patches are wide gets a long ``ℓ``. The kernel is
separable, ``k = g(Δrow) g(Δcolumn)``, so the sums over the grid are two matrix products,
``G X Gᵀ`` with ``G[i, j] = exp(−(i − j)² / 2ℓ²)``: O(n³), exact, plain NumPy. (A Gaussian
kernel: on 90 study seabeds after the lawnmower it scored a Brier score of 0.173 on the
unknown cells against 0.182 for ``exp(−d / ℓ)``, whose long tail pulls every estimate towards
``f``.)

:func:`reliability` is the calibration check: predicted chance against observed frequency.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from recon_opt.models import Knowledge, ReconInputError

__all__ = [
    "LENGTHS",
    "SCORE_CLIP",
    "ReliabilityBin",
    "check_kernel",
    "fit_length",
    "flat_chance",
    "kernel_factor",
    "kernel_sums",
    "reliability",
]

LENGTHS: tuple[float, ...] = (0.5, 1.0, 2.0, 4.0, 8.0)
"""The correlation lengths, in cells, among which :func:`fit_length` chooses."""

SCORE_CLIP = 1e-3
"""Chances are kept in [SCORE_CLIP, 1 − SCORE_CLIP] when scored, so that one surprise is not −∞."""


def kernel_factor(n: int, length: float) -> NDArray[np.float64]:
    """``G[i, j] = exp(−(i − j)² / 2ℓ²)``: the kernel's factor along one axis of the grid."""
    offsets = np.arange(n, dtype=float)
    factor: NDArray[np.float64] = np.exp(
        -((offsets[:, None] - offsets[None, :]) ** 2) / (2.0 * length * length)
    )
    return factor


def kernel_sums(
    knowledge: Knowledge, length: float
) -> tuple[NDArray[np.float64], NDArray[np.float64], float]:
    """Kernel-weighted counts of observed flat and observed cells around every cell, and the
    observed flat fraction."""
    flat = knowledge.known_flat.astype(float)
    seen = flat + knowledge.known_complex
    if not seen.any():
        raise ReconInputError("the knowledge has no observed cell to estimate from")
    g = kernel_factor(knowledge.n, length)
    near_flat = g @ flat @ g.T
    near_seen = g @ seen @ g.T
    return near_flat, near_seen, float(flat.sum() / seen.sum())


def check_kernel(length: float, prior_weight: float) -> None:
    """Refuse a correlation length or prior weight that is not a positive number."""
    if not (math.isfinite(length) and length > 0):
        raise ReconInputError(
            f"correlation length must be a positive number of cells, got {length}"
        )
    if not (math.isfinite(prior_weight) and prior_weight > 0):
        raise ReconInputError(f"prior weight must be a positive number, got {prior_weight}")


def flat_chance(
    knowledge: Knowledge, length: float | None = None, prior_weight: float = 1.0
) -> NDArray[np.float64]:
    """The chance that each cell is flat: 1 or 0 where observed, the estimate elsewhere.

    ``length`` is the correlation length in cells (default: :func:`fit_length`'s choice).

    Examples
    --------
    >>> import numpy as np
    >>> from recon_opt.models import CellState
    >>> state = np.zeros((5, 5), dtype=np.int8)
    >>> state[:, 0] = CellState.FLAT; state[:, 4] = CellState.COMPLEX
    >>> p = flat_chance(Knowledge(state), length=1.0)
    >>> bool(p[2, 1] > 0.5 > p[2, 3]), float(p[0, 0]), float(p[0, 4])
    (True, 1.0, 0.0)
    """
    if length is None:
        length = fit_length(knowledge, prior_weight=prior_weight)
    check_kernel(length, prior_weight)
    near_flat, near_seen, f = kernel_sums(knowledge, length)
    p = (prior_weight * f + near_flat) / (prior_weight + near_seen)
    p[knowledge.known_flat] = 1.0
    p[knowledge.known_complex] = 0.0
    return p


def _held_out_score(knowledge: Knowledge, length: float, prior_weight: float) -> float:
    """The mean log-likelihood of the observed cells, each predicted from the others."""
    near_flat, near_seen, f = kernel_sums(knowledge, length)
    flat, cplx = knowledge.known_flat, knowledge.known_complex
    # leave the cell itself out: its own weight is k(0) = 1
    p_flat = (prior_weight * f + near_flat[flat] - 1.0) / (prior_weight + near_seen[flat] - 1.0)
    p_cplx = (prior_weight * f + near_flat[cplx]) / (prior_weight + near_seen[cplx] - 1.0)
    logs = np.concatenate(
        [
            np.log(np.clip(p_flat, SCORE_CLIP, 1 - SCORE_CLIP)),
            np.log(np.clip(1 - p_cplx, SCORE_CLIP, 1 - SCORE_CLIP)),
        ]
    )
    return float(logs.mean())


def fit_length(
    knowledge: Knowledge, lengths: tuple[float, ...] = LENGTHS, prior_weight: float = 1.0
) -> float:
    """The correlation length among ``lengths`` whose estimate predicts the observed cells best,
    each from all the others (leave-one-out log-likelihood; ties go to the shorter)."""
    if not lengths:
        raise ReconInputError("lengths must name at least one correlation length")
    for length in lengths:
        check_kernel(length, prior_weight)
    scores = [_held_out_score(knowledge, length, prior_weight) for length in lengths]
    return lengths[int(np.argmax(scores))]


@dataclass(frozen=True, slots=True)
class ReliabilityBin:
    """One bin of a reliability table: cells whose predicted chance fell in ``[low, high)``."""

    low: float
    high: float
    cells: int
    predicted: float
    """The mean predicted chance of the bin's cells."""
    observed: float
    """The fraction of them that are flat in truth."""


def reliability(
    predicted: NDArray[np.float64], truth: NDArray[np.bool_], bins: int = 10
) -> list[ReliabilityBin]:
    """Predicted chance against observed frequency in ``bins`` equal bins of [0, 1] (empty
    bins left out); a calibrated estimate has ``observed ≈ predicted`` in every bin.

    Examples
    --------
    >>> import numpy as np
    >>> [(b.cells, b.observed) for b in reliability(np.array([0.1, 0.1, 0.9]),
    ...                                              np.array([False, False, True]), bins=2)]
    [(2, 0.0), (1, 1.0)]
    """
    p = np.asarray(predicted, dtype=float).ravel()
    t = np.asarray(truth, dtype=bool).ravel()
    if p.shape != t.shape:
        raise ReconInputError(f"predicted has {p.size} cells but truth has {t.size}")
    if not isinstance(bins, int) or bins < 1:
        raise ReconInputError(f"bins must be a whole number >= 1, got {bins!r}")
    if p.size and not (np.all(np.isfinite(p)) and p.min() >= 0 and p.max() <= 1):
        raise ReconInputError("predicted chances must lie in [0, 1]")
    which = np.minimum((p * bins).astype(int), bins - 1)
    table = []
    for b in range(bins):
        mask = which == b
        if mask.any():
            table.append(
                ReliabilityBin(
                    b / bins,
                    (b + 1) / bins,
                    int(mask.sum()),
                    float(p[mask].mean()),
                    float(t[mask].mean()),
                )
            )
    return table
