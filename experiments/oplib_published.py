"""OPLib's published best values against a study's solves.

Kobeaga, Merino & Lozano (2018, "An efficient evolutionary algorithm for the orienteering
problem", Computers & Operations Research 90, 42-59) published the routes their EA4OP found on
every OPLib instance, in OPLib's own repository (GitHub ``bcamath-ds/OPLib``, commit
``823ac3e8``, folder ``solutions/ea4op/gen1`` ... ``gen4``).  Two steps:

``routes``: each published route of an instance in the workplace's benchmark folder
(``fischetti_oplib/``, the same commit) valued again by ``recon_opt.solver.objectives`` on the
instance as the project reads it (feasibility, score, length), into
``experiments/data/oplib_ea4op.csv``; the routes themselves are not kept.

``compare``: a study store's OPLib solves against those values, per set, method (and engine)
and time limit: how many runs are at or above the published value, above it, the largest shortfall,
and whether any bound lies below a published (feasible) value, which would make it no bound.

Run::

    git clone https://github.com/bcamath-ds/OPLib /tmp/OPLib   # outside the project
    python experiments/oplib_published.py routes --solutions /tmp/OPLib/solutions/ea4op
    python experiments/oplib_published.py compare experiments/results/solver_study
"""

from __future__ import annotations

import argparse
import csv
import math
import sys
from collections import defaultdict
from pathlib import Path

from recon_opt.formats.benchmarks import read_oplib
from recon_opt.formats.tables import table
from recon_opt.solver.objectives import PlanError, check_path, coverage_value, path_length
from recon_opt.studies.report import solver_method
from recon_opt.studies.store import ResultStore

BENCH = Path(__file__).resolve().parents[2] / "shared" / "benchmarks" / "orienteering"
VALUES = Path(__file__).resolve().parent / "data" / "oplib_ea4op.csv"
FIELDS = ("set", "file", "published_score", "route_score", "route_length", "cost_limit")
HEADER = """\
# OPLib's published EA4OP values: Kobeaga, Merino & Lozano (2018), Computers & Operations
#   Research 90, 42-59, routes in GitHub bcamath-ds/OPLib@823ac3e8 solutions/ea4op/.
# published_score: the route file's ROUTE_SCORE; route_score, route_length: that route valued
#   again by recon_opt.solver.objectives on the workplace's copy of the instance (every route
#   here is feasible: its length is within cost_limit); they differ on three gen3 instances (a280,
#   rat195, tsp225), whose scores OPLib corrected (commit 8e9cd01) after the routes were
#   published.  Compare with route_score.  Written by experiments/oplib_published.py routes.
"""


def _route(path: Path) -> tuple[int, list[int]]:
    """A ``.sol`` file's ROUTE_SCORE and its node sequence (0-based)."""
    score, nodes, inside = None, [], False
    for raw in path.read_text().splitlines():
        line = raw.strip()
        if line == "NODE_SEQUENCE_SECTION":
            inside = True
        elif inside and line.lstrip("-").isdigit():
            if int(line) < 0:
                break
            nodes.append(int(line) - 1)
        elif line.startswith("ROUTE_SCORE"):
            score = int(line.split(":", 1)[1])
    if score is None or not nodes:
        raise SystemExit(f"{path}: no ROUTE_SCORE or no NODE_SEQUENCE_SECTION")
    return score, nodes


def routes(solutions: Path, out: Path) -> int:
    """Value every published route of a workplace instance again; write the table."""
    if out.exists():
        raise SystemExit(f"{out} exists; remove it first (it is committed)")
    rows = []
    for gen in ("gen1", "gen2", "gen3", "gen4"):
        for instance in sorted((BENCH / "fischetti_oplib" / gen).glob("*.oplib")):
            problem = read_oplib(instance)
            sol = solutions / gen / instance.name.replace("-class-II", "").replace(".oplib", ".sol")
            if not sol.exists():
                raise SystemExit(f"{sol}: no published route for {instance.name}")
            score, nodes = _route(sol)
            tour = nodes if nodes[-1] == nodes[0] and len(nodes) > 1 else [*nodes, nodes[0]]
            try:
                check_path(problem, tour)
            except PlanError as exc:
                raise SystemExit(
                    f"{sol}: the published route is not feasible here: {exc}"
                ) from None
            value = coverage_value(problem, tour)
            if value != score:
                print(f"{instance.name}: published {score}, valued here {value:g}", file=sys.stderr)
            length = path_length(problem.distances, tour)
            rows.append(
                (gen, instance.name, score, f"{value:g}", f"{length:g}", f"{problem.budget:g}")
            )
    with out.open("w", newline="") as f:
        f.write(HEADER)
        csv.writer(f).writerows([FIELDS, *rows])
    print(f"{len(rows)} published routes valued again, written to {out}")
    return 0


def published() -> dict[str, float]:
    """Instance file name → the published route's value, as valued here."""
    with VALUES.open() as f:
        lines = [line for line in f if not line.startswith("#")]
    return {r["file"]: float(r["route_score"]) for r in csv.DictReader(lines)}


def compare(directory: Path) -> int:
    """A store's OPLib solves against the published values: the table, and the bound check."""
    values = published()
    runs = [
        r
        for r in ResultStore(directory).rows()
        if r.get("kind") == "solve"
        and r.get("error") is None
        and str(r.get("set")).startswith("oplib")
    ]
    groups: dict[tuple[str, str, float], list[tuple[float, float, float]]] = defaultdict(list)
    wrong = []
    for r in runs:
        value = values.get(Path(str(r["file"])).name)
        if value is None:
            continue
        bound = r.get("bound")
        if bound is not None and math.isfinite(bound) and bound < value - 1e-6:
            wrong.append(
                f"{Path(str(r['file'])).name} {solver_method(r)} {r['time_limit']:g} s: {bound}"
            )
        groups[(str(r["set"]), solver_method(r), float(r["time_limit"]))].append(
            (float(r["objective"]), value, math.nan if bound is None else float(bound))
        )
    body = []
    for (name, method, limit), got in sorted(groups.items()):
        short = [max(0.0, (v - o) / v) for o, v, _ in got]
        body.append(
            [
                name,
                method,
                f"{limit:g}",
                len(got),
                f"{sum(o >= v - 1e-6 for o, v, _ in got)} of {len(got)}",
                sum(o > v + 1e-6 for o, v, _ in got),
                f"{100 * max(short):.1f} %",
                sum(b < v - 1e-6 for _, v, b in got),
            ]
        )
    head = ["set", "method", "limit s", "n", "at or above published", "above", "largest shortfall"]
    print(table([*head, "bounds below published"], body))
    for line in wrong:
        print(f"a bound below a published value: {line}")
    return 1 if wrong else 0


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = ap.add_subparsers(dest="step", required=True)
    r = sub.add_parser("routes", help="value the published routes again, write the table")
    r.add_argument("--solutions", type=Path, required=True, help="OPLib's solutions/ea4op folder")
    r.add_argument("--out", type=Path, default=VALUES)
    c = sub.add_parser("compare", help="a study store's OPLib solves against the table")
    c.add_argument("directory", type=Path, help="the study folder (results.parquet)")
    args = ap.parse_args()
    if args.step == "routes":
        return routes(args.solutions, args.out)
    return compare(args.directory)


if __name__ == "__main__":
    sys.exit(main())
