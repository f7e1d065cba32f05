"""The paper's mf metric as an objective: exact values, the search on it, and the MIP's bound
against brute force over every order of small problems."""

from __future__ import annotations

import dataclasses
import itertools
import math

import highspy
import numpy as np
import pytest

from recon_opt.mission.loop import run_phase1
from recon_opt.models import EndRule, Objective, OrienteeringProblem, ReconInputError, SolveStatus
from recon_opt.solver.mf_model import MfModel
from recon_opt.solver.objectives import check_path, mf_value, path_value
from recon_opt.solver.orienteering import solve
from recon_opt.world.seabed import random_seabed
from tests.brute import brute_force, mf_reward
from tests.catalogue import random_problem
from tests.marks import fast_first

SEEDS = [s for s in range(216) if s % 9 in (0, 4, 8)]
"""72 catalogue problems, a third each with a free end, a fixed end and a closed tour."""


def mf_problem(seed: int) -> OrienteeringProblem:
    """A catalogue problem under the mf objective, with overlapping covers most of the time."""
    return dataclasses.replace(random_problem(seed), objective=Objective.MF)


@pytest.mark.parametrize("seed", fast_first(SEEDS, 12))
def test_mf_value_matches_an_independent_evaluation(seed: int) -> None:
    """The package's mf value of random orders equals the set-by-set evaluation."""
    p = mf_problem(seed)
    rng = np.random.default_rng(seed)
    for _ in range(5):
        inner = [v for v in rng.permutation(p.n_nodes).tolist() if v != p.start][
            : rng.integers(0, p.n_nodes)
        ]
        path = [p.start, *inner]
        length = sum(float(p.distances[a, b]) for a, b in itertools.pairwise(path))
        want = mf_reward(p, path) - p.alpha * length
        assert mf_value(p, path) == pytest.approx(want, abs=1e-9)


@pytest.mark.parametrize("method", ["heuristic", "auto"])
@pytest.mark.parametrize("seed", fast_first(SEEDS, 6))
def test_mf_solves_against_brute_force(seed: int, method: str) -> None:
    """Every order of every path: the solve's path is feasible and valued exactly, never above
    the optimum, and its bound is never below it; OPTIMAL only at the optimum."""
    p = mf_problem(seed)
    best, _ = brute_force(p)
    r = solve(p, method=method, time_limit=20, seed=seed)
    if best == -math.inf:
        assert r.status is SolveStatus.INFEASIBLE
        return
    check_path(p, list(r.path))
    assert r.objective == pytest.approx(path_value(p, list(r.path)), abs=1e-9)
    assert r.objective <= best + 1e-6
    assert r.bound >= best - 1e-6
    assert r.mf_objective == pytest.approx(r.objective)
    if r.status is SolveStatus.OPTIMAL:
        assert r.objective == pytest.approx(best, abs=1e-6)


def _feasible_paths(p: OrienteeringProblem, rng: np.random.Generator) -> list[list[int]]:
    """Random paths of ``p`` within its budget, in the problem's convention."""
    paths = []
    for _ in range(40):
        inner = [v for v in rng.permutation(p.n_nodes).tolist() if v not in (p.start, p.end_node)]
        inner = inner[: rng.integers(0, len(inner) + 1)]
        tail = {EndRule.FIXED: [p.end_node], EndRule.CLOSED: [p.start]}.get(p.end, [])
        path = [p.start, *inner, *tail]
        try:
            check_path(p, path)
        except ValueError:
            continue
        paths.append(path)
    return paths


def _keeps_every_row(model: MfModel, path: list[int]) -> float:
    """Assert that the path's exact point keeps every row and column bound of the model;
    return the model's objective there."""
    lp = model.highs.getLp()
    a, x = lp.a_matrix_, model.columns_of(path)
    activity = np.zeros(lp.num_row_)
    rowwise = a.format_ == highspy.MatrixFormat.kRowwise
    for outer in range(len(a.start_) - 1):
        for e in range(a.start_[outer], a.start_[outer + 1]):
            row, col = (outer, a.index_[e]) if rowwise else (a.index_[e], outer)
            activity[row] += a.value_[e] * x[col]
    assert np.all(activity >= np.asarray(lp.row_lower_) - 1e-7)
    assert np.all(activity <= np.asarray(lp.row_upper_) + 1e-7)
    assert np.all(x >= np.asarray(lp.col_lower_) - 1e-9)
    assert np.all(x <= np.asarray(lp.col_upper_) + 1e-9)
    return float(np.dot(lp.col_cost_, x)) + lp.offset_


@pytest.mark.slow
def test_product_rows_keep_every_exact_point() -> None:
    """With the product rows of some paths added, every path's exact point keeps every row
    and bound of the model, and the model values it at its exact mf value: the rows cut off
    only what overstates a path, never a path itself, so the model still bounds the optimum.
    Over all 216 catalogue problems (every end rule), with rows added on each end rule."""
    ends_with_rows = set()
    for seed in range(216):
        p = mf_problem(seed)
        paths = _feasible_paths(p, np.random.default_rng(seed))
        model = MfModel(p)
        try:
            if sum(model.add_products(path) for path in paths[::2]):
                ends_with_rows.add(p.end)
            for path in paths:
                assert _keeps_every_row(model, path) == pytest.approx(mf_value(p, path), abs=1e-7)
        finally:
            model.close()
    assert ends_with_rows == set(EndRule)


