"""A study's report: the missions table, the code that made the rows, the solver table."""

from __future__ import annotations


def test_the_mission_table_names_what_each_planner_was_told() -> None:
    """Rows that differ only in a planning option (the horizon, the confidence) are separate
    lines of the missions table, each named by its method and that option; a row that set
    none is named by its method alone."""
    from recon_opt.studies.report import mission_table

    base = {
        "kind": "mission",
        "error": None,
        "corridor_exists": True,
        "outcome": "corridor",
        "distance_m": 9000.0,
        "oracle_distance_m": 8000.0,
        "full_distance_m": 30000.0,
        "rounds": 3,
        "replans": 1,
        "planning_median_s": 0.1,
        "seed": 0,
        "flat": 0.55,
    }
    rows = [
        {**base, "method": "auto+barrier", "horizon": None, "confidence": float("nan")},
        {**base, "method": "auto+barrier+expected", "horizon": 2000.0, "confidence": None},
        {**base, "method": "auto+barrier", "horizon": None, "confidence": 0.9},
    ]
    body = mission_table(rows).splitlines()[2:]
    named = sorted(line.split("  ")[1].strip() for line in body)
    assert named == [
        "auto+barrier",
        "auto+barrier confidence=0.9",
        "auto+barrier+expected horizon=2000",
    ]


def test_the_report_says_which_code_made_the_rows() -> None:
    """Versions ranked by rows; rows without a recorded code (no value, or a missing one
    read back as NaN) are "unrecorded"."""
    from recon_opt.studies.report import code_summary

    rows = [{"code": "0.1.0+ga"}] * 2 + [{"code": "0.1.0+gb"}, {}, {"code": float("nan")}]
    assert code_summary(rows) == "0.1.0+ga (2 rows), unrecorded (2 rows), 0.1.0+gb (1 row)"


def test_the_solver_table_keeps_mf_runs_apart() -> None:
    """A round solved on the mf metric is its own line of the solver table, and its value is
    compared only with other mf runs of that round (a coverage value is not its best known)."""
    from recon_opt.studies.report import solver_table

    base = {"kind": "round", "error": None, "set": "recon", "seed": 0, "n": 20, "flat": 0.5}
    base |= {"corr": 2.0, "lam": None, "method": "auto", "time_limit": 10.0, "status": "OPTIMAL"}
    base |= {"runtime": 0.5, "time_to_first": 0.01}
    rows = [
        {**base, "objective_kind": "coverage", "objective": 9000.0, "bound": 9000.0},
        {**base, "objective_kind": "mf", "objective": 4000.0, "bound": 4000.0},
    ]
    head, _, *body = [
        [c.strip() for c in line.strip("|").split("|")]
        for line in solver_table(rows, markdown=True).splitlines()
    ]
    at_best = head.index("at best known")
    assert sorted((cells[0], cells[at_best]) for cells in body) == [
        ("recon", "100 %"),
        ("recon (mf)", "100 %"),
    ]


def test_the_mission_table_has_the_ratio_to_the_certified_bound() -> None:
    """The median ratio of the distance to ``certified_bound_m``; a dash for rows of studies
    that did not record it."""
    from recon_opt.studies.report import mission_table

    base = {"kind": "mission", "error": None, "corridor_exists": True, "outcome": "corridor"}
    base |= {"distance_m": 9000.0, "oracle_distance_m": 8000.0, "full_distance_m": 30000.0}
    base |= {"rounds": 3, "replans": 1, "planning_median_s": 0.1, "method": "auto"}
    head, _, with_bound = mission_table([{**base, "certified_bound_m": 7500.0}]).splitlines()
    assert "× certified bound (median)" in head
    assert "1.20" in with_bound.split()
    without = mission_table([base]).splitlines()[2]
    assert "–" in without.split()


def test_an_oracle_that_flew_nothing_is_no_ratio(tmp_path) -> None:  # type: ignore[no-untyped-def]
    """Without phase 1 the oracle of a seabed without a corridor flies nothing: the table and
    the figure leave its ratio out, and show the others."""
    from recon_opt.studies.report import mission_table, write_figures

    row = {
        "kind": "mission",
        "error": None,
        "corridor_exists": False,
        "outcome": "no_passage",
        "distance_m": 6000.0,
        "oracle_distance_m": 0.0,
        "full_distance_m": 40000.0,
        "certified_bound_m": 3000.0,
        "rounds": 3,
        "replans": 0,
        "planning_median_s": 0.01,
        "seed": 0,
        "method": "paths+barrier",
    }
    line = mission_table([row]).splitlines()[2]
    cells = [c.strip() for c in line.split("  ") if c.strip()]
    assert cells[4:7] == ["–", "2.00", "0.15"]
    assert [p.name for p in write_figures([row], tmp_path)] == ["missions.png"]
