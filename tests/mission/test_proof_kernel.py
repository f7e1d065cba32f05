"""The compiled route of a barrier check: its cost is the expected metres by definition, and
its local search returns a local optimum no better than the best route of all."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from recon_opt.mission.proof_kernel import improve_route, route_cost


def _instance(seed: int, m: int) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """``m`` cells and the vehicle at random points; each leg sees a random set of cells, the
    cell it flies to always among them."""
    rng = np.random.default_rng(seed)
    points = rng.uniform(0, 10, size=(m + 1, 2))
    length = np.hypot(*(points[:, None, :] - points[None, :, :]).transpose(2, 0, 1)) * 100
    k = m + 1
    seen = rng.random((k, k, m)) < 0.2
    for b in range(1, k):
        seen[:, b, b - 1] = True
    seen[np.arange(k), np.arange(k)] = False
    pairs, cells = np.nonzero(seen.reshape(k * k, m))
    start = np.searchsorted(pairs, np.arange(k * k + 1))
    stay = rng.uniform(0.2, 0.95, size=m)
    return length, start, cells, stay


def _by_definition(order, length, start, cells, stay) -> float:  # type: ignore[no-untyped-def]
    """Each leg flown with the chance that every cell seen before it is complex."""
    k = length.shape[0]
    seen: set[int] = set()
    at, running, total = 0, 1.0, 0.0
    for i in order:
        if i in seen:
            continue
        total += running * length[at, i + 1]
        for cell in cells[start[at * k + i + 1] : start[at * k + i + 2]]:
            if int(cell) not in seen:
                seen.add(int(cell))
                running *= stay[cell]
        at = i + 1
    return total


@pytest.mark.parametrize("seed", range(20))
def test_the_cost_is_the_expected_metres(seed: int) -> None:
    m = 2 + seed % 6
    length, start, cells, stay = _instance(seed, m)
    order = np.random.default_rng(seed).permutation(m).astype(np.int64)
    assert route_cost(order, length, start, cells, stay) == _by_definition(
        order, length, start, cells, stay
    )


@pytest.mark.parametrize("seed", range(20))
def test_the_search_finds_a_local_optimum_within_the_best(seed: int) -> None:
    """A permutation, its own cost, no worse than where it started, no move better by more
    than 1e-9 m, and no better than the best of every order (brute force)."""
    m = 2 + seed % 5
    length, start, cells, stay = _instance(seed, m)
    first = np.arange(m, dtype=np.int64)
    order, cost = improve_route(first, length, start, cells, stay, 10**6)
    assert sorted(order.tolist()) == list(range(m))
    assert cost == route_cost(order, length, start, cells, stay)
    assert cost <= route_cost(first, length, start, cells, stay)
    best = min(
        route_cost(np.array(p, dtype=np.int64), length, start, cells, stay)
        for p in itertools.permutations(range(m))
    )
    assert cost >= best - 1e-9
    for i, j in itertools.permutations(range(m), 2):
        moved = order.tolist()
        moved.insert(j, moved.pop(i))
        trials = [moved]
        if i < j:
            trials.append([*order[:i], *order[i : j + 1][::-1], *order[j + 1 :]])
        for trial in trials:
            assert route_cost(np.array(trial, dtype=np.int64), length, start, cells, stay) >= (
                cost - 1e-9
            )


def test_the_search_stops_at_its_moves() -> None:
    """With one move allowed, at most one route is tried: the result is the start or its
    first neighbour."""
    length, start, cells, stay = _instance(3, 6)
    first = np.arange(6, dtype=np.int64)
    order, _cost = improve_route(first, length, start, cells, stay, 1)
    assert order.tolist() in ([0, 1, 2, 3, 4, 5], [1, 0, 2, 3, 4, 5])