def test_mip_is_exact_without_overlaps() -> None:
    """With node prizes nothing overlaps: the mf value is the coverage value, and the mf MIP
    proves the same optimum as the coverage MIP."""
    for seed in range(0, 60, 6):
        base = random_problem(seed)
        if any(len(c) > 1 for c in base.covers) or len({k for c in base.covers for k in c}) < sum(
            len(c) for c in base.covers
        ):
            continue
        coverage = solve(base, method="mip", time_limit=20)
        mf = solve(base, method="auto", time_limit=20, objective="mf")
        if coverage.status is SolveStatus.OPTIMAL:
            assert mf.status is SolveStatus.OPTIMAL
            assert mf.objective == pytest.approx(coverage.objective, abs=1e-6)


def _round(seed: int, n: int = 6):  # type: ignore[no-untyped-def]
    return run_phase1(random_seabed(n, 0.55, 1.0, seed)).instance


def _far_chain() -> OrienteeringProblem:
    """Seed 3's first 20 × 20 round (flat 0.55), cut to the waypoints of its best plan: five
    in a row 100 m apart with the start 400 m off the row's end, each covering two or three
    hypotheses shared with its neighbours. Every waypoint alone costs more than it is worth;
    the row pays only as a whole."""
    xy = np.array([[0.0, 400.0], *([100.0 * k, 0.0] for k in range(5))])
    covers = ((), (13, 14), (11, 12, 13), (9, 10, 11), (7, 8, 9), (6, 7, 8))
    values = np.array([2200 / 19, 350 / 3, 2200 / 19, 118.75, 120, 900 / 7, 1000 / 9, 1000 / 9])
    values = np.concatenate([values, [112.5, 112.5, 800 / 7, 112.5, 350 / 3, 350 / 3, 120]])
    distances = np.hypot(*(xy[:, None, :] - xy[None, :, :]).transpose(2, 0, 1))
    return OrienteeringProblem(distances, 0, covers, values, alpha=1.0, objective=Objective.MF)


@pytest.mark.parametrize("method", ["heuristic", "auto"])
def test_a_far_chain_is_found_under_mf(method: str) -> None:
    """No single insertion pays from the empty plan, and the mf LP is weak here; the search
    still finds the row that pays as a whole (POPF-TIF did: 227.3), the brute-force optimum."""
    p = _far_chain()
    best, _ = brute_force(p)
    assert best > 200
    r = solve(p, method=method, iterations=40, time_limit=20, seed=1)
    assert r.objective == pytest.approx(best, abs=1e-6)


@pytest.mark.slow
def test_a_round_where_mf_and_coverage_optima_differ() -> None:
    """On small recon rounds the mf objective is optimised for itself: its value is at least
    that of the coverage optimum's path under mf, and some round tells the two apart."""
    differ = 0
    for seed in range(30):
        inst = _round(seed)
        if not 2 <= inst.n_waypoints <= 7:
            continue
        p = OrienteeringProblem.from_recon(inst, "mf")
        best, _path = brute_force(p)
        cov = solve(inst, method="mip", time_limit=20)
        mf = solve(inst, method="auto", time_limit=20, objective="mf", seed=seed)
        assert mf.objective == pytest.approx(best, abs=1e-6) or mf.objective <= best
        assert mf.objective >= mf_value(inst, list(cov.path)) - 1e-6
        differ += mf_value(inst, list(cov.path)) < best - 1e-6
    assert differ >= 1


def test_bad_objective() -> None:
    """An unknown objective is refused, naming it."""
    with pytest.raises(ReconInputError, match="objective must be one of 'coverage', 'mf'"):
        solve(random_problem(0), objective="reward")


@pytest.mark.slow
def test_command_line_objective(tmp_path, capsys) -> None:  # type: ignore[no-untyped-def]
    """`solve --objective mf` optimises the mf value and says so; `export --objective mf`
    exports the plan it found; a mission's method names the objective."""
    import json

    from recon_opt.cli import main

    inst = tmp_path / "round.json"
    assert main(["survey", "--n", "8", "--seed", "3", "--out", str(inst)]) == 0
    capsys.readouterr()
    assert main(["solve", str(inst), "--objective", "mf", "--json", "--iterations", "20"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["objective_kind"] == "mf"
    assert doc["objective"] == pytest.approx(doc["mf_objective"])
    out = tmp_path / "pddl"
    argv = ["export", str(inst), "--objective", "mf", "--domain", "recon", "--out", str(out)]
    assert main([*argv, "--iterations", "20"]) == 0
    assert "Plan valid" in capsys.readouterr().out
    argv = ["mission", "--n", "8", "--planner", "greedy", "--objective", "mf", "--json"]
    assert main(argv) == 0
    assert json.loads(capsys.readouterr().out)["method"].endswith("+mf")


def test_mission_objective_is_checked() -> None:
    """A mission objective other than coverage or mf is refused."""
    from recon_opt.mission.loop import MissionConfig

    with pytest.raises(ReconInputError, match="objective must be one of"):
        MissionConfig(objective="reward")
