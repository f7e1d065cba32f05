"""The default the shorter-missions study chose, by the rule fixed before its held-out block ran.

The rule (docs/roadmap.md, session 18): among the variants with the right outcome on every
seabed, the one with the least distance in all over the mission study's 270 seabeds (seeds 0–29),
provided it is also shorter in all than the loop of the day (``auto+barrier``) on the 90 held-out
ones (seeds 1000–1009), else the next; planning at most 1 s median per round.  A variant that did
not fly every seabed is listed but cannot be chosen.  Beside it, the issue's targets: with a
corridor the median and 90th percentile of the distance over the oracle's, without one the
median over full coverage's.

Run: ``.venv/bin/python experiments/shorter_missions_choice.py [--markdown]`` (a second or two).
"""

from __future__ import annotations

import argparse
import math
from collections import defaultdict
from statistics import median
from typing import Any

from recon_opt.formats.tables import markdown_table, table
from recon_opt.studies.report import method_of, p90, right_outcome, seabed_of
from recon_opt.studies.store import ResultStore

STORE = "experiments/results/shorter_missions"
OLD_LOOP = "auto+barrier"
"""The loop of the day: the store's rows (package 0.1.0) with no option set flew confidence 0.75,
phase 3 first and from the nearer end."""
HELD_OUT_FROM = 1000
"""Seeds from this one on are the held-out seabeds."""
STUDY_SEABEDS, HELD_OUT_SEABEDS = 270, 90
PLANNING_LIMIT_S = 1.0


def _km(rows: list[dict[str, Any]]) -> float:
    return sum(float(r["distance_m"]) for r in rows) / 1000


def _targets(rows: list[dict[str, Any]]) -> list[str]:
    """Median and p90 × the oracle with a corridor, median × full coverage without."""
    oracle = [r["distance_m"] / r["oracle_distance_m"] for r in rows if r["corridor_exists"]]
    full = [r["distance_m"] / r["full_distance_m"] for r in rows if not r["corridor_exists"]]
    return [
        f"{median(oracle):.2f} / {p90(oracle):.2f}" if oracle else "",
        f"{median(full):.3f}" if full else "",
    ]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--markdown", action="store_true", help="the tables in Markdown")
    markdown = parser.parse_args().markdown
    by_method: dict[str, dict[bool, list[dict[str, Any]]]] = defaultdict(
        lambda: {False: [], True: []}
    )
    for r in ResultStore(STORE).rows():
        if r.get("kind") == "mission" and r.get("error") is None:
            by_method[method_of(r)][int(r["seed"]) >= HELD_OUT_FROM].append(r)
    old_held_km = _km(by_method[OLD_LOOP][True])
    old_by_seabed = {
        seabed_of(r): float(r["distance_m"])
        for split in by_method[OLD_LOOP].values()
        for r in split
    }

    def every(split: dict[bool, list[dict[str, Any]]]) -> bool:
        return len(split[False]) == STUDY_SEABEDS and len(split[True]) == HELD_OUT_SEABEDS

    ranked = sorted(by_method.items(), key=lambda kv: (not every(kv[1]), _km(kv[1][False])))
    rows, chosen = [], None
    for method, split in ranked:
        study, held = split[False], split[True]
        flown = study + held
        against = sum(old_by_seabed[seabed_of(r)] for r in flown) / 1000
        n_right = sum(map(right_outcome, flown))
        times = [float(r["planning_median_s"]) for r in flown if (r["rounds"] or 0) > 0]
        planning = median(times) if times else math.nan
        quick = planning <= PLANNING_LIMIT_S or math.isnan(planning)
        eligible = every(split) and n_right == len(flown) and quick
        shorter_held = _km(held) < old_held_km
        if chosen is None and eligible and (shorter_held or method == OLD_LOOP):
            chosen = method
        mark = "chosen" if method == chosen else ("" if every(split) else "not on every seabed")
        rows.append(
            [
                method,
                f"{len(study)} / {len(held)}",
                f"{_km(study):.0f}",
                f"{_km(held):.0f}",
                f"{(_km(study) + _km(held)) / against:.3f}",
                f"{n_right} of {len(flown)}",
                f"{planning:.2f}",
                *_targets(study),
                *_targets(held),
                mark,
            ]
        )
    head = [
        "variant",
        "seabeds (study / held-out)",
        "km in all, study",
        "km in all, held-out",
        "× the old loop's km on its seabeds",
        "right outcome",
        "planning s per round (median)",
        "study: × oracle (median / p90)",
        "study: × full (median)",
        "held-out: × oracle (median / p90)",
        "held-out: × full (median)",
        "",
    ]
    print((markdown_table if markdown else table)(head, rows))
    print(f"\nthe loop of the day: {OLD_LOOP}, {old_held_km:.0f} km on the held-out seabeds")
    print(f"chosen:        {chosen}")


if __name__ == "__main__":
    main()
