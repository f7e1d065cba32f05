"""Solver study: MIP at 1 s and 10 s, heuristic at 0.1 s and 1 s, auto at 10 s: value, bound, gap.

Instance sets: recon rounds from 20×20 seabeds after the lawnmower (flat
fractions 0.4 / 0.5 / 0.6, correlation 2, 20 seeds each, default λ), the
Tsiligirides sets, Chao 64 and 66, and OPLib gen1–gen3 up to 100 nodes.

Run: ``python experiments/solver_study.py [--sets recon,tsiligirides,chao,oplib]
[--runs mip:1,mip:10,heuristic:0.1,heuristic:1,auto:10]
[--out experiments/results/solver_study.csv]``; then
``python experiments/solver_report.py`` writes the table and the figure.
"""

from __future__ import annotations

import argparse
import csv
import re
import sys
import time
from collections.abc import Iterator
from pathlib import Path

from recon_opt.benchmarks import read_op, read_oplib
from recon_opt.mission import run_phase1
from recon_opt.models import OrienteeringProblem, ReconInstance
from recon_opt.seabed import random_seabed
from recon_opt.solvers import solve

BENCH = Path(__file__).resolve().parents[2] / "shared" / "benchmarks" / "orienteering"
RUNS = [("mip", 1.0), ("mip", 10.0), ("heuristic", 0.1), ("heuristic", 1.0), ("auto", 10.0)]
OUT_DIR = Path("experiments/results/runs")
"""Where a study writes unless told: never over the committed results."""


def instances(sets: list[str]) -> Iterator[tuple[str, str, OrienteeringProblem | ReconInstance]]:
    """(set, name, problem) for every instance of the chosen sets."""
    if "recon" in sets:
        for flat in (0.4, 0.5, 0.6):
            for seed in range(20):
                inst = run_phase1(random_seabed(20, flat, 2.0, seed)).instance
                yield "recon", f"recon-f{flat}-s{seed}", inst
    if "tsiligirides" in sets:
        for f in sorted((BENCH / "tsiligirides").glob("set*/*.txt")):
            yield "tsiligirides", f.stem, read_op(f)
    if "chao" in sets:
        for f in sorted((BENCH / "chao").glob("set*/*.txt")):
            yield "chao", f.stem, read_op(f)
    if "oplib" in sets:
        for gen in ("gen1", "gen2", "gen3"):
            for f in sorted((BENCH / "fischetti_oplib" / gen).glob("*.oplib")):
                dim = int(re.search(r"(\d+)-gen", f.name).group(1))  # type: ignore[union-attr]
                if dim <= 100:
                    yield f"oplib-{gen}", f.stem, read_oplib(f)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sets", default="recon,tsiligirides,chao,oplib")
    ap.add_argument(
        "--runs",
        default=",".join(f"{m}:{t:g}" for m, t in RUNS),
        help="method:seconds pairs, comma-separated (default: %(default)s)",
    )
    ap.add_argument(
        "--out",
        type=Path,
        default=Path("experiments/results/runs")
        / f"solver_study-{time.strftime('%Y%m%d-%H%M%S')}.csv",
        help="the CSV to write (default: a new file in experiments/results/runs/; an existing "
        "file is never overwritten)",
    )
    args = ap.parse_args()
    if args.out.exists():
        sys.exit(f"{args.out} exists: give another --out")
    sets = args.sets.split(",")
    runs = [(m, float(t)) for m, _, t in (run.partition(":") for run in args.runs.split(","))]
    args.out.parent.mkdir(parents=True, exist_ok=True)
    fields = [
        "set",
        "instance",
        "nodes",
        "method",
        "time_limit",
        "status",
        "objective",
        "bound",
        "gap",
        "runtime",
        "time_to_first",
        "time_to_best",
    ]
    with args.out.open("w", newline="") as fh:
        writer = csv.DictWriter(fh, fieldnames=fields)
        writer.writeheader()
        for k, (group, name, problem) in enumerate(instances(sets)):
            for method, limit in runs:
                r = solve(problem, method=method, time_limit=limit, seed=0)
                writer.writerow(
                    {
                        "set": group,
                        "instance": name,
                        "nodes": r.stats.get("nodes"),
                        "method": method,
                        "time_limit": limit,
                        "status": r.status.value,
                        "objective": r.objective,
                        "bound": r.bound,
                        "gap": r.gap,
                        "runtime": round(r.runtime, 4),
                        "time_to_first": r.time_to_first,
                        "time_to_best": r.time_to_best,
                    }
                )
                fh.flush()
            print(f"[{time.strftime('%H:%M:%S')}] {k + 1:4d} {group:14s} {name}", file=sys.stderr)


if __name__ == "__main__":
    main()
