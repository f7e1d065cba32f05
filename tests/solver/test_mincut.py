"""Minimum cuts of the connectivity separation, against SciPy's maximum flow."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import maximum_flow

from recon_opt.solver.mincut import ResidualGraph
from tests.marks import fast_first

SCALE = 10**6


def scipy_max_flow(n: int, tails, heads, caps, source: int, targets: list[int]) -> float:  # type: ignore[no-untyped-def]
    """Maximum flow into the targets together (a super-sink), in SciPy's integers."""
    sink = n
    rows = np.concatenate([tails, targets])
    cols = np.concatenate([heads, np.full(len(targets), sink)])
    data = np.concatenate([np.round(caps * SCALE), np.full(len(targets), 10 * SCALE)])
    graph = csr_matrix((data.astype(np.int32), (rows, cols)), shape=(n + 1, n + 1))
    return float(maximum_flow(graph, source, sink).flow_value) / SCALE


@pytest.mark.parametrize("seed", fast_first(range(150), 20))
def test_min_cut_matches_max_flow(seed: int) -> None:
    """A cut is returned exactly when the maximum flow is below the need; it separates the
    source from the targets and its capacity equals the maximum flow."""
    rng = np.random.default_rng(seed)
    n = int(rng.integers(2, 14))
    m = int(rng.integers(1, 4 * n))
    tails = rng.integers(0, n, size=m)
    heads = rng.integers(0, n, size=m)
    keep = tails != heads
    tails, heads = tails[keep], heads[keep]
    caps = np.round(rng.uniform(0, 1, size=tails.size), 3)
    source = 0
    targets = sorted({int(v) for v in rng.integers(1, n, size=int(rng.integers(1, 3)))})
    best = scipy_max_flow(n, tails, heads, caps, source, targets)
    graph = ResidualGraph(n, tails, heads, caps)
    for need in (best - 0.01, best + 0.01):
        inside = graph.min_cut(source, targets, need)
        if need <= best:
            assert inside is None
            continue
        assert inside is not None
        assert not inside[source]
        assert inside[targets].all()
        crossing = ~inside[tails] & inside[heads]
        assert caps[crossing].sum() == pytest.approx(best, abs=1e-6)


def test_target_at_the_source_needs_no_cut() -> None:
    graph = ResidualGraph(2, np.array([1]), np.array([0]), np.array([1.0]))
    assert graph.min_cut(0, [0], 1.0) is None


def test_smallest_sink_side() -> None:
    """Of two minimum cuts the one nearest the target is returned."""
    # 0 -> 1 -> 2 with capacity 0.5 on both: both cuts are minimal; the sink side is {2}
    graph = ResidualGraph(3, np.array([0, 1]), np.array([1, 2]), np.array([0.5, 0.5]))
    inside = graph.min_cut(0, [2], 1.0)
    assert inside is not None
    assert inside.tolist() == [False, False, True]
