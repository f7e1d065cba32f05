"""Mission study: planners against the baselines on seeded 20×20 seabeds.

Flat fractions 0.45 / 0.55 / 0.65 × correlation lengths 1 / 2 / 3 × seeds;
planners auto, mip, heuristic, greedy (per-round bound 10 s) against full
coverage, SeeByte and the oracle.  Every mission is audited (an audit
failure stops the study).

Run: ``python experiments/mission_study.py [--seeds 30] [--out FILE.csv]``;
then ``python experiments/mission_report.py``.
"""

from __future__ import annotations

import argparse
import csv
import statistics
import sys
import time
from pathlib import Path

from recon_opt.corridors import flat_corridor_exists
from recon_opt.mission import MissionConfig, run_baseline, run_mission
from recon_opt.seabed import random_seabed

PLANNERS = ("auto", "mip", "heuristic", "greedy")
BASELINES = ("full", "seebyte", "oracle")
OUT_DIR = Path("experiments/results/runs")
"""Where a study writes unless told: never over the committed results."""


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=30)
    ap.add_argument("--first-seed", type=int, default=0)
    ap.add_argument("--time-limit", type=float, default=10.0)
    ap.add_argument(
        "--planners",
        default=",".join([*PLANNERS, "auto+barrier"]),
        help="planners, comma-separated; a '+barrier' suffix turns the barrier check on",
    )
    ap.add_argument(
        "--out",
        type=Path,
        default=Path("experiments/results/runs")
        / f"mission_study-{time.strftime('%Y%m%d-%H%M%S')}.csv",
        help="the CSV to write (default: a new file in experiments/results/runs/; an existing "
        "file is never overwritten)",
    )
    args = ap.parse_args()
    if args.out.exists():
        sys.exit(f"{args.out} exists: give another --out")
    args.out.parent.mkdir(parents=True, exist_ok=True)
    fields = [
        "flat",
        "corr",
        "seed",
        "corridor_exists",
        "method",
        "outcome",
        "distance_m",
        "rounds",
        "replans",
        "phase3_attempts",
        "planning_total_s",
        "planning_median_s",
        "planning_max_s",
        "wall_s",
        "observed_fraction",
    ]
    with args.out.open("w", newline="") as fh:
        writer = csv.DictWriter(fh, fieldnames=fields)
        writer.writeheader()
        for seed in range(args.first_seed, args.first_seed + args.seeds):
            for flat in (0.45, 0.55, 0.65):
                for corr in (1.0, 2.0, 3.0):
                    sb = random_seabed(20, flat, corr, seed)
                    exists = flat_corridor_exists(sb)
                    logs = [run_baseline(sb, b) for b in BASELINES]
                    for planner in args.planners.split(","):
                        name, _, extra = planner.partition("+")
                        cfg = MissionConfig(
                            planner=name,
                            time_limit=args.time_limit,
                            seed=seed,
                            barrier_check=extra == "barrier",
                        )
                        logs.append(run_mission(sb, cfg))  # audited inside
                    for log in logs:
                        times = [r.planning_time_s for r in log.rounds]
                        writer.writerow(
                            {
                                "flat": flat,
                                "corr": corr,
                                "seed": seed,
                                "corridor_exists": exists,
                                "method": log.method,
                                "outcome": log.outcome.value,
                                "distance_m": round(log.distance_m, 3),
                                "rounds": len(log.rounds),
                                "replans": len(log.replans),
                                "phase3_attempts": log.phase3_attempts,
                                "planning_total_s": round(sum(times), 4),
                                "planning_median_s": round(statistics.median(times), 4)
                                if times
                                else 0,
                                "planning_max_s": round(max(times), 4) if times else 0,
                                "wall_s": round(log.wall_time_s, 3),
                                "observed_fraction": round(log.observed_fraction, 4),
                            }
                        )
                    fh.flush()
                    print(
                        f"[{time.strftime('%H:%M:%S')}] seed {seed} flat {flat} corr {corr}",
                        file=sys.stderr,
                    )


if __name__ == "__main__":
    main()
