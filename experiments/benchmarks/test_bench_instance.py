"""Micro-benchmark: formulating the phase-2 instance after the lawnmower.

Run: ``python -m pytest experiments/benchmarks --benchmark-enable``.
"""

from __future__ import annotations

import pytest

from recon_opt.models import AnchorLayers, Knowledge
from recon_opt.world.hypotheses import build_instance
from recon_opt.world.seabed import random_seabed
from recon_opt.world.survey import lawnmower_route, observe_route


@pytest.mark.parametrize("n", [20, 50])
@pytest.mark.parametrize("seed", [0, 1, 2])
def test_build_instance_after_lawnmower(benchmark, n: int, seed: int) -> None:  # type: ignore[no-untyped-def]
    """Lawnmower observation, hypotheses, waypoints of interest, coverage and distances."""
    sb = random_seabed(n, 0.5, 2.0, seed)

    def formulate() -> int:
        from recon_opt.world.seabed import supercover

        supercover.cache_clear()  # measure the cold path
        kn = observe_route(Knowledge.unknown(n), sb, lawnmower_route(n))
        return build_instance(kn, AnchorLayers.initial(n), (n - 1, n - 1)).n_waypoints

    assert benchmark(formulate) > 0


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_build_instance_with_many_anchors(benchmark, seed: int) -> None:  # type: ignore[no-untyped-def]
    """A late round on 20 × 20: the flat cells of four more columns are discovered anchors
    (about 1000 hypotheses per gap: the pairwise intersections dominate)."""
    n = 20
    sb = random_seabed(n, 0.65, 3.0, seed)
    kn = observe_route(Knowledge.unknown(n), sb, lawnmower_route(n))
    layers = AnchorLayers.initial(n)
    extra = [(r, c) for c in (3, 6, 13, 16) for r in range(n) if sb.is_flat((r, c))]
    kn = kn.observe(extra, sb)
    for cell in extra:
        layers = layers.with_anchor(cell)
    instance = benchmark(build_instance, kn, layers, (n - 1, n - 1))
    assert len(instance.hypotheses) > 0
