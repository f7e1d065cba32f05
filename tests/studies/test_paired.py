"""The paired table: each method against a reference, seabed by seabed."""

from __future__ import annotations

import pytest

from recon_opt.models import ReconInputError


def _flown(seed: int, method: str, distance: float, outcome: str = "corridor") -> dict:  # type: ignore[type-arg]
    return {
        "kind": "mission",
        "error": None,
        "seed": seed,
        "flat": 0.55,
        "corridor_exists": seed < 3,
        "outcome": outcome,
        "distance_m": distance,
        "rounds": 2,
        "planning_median_s": 0.5 if method.endswith("mf") else 0.1,
        "method": method,
    }


def test_the_paired_table_compares_each_method_with_the_default_seabed_by_seabed() -> None:
    """Each method is paired with the default method on the seabeds both flew: shorter, same
    (within a metre) and longer missions counted, ratios per seabed, right outcomes of each; a
    seabed only one of them flew, and a row with an error, are left out."""
    from recon_opt.studies.paired import paired_table
    from recon_opt.studies.report import seabed_of

    rows = [
        _flown(0, "auto+barrier", 10_000.0),
        _flown(1, "auto+barrier", 12_000.0),
        _flown(2, "auto+barrier", 8_000.0),
        _flown(3, "auto+barrier", 9_000.0, "no_passage"),
        _flown(0, "auto+barrier+mf", 9_000.0),
        _flown(1, "auto+barrier+mf", 12_000.5),
        _flown(2, "auto+barrier+mf", 16_000.0, "no_passage"),
        _flown(4, "auto+barrier+mf", 1_000.0, "no_passage"),
        {**_flown(3, "auto+barrier+mf", 1.0, "no_passage"), "error": "AuditError: x"},
    ]
    text = paired_table(rows, markdown=True)
    assert text is not None
    head, _, *body = [[c.strip() for c in ln.strip("|").split("|")] for ln in text.splitlines()]
    assert len(body) == 1  # no seabed without a corridor flown by both
    cells = dict(zip(head, body[0], strict=True))
    assert cells["method"] == "auto+barrier+mf"
    assert cells["against"] == "auto+barrier"
    assert cells["n"] == "3"
    assert cells["distance km (median, method / against)"] == "12.0 / 10.0"
    assert cells["× against (median / p90)"] == "1.00 / 2.00"
    assert cells["shorter / same / longer"] == "1 / 1 / 1"
    assert cells["right outcome (method / against)"] == "2 / 3 of 3"
    assert cells["planning s per round (method / against)"] == "0.50 / 0.10"
    assert paired_table(rows[:4]) is None  # nothing to pair with
    # an option a row did not set reads back as None, or as NaN: the same seabed either way
    assert seabed_of({"seed": 1, "n": float("nan")}) == seabed_of({"seed": 1, "n": None})
    assert paired_table([r for r in rows if r["method"].endswith("mf")]) is None


@pytest.mark.parametrize(
    ("reference", "message"),
    [
        ("astar", "against: no mission of the study flew 'astar'"),
        ("", "against: no mission of the study flew ''"),
        ("auto+barrier ", "its methods are 'auto+barrier', 'auto+barrier+mf'"),
    ],
)
def test_a_reference_no_mission_flew_is_refused(reference: str, message: str) -> None:
    from recon_opt.studies.paired import paired_table

    rows = [_flown(0, "auto+barrier", 1.0), _flown(0, "auto+barrier+mf", 1.0)]
    with pytest.raises(ReconInputError, match=message.replace("+", r"\+")):
        paired_table(rows, reference)
