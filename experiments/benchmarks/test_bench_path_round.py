"""Micro-benchmark: a round of the path search after the lawnmower (its attempts and its
barriers weighed), on the fine grids of the 2 km area.

Run: ``python -m pytest experiments/benchmarks --benchmark-enable``.
"""

from __future__ import annotations

import pytest

from recon_opt.mission.paths import path_step
from recon_opt.models import Knowledge
from recon_opt.world.seabed import random_seabed
from recon_opt.world.survey import lawnmower_route, observe_route
from recon_opt.world.swath import Swath


@pytest.mark.parametrize("n", [20, 40, 50])
@pytest.mark.parametrize("seed", [0, 1, 2])
def test_path_round_after_lawnmower(benchmark, n: int, seed: int) -> None:  # type: ignore[no-untyped-def]
    """The first round of the path search with the 50 m sonar, from the lawnmower's end."""
    sb = random_seabed(n, 0.5, 2.0, seed)
    swath = Swath.of(sb)
    route = lawnmower_route(n)
    kn = observe_route(Knowledge.unknown(n), sb, route, swath)
    step = benchmark(path_step, kn, route[-1], swath, True)
    assert step.attempt is not None or step.proof is not None
