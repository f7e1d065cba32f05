"""Side by side with OR-Tools routing and PyVRP on random prize-collecting open paths.

60 nodes (the start and 59 prize nodes) uniform in a 2 km square, prizes
uniform in 100..1000, objective prize − distance, free end.  OR-Tools:
disjunction penalties equal to the prizes and a dummy end node reached at
no cost; PyVRP: optional clients with prizes and an end depot reached at no
cost.  Both get integer distances (decimetres); every path is valued again
in floating point by ``recon_opt.solver.objectives``.

Needs the ``peers`` extra (``pip install -e '.[peers]'``).  Run:
``python experiments/peers.py [--instances 10] [--out experiments/results/peers.csv]``.
"""

from __future__ import annotations

import argparse
import csv
import itertools
import sys
import time
from pathlib import Path

import numpy as np

from recon_opt.models import OrienteeringProblem
from recon_opt.solver.objectives import check_path, path_value
from recon_opt.solver.orienteering import solve

SCALE = 10  # decimetres
OUT_DIR = Path("experiments/results/runs")
"""Where a study writes unless told: never over the committed results."""


def instance(seed: int, n: int = 60) -> tuple[OrienteeringProblem, np.ndarray]:
    rng = np.random.default_rng(seed)
    xy = rng.uniform(0, 2000, size=(n, 2))
    prizes = rng.integers(100, 1001, size=n).astype(float)
    prizes[0] = 0
    d = np.sqrt(((xy[:, None] - xy[None]) ** 2).sum(-1))
    return OrienteeringProblem.from_node_prizes(d, prizes, 0, alpha=1.0), xy


def ortools_path(p: OrienteeringProblem, seconds: float) -> list[int]:
    from ortools.constraint_solver import pywrapcp, routing_enums_pb2

    n = p.n_nodes
    dint = np.zeros((n + 1, n + 1), dtype=np.int64)
    dint[:n, :n] = np.round(p.distances * SCALE).astype(np.int64)
    manager = pywrapcp.RoutingIndexManager(n + 1, 1, [0], [n])
    routing = pywrapcp.RoutingModel(manager)
    cb = routing.RegisterTransitCallback(
        lambda i, j: int(dint[manager.IndexToNode(i), manager.IndexToNode(j)])
    )
    routing.SetArcCostEvaluatorOfAllVehicles(cb)
    for v in range(1, n):
        routing.AddDisjunction([manager.NodeToIndex(v)], round(p.set_values[v] * SCALE))
    params = pywrapcp.DefaultRoutingSearchParameters()
    params.first_solution_strategy = routing_enums_pb2.FirstSolutionStrategy.PATH_CHEAPEST_ARC
    params.local_search_metaheuristic = (
        routing_enums_pb2.LocalSearchMetaheuristic.GUIDED_LOCAL_SEARCH
    )
    params.time_limit.FromMilliseconds(int(seconds * 1000))
    sol = routing.SolveWithParameters(params)
    path, index = [0], routing.Start(0)
    while True:
        index = sol.Value(routing.NextVar(index))
        if routing.IsEnd(index):
            break
        path.append(manager.IndexToNode(index))
    return path


def pyvrp_path(p: OrienteeringProblem, xy: np.ndarray, seconds: float, seed: int) -> list[int]:
    from pyvrp import Model
    from pyvrp.stop import MaxRuntime

    m = Model()
    loc_start = m.add_location(x=float(xy[0, 0]), y=float(xy[0, 1]))
    loc_end = m.add_location(x=float(xy[0, 0]), y=float(xy[0, 1]))
    start, end = m.add_depot(loc_start), m.add_depot(loc_end)
    m.add_vehicle_type(num_available=1, start_depot=start, end_depot=end)
    locs = [loc_start]
    for i in range(1, p.n_nodes):
        loc = m.add_location(x=float(xy[i, 0]), y=float(xy[i, 1]))
        m.add_client(loc, prize=round(p.set_values[i] * SCALE), required=False)
        locs.append(loc)
    for a, la in enumerate(locs):
        for b, lb in enumerate(locs):
            if a != b:
                m.add_edge(la, lb, distance=round(p.distances[a, b] * SCALE))
        m.add_edge(la, loc_end, distance=0)
        m.add_edge(loc_end, la, distance=0)
    res = m.solve(stop=MaxRuntime(seconds), seed=seed, display=False)
    routes = res.best.routes()
    if not routes:
        return [0]
    # a client activity carries the client index: client k is node k + 1
    path = [0, *(int(a.idx) + 1 for a in routes[0] if a.is_client())]
    scaled = sum(round(p.distances[a, b] * SCALE) for a, b in itertools.pairwise(path))
    if scaled != routes[0].distance():
        raise RuntimeError(f"PyVRP route read wrongly: {scaled} != {routes[0].distance()}")
    return path


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--instances", type=int, default=10)
    ap.add_argument(
        "--out",
        type=Path,
        default=OUT_DIR / f"peers-{time.strftime('%Y%m%d-%H%M%S')}.csv",
        help="the CSV to write (default: a new file in experiments/results/runs/; an existing "
        "file is never overwritten)",
    )
    args = ap.parse_args()
    if args.out.exists():
        sys.exit(f"{args.out} exists: give another --out")
    rows = []
    for seed in range(args.instances):
        p, xy = instance(seed)
        runs = {
            "recon_opt heuristic 1 s": lambda p=p: list(
                solve(p, method="heuristic", time_limit=1.0).path
            ),
            "OR-Tools 2 s": lambda p=p: ortools_path(p, 2.0),
            "PyVRP 2 s": lambda p=p, xy=xy, seed=seed: pyvrp_path(p, xy, 2.0, seed),
        }
        for name, run in runs.items():
            t = time.perf_counter()
            path = run()
            check_path(p, path)
            rows.append(
                {
                    "seed": seed,
                    "method": name,
                    "value": path_value(p, path),
                    "seconds": round(time.perf_counter() - t, 3),
                    "proven": "",
                }
            )
        r = solve(p, method="auto", time_limit=10.0)
        rows.append(
            {
                "seed": seed,
                "method": "recon_opt auto 10 s",
                "value": r.objective,
                "seconds": round(r.runtime, 3),
                "proven": r.status.value == "OPTIMAL",
            }
        )
        print(seed, [(x["method"], round(x["value"], 1), x["seconds"]) for x in rows[-4:]])
    args.out.parent.mkdir(parents=True, exist_ok=True)
    with args.out.open("w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=["seed", "method", "value", "seconds", "proven"])
        w.writeheader()
        w.writerows(rows)


if __name__ == "__main__":
    main()
