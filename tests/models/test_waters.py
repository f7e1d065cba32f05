"""Legs around no-fly cells: every segment clear, no longer than the best 8-connected path
through free cells (networkx, as an independent reference), symmetric, and straight where the
straight line is clear; the instance values legs at those lengths; seabeds refuse no-fly
cells that cover the launch or cut free cells off."""

from __future__ import annotations

import itertools
import math

import networkx as nx
import numpy as np
import pytest

from recon_opt.models import ReconInputError, Seabed
from recon_opt.models.grid import supercover
from recon_opt.models.waters import Waters
from recon_opt.world.seabed import seabed_from_ascii


def _masks() -> list[np.ndarray]:
    """No-fly masks of 12 × 12 grids: blocks, an L, a wall with a gap, scattered cells."""
    out = []
    rng = np.random.default_rng(7)
    for _ in range(6):
        mask = np.zeros((12, 12), dtype=bool)
        for _ in range(rng.integers(1, 4)):
            r, c = rng.integers(1, 10, size=2)
            h, w = rng.integers(1, 4, size=2)
            mask[r : r + h, c : c + w] = True
        out.append(mask)
    wall = np.zeros((12, 12), dtype=bool)
    wall[2:12, 6] = True
    wall[8, 2:6] = True
    out.append(wall)
    return out


def _reference(mask: np.ndarray) -> nx.Graph:
    """Free cells joined to their 8 neighbours where the segment between them is clear."""
    n, graph = mask.shape[0], nx.Graph()
    for r, c in itertools.product(range(n), repeat=2):
        for dr, dc in ((0, 1), (1, 0), (1, 1), (1, -1)):
            q = (r + dr, c + dc)
            inside = 0 <= q[0] < n and 0 <= q[1] < n
            if inside and not any(mask[x] for x in supercover((r, c), q)):
                graph.add_edge((r, c), q, weight=math.hypot(dr, dc))
    return graph


@pytest.mark.parametrize("k", range(7))
def test_paths_are_clear_and_no_longer_than_the_grids(k: int) -> None:
    mask = _masks()[k]
    waters = Waters(mask)
    reference = _reference(mask)
    free = [tuple(int(v) for v in c) for c in np.argwhere(~mask)]
    rng = np.random.default_rng(k)
    for i, j in rng.choice(len(free), size=(40, 2)):
        a, b = free[i], free[j]
        if not nx.has_path(reference, a, b):
            continue
        path = waters.path(a, b)
        assert path[0] == a
        assert path[-1] == b
        for p, q in itertools.pairwise(path):
            assert not any(mask[c] for c in supercover(p, q)), (a, b, path)
        length = waters.length(a, b)
        assert length >= math.dist(a, b) - 1e-9
        assert length <= nx.dijkstra_path_length(reference, a, b) + 1e-9
        assert waters.length(b, a) == pytest.approx(length)
        if waters.clear(a, b):
            assert path == (a, b)


def test_distances_are_the_legs_lengths() -> None:
    mask = _masks()[6]
    waters = Waters(mask)
    cells = [(0, 0), (11, 0), (11, 11), (0, 11), (5, 3)]
    d = waters.distances(cells)
    for i, j in itertools.product(range(len(cells)), repeat=2):
        assert d[i, j] == pytest.approx(waters.length(cells[i], cells[j]) if i != j else 0.0)


def test_open_waters_are_straight() -> None:
    waters = Waters.of(None, 10)
    assert waters.open
    assert waters.path((0, 0), (9, 9)) == ((0, 0), (9, 9))


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("X..\nX..\nX..", "every cell of column 0 is no-fly"),
        ("X..\n...\n...", ""),
        ("..X.\n..X.\n.XX.\n....", ""),
        ("...\n.XX\n.X.", "cut the area in two: 1 free cells, the first \\(2, 2\\)"),
        ("...\n.X.\n..#", ""),
    ],
    ids=["column 0", "the launch moved", "an L", "a pocket", "one cell"],
)
def test_seabeds_refuse_zones_over_column_0_or_cutting_cells_off(text: str, message: str) -> None:
    if not message:
        assert seabed_from_ascii(text).no_fly_cells
        return
    with pytest.raises(ReconInputError, match=message):
        seabed_from_ascii(text)


def test_a_no_fly_cell_is_never_flat() -> None:
    zone = np.zeros((3, 3), dtype=bool)
    zone[1, 1] = True
    with pytest.raises(ReconInputError, match="no-fly and flat"):
        Seabed(np.ones((3, 3), dtype=bool), no_fly=zone)
    sb = Seabed(~zone, no_fly=zone)
    assert sb.to_ascii() == "...\n.X.\n..."
    assert seabed_from_ascii(sb.to_ascii()) == sb
