"""Fleet missions against one vehicle on the same seabeds: makespan, total distance, outcome.

One vehicle's makespan is its distance at the fleet's default speed (1.5 m/s).  Every mission
is audited (a wrong outcome raises).  Writes one CSV row per fleet mission and prints the
medians per fleet size, period and comms loss.

    python experiments/fleet_missions.py --seeds 0 10 --vehicles 2 3 --every 1800 3600
"""

from __future__ import annotations

import argparse
import csv
import itertools
import statistics
import time
from pathlib import Path

from recon_opt.fleet.flight import FleetConfig, run_fleet_mission
from recon_opt.formats.tables import table
from recon_opt.mission.loop import MissionConfig, run_mission
from recon_opt.models.fleet import DEFAULT_SPEED_MPS
from recon_opt.world.corridors import flat_corridor_exists
from recon_opt.world.seabed import random_seabed

FIELDS = (
    "seed",
    "corridor_exists",
    "vehicles",
    "every_s",
    "comms_loss",
    "outcome",
    "right",
    "makespan_s",
    "distance_m",
    "one_makespan_s",
    "one_distance_m",
    "makespan_ratio",
    "distance_ratio",
    "rendezvous",
    "lost",
    "wall_s",
)


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--seeds", type=int, nargs=2, default=(0, 10), help="first and past-last seed")
    p.add_argument("--n", type=int, default=20)
    p.add_argument("--vehicles", type=int, nargs="+", default=[2, 3])
    p.add_argument("--every", type=float, nargs="+", default=[1800.0])
    p.add_argument("--comms-loss", type=float, nargs="+", default=[0.0])
    p.add_argument(
        "--out", type=Path, default=Path("experiments/results/fleet_missions/missions.csv")
    )
    args = p.parse_args()
    args.out.parent.mkdir(parents=True, exist_ok=True)
    rows = []
    with args.out.open("w", newline="") as f:
        writer = csv.DictWriter(f, FIELDS)
        writer.writeheader()
        for seed in range(*args.seeds):
            seabed = random_seabed(n=args.n, seed=seed)
            one = run_mission(seabed, MissionConfig())
            combos = itertools.product(args.vehicles, args.every, args.comms_loss)
            for k, every, loss in combos:
                began = time.perf_counter()
                fleet = FleetConfig.identical(
                    k, rendezvous_every_s=every, window_s=every / 6, comms_loss=loss
                )
                log = run_fleet_mission(seabed, fleet, MissionConfig())
                one_makespan = one.distance_m / DEFAULT_SPEED_MPS
                row = {
                    "seed": seed,
                    "corridor_exists": flat_corridor_exists(seabed),
                    "vehicles": k,
                    "every_s": every,
                    "comms_loss": loss,
                    "outcome": log.outcome.value,
                    "right": log.outcome is one.outcome,
                    "makespan_s": round(log.makespan_s, 1),
                    "distance_m": round(log.distance_m, 1),
                    "one_makespan_s": round(one_makespan, 1),
                    "one_distance_m": round(one.distance_m, 1),
                    "makespan_ratio": round(log.makespan_s / one_makespan, 3),
                    "distance_ratio": round(log.distance_m / one.distance_m, 3),
                    "rendezvous": len(log.surfacings),
                    "lost": sum(not s.exchanged for s in log.surfacings),
                    "wall_s": round(time.perf_counter() - began, 1),
                }
                writer.writerow(row)
                f.flush()
                rows.append(row)
                print(*row.values(), flush=True)
    summary = []
    for key, group in itertools.groupby(
        sorted(rows, key=lambda r: (r["vehicles"], r["every_s"], r["comms_loss"])),
        key=lambda r: (r["vehicles"], r["every_s"], r["comms_loss"]),
    ):
        g = list(group)
        summary.append(
            [
                *key,
                len(g),
                sum(r["right"] for r in g),
                statistics.median(r["makespan_ratio"] for r in g),
                statistics.median(r["distance_ratio"] for r in g),
            ]
        )
    heads = ["vehicles", "every s", "comms loss", "seabeds", "right", "makespan ×", "distance ×"]
    print(table(heads, summary))


if __name__ == "__main__":
    main()
