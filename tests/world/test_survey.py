"""Phase 1: the coarse lawnmower of SPEC §2, and its shares among a fleet's vehicles."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from recon_opt.models import Knowledge, ReconInputError
from recon_opt.world.seabed import random_seabed
from recon_opt.world.survey import (
    cells_along,
    lawnmower_route,
    lawnmower_shares,
    observe_route,
    route_length_m,
)


@pytest.mark.parametrize("n", [3, 4, 5, 8, 13, 20, 31])
def test_lawnmower_observes_exactly_spec_cells(n: int) -> None:
    """Columns 0, n//2, n−1, row n−1 up to n//2 and row 0 from n//2 — and nothing else."""
    mid, last = n // 2, n - 1
    expected = {(r, c) for r in range(n) for c in (0, mid, last)}
    expected |= {(last, c) for c in range(mid + 1)}
    expected |= {(0, c) for c in range(mid, n)}
    assert set(cells_along(lawnmower_route(n))) == expected
    sb = random_seabed(n, 0.5, 1.0, seed=n)
    kn = observe_route(Knowledge.unknown(n), sb, lawnmower_route(n))
    observed = {(int(r), int(c)) for r, c in np.argwhere(~kn.unknown_mask)}
    assert observed == expected
    for r, c in expected:
        assert kn.known_flat[r, c] == sb.flat[r, c]


def test_lawnmower_length() -> None:
    """On 20×20 with 100 m cells the lawnmower is 76 cells = 7.6 km long."""
    assert route_length_m(lawnmower_route(20), 100.0) == pytest.approx(7600.0)


def test_cells_along_keeps_travel_order() -> None:
    """Cells are listed in the order the vehicle first touches them."""
    assert cells_along([(0, 0), (0, 3), (2, 3)]) == (
        (0, 0),
        (0, 1),
        (0, 2),
        (0, 3),
        (1, 3),
        (2, 3),
    )


@pytest.mark.parametrize(("n", "weights"), [(5, [1, 1]), (12, [1, 1, 1]), (20, [2, 1]), (20, [1])])
def test_lawnmower_shares_observe_the_lawnmower(n: int, weights: list[float]) -> None:
    """The pieces join end to end, observe what the lawnmower observes, and their lengths
    follow the weights to within a cell."""
    shares = lawnmower_shares(n, weights)
    assert len(shares) == len(weights)
    assert shares[0][0] == (0, 0)
    assert shares[-1][-1] == (n - 1, n - 1)
    for a, b in itertools.pairwise(shares):
        assert a[-1] == b[0]
    cells = {c for s in shares for c in cells_along(s)}
    assert cells == set(cells_along(lawnmower_route(n)))
    total = route_length_m(lawnmower_route(n), 1.0)
    for s, w in zip(shares, weights, strict=True):
        assert abs(route_length_m(s, 1.0) - total * w / sum(weights)) <= 1.0


def test_too_many_vehicles_for_the_lawnmower() -> None:
    with pytest.raises(ReconInputError, match="cannot be shared by 20 vehicles"):
        lawnmower_shares(3, [1.0] * 20)
