"""Time and memory of a first planning round by the size of the area.

Run:  python experiments/area_sizes.py [--sizes 20 30 40 50] [--seeds 1 2 3] [--flat 0.5]
          [--time-limit 10] [--csv OUT.csv]

For each grid side ``n`` and seed: the lawnmower and the first round's formulation
(``run_phase1``: knowledge, hypotheses, waypoints, coverage), the round as an orienteering
problem, then ``solve(method="auto")`` on the coverage objective with one HiGHS thread.  Each
round runs in a process of its own, so that its peak resident memory is its own; a thread
samples the resident memory every 10 ms, and each stage's peak is the largest sample inside
it (the solve's stages as its ``stats["stages"]`` records them: the LP with its cuts, the MIP,
the searches between).  Prints a row per round and a table per size: waypoints, the seconds
and peak MB of the formulation, the LP and the MIP, the gap, and how many rounds are decided
(gap at most 1 %).  Timings are the machine's: run it alone.
"""

from __future__ import annotations

import argparse
import csv
import json
import os
import statistics
import subprocess
import sys
import threading
import time
from pathlib import Path

_PAGE = os.sysconf("SC_PAGE_SIZE")
_FIELDS = [
    "n", "seed", "waypoints", "hypotheses", "formulation_s", "formulation_mb", "lp_s", "lp_mb",
    "mip_s", "mip_mb", "status", "objective", "bound", "gap", "runtime_s",
]  # fmt: skip


class MemorySampler:
    """Resident memory of this process, sampled in a thread every ``period`` seconds."""

    def __init__(self, period: float = 0.01) -> None:
        self.samples: list[tuple[float, float]] = []
        self._period, self._done = period, threading.Event()
        self._thread = threading.Thread(target=self._run, daemon=True)
        self._thread.start()

    def _run(self) -> None:
        with open("/proc/self/statm") as statm:
            while not self._done.is_set():
                statm.seek(0)
                resident = int(statm.read().split()[1]) * _PAGE / 1e6
                self.samples.append((time.perf_counter(), resident))
                time.sleep(self._period)

    def peak(self, start: float, end: float) -> float:
        """The largest sample between ``start`` and ``end`` (MB), or the one nearest before."""
        inside = [mb for t, mb in self.samples if start <= t <= end]
        before = [mb for t, mb in self.samples if t < start][-1:]
        return max(inside or before or [float("nan")])

    def stop(self) -> None:
        """End the sampling."""
        self._done.set()
        self._thread.join()


def one_round(n: int, seed: int, flat: float, time_limit: float) -> dict[str, object]:
    """Formulate and solve one first round in this process; the row of the table."""
    from recon_opt.mission.loop import run_phase1
    from recon_opt.models import OrienteeringProblem
    from recon_opt.solver.orienteering import solve
    from recon_opt.world.seabed import random_seabed

    solve(run_phase1(random_seabed(8, flat, 1.0, seed)).instance, "auto", time_limit=1.0)
    sampler = MemorySampler()  # after a small round has loaded the compiled kernels
    began = time.perf_counter()
    instance = run_phase1(random_seabed(n, flat, 1.0, seed)).instance
    problem = OrienteeringProblem.from_recon(instance)
    formulated = time.perf_counter()
    r = solve(problem, method="auto", time_limit=time_limit, seed=seed)
    sampler.stop()
    # the solve's clock starts as it is called; its stages follow one another
    bounds: dict[str, list[tuple[float, float]]] = {}
    previous = formulated
    for stage, end in r.stats["stages"]:
        bounds.setdefault(stage, []).append((previous, formulated + end))
        previous = formulated + end

    def spent(stage: str) -> tuple[float, float]:
        spans = bounds.get(stage, [])
        seconds = sum(b - a for a, b in spans)
        peak = max((sampler.peak(a, b) for a, b in spans), default=float("nan"))
        return seconds, peak

    lp_s, lp_mb = spent("lp")
    mip_s, mip_mb = spent("mip")
    gap = (r.bound - r.objective) / max(abs(r.objective), 1e-9)
    return {
        "n": n,
        "seed": seed,
        "waypoints": instance.n_waypoints,
        "hypotheses": problem.n_sets,
        "formulation_s": round(formulated - began, 3),
        "formulation_mb": round(sampler.peak(began, formulated), 1),
        "lp_s": round(lp_s, 3),
        "lp_mb": round(lp_mb, 1),
        "mip_s": round(mip_s, 3),
        "mip_mb": round(mip_mb, 1),
        "status": r.status.value,
        "objective": round(r.objective, 3),
        "bound": round(r.bound, 3),
        "gap": round(gap, 5),
        "runtime_s": round(r.runtime, 3),
    }


