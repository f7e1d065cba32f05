"""The fleet table and figure of a study's report."""

from __future__ import annotations

from pathlib import Path

import pytest

from recon_opt.studies.fleet_report import fleet_label, fleet_table, write_fleet_figure


def _row(seed: int, exists: bool, makespan: float, distance: float, **fleet: object) -> dict:  # type: ignore[type-arg]
    outcome = "corridor" if exists else "no_passage"
    return {
        "kind": "mission",
        "seed": seed,
        "corridor_exists": exists,
        "outcome": outcome,
        "makespan_s": makespan,
        "distance_m": distance,
        "error": None,
        **fleet,
    }


def test_the_fleet_table_pairs_each_fleet_with_one_vehicle_on_its_seabed(tmp_path: Path) -> None:
    """Ratios are to the one-vehicle row of the same seabed; lost exchanges are counted; a
    row with an error is counted apart; the figure is written."""
    rows = [
        _row(0, True, 1000.0, 1500.0, vehicles=1),
        _row(1, False, 2000.0, 3000.0, vehicles=1),
        _row(0, True, 500.0, 1800.0, vehicles=2, rendezvous=2, exchanges_lost=1, comms_loss=0.3),
        _row(1, False, 1000.0, 3000.0, vehicles=2, rendezvous=1, exchanges_lost=0, comms_loss=0.3),
        _row(0, True, 900.0, 3000.0, vehicles=2, never_surface=True),
        {**_row(1, False, 1.0, 1.0, vehicles=2, never_surface=True), "error": "AuditError: x"},
    ]
    lines = fleet_table(rows).splitlines()
    loss = next(ln for ln in lines if ln.startswith("all") and "loss 0.3" in ln).split()
    assert loss[5:10] == ["2", "2", "of", "2", "0.21"]  # n, right, makespan h
    assert "0.50 / 0.50" in " ".join(loss)  # makespan ratios 0.5 and 0.5
    assert "1 of 3" in " ".join(loss)  # exchanges lost
    never = next(ln for ln in lines if ln.startswith("all") and "never surfacing" in ln)
    assert never.split()[4] == "1"
    assert never.rstrip().endswith("1")  # one row with an error
    assert write_fleet_figure(rows, tmp_path) == tmp_path / "fleets.png"
    assert fleet_label(rows[4]) == "2 never surfacing"


@pytest.mark.parametrize(
    ("row", "label"),
    [
        ({"vehicles": 1}, "1 vehicle"),
        ({"vehicles": 2, "comms_loss": 0.3}, "2 vehicles, loss 0.3"),
        ({"vehicles": 3, "acoustic": True}, "3 vehicles, acoustic"),
        ({"vehicles": 2, "comms_loss": 0.3, "acoustic": True}, "2 vehicles, loss 0.3, acoustic"),
        (
            {"vehicles": 2, "acoustic": True, "modem_loss": 0.2},
            "2 vehicles, acoustic, modem loss 0.2",
        ),
        ({"vehicles": 2, "search": "plan"}, "2 vehicles, team rounds"),
        ({"vehicles": 2, "never_surface": True}, "2 never surfacing"),
    ],
)
def test_a_fleet_reads_as_its_size_and_settings(row: dict[str, object], label: str) -> None:
    assert fleet_label(row) == label
