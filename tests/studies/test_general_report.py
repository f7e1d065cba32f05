"""A general-world study's table and figure: groups, ratios, calibration with its bound."""

from __future__ import annotations

from pathlib import Path

import pytest

from recon_opt.studies.general_report import (
    general_rows,
    general_table,
    upper_bound,
    write_general_figure,
)


def _row(seed: int, risk: float | None, missed: int, outcome: str = "corridor") -> dict:  # type: ignore[type-arg]
    return {
        "kind": "mission",
        "seed": seed,
        "fractions": "0.4,0.3,0.2,0.1",
        "mines": "0.03",
        "sensor": "default",
        "max_risk": 0.1,
        "outcome": outcome,
        "distance_m": 10_000.0,
        "risk": risk,
        "missed_mines": missed,
        "true_mines": 12,
        "full_distance_m": 40_000.0,
        "seebyte_distance_m": 25_000.0,
        "oracle_distance_m": 8_000.0,
        "full_risk": 0.01,
        "seebyte_risk": 0.02,
        "wall_time_s": 1.0,
        "error": None,
    }


def test_the_table_pairs_each_mission_with_its_baselines() -> None:
    rows = [_row(s, 0.05, int(s == 0)) for s in range(10)] + [_row(10, None, 0, "no_passage")]
    rows.append({"kind": "mission", "seed": 1, "error": "boom"})  # a two-class row
    general = general_rows(rows)
    assert len(general) == 11
    text = general_table(general)
    assert "0.400" in text  # 10 km against the best coverage's 25 km
    assert "1.250" in text  # against the oracle's 8 km
    assert "1 of 10" in text
    assert f"{upper_bound(1, 10):.3f}" in text
    assert "10 / 1 / 0" in text


def test_upper_bound() -> None:
    assert upper_bound(0, 0) == 1.0
    assert upper_bound(5, 5) == 1.0
    assert 0.0 < upper_bound(0, 100) < 0.03
    assert upper_bound(8, 247) == pytest.approx(0.0582, abs=2e-3)


def test_the_figure(tmp_path: Path) -> None:
    pytest.importorskip("matplotlib")
    rows = [_row(s, 0.001 * s, int(s > 7)) for s in range(10)]
    path = write_general_figure(rows, tmp_path)
    assert path is not None
    assert path.stat().st_size > 10_000
    assert write_general_figure([], tmp_path) is None


def test_a_general_fleet_study_reports_in_the_general_table() -> None:
    """Fleet rows of the general world are grouped by fleet size with their makespan against
    one vehicle's; the two-class fleet table leaves them out."""
    from recon_opt.studies.fleet_report import fleet_rows

    base = {
        "kind": "mission",
        "seed": 1,
        "n": 20,
        "fractions": "0.45,0.25,0.15,0.15",
        "outcome": "corridor",
        "distance_m": 9000.0,
        "true_mines": 3,
        "missed_mines": 0,
        "risk": 0.01,
        "error": None,
        "corridor_exists": None,
    }
    rows = [
        {**base, "vehicles": 1, "fleet_size": 1, "makespan_s": 6000.0},
        {**base, "vehicles": 2, "fleet_size": 2, "makespan_s": 4200.0, "distance_m": 12000.0},
    ]
    assert fleet_rows(rows) == []
    text = general_table(rows)
    assert "4200" not in text
    assert "1.17 (0.70)" in text