def table(rows: list[dict[str, object]]) -> str:
    """Medians per size (markdown)."""
    lines = [
        "| side | rounds | waypoints | formulation s / MB | LP s / MB | MIP s / MB "
        "| median gap | decided (gap ≤ 1 %) | bound |",
        "| --- | --- | --- | --- | --- | --- | --- | --- | --- |",
    ]
    for n in sorted({int(str(r["n"])) for r in rows}):
        group = [r for r in rows if r["n"] == n]

        def med(key: str, group: list[dict[str, object]] = group) -> float:
            return statistics.median(float(str(r[key])) for r in group)

        wp = sorted(int(str(r["waypoints"])) for r in group)
        decided = sum(float(str(r["gap"])) <= 0.01 for r in group)
        bounded = sum(float(str(r["bound"])) < float("inf") for r in group)
        lines.append(
            f"| {n} | {len(group)} | {wp[0]}–{wp[-1]} "
            f"| {med('formulation_s'):.2f} / {med('formulation_mb'):.0f} "
            f"| {med('lp_s'):.2f} / {med('lp_mb'):.0f} | {med('mip_s'):.2f} / {med('mip_mb'):.0f} "
            f"| {100 * med('gap'):.2f} % | {decided} of {len(group)} | {bounded} of {len(group)} |"
        )
    return "\n".join(lines)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", type=int, nargs="+", default=[20, 30, 40, 50])
    ap.add_argument("--seeds", type=int, nargs="+", default=[1, 2, 3])
    ap.add_argument("--flat", type=float, default=0.5)
    ap.add_argument("--time-limit", type=float, default=10.0)
    ap.add_argument("--csv", type=Path)
    ap.add_argument("--one", nargs=2, type=int, help=argparse.SUPPRESS)  # a child's round
    args = ap.parse_args()
    if args.one:
        row = one_round(args.one[0], args.one[1], args.flat, args.time_limit)
        print(json.dumps(row))
        return 0
    rows = []
    for n in args.sizes:
        for seed in args.seeds:
            child = [sys.executable, __file__, "--one", str(n), str(seed)]
            child += ["--flat", str(args.flat), "--time-limit", str(args.time_limit)]
            out = subprocess.run(child, capture_output=True, text=True, check=True).stdout
            row = json.loads(out.strip().splitlines()[-1])
            rows.append(row)
            print(
                f"n {n:3d} seed {seed:2d}: {row['waypoints']:5d} waypoints, "
                f"formulation {row['formulation_s']:6.2f} s, LP {row['lp_s']:5.2f} s, "
                f"MIP {row['mip_s']:5.2f} s, peak {row['mip_mb']} MB, {row['status']}, "
                f"gap {100 * float(row['gap']):.2f} %",
                flush=True,
            )
    print()
    print(table(rows))
    if args.csv:
        with args.csv.open("w", newline="") as f:
            writer = csv.DictWriter(f, fieldnames=_FIELDS)
            writer.writeheader()
            writer.writerows(rows)
    return 0


if __name__ == "__main__":
    sys.exit(main())
