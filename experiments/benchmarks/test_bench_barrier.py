"""Micro-benchmark: the smallest open barrier after the lawnmower (the barrier check's cost).

Run: ``python -m pytest experiments/benchmarks --benchmark-enable``.
"""

from __future__ import annotations

import pytest

from recon_opt.models import Knowledge
from recon_opt.world.barrier import minimum_barrier
from recon_opt.world.seabed import random_seabed
from recon_opt.world.survey import lawnmower_route, observe_route


@pytest.mark.parametrize("n", [20, 50])
@pytest.mark.parametrize("seed", [0, 1, 2])
def test_minimum_barrier_after_lawnmower(benchmark, n: int, seed: int) -> None:  # type: ignore[no-untyped-def]
    """Minimum vertex cut of the grid of cells not known complex, after phase 1."""
    sb = random_seabed(n, 0.5, 2.0, seed)
    kn = observe_route(Knowledge.unknown(n), sb, lawnmower_route(n))
    barrier = benchmark(minimum_barrier, kn)
    assert barrier is None or all(kn.unknown_mask[c] for c in barrier)
