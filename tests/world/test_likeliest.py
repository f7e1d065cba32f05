"""The likeliest paths: valid corridors, least cost against networkx, blocked sides, weights
and pulls."""

from __future__ import annotations

import itertools
import math

import networkx as nx
import numpy as np
import pytest

from recon_opt.models import Cell, CellState, Knowledge
from recon_opt.world.flat_chance import flat_chance
from recon_opt.world.likeliest import likeliest_path
from tests.conftest import knowledge_from_text
from tests.marks import fast_first


def _doubt(knowledge: Knowledge, chance: np.ndarray, weight: float) -> np.ndarray:
    d = weight * -np.log(np.clip(chance, 1e-9, 1.0))
    d[knowledge.known_flat] = 0.0
    return d


def _reference(
    knowledge: Knowledge, chance: np.ndarray, weight: float, pos: Cell, pull: float
) -> float:
    """The least cost of the module's rule, by networkx over an explicit graph."""
    n = knowledge.n
    open_ = ~knowledge.known_complex
    doubt = _doubt(knowledge, chance, weight)
    enter = {
        (r, c): doubt[r, c] + pull * math.dist((r, c), pos) / n
        for r, c in itertools.product(range(n), repeat=2)
    }
    g: nx.DiGraph[object] = nx.DiGraph()
    for r, c in itertools.product(range(n), repeat=2):
        if not open_[r, c]:
            continue
        if c == 0:
            g.add_edge("s", (r, c), weight=1.0 + enter[(r, c)])
        if c == n - 1:
            g.add_edge((r, c), "t", weight=0.0)
        for dr, dc in itertools.product((-1, 0, 1), repeat=2):
            nr, nc = r + dr, c + dc
            if (dr, dc) == (0, 0) or not (0 <= nr < n and 0 <= nc < n) or not open_[nr, nc]:
                continue
            w = math.hypot(dr, dc) + enter[(nr, nc)]
            if dr and dc:
                if not (open_[r, nc] and open_[nr, c]):
                    continue
                w += doubt[r, nc] + doubt[nr, c]
            g.add_edge((r, c), (nr, nc), weight=w)
    return float(nx.shortest_path_length(g, "s", "t", weight="weight"))


def _cost(
    path: list[Cell],
    knowledge: Knowledge,
    chance: np.ndarray,
    weight: float,
    pos: Cell,
    pull: float,
) -> float:
    n = knowledge.n
    doubt = _doubt(knowledge, chance, weight)

    def enter(c: Cell) -> float:
        return float(doubt[c]) + pull * math.dist(c, pos) / n

    total = 1.0 + enter(path[0])
    for a, b in itertools.pairwise(path):
        total += math.dist(a, b) + enter(b)
        if a[0] != b[0] and a[1] != b[1]:
            total += float(doubt[a[0], b[1]] + doubt[b[0], a[1]])
    return total


def _random_knowledge(rng: np.random.Generator, n: int) -> Knowledge:
    state = rng.choice(
        [CellState.UNKNOWN, CellState.FLAT, CellState.COMPLEX], size=(n, n), p=[0.5, 0.3, 0.2]
    ).astype(np.int8)
    return Knowledge(state, 100.0 * n)


@pytest.mark.parametrize(
    ("seed", "weight", "pull"),
    fast_first([(s, w, p) for s in range(6) for w, p in ((1.0, 0.0), (4.0, 1.0), (0.5, 3.0))], 6),
)
def test_the_path_is_a_least_cost_corridor(seed: int, weight: float, pull: float) -> None:
    """On random 7 × 7 knowledge the path joins the sides through cells not known complex,
    steps to neighbours (a diagonal only past two open cells), and costs what networkx's
    least path costs on the same graph."""
    rng = np.random.default_rng(seed)
    k = _random_knowledge(rng, 7)
    chance = np.where(k.unknown_mask, rng.uniform(0.05, 0.95, (7, 7)), k.known_flat * 1.0)
    pos = (int(rng.integers(7)), int(rng.integers(7)))
    path = likeliest_path(k, chance, weight, pos, pull)
    if path is None:
        with pytest.raises(nx.NetworkXNoPath):
            _reference(k, chance, weight, pos, pull)
        return
    assert path[0][1] == 0
    assert path[-1][1] == 6
    for a, b in itertools.pairwise(path):
        assert max(abs(a[0] - b[0]), abs(a[1] - b[1])) == 1
        if a[0] != b[0] and a[1] != b[1]:
            assert not k.known_complex[a[0], b[1]]
            assert not k.known_complex[b[0], a[1]]
    assert not any(k.known_complex[c] for c in path)
    assert _cost(path, k, chance, weight, pos, pull) == pytest.approx(
        _reference(k, chance, weight, pos, pull)
    )


def test_no_path_when_complex_cells_close_the_sides() -> None:
    """A column known complex leaves no path."""
    k = knowledge_from_text("?#?\n?#?\n?#?")
    assert likeliest_path(k, flat_chance(k, 1.0), 1.0) is None


def test_weight_prefers_known_flat_cells_and_pull_the_vehicle() -> None:
    """Unknown cells at even odds: the row of known flat cells is the path; with the flat row
    gone, a pull draws the path to the vehicle's row."""
    k = knowledge_from_text("?????\n.....\n?????\n?????\n?????")
    chance = np.where(k.unknown_mask, 0.5, 1.0)
    assert likeliest_path(k, chance, 1.0) == [(1, c) for c in range(5)]
    unknown = Knowledge.unknown(5)
    pulled = likeliest_path(unknown, np.full((5, 5), 0.5), 1.0, (4, 2), 3.0)
    assert pulled == [(4, c) for c in range(5)]
