"""Shortest paths over distance matrices that may break the triangle inequality."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from recon_opt.solver.shortest import shortest_distances, shortest_route


def _length(d: np.ndarray, route: list[int]) -> float:
    return float(sum(d[a, b] for a, b in itertools.pairwise(route)))


def _brute_shortest(d: np.ndarray, s: int, t: int) -> float:
    inner = [v for v in range(d.shape[0]) if v not in (s, t)]
    return min(
        _length(d, [s, *mid, t])
        for k in range(len(inner) + 1)
        for sub in itertools.combinations(inner, k)
        for mid in itertools.permutations(sub)
    )


@pytest.mark.parametrize("seed", range(30))
def test_shortest_paths_equal_brute_force(seed: int) -> None:
    """Random non-negative matrices with zeros and stretched arcs: every pair by enumeration."""
    rng = np.random.default_rng(seed)
    n = int(rng.integers(2, 7))
    d = rng.uniform(0, 10, size=(n, n)) * (rng.random((n, n)) < 0.8)
    np.fill_diagonal(d, 0.0)
    reach = shortest_distances(d)
    for s, t in itertools.permutations(range(n), 2):
        best = _brute_shortest(d, s, t)
        assert reach[s, t] == pytest.approx(best)
        route = shortest_route(d, s, t)
        assert (route[0], route[-1]) == (s, t)
        assert len(set(route)) == len(route)
        assert _length(d, route) == pytest.approx(best)


def test_direct_arc_kept_on_ties() -> None:
    """A detour exactly as short as the direct arc is not taken."""
    d = np.array([[0.0, 1.0, 2.0], [1.0, 0.0, 1.0], [2.0, 1.0, 0.0]])
    assert shortest_route(d, 0, 2) == [0, 2]
