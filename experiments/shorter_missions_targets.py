"""The shorter-missions targets, read from a study's store: per block of seabeds and method.

With a corridor, the distance over the oracle's: SPEC §7's oracle (the lawnmower first, the
targets' "today's oracle"; the store's ``lawnmower_oracle_distance_m``, or ``oracle_distance_m``
in rows without it) and the oracle of the mission's own phase 1 (``oracle_distance_m``); without
one, over full coverage's; each as median / p90 (the smallest value at or above 90 % of them).
Beside them the right outcomes, the median of the missions' median planning seconds per round,
the longest mission's wall seconds, and, for each method, the geometric mean of each seabed's
distance over the first method's on the same seabed ("paired"; the first is the one of the
shortest name, the default's when the study flew it: no option named).  A block is the study's 270
(seeds below 1000 on 20 × 20), a block of 60 seeds (``seeds 7000–7059``) or a fine grid
(``40 × 40``).  Rows of the general world (which have no ``corridor_exists``) and of fleets are
left out: the targets are one vehicle's in the two-class world.

Run: ``.venv/bin/python experiments/shorter_missions_targets.py STORE [--markdown]``.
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


def block_of(row: dict[str, Any]) -> str:
    """The block of seabeds a mission row flew."""
    n, seed = int(row.get("n") or 20), int(row["seed"])
    if n != 20:
        return f"{n} × {n}"
    if seed < 1000:
        return "the study's 270"
    first = seed // 1000 * 1000
    return f"seeds {first}–{first + 59}"


def _spread(values: list[float], digits: int) -> str:
    """``median / p90`` of ``values`` to ``digits`` places (a dash for none)."""
    if not values:
        return "–"
    return f"{median(values):.{digits}f} / {p90(values):.{digits}f}"


def _paired(rows: list[dict[str, Any]], first: dict[tuple[Any, ...], float]) -> str:
    """Geometric mean of each seabed's distance over ``first``'s on it."""
    logs = [math.log(r["distance_m"] / first[seabed_of(r)]) for r in rows if seabed_of(r) in first]
    return f"{math.exp(sum(logs) / len(logs)):.3f}" if logs else "–"


def _line(block: str, method: str, rows: list[dict[str, Any]], paired: str) -> list[str]:
    """The table's line of ``method`` on ``block``."""
    corridor = [r for r in rows if r["corridor_exists"]]
    spec_oracle = [
        r["distance_m"] / (r.get("lawnmower_oracle_distance_m") or r["oracle_distance_m"])
        for r in corridor
    ]
    own_oracle = [r["distance_m"] / r["oracle_distance_m"] for r in corridor]
    full = [r["distance_m"] / r["full_distance_m"] for r in rows if not r["corridor_exists"]]
    planned = [float(r["planning_median_s"]) for r in rows if (r["rounds"] or 0) > 0]
    return [
        block,
        method,
        f"{len(corridor)} / {len(rows) - len(corridor)}",
        _spread(spec_oracle, 3),
        _spread(own_oracle, 3),
        _spread(full, 3) + (f" ({max(full):.2f})" if full else ""),
        f"{sum(map(right_outcome, rows))} of {len(rows)}",
        f"{sum(r['distance_m'] for r in rows) / 1000:,.0f}",
        paired,
        f"{median(planned):.3f}" if planned else "–",
        f"{max(float(r['wall_s']) for r in rows):.1f}",
    ]


def main() -> None:
    """Print the table of the store named on the command line."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("store", help="the study folder")
    parser.add_argument("--markdown", action="store_true", help="the table in Markdown")
    args = parser.parse_args()
    groups: dict[str, dict[str, list[dict[str, Any]]]] = defaultdict(lambda: defaultdict(list))
    for r in ResultStore(args.store).rows():
        one_vehicle = (r.get("fleet_size") or 1) == 1 and "corridor_exists" in r
        if r.get("kind") == "mission" and r.get("error") is None and one_vehicle:
            groups[block_of(r)][method_of(r)].append(r)
    body = []
    for block in sorted(groups):
        methods = groups[block]
        first_method = min(methods, key=len)
        first = {seabed_of(r): float(r["distance_m"]) for r in methods[first_method]}
        for method in sorted(methods, key=lambda m: (m != first_method, m)):
            rows = methods[method]
            paired = "1" if method == first_method else _paired(rows, first)
            body.append(_line(block, method, rows, paired))
    head = [
        "seabeds",
        "method",
        "with / without",
        "with: × SPEC oracle (median / p90)",
        "× own oracle",
        "without: × full (median / p90, max)",
        "right",
        "km",
        "paired",
        "planning s",
        "wall s (max)",
    ]
    print((markdown_table if args.markdown else table)(head, body))


if __name__ == "__main__":
    main()
