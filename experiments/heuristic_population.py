"""The heuristic's population against its walk from the best path alone: Chao's 40 instances
against the best value known (the best of any run in the solver study's and Chao-at-60 s's
stores), and the ten 60-node prize paths of ``peers.py`` against PyVRP's 2 s values
(``experiments/results/peers.csv``); ``heuristic``, seed 0.

Run: ``.venv/bin/python experiments/heuristic_population.py --population 8 --iterations 1000``
(or ``--limit 1`` for a time bound; ``--population 1`` restarts from the best path alone).
"""

from __future__ import annotations

import argparse
import csv
import sys
from pathlib import Path

from recon_opt.formats.benchmarks import read_op
from recon_opt.solver.orienteering import solve
from recon_opt.solver.params import SolveParams
from recon_opt.studies.store import ResultStore

HERE = Path(__file__).resolve().parent
CHAO = HERE.parent.parent / "shared" / "benchmarks" / "orienteering" / "chao"
STORES = (HERE / "results" / "chao_60s", HERE / "results" / "solver_study")


def best_known() -> dict[str, float]:
    """Per Chao file name, the best coverage value any stored run reached."""
    best: dict[str, float] = {}
    for store in STORES:
        for r in ResultStore(store).rows():
            name = str(r.get("file") or "")
            kind = r.get("objective_kind") or "coverage"
            if "chao" in name and r.get("objective") is not None and kind == "coverage":
                key = Path(name).name
                best[key] = max(best.get(key, float("-inf")), float(r["objective"]))
    return best


def main() -> None:
    """Print one line for Chao and one for the peers' paths."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--population", type=int, default=SolveParams().population)
    bound = parser.add_mutually_exclusive_group(required=True)
    bound.add_argument("--iterations", type=int, help="perturbations (deterministic)")
    bound.add_argument("--limit", type=float, help="seconds")
    args = parser.parse_args()
    params = SolveParams(population=args.population)
    limits = (
        {"time_limit": 600.0, "iterations": args.iterations}
        if args.iterations
        else {"time_limit": args.limit}
    )
    best = best_known()
    short = []
    for path in sorted(CHAO.glob("set*/*.txt")):
        result = solve(read_op(path), method="heuristic", params=params, seed=0, **limits)
        short.append((best[path.name] - result.objective) / best[path.name])
    within = sum(s <= 0.01 for s in short)
    at = sum(s <= 1e-9 for s in short)
    print(
        f"chao: within 1 % {within} of {len(short)}, at the best {at}, Σ shortfall {sum(short):.3f}"
    )
    sys.path.insert(0, str(HERE))
    import peers  # the peers' instances

    with (HERE / "results" / "peers.csv").open() as f:
        pyvrp = {
            int(r["seed"]): float(r["value"])
            for r in csv.DictReader(f)
            if r["method"] == "PyVRP 2 s"
        }
    hits = 0
    for seed in range(10):
        problem, _ = peers.instance(seed)
        result = solve(problem, method="heuristic", params=params, seed=0, **limits)
        hits += result.objective >= pyvrp[seed] - 1e-6
    print(f"peers: at PyVRP's 2 s value {hits} of 10")


if __name__ == "__main__":
    main()
