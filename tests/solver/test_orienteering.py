"""The MIP, the heuristic and auto against brute force; bounds; determinism; time bounds."""

from __future__ import annotations

import math
import threading
import time
from collections.abc import Callable
from typing import TypeVar

import numpy as np
import pytest

from recon_opt.mission.loop import run_phase1
from recon_opt.models import EndRule, OrienteeringProblem, ReconInputError, SolveStatus
from recon_opt.solver.objectives import check_path, mf_value, path_value
from recon_opt.solver.orienteering import solve
from recon_opt.world.seabed import random_seabed
from tests.brute import brute_force
from tests.catalogue import random_problem
from tests.marks import fast_first

SEEDS = range(216)
T = TypeVar("T")


def against_brute_force(seed: int, method: str, time_limit: float, **options):  # type: ignore[no-untyped-def]
    """The catalogue problem of ``seed``, its brute-force optimum, and ``method``'s result;
    None after checking INFEASIBLE when no path is feasible."""
    problem = random_problem(seed)
    best, _ = brute_force(problem)
    result = solve(problem, method=method, time_limit=time_limit, seed=seed, **options)
    if best == -math.inf:
        assert result.status is SolveStatus.INFEASIBLE
        return None
    return problem, best, result


@pytest.mark.parametrize("seed", fast_first(SEEDS, 12))
def test_mip_equals_brute_force(seed: int) -> None:
    """The MIP proves the brute-force optimum; its bound is never below it; the path checks."""
    if (case := against_brute_force(seed, "mip", 20)) is None:
        return
    problem, best, result = case
    assert result.status is SolveStatus.OPTIMAL
    check_path(problem, list(result.path))
    assert result.objective == pytest.approx(path_value(problem, list(result.path)), abs=1e-9)
    assert result.objective == pytest.approx(best, abs=1e-6)
    assert result.bound >= best - 1e-6


BUDGET_SEEDS = [seed for seed in SEEDS if (seed // 3) % 2 == 0]


@pytest.mark.parametrize("order_rows", ["distance", "flow"])
@pytest.mark.parametrize("seed", fast_first(BUDGET_SEEDS[::2], 4))
def test_mip_with_each_order_rows_equals_brute_force(seed: int, order_rows: str) -> None:
    """With a budget, the MIP proves the brute-force optimum whichever rows order its paths."""
    if (case := against_brute_force(seed, "mip", 20, order_rows=order_rows)) is None:
        return
    problem, best, result = case
    assert result.status is SolveStatus.OPTIMAL
    check_path(problem, list(result.path))
    assert result.objective == pytest.approx(best, abs=1e-6)
    assert result.bound >= best - 1e-6


@pytest.mark.parametrize("seed", fast_first(SEEDS[::3], 8))
def test_heuristic_feasible_and_never_above_optimum(seed: int) -> None:
    """The heuristic's path is feasible, valued right, at most the optimum; its bound holds."""
    if (case := against_brute_force(seed, "heuristic", 0.5)) is None:
        return
    problem, best, result = case
    assert result.status.has_solution
    check_path(problem, list(result.path))
    assert result.objective == pytest.approx(path_value(problem, list(result.path)), abs=1e-9)
    assert result.objective <= best + 1e-6
    assert result.bound >= best - 1e-6


@pytest.mark.parametrize("seed", fast_first(SEEDS[1::7], 4))
def test_auto_equals_brute_force(seed: int) -> None:
    """auto (heuristic, then the warm-started MIP) proves the optimum too."""
    if (case := against_brute_force(seed, "auto", 20)) is None:
        return
    _, best, result = case
    assert result.status is SolveStatus.OPTIMAL
    assert result.objective == pytest.approx(best, abs=1e-6)


@pytest.mark.parametrize("gap", [0.0, 0.05])
@pytest.mark.parametrize("seed", fast_first(SEEDS[2::5], 4))
def test_capped_mip_bound_holds(seed: int, gap: float) -> None:
    """With the MIP capped to a few arcs, the arcs left out are bounded by their reduced
    costs: the bound never falls below the optimum (with or without a gap tolerance) and
    OPTIMAL is claimed only when it is."""
    problem = random_problem(seed)
    best, _ = brute_force(problem)
    if best == -math.inf:
        return
    result = solve(problem, method="mip", time_limit=20, max_mip_arcs=6, gap_tolerance=gap)
    check_path(problem, list(result.path))
    assert result.objective <= best + 1e-6
    assert result.bound >= best - 1e-6
    if result.status is SolveStatus.OPTIMAL:
        assert result.objective == pytest.approx(best, abs=1e-6)


def test_same_seed_same_answer() -> None:
    """One seed fixes the heuristic's answer when it counts its work (perturbations, LP rounds)
    and stops on its own criteria (here: it meets the LP bound in about a second), not on the
    clock.  (Without ``iterations`` its LP-guided starts come at times, so a loaded machine may
    give another path of the same value.)"""
    inst = run_phase1(random_seabed(12, 0.5, 1.5, 5)).instance
    a = solve(inst, method="heuristic", time_limit=30, iterations=400, seed=3)
    b = solve(inst, method="heuristic", time_limit=30, iterations=400, seed=3)
    assert a.status is not SolveStatus.TIME_LIMIT
    assert b.status is not SolveStatus.TIME_LIMIT
    assert a.path == b.path


def test_recon_instance_result_carries_ids_and_mf() -> None:
    """A recon round's result names waypoints and carries the mf value of its path."""
    inst = run_phase1(random_seabed(12, 0.5, 1.5, 5)).instance
    r = solve(inst, method="auto", time_limit=2)
    assert r.labels[0] == inst.start.id
    assert r.mf_objective == pytest.approx(mf_value(inst, list(r.path)))
    assert r.bound >= r.objective


def test_stages_are_recorded_in_order() -> None:
    """``stats["stages"]`` lists every stage of the recipe in order with its end (seconds
    since the start, never decreasing); ``phase_end_s`` keeps each stage's last end."""
    r = solve(random_problem(6), method="auto", time_limit=5)
    stages = r.stats["stages"]
    assert [s for s, _ in stages] == ["quick", "lp", "search", "mip", "search"]
    ends = [e for _, e in stages]
    assert ends == sorted(ends)
    assert ends[-1] <= r.runtime + 1e-6
    assert {s: e for s, e in stages} == r.stats["phase_end_s"]


def cpu_after(seconds: float, work: Callable[[], T]) -> tuple[T, float | None]:
    """``work()``'s result and the CPU seconds this process spent from ``seconds`` of wall
    clock after its start to its end (None if it ended before)."""
    marks: list[float] = []
    timer = threading.Timer(seconds, lambda: marks.append(time.process_time()))
    timer.start()
    try:
        result = work()
    finally:
        timer.cancel()
    return result, (time.process_time() - marks[0]) if marks else None


def test_wall_clock_bound_holds() -> None:
    """A 1 s bound on a 20×20 round is kept (HiGHS's own limit is not trusted): once the
    second is up, the solve does at most 0.5 s of work before it returns.

    The overrun is measured in CPU seconds of this process after the deadline, not in wall
    clock: on a busy machine the solve gets a fraction of a core, so the same few checks
    between the deadline and the return take several times longer in wall clock, while the
    work they are stays the same.  A solve that ignored its bound would keep working through
    its stages; the wall-clock guard of 20 s stands for one that stopped working and waited.
    The first incumbent, the least path, comes before the first stage ends."""
    inst = run_phase1(random_seabed(20, 0.5, 2.0, 4)).instance
    for method in ("mip", "auto", "heuristic"):
        began = time.perf_counter()
        r, overrun = cpu_after(1.0, lambda m=method: solve(inst, method=m, time_limit=1.0))
        assert time.perf_counter() - began < 20, method
        assert overrun is None or overrun < 0.5, (method, overrun)
        assert r.status.has_solution
        assert r.trace
        assert r.trace[0].time <= r.stats["stages"][0][1]  # the least path, before any stage


def test_infeasible_fixed_end() -> None:
    """A fixed end beyond the budget: INFEASIBLE."""
    p = OrienteeringProblem.from_node_prizes(
        [[0, 5], [5, 0]], [0, 1], budget=4, end=EndRule.FIXED, end_node=1
    )
    r = solve(p, method="mip", time_limit=1)
    assert r.status is SolveStatus.INFEASIBLE
    assert not r.status.has_solution
    assert math.isinf(r.gap)


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"time_limit": 0}, "time limit must be a positive number"),
        ({"time_limit": -1}, "time limit must be a positive number"),
        ({"time_limit": float("nan")}, "time limit"),
        ({"method": "magic"}, "method must be one of auto, mip, heuristic"),
        ({"threads": 0}, "threads must be a whole number >= 1"),
        ({"order_rows": "mtz"}, "order rows must be"),
        ({"params": 1.0}, "params must be a SolveParams, got 1.0"),
    ],
)
def test_bad_solver_arguments(kwargs: dict[str, object], message: str) -> None:
    """Bad solver arguments raise a clear error."""
    p = OrienteeringProblem.from_node_prizes([[0, 1], [1, 0]], [0, 1], budget=3)
    with pytest.raises(ReconInputError, match=message):
        solve(p, **kwargs)  # type: ignore[arg-type]


