"""Corridor existence (truth), no passage (knowledge) and candidate corridors."""

from __future__ import annotations

import dataclasses
import itertools
import math
from collections import deque

import numpy as np
import pytest

from recon_opt.mission.loop import run_phase1
from recon_opt.models import AnchorLayers, Cell, HypothesisStatus, Knowledge
from recon_opt.models.grid import supercover
from recon_opt.world.corridors import (
    candidate_corridor,
    flat_corridor_exists,
    no_passage_proven,
    shortest_corridor,
)
from recon_opt.world.hypotheses import HypothesisSet, generate_hypotheses
from recon_opt.world.seabed import random_seabed, seabed_from_ascii
from tests.conftest import knowledge_from_text


def bfs_connects(ok: np.ndarray) -> bool:
    """Plain BFS: do ``ok`` cells 4-connect column 0 to the last column?"""
    n = ok.shape[0]
    seen = {(r, 0) for r in range(n) if ok[r, 0]}
    queue = deque(seen)
    while queue:
        r, c = queue.popleft()
        if c == n - 1:
            return True
        for nb in ((r + 1, c), (r - 1, c), (r, c + 1), (r, c - 1)):
            if 0 <= nb[0] < n and 0 <= nb[1] < n and ok[nb] and nb not in seen:
                seen.add(nb)
                queue.append(nb)
    return False


def test_against_bfs_on_random_maps(rng: np.random.Generator) -> None:
    """Existence and no-passage agree with a plain BFS on 400 random small maps."""
    for _ in range(400):
        n = int(rng.integers(3, 11))
        sb = random_seabed(
            n, float(rng.uniform(0.2, 0.8)), float(rng.uniform(0, 2)), int(rng.integers(1 << 30))
        )
        assert flat_corridor_exists(sb) == bfs_connects(sb.flat)
        state = rng.integers(0, 3, size=(n, n)).astype(np.int8)
        kn = Knowledge(state)
        assert no_passage_proven(kn) == (not bfs_connects(state != 2))
        path = shortest_corridor(sb.flat)
        assert (path is not None) == flat_corridor_exists(sb)
        if path is not None:
            assert all(sb.flat[c] for c in path.vertices)
            assert path.vertices[0][1] == 0
            assert path.vertices[-1][1] == n - 1
            for a, b in zip(path.vertices, path.vertices[1:], strict=False):
                assert abs(a[0] - b[0]) + abs(a[1] - b[1]) == 1


def test_diagonal_contact_is_not_a_passage() -> None:
    """Flat cells touching only at a corner do not connect (4-connectivity)."""
    sb = seabed_from_ascii(
        """
        ..#
        #..
        ##.
        """
    )
    assert flat_corridor_exists(sb)
    assert not flat_corridor_exists(seabed_from_ascii(".##\n#.#\n##."))


def test_candidate_corridor_on_a_hand_map() -> None:
    """One of the two equally good routes of the lone-hypothesis map; half its cells flat.

    ::

        .?.?#
        #?#?.
        .?.?#
        #?#?#
        #?#?#
    """
    kn = knowledge_from_text(
        """
        .?.?#
        #?#?.
        .?.?#
        #?#?#
        #?#?#
        """
    )
    layers = AnchorLayers.initial(5)
    cand = candidate_corridor(kn, layers, generate_hypotheses(kn, layers))
    assert cand is not None
    assert cand.vertices in (((0, 0), (0, 2), (1, 4)), ((2, 0), (2, 2), (1, 4)))
    assert cand.known_flat_fraction == pytest.approx(0.5)


def test_candidate_uses_adjacent_anchors() -> None:
    """Vertical moves between 4-adjacent anchors of a survey column are confirmed edges."""
    kn = knowledge_from_text(
        """
        ...##
        ##.##
        ##...
        #####
        #####
        """
    )
    layers = AnchorLayers.initial(5)
    cand = candidate_corridor(kn, layers, generate_hypotheses(kn, layers))
    assert cand is not None
    assert cand.known_flat_fraction == 1.0
    assert cand.vertices[0][1] == 0
    assert cand.vertices[-1][1] == 4


def test_no_candidate_without_anchors() -> None:
    """No anchor in the last column: no candidate corridor."""
    kn = knowledge_from_text(
        """
        ..?.#
        ??.?#
        .?.?#
        ??.?#
        .?#?#
        """
    )
    layers = AnchorLayers.initial(5)
    assert candidate_corridor(kn, layers, generate_hypotheses(kn, layers)) is None


def _least_weight(knowledge: Knowledge, layers: AnchorLayers, hyps: HypothesisSet) -> float:
    """The least weight of a path of the anchor graph from column 0 to the last column, by
    relaxing every edge until nothing changes (Bellman–Ford), with the graph built here."""
    n, unknown = knowledge.n, knowledge.unknown_mask
    anchors = layers.anchors(knowledge)
    edges = [(h.a, h.b) for h in hyps.hypotheses if h.status is not HypothesisStatus.DISCARDED]
    edges += [((r, c), nb) for r, c in anchors for nb in ((r + 1, c), (r, c + 1)) if nb in anchors]
    dist = {a: 0.0 if a[1] == 0 else math.inf for a in anchors}
    for _ in anchors:
        for a, b in edges:
            w = _edge_weight(a, b, n, unknown)
            dist[a], dist[b] = min(dist[a], dist[b] + w), min(dist[b], dist[a] + w)
    return min((d for a, d in dist.items() if a[1] == n - 1), default=math.inf)


def _edge_weight(a: Cell, b: Cell, n: int, unknown: np.ndarray) -> float:
    """An edge's weight: its unknown cells, each outweighing any detour, then its length."""
    return sum(1 for c in supercover(a, b) if unknown[c]) * 4.0 * n + math.hypot(
        a[0] - b[0], a[1] - b[1]
    )


def test_candidate_corridor_is_a_least_path(rng: np.random.Generator) -> None:
    """On 60 small phase-1 worlds, some hypotheses then discarded or confirmed at random, the
    candidate corridor is a path of the anchor graph between the sides, and of the least
    weight a brute-force relaxation finds (None exactly when no path exists)."""
    for _ in range(60):
        n = int(rng.integers(5, 9))
        sb = random_seabed(n, float(rng.uniform(0.3, 0.7)), 1.0, int(rng.integers(1 << 30)))
        phase1 = run_phase1(sb)
        kn, layers = phase1.knowledge, phase1.layers
        statuses = list(HypothesisStatus)
        hyps = dataclasses.replace(
            phase1.hypotheses,
            hypotheses=tuple(
                dataclasses.replace(h, status=statuses[int(rng.integers(len(statuses)))])
                if rng.random() < 0.3
                else h
                for h in phase1.hypotheses.hypotheses
            ),
        )
        least = _least_weight(kn, layers, hyps)
        cand = candidate_corridor(kn, layers, hyps)
        if cand is None:
            assert least == math.inf
            continue
        allowed = {frozenset((h.a, h.b)) for h in hyps.hypotheses}
        anchors = layers.anchors(kn)
        for a, b in itertools.pairwise(cand.vertices):
            adjacent = abs(a[0] - b[0]) + abs(a[1] - b[1]) == 1
            assert frozenset((a, b)) in allowed or (adjacent and a in anchors and b in anchors)
        assert cand.vertices[0][1] == 0
        assert cand.vertices[-1][1] == n - 1
        legs = itertools.pairwise(cand.vertices)
        weight = sum(_edge_weight(a, b, n, kn.unknown_mask) for a, b in legs)
        assert weight == pytest.approx(least, rel=1e-12)
