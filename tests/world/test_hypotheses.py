"""Hypotheses, confirmed segments, new anchors and waypoints of interest on hand-made maps."""

from __future__ import annotations

import math
from fractions import Fraction

import numpy as np
import pytest

from recon_opt.models import AnchorLayers, CellState, HypothesisStatus, Knowledge, ReconInputError
from recon_opt.models.grid import supercover
from recon_opt.world.hypotheses import build_instance, generate_hypotheses, waypoints_of_interest
from recon_opt.world.seabed import random_seabed
from recon_opt.world.survey import lawnmower_route, observe_route
from tests.conftest import knowledge_from_text

MAP_LONE = """
    .?.?#
    #?#?.
    .?.?#
    #?#?#
    #?#?#
"""

MAP_CROSS = """
    #???#???#
    #???#???#
    #???#???#
    .???.???#
    #???#???#
    .???.???#
    #???#???#
    #???#???#
    #???#???#
"""


def ends(hset, status):  # type: ignore[no-untyped-def]
    return {(h.a, h.b) for h in hset.with_status(status)}


def test_lone_hypotheses_and_discards() -> None:
    """Two parallel hypotheses per gap, diagonals through complex cells discarded.

    ::

        .?.?#      anchors: col 0 (0,0) (2,0); col 2 (0,2) (2,2); col 4 (1,4)
        #?#?.      (0,0)-(2,2) and (2,0)-(0,2) cross (1,0) and (1,2): discarded
        .?.?#      (0,0)-(0,2), (2,0)-(2,2): parallel, so lone → midpoints (0,1), (2,1)
        #?#?#      (0,2)-(1,4), (2,2)-(1,4) meet only at their shared end:
        #?#?#      lone → midpoints (1,3) (on a row border, so the lower row) and (2,3)
    """
    kn = knowledge_from_text(MAP_LONE)
    layers = AnchorLayers.initial(5)
    hset = generate_hypotheses(kn, layers)
    assert len(hset) == 6
    assert ends(hset, HypothesisStatus.DISCARDED) == {((0, 0), (2, 2)), ((2, 0), (0, 2))}
    assert ends(hset, HypothesisStatus.OPEN) == {
        ((0, 0), (0, 2)),
        ((2, 0), (2, 2)),
        ((0, 2), (1, 4)),
        ((2, 2), (1, 4)),
    }
    assert hset.confirmed == ()
    assert waypoints_of_interest(hset, kn) == ((0, 1), (1, 3), (2, 1), (2, 3))


def test_weights_rewards_and_mf_by_hand() -> None:
    """weight = 1 + β·flat fraction; rewardof = λ·Σ weight; mf = 1 − shared / own weight."""
    kn = knowledge_from_text(MAP_LONE)
    inst = build_instance(kn, AnchorLayers.initial(5), start=(4, 4), lam=10.0, beta=1.0)
    ids = [w.id for w in inst.waypoints]
    assert ids == ["wp_r0_c1", "wp_r1_c3", "wp_r2_c1", "wp_r2_c3"]
    by_ends = {(h.a, h.b): h for h in inst.hypotheses}
    assert by_ends[((0, 0), (0, 2))].weight == pytest.approx(1 + 2 / 3)
    assert by_ends[((0, 2), (1, 4))].weight == pytest.approx(1.5)
    node = {w: i + 1 for i, w in enumerate(ids)}
    assert inst.reward(node["wp_r0_c1"]) == pytest.approx(10 * (5 / 3))
    assert inst.reward(node["wp_r1_c3"]) == pytest.approx(10 * 3.0)  # both right-gap hypotheses
    assert inst.reward(node["wp_r2_c3"]) == pytest.approx(10 * 1.5)
    assert inst.mf(node["wp_r1_c3"], node["wp_r2_c3"]) == pytest.approx(0.0)
    assert inst.mf(node["wp_r2_c3"], node["wp_r1_c3"]) == pytest.approx(0.5)
    assert inst.mf(node["wp_r0_c1"], node["wp_r1_c3"]) == pytest.approx(1.0)
    assert inst.mf(node["wp_r0_c1"], node["wp_r0_c1"]) == 0.0
    assert inst.total_reward == pytest.approx(10 * (5 / 3 + 5 / 3 + 1.5 + 1.5))


def test_crossing_hypotheses_give_intersection_and_midpoint_cells() -> None:
    """Two diagonals crossing in the middle of a gap.

    ::

        #???#???#
        #???#???#
        #???#???#     diagonals (3,0)-(5,4) and (5,0)-(3,4) (slope 1/2) cross at the
        .???.???#     centre of cell (4,2): the intersection cell.  Midpoints between
        #???#???#     each end and that crossing fall on row borders: (4,1), (5,3) for
        .???.???#     one, (5,1), (4,3) for the other.  The horizontals (3,0)-(3,4) and
        #???#???#     (5,0)-(5,4) meet the diagonals only at their ends: lone, so their
        #???#???#     midpoints (3,2) and (5,2).  Column 8 is all complex: no hypotheses
        #???#???#     to the right.
    """
    kn = knowledge_from_text(MAP_CROSS)
    hset = generate_hypotheses(kn, AnchorLayers.initial(9))
    assert len(hset) == 4
    assert len(hset.open) == 4
    assert set(waypoints_of_interest(hset, kn)) == {
        (4, 2),
        (4, 1),
        (5, 3),
        (5, 1),
        (4, 3),
        (3, 2),
        (5, 2),
    }