@pytest.mark.parametrize(
    ("make", "message"),
    [
        (
            lambda: OrienteeringProblem.from_node_prizes([[0, 1], [1, 0]], [0, 1], budget=-1),
            "budget",
        ),
        (lambda: OrienteeringProblem.from_node_prizes([[0, np.nan], [1, 0]], [0, 1]), "not finite"),
        (
            lambda: OrienteeringProblem.from_node_prizes([[0, 1], [1, 0]], [0, 1], start=5),
            "start 5",
        ),
        (
            lambda: OrienteeringProblem.from_node_prizes([[0, 1], [1, 0]], [0, -1]),
            "prize of node 1",
        ),
        (lambda: OrienteeringProblem.from_node_prizes([[0, -1], [1, 0]], [0, 1]), "negative"),
        (
            lambda: OrienteeringProblem.from_node_prizes(
                [[0, 1], [1, 0]], [0, 1], end=EndRule.FIXED, end_node=0
            ),
            "closed tour",
        ),
    ],
)
def test_bad_problems(make: object, message: str) -> None:
    """Invalid problems are refused at construction, naming the field."""
    with pytest.raises(ReconInputError, match=message):
        make()  # type: ignore[operator]


def test_thread_counts_can_change_within_a_process() -> None:
    """HiGHS keeps one scheduler per process: solves with 2 threads, then 1, then a temporal LP,
    then 1 again all run and prove their optimum (a run with another count than the
    scheduler's must not end with HiGHS's status "Not Set", with or without a temporal LP
    between them)."""
    from recon_opt.solver.temporal_lp import schedule

    p = OrienteeringProblem.from_node_prizes([[0, 2, 2], [2, 0, 3], [2, 3, 0]], [0, 4, 5], budget=4)
    assert solve(p, method="mip", threads=2).status is SolveStatus.OPTIMAL
    assert solve(p, method="mip", threads=1).status is SolveStatus.OPTIMAL
    assert schedule({"auv": [1.0, 2.0]}).status is SolveStatus.OPTIMAL
    assert solve(p, method="mip").status is SolveStatus.OPTIMAL
