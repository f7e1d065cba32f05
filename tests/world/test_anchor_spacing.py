"""Anchors spaced along runs of flat cells: the spacing in cells, the anchors a column keeps,
and the corridor that still runs along a column between spaced anchors."""

from __future__ import annotations

import math

import pytest

from recon_opt.mission.loop import MissionConfig, run_phase1
from recon_opt.models import AnchorLayers, ReconInputError, anchor_spacing
from recon_opt.world.corridors import candidate_corridor
from recon_opt.world.hypotheses import generate_hypotheses
from recon_opt.world.seabed import random_seabed
from tests.conftest import knowledge_from_text


@pytest.mark.parametrize(
    ("spacing_m", "cell_m", "cells"),
    [
        (None, 40.0, 1),
        (None, 100.0, 1),
        (100.0, 100.0, 1),
        (100.0, 40.0, 2),
        (100.0, 50.0, 2),
        (150.0, 50.0, 3),
        (30.0, 100.0, 1),
        (99.99, 50.0, 1),
        (1.7e308, 0.9, 2**31),
    ],
)
def test_spacing_in_cells(spacing_m: float | None, cell_m: float, cells: int) -> None:
    """Whole cells of at most the spacing, at least one; a spacing longer than any grid is
    capped (a run keeps only its ends)."""
    assert anchor_spacing(spacing_m, cell_m) == cells


@pytest.mark.parametrize("bad", [0, 0.0, -100.0, math.nan, math.inf, True, "100"])
def test_bad_spacing_is_named(bad: object) -> None:
    """A spacing that is not a finite positive number of metres names the setting."""
    with pytest.raises(ReconInputError, match="anchor spacing must be a finite number"):
        anchor_spacing(bad, 40.0)  # type: ignore[arg-type]
    with pytest.raises(ReconInputError, match="anchor spacing"):
        MissionConfig(anchor_spacing_m=bad)  # type: ignore[arg-type]


@pytest.mark.parametrize("bad", [0, -1, 1.5, True])
def test_bad_layer_spacing(bad: object) -> None:
    """The layers' spacing is a whole number of cells of at least 1."""
    with pytest.raises(ReconInputError, match="whole number of cells"):
        AnchorLayers.initial(5, bad)  # type: ignore[arg-type]


COLUMN = """
.?????????
.?????????
.?????????
.?????????
.?????????
#?????????
.?????????
#?????????
.?????????
.?????????
"""


@pytest.mark.parametrize(
    ("spacing", "rows"),
    [(1, [0, 1, 2, 3, 4, 6, 8, 9]), (2, [0, 2, 4, 6, 8, 9]), (3, [0, 3, 4, 6, 8, 9])],
)
def test_column_keeps_each_runs_ends_and_every_spacing_th(spacing: int, rows: list[int]) -> None:
    """Runs 0–4, 6 and 8–9 of column 0: each run's first and last cell, and every
    ``spacing``-th cell from its first."""
    kn = knowledge_from_text(COLUMN)
    layers = AnchorLayers(kn.n, (0, 5, kn.n - 1), spacing=spacing)
    assert layers.column_anchors(kn, 0) == tuple((r, 0) for r in rows)


def test_corridor_runs_along_a_column_between_spaced_anchors() -> None:
    """Column 0 flat from row 0 to 4 with anchors 0, 2, 4 only; the passage leaves it at row 4:
    the corridor joins the spaced anchors along the column (all flat between them)."""
    kn = knowledge_from_text(
        """
        .####
        .####
        .####
        .####
        .....
        """
    )
    layers = AnchorLayers.initial(5, 2)
    assert layers.column_anchors(kn, 0) == ((0, 0), (2, 0), (4, 0))
    cand = candidate_corridor(kn, layers, generate_hypotheses(kn, layers))
    assert cand is not None
    assert cand.known_flat_fraction == 1.0


def test_no_edge_across_a_complex_cell() -> None:
    """Consecutive anchors of the middle column with a complex cell between them are not
    joined, so the two flat halves make no corridor."""
    kn = knowledge_from_text(
        """
        ...##
        ##.##
        #####
        ##...
        ##...
        """
    )
    layers = AnchorLayers(5, (0, 2, 4), spacing=2)
    assert layers.column_anchors(kn, 2) == ((0, 2), (1, 2), (3, 2), (4, 2))
    assert candidate_corridor(kn, layers, generate_hypotheses(kn, layers)) is None


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_spacing_thins_the_first_round(seed: int) -> None:
    """On a 40 × 40 seabed (50 m cells) a 100 m spacing keeps the survey's outcome and fewer
    hypotheses and waypoints; a spacing of one cell is every flat cell."""
    sb = random_seabed(40, 0.5, 2.0, seed)
    every = run_phase1(sb)
    same = run_phase1(sb, anchor_spacing_m=50.0)
    spaced = run_phase1(sb, anchor_spacing_m=100.0)
    assert same.instance.n_waypoints == every.instance.n_waypoints
    assert len(same.hypotheses.hypotheses) == len(every.hypotheses.hypotheses)
    assert (spaced.knowledge.state == every.knowledge.state).all()
    assert len(spaced.hypotheses.hypotheses) < len(every.hypotheses.hypotheses)
    assert spaced.instance.n_waypoints < every.instance.n_waypoints