def test_coverage_is_the_supercover_relation() -> None:
    """Waypoint w covers h exactly when w lies in h's supercover."""
    kn = knowledge_from_text(MAP_CROSS)
    inst = build_instance(kn, AnchorLayers.initial(9), start=(8, 8))
    for w, cov in zip(inst.waypoints, inst.coverage, strict=True):
        expected = {h.id for h in inst.hypotheses if w.cell in supercover(h.a, h.b)}
        assert set(cov) == expected
    by_cell = {w.cell: set(cov) for w, cov in zip(inst.waypoints, inst.coverage, strict=True)}
    diag = {h.id for h in inst.hypotheses if h.a[0] != h.b[0]}
    assert by_cell[(4, 2)] == diag


def test_confirmed_segment() -> None:
    """A hypothesis whose every cell is known flat is confirmed and yields no waypoint.

    ::

        #.#.#     (1,0)-(1,2) and (1,2)-(1,4): all flat, confirmed
        .....     the other hypotheses touch complex cells
        #.#.#
        #####
        #####
    """
    kn = knowledge_from_text(
        """
        #.#.#
        .....
        #.#.#
        #####
        #####
        """
    )
    hset = generate_hypotheses(kn, AnchorLayers.initial(5))
    assert ends(hset, HypothesisStatus.CONFIRMED) == {((1, 0), (1, 2)), ((1, 2), (1, 4))}
    assert hset.open == ()
    assert waypoints_of_interest(hset, kn) == ()


def test_new_anchor_joins_its_half() -> None:
    """A waypoint found flat in the left half is joined to the anchors of columns 0 and n//2."""
    kn = knowledge_from_text(MAP_CROSS)
    state = kn.state.copy()
    state[4, 2] = CellState.FLAT
    kn2 = Knowledge(state)
    layers = AnchorLayers.initial(9).with_anchor((4, 2))
    assert layers.layer_of((4, 2)) == "gap 0-4"
    hset = generate_hypotheses(kn2, layers)
    new = {(h.a, h.b) for h in hset.hypotheses} - {
        (h.a, h.b) for h in generate_hypotheses(kn, AnchorLayers.initial(9)).hypotheses
    }
    assert new == {((3, 0), (4, 2)), ((5, 0), (4, 2)), ((4, 2), (3, 4)), ((4, 2), (5, 4))}
    # the diagonals through (4, 2) now have a known-flat middle: heavier
    diag = next(h for h in hset.hypotheses if (h.a, h.b) == ((3, 0), (5, 4)))
    assert diag.weight > 1.0 + 2 / len(diag.cells) - 1e-12
    assert layers.anchors_by_layer(kn2)["gap 0-4"] == ((4, 2),)


def test_bad_instance_inputs() -> None:
    """A start outside the grid or a negative β is refused."""
    kn = knowledge_from_text(MAP_LONE)
    with pytest.raises(ReconInputError, match="start \\(7, 0\\) is outside"):
        build_instance(kn, AnchorLayers.initial(5), start=(7, 0))
    with pytest.raises(ReconInputError, match="beta must be finite and >= 0"):
        generate_hypotheses(kn, AnchorLayers.initial(5), beta=-1.0)
    with pytest.raises(ReconInputError, match="survey_columns must include 0"):
        AnchorLayers(5, (1, 2, 4))


def _cell_of(x: Fraction, y: Fraction, n: int) -> tuple[int, int]:
    """The cell of a point in half-cell coordinates; a border point lies below/right."""
    return min(max(math.floor(y / 2), 0), n - 1), min(max(math.floor(x / 2), 0), n - 1)


def _reference_waypoints(hset, kn):  # type: ignore[no-untyped-def]
    """SPEC §3's waypoints of interest, pair by pair in exact rational arithmetic."""
    live = [
        (h, g)
        for h, g in zip(hset.hypotheses, hset.gaps, strict=True)
        if h.status is not HypothesisStatus.DISCARDED
    ]
    cells = set()
    for h, gap in live:
        p = (Fraction(2 * h.a[1] + 1), Fraction(2 * h.a[0] + 1))
        r = (2 * h.b[1] + 1 - p[0], 2 * h.b[0] + 1 - p[1])
        ts = []
        for g, other_gap in live:
            q = (2 * g.a[1] + 1, 2 * g.a[0] + 1)
            s = (2 * g.b[1] + 1 - q[0], 2 * g.b[0] + 1 - q[1])
            den = r[0] * s[1] - r[1] * s[0]
            if other_gap != gap or den == 0:
                continue
            t = ((q[0] - p[0]) * s[1] - (q[1] - p[1]) * s[0]) / den
            u = ((q[0] - p[0]) * r[1] - (q[1] - p[1]) * r[0]) / den
            if 0 < t < 1 and 0 <= u <= 1:
                ts.append(t)
        marks = [t for t in ts] + ([min(ts) / 2, (1 + max(ts)) / 2] if ts else [Fraction(1, 2)])
        cells |= {_cell_of(p[0] + m * r[0], p[1] + m * r[1], kn.n) for m in marks}
    return tuple(sorted(c for c in cells if kn.unknown_mask[c]))


@pytest.mark.parametrize("seed", range(12))
def test_waypoints_of_interest_equal_the_pairwise_rational_reference(seed: int) -> None:
    """The vectorised computation equals a plain pair-by-pair one on random knowledge maps."""
    rng = np.random.default_rng(seed)
    n = int(rng.integers(6, 13))
    sb = random_seabed(n, float(rng.uniform(0.4, 0.8)), float(rng.uniform(1, 3)), seed)
    kn = observe_route(Knowledge.unknown(n), sb, lawnmower_route(n))
    seen = rng.random((n, n)) < 0.2
    kn = kn.observe([(int(r), int(c)) for r, c in np.argwhere(seen)], sb)
    layers = AnchorLayers.initial(n)
    hset = generate_hypotheses(kn, layers)
    assert waypoints_of_interest(hset, kn) == _reference_waypoints(hset, kn)
