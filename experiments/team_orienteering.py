"""The team solver on Chao, Golden & Wasil's TOP sets against their best-known values.

Run:  python experiments/team_orienteering.py [--sets 1 2 3] [--every 1] [--time-limit 10]
          [--method auto] [--iterations N] [--population K] [--csv OUT.csv]

Solves every ``--every``-th instance of each set (file order) one at a time with one HiGHS
thread, and prints, per set, how many reach the best-known value
(``experiments/data/top_best_known.csv``, sources in its header), how many are proven
optimal (an instance without any path from the first point to the last within the budget is
INFEASIBLE here, 0 in the literature: a match, proven), the median and largest shortfall, and
how many have a finite bound, and the mean shortfall over the instances with a best-known
value above 0.  ``--iterations`` bounds the search by perturbations instead (the time limit
then only caps it) and ``--population`` sets the search's population
(:attr:`~recon_opt.solver.params.SolveParams.population`).  Every
plan is checked again here (``check_plan``, ``plan_value``) and every bound is checked
against the best-known value (a bound below it would be wrong).
"""

from __future__ import annotations

import argparse
import csv
import dataclasses
import math
import statistics
import sys
from pathlib import Path

from recon_opt.formats.benchmarks import read_top
from recon_opt.solver.objectives import check_plan, plan_value
from recon_opt.solver.orienteering import solve
from recon_opt.solver.params import SolveParams

ROOT = Path(__file__).resolve().parents[1]
TOP = ROOT.parent / "shared" / "benchmarks" / "team_orienteering"
BEST = Path(__file__).with_name("data") / "top_best_known.csv"


def best_known() -> dict[str, float]:
    """The best-known value of each instance."""
    with BEST.open() as f:
        rows = csv.DictReader(line for line in f if not line.startswith("#"))
        return {r["instance"]: float(r["best_known"]) for r in rows}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sets", type=int, nargs="+", default=[1, 2, 3])
    ap.add_argument("--every", type=int, default=1)
    ap.add_argument("--time-limit", type=float, default=10.0)
    ap.add_argument("--method", default="auto")
    ap.add_argument("--iterations", type=int)
    ap.add_argument("--population", type=int, default=SolveParams().population)
    ap.add_argument("--csv", type=Path)
    args = ap.parse_args()
    params = SolveParams(population=args.population)
    best = best_known()
    rows = []
    for s in args.sets:
        files = sorted((TOP / f"set{s}").glob("*.txt"))[:: args.every]
        for f in files:
            problem = read_top(f)
            r = solve(
                problem,
                args.method,
                params,
                time_limit=args.time_limit,
                iterations=args.iterations,
                seed=0,
            )
            b = best[f.stem]
            if r.status.value == "INFEASIBLE":  # no path from the first point to the last
                assert b == 0, f"{f.stem}: infeasible here, {b} published"
                r = dataclasses.replace(r, objective=0.0, bound=0.0)
            else:
                plan = [list(p) for p in r.paths]
                check_plan(problem, plan)
                assert abs(plan_value(problem, plan) - r.objective) < 1e-6
            if r.bound < b - 1e-6:
                print(f"WRONG BOUND {f.stem}: {r.bound} below the best known {b}", file=sys.stderr)
            row = {
                "set": s,
                "instance": f.stem,
                "status": r.status.value,
                "objective": r.objective,
                "best_known": b,
                "bound": r.bound,
                "runtime": round(r.runtime, 3),
                "shortfall": (b - r.objective) / b if b else 0.0,
            }
            rows.append(row)
            print(
                f"{f.stem:9} {r.status.value:10} {r.objective:7.0f} {b:7.0f} "
                f"bound {r.bound:8.1f} {r.runtime:6.2f} s",
                flush=True,
            )
    print("\n| set | instances | at best known | proven | median shortfall | max | bound | mean* |")
    print("| --- | --- | --- | --- | --- | --- | --- | --- |")
    for s in args.sets:
        part = [r for r in rows if r["set"] == s]
        if not part:
            continue
        short = [float(r["shortfall"]) for r in part]
        at = sum(x <= 1e-9 for x in short)
        proven = sum(r["status"] in ("OPTIMAL", "INFEASIBLE") for r in part)
        bounded = sum(math.isfinite(float(r["bound"])) for r in part)
        valued = [float(r["shortfall"]) for r in part if float(r["best_known"]) > 0]
        mean = statistics.mean(valued) if valued else 0.0
        print(
            f"| {s} | {len(part)} | {at} | {proven} | {statistics.median(short):.2%} | "
            f"{max(short):.2%} | {bounded} | {mean:.2%} |"
        )
    if args.csv:
        with args.csv.open("w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=list(rows[0]))
            w.writeheader()
            w.writerows(rows)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
