"""Planning per round in whole missions on the fine grids: the median over every round of ten
default missions (seeds 0–9, flat 0.5, correlation 2) on 40 × 40 and 50 × 50 grids of the 2 km
area, without phase 1 (the default) and after the lawnmower, with the kilometres flown (the same
for two versions that fly the same missions) and the longest mission's wall seconds.

Run: ``python experiments/benchmarks/fine_grid_planning.py``; against another version in the
same run, that version's checkout first on ``PYTHONPATH``
(``git worktree add /tmp/base REV && PYTHONPATH=/tmp/base python ...``).
"""

from __future__ import annotations

import statistics
import time

from recon_opt.mission.loop import MissionConfig, run_mission
from recon_opt.world.seabed import random_seabed


def main() -> None:
    for n in (40, 50):
        for phase1 in ("none", "lawnmower"):
            times: list[float] = []
            km, longest = 0.0, 0.0
            for seed in range(10):
                began = time.perf_counter()
                log = run_mission(
                    random_seabed(n, 0.5, 2.0, seed), MissionConfig(seed=seed, phase1=phase1)
                )
                longest = max(longest, time.perf_counter() - began)
                times += [r.planning_time_s for r in log.rounds]
                km += log.distance_m / 1000
            print(
                f"{n} x {n}  phase 1 {phase1:9}  planning median {statistics.median(times):.4f} s"
                f"  over {len(times)} rounds  {km:.1f} km  longest mission {longest:.1f} s"
            )


if __name__ == "__main__":
    main()
