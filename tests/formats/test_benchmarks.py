"""Benchmark readers and a sample of the published Tsiligirides optima."""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np
import pytest

from recon_opt.formats.benchmarks import read_op, read_oplib, tsplib_distances
from recon_opt.models import EndRule, ReconInputError, SolveStatus
from recon_opt.solver.orienteering import solve
from tests.marks import fast_first
from tests.paths import DATA, ROOT

BENCH = DATA / "orienteering"


def optima() -> list[tuple[str, float]]:
    """The 49 published optima (instance path, optimum)."""
    rows = []
    for line in (BENCH / "tsiligirides_optima.tsv").read_text().splitlines():
        if line.startswith("#") or line.startswith("instance") or not line.strip():
            continue
        inst, _, _, opt = line.split("\t")
        rows.append((inst, float(opt)))
    return rows


def test_there_are_49_optima() -> None:
    """The table holds 49 instances."""
    assert len(optima()) == 49


SAMPLE = [0, 7, 17, 20, 26, 29, 35, 48]


@pytest.mark.parametrize("index", SAMPLE)
def test_tsiligirides_optimum_reproduced(index: int) -> None:
    """A sample of the Tsiligirides optima, proven (all 49 run in experiments/)."""
    inst, opt = optima()[index]
    result = solve(read_op(BENCH / inst), method="auto", time_limit=30)
    assert result.status is SolveStatus.OPTIMAL
    assert result.objective == pytest.approx(opt)


@pytest.mark.parametrize("order_rows", ["distance", "flow"])
@pytest.mark.parametrize("index", fast_first([3, 10, 26], 1))
def test_tsiligirides_optimum_with_each_order_rows(index: int, order_rows: str) -> None:
    """The MIP (which runs on these: the LP leaves a gap) proves the optimum with either
    rows that order its paths."""
    inst, opt = optima()[index]
    result = solve(read_op(BENCH / inst), method="mip", time_limit=30, order_rows=order_rows)
    assert result.stats.get("mip_rounds")
    assert result.status is SolveStatus.OPTIMAL
    assert result.objective == pytest.approx(opt)


@pytest.mark.parametrize("index", SAMPLE[::2])
def test_bound_with_gap_tolerance_holds(index: int) -> None:
    """With a 5 % tolerance (integer prizes: bounds are rounded down) the bound stays at or
    above the published optimum, and the path within 5 % of it."""
    inst, opt = optima()[index]
    result = solve(read_op(BENCH / inst), method="mip", time_limit=30, gap_tolerance=0.05)
    assert result.bound >= opt - 1e-6
    assert result.objective >= 0.95 * opt - 1e-6


def test_readers_follow_the_formats() -> None:
    """Tsiligirides: start 0, end 1, Tmax budget; OPLib: closed tour with the depot's score."""
    p = read_op(BENCH / "tsiligirides/set2/tsiligirides_problem_2_budget_15.txt")
    assert (p.n_nodes, p.budget, p.end, p.end_node) == (21, 15.0, EndRule.FIXED, 1)
    assert p.set_values.sum() == 450
    q = read_oplib(BENCH / "fischetti_oplib/gen1/att48-gen1-50.oplib")
    assert (q.n_nodes, q.end, q.budget) == (48, EndRule.CLOSED, 5314.0)
    assert q.set_values[0] == 1
    g = read_oplib(BENCH / "fischetti_oplib/gen1/gr48-gen1-50.oplib")
    assert g.distances[1, 0] == 593
    assert np.allclose(g.distances, g.distances.T)


def test_tsplib_rules() -> None:
    """EUC_2D rounds to the nearest integer; ATT rounds up the pseudo-Euclidean distance."""
    c = np.array([[0.0, 0.0], [3.0, 4.4]])
    assert tsplib_distances("EUC_2D", c)[0, 1] == 5
    assert tsplib_distances("ATT", np.array([[0.0, 0.0], [10.0, 0.0]]))[0, 1] == 4  # √10 → 4


def _write(tmp_path: Path, name: str, text: str) -> Path:
    p = tmp_path / name
    p.write_text(text)
    return p


@pytest.mark.parametrize(
    ("name", "text", "message"),
    [
        ("a.txt", "10\t1\n0\t0\n", "truncated"),
        ("b.txt", "10\t1\n0\t0\t0\n1\t1\n", "expected 'x y score'"),
        ("c.txt", "ten\t1\n0\t0\t0\n1\t1\t1\n", "is not a number"),
        ("d.txt", "10\t1\n0\tnan\t0\n1\t1\t1\n", "not a finite number"),
        ("e.txt", "-3\t1\n0\t0\t0\n1\t1\t1\n", "Tmax must be >= 0"),
        (
            "f.oplib",
            "NAME : x\nDIMENSION : 3\nEDGE_WEIGHT_TYPE : EUC_2D\n",
            "COST_LIMIT is missing",
        ),
        (
            "g.oplib",
            "DIMENSION : 3\nCOST_LIMIT : 5\nEDGE_WEIGHT_TYPE : EUC_2D\n"
            "NODE_COORD_SECTION\n1 0 0\n2 1 1\n",
            "truncated",
        ),
        (
            "h.oplib",
            "DIMENSION : 2\nCOST_LIMIT : -5\nEDGE_WEIGHT_TYPE : EUC_2D\n",
            "COST_LIMIT must be >= 0",
        ),
        (
            "i.oplib",
            "DIMENSION : 2\nCOST_LIMIT : 5\nEDGE_WEIGHT_TYPE : XRAY\n"
            "NODE_COORD_SECTION\n1 0 0\n2 1 1\n"
            "NODE_SCORE_SECTION\n1 0\n2 1\n",
            "i.oplib: EDGE_WEIGHT_TYPE 'XRAY' is not supported",
        ),
    ],
)
def test_malformed_files(tmp_path: Path, name: str, text: str, message: str) -> None:
    """Malformed or truncated files give a clear error naming the file."""
    with pytest.raises(ReconInputError, match=message):
        (read_oplib if name.endswith(".oplib") else read_op)(_write(tmp_path, name, text))


EA4OP = ROOT / "experiments" / "data" / "oplib_ea4op.csv"


def ea4op() -> dict[str, dict[str, str]]:
    """OPLib's published EA4OP routes as valued again here, by instance file."""
    lines = [ln for ln in EA4OP.read_text().splitlines() if not ln.startswith("#")]
    return {r["file"]: r for r in csv.DictReader(lines)}


def test_the_published_oplib_values_are_the_routes_valued_here() -> None:
    """180 instances; each published route is within its cost limit, and is worth its published
    score but on the three gen3 instances whose scores OPLib corrected after publishing."""
    rows = ea4op()
    assert len(rows) == 180
    assert all(float(r["route_length"]) <= float(r["cost_limit"]) for r in rows.values())
    moved = sorted(
        f for f, r in rows.items() if float(r["route_score"]) != float(r["published_score"])
    )
    assert moved == ["a280-gen3-50.oplib", "rat195-gen3-50.oplib", "tsp225-gen3-50.oplib"]


@pytest.mark.parametrize("name", ["att48-gen1-50.oplib", "gr48-gen1-50.oplib"])
def test_an_oplib_optimum_is_at_least_the_published_value(name: str) -> None:
    """A proven optimum, and its bound, are at least the value of the route EA4OP published
    (a feasible route: no bound may lie below it)."""
    published = float(ea4op()[name]["route_score"])
    result = solve(read_oplib(BENCH / "fischetti_oplib/gen1" / name), method="auto", time_limit=30)
    assert result.status is SolveStatus.OPTIMAL
    assert result.objective >= published
    assert result.bound >= published
