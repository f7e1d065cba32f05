"""Summarise ``mission_study.csv`` as a Markdown table (split by whether a corridor exists).

Run: ``python experiments/mission_report.py [--csv experiments/results/mission_study.csv]
[--table FILE.md]``; writes the table to ``FILE.md`` (default ``mission_table.md`` beside the CSV).
"""

from __future__ import annotations

import argparse
import csv
from collections import defaultdict
from pathlib import Path
from statistics import median, quantiles


def p90(values: list[float]) -> float:
    return quantiles(values, n=10)[-1] if len(values) >= 2 else values[0]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--csv", type=Path, default=Path("experiments/results/mission_study.csv"))
    ap.add_argument("--table", type=Path, help="where to write the table (default: beside the CSV)")
    args = ap.parse_args()
    rows = list(csv.DictReader(args.csv.open()))
    key = lambda r: (r["flat"], r["corr"], r["seed"])  # noqa: E731
    ref: dict[tuple[str, str, str], dict[str, float]] = defaultdict(dict)
    for r in rows:
        if r["method"] in ("oracle", "full"):
            ref[key(r)][r["method"]] = float(r["distance_m"])
    lines = [
        "| seabeds | method | n | distance km (median / p90) | × oracle (median) "
        "| × full (median) | rounds | replans | planning s per round (median) | right outcome |",
        "| --- | --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |",
    ]
    seen = {r["method"] for r in rows}
    order = ["auto", "auto+barrier", "mip", "heuristic", "heuristic+barrier", "greedy"]
    methods = [m for m in order if m in seen] + ["seebyte", "full", "oracle"]
    for exists in ("True", "False"):
        for m in methods:
            rs = [r for r in rows if r["method"] == m and r["corridor_exists"] == exists]
            if not rs:
                continue
            dist = [float(r["distance_m"]) / 1000 for r in rs]
            to_oracle = [float(r["distance_m"]) / ref[key(r)]["oracle"] for r in rs]
            to_full = [float(r["distance_m"]) / ref[key(r)]["full"] for r in rs]
            right = sum(
                1 for r in rs if r["outcome"] == ("corridor" if exists == "True" else "no_passage")
            )
            per_round = [float(r["planning_median_s"]) for r in rs if int(r["rounds"]) > 0]
            lines.append(
                f"| {'with' if exists == 'True' else 'without'} corridor | {m} | {len(rs)} "
                f"| {median(dist):.1f} / {p90(dist):.1f} | {median(to_oracle):.2f} "
                f"| {median(to_full):.2f} | {median(int(r['rounds']) for r in rs):.0f} "
                f"| {median(int(r['replans']) for r in rs):.0f} "
                f"| {median(per_round) if per_round else 0:.2f} | {100 * right / len(rs):.0f} % |"
            )
    out = args.table or args.csv.parent / "mission_table.md"
    out.write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
