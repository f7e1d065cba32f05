"""The chance that a cell is flat: the FFT sums against direct double sums, the held-out choice
of the correlation length against a direct leave-one-out, calibration, bad input."""

from __future__ import annotations

import math

import numpy as np
import pytest

from recon_opt.mission.loop import run_phase1
from recon_opt.models import CellState, Knowledge, ReconInputError
from recon_opt.world.flat_chance import LENGTHS, fit_length, flat_chance, reliability
from recon_opt.world.seabed import random_seabed


def _random_knowledge(seed: int, n: int = 6) -> Knowledge:
    rng = np.random.default_rng(seed)
    state = rng.choice([0, 1, 2], size=(n, n), p=[0.5, 0.25, 0.25]).astype(np.int8)
    state[0, 0], state[0, 1] = CellState.FLAT, CellState.COMPLEX
    return Knowledge(state)


def _direct_chance(k: Knowledge, cell: tuple[int, int], length: float, w0: float) -> float:
    seen = [(r, c) for r in range(k.n) for c in range(k.n) if k.state[r, c] != 0]
    f = sum(k.state[o] == CellState.FLAT for o in seen) / len(seen)
    num = w0 * f
    den = w0
    for o in seen:
        w = math.exp(-((o[0] - cell[0]) ** 2 + (o[1] - cell[1]) ** 2) / (2 * length**2))
        num += w * (k.state[o] == CellState.FLAT)
        den += w
    return num / den


@pytest.mark.parametrize("seed", range(6))
@pytest.mark.parametrize("length", [0.5, 2.0])
def test_the_estimate_is_the_formula(seed: int, length: float) -> None:
    """Every unknown cell's chance equals the double sum of the module's formula."""
    k = _random_knowledge(seed)
    p = flat_chance(k, length=length, prior_weight=1.5)
    for r, c in zip(*np.nonzero(k.unknown_mask), strict=True):
        assert p[r, c] == pytest.approx(_direct_chance(k, (r, c), length, 1.5), abs=1e-9)
    assert np.all(p[k.known_flat] == 1.0)
    assert np.all(p[k.known_complex] == 0.0)


def _w(s: tuple[int, int], o: tuple[int, int], length: float) -> float:
    return math.exp(-((s[0] - o[0]) ** 2 + (s[1] - o[1]) ** 2) / (2 * length**2))


def _direct_held_out(k: Knowledge, length: float) -> float:
    """Each observed cell predicted from all the others (the prior's fraction is that of every
    observed cell, as in the module), scored by its log-likelihood."""
    seen = [(int(r), int(c)) for r, c in zip(*np.nonzero(k.state != 0), strict=True)]
    flat = {o: bool(k.state[o] == CellState.FLAT) for o in seen}
    f = sum(flat.values()) / len(seen)
    logs = []
    for o in seen:
        others = [s for s in seen if s != o]
        num = f + sum(_w(s, o, length) * flat[s] for s in others)
        den = 1.0 + sum(_w(s, o, length) for s in others)
        q = min(max(num / den, 1e-3), 1 - 1e-3)
        logs.append(math.log(q if flat[o] else 1 - q))
    return sum(logs) / len(logs)


@pytest.mark.parametrize("seed", range(4))
def test_the_length_is_the_best_held_out(seed: int) -> None:
    """fit_length picks the length of the best leave-one-out log-likelihood, computed directly."""
    k = _random_knowledge(seed)
    scores = [_direct_held_out(k, length) for length in LENGTHS]
    assert fit_length(k) == LENGTHS[int(np.argmax(scores))]


def test_the_length_follows_the_seabed() -> None:
    """Two halves, each of one kind, observed but for a middle column: neighbours agree, so a
    length past the shortest; a checkerboard, where every neighbour disagrees: the longest, so
    that the estimate falls back to the flat fraction."""
    n = 12
    halves = np.full((n, n), CellState.COMPLEX, dtype=np.int8)
    halves[:, : n // 2] = CellState.FLAT
    halves[:, n // 2] = CellState.UNKNOWN
    assert fit_length(Knowledge(halves)) > min(LENGTHS)
    board = np.where((np.arange(n)[:, None] + np.arange(n)) % 2 == 0, 1, 2).astype(np.int8)
    assert fit_length(Knowledge(board)) == max(LENGTHS)


def test_better_than_the_flat_fraction_alone() -> None:
    """After the lawnmower on nine study seabeds, the estimate's Brier score on the unknown
    cells is below that of the observed flat fraction alone, and its reliability table rises."""
    ours, prior, predicted, truth = [], [], [], []
    for flat in (0.45, 0.55, 0.65):
        for corr in (1.0, 2.0, 3.0):
            sb = random_seabed(20, flat, corr, seed=1)
            k = run_phase1(sb).knowledge
            p = flat_chance(k)[k.unknown_mask]
            t = sb.flat[k.unknown_mask]
            f = k.known_flat.sum() / (k.known_flat.sum() + k.known_complex.sum())
            ours.append(np.mean((p - t) ** 2))
            prior.append(np.mean((f - t) ** 2))
            predicted.append(p)
            truth.append(t)
    assert np.mean(ours) < np.mean(prior)
    table = reliability(np.concatenate(predicted), np.concatenate(truth), bins=4)
    observed = [b.observed for b in table]
    assert observed == sorted(observed)


@pytest.mark.parametrize(
    ("call", "message"),
    [
        (lambda: flat_chance(Knowledge.unknown(4)), "no observed cell"),
        (lambda: flat_chance(_random_knowledge(0), length=0.0), "correlation length must be"),
        (lambda: flat_chance(_random_knowledge(0), length=math.nan), "correlation length must"),
        (lambda: flat_chance(_random_knowledge(0), prior_weight=-1.0), "prior weight must be"),
        (lambda: fit_length(_random_knowledge(0), lengths=()), "at least one correlation"),
        (lambda: reliability(np.zeros(3), np.zeros(2, dtype=bool)), "predicted has 3 cells"),
        (lambda: reliability(np.zeros(2), np.zeros(2, dtype=bool), bins=0), "bins must be"),
        (lambda: reliability(np.array([1.5]), np.array([True])), "must lie in"),
    ],
)
def test_bad_input(call: object, message: str) -> None:
    """Bad input is refused with the field and value."""
    with pytest.raises(ReconInputError, match=message):
        call()  # type: ignore[operator]
