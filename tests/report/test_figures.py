"""Figures draw what the mission did (smoke tests: what is in the legend and the panels, not
pixels)."""

from __future__ import annotations

from pathlib import Path

import matplotlib
import pytest

matplotlib.use("Agg")

from recon_opt.mission.loop import MissionConfig, run_mission, run_phase1
from recon_opt.mission.summaries import final_knowledge
from recon_opt.models import Knowledge, Outcome
from recon_opt.report.figures import (
    barrier_cells,
    mission_figure,
    mission_frames,
    survey_figure,
)
from recon_opt.world.seabed import random_seabed, seabed_from_ascii


def labels(fig) -> set[str]:  # type: ignore[no-untyped-def]
    return {t.get_text() for ax in fig.axes if ax.get_legend() for t in ax.get_legend().texts}


def test_survey_figure_shows_shading_and_the_candidate() -> None:
    """The survey figure's legend names the cell shadings and the candidate corridor."""
    fig = survey_figure(run_phase1(random_seabed(20, 0.5, 2.0, 0)))
    assert {"flat cell", "complex cell", "unknown cell", "candidate corridor"} <= labels(fig)


def test_no_passage_figure_draws_the_barrier() -> None:
    """A no-passage mission outlines its barrier and does not title its panel 'corridor'."""
    sb = random_seabed(20, 0.5, 2.0, 0)
    log = run_mission(sb, MissionConfig(planner="greedy"))
    assert log.outcome is Outcome.NO_PASSAGE
    knowledge = final_knowledge(log, sb)
    fig = mission_figure(log, sb, knowledge)
    assert "barrier (proof of no passage)" in labels(fig)
    assert "corridor" not in fig.axes[0].get_title()
    assert {"start", "end", "plan of a round"} <= labels(fig)
    assert barrier_cells(knowledge)


def test_the_mission_figure_shades_the_swath() -> None:
    """The swath swept is shaded and named with the sonar's range."""
    sb = random_seabed(16, 0.55, 1.5, 3, side_m=640.0)
    log = run_mission(sb, MissionConfig(planner="greedy", sonar_range_m=60.0))
    fig = mission_figure(log, sb, final_knowledge(log, sb))
    assert "sonar swath (±60 m)" in labels(fig)


def test_barrier_cells_wall_off_the_west() -> None:
    """On a map with a complex column, the barrier is that column where it borders the west."""
    kn = Knowledge.unknown(4).observe(
        [(r, c) for r in range(4) for c in range(4)], seabed_from_ascii("..#.\n..#.\n..#.\n..#.")
    )
    assert sorted(barrier_cells(kn)) == [(0, 2), (1, 2), (2, 2), (3, 2)]


def test_failed_attempts_and_the_shortest_known_corridor() -> None:
    """A corridor mission with a failed attempt draws it apart from the confirmed corridor."""
    for seed in range(40):
        sb = random_seabed(12, 0.6, 1.5, seed)
        log = run_mission(sb, MissionConfig(planner="greedy", confidence=0.3))
        if log.outcome is Outcome.CORRIDOR and log.phase3_attempts > 1:
            break
    else:
        pytest.fail("no seed among 40 has a failed corridor attempt")
    fig = mission_figure(log, sb, final_knowledge(log, sb))
    assert {"failed corridor attempt", "confirmed corridor", "confirm legs"} <= labels(fig)


def test_frames_have_a_legend_and_report_progress(tmp_path: Path) -> None:
    """Each frame is drawn with a legend; progress is reported frame by frame."""
    sb = random_seabed(10, 0.55, 1.5, 11)
    log = run_mission(sb, MissionConfig(planner="greedy"))
    seen: list[tuple[int, int]] = []
    frames = mission_frames(log, sb, tmp_path / "f", on_frame=lambda k, n: seen.append((k, n)))
    assert frames is not None
    assert frames[-1].name == "mission.gif"
    assert [k for k, _ in seen] == list(range(1, len(frames)))
    assert mission_frames(log, sb, tmp_path / "g", should_stop=lambda: True) is None
    assert not any((tmp_path / "g").iterdir())
