"""Stopping criteria, statuses that mean one thing for every method, repeatable runs, and
stopping a solve from outside with a valid bound."""

from __future__ import annotations

import threading
import time

import pytest

from recon_opt.formats.benchmarks import read_op
from recon_opt.mission.loop import run_phase1
from recon_opt.models import ReconInputError, SolveStatus
from recon_opt.solver.orienteering import METHODS, solve
from recon_opt.solver.params import SolveParams
from recon_opt.solver.stop import (
    GapReached,
    MaxIterations,
    MaxRuntime,
    NoImprovement,
    Progress,
    Stop,
    StopFlag,
)
from recon_opt.world.seabed import random_seabed
from tests import paths

DATA = paths.DATA / "orienteering"
TSILIGIRIDES = DATA / "tsiligirides" / "set1" / "tsiligirides_problem_1_budget_50.txt"
OPTIMUM = 190.0  # tsiligirides_optima.tsv


@pytest.mark.parametrize(
    ("make", "message"),
    [
        (lambda: MaxRuntime(0), "time limit must be a positive number"),
        (lambda: MaxRuntime(float("inf")), "time limit must be a positive number"),
        (lambda: MaxIterations(0), "iterations must be a whole number >= 1"),
        (lambda: MaxIterations(2.5), "iterations must be a whole number >= 1"),  # type: ignore[arg-type]
        (lambda: NoImprovement(-1), "patience must be a whole number >= 1"),
        (lambda: GapReached(1.0), r"gap tolerance must lie in \[0, 1\)"),
        (lambda: SolveParams(patience=0), "patience must be a whole number >= 1"),
        (lambda: SolveParams(search_share=-1.0), "search share must be a finite number >= 0"),
        (lambda: SolveParams(order_rows="mtz"), "order rows must be one of"),  # type: ignore[arg-type]
        (lambda: solve(read_op(TSILIGIRIDES), colour=3), "unknown solver setting 'colour'"),
        (lambda: solve(read_op(TSILIGIRIDES), iterations=0), "iterations must be"),
    ],
)
def test_bad_criteria_and_params(make: object, message: str) -> None:
    """Bad criteria and tunables are refused, naming the field and the value."""
    with pytest.raises(ReconInputError, match=message):
        make()  # type: ignore[operator]


def test_criteria_scopes() -> None:
    """Iterations and patience end the search only; the clock, a flag and the gap end the
    solve; a met bound always does."""
    flag = StopFlag()
    stop = Stop(flag, MaxIterations(5), NoImprovement(3), GapReached(0.1))
    progress = Progress()
    assert not stop(progress)
    assert not stop(progress, search=True)
    progress.perturbations = 5
    assert not stop(progress)
    assert stop(progress, search=True)
    progress.value, progress.bound = 100.0, 105.0
    assert stop(progress)  # within 10 %
    progress.bound = 120.0
    assert not stop(progress)
    flag.event.set()
    assert stop.first_holding(progress) is flag
    assert stop.time_limit == float("inf")
    assert stop.gap_tolerance == 0.1
    assert stop.counts_work


@pytest.fixture(scope="module")
def recon_round():  # type: ignore[no-untyped-def]
    """A 20 × 20 round after the lawnmower (159 waypoints)."""
    return run_phase1(random_seabed(20, 0.5, 2.0, 0)).instance


@pytest.mark.slow
def test_status_table(recon_round) -> None:  # type: ignore[no-untyped-def]
    """OPTIMAL only with a proof; FEASIBLE when iterations or patience ended it; TIME_LIMIT
    when the clock did; INTERRUPTED when a flag did."""
    p = read_op(TSILIGIRIDES)
    assert solve(p, method="auto", time_limit=60).status is SolveStatus.OPTIMAL
    chao = read_op(DATA / "chao" / "set66" / "chao_set_66_1_050.txt")
    patient = solve(chao, method="heuristic", time_limit=120)  # its LP bound stays above
    assert patient.status is SolveStatus.FEASIBLE
    assert patient.stats["perturbations"] >= SolveParams().patience
    short = solve(recon_round, method="heuristic", iterations=10, time_limit=60)
    assert short.status is SolveStatus.FEASIBLE
    assert short.stats["perturbations"] == 10
    clock = solve(recon_round, method="heuristic", time_limit=0.3)
    assert clock.status is SolveStatus.TIME_LIMIT
    flag = StopFlag()
    flag.event.set()
    stopped = solve(recon_round, method="auto", stop=Stop(flag))
    assert stopped.status is SolveStatus.INTERRUPTED
    # a flag set before the start stops every loop at its first check: no LP round, no
    # perturbation (counted in work, not seconds, so a busy machine does not change it)
    assert (stopped.stats["lp_rounds"], stopped.stats["perturbations"]) == (0, 0)


@pytest.mark.slow
@pytest.mark.parametrize("method", list(METHODS))
def test_iterations_repeat_exactly(method: str, recon_round) -> None:  # type: ignore[no-untyped-def]
    """With a seed and iterations, the same path twice, for every method."""
    runs = [
        solve(recon_round, method=method, iterations=30, seed=4, time_limit=120) for _ in range(2)
    ]
    assert all(r.status is not SolveStatus.TIME_LIMIT for r in runs)
    assert runs[0].path == runs[1].path
    assert runs[0].objective == runs[1].objective


@pytest.mark.parametrize("at", [0.05, 0.3, 0.8, 1.5])
def test_stop_flag_from_another_thread_keeps_a_valid_bound(at: float) -> None:
    """A flag set from another thread at ``at`` s stops the solve within a second of work,
    with the best checked path and a bound that is a bound (at least the optimum) or none.

    "A second of work" is CPU seconds of this process from the flag to the return: on a busy
    machine the solve gets a fraction of a core and the checks after the flag take longer in
    wall clock, but not more work.  The wall-clock guard (``at`` + 20 s, far below the 60 s
    limit) stands for a solve that stopped working and waited instead of returning."""
    flag = StopFlag()
    set_at: list[float] = []

    def set_flag() -> None:
        set_at.append(time.process_time())
        flag.event.set()

    timer = threading.Timer(at, set_flag)
    began = time.perf_counter()
    timer.start()
    try:
        r = solve(read_op(TSILIGIRIDES), method="auto", stop=Stop(flag), time_limit=60)
    finally:
        timer.cancel()
    assert time.perf_counter() - began < at + 20
    if set_at:
        assert time.process_time() - set_at[0] < 1.0
    assert r.status in (SolveStatus.INTERRUPTED, SolveStatus.OPTIMAL)
    assert r.objective <= OPTIMUM + 1e-9
    assert r.bound >= OPTIMUM - 1e-9
