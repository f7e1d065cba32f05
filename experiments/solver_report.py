"""Summarise ``solver_study.csv``: a Markdown table and a figure of gaps.

Run: ``python experiments/solver_report.py [--csv experiments/results/solver_study.csv]``.
Writes ``experiments/results/solver_table.md`` and ``solver_gaps.png``.
"""

from __future__ import annotations

import argparse
import csv
import math
from collections import defaultdict
from pathlib import Path
from statistics import median

from recon_opt.models.result import relative_gap


def load(path: Path) -> list[dict[str, str]]:
    with path.open() as fh:
        return list(csv.DictReader(fh))


def as_float(v: str) -> float:
    return float(v) if v not in ("", "None") else math.nan


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--csv", type=Path, default=Path("experiments/results/solver_study.csv"))
    args = ap.parse_args()
    rows = load(args.csv)
    best_value: dict[str, float] = defaultdict(lambda: -math.inf)
    best_bound: dict[str, float] = defaultdict(lambda: math.inf)
    for r in rows:
        best_value[r["instance"]] = max(best_value[r["instance"]], as_float(r["objective"]))
        best_bound[r["instance"]] = min(best_bound[r["instance"]], as_float(r["bound"]))
    by: dict[tuple[str, str, float], list[dict[str, str]]] = defaultdict(list)
    for r in rows:
        by[(r["set"], r["method"], float(r["time_limit"]))].append(r)
    sets = sorted({r["set"] for r in rows}, key=lambda s: (s != "recon", s))

    lines = [
        "| set | n | MIP 1 s: optimal | MIP 10 s: optimal | MIP 10 s: decided (gap ≤ 1 %) "
        "| MIP 10 s: median gap | heuristic 0.1 s: median gap | heuristic 1 s: median gap "
        "| heuristic 1 s: at best known | first incumbent (median s) "
        "| best incumbent, MIP 10 s (median s) |",
        "| --- |" + " ---: |" * 10,
    ]
    timing = [
        "| set | n | MIP 10 s: optimal in < 1 s (slowest proof, s) | auto 10 s: optimal "
        "| auto 10 s: optimal in < 1 s (slowest proof, s) | auto 10 s: decided (gap ≤ 1 %) "
        "| auto 10 s: median gap | auto 60 s: optimal (slowest proof, s) "
        "| most time past the limit (s) |",
        "| --- |" + " ---: |" * 8,
    ]
    fig_data = {}
    for s in sets:
        m1, m10 = by[(s, "mip", 1.0)], by[(s, "mip", 10.0)]
        h01, h1 = by[(s, "heuristic", 0.1)], by[(s, "heuristic", 1.0)]
        a10, a60 = by[(s, "auto", 10.0)], by[(s, "auto", 60.0)]
        n = len(m10)

        def pct(rs: list[dict[str, str]], cond) -> str:  # type: ignore[no-untyped-def]
            return f"{100 * sum(1 for r in rs if cond(r)) / max(len(rs), 1):.0f} %"

        def gaps(rs: list[dict[str, str]]) -> list[float]:
            return [relative_gap(as_float(r["objective"]), best_bound[r["instance"]]) for r in rs]

        def proofs(rs: list[dict[str, str]], within: float = math.inf) -> str:
            times = [as_float(r["runtime"]) for r in rs if r["status"] == "OPTIMAL"]
            if not rs:
                return ""
            fast = sum(1 for t in times if t < within)
            slowest = f"{max(times):.2f}" if times else "—"
            return f"{fast} of {len(rs)} ({slowest})"

        at_best = pct(h1, lambda r: as_float(r["objective"]) >= best_value[r["instance"]] - 1e-6)
        g10 = [as_float(r["gap"]) for r in m10]
        lines.append(
            f"| {s} | {n} | {pct(m1, lambda r: r['status'] == 'OPTIMAL')} "
            f"| {pct(m10, lambda r: r['status'] == 'OPTIMAL')} "
            f"| {pct(m10, lambda r: as_float(r['gap']) <= 0.01)} "
            f"| {100 * median(g10):.2f} % "
            f"| {100 * median(gaps(h01)):.2f} % | {100 * median(gaps(h1)):.2f} % | {at_best} "
            f"| {median(as_float(r['time_to_first']) for r in m10):.3f} "
            f"| {median(as_float(r['time_to_best']) for r in m10):.2f} |"
        )
        over = max(as_float(r["runtime"]) - float(r["time_limit"]) for r in rows if r["set"] == s)
        timing.append(
            f"| {s} | {n} | {proofs(m10, 1.0)} "
            f"| {sum(1 for r in a10 if r['status'] == 'OPTIMAL')} | {proofs(a10, 1.0)} "
            f"| {pct(a10, lambda r: as_float(r['gap']) <= 0.01)} "
            f"| {100 * median(as_float(r['gap']) for r in a10):.2f} % "
            f"| {proofs(a60)} | {max(over, 0.0):.3f} |"
        )
        fig_data[s] = (g10, gaps(h1))
    table = "\n".join([*lines, "", *timing]) + "\n"
    out = args.csv.parent
    (out / "solver_table.md").write_text(table)
    print(table, end="")

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(10, 4.5), layout="constrained")
    labels = list(fig_data)
    for k, (_name, (mip, heur)) in enumerate(fig_data.items()):
        for j, (vals, colour) in enumerate(((mip, "#1f5fbf"), (heur, "#e07b00"))):
            finite = [100 * min(v, 1.0) for v in vals if math.isfinite(v)]
            ax.scatter(
                [k + (j - 0.5) * 0.3] * len(finite),
                finite,
                s=10,
                alpha=0.5,
                color=colour,
                label=("MIP 10 s gap" if j == 0 else "heuristic 1 s gap to best bound")
                if k == 0
                else None,
            )
    ax.set_xticks(range(len(labels)), labels)
    ax.set_ylabel("gap (%)")
    ax.set_yscale("symlog", linthresh=0.1)
    ax.set_ylim(bottom=0)
    ax.legend()
    ax.set_title("Gaps per instance set (2-core VM; each dot one instance)")
    fig.savefig(out / "solver_gaps.png", dpi=120)


if __name__ == "__main__":
    main()
